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
along x, meets the issue's 0.2 % on the smooth bores; next to steps and grooves its cells are
graded towards them (``grading=0.5``), which brings its worst error all round the bore from
0.44-1.06 % (uniform cells) to 0.17-0.21 % at the same cost (``benchmarks/bench_finite.py``).
"""

from __future__ import annotations

import itertools
import math

import casadi as ca
import numpy as np
import pytest
import scipy.sparse as sps
import scipy.sparse.linalg as spla

import rotorcas as rc
from rotorcas.bearings import ElrodAdamsFilm
from rotorcas.bearings.reynolds import film_grid, guembel_force_sx, step_faces, system_sx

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


def test_the_graded_grid_keeps_its_faces_on_the_edges_and_refines_by_halving():
    """``grading=0.5``: every clearance jump and groove edge is still a face, the widths sum
    to the circle and run from 1 - 0.5 to 1 + 0.5 times the mean (the sine map's
    ``1 - 0.5 cos(2 pi u)`` at the cells' midpoints, within its curvature's share; a
    groove's own cells uniform), and the
    grid on half the cells has every second face of the finer one (one map, refined), which
    the start from half the cells and the grid-error estimate need; a bore without jumps
    (the lobe joints have none) keeps uniform cells."""
    for kind in ("pocket", "offset-halves", "three-lobe-offset", "axial-groove"):
        brg = bearing(kind, (144, 8), grading=0.5, **EDGES)
        fine, coarse = brg.film_grid, film_grid(brg.bore, 72, 8, 0.5)
        assert fine.graded and coarse.graded
        for edge in brg.bore.edges:  # every step and groove edge on a face, to round-off
            gap = np.abs((fine.faces - edge + math.pi) % (2 * math.pi) - math.pi)
            assert gap.min() < 1e-12
        assert step_faces(brg.bore, fine) == [2 * i + 1 for i in step_faces(brg.bore, coarse)]
        np.testing.assert_allclose(coarse.faces, fine.faces[1::2], rtol=0, atol=1e-12)
        assert math.isclose(float(np.sum(fine.ratios)), 144.0, rel_tol=1e-12)
        assert 0.49 < fine.ratios.min() < 0.55 and 1.45 < fine.ratios.max() <= 1.5
        # the widths vary smoothly between film cells (a groove's, which hold its pressure,
        # are uniform): neighbours within the map's slope over a cell, 0.5 x 2 pi / 48
        land = ~fine.groove & ~np.roll(fine.groove, -1)
        assert np.max(np.abs(np.roll(fine.ratios, -1) - fine.ratios)[land]) < 0.07
        np.testing.assert_allclose(fine.ratios[fine.groove], 1.0, rtol=0, atol=1e-12)
    for kind in ("cylindrical", "three-lobe", "elliptical"):
        brg = bearing(kind, (144, 8), grading=0.5, **EDGES)
        assert not brg.film_grid.graded
        assert bearing(kind).grading == 0.0
    assert bearing("pocket").grading == 0.5 and bearing("pocket", (144, 8)).grading == 0.0


def test_the_graded_film_stays_second_order():
    """On the graded grid the scheme keeps its order where its error is regular (4 axial
    intervals on every grid, so the axial error is common and cancels in the differences):
    observed 1.99 and 1.99 on the offset-halves bore at eps 0.9 (journal at 30 deg), 1.83
    and 1.80 next to a groove edge at eps 0.9 (15 deg), from 72 to 576 cells (uniform: 1.91
    and 1.98, 2.13 and 2.02)."""
    for kind, state in (("offset-halves", at(0.9, 30.0)), ("axial-groove", at(0.9, 15.0))):
        extra = {"supply_pressure": 1e5} if kind == "axial-groove" else {}
        forces = [bearing(kind, (n, 4), grading=0.5, lcp_iterations=150, **EDGES,
                          **extra).force(*state) for n in (72, 144, 288)]
        assert 1.6 < orders(forces)[0] < 2.4, kind


def test_the_graded_default_next_to_steps_and_grooves():
    """Where the uniform default erred most (all round the bore, eps 0.3-0.9, L/D 0.5): the
    journal at the pocket's dam (eps 0.9, 150 deg), towards the pocket (eps 0.3, 135 deg),
    at an offset-halves step (eps 0.9, 30 deg) and at a groove edge (eps 0.9, 15 deg),
    against the graded film on 288 x 16 (extrapolated along x with 288 x 8), whose own
    error, order 2, is about a third of its difference ``d`` from the same film on 144 x 16.
    The default (144 cells; 180 on the grooved bore) within the issue's 0.2 % and 0.1 deg
    plus that (measured 0.157-0.191 % and 0.017-0.084 deg on 144 cells, 0.083 % and 0.013
    deg on 180; d 0.14-0.19 %), and at least twice as close as on as many uniform cells
    where those erred most (measured 6.9, 2.6 and 3.5 times: 1.09 %, 0.44 % and 0.29 %)."""
    ss = dict(extrapolation="richardson", lcp_iterations=150, grading=0.5, **EDGES)
    cases = (("pocket", at(0.9, 150.0), True), ("pocket", at(0.3, 135.0), False),
             ("offset-halves", at(0.9, 30.0), True), ("axial-groove", at(0.9, 15.0), True))
    for kind, state, far in cases:
        extra = {"supply_pressure": 1e5} if kind == "axial-groove" else {}
        ref = bearing(kind, (288, 16), **ss, **extra).force(*state)
        d_load, d_att = load_attitude(bearing(kind, (144, 16), **ss, **extra).force(*state),
                                      ref)
        default = bearing(kind, **extra)
        cells = 180 if kind == "axial-groove" else 144  # the grooved bore's default
        assert (default.grid, default.grading) == ((cells, 8), 0.5)
        load, att = load_attitude(default.force(*state), ref)
        assert load < 2e-3 + d_load / 3.0 and att < 0.1 + d_att / 3.0, kind
        if far:
            uniform = bearing(kind, **extra, grading=0.0)
            assert load < 0.5 * load_attitude(uniform.force(*state), ref)[0], kind


def test_what_grading_refuses():
    with pytest.raises(rc.ModelError, match=r"grading must be a number in \[0, 1\)"):
        bearing("pocket", grading=1.0)
    with pytest.raises(rc.ModelError, match=r"grading must be a number in \[0, 1\)"):
        bearing("pocket", grading=True)
    for cavitation in ("gumbel", "elrod-adams"):
        with pytest.raises(rc.ModelError, match="applies to cavitation='reynolds' only"):
            rc.FiniteBearing("axial-groove", length=0.01, diameter=2 * R, clearance=DELTA,
                             viscosity=ETA, cavitation=cavitation, grading=0.5,
                             supply_pressure=1e5)
    with pytest.raises(rc.ModelError, match=r"grading must be in \[0, 1\)"):
        film_grid(bearing("pocket").bore, 144, 8, -0.1)


def test_the_graded_and_the_uniform_film_tend_to_one_limit():
    """Graded cells change the discretisation, not the equation: with the journal moving
    (wedge and squeeze), the graded film on 288 cells and the uniform one on 1152 (4 axial
    intervals on both, their axial error common) agree within twice the sum of their
    estimated errors, each a third of its difference from the same film on half the cells
    (order 2): measured 2.0-2.5e-4 of the load against bounds of 5.4-6.3e-4 on the pocket,
    offset-halves and grooved bores.  A term that missed its cell's width (the axial term,
    the squeeze source) moved the graded film's limit by 2-50 %."""
    cases = (("pocket", (0.6, 150.0, 0.3)), ("offset-halves", (0.8, 30.0, -0.2)),
             ("axial-groove", (0.7, 15.0, 0.2)))
    for kind, (eps, deg, squeeze) in cases:
        a = math.radians(deg)
        state = (eps * DELTA * math.cos(a), eps * DELTA * math.sin(a),
                 squeeze * DELTA * SPEED * math.cos(a + 1.0), 0.5 * squeeze * DELTA * SPEED,
                 SPEED)
        extra = {"supply_pressure": 1e5} if kind == "axial-groove" else {}

        def force(n, grading, kind=kind, extra=extra, state=state):
            return bearing(kind, (n, 4), grading=grading, lcp_iterations=200, **EDGES,
                           **extra).force(*state)

        g144, g288, u576, u1152 = force(144, 0.5), force(288, 0.5), force(576, 0.0), force(
            1152, 0.0)
        est = (np.linalg.norm(g144 - g288) + np.linalg.norm(u576 - u1152)) / 3.0
        assert np.linalg.norm(g288 - u1152) < 2.0 * est, kind


def test_the_grading_fades_with_a_vanishing_jump():
    """A jump below a tenth of the clearance takes that share of the grading, so the force
    moves continuously with a bore parameter that takes it to zero: a three-lobe bore's
    lobe offset from 0.5 (no jumps: uniform cells) to 0.5 + 1e-7 moves the default film's
    force by no more than on uniform cells (the step faces' own share, 2e-6 of the load at
    eps 0.9) plus round-off; switched on in full it moved it by 0.18 %."""
    state = at(0.9, -50.0)

    def force(offset, **kw):
        return bearing("three-lobe", lobe_offset=offset, **kw).force(*state)

    graded = np.linalg.norm(force(0.5 + 1e-7) - force(0.5))
    uniform = np.linalg.norm(force(0.5 + 1e-7, grading=0.0) - force(0.5, grading=0.0))
    assert bearing("three-lobe", lobe_offset=0.5 + 1e-7).film_grid.ratios.min() > 0.999
    assert graded < 2.0 * uniform + 1e-9 * np.linalg.norm(force(0.5))


def test_the_guembel_and_elrod_adams_films_refuse_graded_cells():
    brg = bearing("pocket")
    graded = film_grid(brg.bore, 144, 8, 0.5)
    y, z = at(0.6, 40.0)[:2]
    with pytest.raises(rc.ModelError, match="the Guembel film takes uniform cells"):
        guembel_force_sx(brg.bore, graded, R, brg.length, ETA, y, z, 0.0, 0.0, SPEED)
    groove = rc.FiniteBearing("axial-groove", length=0.01, diameter=2 * R, clearance=DELTA,
                              viscosity=ETA, cavitation="reynolds", supply_pressure=1e5)
    with pytest.raises(rc.ModelError, match="the Elrod-Adams film takes uniform cells"):
        ElrodAdamsFilm(groove.bore, groove.film_grid, R, groove.length, ETA, 1e5)
