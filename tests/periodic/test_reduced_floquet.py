"""The Craig-Bampton route to the leading Floquet multipliers (rotorcas.periodic.reduced).

Its error is measured against the full model's multipliers: the matrix-free Arnoldi route on
the benchmark machine (408 reduced coordinates) and the dense monodromy on the paper's example
(leading moduli to 1e-6; measured 6e-8 and 2e-8).  With every interior mode kept the
reduction is a change of coordinates, so its multipliers then equal the full model's to
rounding.  The error check grows a basis that is too small; the guards send the decision to
the full model near the unit circle, when the lifted leading vector is not one of the full
model's, for Legendre points and when the interior is not supported.
"""

from dataclasses import replace

import numpy as np
import pytest

import rotorcas as rc
from rotorcas.dynamics.reduction import fixed_interface_basis
from rotorcas.errors import ModelError
from rotorcas.periodic import floquet_multipliers
from rotorcas.periodic import reduced as red


def _coef(orb):
    return (orb.coefficients @ orb.system.E.T).T


def _agree(mu, ref, tol):
    np.testing.assert_allclose(np.abs(mu), np.abs(ref[: mu.size]), rtol=0, atol=tol)
    for m in mu:  # the same complex values (a conjugate pair may come in either order)
        assert np.min(np.abs(ref - m)) < tol


def test_reduced_route_matches_arnoldi_on_the_full_train(train_orbit):
    orb = train_orbit
    route: dict[str, str] = {}
    mu = floquet_multipliers(orb.system, orb.period, _coef(orb), route=route)
    assert route["floquet"].startswith("reduced: Craig-Bampton: 12 journal DOFs")
    assert "of 408 DOFs" in route["floquet"]
    ref = floquet_multipliers(orb.system, orb.period, _coef(orb), dense=False)
    assert mu.size == ref.size == 12
    _agree(mu, ref, 1e-6)


def test_reduced_route_matches_the_dense_monodromy_on_the_paper_example(paper_rotor):
    orb = rc.periodic_orbit(paper_rotor, speed=500.0, floquet=False)
    mu = floquet_multipliers(orb.system, orb.period, _coef(orb), reduced=True)
    ref = floquet_multipliers(orb.system, orb.period, _coef(orb), dense=True)
    assert mu.size == 12
    _agree(mu, ref, 1e-6)


def test_every_interior_mode_kept_is_a_change_of_coordinates(paper_rotor):
    orb = rc.periodic_orbit(paper_rotor, speed=500.0, floquet=False)
    system, (coef, T) = orb.system, (_coef(orb), orb.period)
    full, basis = red.reduced_system(system, modes=system.n)
    assert full.n == system.n and np.linalg.matrix_rank(basis.Psi) == system.n
    mu = floquet_multipliers(full, T, coef, dense=True)
    ref = floquet_multipliers(system, T, coef, dense=True)
    np.testing.assert_allclose(mu, ref, rtol=0, atol=1e-10)


def test_basis_keeps_the_journals_and_is_mass_orthonormal_inside(train_orbit):
    system = train_orbit.system
    basis = fixed_interface_basis(system, 3e4)
    Psi, nb, m = basis.Psi, system.E.shape[0], basis.modes
    np.testing.assert_array_equal(system.E @ Psi,
                                  np.eye(nb, Psi.shape[1]))  # journal rows [I 0 0]
    Mr = Psi.T @ system.M @ Psi
    inner = Mr[nb:, nb:]  # fixed-interface modes and residual vectors: M-orthonormal
    np.testing.assert_allclose(inner, np.eye(inner.shape[0]), rtol=0, atol=1e-9)
    Kr = Psi.T @ system.K @ Psi
    w2 = np.diag(Kr)[nb : nb + m]
    np.testing.assert_allclose(np.sqrt(w2), basis.frequencies, rtol=1e-9)
    assert basis.frequencies[-1] < 3e4 and basis.residual == nb
    # the interior problem is solved once per model: a second call reuses it
    assert fixed_interface_basis(system, 3e4).Psi is Psi


def test_another_interior_stiffness_gets_its_own_basis(train_orbit):
    system = train_orbit.system
    Psi = fixed_interface_basis(system, 3e4).Psi
    stiffer = replace(system, K=system.K * 1.5)
    P2 = fixed_interface_basis(stiffer, 3e4)
    assert P2.Psi is not Psi
    np.testing.assert_allclose(P2.frequencies[:5],
                               np.sqrt(1.5) * fixed_interface_basis(system, 3e4).frequencies[:5],
                               rtol=1e-9)


def test_near_the_unit_circle_the_full_model_decides(train_orbit, monkeypatch):
    orb = train_orbit
    monkeypatch.setattr(red, "NEAR_BOUNDARY", 1.0)  # every orbit is "near"
    route: dict[str, str] = {}
    mu = floquet_multipliers(orb.system, orb.period, _coef(orb), route=route)
    assert route["floquet"] == "arnoldi on the full model"
    ref = floquet_multipliers(orb.system, orb.period, _coef(orb), dense=False)
    np.testing.assert_array_equal(mu, ref)
    with pytest.raises(ModelError, match="cannot serve"):
        floquet_multipliers(orb.system, orb.period, _coef(orb), reduced=True)


def test_the_band_of_the_least_damped_modes_matches_the_full_model(paper_film):
    # independent: the damped eigenvalues of the full first-order system
    # (the pencil of the first-order system in (q, v), no inverse mass matrix)
    import scipy.linalg as sla

    system = paper_film
    n = system.n
    A = np.block([[np.zeros((n, n)), np.eye(n)], [-system.K, -system.D]])
    B = np.block([[np.eye(n), np.zeros((n, n))], [np.zeros((n, n)), system.M]])
    lam = sla.eigvals(A, B)
    full = np.abs(lam[np.argsort(-lam.real)][:24].imag).max()
    assert red.band_frequency(system, 12) == pytest.approx(full, rel=1e-8)  # 3e-9 measured
    small, _ = red.reduced_system(system, modes=16)
    assert red.band_frequency(small, 12) == pytest.approx(full, rel=1e-3)


def test_a_reduction_that_misses_the_floquet_vector_goes_to_the_full_model(train_orbit,
                                                                           monkeypatch):
    orb = train_orbit
    # no fixed-interface mode: the leading moduli are then off by 1e-2 and the lifted
    # leading vector's residual on the full monodromy is above 1e-3
    monkeypatch.setattr(red, "CUTOFF", 0.0)
    monkeypatch.setattr(red, "MIN_MODES", 0)
    route: dict[str, str] = {}
    mu = floquet_multipliers(orb.system, orb.period, _coef(orb), route=route)
    assert route["floquet"] == "arnoldi on the full model"
    ref = floquet_multipliers(orb.system, orb.period, _coef(orb), dense=False)
    np.testing.assert_array_equal(mu, ref)


@pytest.mark.parametrize("speed", [60.0, 150.0])
def test_the_reduced_route_at_low_speeds(train_rotor, speed):
    # a slow orbit has few harmonics: its least-damped modes, not its harmonics, set the band
    orb = rc.periodic_orbit(train_rotor, speed=speed, floquet=False)
    route: dict[str, str] = {}
    mu = floquet_multipliers(orb.system, orb.period, _coef(orb), route=route)
    assert route["floquet"].startswith("reduced: ")
    assert int(route["floquet"].split("+ ")[1].split(" fixed")[0]) >= 40
    ref = floquet_multipliers(orb.system, orb.period, _coef(orb), dense=False)
    np.testing.assert_allclose(np.abs(mu), np.abs(ref), rtol=0, atol=1e-6)


def test_legendre_points_take_the_full_route(train_orbit):
    from rotorcas.periodic import CollocationScheme

    orb = train_orbit
    route: dict[str, str] = {}
    scheme = CollocationScheme(16, 4, "legendre")
    mu = floquet_multipliers(orb.system, orb.period, _coef(orb), scheme, route=route)
    assert route["floquet"] == "arnoldi on the full model" and mu.size == 12


def test_the_sparse_monodromy_products_with_and_without_the_formed_blocks_agree(train_orbit):
    from rotorcas.periodic.collocation import butcher_nodes
    from rotorcas.periodic.first_order import journal_jacobians
    from rotorcas.periodic.floquet import SparseMonodromy
    from rotorcas.periodic.multipliers import FLOQUET, journal_states

    orb = train_orbit
    h = orb.period / FLOQUET.intervals
    c = butcher_nodes(FLOQUET)
    tau = (h * np.arange(FLOQUET.intervals)[:, None] + c[None, :] * h).ravel()
    Y = journal_states(_coef(orb), 2 * np.pi / orb.period, tau)
    op = SparseMonodromy(orb.system, orb.period, FLOQUET,
                         journal_jacobians(orb.system, Y, FLOQUET.intervals, c.size))
    x = np.random.default_rng(3).standard_normal((2 * orb.system.n, 2))
    first = op.apply(x)  # the first two products solve the small systems interval by interval
    op.apply(x)
    third = op.apply(x)  # from the third on, the formed W_k
    np.testing.assert_allclose(third, first, rtol=0, atol=1e-10 * np.abs(first).max())


def test_an_unsupported_interior_goes_to_the_full_model(train_orbit):
    orb = train_orbit
    system = orb.system
    cols = system.journal_columns
    inner = np.setdiff1d(np.arange(system.n), cols)
    K = system.K.copy()
    K[np.ix_(inner, inner)] = 0.0  # the interior of the line loses its stiffness
    K[np.ix_(inner, cols)] = K[np.ix_(cols, inner)] = 0.0
    floppy = replace(system, K=K)
    with pytest.raises(ModelError, match="rigid-body mode"):
        fixed_interface_basis(floppy, 3e4)
    assert red.reduced_multipliers(floppy, orb.period, rc.periodic.FLOQUET,
                                   np.zeros((16, 6, 12, 24)), 12, 12) is None


def test_periodic_orbit_reports_its_floquet_route(train_rotor, train_orbit, paper_rotor):
    orb = rc.periodic_orbit(paper_rotor, speed=500.0)
    assert orb.info["floquet"] == "dense monodromy"
    orb = rc.periodic_orbit(train_rotor, speed=400.0, guess=train_orbit)
    assert orb.info["floquet"].startswith("reduced: ")
    assert orb.stable is True and orb.floquet_multipliers.size == 12


def test_a_nearly_rigid_interior_is_refused(train_orbit):
    # the lowest fixed-interface mode deflated to 1e-12 of its frequency: numerically rigid
    from rotorcas.dynamics.reduction import fixed_interface_basis as basis_of

    system = train_orbit.system
    b = basis_of(system, 0.0, modes=1)
    cols = system.journal_columns
    inner = np.setdiff1d(np.arange(system.n), cols)
    phi = b.Psi[inner, cols.size]
    Mphi = system.M[np.ix_(inner, inner)] @ phi
    K = system.K.copy()
    K[np.ix_(inner, inner)] -= (1 - 1e-24) * b.frequencies[0] ** 2 * np.outer(Mphi, Mphi)
    with pytest.raises(ModelError, match="rigid-body"):
        basis_of(replace(system, K=K), 3e4)


def test_a_basis_over_the_mode_budget_goes_to_the_full_model(train_orbit, monkeypatch):
    orb = train_orbit
    monkeypatch.setattr(red, "MAX_MODES", 20)  # the train at 400 rad/s needs 58
    route: dict[str, str] = {}
    mu = floquet_multipliers(orb.system, orb.period, _coef(orb), route=route)
    assert route["floquet"] == "arnoldi on the full model"
    np.testing.assert_array_equal(
        mu, floquet_multipliers(orb.system, orb.period, _coef(orb), dense=False))
