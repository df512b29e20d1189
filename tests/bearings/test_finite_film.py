"""The finite-length film against closed forms: the short (Ocvirk) and long (Sommerfeld) limits,
grid convergence of the discretisation, and the Raimondi-Boyd design table."""

from __future__ import annotations

import math

import casadi as ca
import numpy as np
import pytest
from scipy.optimize import brentq

import rotorcas as rc
from rotorcas.bearings.reynolds import system_sx

R, DELTA, ETA, SPEED = 0.01, 30e-6, 0.03, 500.0
EPS = 0.6
PSI = -1.0  # journal direction, rad


def finite(ld, grid, cavitation="gumbel", kind="cylindrical", **kw):
    return rc.FiniteBearing(kind, length=2 * R * ld, diameter=2 * R, clearance=DELTA,
                            viscosity=ETA, grid=grid, cavitation=cavitation, **kw)


def load_and_attitude(brg, eps=EPS, psi=PSI):
    """|F| and the angle from the load (-F) to the journal displacement, at a journal position."""
    y, z = eps * DELTA * math.cos(psi), eps * DELTA * math.sin(psi)
    F = brg.function(y, z, 0.0, 0.0, SPEED).full().ravel()
    att = math.remainder(psi - math.atan2(-F[1], -F[0]), 2 * math.pi)
    return float(np.hypot(*F)), att


def ocvirk(brg, eps=EPS):
    s = eps * math.sqrt(math.pi**2 * (1 - eps**2) + 16 * eps**2) / (2 * (1 - eps**2) ** 2)
    return s * brg.F_eta(SPEED), math.atan2(math.pi * math.sqrt(1 - eps**2), 4 * eps)


def slope(x, err):
    return float(np.polyfit(np.log(x), np.log(err), 1)[0])


def richardson(coarse, fine, order=2):
    return fine + (fine - coarse) / (2**order - 1)


def test_short_limit_tends_to_ocvirk_as_ld_squared():
    """Guembel finite -> Ocvirk as L/D -> 0; the error is the circumferential flow, O((L/D)^2).
    Grid errors are removed by Richardson extrapolation in theta (the axial discretisation is
    exact for the parabolic limit profile)."""
    lds = np.array([0.025, 0.05, 0.1, 0.2])
    err_w, err_a = [], []
    for ld in lds:
        (w1, a1), (w2, a2) = (load_and_attitude(finite(ld, (n, 4))) for n in (60, 120))
        w, a = richardson(w1, w2), richardson(a1, a2)
        w0, a0 = ocvirk(finite(ld, (12, 2)))
        err_w.append(abs(w / w0 - 1))
        err_a.append(abs(a - a0))
    # measured: load error 0.12 %, 0.49 %, 1.9 %, 6.9 % (slope 1.94); attitude 4.2e-4, 1.7e-3,
    # 6.6e-3, 2.4e-2 rad (slope 1.94)
    assert 1.85 < slope(lds, err_w) < 2.15
    assert 1.85 < slope(lds, err_a) < 2.15
    assert err_w[0] < 2e-3 and err_a[0] < 1e-3


def long_bearing(eps):
    """Half-Sommerfeld infinitely long bearing: load per length over 6 eta Omega R^3 / c^2
    and attitude."""
    w = eps * math.sqrt(math.pi**2 - eps**2 * (math.pi**2 - 4)) / ((2 + eps**2) * (1 - eps**2))
    return w * 6 * ETA * SPEED * R**3 / DELTA**2, math.atan2(math.pi * math.sqrt(1 - eps**2),
                                                          2 * eps)


@pytest.mark.slow
def test_long_limit_tends_to_sommerfeld_as_d_over_l():
    """Guembel finite -> half-Sommerfeld long bearing as L/D -> infinity: the end zones (a
    fixed width of order R) cost a load deficit proportional to D/L."""
    lds = np.array([2.0, 4.0, 8.0])
    wl, al = long_bearing(EPS)
    err_w, err_a = [], []
    for ld in lds:
        na = int(2 * ld)
        (w1, a1), (w2, a2) = (load_and_attitude(finite(ld, (36 * f, na * f))) for f in (1, 2))
        w, a = richardson(w1, w2), richardson(a1, a2)
        err_w.append(abs(w / (wl * 2 * R * ld) - 1))
        err_a.append(abs(a - al))
    # measured: load deficit 38.5 %, 19.7 %, 9.8 % (slope 0.98); attitude error 0.054, 0.021,
    # 0.0096 rad (slope 1.25, the successive ratios 2.51, 2.24 falling towards 2)
    assert 0.9 < slope(1 / lds, err_w) < 1.1
    assert 1.0 < slope(1 / lds, err_a) < 1.4
    assert err_w[-1] < 0.11 and err_a[-1] < 0.011


def test_grid_convergence_is_second_order():
    """Load and attitude at L/D = 1, eps = 0.6 on grids refined by 2 in both directions: the
    observed order is 2, the scheme's; Richardson value quoted."""
    grids = [(24, 4), (48, 8), (96, 16)]
    vals = np.array([load_and_attitude(finite(1.0, g)) for g in grids])
    d = np.abs(np.diff(vals, axis=0))
    order = np.log2(d[0] / d[1])
    # measured: 2.01 (load), 2.03 (attitude); 2.00 and 1.97 one level coarser
    np.testing.assert_allclose(order, 2.0, atol=0.1)
    w_r = richardson(vals[-2, 0], vals[-1, 0])
    # Richardson-extrapolated load 769.31 N, attitude 57.035 deg (192 x 32 gives 768.84 N,
    # 57.046 deg); the default (72, 16) grid is 0.31 % low in the load
    np.testing.assert_allclose(w_r, 769.31, rtol=2e-4)
    np.testing.assert_allclose(math.degrees(richardson(vals[-2, 1], vals[-1, 1])), 57.035,
                               atol=0.02)
    w_def, _ = load_and_attitude(finite(1.0, None))
    assert abs(w_def / w_r - 1) < 4e-3


# Raimondi & Boyd (1958), ASLE Trans. 1, "A solution for the finite journal bearing and its
# application to analysis and design", full (360 deg) bearing, Reynolds boundary condition,
# as tabulated in Shigley's Mechanical Engineering Design (table "dimensionless performance
# parameters for full journal bearings with side flow"): eccentricity, Sommerfeld number
# S = (R/c)^2 eta N / P (N in rev/s, P = W / (L D)) and attitude angle (deg).  The values are
# printed to 3 significant figures (S) and 0.01 deg, from a 1958 finite-difference solution.
# Stored sources checked (the values below agree with them digit for digit):
# - L/D = 1, S: MATLAB Answers 707318, "design of journal bearing"
#   (https://ww2.mathworks.cn/matlabcentral/answers/707318-design-of-journal-bearing), the
#   l/d = 1 vectors S_1 = [0.0188 0.0446 0.121 0.264 0.631 1.33] at h0/c = [0.1 ... 0.9]
#   (eps = 1 - h0/c); S = 0.0446 at h0/c = 0.2 also in the Jindal textbook companion
#   (github.com/OJB-Quantum/Python-Textbook-Companions, Machine_Design_by_U.C._Jindal/Ch17_2.ipynb).
# - L/D = 1, attitude: a public source file "Raimondi-Boyd, full journal bearing, L/D = 1 (as
#   tabulated in Shigley's ...)" in the session's code index (its repository not named there):
#   phi = 79.5, 74.02, 63.1, 50.58, 36.24, 26.45, 15.47 deg at eps = 0.1 ... 0.97.
# - L/D = 0.5 (S and attitude): no stored copy found; these remain recalled from the
#   textbook table, and the agreement below (S within 1.5 %) is itself a check of them.
RAIMONDI_BOYD = {
    1.0: [(0.2, 0.631, 74.02), (0.4, 0.264, 63.10), (0.6, 0.121, 50.58),
          (0.8, 0.0446, 36.24), (0.9, 0.0188, 26.45)],
    0.5: [(0.2, 2.03, 74.94), (0.4, 0.779, 61.45), (0.6, 0.319, 48.14),
          (0.8, 0.0923, 33.31), (0.9, 0.0313, 23.66)],
}


def sommerfeld_and_attitude(brg, eps):
    """Journal position at eps carrying a load along -Z: attitude by Brent, then S."""

    def across(att):
        psi = -0.5 * math.pi + att
        F = brg.function(eps * DELTA * math.cos(psi), eps * DELTA * math.sin(psi), 0, 0, SPEED)
        return float(F.full()[0, 0])

    att = brentq(across, math.radians(5), math.radians(89), xtol=1e-10)
    w, _ = load_and_attitude(brg, eps, -0.5 * math.pi + att)
    n = SPEED / (2 * math.pi)
    return (R / DELTA) ** 2 * ETA * n * (brg.length * 2 * R) / w, math.degrees(att)


@pytest.mark.parametrize("ld", [1.0, 0.5])
def test_raimondi_boyd_sommerfeld_number(ld):
    brg = finite(ld, (96, 16), "reynolds")
    for eps, s_rb, att_rb in RAIMONDI_BOYD[ld]:
        s, att = sommerfeld_and_attitude(brg, eps)
        # measured: within 1.5 % in S
        np.testing.assert_allclose(s, s_rb, rtol=0.02)
        # Swift-Stieber everywhere lets the pressure start upstream of the largest film
        # thickness; Raimondi and Boyd start the film there (p = 0 at h_max), which turns the
        # force: 3.7 deg at eps = 0.2 falling to 0.3 deg at 0.9 (-0.3 deg at L/D = 0.5,
        # eps = 0.8); see the next test
        assert -0.5 < att - att_rb < 4.0
        assert brg.lcp_status(eps * DELTA, 0.0, 0.0, 0.0, SPEED)[0] == 0


def test_raimondi_boyd_attitude_with_their_film_start(complementarity):
    """With p = 0 imposed at the largest film thickness (Raimondi and Boyd's film start) the
    same discrete Swift-Stieber problem gives their attitude angle to 0.3 deg."""
    n, na = 144, 16
    brg = finite(1.0, (n, na), "reynolds")
    sx = [ca.SX.sym(s) for s in ("y", "z", "ydot", "zdot", "speed")]
    system = ca.Function("s", sx, list(system_sx(brg.bore, brg.film_grid, R, brg.length, *sx)))
    m = na // 2
    for eps, _, att_rb in RAIMONDI_BOYD[1.0][::2]:
        # journal direction with h_max (opposite the journal) on cell centre 66 (166.25 deg)
        gam = brg.film_grid.centres[66] - math.pi
        A, f = system(eps * DELTA * math.cos(gam), eps * DELTA * math.sin(gam), 0, 0, SPEED)
        P, _ = complementarity(A.sparse(), f.full().ravel(), zero=slice(66 * m, 67 * m),
                               iterations=100)
        Pm = np.maximum(P.reshape(n, m), 0.0)
        w = np.array([4.0 if j % 2 else 2.0 for j in range(1, m + 1)])
        w[:-1] *= 2
        fy = -(Pm * np.cos(brg.film_grid.centres)[:, None] * w).sum()
        fz = -(Pm * np.sin(brg.film_grid.centres)[:, None] * w).sum()
        att = math.degrees(math.remainder(gam - math.atan2(-fz, -fy), 2 * math.pi))
        np.testing.assert_allclose(att, att_rb, atol=0.3)
