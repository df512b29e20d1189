"""The proof that the roots Arnoldi does not compute cannot grow (eigen/certify.py): sharp on
a journal's closed form, never wrong on random gyroscopic, circulatory rotors against a full
decomposition, and the verdicts of modal(n_modes=k) and campbell that it gives against the
verdict on every eigenvalue."""

from pathlib import Path

import numpy as np
import pytest

import rotorcas as rc
import rotorcas.eigen.campbell as cb
from rotorcas.eigen.certify import circulatory_bound, faster_roots_cannot_grow
from rotorcas.eigen.modes import STABILITY_TOL, linear_band, linear_system
from rotorcas.eigen.roots import solve_all

ROOT = Path(__file__).resolve().parents[2]


def journal(q, c=10.0, k=1e4, m=1.0):
    """m s^2 + c s + k -+ i q = 0: a disk on an isotropic film of damping c, cross-coupling q."""
    return m * np.eye(2), c * np.eye(2), np.array([[k, q], [-q, k]])


def test_on_a_journal_the_proof_holds_exactly_beyond_q_over_c():
    """With M = I, D = c I, W = q I the damping test reads c - q / R + tau R > 0: the proof
    goes through from R = q / c (less the tau R term: tau R^2 / q ~ 1e-9 R / c relative),
    whatever the roots themselves, and never for R below."""
    for q in (1e2, 5e3, 3e5):
        M, D, K = journal(q)
        R0 = q / 10.0
        slack = 1e-9 * R0 / 10.0 + 1e-9
        assert faster_roots_cannot_grow(M, D, K, R0 * (1 + 2 * slack), STABILITY_TOL)
        assert not faster_roots_cannot_grow(M, D, K, R0 * (1 - 2 * slack), STABILITY_TOL)


def test_on_a_journal_the_proof_never_covers_a_growing_root():
    """q / c = 200 > w = 100: the forward root grows (closed form, with its conjugate) at
    |lambda| ~ 100; every R up to beyond it is refused."""
    M, D, K = journal(2e3)
    lam = np.concatenate([np.roots([1.0, 10.0, 1e4 + 2e3j]), np.roots([1.0, 10.0, 1e4 - 2e3j])])
    grow = lam[lam.real > 0]
    assert grow.size == 2
    for R in np.linspace(1.0, 1.5 * abs(grow[0]), 60):
        assert not faster_roots_cannot_grow(M, D, K, R, STABILITY_TOL)


def test_the_circulatory_bound_is_the_absolute_value_of_the_skew_part():
    """Two bearings, one of them with an off-diagonal 2x2 block of both signs: W is block by
    block the absolute value of i K_skew (its eigenvalues the |singular values|), zero
    elsewhere, and bounds |Im(x^H K x)| on random complex vectors."""
    rng = np.random.default_rng(3)
    n = 10
    K = np.diag(np.arange(1.0, n + 1) * 1e6)
    K[0, 1], K[1, 0] = 3e5, -1e5
    K[7, 8], K[8, 7], K[7, 7] = 2e5, 2e5 - 4e5, K[7, 7] + 1.0
    i, j, v = circulatory_bound(K, 1)
    W = np.zeros((n, n))
    W[i, j] = v
    W = W + np.tril(W, -1).T
    skew = 0.5 * (K - K.T)
    np.testing.assert_allclose(np.linalg.eigvalsh(W[:2, :2]), [2e5, 2e5], rtol=1e-12)
    np.testing.assert_allclose(np.linalg.eigvalsh(W[7:9, 7:9]), [2e5, 2e5], rtol=1e-12)
    assert not np.any(W[2:7]) and not np.any(W[9:])
    x = rng.standard_normal((200, n)) + 1j * rng.standard_normal((200, n))
    lhs = np.abs(np.einsum("ki,ij,kj->k", x.conj(), skew, x))
    rhs = np.einsum("ki,ij,kj->k", x.conj(), W, x).real
    assert np.all(lhs <= rhs * (1 + 1e-12))
    assert lhs.max() > 0.3 * rhs.max()  # not a loose bound: equality at the top


def random_rotor(rng, n=14, unstable_high=False):
    """A banded gyroscopic rotor model: M SPD tridiagonal, K a stiffening chain, G skew,
    one damped cross-coupled bearing at DOFs (0, 1); ``unstable_high`` puts a strongly
    cross-coupled, lightly damped second bearing on the fast end (DOFs n-2, n-1)."""
    M = np.diag(rng.uniform(0.5, 2.0, n)) + np.diag(rng.uniform(0.0, 0.2, n - 1), 1)
    M = 0.5 * (M + M.T)
    stiff = np.geomspace(1e3, 1e7, n) * rng.uniform(0.8, 1.2, n)
    K = np.diag(stiff) - 0.3 * np.diag(np.sqrt(stiff[:-1] * stiff[1:]), 1)
    K = 0.5 * (K + K.T)
    G = np.zeros((n, n))
    for a in range(0, n - 1, 2):
        g = rng.uniform(-5.0, 5.0)
        G[a, a + 1], G[a + 1, a] = g, -g
    D = 200.0 * G
    q, c = rng.uniform(0.0, 2e4), rng.uniform(10.0, 200.0)
    K[0, 1] += q
    K[1, 0] -= q
    D[0, 0] += c
    D[1, 1] += c
    if unstable_high:
        q2, c2 = 10 ** rng.uniform(3.0, 6.0), rng.uniform(0.1, 50.0)
        K[n - 2, n - 1] += q2
        K[n - 1, n - 2] -= q2
        D[n - 2, n - 2] += c2
        D[n - 1, n - 1] += c2
    return M, D, K


@pytest.mark.parametrize("unstable_high", [False, True])
def test_never_a_proof_for_a_growing_root_on_random_rotors(unstable_high):
    """200 random rotors, each at 5 radii R between its slowest and fastest root: where the
    proof goes through, every root with |lambda| >= R (full decomposition) has
    Re(lambda) <= 1e-9 |lambda|.  Neither branch is vacuous: proofs hold with roots beyond R,
    and growing fast roots exist (the fast bearing's cross-coupling) and are all refused."""
    rng = np.random.default_rng(11 + unstable_high)
    proofs = refused_growth = 0
    for _ in range(200):
        M, D, K = random_rotor(rng, unstable_high=unstable_high)
        lam = solve_all(M, D, K, 0)[0]
        mag = np.abs(lam)
        for R in np.geomspace(mag.min(), mag.max(), 5):
            beyond = lam[mag >= R]
            grows = np.any(beyond.real > STABILITY_TOL * np.abs(beyond))
            proven = faster_roots_cannot_grow(M, D, K, R, STABILITY_TOL)
            assert not (proven and grows), (R, beyond[beyond.real > 0])
            proofs += proven and beyond.size > 0
            refused_growth += grows
    assert proofs > 50
    if unstable_high:
        assert refused_growth > 50


PROBLEMS = sorted(p.name for p in (ROOT / "problems").glob("*.toml")
                  if p.name != "industrial_train.toml")


@pytest.mark.parametrize("name", PROBLEMS)
def test_the_proof_holds_on_the_shipped_problems_beyond_the_campbell_pool(name):
    """From the radius of the 34 roots nearest zero (the Campbell grid's Arnoldi request for
    6 tracked modes) the proof goes through on every shipped rotor at 300 and 1000 rad/s,
    and every root beyond that radius (full decomposition) indeed does not grow."""
    rotor = rc.load_problem(ROOT / "problems" / name).rotor
    for speed in (300.0, 1000.0):
        model, M, D, K, _ = linear_system(rotor, speed)
        lam = solve_all(M, D, K, 0)[0]
        lam = lam[np.argsort(np.abs(lam))]
        R = abs(lam[33])
        assert faster_roots_cannot_grow(M, D, K, R, STABILITY_TOL, linear_band(model))
        far = lam[np.abs(lam) >= R]
        assert np.all(far.real <= STABILITY_TOL * np.abs(far))


@pytest.mark.parametrize("speed", [300.0, 1000.0])
def test_modal_n_modes_on_the_industrial_train_has_the_full_verdict(speed):
    """At 408 DOFs modal(n_modes=6) is Arnoldi: its verdict (the roots found and the proof)
    equals the verdict on every eigenvalue, stable at 300 rad/s, unstable at 1000."""
    rotor = rc.load_problem(ROOT / "problems" / "industrial_train.toml").rotor
    few = rc.modal(rotor, speed, n_modes=6)
    assert few.all_eigenvalues is None
    full = rc.modal(rotor, speed)
    assert few.stable is full.stable is (speed < 500.0)
    # Arnoldi's are the roots nearest zero (heavily damped far ones, though of small Im,
    # are not among them): each is one of the full decomposition's
    for lam in few.eigenvalues:
        assert np.abs(full.all_eigenvalues - lam).min() < 1e-10 * abs(lam)


def test_campbell_verdicts_from_arnoldi_equal_those_on_every_eigenvalue(helpers):
    """The 24-element ROSS reference rotor (100 DOFs, from ARNOLDI_FROM): the Campbell grid's
    verdicts equal modal's on every eigenvalue at each speed (both verdicts occur), and its
    branches equal those of the dense grid (ARNOLDI_FROM raised) to 1e-10."""
    speeds = np.linspace(0.0, 1000.0, 11)
    rotor = helpers.rotorcas_rotor(helpers.spec(24))
    camp = rc.campbell(rotor, speeds, n_modes=6)
    ref = [rc.modal(rotor, s).stable for s in speeds]
    assert list(camp.stable) == ref and set(ref) == {True, False}
    old = cb.ARNOLDI_FROM
    try:
        cb.ARNOLDI_FROM = 10**6
        dense = rc.campbell(helpers.rotorcas_rotor(helpers.spec(24)), speeds, n_modes=6)
    finally:
        cb.ARNOLDI_FROM = old
    np.testing.assert_allclose(camp.frequencies, dense.frequencies, rtol=1e-10)
    np.testing.assert_allclose(camp.damping_ratios, dense.damping_ratios, rtol=1e-7, atol=1e-12)
    np.testing.assert_allclose([c.speed for c in camp.critical_speeds],
                               [c.speed for c in dense.critical_speeds], rtol=1e-10)


def test_campbell_falls_back_to_every_eigenvalue_where_the_proof_fails(helpers):
    """Undamped cross-coupled bearings: nothing outweighs the cross-coupling, the proof fails
    at every speed, and below 150 DOFs the grid decomposes in full for its verdict, which
    equals modal's."""
    s = helpers.spec(24)
    for b in s["bearings"]:
        b.update(cxx=0.0, cyy=0.0, cxy=0.0, cyx=0.0)
    rotor = helpers.rotorcas_rotor(s)
    speeds = np.linspace(0.0, 1000.0, 5)
    _, M, D, K, _ = linear_system(rotor, 500.0)
    assert not faster_roots_cannot_grow(M, D, K, 1e5, STABILITY_TOL)
    camp = rc.campbell(rotor, speeds, n_modes=4)
    assert None not in camp.stable
    assert list(camp.stable) == [rc.modal(rotor, v).stable for v in speeds]


def test_bad_input_is_refused_or_proves_nothing():
    """A negative tol is an error; an indefinite mass (m = x^H M x < 0 breaks the argument:
    M = [-1], D = [1], K = [1] has the growing root 1.618) or a non-symmetric one proves
    nothing; an empty model has no root to grow."""
    with pytest.raises(ValueError, match="tol"):
        faster_roots_cannot_grow(np.eye(2), np.eye(2), np.eye(2), 1.0, -0.5)
    assert not faster_roots_cannot_grow(-np.eye(1), np.eye(1), np.eye(1), 1.0, STABILITY_TOL)
    M = np.diag([1.0, -1e-3])
    assert not faster_roots_cannot_grow(M, np.eye(2), 10.0 * np.eye(2), 3.0, STABILITY_TOL)
    M = np.array([[1.0, 0.1], [0.0, 1.0]])
    assert not faster_roots_cannot_grow(M, np.eye(2), np.eye(2), 1.0, STABILITY_TOL)
    empty = np.zeros((0, 0))
    assert faster_roots_cannot_grow(empty, empty, empty, 1.0, STABILITY_TOL)
    # a band beyond the matrix is clipped to it
    assert faster_roots_cannot_grow(*journal(1e2), 20.0, STABILITY_TOL, band=5)


def soft_rotor(n_elements, c=0.0):
    """A shaft with two disks on very soft springs (1e-3 N/m): nearly free, so the slowest
    root is ~3e-6 rad/s and Arnoldi's operator spans ten decades."""
    r = rc.Rotor(material=rc.STEEL, beam="timoshenko")
    r.shaft(np.linspace(0.0, 1.0, n_elements + 1), diameter=0.05)
    for x in (0.35, 0.65):
        r.disk(round(x * n_elements) / n_elements, mass=10.0, Ip=0.1, Id=0.05)
    for x in (0.0, 1.0):
        r.spring(x, kyy=1e-3, kzz=1e-3, cyy=c, czz=c)
    return r


@pytest.mark.parametrize("c", [0.0, 1.0])
def test_a_nearly_free_rotor_is_not_judged_from_inaccurate_arnoldi_roots(c):
    """On a nearly free rotor ARPACK's fast roots come back a few percent off (backward
    error ~1e-3, real parts of +1e-2 |lambda| on a stable rotor: a false "unstable"): they
    are refused, and the Campbell grid (84 DOFs) and modal(n_modes) (164 DOFs) decompose in
    full, with the verdict and frequencies of the full decomposition (review finding)."""
    speeds = np.linspace(100.0, 1000.0, 4)
    rotor = soft_rotor(20, c)
    camp = rc.campbell(rotor, speeds, n_modes=4)
    full = [rc.modal(rotor, s) for s in speeds]
    assert list(camp.stable) == [m.stable for m in full] == [True] * 4
    np.testing.assert_allclose(camp.frequencies[-1], full[-1].frequencies[:4], rtol=1e-9)
    big = soft_rotor(40, c)
    few = rc.modal(big, 800.0, n_modes=10)
    ref = rc.modal(big, 800.0)
    assert few.stable is ref.stable is True
    np.testing.assert_allclose(few.eigenvalues, ref.eigenvalues[:10], rtol=1e-9)


def test_modal_n_modes_keeps_a_heavily_damped_slow_mode():
    """Arnoldi takes the roots nearest zero, modes are ranked by frequency: a mode of
    w = 3.5, zeta = 0.95 (|lambda| 3.5, Im 1.09) is the second lowest and must be among the
    roots asked (modal keeps four spare pairs; review finding with one)."""
    from rotorcas.eigen.roots import solve_sparse

    n = 200
    w = np.arange(1.0, n + 1)
    z = np.full(n, 0.01)
    w[3], z[3] = 3.5, 0.95
    lam = solve_sparse(np.eye(n), np.diag(2 * z * w), np.diag(w**2), 2)[0][:2]
    exact = -z * w + 1j * w * np.sqrt(1 - z**2)
    np.testing.assert_allclose(lam, exact[np.argsort(exact.imag)][:2], rtol=1e-10)
