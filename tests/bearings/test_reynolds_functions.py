"""The Swift-Stieber film's compiled functions (rotorcas.bearings.reynolds.reynolds_functions):
the custom Jacobian of the force against central differences of the same force, the
force-and-Jacobian function against the force and its custom Jacobian, and the nested start
(the active set prolonged from half the axial intervals) against the Guembel start, which
the complementarity problem's uniqueness says must give the same film; the same for the start
from half the cells around the bore (issue 25)."""

from __future__ import annotations

import math

import casadi as ca
import numpy as np
import pytest

import rotorcas as rc
from rotorcas.bearings.reynolds import (
    film_grid,
    prolong_along_x,
    prolong_around,
    reynolds_functions,
    step_faces,
)

DELTA, SPEED = 30e-6, 500.0


def bearing(kind, grid, **kw):
    extra = {"supply_pressure": 1e5} if kind == "axial-groove" else {}
    return rc.FiniteBearing(kind, length=0.01, diameter=0.02, clearance=DELTA, viscosity=0.03,
                            grid=grid, cavitation="reynolds", quadrature="edges", **extra, **kw)


def state(eps, deg, squeeze=0.0):
    a = math.radians(deg)
    return (eps * DELTA * math.cos(a), eps * DELTA * math.sin(a),
            squeeze * DELTA * SPEED * math.cos(a + 1.0), 0.5 * squeeze * DELTA * SPEED, SPEED)


def films(brg, grid, iterations, nested=None):
    return reynolds_functions(brg.bore, film_grid(brg.bore, *grid, brg.grading), brg.radius,
                              brg.length, brg.viscosity, iterations, brg.supply, True, nested)


def assert_settles_sooner_on_the_same_film(nested, plain, exact, s, start):
    """``nested`` (started from ``start``) settles within the bound at which ``plain`` (the
    Guembel start, the same bound) has not, on the active set and pressures (cells and step
    faces) of ``exact`` (the Guembel start with a bound it settles in), bit for bit."""
    _, _, changes, violation = nested.state(*s, start)
    assert float(changes) == 0 and float(violation) < 1e-9
    assert float(plain.state(*s)[2]) > 0  # the Guembel start needs more updates
    assert float(exact.state(*s)[2]) == 0
    np.testing.assert_array_equal(np.asarray(nested.active(*s, start)),
                                  np.asarray(exact.active(*s)))
    for a, b in zip(nested.state(*s, start)[:2], exact.state(*s)[:2], strict=True):
        np.testing.assert_array_equal(np.asarray(a), np.asarray(b))


def test_prolong_along_x_takes_every_second_node_and_either_neighbour_between():
    # two rows (theta cells) of two coarse nodes each, the end's first: (1, 0) and (0, 1)
    fine = np.asarray(prolong_along_x(ca.DM([1, 0, 0, 1]), 4)).ravel()
    np.testing.assert_array_equal(fine, [1, 1, 1, 0, 0, 0, 1, 1])
    with pytest.raises(rc.ModelError, match="even number of axial nodes"):
        prolong_along_x(ca.DM([1, 0, 1]), 3)


def test_prolong_around_gives_each_fine_cell_its_coarse_cell_and_each_face_its_own():
    # two coarse cells and one step face, two axial nodes per row: rows (1, 0), (0, 1), (1, 1)
    fine = np.asarray(prolong_around(ca.DM([1, 0, 0, 1, 1, 1]), 4, 1, 2)).ravel()
    np.testing.assert_array_equal(fine, [1, 0, 1, 0, 0, 1, 0, 1, 1, 1])
    with pytest.raises(rc.ModelError, match="even number of cells"):
        prolong_around(ca.DM([1, 0, 1]), 3, 0, 1)


@pytest.mark.parametrize(("kind", "s"), [("pocket", state(0.6, 20.0, 0.2)),
                                         ("three-lobe", state(0.9, -70.0)),
                                         ("axial-groove", state(0.8, -40.0, -0.1))])
def test_the_custom_jacobian_is_the_derivative_of_the_force_on_its_active_set(kind, s):
    brg = bearing(kind, (36, 8))
    film = films(brg, (36, 8), 16)
    mask = film.active(*s)
    F = np.asarray(film.force(*s, mask)).ravel()
    x = ca.MX.sym("x", 5)
    J = ca.Function("J", [x], [ca.jacobian(film.force(*ca.vertsplit(x), mask), x)])
    J = np.asarray(J(ca.DM(s)))
    F2, J2 = (np.asarray(v) for v in film.force_jacobian(*s, mask))
    np.testing.assert_allclose(F2.ravel(), F, rtol=1e-12, atol=1e-12 * np.abs(F).max())
    np.testing.assert_allclose(J2, J[:, :4], rtol=1e-12, atol=1e-12 * np.abs(J).max())
    # central differences at the fixed active set (a rational function of the state there):
    # truncation (step / scale)^2 ~ 1e-10 and round-off 1e-16 / 1e-5 of the force
    scale = np.array([DELTA, DELTA, DELTA * SPEED, DELTA * SPEED, SPEED])
    for k in range(5):
        h = np.zeros(5)
        h[k] = 1e-5 * scale[k]
        fd = (np.asarray(film.force(*(np.array(s) + h), mask)).ravel()
              - np.asarray(film.force(*(np.array(s) - h), mask)).ravel()) / (2 * h[k])
        np.testing.assert_allclose(J[:, k] * scale[k], fd * scale[k], rtol=0,
                                   atol=1e-7 * np.abs(F).max())


@pytest.mark.parametrize(("kind", "s"), [("pocket", state(0.9, -70.0)),
                                         ("three-lobe", state(0.6, 0.0, 0.2))])
def test_the_nested_start_settles_in_fewer_updates_on_the_same_film(kind, s):
    brg = bearing(kind, (144, 8))
    half = films(brg, (144, 4), 48)
    start = half.active(*s)
    assert_settles_sooner_on_the_same_film(
        films(brg, (144, 8), 5, "x"), films(brg, (144, 8), 5), films(brg, (144, 8), 48), s,
        start)


@pytest.mark.parametrize(("kind", "s", "grading"), [("pocket", state(0.9, 40.0), 0.0),
                                                    ("pocket", state(0.9, 150.0), 0.5),
                                                    ("offset-halves", state(0.6, -50.0, 0.2),
                                                     0.0),
                                                    ("axial-groove", state(0.9, 15.0), 0.5),
                                                    ("cylindrical", state(0.3, -70.0), 0.0)])
def test_the_start_from_half_the_cells_settles_in_fewer_updates_on_the_same_film(kind, s,
                                                                                 grading):
    """Uniform cells and cells graded towards the steps and grooves (the half grid the same
    map on every second face)."""
    brg = bearing(kind, (144, 4), grading=grading)
    coarse = films(brg, (72, 4), 48)
    assert len(step_faces(brg.bore, film_grid(brg.bore, 72, 4))) == len(
        step_faces(brg.bore, brg.film_grid))  # the same step faces on both grids
    start = coarse.active(*s)
    assert float(coarse.state(*s)[2]) == 0  # the start itself settled
    assert_settles_sooner_on_the_same_film(
        films(brg, (144, 4), 3, "theta"), films(brg, (144, 4), 3), films(brg, (144, 4), 48), s,
        start)


def test_the_extrapolated_film_with_its_nested_start_has_its_exact_jacobian():
    brg = bearing("offset-halves", (48, 8), extrapolation="richardson")
    s = state(0.7, 35.0, 0.15)
    F, J = (np.asarray(v) for v in brg.jacobian_function(*s))
    np.testing.assert_allclose(F.ravel(), brg.force(*s), rtol=1e-12)
    scale = np.array([DELTA, DELTA, DELTA * SPEED, DELTA * SPEED])
    for k in range(4):  # steps small enough to keep the active sets (brg.force checks
        # that they settled; a set that changed would show as a jump of the difference)
        h = np.zeros(5)
        h[k] = 1e-6 * scale[k]
        fd = (brg.force(*(np.array(s) + h)) - brg.force(*(np.array(s) - h))) / (2 * h[k])
        np.testing.assert_allclose(J[:, k] * scale[k], fd * scale[k], rtol=0,
                                   atol=1e-7 * np.abs(F).max())
