"""The effective-temperature thermal model: film friction and flows, viscosity laws, the heat
balance's fixed point with the static equilibrium, against closed forms, Raimondi and Boyd's
table and a textbook worked example."""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest

import rotorcas as rc
from rotorcas.bearings.thermal import film_heat_short
from rotorcas.errors import ConvergenceError, ModelError

R, C, ETA, OMEGA = 0.02, 40e-6, 0.02, 100.0
N_REV = OMEGA / (2.0 * math.pi)

#: Raimondi & Boyd (1958), full 360-deg bearing, L/D = 1 (as tabulated e.g. in Hamrock,
#: Fundamentals of Fluid Film Lubrication, and Harnoy, Bearing Design in Machinery, table 8-1):
#: eps -> (S, (R/c) f, Q / (R c N L), Q_s / Q); their film starts at h_max with p = 0, Q the
#: flow entering it there, Q_s the leakage out of both ends
RAIMONDI_BOYD = {0.2: (0.631, 12.8, 3.59, 0.280), 0.6: (0.121, 3.22, 4.33, 0.680),
                 0.8: (0.0446, 1.70, 4.62, 0.842)}


def test_short_film_closed_forms():
    """Plain short bearing: friction ``2 pi eta Omega R^2 L / (c sqrt(1 - eps^2)) + e F_t /
    (2 R)`` with Ocvirk's tangential force ``F_t = pi eta Omega R L^3 eps / (4 c^2 (1 -
    eps^2)^1.5)``; side flow ``Omega R L e`` (the Couette flows at h_max and h_min differ by
    ``Omega R L e``), inflow ``Omega R L c (1 + eps) / 2``.  Quadrature to a relative 1e-12,
    so 1e-10 is round-off plus the quadrature's error."""
    L = 0.01
    brg = rc.ShortBearing("cylindrical", length=L, diameter=2 * R, clearance=C, viscosity=ETA)
    for eps, ang in ((0.1, -1.2), (0.5, -2.0), (0.95, 0.7)):
        y, z = eps * C * math.cos(ang), eps * C * math.sin(ang)
        heat = brg.film_heat(y, z, OMEGA)
        ft = math.pi * ETA * OMEGA * R * L**3 * eps / (4 * C**2 * (1 - eps**2) ** 1.5)
        couette = 2 * math.pi * ETA * OMEGA * R**2 * L / (C * math.sqrt(1 - eps**2))
        assert heat.couette_force == pytest.approx(couette, rel=1e-10)
        assert heat.poiseuille_force == pytest.approx(eps * C * ft / (2 * R), rel=1e-10)
        assert heat.friction_power == pytest.approx(heat.friction_force * OMEGA * R, rel=1e-14)
        assert heat.side_flow == pytest.approx(OMEGA * R * L * eps * C, rel=1e-10)
        assert heat.inflow == pytest.approx(0.5 * OMEGA * R * L * C * (1 + eps), rel=1e-10)
        assert heat.recirculating_flow == pytest.approx(0.5 * OMEGA * R * L * C * (1 - eps),
                                                        rel=1e-10)


def test_short_film_every_bore_conserves_flow():
    """Every short bore: inflow = side + recirculating flow, all positive, and the friction
    is at least Petroff's ``2 pi eta Omega R^2 L / c`` scaled by the film (Couette over h)."""
    for kind in rc.bearings.SHORT_KINDS:
        brg = rc.ShortBearing(kind, length=0.01, diameter=2 * R, clearance=C, viscosity=ETA)
        heat = film_heat_short(brg, 0.2 * C, -0.4 * C, OMEGA)
        assert heat.side_flow > 0 and heat.recirculating_flow > 0, kind
        assert heat.inflow == pytest.approx(heat.side_flow + heat.recirculating_flow,
                                            rel=1e-14)
        assert heat.friction_force > heat.couette_force > 0, kind


def test_finite_film_tends_to_the_short_closed_forms():
    """L/D = 1/8 (72 x 8, Guembel) against the short film at eps 0.3 and 0.7: the grid is
    converged here (144 x 16 moves every figure by under 0.1 %), so the differences are the
    finite length's, of order (L/D)^2 = 1.6 %: measured side flow -0.55 %, pressure shear
    -0.9 % and -2.8 % (it weighs the high-eccentricity peak), friction -1e-4 (the Couette
    part is the same integral), recirculating flow equal (the rupture at h_min, a face)."""
    L = 0.005
    fb = rc.FiniteBearing("cylindrical", length=L, diameter=2 * R, clearance=C, viscosity=ETA,
                          grid=(72, 8))
    sb = rc.ShortBearing("cylindrical", length=L, diameter=2 * R, clearance=C, viscosity=ETA)
    for eps in (0.3, 0.7):
        hf, hs = fb.film_heat(0.0, -eps * C, OMEGA), sb.film_heat(0.0, -eps * C, OMEGA)
        assert hf.friction_force == pytest.approx(hs.friction_force, rel=1e-3)
        assert hf.side_flow == pytest.approx(hs.side_flow, rel=0.016)
        assert hf.poiseuille_force == pytest.approx(hs.poiseuille_force, rel=0.04)
        assert hf.recirculating_flow == pytest.approx(hs.recirculating_flow, rel=1e-3)


@pytest.mark.parametrize("cavitation", ["gumbel", "reynolds"])
def test_finite_film_every_bore(cavitation):
    """Every bore of the finite film, both cavitations (coarse grids): positive flows and
    shear, pressure shear a small part of the Couette shear at eps 0.45, and Q = Q_s + Q_r."""
    for kind in rc.bearings.KINDS:
        extra = {"supply_pressure": 1e5, "grid": (36, 4)} if kind == "axial-groove" else {
            "grid": (24, 4)}
        brg = rc.FiniteBearing(kind, length=0.02, diameter=2 * R, clearance=C, viscosity=ETA,
                               cavitation=cavitation, **extra)
        heat = brg.film_heat(0.2 * C, -0.4 * C, OMEGA)
        assert heat.side_flow > 0 and heat.recirculating_flow > 0, kind
        assert 0 < heat.poiseuille_force < 0.1 * heat.couette_force, kind
        assert heat.inflow == pytest.approx(heat.side_flow + heat.recirculating_flow,
                                            rel=1e-14)


@pytest.mark.parametrize("kind", ["pocket", "offset-halves"])
def test_swift_stieber_flows_where_the_film_ends_on_a_step(kind):
    """The journal towards the pocket (eps 0.5, L/D 0.5): the film ends on the pocket's
    diverging step.  The default film, 144 x 8 extrapolated along x with the step faces'
    pressures and its cells graded towards the steps (the half cells' own widths in every
    flux), puts the end on the face (its pressure 0 there, the recess cell just past it
    still a little pressurised) and takes the film side's flux through its half cell; the
    cells-only film on uniform cells, whose end falls in the recess cell, the Rayleigh
    step's own face flux.  Two discretisations, one limit: the cells-only film on 192 cells
    (first order at the step, 0.1 % from its 384-cell value in Q_r, 0.2 % in Q_s) and the
    default agree to 0.2-0.3 % in Q_r, 0.1-0.2 % in Q and 0.4-0.5 % in Q_s (asserted 1.5,
    1 and 2 %; on uniform cells 0.2-0.3, 0.1-0.2 and 0.4-0.5 %; the former default 48 x 8
    0.5-0.7, 0.2-0.3 and 0.7-0.8 %).  Before, the face-mean thickness gave the cells-only
    film Q_r = 2.28e-6 m^3/s, 78 % high, and the default missed the rupture (6.4e-7,
    half)."""
    kw = dict(length=0.01, diameter=0.02, clearance=30e-6, viscosity=0.03,
              cavitation="reynolds")
    y, z = 0.0, 0.5 * 30e-6
    default = rc.FiniteBearing(kind, **kw).film_heat(y, z, 500.0)
    cells = rc.FiniteBearing(kind, grid=(192, 8), **kw).film_heat(y, z, 500.0)
    assert default.recirculating_flow == pytest.approx(cells.recirculating_flow, rel=0.015)
    assert default.inflow == pytest.approx(cells.inflow, rel=0.01)
    assert default.side_flow == pytest.approx(cells.side_flow, rel=0.02)


def _reference_film(eps, n, m, start_at_hmax, guess=None):
    """Independent Swift-Stieber film of a plain 360 deg bearing at L/D = 1 (numpy/scipy,
    no rotorcas): ``d/dth(H^3 dP/dth) + d/dzeta(H^3 dP/dzeta) = 6 dH/dth``, ``H = 1 + eps
    cos th`` (th from h_max), ``zeta = z / R``, ``P = p c^2 / (eta Omega R^2)``.  Finite
    volumes on nodes ``th_i = 2 pi i / n`` (periodic; H^3 at the faces ``th_i + dth/2``, the
    source the difference of the face thicknesses: conservative), ``m`` intervals on the half
    length ``0 <= zeta <= 1`` (mirror at the mid-plane, ``P = 0`` at the end); the LCP ``P >=
    0, K P - b >= 0, P (K P - b) = 0`` by the primal-dual active-set method (exact for this
    M-matrix once the set stops moving).  ``start_at_hmax`` adds Raimondi and Boyd's film
    start, ``P = 0`` on the line th = 0.  ``guess``: a cavitated set to start from."""
    from scipy import sparse
    from scipy.sparse import linalg

    dth, dz = 2.0 * math.pi / n, 1.0 / m
    th = dth * np.arange(n)
    h, hf = 1.0 + eps * np.cos(th), 1.0 + eps * np.cos(th + 0.5 * dth)
    k, kl = hf**3, np.roll(hf, 1) ** 3
    a_th = sparse.diags([k + kl, -k[:-1], -kl[1:], -k[-1:], -k[-1:]],
                        [0, 1, -1, n - 1, -(n - 1)]) / dth**2
    up = -np.ones(m - 1)
    up[0] = -2.0  # the mirror node
    a_z = sparse.diags([2.0 * np.ones(m), up, -np.ones(m - 1)], [0, 1, -1]) / dz**2
    K = (sparse.kron(a_th, sparse.identity(m)) + sparse.kron(sparse.diags(h**3), a_z)).tocsr()
    b = np.repeat(-6.0 * (hf - np.roll(hf, 1)) / dth, m)
    fixed = np.zeros(n * m, dtype=bool)
    fixed[:m] = start_at_hmax
    cav = ((b <= 0.0) if guess is None else guess.ravel()) | fixed
    for _ in range(200):
        p = np.zeros(n * m)
        p[~cav] = linalg.spsolve(K[~cav][:, ~cav].tocsc(), b[~cav])
        w = K @ p - b
        new = ((p <= 0.0) & ~cav) | (cav & (w >= 0.0)) | fixed
        if np.array_equal(new, cav):
            break
        cav = new
    assert np.all(p >= 0.0) and np.all(w[cav & ~fixed] >= 0.0)  # the LCP holds exactly
    P = np.zeros((n, m + 1))
    P[:, :m] = p.reshape(n, m)
    return P, cav.reshape(n, m)


def _reference_numbers(eps, n, m, start_at_hmax, guess=None):
    """S, (R/c) f and the flows Q (into the film), Q_s (out of both ends), Q_out (across the
    rupture) in units of R c N L, from :func:`_reference_film`; and its cavitated set."""
    P, cav = _reference_film(eps, n, m, start_at_hmax, guess)
    dth, dz = 2.0 * math.pi / n, 1.0 / m
    th = dth * np.arange(n)
    h, hf = 1.0 + eps * np.cos(th), 1.0 + eps * np.cos(th + 0.5 * dth)
    wz = np.ones(m + 1)  # Simpson along the half length
    wz[1:m:2], wz[2:m:2] = 4.0, 2.0
    wz *= dz / 3.0
    pbar = P @ wz
    load = 2.0 * dth * math.hypot(pbar @ np.cos(th), pbar @ np.sin(th))  # W c^2/(eta Om R^4)
    couette = 2.0 * 2.0 * math.pi / math.sqrt(1.0 - eps**2)  # int dth/H, full film, 2 halves
    shear = 2.0 * 0.5 * float(np.sum(hf * (np.roll(pbar, -1) - pbar)))  # int H/2 dP/dth
    # circumferential flux through the face i + 1/2 per unit length, units Omega R c
    qf = hf[:, None] / 2 - hf[:, None] ** 3 / 12 * (np.roll(P, -1, axis=0) - P) / dth
    film = P > 0.0
    q_out = np.sum(np.where(film & ~np.roll(film, -1, axis=0), qf, 0.0), axis=0)
    if start_at_hmax:  # through th = 0, dP/dth one-sided to second order
        q_in = h[0] / 2 - h[0] ** 3 / 12 * (4.0 * P[1] - P[2]) / (2.0 * dth)
    else:  # through the face upstream of the first film node
        q_in = np.sum(np.where(~film & np.roll(film, -1, axis=0), qf, 0.0), axis=0)
    q_in[m], q_out[m] = q_in[m - 1], q_out[m - 1]  # P = 0 at the end: the line next to it
    side = 2.0 * dth * np.sum(h**3 / 12 * (4.0 * P[:, m - 1] - P[:, m - 2]) / (2.0 * dz))
    unit = math.pi  # Omega R c R over R c N L, L = 2 R
    return cav, {"S": 2.0 / (math.pi * load), "fr": (couette + shear) / load,
                 "Q": unit * 2.0 * q_in @ wz, "Qs": unit * side, "Qout": unit * 2.0 * q_out @ wz}


@pytest.fixture(scope="module")
def reference():
    """``(eps, start_at_hmax) -> (values, errors, balance)``: 120 x 16 and 240 x 32 (the
    finer started from the coarser's cavitated set) combined by Richardson at order 2
    (measured: the differences quarter from 60 x 8 to 480 x 64), ``errors`` the estimate
    ``|f_240 - f_120| / 3`` of the finer's error (<= 4e-4 relative; the extrapolated values
    agree with a 480 x 64 solution's to 1e-4), ``balance`` the fine grid's relative
    ``Q - Q_s - Q_out`` (the boundary fluxes' own discretisation error)."""
    out = {}
    for eps in RAIMONDI_BOYD:
        for start in (False, True):
            cav, coarse = _reference_numbers(eps, 120, 16, start)
            guess = np.repeat(np.repeat(cav, 2, axis=0), 2, axis=1)
            _, fine = _reference_numbers(eps, 240, 32, start, guess)
            out[eps, start] = ({k: (4.0 * fine[k] - coarse[k]) / 3.0 for k in fine},
                               {k: abs(fine[k] - coarse[k]) / 3.0 / abs(fine[k]) for k in fine},
                               (fine["Q"] - fine["Qs"] - fine["Qout"]) / fine["Q"])
    return out


@pytest.mark.parametrize("eps", sorted(RAIMONDI_BOYD))
def test_reference_film_reproduces_raimondi_boyd(reference, eps):
    """The independent reference with Raimondi and Boyd's film start (P = 0 at h_max, the
    film running from there to its Swift-Stieber rupture) reproduces their whole table entry:
    S, (R/c) f (Couette shear over the full 360 deg, the cavitated arc as if full, as their
    friction and the package take it), Q = the flow entering the film at h_max and Q_s/Q, Q_s
    the leakage out of both ends (all of it from the pressurised film: P = 0 beyond).
    Measured: within 0.2 % but for Q_s/Q at eps 0.8, 0.8445 against 0.842 (0.3 %; our own
    scheme on 60 x 8 and 120 x 16 gives 0.8406 and 0.8434, so the table's figure is what a
    coarse grid gives).  Tolerance 0.5 %: the table's rounding (half a unit of its third
    digit, up to 0.4 % for S = 0.121) plus its own, unstated, grid error; the reference's
    (<= 4e-4) is below both.

    The same reference on the periodic film (the LCP all round, no film start imposed: what
    rotorcas solves) starts its film 36-42 deg upstream of h_max at the mid-plane, in the
    diverging film (P and dP/dn = 0 on both free boundaries), and takes in the Couette flow
    there, free of the back-flow ``-h^3 dp/dx / 12 eta`` a pressure rising from h_max drives:
    Q 2.2, 7.6 and 11 % more at eps 0.2, 0.6, 0.8, all of it leaking out of the ends (Q_s
    7.7, 11 and 13 % more), the rupture flow the same to 0.03 %.  That is the whole flow
    difference of the package from the table: a different film start, not an error of
    either."""
    S, fr, q, qs = RAIMONDI_BOYD[eps]
    rb, err, balance = reference[eps, True]
    per, per_err, per_balance = reference[eps, False]
    assert max(err.values()) < 1e-3 and max(per_err.values()) < 1e-3
    assert abs(balance) < 1e-3 and abs(per_balance) < 1e-3  # continuity: Q = Q_s + Q_out
    assert rb["S"] == pytest.approx(S, rel=5e-3)
    assert rb["fr"] == pytest.approx(fr, rel=5e-3)
    assert rb["Q"] == pytest.approx(q, rel=5e-3)
    assert rb["Qs"] / rb["Q"] == pytest.approx(qs, rel=5e-3)
    assert per["Qout"] == pytest.approx(rb["Qout"], rel=1e-3)
    assert per["Qs"] > 1.07 * rb["Qs"] and per["Q"] > 1.02 * rb["Q"]


@pytest.fixture(scope="module")
def finite_rb():
    return rc.FiniteBearing("cylindrical", length=2 * R, diameter=2 * R, clearance=C,
                            viscosity=ETA, cavitation="reynolds", grid=(48, 8))


@pytest.mark.parametrize("eps", sorted(RAIMONDI_BOYD))
def test_finite_film_against_raimondi_boyd(finite_rb, reference, eps):
    """L/D = 1, Swift-Stieber, 48 x 8.  Eccentricity and friction variable against Raimondi
    & Boyd's table at its Sommerfeld numbers; the flows against the independent reference
    on the same (periodic) film at the same eccentricity.

    Eccentricity (measured within 0.0025) and friction variable (within 0.7 %): tolerances
    0.005 and 2 %, the film-start difference (the reference's periodic film against its
    h_max start at equal eps: S 1.2 %, (R/c) f 1.1 % at eps 0.2, under 0.6 % beyond) plus the
    grid's first-order rupture error (under 1 % here).

    Flows: the table's Q and Q_s are for a film started at h_max with p = 0
    (:func:`test_reference_film_reproduces_raimondi_boyd`: the periodic film's side flow is
    8-13 % above it), so the flows are checked against the reference instead.  Measured, 48 x 8
    against the reference: Q_s 0.80, 0.66, 0.66 % low at eps 0.2, 0.6, 0.8, Q 0.18, 0.39,
    0.53 % low, Q_r 0.10, 0.32, 0.45 % high.  Tolerance 1 %: the 48 x 8 grid's error
    estimated from 96 x 16 (Richardson, order 2 for Q_s: 0.77, 0.60, 0.63 %; order 1 for the
    rupture's Q_r: 0.1-0.3 %, its actual error up to 0.45 %: the rupture moves by cells),
    confirmed by 192 x 32 (all within 0.1 % of the reference), plus the reference's 4e-4.
    """
    S, fr, _, _ = RAIMONDI_BOYD[eps]
    W = (R / C) ** 2 * ETA * N_REV * (2 * R) * (2 * R) / S
    eq = finite_rb.equilibrium(load=(0.0, -W), speed=OMEGA)
    heat = finite_rb.film_heat(eq.y, eq.z, OMEGA)
    assert eq.eccentricity == pytest.approx(eps, abs=5e-3)
    assert heat.friction_force / W * R / C == pytest.approx(fr, rel=0.02)
    ref = reference[eps, False][0]
    at = finite_rb.film_heat(0.0, -eps * C, OMEGA)
    unit = R * C * N_REV * (2 * R)
    assert at.side_flow / unit == pytest.approx(ref["Qs"], rel=0.01)
    assert at.inflow / unit == pytest.approx(ref["Q"], rel=0.01)
    assert at.recirculating_flow / unit == pytest.approx(ref["Qout"], rel=0.01)
    assert at.inflow == pytest.approx(at.side_flow + at.recirculating_flow, rel=1e-14)


def test_viscosity_laws():
    """Both laws pass through their two points; Walther against its defining equation."""
    pts = (40.0, 100.0), (0.0275, 0.0045)
    for law in rc.bearings.thermal.LAWS:
        th = rc.EffectiveTemperature(50.0, *pts, law=law, density=870.0)
        for t, e in zip(*pts, strict=True):
            assert th.viscosity(t) == pytest.approx(e, rel=1e-12)
        assert th.viscosity(60.0) < th.viscosity(50.0)
    w = rc.EffectiveTemperature(50.0, *pts, law="walther", density=870.0)
    walther = [math.log10(math.log10(w.viscosity(t) / 870.0 * 1e6 + 0.7)) for t in (20, 70, 130)]
    logs = [math.log10(t + 273.15) for t in (20, 70, 130)]
    slopes = np.diff(walther) / np.diff(logs)   # a straight line in the Walther chart
    assert slopes[0] == pytest.approx(slopes[1], rel=1e-10)
    exp = rc.EffectiveTemperature(50.0, *pts)
    assert exp.beta == pytest.approx(math.log(0.0275 / 0.0045) / 60.0, rel=1e-14)


def test_shigley_worked_example():
    """Budynas & Nisbett, Shigley's Mechanical Engineering Design, 8th ed., problem 12-11 as
    worked in the instructor's solutions manual: SAE 30, N = 8 rev/s, T_s = 60 deg C,
    l/d = 1, d = 80 mm, c_min = 0.04 mm, W = 3000 N (P = 0.469 MPa), full bearing, T_av =
    T_s + dT/2.  Its answer after three trials: T_av = 65 deg C, dT = 10 deg C (9.8 from the
    chart fit of Fig. 12-24), mu = 21 mPa s, S = 0.358, h_0/c = 0.68, H = 45.2 W,
    Q = 3891 mm^3/s, Q_s = 1712 mm^3/s.

    The oil: the exponential law through the manual's own chart readings of Fig. 12-13
    (21 mPa s at 65 deg C, 12 mPa s at 81 deg C); rho c_p = 861 x 1760 (Shigley's).  The
    charts are read to about 2 % (h_0/c to +-0.01, fr/c 7.5 to +-0.2, Q/(rcNl) 3.8 to
    +-0.1) and the trials stop at a 0.2 deg C discrepancy; mu is read to +-1 mPa s, which
    moves dT by about 0.4 deg C.  Measured here (48 x 8, Swift-Stieber): T_av 64.80 deg C,
    dT 9.59, S 0.3608, h_0/c 0.683, H 46.2 W, Q 4054, Q_s 1750 mm^3/s.  Tolerances: T_av
    0.5 deg C, dT 0.6 deg C, S 3 %, h_0/c 0.015, H 5 %, flows 6 % (the chart read to 2.6 %,
    and its flows are for a film started at h_max, a few % below this film's at eps 0.3:
    see test_reference_film_reproduces_raimondi_boyd)."""
    oil = rc.EffectiveTemperature(60.0, (65.0, 81.0), (0.021, 0.012))
    brg = rc.FiniteBearing("cylindrical", length=0.08, diameter=0.08, clearance=40e-6,
                           viscosity=0.02, cavitation="reynolds", grid=(48, 8))
    N = 8.0
    op = rc.thermal_bearing(brg, (0.0, -3000.0), 2 * math.pi * N, oil)
    th = op.thermal
    S = 1000.0**2 * th.viscosity * N / 0.469e6
    assert th.temperature == pytest.approx(65.0, abs=0.5)
    assert th.temperature_rise == pytest.approx(10.0, abs=0.6)
    assert S == pytest.approx(0.358, rel=0.03)
    assert 1 - op.equilibrium.eccentricity == pytest.approx(0.68, abs=0.015)
    assert th.heat.friction_power == pytest.approx(45.2, rel=0.05)
    assert th.heat.inflow * 1e9 == pytest.approx(3891, rel=0.06)
    assert th.heat.side_flow * 1e9 == pytest.approx(1712, rel=0.06)
    # the energy balance, recomputed from the returned bearing at the returned equilibrium
    eq = op.equilibrium
    heat = op.bearing.film_heat(eq.y, eq.z, 2 * math.pi * N)
    carried = oil.heat_carried(heat, th.temperature_rise)
    assert abs(carried - heat.friction_power) <= 1e-8 * heat.friction_power


@pytest.fixture(scope="module")
def two_bearing_rotor():
    rotor = rc.Rotor(beam="euler")
    rotor.shaft(np.linspace(0.0, 0.6, 7), diameter=0.04)
    rotor.disk(0.3, mass=40.0, Ip=0.2, Id=0.1)
    for x, d in ((0.0, 0.04), (0.6, 0.04)):
        rotor.bearing(x, rc.ShortBearing("cylindrical", length=0.02, diameter=d,
                                         clearance=40e-6, viscosity=0.02))
    return rotor


@pytest.fixture(scope="module")
def thermal_op(two_bearing_rotor):
    oils = {0.0: rc.EffectiveTemperature(40.0, (40.0, 100.0), (0.030, 0.005)),
            0.6: rc.EffectiveTemperature(50.0, (40.0, 100.0), (0.030, 0.005), law="walther",
                                         mixing=0.8, heat_fraction=0.9)}
    return rc.thermal_static(two_bearing_rotor, 400.0, oils), oils


def test_thermal_static_energy_balance(thermal_op):
    """Energy conservation at the thermal operating point: chi P_f = rho c_p dT (Q_r +
    Q_s / 2) to 1e-8 relative, P_f and the flows recomputed from the thermal rotor's
    bearings at its equilibrium; the iteration's tolerance (1e-9 of k dT) bounds it."""
    op, oils = thermal_op
    for st in op.static.bearings:
        th, oil = st.thermal, oils[st.x]
        heat = st.model.film_heat(st.y, st.z, 400.0)
        assert st.model.viscosity == pytest.approx(oil.viscosity(th.temperature), rel=1e-14)
        generated = oil.heat_fraction * heat.friction_power
        carried = oil.density * oil.specific_heat * th.temperature_rise * (
            heat.recirculating_flow + 0.5 * heat.side_flow)
        assert abs(generated - carried) <= 1e-8 * generated
        assert th.temperature == pytest.approx(oil.supply_temperature
                                               + oil.mixing * th.temperature_rise, rel=1e-14)
        assert th.balance <= 1e-8


def test_thermal_rotor_drives_other_analyses(thermal_op, two_bearing_rotor):
    """The thermal rotor's static solution is rc.static of it (so modal etc. run at the
    thermal point), the summary reports the temperatures, and the isothermal summary is
    unchanged (no thermal keys)."""
    op = thermal_op[0]
    again = rc.static(op.rotor, 400.0, tol=1e-12)
    # both solved to 1e-11 or better of the largest load: the journals agree far below 1e-9
    # of the largest displacement
    D = op.static.displacements
    assert np.max(np.abs(again.displacements - D)) <= 1e-9 * np.max(np.abs(D))
    summary = op.static.summary()["bearings"]
    assert [b["temperature_C"] for b in summary] == [t.temperature for t in op.bearings]
    iso = rc.static(two_bearing_rotor, 400.0).summary()["bearings"][0]
    assert "temperature_C" not in iso
    # the friction heats the film above the supply, and the hotter oil is thinner
    op, oils = thermal_op
    for t in op.bearings:
        oil = oils[t.x]
        assert t.temperature > oil.supply_temperature
        assert t.viscosity < oil.viscosity(oil.supply_temperature)


def test_thermal_errors(two_bearing_rotor):
    oil = rc.EffectiveTemperature(40.0, (40.0, 100.0), (0.030, 0.005))
    with pytest.raises(ModelError, match="no bearing there"):
        rc.thermal_static(two_bearing_rotor, 400.0, {0.3: oil})
    with pytest.raises(ModelError, match="colder point first"):
        rc.EffectiveTemperature(40.0, (100.0, 40.0), (0.005, 0.030))
    with pytest.raises(ModelError, match="mixing"):
        dataclasses.replace(oil, mixing=1.5)
    with pytest.raises(ModelError, match="deg C"):
        rc.EffectiveTemperature(400.0 + 273.15, (40.0, 100.0), (0.030, 0.005))
    brg = rc.ShortBearing("cylindrical", length=0.02, diameter=0.04, clearance=40e-6,
                          viscosity=0.02)
    with pytest.raises(ConvergenceError, match="thermal-newton"):
        rc.thermal_bearing(brg, (0.0, -2000.0), 300.0, oil, max_iter=1)




def test_thermal_bearing_in_a_problem_file(tmp_path, thermal_problem):
    """``thermal = {...}`` in a ``[[bearing]]`` table: loads into the bearing's
    ``thermal``, saves and loads back equal, and the file's ``[static]`` solves the thermal
    operating point of that bearing (the other keeps its viscosity) with the temperature in
    its summary and printout."""
    from rotorcas.analyses import static as static_analysis
    from rotorcas.runner import run_problem

    path = tmp_path / "p.toml"
    path.write_text(thermal_problem)
    prob = rc.load_problem(path)
    hot, cold = (b.model for b in prob.rotor.bearings)
    assert hot.thermal == rc.EffectiveTemperature(40.0, (40.0, 100.0), (0.03, 0.005))
    assert cold.thermal is None
    again = rc.load_problem(rc.save_problem(prob.rotor, tmp_path / "out" / "q.toml"))
    assert [b.model for b in again.rotor.bearings] == [hot, cold]
    run_problem(prob, tmp_path / "res", ["static"])
    op = rc.thermal_static(prob.rotor, 400.0)
    (state, iso) = op.static.bearings
    assert state.thermal is not None and iso.thermal is None
    assert iso.model.viscosity == 0.02
    lines = static_analysis.echo(op.static, {})
    assert "deg C" in lines[2] and len(lines) == 4
    summary = (tmp_path / "res").rglob("*.json")
    text = "".join(p.read_text() for p in summary)
    assert "temperature_C" in text
    # a bearing without a heat balance of its own refuses rather than runs isothermal
    fitted = dataclasses.replace(prob.rotor, bearing_specs=tuple(
        dataclasses.replace(b, model=b.model.fitted(rc.bearings.fit_load_deflection(
            rc.bearings.ocvirk_table(np.linspace(0.05, 0.95, 30)))))
        if b.x == 0.0 else b for b in prob.rotor.bearing_specs))
    with pytest.raises(ModelError, match="fitted or tabulated"):
        rc.thermal_static(fitted, 400.0)
