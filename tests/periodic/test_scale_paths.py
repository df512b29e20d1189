"""The paths whose cost follows the bearings agree with the dense paths they replace.

Receptances from one banded LU per harmonic against dense batched solves (1e-10), the
leading Floquet multipliers by Arnoldi on the matrix-free monodromy against the eigenvalues
of the dense monodromy of the same collocation (moduli to 1e-6), the default Craig-Bampton
route on the train against Arnoldi on the full model (1e-6), and the condensed static
Newton against algorithm 2.4a on the full inflated system (1e-10), on the paper's example
and on the benchmark machine (problems/industrial_train.toml, 408 reduced coordinates).
"""

from pathlib import Path

import numpy as np
import pytest

import rotorcas as rc
from rotorcas.dynamics import dynamic_system
from rotorcas.equilibrium.newton import newton_equilibrium
from rotorcas.periodic import floquet_multipliers
from rotorcas.periodic.fourier import dense_receptances, receptances

PROBLEMS = Path(__file__).resolve().parents[2] / "problems"


def _journal_coef(orb):
    return (orb.coefficients @ orb.system.E.T).T


def test_banded_receptances_match_dense_on_both_rotors(paper_film, train_rotor):
    train = dynamic_system(train_rotor, 400.0, "film")
    assert train.n == 408 and paper_film.n < 60
    for system in (paper_film, train):
        for k in (1, 2):
            R, X = receptances(system, system.speed / k, 12, k, banded=True)
            R0, X0 = dense_receptances(system, system.speed / k, 12, k)
            H, H0 = system.E @ R, system.E @ R0
            np.testing.assert_allclose(H, H0, rtol=0, atol=1e-10 * np.abs(H0).max())
            np.testing.assert_allclose(R, R0, rtol=0, atol=1e-10 * np.abs(R0).max())
            np.testing.assert_allclose(X, X0, rtol=0, atol=1e-10 * np.abs(X0).max())


def _compare_multipliers(orb):
    coef = _journal_coef(orb)
    full = floquet_multipliers(orb.system, orb.period, coef, dense=True)
    lead = floquet_multipliers(orb.system, orb.period, coef, dense=False)
    assert lead.size == 12 and full.size == 2 * orb.system.n
    np.testing.assert_allclose(np.abs(lead), np.abs(full[: lead.size]), rtol=0, atol=1e-6)
    # the same complex values, pair by pair (a conjugate pair may come in either order)
    for mu in lead[:6]:
        assert np.min(np.abs(full - mu)) < 1e-6
    return lead, full


def test_arnoldi_multipliers_match_the_dense_monodromy_on_the_paper_example(paper_rotor):
    orb = rc.periodic_orbit(paper_rotor, speed=500.0, floquet=False)
    lead, _ = _compare_multipliers(orb)
    assert abs(lead[0]) < 1.0  # the paper's orbit is stable


def test_arnoldi_multipliers_match_the_dense_monodromy_on_the_train(train_orbit):
    lead, _ = _compare_multipliers(train_orbit)
    assert 0.5 < abs(lead[0]) < 1.0


def test_default_floquet_on_the_train_is_the_reduced_route(train_rotor, train_orbit):
    orb = rc.periodic_orbit(train_rotor, speed=400.0, guess=train_orbit)
    assert orb.floquet_multipliers.size == 12 and orb.stable is True
    assert orb.info["floquet"].startswith("reduced: Craig-Bampton")
    full = floquet_multipliers(orb.system, orb.period, _journal_coef(orb), dense=False)
    np.testing.assert_allclose(np.abs(orb.floquet_multipliers), np.abs(full), rtol=0,
                               atol=1e-6)


@pytest.mark.parametrize("name, speed", [("sarkar2010", 500.0), ("industrial_train", 400.0),
                                         ("misaligned_line", 400.0)])
def test_condensed_static_newton_matches_algorithm_2_4a(name, speed):
    rotor = rc.load_problem(PROBLEMS / f"{name}.toml").rotor
    eq = rc.static(rotor, speed=speed)
    model = rotor.model
    D, lam, _, status, _ = newton_equilibrium(model, speed, model.gravity_load.copy())
    assert status == "converged"
    np.testing.assert_allclose(eq.displacements, D, rtol=0, atol=1e-10 * np.abs(D).max())
    nf = model.fixed.size
    np.testing.assert_allclose(eq.multipliers, lam[nf:], rtol=0,
                               atol=1e-10 * max(np.abs(lam).max(), 1.0))
    warm = rc.static(rotor, speed=speed, warm_start=rc.static(rotor, speed=0.98 * speed))
    np.testing.assert_allclose(warm.displacements, D, rtol=0, atol=1e-10 * np.abs(D).max())


def test_journal_records_of_both_builders_agree_and_round_trip(train_rotor):
    from rotorcas.dynamics.journal import JournalParameters

    eq = rc.static(train_rotor, speed=400.0)
    for b in eq.bearings:
        a = JournalParameters.of_state(b, 400.0)
        c = JournalParameters.of_bearing(b.model, b.y, b.z, 400.0)
        pa, pc = a.pack(), c.pack()
        assert pa.size == JournalParameters.SIZE
        np.testing.assert_allclose(pc, pa, rtol=1e-9, atol=1e-12 * np.abs(pa).max())
        back = JournalParameters.unpack(pa)
        np.testing.assert_array_equal(back.pack(), pa)
        np.testing.assert_array_equal(back.K, b.K)
    system = dynamic_system(train_rotor, 400.0, "film", eq)
    np.testing.assert_allclose(JournalParameters.positions(system.p),
                               np.ravel([(b.y, b.z) for b in eq.bearings]), rtol=0, atol=0)


@pytest.mark.parametrize("name, speed", [("sarkar2010", 500.0), ("industrial_train", 400.0)])
def test_fourier_jacobian_equals_central_differences_of_the_residual(name, speed):
    from rotorcas.periodic.fourier import FourierOperators

    system = dynamic_system(rc.load_problem(PROBLEMS / f"{name}.toml").rotor, speed, "film")
    ops = FourierOperators(system, 1, 8)
    U = 0.8 * ops.U_unb  # a state off the orbit, so every term of the Jacobian matters
    _, J = ops.residual(U)
    rng = np.random.default_rng(6)
    h = 1e-4 * np.abs(U).max()
    for col in rng.choice(U.size, size=8, replace=False):
        dU = np.zeros(U.size)
        dU[col] = h  # sample-major, as R
        step = dU.reshape(ops.N, ops.nb2).T
        fd = (ops.residual(U + step)[0] - ops.residual(U - step)[0]) / (2 * h)
        np.testing.assert_allclose(J[:, col], fd, rtol=0, atol=1e-6 * np.abs(J).max())
