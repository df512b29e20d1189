"""TabulatedBearing: the B-spline table of a finite film against the film itself, its exact
derivatives, and its use in an analysis."""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest

import rotorcas as rc
from rotorcas.bearings import TabulatedBearing

DELTA, SPEED = 30e-6, 500.0


@pytest.fixture(scope="module")
def pair():
    fin = rc.FiniteBearing("cylindrical", length=0.02, diameter=0.02, clearance=DELTA,
                           viscosity=0.03, grid=(24, 4))
    return fin, TabulatedBearing(fin, n_eps=60, n_alpha=72)


def test_table_matches_the_film_anywhere(pair):
    """Random positions and velocities: the error relative to the force scale at that
    eccentricity (r max_alpha |G|) is below 2e-3 (measured 7.4e-4 on a 48 x 8 film)."""
    fin, tab = pair
    # measured: 1.3e-3 at the cell midpoints (8.8e-4 on a 48 x 8 film)
    assert tab.interpolation_error() < 2e-3
    rng = np.random.default_rng(7)
    alphas = np.linspace(-math.pi, math.pi, 73)
    for _ in range(25):
        e, g = rng.uniform(0.05, 0.9), rng.uniform(-math.pi, math.pi)
        yd, zd = rng.normal(size=2) * 0.3 * DELTA * SPEED
        y, z = e * DELTA * math.cos(g), e * DELTA * math.sin(g)
        F_tab = tab.function(y, z, yd, zd, SPEED).full().ravel()
        F_fin = fin.function(y, z, yd, zd, SPEED).full().ravel()
        eps_dot = (y * yd + z * zd) / (e * DELTA**2)
        w = SPEED - 2 * (y * zd - z * yd) / (e * DELTA) ** 2
        scale = math.hypot(e * w, eps_dot) * np.abs(tab.sample(np.array([e]), alphas)).max()
        assert np.linalg.norm(F_tab - F_fin) < 2e-3 * scale


def test_table_derivatives_are_exact(pair):
    _, tab = pair
    x = np.array([0.5 * DELTA, -0.4 * DELTA, 0.2 * DELTA * SPEED, 0.1 * DELTA * SPEED])
    scale = np.array([DELTA, DELTA, DELTA * SPEED, DELTA * SPEED])
    F, J = (m.full() for m in tab.jacobian_function(*x, SPEED))
    for k in range(4):
        dx = np.zeros(4)
        dx[k] = 1e-6 * scale[k]
        fd = (tab.function(*(x + dx), SPEED) - tab.function(*(x - dx), SPEED)).full() / (2 * dx[k])
        np.testing.assert_allclose(J[:, k] * scale[k], fd.ravel() * scale[k],
                                   atol=1e-7 * np.abs(F).max())
    assert all(np.all(np.isfinite(h.full())) for h in tab.hessian_function(*x, SPEED))


def test_table_in_the_static_analysis(pair):
    fin, tab = pair
    a = fin.equilibrium((0.0, -600.0), SPEED)
    b = tab.equilibrium((0.0, -600.0), SPEED)
    np.testing.assert_allclose([b.y, b.z], [a.y, a.z], atol=2e-3 * DELTA)
    assert isinstance(tab, rc.bearings.FilmModel)


def test_table_needs_a_cylindrical_bore():
    pocket = rc.FiniteBearing("pocket", length=0.02, diameter=0.02, clearance=DELTA,
                              viscosity=0.03, grid=(24, 4))
    with pytest.raises(rc.ModelError, match="cylindrical"):
        TabulatedBearing(pocket)
    with pytest.raises(rc.ModelError, match="n_alpha"):
        TabulatedBearing(rc.ShortBearing("cylindrical", length=0.01, diameter=0.02,
                                         clearance=DELTA, viscosity=0.03), n_alpha=4)


@pytest.fixture(scope="module")
def short_pair():
    sb = rc.ShortBearing("cylindrical", length=0.01, diameter=0.02, clearance=DELTA,
                         viscosity=0.03)
    return sb, TabulatedBearing(sb)


def _scale(tab, e, y, z, yd, zd, speed):
    """The table's force scale at a state: source amplitude s times max |G| at that eps."""
    er = np.array([y, z]) / math.hypot(y, z) if e > 0 else np.array([1.0, 0.0])
    v_r, v_t = er @ [yd, zd], np.array([-er[1], er[0]]) @ [yd, zd]
    s = math.hypot(e * speed - 2 * v_t / DELTA, v_r / DELTA)
    return s * np.abs(tab.sample(np.array([e]), np.linspace(-math.pi, math.pi, 73))).max()


def test_table_at_the_centre_and_near_it(short_pair):
    """At eps = 0 the short bearing's force is exactly -2 c0 v (the squeeze film, c0 =
    pi R eta L^3 / (4 delta^3)), and zero at rest; near the centre it is the base's.  The
    tolerance is twice the measured interpolation error of the table times the force scale
    (the spline is exact at its nodes, eps = 0 being one of them, and off them errs by at most
    the cell-midpoint error)."""
    sb, tab = short_pair
    err = tab.interpolation_error()
    assert err < 5e-4  # measured 1.6e-4 on the 60 x 72 table of the short bearing
    np.testing.assert_array_equal(tab.function(0.0, 0.0, 0.0, 0.0, SPEED).full().ravel(), 0.0)
    c0 = math.pi * sb.radius * sb.viscosity * sb.length**3 / (4 * DELTA**3)
    rng = np.random.default_rng(3)
    for _ in range(5):
        v = rng.normal(size=2) * 0.3 * DELTA * SPEED
        F = tab.force(0.0, 0.0, *v, SPEED)
        np.testing.assert_allclose(F, -2 * c0 * v, atol=2 * err * _scale(tab, 0, 0, 0, *v, SPEED))
    for e in (1e-9, 1e-6, 1e-3, 0.02):
        g = rng.uniform(-math.pi, math.pi)
        y, z = e * DELTA * math.cos(g), e * DELTA * math.sin(g)
        for v in (np.zeros(2), rng.normal(size=2) * 0.3 * DELTA * SPEED):
            F_tab, F_sb = tab.force(y, z, *v, SPEED), sb.force(y, z, *v, SPEED)
            assert np.all(np.isfinite(tab.jacobian_function(y, z, *v, SPEED)[1].full()))
            np.testing.assert_allclose(F_tab, F_sb, atol=2 * err * _scale(tab, e, y, z, *v, SPEED))
    # at the centre at rest: the limit stiffness K = Omega c0 [[0, 1], [-1, 0]], C = 2 c0 I
    co = tab.coefficients(0.0, 0.0, SPEED)
    np.testing.assert_allclose(co.K, SPEED * c0 * np.array([[0, 1], [-1, 0]]),
                               atol=2 * err * SPEED * c0)
    np.testing.assert_allclose(co.C, 2 * c0 * np.eye(2), atol=2 * err * 2 * c0)
    assert np.all(np.isfinite(tab.jacobian_function(0.0, 0.0, 0.0, 0.0, SPEED)[1].full()))
    assert np.all(np.isfinite(tab.jacobian_function(0.0, 0.0, 1e-3, 0.0, SPEED)[1].full()))


def test_finite_table_at_the_centre(pair):
    """The finite film's table at the centre against the finite film (tolerance as above)."""
    fin, tab = pair
    err = tab.interpolation_error()
    for y, z, v in ((0.0, 0.0, (1e-3, -2e-3)), (1e-6 * DELTA, 0.0, (0.0, 0.0)),
                    (0.0, 1e-3 * DELTA, (2e-3, 1e-3))):
        np.testing.assert_allclose(tab.force(y, z, *v, SPEED), fin.force(y, z, *v, SPEED),
                                   atol=2 * err * _scale(tab, math.hypot(y, z) / DELTA, y, z,
                                                         *v, SPEED))


def test_beyond_the_table_is_refused_or_exact(short_pair):
    """Beyond eps_max the spline alone would give exactly zero: "refuse" gives NaN in the
    compiled function and a ModelError from force/coefficients, "base" the base's force."""
    sb, tab = short_pair
    y, z = 0.99 * DELTA * math.cos(1.0), 0.99 * DELTA * math.sin(1.0)
    assert np.all(np.isnan(tab.function(y, z, 1e-3, 0.0, SPEED).full()))
    with pytest.raises(rc.ModelError, match=r"eccentricity ratio 0\.99.*beyond='base'"):
        tab.force(y, z, 1e-3, 0.0, SPEED)
    with pytest.raises(rc.ModelError, match="eps_max"):
        tab.coefficients(y, z, SPEED)
    exact = dataclasses.replace(tab, beyond="base")  # the same table, not sampled again
    for e in (0.981, 0.99, 0.999):
        y, z = e * DELTA * math.cos(1.0), e * DELTA * math.sin(1.0)
        np.testing.assert_allclose(exact.force(y, z, 1e-3, 0.0, SPEED),
                                   sb.force(y, z, 1e-3, 0.0, SPEED), rtol=1e-13)
    # inside the table both variants are the same spline
    y, z = 0.5 * DELTA, 0.1 * DELTA
    np.testing.assert_array_equal(exact.force(y, z, 1e-3, 0.0, SPEED),
                                  tab.force(y, z, 1e-3, 0.0, SPEED))
    with pytest.raises(rc.ModelError, match="beyond"):
        TabulatedBearing(sb, beyond="zero")
    with pytest.raises(rc.ModelError, match="eps_min"):
        TabulatedBearing(sb, eps_min=-0.1)
