"""The finite-bearing grid (issue 25, item 5): the observed order of the scheme near steps and
grooves with the face pressures as quadrature nodes, and the film that meets the issue's goal
at the default's cost (120 x 12 Richardson-extrapolated with 60 x 6, edge quadrature) within
0.2 % in load and 0.1 deg in attitude against the converged film at eps = 0.9, on a smooth
bore and next to a pocket's dam, where the former default (plain 72 x 16) is 4.4 % off.

Why the stepped bores converged poorly: at a step of h0 the pressure has a kink (the flux is
continuous, so H^3 dP/dtheta jumps by the cube of the step ratio) and at a groove edge it meets
the groove's pressure, both on a cell face, half a cell from the nearest node; the force
interpolated the pressure linearly between cell centres across that face, an error of the
order of the kink times the cell, whose coefficient at coarse grids is far from its
asymptotic value (observed orders 1.4-1.6, errors of 3-18 % on 72 cells).  The scheme knows
the face pressure (flux continuity), and taking it as a node restores order 2.  What
remained was the axial direction at 4 intervals (the half of an 8-interval grid): near a
thin film next to a step the pressure has end layers along x that 4 intervals do not
resolve, so the (8, 4) Richardson pair missed by up to 2 %; the film here pairs 12 with 6.
"""

from __future__ import annotations

import itertools
import math

import numpy as np
import pytest

import rotorcas as rc

R, DELTA, ETA, SPEED = 0.01, 30e-6, 0.03, 500.0


def bearing(kind, ld, grid=None, **kw):
    if kind == "axial-groove":
        kw.setdefault("supply_pressure", 1e5)
    return rc.FiniteBearing(kind, length=2 * R * ld, diameter=2 * R, clearance=DELTA,
                            viscosity=ETA, grid=grid, **kw)


def at(eps, deg):
    p = math.radians(deg)
    return eps * DELTA * math.cos(p), eps * DELTA * math.sin(p), 0.0, 0.0, SPEED


def load_attitude(F, ref):
    load = abs(np.linalg.norm(F) - np.linalg.norm(ref)) / np.linalg.norm(ref)
    att = abs(math.degrees(math.atan2(F[0] * ref[1] - F[1] * ref[0], float(F @ ref))))
    return load, att


def observed_order(forces):
    d = [np.linalg.norm(a - b) for a, b in itertools.pairwise(forces)]
    return [math.log2(d[i] / d[i + 1]) for i in range(len(d) - 1)]


ACCURATE = {"extrapolation": "richardson", "quadrature": "edges"}


def accurate(kind, ld):
    return bearing(kind, ld, (144, 12) if kind == "axial-groove" else (120, 12), **ACCURATE)


def test_the_defaults_and_the_quadrature_option():
    brg = bearing("pocket", 0.5)
    assert (brg.grid, brg.extrapolation, brg.quadrature) == ((120, 12), "richardson", "edges")
    given = bearing("pocket", 0.5, (120, 12))
    assert (given.extrapolation, given.quadrature) == ("none", "centres")
    swift = bearing("pocket", 0.5, cavitation="reynolds")
    assert (swift.grid, swift.extrapolation, swift.quadrature) == ((144, 8), "richardson",
                                                                  "edges")
    edge = bearing("pocket", 0.5, (72, 8), cavitation="reynolds", quadrature="edges",
                   extrapolation="richardson")
    assert (edge.extrapolation, edge.quadrature) == ("richardson", "edges")
    given = bearing("pocket", 0.5, (48, 8), cavitation="reynolds")
    assert (given.extrapolation, given.quadrature) == ("none", "centres")


@pytest.mark.parametrize(("kind", "eps", "deg", "base"), [("axial-groove", 0.6, -50.0, 36),
                                                          ("pocket", 0.9, 90.0, 96)])
def test_the_edge_quadrature_restores_second_order_in_theta(kind, eps, deg, base):
    """Three grids doubling in theta at a fixed 4 intervals along x (their error in x is the
    same on all three and cancels in the differences).  With the edge nodes the observed
    order is 2 within the next term's share at these cells (measured 1.96-2.02 for the
    grooves from 36 cells, 1.97 at the dam from 96); from the centres alone the grooved
    bore's is 1.4-1.5."""
    state = at(eps, deg)
    edges = [bearing(kind, 0.5, (n, 4), quadrature="edges").force(*state)
             for n in (base, 2 * base, 4 * base)]
    for p in observed_order(edges):
        assert 1.85 < p < 2.15
    if kind == "axial-groove":
        centres = [bearing(kind, 0.5, (n, 4)).force(*state) for n in (base, 2 * base, 4 * base)]
        assert max(observed_order(centres)) < 1.7


def test_the_axial_direction_is_second_order():
    """Central differences along x with the exact sine-mode solve: order 2 (measured 2.00 from
    4 intervals at eps 0.6; the theta error is the same on all three grids)."""
    state = at(0.6, -50.0)
    forces = [bearing("cylindrical", 1.0, (36, m)).force(*state) for m in (4, 8, 16)]
    for p in observed_order(forces):
        assert 1.9 < p < 2.1


@pytest.mark.parametrize(("kind", "ld", "deg"), [("cylindrical", 1.0, -45.0),
                                                 ("pocket", 0.25, 60.0)])
def test_the_extrapolated_edge_film_meets_the_goal_at_eps_09(kind, ld, deg):
    """Against the plain scheme on 4x and 16x its cells (240 x 24 and 480 x 48, edge nodes)
    Richardson-extrapolated: that reference sits within 1e-5 in load and 4e-4 deg of a
    576 x 64 / 1152 x 128 pair (benchmarks/bench_finite_grids.py), so the goal is checked
    to better than a tenth of itself.  Measured: 0.026 % / 0.003 deg (cylindrical, L/D 1)
    and 0.144 % / 0.032 deg with the journal towards the pocket at L/D 0.25, where the
    former default (plain 72 x 16) is 4.4 % and 0.77 deg off (the step's error; asserted
    above 1 %, five times the goal)."""
    state = at(0.9, deg)
    edges = {"quadrature": "edges"}
    fine = [bearing(kind, ld, g, **edges).force(*state) for g in ((240, 24), (480, 48))]
    ref = (4.0 * fine[1] - fine[0]) / 3.0
    load, att = load_attitude(accurate(kind, ld).force(*state), ref)
    assert load < 2e-3 and att < 0.1
    if kind == "pocket":
        old, _ = load_attitude(bearing(kind, ld, (72, 16)).force(*state), ref)
        assert old > 1e-2
