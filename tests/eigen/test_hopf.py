"""The whirl onset as a Hopf point (issue 26 item 1): its speed and whirl frequency against
the modal threshold and the closed-form rigid-rotor threshold on short bearings, its first
Lyapunov coefficient against the same formula evaluated in first-order form from finite
differences of the numpy-level film force, and its criticality against transients."""

from __future__ import annotations

import math
from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest
from scipy.optimize import brentq

import rotorcas as rc
from rotorcas.dynamics import dynamic_system, integrate
from rotorcas.eigen.hopf import criticality, orbit_semi_axes

ROOT = Path(__file__).resolve().parents[2]
G = 9.81


@pytest.fixture(scope="module")
def jeffcott():
    rotor = rc.load_problem(ROOT / "problems" / "jeffcott.toml").rotor
    # 13.5 % below the onset: Newton on the defining system does the locating
    return rotor, rc.hopf(rotor, speed=700.0)


def rigid_rotor(viscosity, mass=8.0):
    """A short, stiff, light shaft (k_shaft = 48 EI / L^3 = 3.8e11 N/m, 1e5 times the films'
    stiffness) with a disk mid-span between two identical short plain bearings: its
    cylindrical whirl is that of a rigid rotor, half its mass on each film."""
    rotor = rc.Rotor(material=rc.Material(E=2e14, rho=100.0, nu=0.3), beam="euler")
    rotor.shaft(np.linspace(0.0, 0.1, 3), diameter=0.03)
    rotor.disk(0.05, mass=mass, Ip=2e-4, Id=1e-4)
    for x in (0.0, 0.1):
        rotor.bearing(x, rc.ShortBearing("cylindrical", length=0.015, diameter=0.03,
                                         clearance=50e-6, viscosity=viscosity))
    total = mass + 100.0 * math.pi / 4 * 0.03**2 * 0.1
    return rotor, total


def friswell(eps):
    """Short-bearing dimensionless k, c (Friswell, Penny, Garvey & Lees 2010, sec. 5.5):
    K = (W / c) k, C = (W / (c Omega)) c in the load frame."""
    h0 = 1 / (math.pi**2 * (1 - eps**2) + 16 * eps**2) ** 1.5
    r = math.sqrt(1 - eps**2)
    k = h0 * np.array([
        [4 * (math.pi**2 * (2 - eps**2) + 16 * eps**2),
         math.pi * (math.pi**2 * (1 - eps**2) ** 2 - 16 * eps**4) / (eps * r)],
        [-math.pi * (math.pi**2 * (1 - eps**2) * (1 + 2 * eps**2)
                     + 32 * eps**2 * (1 + eps**2)) / (eps * r),
         4 * (math.pi**2 * (1 + 2 * eps**2) + 32 * eps**2 * (1 + eps**2) / (1 - eps**2))]])
    cuv = -8 * (math.pi**2 * (1 + 2 * eps**2) - 16 * eps**2)
    c = h0 * np.array([
        [2 * math.pi * r * (math.pi**2 * (1 + 2 * eps**2) - 16 * eps**2) / eps, cuv],
        [cuv, 2 * math.pi * (math.pi**2 * (1 - eps**2) ** 2 + 48 * eps**2) / (eps * r)]])
    return k, c


def rigid_threshold(W, clearance, viscosity, R, L):
    """The classical threshold of a rigid rotor on short bearings (Lund's method), derived
    here: with m = W/g on each film, det(K - m nu^2 + i nu C) = 0 at the onset splits into
    m nu^2 = K_eq = (k11 c22 + k22 c11 - k12 c21 - k21 c12) / (c11 + c22) (the imaginary
    part) and gamma^2 = nu^2 / Omega^2 = ((k11 - K_eq)(k22 - K_eq) - k12 k21) / det c (the
    real part), in the dimensionless k, c: so Omega = sqrt(K_eq g / c) / gamma at the
    eccentricity eps where Ocvirk's load W = F_eta S*(eps) is carried at that same speed.
    Returns (Omega_th, gamma, eps)."""
    def parts(eps):
        k, c = friswell(eps)
        keq = (k[0, 0] * c[1, 1] + k[1, 1] * c[0, 0] - k[0, 1] * c[1, 0]
               - k[1, 0] * c[0, 1]) / (c[0, 0] + c[1, 1])
        gamma2 = ((k[0, 0] - keq) * (k[1, 1] - keq) - k[0, 1] * k[1, 0]) / np.linalg.det(c)
        return keq, math.sqrt(gamma2)

    def speed_of_threshold(eps):
        keq, gamma = parts(eps)
        return math.sqrt(keq * G / clearance) / gamma

    def speed_of_load(eps):
        s_star = eps * math.sqrt(math.pi**2 * (1 - eps**2) + 16 * eps**2) / (
            2 * (1 - eps**2) ** 2)
        return W / (s_star * viscosity * R * L**3 / (2 * clearance**2))

    eps = brentq(lambda e: speed_of_threshold(e) - speed_of_load(e), 1e-3, 0.74,
                 xtol=1e-15, rtol=1e-15)
    return speed_of_threshold(eps), parts(eps)[1], eps


def forward_growth(rotor, speed, near):
    """Re(lambda) of the forward mode nearest the frequency ``near`` (rc.modal)."""
    m = rc.modal(rotor, speed)
    k = min((i for i, w in enumerate(m.whirl) if w == "forward"),
            key=lambda i: abs(m.frequencies[i] - near))
    return m.eigenvalues[k]


def test_jeffcott_onset_is_the_modal_threshold(jeffcott):
    rotor, h = jeffcott
    assert h.whirl == "forward" and h.others_stable is True and h.iterations <= 8
    # the threshold by Brent's method on the real part of the whirl mode's root, independently
    # of the defining system; Re(lambda) is known to ~1e-13 |lambda| (~5e-11 1/s) and the
    # static solves of rc.modal to 1e-10 of the load (~5e-8 1/s in Re(lambda)): with a slope
    # of 0.16 1/s per rad/s the speed is known to ~3e-7 rad/s, 4e-10 relative
    onset = brentq(lambda s: forward_growth(rotor, s, 421.0).real, 780.0, 840.0, xtol=1e-9,
                   rtol=1e-14)
    np.testing.assert_allclose(h.speed, onset, rtol=1e-8)
    np.testing.assert_allclose(h.speed, 809.3229769, rtol=1e-9)
    camp = rc.campbell(rotor, np.linspace(100.0, 1200.0, 23), n_modes=6)
    np.testing.assert_allclose(h.speed, camp.instability_onset[0].speed, rtol=1e-8)
    lam = forward_growth(rotor, h.speed, 421.0)
    np.testing.assert_allclose(h.frequency, lam.imag, rtol=1e-9)
    assert abs(lam.real) < 1e-7 * abs(lam)
    np.testing.assert_allclose(h.whirl_frequency_ratio, h.frequency / h.speed, rtol=1e-15)
    # the transversality (the equilibrium moving with the speed included) against a central
    # difference of the modal roots: step 1e-3 Omega, truncation ~1e-6 |lambda'|, round-off
    # ~5e-8 / 1.6 ~ 3e-8 relative
    d = 1e-3 * h.speed
    fd = (forward_growth(rotor, h.speed + d, 421.0) - forward_growth(rotor, h.speed - d, 421.0)
          ) / (2 * d)
    np.testing.assert_allclose(h.eigenvalue_slope.real, fd.real, rtol=1e-5)
    np.testing.assert_allclose(h.eigenvalue_slope.imag, fd.imag, rtol=1e-5)
    assert h.transversality > 0
    # the eigenvector is the modal shape there
    m = rc.modal(rotor, h.speed)
    k = int(np.argmin(np.abs(m.eigenvalues - 1j * h.frequency)))
    a, b = h.shape, m.shapes[k]
    assert abs(np.vdot(a, b)) ** 2 / (np.vdot(a, a).real * np.vdot(b, b).real) > 1 - 1e-10


def test_jeffcott_onset_is_subcritical(jeffcott):
    _, h = jeffcott
    assert h.kind == "subcritical" and h.lyapunov > 0 and h.cycle_side == "below"
    assert abs(h.lyapunov) > 1e6 * h.lyapunov_bound
    np.testing.assert_allclose(h.cubic_coefficient.real, h.frequency * h.lyapunov, rtol=1e-12)
    # the unstable whirl below the onset: the documented sqrt law
    mu = -0.005 * h.speed
    rho = math.sqrt(-h.transversality * mu / (h.frequency * h.lyapunov))
    np.testing.assert_allclose(h.amplitude(h.speed + mu)[h.reference_journal], rho,
                               rtol=1e-12)
    assert np.all(np.isnan(h.amplitude(h.speed - mu)))
    # normalisation: the reference journal's orbit 2 Re(E v e^{i phi}) has a 1 m semi-major
    # axis, along it at phi = 0 (by sampling the ellipse)
    phi = np.linspace(0.0, 2 * np.pi, 200001)
    U = 2 * h.journal_orbits[h.reference_journal]
    orbit = np.real(U[:, None] * np.exp(1j * phi))
    np.testing.assert_allclose(np.hypot(*orbit).max(), 1.0, rtol=1e-9)
    np.testing.assert_allclose(np.hypot(*U.real), 1.0, rtol=1e-9)
    s = 1j * h.frequency
    system = dynamic_system(jeffcott[0], h.speed, "linear", equilibrium=h.equilibrium)
    P = s * s * system.M + s * system.D + system.K
    dP = 2 * s * system.M + system.D
    np.testing.assert_allclose(h.left_eigenvector @ dP @ h.eigenvector, 1.0, rtol=1e-10)
    assert np.linalg.norm(h.left_eigenvector @ P) < 1e-9 * np.linalg.norm(P) * np.linalg.norm(
        h.left_eigenvector)


def _fd_tensors(brg, y0, z0, speed, hp, hv):
    """Second and third derivatives (2, 4, 4) and (2, 4, 4, 4) of brg.force in (y, z, y', z')
    at (y0, z0, 0, 0) by central differences of the numpy-level force (steps hp in position,
    hv in velocity)."""
    steps = np.array([hp, hp, hv, hv])

    def f(x):
        return brg.force(y0 + x[0], z0 + x[1], x[2], x[3], speed)

    e = np.eye(4) * steps
    H = np.zeros((2, 4, 4))
    for a in range(4):
        for b in range(4):
            H[:, a, b] = (f(e[a] + e[b]) - f(e[a] - e[b]) - f(-e[a] + e[b]) + f(-e[a] - e[b])
                          ) / (4 * steps[a] * steps[b])
    T = np.zeros((2, 4, 4, 4))
    signs = [(i, j, k) for i in (1, -1) for j in (1, -1) for k in (1, -1)]
    for a in range(4):
        for b in range(a, 4):
            for c in range(b, 4):
                val = sum(i * j * k * f(i * e[a] + j * e[b] + k * e[c]) for i, j, k in signs)
                val = val / (8 * steps[a] * steps[b] * steps[c])
                for p in {(a, b, c), (a, c, b), (b, a, c), (b, c, a), (c, a, b), (c, b, a)}:
                    T[:, p[0], p[1], p[2]] = val
    return H, T


def test_lyapunov_coefficient_against_first_order_formula_and_finite_differences(jeffcott):
    """Kuznetsov's eq. 3.20 in the first-order form x' = A x + F(x), with A from the
    linearised rotor, q and p from a dense eigen decomposition of A and A^T, and B, C from
    central differences of brg.force: nothing of the code under test but the point itself
    (speed, frequency, equilibrium) and the documented normalisation."""
    rotor, h = jeffcott
    system = dynamic_system(rotor, h.speed, "linear", equilibrium=h.equilibrium)
    M, D, K, E = system.M, system.D, system.K, system.E
    n = M.shape[0]
    Minv = np.linalg.inv(M)
    A = np.block([[np.zeros((n, n)), np.eye(n)], [-Minv @ K, -Minv @ D]])
    w = h.frequency
    lam, V = np.linalg.eig(A)
    k = int(np.argmin(np.abs(lam - 1j * w)))
    assert abs(lam[k] - 1j * w) < 1e-8 * w
    q = V[:, k]
    # the documented normalisation: the largest journal orbit 2 Re(E q_u e^{i phi}) has a
    # semi-major axis of 1 m (measured on the sampled ellipse)
    phi = np.linspace(0.0, 2 * np.pi, 200001)
    U = (E @ q[:n]).reshape(-1, 2)
    axes = [np.hypot(*np.real(2 * u[:, None] * np.exp(1j * phi))).max() for u in U]
    q = q / max(axes)
    lamT, W = np.linalg.eig(A.T)
    p = W[:, int(np.argmin(np.abs(lamT + 1j * w)))]
    p = p / np.conj(np.vdot(p, q))  # <p, q> = conj(p)^T q = 1
    assert abs(np.vdot(p, q) - 1) < 1e-12
    c = 50e-6
    tensors = []
    for b, (_, _, brg) in zip(h.equilibrium.bearings, rotor.model.bearings, strict=True):
        # steps of 1e-3 and 5e-4 of the clearance (times the whirl frequency in velocity),
        # extrapolated (Richardson): the central differences' h^2 error (3.5e-5 of the third
        # derivatives at 1e-3) cancels to O(h^4) ~ 1e-8; round-off ~ 1e-16 / (5e-4)^3 ~ 1e-6
        # of the force's own scale, ~1e-7 of the third derivatives
        coarse = _fd_tensors(brg, b.y, b.z, h.speed, 1e-3 * c, 1e-3 * c * w)
        fine = _fd_tensors(brg, b.y, b.z, h.speed, 5e-4 * c, 5e-4 * c * w)
        tensors.append(tuple((4 * f - g) / 3 for f, g in zip(fine, coarse, strict=True)))

    def journal(x):
        u, ud = (E @ x[:n]).reshape(-1, 2), (E @ x[n:]).reshape(-1, 2)
        return np.concatenate([u, ud], axis=1)

    def B(x, y):
        a, b = journal(x), journal(y)
        g = np.concatenate([np.einsum("ikl,k,l->i", H, a[j], b[j])
                            for j, (H, _) in enumerate(tensors)])
        return np.concatenate([np.zeros(n), Minv @ E.T @ g])

    def C(x, y, z):
        a, b, cc = journal(x), journal(y), journal(z)
        g = np.concatenate([np.einsum("iklm,k,l,m->i", T, a[j], b[j], cc[j])
                            for j, (_, T) in enumerate(tensors)])
        return np.concatenate([np.zeros(n), Minv @ E.T @ g])

    qb = q.conj()
    I2 = np.eye(2 * n)
    total = (np.vdot(p, C(q, q, qb)) - 2 * np.vdot(p, B(q, np.linalg.solve(A, B(q, qb))))
             + np.vdot(p, B(qb, np.linalg.solve(2j * w * I2 - A, B(q, q)))))
    l1 = total.real / (2 * w)
    # the terms cancel to ~1/30 of their size: ~1e-7 of the derivatives becomes a few 1e-6
    # of l1 (without the extrapolation the h^2 error, 1.6e-4 of l1, would not pass)
    np.testing.assert_allclose(h.lyapunov, l1, rtol=2e-5)
    np.testing.assert_allclose(h.cubic_coefficient.imag, 0.5 * total.imag, rtol=2e-5)


def test_three_support_onset_matches_the_campbell_threshold():
    rotor = rc.load_problem(ROOT / "problems" / "three_support.toml").rotor
    h = rc.hopf(rotor, speed=900.0)  # 13 % below: a better-damped forward mode is nearer zero
    camp = rc.campbell(rotor, np.linspace(800.0, 1200.0, 9), n_modes=6)
    onset = camp.instability_onset[0]
    assert not onset.gains and onset.whirl == h.whirl == "forward"
    np.testing.assert_allclose(h.speed, onset.speed, rtol=1e-8)
    np.testing.assert_allclose(h.frequency, onset.frequency, rtol=1e-8)
    np.testing.assert_allclose(h.speed, 1030.823415, rtol=1e-8)
    assert h.kind == "subcritical" and h.others_stable is True
    # the same point from a Campbell scan of a range, given in rpm
    h2 = rc.hopf(rotor, speeds=rc.to_rpm(np.linspace(800.0, 1200.0, 9)), units="rpm")
    np.testing.assert_allclose(h2.speed, h.speed, rtol=1e-10)
    np.testing.assert_allclose(h2.lyapunov, h.lyapunov, rtol=1e-6)
    # the second branch's crossing (Campbell: 1659.77 rad/s) is a Hopf point too, but of an
    # equilibrium the first branch has already left unstable
    camp2 = rc.campbell(rotor, np.linspace(1500.0, 1800.0, 7), n_modes=6)
    second = next(o for o in camp2.instability_onset if not o.gains)
    h3 = rc.hopf(rotor, speed=1700.0)
    np.testing.assert_allclose(h3.speed, second.speed, rtol=1e-8)
    assert h3.others_stable is False and h.others_stable is True


@pytest.mark.parametrize("viscosity", [0.005, 0.04])
def test_rigid_rotor_onset_matches_the_closed_form_threshold(viscosity):
    rotor, mass = rigid_rotor(viscosity)
    h = rc.hopf(rotor, speed=1000.0)
    speed, gamma, eps = rigid_threshold(mass * G / 2, 50e-6, viscosity, 0.015, 0.015)
    # the shaft's flexibility (films / shaft stiffness ~1e-5) and its distributed mass are
    # all that the closed form leaves out
    np.testing.assert_allclose(h.speed, speed, rtol=1e-4)
    np.testing.assert_allclose(h.whirl_frequency_ratio, gamma, rtol=1e-4)
    np.testing.assert_allclose(h.equilibrium.bearings[0].eccentricity, eps, rtol=1e-4)
    if viscosity == 0.04:  # lightly loaded (eps 0.05): the classical half-frequency whirl
        assert abs(h.whirl_frequency_ratio - 0.5) < 2e-3
    # at this load the rigid rotor's onset is supercritical (unlike the flexible Jeffcott
    # rotor's at a like eccentricity, 0.32); the lightly loaded one's subcritical
    assert h.kind == ("supercritical" if viscosity == 0.005 else "subcritical")


def _envelope(system, h, amplitude, t_end, windows):
    """Largest distance of the reference journal from its equilibrium in each of
    ``windows`` equal windows of a transient started on the critical mode with the given
    semi-major axis (m) at the reference journal, relative to ``amplitude``."""
    v = h.eigenvector
    x0 = np.concatenate([(2 * amplitude * v).real, (2 * amplitude * 1j * h.frequency * v).real])
    sim = integrate(system, t_end, 5e-5, x0=x0)
    j = h.reference_journal
    r = np.hypot(*(sim.q @ system.E[2 * j : 2 * j + 2].T).T)
    return np.array([w.max() for w in np.array_split(r, windows)]) / amplitude


def _balanced(rotor, speed):
    system = dynamic_system(rotor, speed, "film")
    return replace(system, unbalance=np.zeros_like(system.unbalance))


def test_jeffcott_hysteresis_below_the_subcritical_onset(jeffcott):
    """0.5 % below the onset the equilibrium is stable, yet the unstable whirl of the normal
    form (11.3 um here) separates decaying from growing disturbances: 0.8 of it decays,
    1.25 of it grows, twice it grows into a large whirl (~4x), all in 0.6 s."""
    rotor, h = jeffcott
    speed = h.speed * (1 - 0.005)
    rho = h.amplitude(speed)[h.reference_journal]
    assert 10e-6 < rho < 12e-6
    system = _balanced(rotor, speed)
    small = _envelope(system, h, 0.8 * rho, 0.6, 6)
    assert small[-1] < 0.9 * small[0] and np.all(np.diff(small) < 0)
    above = _envelope(system, h, 1.25 * rho, 0.6, 6)
    assert above[-1] > 1.1 * above[0] and np.all(np.diff(above) > 0)
    large = _envelope(system, h, 2.0 * rho, 0.6, 6)
    assert large[-1] > 1.5  # grown to a whirl far beyond its start (4.3 rho)


@pytest.mark.slow
def test_rigid_rotor_limit_cycle_follows_the_sqrt_law_above_the_supercritical_onset():
    """0.5 % above the onset the transient from 0.6 and from 1.5 times the predicted orbit
    settles on it (rate 2 Re(lambda') mu = 2.5/s: 2 s leave ~1 % of the start's offset);
    the normal form's own error is O(mu) relative, a few % here."""
    rotor, _ = rigid_rotor(0.005)
    h = rc.hopf(rotor, speed=1000.0)
    assert h.kind == "supercritical" and h.cycle_side == "above"
    speed = h.speed * 1.005
    rho = h.amplitude(speed)[h.reference_journal]
    np.testing.assert_allclose(rho, 7.16e-6, rtol=1e-2)
    system = _balanced(rotor, speed)
    low = _envelope(system, h, 0.6 * rho, 2.0, 8) * 0.6
    high = _envelope(system, h, 1.5 * rho, 2.0, 8) * 1.5
    assert np.all(np.diff(low) > -1e-3) and np.all(np.diff(high) < 1e-3)
    np.testing.assert_allclose(low[-1], 1.0, rtol=0.1)
    np.testing.assert_allclose(high[-1], 1.0, rtol=0.1)
    assert abs(high[-1] - low[-1]) < 0.05


def test_errors_say_what_to_do(jeffcott):
    rotor, _ = jeffcott
    plain = rc.Rotor()
    plain.shaft(np.linspace(0.0, 0.6, 7), diameter=0.02)
    plain.support(0.0, "pinned")
    plain.support(0.6, "pinned")
    with pytest.raises(rc.ModelError, match="oil-film bearings"):
        rc.hopf(plain, speed=500.0)
    with pytest.raises(rc.ModelError, match="not both"):
        rc.hopf(rotor, speed=700.0, speeds=[600.0, 900.0])
    with pytest.raises(rc.ModelError, match="give speed="):
        rc.hopf(rotor)
    with pytest.raises(rc.ModelError, match="no branch loses its damping"):
        rc.hopf(rotor, speeds=np.linspace(100.0, 500.0, 5))
    with pytest.raises(rc.ConvergenceError) as err:
        rc.hopf(rotor, speed=700.0, max_iter=2)
    assert err.value.status == "max_iter" and "raise max_iter" in str(err.value)


def test_results_present_themselves(jeffcott):
    _, h = jeffcott
    s = h.summary()
    assert s["kind"] == "subcritical" and s["cycle_side"] == "below"
    np.testing.assert_allclose(s["speed_rad_s"], h.speed)
    np.testing.assert_allclose(s["speed_rpm"], h.speed * 30 / np.pi)
    assert repr(h).startswith("HopfPoint(speed=809.323 rad/s")
    table = h.table()
    np.testing.assert_allclose(table["x_m"], [0.0, 0.5])
    np.testing.assert_allclose(table["orbit_major_per_rho"][h.reference_journal], 1.0,
                               rtol=1e-12)
    with pytest.raises(AttributeError):
        h.speed = 1.0  # frozen


def test_kind_and_ellipse_helpers():
    assert criticality(-1.0, 1e-3) == "supercritical"
    assert criticality(1.0, 1e-3) == "subcritical"
    assert criticality(1e-4, 1e-3) == "degenerate"
    assert criticality(float("nan"), 1e-3) == "degenerate"
    # a circle of radius 2 (forward), a line of half-length 3, a 3 x 1 ellipse turned 30 deg
    a = np.deg2rad(30.0)
    rot = np.array([[np.cos(a), -np.sin(a)], [np.sin(a), np.cos(a)]])
    U = np.array([[2.0, -2.0j], [3.0, 0.0], list(rot @ np.array([3.0, 1.0j]))])
    np.testing.assert_allclose(orbit_semi_axes(U), [[2, 2], [3, 0], [3, 1]], atol=1e-12)
