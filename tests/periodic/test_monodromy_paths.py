"""The monodromy assembled in second-order form equals a textbook Radau IIA monodromy.

The reference collocates the variational equation interval by interval as the textbook
states it, with no eigendecomposition of the Butcher matrix, no condensation on the journals
and no inverse mass matrix: the stage equations

    Q_i = q + h sum_j a_ij V_j,    M V_i = M v + h sum_j a_ij (-K Q_j - D V_j + E^T f_j),
    f_j = J_u,j E Q_j + J_v,j E V_j,

one dense solve of size 2 n d per interval, and the end of the interval is the last stage
(Radau IIA is stiffly accurate).  :class:`RadauMonodromy` must give the same product, and
the first-order :class:`IntervalOperators` (through M^-1) the same multipliers.
"""

import numpy as np
import pytest

import rotorcas as rc
from rotorcas.dynamics import dynamic_system
from rotorcas.periodic import FLOQUET, CollocationScheme, floquet_multipliers
from rotorcas.periodic.collocation import IntervalOperators, butcher
from rotorcas.periodic.first_order import journal_jacobians
from rotorcas.periodic.monodromy import RadauMonodromy
from rotorcas.periodic.multipliers import journal_states

from .conftest import PROBLEMS


def textbook_monodromy(system, period, scheme, Jf):
    c, a, _ = butcher(scheme.degree, "radau")
    N, d, n = scheme.intervals, c.size, system.n
    h = period / N
    M, D, K, E = system.M, system.D, system.K, system.E
    nb2 = E.shape[0]
    mono = np.eye(2 * n)
    for k in range(N):
        # unknowns (Q_1..Q_d, V_1..V_d); right-hand side for the start (q, v) = identity
        A = np.zeros((2 * n * d, 2 * n * d))
        B = np.zeros((2 * n * d, 2 * n))
        for i in range(d):
            qi, vi = slice(i * n, (i + 1) * n), slice((d + i) * n, (d + i + 1) * n)
            A[qi, qi] += np.eye(n)
            A[vi, vi] += M
            B[qi, :n] = np.eye(n)
            B[vi, n:] = M
            for j in range(d):
                qj, vj = slice(j * n, (j + 1) * n), slice((d + j) * n, (d + j + 1) * n)
                Ju, Jv = Jf[k, j][:, :nb2], Jf[k, j][:, nb2:]
                A[qi, vj] -= h * a[i, j] * np.eye(n)
                A[vi, qj] += h * a[i, j] * (K - E.T @ Ju @ E)
                A[vi, vj] += h * a[i, j] * (D - E.T @ Jv @ E)
        X = np.linalg.solve(A, B)
        last = d - 1
        G = np.vstack([X[last * n : (last + 1) * n], X[(d + last) * n : (d + last + 1) * n]])
        mono = G @ mono
    return mono


def _orbit_jacobians(rotor, speed, scheme):
    system = dynamic_system(rotor, speed, "film")
    orb = rc.periodic_orbit(system, floquet=False)
    t = (orb.period / scheme.intervals) * (
        np.arange(scheme.intervals)[:, None] + butcher(scheme.degree, "radau")[0][None, :])
    Y = np.hstack([orb.q(t.ravel()) @ system.E.T, orb.qdot(t.ravel()) @ system.E.T])
    return system, orb, journal_jacobians(system, Y, scheme.intervals, scheme.degree)


@pytest.mark.parametrize("name, speed", [("sarkar2010", 500.0), ("jeffcott", 809.0)])
def test_second_order_monodromy_equals_the_textbook_collocation(name, speed):
    rotor = rc.load_problem(PROBLEMS / f"{name}.toml").rotor
    scheme = CollocationScheme(6, 4, "radau")  # small enough for the 2nd x 2nd reference
    system, orb, Jf = _orbit_jacobians(rotor, speed, scheme)
    ref = textbook_monodromy(system, orb.period, scheme, Jf)
    got = RadauMonodromy(system, orb.period, scheme).monodromy(Jf)
    scale = np.abs(ref).max()
    np.testing.assert_allclose(got, ref, rtol=0, atol=1e-10 * scale)
    mu_ref = np.sort(np.abs(np.linalg.eigvals(ref)))[::-1][:12]
    mu = np.sort(np.abs(np.linalg.eigvals(got)))[::-1][:12]
    np.testing.assert_allclose(mu, mu_ref, rtol=0, atol=1e-11)
    # the first-order operators (through M^-1) agree on the multipliers
    first = IntervalOperators(system, orb.period, scheme).monodromy(Jf)
    mu_first = np.sort(np.abs(np.linalg.eigvals(first)))[::-1][:12]
    np.testing.assert_allclose(mu_first, mu_ref, rtol=0, atol=1e-10)


def test_default_floquet_multipliers_match_the_first_order_operators(paper_rotor):
    orb = rc.periodic_orbit(paper_rotor, speed=500.0)
    system = orb.system
    coef = (orb.coefficients @ system.E.T).T
    ops = IntervalOperators(system, orb.period, FLOQUET)
    Y = journal_states(coef, system.speed, ops.tau)
    Jf = journal_jacobians(system, Y, ops.N, ops.d)
    mu_first = np.linalg.eigvals(ops.monodromy(Jf))
    mu_first = mu_first[np.argsort(-np.abs(mu_first))]
    np.testing.assert_allclose(np.abs(orb.floquet_multipliers[:12]), np.abs(mu_first[:12]),
                               rtol=0, atol=1e-9)
    # Legendre points still take the first-order route
    leg = floquet_multipliers(system, orb.period, coef, CollocationScheme(16, 6, "legendre"))
    np.testing.assert_allclose(np.abs(leg[:6]), np.abs(mu_first[:6]), rtol=0, atol=1e-7)


@pytest.mark.parametrize("name, speed", [("sarkar2010", 500.0), ("sarkar2010", 300.0),
                                         ("jeffcott", 809.0)])
def test_jacobians_interpolated_from_the_fourier_samples_give_the_same_multipliers(name,
                                                                                   speed):
    from rotorcas.periodic.multipliers import interpolated_jacobians

    rotor = rc.load_problem(PROBLEMS / f"{name}.toml").rotor
    orb = rc.periodic_orbit(rotor, speed=speed)  # the default: interpolated where smooth
    system = orb.system
    coef = (orb.coefficients @ system.E.T).T
    evaluated = floquet_multipliers(system, orb.period, coef)
    np.testing.assert_allclose(orb.floquet_multipliers, evaluated, rtol=0, atol=1e-11)
    # the interpolation itself: against the kernel at the collocation points
    H = orb.info["harmonics"]
    t = orb.period * np.arange(2 * H + 1) / (2 * H + 1)
    Ys = np.hstack([orb.q(t) @ system.E.T, orb.qdot(t) @ system.E.T])
    samples = journal_jacobians(system, Ys, t.size, 1)[:, 0]
    ops = RadauMonodromy(system, orb.period, FLOQUET)
    got = interpolated_jacobians(samples, system.speed, ops.tau, FLOQUET)
    Y = np.hstack([orb.q(ops.tau) @ system.E.T, orb.qdot(ops.tau) @ system.E.T])
    ref = journal_jacobians(system, Y, ops.N, ops.d)
    assert got is not None
    np.testing.assert_allclose(got, ref, rtol=0, atol=1e-11 * np.abs(ref).max())


def test_jacobian_samples_that_have_not_decayed_are_not_interpolated():
    from rotorcas.periodic.multipliers import interpolated_jacobians

    t = np.arange(25) / 25
    samples = np.zeros((25, 2, 4))
    tau = np.linspace(0.0, 1.0, 96, endpoint=False)
    scheme = CollocationScheme(16, 6, "radau")
    for m in (8, 9, 12):  # 1e-9 anywhere in the upper third (H = 12: harmonics 8 to 12)
        samples[:, 0, 0] = 1.0 + 1e-9 * np.cos(2 * np.pi * m * t)
        assert interpolated_jacobians(samples, 2 * np.pi, tau, scheme) is None
    samples[:, 0, 0] = 1.0 + 1e-3 * np.cos(2 * np.pi * 3 * t)  # decayed: interpolated exactly
    got = interpolated_jacobians(samples, 2 * np.pi, tau, scheme)
    np.testing.assert_allclose(got.reshape(96, 2, 4)[:, 0, 0],
                               1.0 + 1e-3 * np.cos(2 * np.pi * 3 * tau), rtol=0, atol=1e-15)


def test_linear_interval_map_has_the_radau_stability_function_of_each_mode():
    """Without films the interval map Phi_x is R(h A0) for the Radau IIA stability function
    R(z) = 1 + z b^T (I - z a)^-1 1 (a closed form per mode): its eigenvalues are R(h lambda)
    for the eigenvalues lambda of the damped, gyroscopic 2-DOF rotor."""
    import casadi as ca

    from rotorcas.dynamics.system import DynamicSystem

    M = np.diag([2.0, 2.0])
    D = np.array([[30.0, 400.0], [-400.0, 30.0]])  # damping and a gyroscopic coupling
    K = np.array([[8e5, 1e4], [2e4, 6e5]])
    u, v, p = ca.SX.sym("u", 0), ca.SX.sym("v", 0), ca.SX.sym("p", 0)
    system = DynamicSystem(speed=500.0, nonlinearity="linear", M=M, D=D, K=K, T=np.eye(2),
                           E=np.zeros((0, 2)), unbalance=np.zeros(2, complex),
                           f_nl=ca.Function("f", [u, v, p], [ca.SX(0, 1)]), p=np.zeros(0))
    A0 = np.block([[np.zeros((2, 2)), np.eye(2)],
                   [-np.linalg.solve(M, K), -np.linalg.solve(M, D)]])
    lam = np.linalg.eigvals(A0)
    for degree, intervals in ((2, 7), (4, 5), (6, 16)):
        scheme = CollocationScheme(intervals, degree, "radau")
        period = 2 * np.pi / 500.0
        h = period / intervals
        _, a, b = butcher(degree, "radau")
        R = [1 + z * b @ np.linalg.solve(np.eye(degree) - z * a, np.ones(degree))
             for z in h * lam]
        got = np.linalg.eigvals(RadauMonodromy(system, period, scheme).Phi_x)
        for r in R:
            assert np.min(np.abs(got - r)) < 1e-12 * max(1.0, abs(r))
