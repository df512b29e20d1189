"""The Swift-Stieber ("reynolds") film's grid (issue 25, item 5): where its error comes from, and
the step faces that remove what can be removed.

Measured (L/D 0.5, :mod:`rotorcas.bearings.reynolds` module notes): along x the error is of
regular order 2 (the option ``extrapolation="richardson"`` extrapolates along x); at a step
whose one side cavitates the cells-only scheme is first order, and the step faces' own
pressures (``quadrature="edges"``, the default film since issue 25) make it second and the
force continuous where the film's end moves onto or off a step (the former one-sided flux,
switched by the far cell's state, jumped there by up to 3.5 % of the load); around the bore
the error of the discrete obstacle problem is second order but irregular (the film's ends fall
anywhere among the cells), so it is not extrapolated: the default film, 144 x 8 extrapolated
along x, meets the issue's 0.2 % on the smooth bores and errs by 0.4-0.5 % next to steps and
grooves (``benchmarks/bench_finite.py``).
"""

from __future__ import annotations

import itertools
import math

import casadi as ca
import numpy as np
import scipy.sparse as sps
import scipy.sparse.linalg as spla

import rotorcas as rc
from rotorcas.bearings.reynolds import step_faces, system_sx

R, DELTA, ETA, SPEED = 0.01, 30e-6, 0.03, 500.0
EDGES = {"quadrature": "edges"}


def bearing(kind, grid=None, ld=0.5, **kw):
    return rc.FiniteBearing(kind, length=2 * R * ld, diameter=2 * R, clearance=DELTA,
                            viscosity=ETA, grid=grid, cavitation="reynolds", **kw)


def at(eps, deg):
    p = math.radians(deg)
    return eps * DELTA * math.cos(p), eps * DELTA * math.sin(p), 0.0, 0.0, SPEED


def orders(forces):
    d = [np.linalg.norm(a - b) for a, b in itertools.pairwise(forces)]
    return [math.log2(d[i] / d[i + 1]) for i in range(len(d) - 1)]


def load_attitude(F, ref):
    load = abs(np.linalg.norm(F) - np.linalg.norm(ref)) / np.linalg.norm(ref)
    att = abs(math.degrees(math.atan2(F[0] * ref[1] - F[1] * ref[0], float(F @ ref))))
    return load, att


def test_the_step_faces_make_the_pocket_second_order():
    """The journal towards the pocket at eps 0.3: the film ruptures on the pocket's
    upstream step.  Around the bore only (4 intervals along x on every grid, whose error in x
    is then common and cancels in the differences): the cells-only scheme converges at first
    order or slower (observed 0.1-0.7 from 24 to 384 cells, tending to 1), the one with the
    step faces' pressures as unknowns at the scheme's 2 plus the share of the film's other,
    irregular, end (observed 2.02, 2.42 and 2.37 from 24 to 384 cells; 1.6-2.0 on the
    offset-halves bore and at eps 0.9)."""
    state = at(0.3, 90.0)
    grids = [(48, 4), (96, 4), (192, 4)]
    plain = orders([bearing("pocket", g).force(*state) for g in grids])
    edges = orders([bearing("pocket", g, **EDGES).force(*state) for g in grids])
    assert plain[0] < 1.2
    assert 1.6 < edges[0] < 2.6


def test_a_step_face_is_the_cells_scheme_wherever_its_pressure_is_free():
    """The step faces' pressures as unknowns (``system_sx(faces=True)``) and eliminated (the
    Rayleigh-step flux of the cells-only scheme) are one scheme: with the film on every node
    (the full film, no complementarity) the cells' pressures agree to round-off (the systems'
    condition ~1e4), on the pocket and offset-halves bores, at eps 0.3 and 0.9."""
    sx = [ca.SX.sym(s) for s in ("y", "z", "ydot", "zdot", "speed")]
    for kind in ("pocket", "offset-halves"):
        brg = bearing(kind, (48, 8))
        g, m = brg.film_grid, 4
        pair = [ca.Function("s", sx, list(system_sx(brg.bore, g, R, brg.length, *sx,
                                                    faces=faces))) for faces in (False, True)]
        assert len(step_faces(brg.bore, g)) == 2
        for eps in (0.3, 0.9):
            x = at(eps, 60.0)
            (A0, f0), (A1, f1) = ([v.full() if v.is_dense() else v.sparse() for v in s(*x)]
                                  for s in pair)
            P0 = spla.spsolve(sps.csc_matrix(A0), f0.ravel())
            P1 = spla.spsolve(sps.csc_matrix(A1), f1.ravel())
            assert A1.shape[0] == A0.shape[0] + 2 * m
            assert abs(sps.csc_matrix(A1) - sps.csc_matrix(A1).T).max() == 0.0
            np.testing.assert_allclose(P1[: g.n_theta * m], P0, rtol=0, atol=1e-11 * abs(P0).max())


def test_the_force_is_continuous_where_a_film_end_meets_a_step():
    """Along the journal's directions at eps 0.9 on the offset-halves bore, where film ends
    move onto and off the steps: each of the largest increments of the force between
    neighbouring directions 1 deg apart, bisected ten times, shrinks with the interval (to
    1/1024 of it for a Lipschitz force; asserted below 1/200).  The former one-sided step
    flux, switched on the far cell's state, kept 70 % of it: a jump of 3.5 % of the load."""
    brg = bearing("offset-halves", (48, 8), **EDGES)
    f = brg.jacobian_function

    def force(deg):
        return f(*at(0.9, deg))[0].full().ravel()

    degs = np.arange(-90.0, 91.0, 1.0)
    F = np.array([force(d) for d in degs])
    scale = np.linalg.norm(F, axis=1).mean()
    steps = np.linalg.norm(np.diff(F, axis=0), axis=1)
    for k in np.argsort(steps)[-3:]:
        a, b, fa, fb = degs[k], degs[k + 1], F[k], F[k + 1]
        for _ in range(10):
            mid = 0.5 * (a + b)
            fm = force(mid)
            if np.linalg.norm(fm - fa) > np.linalg.norm(fb - fm):
                b, fb = mid, fm
            else:
                a, fa = mid, fm
        assert np.linalg.norm(fb - fa) < steps[k] / 200.0, (degs[k], steps[k] / scale)


def test_the_axial_error_is_regular_second_order():
    """Along x, at a fixed 96 cells around (their error the same on the three grids): order
    2 within the next term's share (observed 1.85 and 2.00 from 4 intervals next to the
    pocket at eps 0.9, 1.85-2.17 on the cylindrical and offset-halves bores), the ground for
    extrapolating the edge film along x."""
    state = at(0.9, -50.0)
    forces = [bearing("pocket", (96, m), **EDGES).force(*state) for m in (4, 8, 16)]
    assert 1.7 < orders(forces)[0] < 2.3


def test_the_default_and_the_coarser_films_against_the_extrapolated_fine_film():
    """The default film (144 x 8 with 144 x 4 along x and the step faces), the former
    default (48 x 8 with the step faces) and the edge film option (72 x 8 with 72 x 4)
    against the same film on 288 x 24 (with 288 x 12), on the cylindrical bore at eps 0.9
    and the pocket at eps 0.3 with the journal towards it (where the cells-only film errs
    most).  Error model: around the bore second order (its coefficient irregular), so with
    ``d`` the difference of the film on 96 x 24 from the reference, the reference's own
    error is ``d / 8`` and a film on n cells errs by about ``(96 / n)^2 9/8 d``; along x
    the 8 / 4 pair leaves a residual ``a``, the 288 x 8 film's difference from the
    reference (0.025-0.031 % measured).  Asserted within twice that, with the reference's
    error (the default at 0.13-0.15 of its bound, the others at 0.02-0.57), and the default
    within the issue's 0.2 % plus the reference's error (measured 0.030 % and 0.061 %).
    Next to the pocket the former default is at least twice as close as the cells-only
    48 x 8, whose step error is first order (measured 3.7 times), the edge film four times
    (measured 15) and the default twenty times (measured 90)."""
    ss = dict(extrapolation="richardson", lcp_iterations=150, **EDGES)
    for kind, state in (("cylindrical", at(0.9, -50.0)), ("pocket", at(0.3, 90.0))):
        ref = bearing(kind, (288, 24), **ss).force(*state)
        d = load_attitude(bearing(kind, (96, 24), **ss).force(*state), ref)[0]
        a = load_attitude(bearing(kind, (288, 8), **ss).force(*state), ref)[0]
        default = bearing(kind)
        assert (default.grid, default.extrapolation, default.quadrature) == (
            (144, 8), "richardson", "edges")
        edge = bearing(kind, (72, 8), extrapolation="richardson", **EDGES)
        errors = {144: load_attitude(default.force(*state), ref)[0],
                  48: load_attitude(bearing(kind, (48, 8), **EDGES).force(*state), ref)[0],
                  72: load_attitude(edge.force(*state), ref)[0]}
        cells_only, _ = load_attitude(bearing(kind, (48, 8)).force(*state), ref)
        for n, err in errors.items():
            assert err < 2.0 * (((96 / n) ** 2 * 9.0 / 8.0 + 1.0 / 8.0) * d + a)
        assert errors[144] < 2e-3 + d / 8.0
        if kind == "pocket":
            assert errors[48] < 0.5 * cells_only
            assert errors[72] < 0.25 * cells_only
            assert errors[144] < 0.05 * cells_only
