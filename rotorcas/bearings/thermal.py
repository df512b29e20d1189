"""Thermal effects by the effective-temperature method: one film temperature per bearing.

The method (Raimondi and Boyd 1958; Budynas and Nisbett, *Shigley's Mechanical Engineering
Design*, 8th ed., sec. 12-9, whose conventions are followed here) takes the film at a single
effective temperature ``T_eff``, found from a heat balance over the whole film:

- the friction power ``P_f`` (the journal's torque times its spin) heats the oil;
- the side flow ``Q_s`` (leaking out of the bearing ends over the pressurised film) leaves at
  the mean temperature rise ``dT / 2``, the recirculating flow ``Q_r = Q - Q_s`` (leaving the
  pressurised film at its trailing edge) at the full rise ``dT``, and both are replaced by
  supply oil at ``T_supply``:

      chi P_f = rho c_p dT (Q_r + Q_s / 2) = rho c_p dT (Q - Q_s / 2),

  ``chi`` the fraction of the friction heat the oil carries (1: adiabatic, the bush and the
  journal conduct nothing away);
- the effective temperature is ``T_eff = T_supply + k dT`` with ``k`` the mixing coefficient
  (``k = 0.5``, the mean of inlet and outlet, is Shigley's ``T_av``; values up to 1 model
  hot-oil carry-over, the outlet temperature mixing back into the inlet);
- the viscosity is the oil's at ``T_eff`` (:class:`EffectiveTemperature` holds the law).

:func:`film_heat_short` and :func:`film_heat_finite` compute ``P_f``, ``Q_s``, ``Q_r`` and
``Q`` of a short or a finite film at a journal position (:class:`FilmHeat`); the fixed point
with the static equilibrium is :func:`rotorcas.equilibrium.thermal.thermal_equilibrium`.

Shear stress on the journal
---------------------------
``tau = eta Omega R / h + (h / 2R) dp/dtheta`` (Couette plus Poiseuille).  The Couette term is
integrated over the full 360 deg of lands, the cavitated region included as if full of oil
(Raimondi and Boyd's convention: their friction variable tends to Petroff's
``2 pi^2 S`` as eps -> 0, the full-film value); grooves carry no shear (deep).  The Poiseuille
term lives where the film is pressurised.  Short film: ``int p dx = -(eta Omega L^3 / 2 h^3)
dh/dtheta`` on the converging arcs, so its part is ``(eta Omega L^3 / 4) int (dh/dtheta)^2 /
h^3 dtheta`` (for a plain bore it is ``e W sin(attitude) / (2 R)``, the textbook form).  The
line pressures of converging steps in the short film carry no Poiseuille shear here (a limit:
the pocket's and offset lobes' friction is the Couette part plus the smooth arcs').

Flows
-----
Short film (steady): the pressure is positive where h decreases in the direction of rotation;
by continuity the side flow of each such stretch is the drop of its Couette flow,
``Omega R L (h_start - h_end) / 2`` (steps included), its inflow ``Omega R L h_start / 2``
and its recirculating flow ``Omega R L h_end / 2``.  Finite film: the side flow is
``h^3 / (12 eta) dp/dx`` at both ends (a second-order one-sided difference, exact for the
parabolic axial profile), the recirculating flow the flux through every rupture face (a
pressurised land cell followed by a cavitated one) plus the flux from a land cell into a
supply groove, integrated over the length; ``Q = Q_s + Q_r``.  The rupture flux is the
film's own face flux, Couette ``Omega R h / 2`` plus the pressure flow from the last film
cell into the cavitated one, for Swift-Stieber cavitation (the pressure flow vanishes with
the cell, ``dp/dtheta = 0`` at the rupture, but the rupture lies within a cell of the face:
at L/D = 1, eps 0.8, 48 x 8, the face flux is 0.45 % off the converged rupture flow, its
Couette part alone 4.3 %), and the Couette flow for Guembel's (whose clipped pressure has no
rupture condition).  Where the film ends on a step of the bore, the flux is that of the
film side: for the default Swift-Stieber film (``quadrature="edges"``), whose step faces
carry a pressure of their own, through the film cell's half cell to the face at ``p = 0``;
for the cells-only film the Rayleigh step's face flux (its conductance and Couette
thickness); the two agree to 0.5-0.7 % in ``Q_r`` on the pocket and offset-halves bores
(the face-mean thickness used before put the cells-only ``Q_r`` 78 % high there, and the
default film's end on the face went uncounted).

The film of a plain full bearing is the Swift-Stieber one all round: it starts upstream of
h_max (36-42 deg at L/D = 1, eps 0.2-0.8), where the film's pressure and its gradient rise
from zero, and its inflow is the Couette flow there.  Raimondi and Boyd's table instead
starts the film at h_max with ``p = 0`` (and a rising pressure, whose back-flow reduces the
inflow): at L/D = 1, eps 0.2-0.8, this film's ``Q`` is 2-11 % and its ``Q_s`` 8-13 % above
the table's, with the same recirculating flow; an independent solver reproduces both (the
table to its three digits with their film start; ``tests/bearings/test_thermal.py``).

Limits
------
One temperature per film: no circumferential or axial temperature field, no heat conduction
into the bush or the shaft other than through ``chi``, no viscosity variation across the
film, no pressure-viscosity effect; laminar flow.  The temperature is a steady value: the
thermal time constant of a bearing (seconds to minutes) far exceeds a vibration period, so
the dynamics at the thermal operating point use the effective viscosity frozen, and a
transient does not heat or cool the film.  The Walther law is for mineral oils between
their pour point and about 150 deg C.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np

from .._validate import choice, finite, fmt, positive
from ..errors import ModelError
from ..schema import LIST, NUM, STR, param
from .geometry import TWO_PI, Bore
from .reynolds import step_faces

__all__ = ["LAWS", "EffectiveTemperature", "FilmHeat", "film_heat_finite", "film_heat_short"]

#: the viscosity-temperature laws :class:`EffectiveTemperature` knows
LAWS = ("exponential", "walther")

_KELVIN = 273.15


@dataclass(frozen=True)
class FilmHeat:
    """Friction and flows of a film at one journal position and speed.

    Attributes
    ----------
    friction_power : float
        Power the journal spends against the film's shear, W (``friction_force * Omega R``).
    friction_force : float
        Circumferential shear force on the journal, N (friction torque over R).
    couette_force, poiseuille_force : float
        Its Couette (``eta U / h``) and pressure-gradient parts, N.
    side_flow : float
        ``Q_s``: oil leaving through both bearing ends, m^3/s.
    recirculating_flow : float
        ``Q_r``: oil leaving the pressurised film at its trailing edges, m^3/s.
    inflow : float
        ``Q = Q_s + Q_r``: oil entering the pressurised film, m^3/s.
    """

    friction_power: float
    friction_force: float
    couette_force: float
    poiseuille_force: float
    side_flow: float
    recirculating_flow: float
    inflow: float


@dataclass(frozen=True)
class EffectiveTemperature:
    """The effective-temperature model of one bearing's film (module notes: the heat balance).

    Parameters
    ----------
    supply_temperature : float
        ``T_supply``, deg C: temperature of the oil supplied to the bearing.
    temperatures, viscosities : (float, float)
        Two points of the oil's viscosity-temperature curve, temperatures (deg C, rising)
        and dynamic viscosities (Pa s), e.g. from its data sheet at 40 and 100 deg C; the law
        passes through both.
    law : {"exponential", "walther"}
        "exponential" (Reynolds): ``eta = eta_1 exp(-beta (T - T_1))``, ``beta`` from the
        two points.  "walther" (ASTM D341): ``log10 log10(nu + 0.7) = A - B log10(T + 273.15)``
        with the kinematic viscosity ``nu = eta / density`` in mm^2/s (cSt), A and B from the
        two points; the mineral-oil standard, which the exponential law matches only near
        its two points.
    density : float
        rho, kg/m^3 (default 861, Shigley's value for mineral oil).
    specific_heat : float
        c_p, J/(kg K) (default 1760, Shigley's value; ``rho c_p = 1.515e6 J/(m^3 K)``).
    mixing : float
        k in ``T_eff = T_supply + k dT``, in (0, 1] (default 0.5: Shigley's ``T_av``).
    heat_fraction : float
        chi, the fraction of the friction power the oil carries away, in (0, 1] (default 1:
        adiabatic).

    Examples
    --------
    >>> th = EffectiveTemperature(40.0, temperatures=(40.0, 100.0), viscosities=(0.030, 0.005))
    >>> round(th.viscosity(40.0), 6), round(th.viscosity(100.0), 6)
    (0.03, 0.005)
    >>> w = EffectiveTemperature(40.0, (40.0, 100.0), (0.030, 0.005), law="walther")
    >>> round(1e3 * th.viscosity(70.0), 2), round(1e3 * w.viscosity(70.0), 2)   # mPa s
    (12.25, 10.42)
    """

    supply_temperature: float = param(kind=NUM, unit="deg C", help="temperature of the "
                                      "supplied oil")
    temperatures: tuple[float, float] = param(kind=LIST, unit="deg C", help="two temperatures "
                                              "of the viscosity law's points, rising")
    viscosities: tuple[float, float] = param(kind=LIST, unit="Pa s", help="the oil's dynamic "
                                             "viscosities at those temperatures")
    law: str = param("exponential", kind=STR, help="viscosity-temperature law through the two "
                                                   "points: " + ", ".join(LAWS))
    density: float = param(861.0, kind=NUM, unit="kg/m^3", help="oil density rho")
    specific_heat: float = param(1760.0, kind=NUM, unit="J/(kg K)",
                                 help="oil specific heat c_p")
    mixing: float = param(0.5, kind=NUM, help="k in T_eff = T_supply + k dT, in (0, 1]")
    heat_fraction: float = param(1.0, kind=NUM, help="fraction chi of the friction power the "
                                                     "oil carries, in (0, 1] (1: adiabatic)")

    def __post_init__(self) -> None:
        t_s = finite("supply_temperature", self.supply_temperature)
        if not -60.0 <= t_s <= 400.0:
            raise ModelError(f"supply_temperature={fmt(t_s)} deg C is outside [-60, 400] deg C: "
                             f"give the oil's supply temperature in deg C (not K or deg F)")
        object.__setattr__(self, "supply_temperature", t_s)
        choice("viscosity law", self.law, LAWS)
        pair = []
        for name in ("temperatures", "viscosities"):
            v = getattr(self, name)
            if isinstance(v, str | bytes) or not hasattr(v, "__len__") or len(v) != 2:
                raise ModelError(
                    f"{name} must be two numbers (the viscosity law's two points: temperatures "
                    f"deg C, viscosities Pa s, e.g. temperatures=(40, 100), viscosities=(0.030, "
                    f"0.005)), got {fmt(v)}")
            pair.append(tuple(finite(name, x) for x in v))
        (t1, t2), (e1, e2) = pair
        e1, e2 = positive("viscosities", e1), positive("viscosities", e2)
        if not t1 < t2 or not e1 > e2:
            raise ModelError(
                f"the viscosity points ({fmt(t1)} deg C, {fmt(e1)} Pa s), ({fmt(t2)} deg C, "
                f"{fmt(e2)} Pa s) must be in rising temperature with falling viscosity (an "
                f"oil thins as it heats): give the colder point first")
        object.__setattr__(self, "temperatures", (t1, t2))
        object.__setattr__(self, "viscosities", (e1, e2))
        object.__setattr__(self, "density", positive("density", self.density))
        object.__setattr__(self, "specific_heat", positive("specific_heat", self.specific_heat))
        for name in ("mixing", "heat_fraction"):
            v = finite(name, getattr(self, name))
            if not 0.0 < v <= 1.0:
                raise ModelError(f"{name} must be in (0, 1], got {fmt(v)}")
            object.__setattr__(self, name, v)
        if self.law == "walther":
            for t, e in ((t1, e1), (t2, e2)):
                nu = e / self.density * 1e6
                if nu <= 0.3 or t + _KELVIN <= 0.0:
                    raise ModelError(
                        f"the Walther law needs kinematic viscosities above 0.3 mm^2/s, got "
                        f"{nu:.3g} mm^2/s at {fmt(t)} deg C (viscosity {fmt(e)} Pa s, density "
                        f"{fmt(self.density)} kg/m^3): check the units (Pa s, kg/m^3)")

    @property
    def beta(self) -> float:
        """"exponential": the temperature-viscosity coefficient ``beta``, 1/K."""
        (t1, t2), (e1, e2) = self.temperatures, self.viscosities
        return math.log(e1 / e2) / (t2 - t1)

    def _walther(self) -> tuple[float, float]:
        (t1, t2), (e1, e2) = self.temperatures, self.viscosities
        w1, w2 = (math.log10(math.log10(e / self.density * 1e6 + 0.7)) for e in (e1, e2))
        l1, l2 = math.log10(t1 + _KELVIN), math.log10(t2 + _KELVIN)
        b = (w1 - w2) / (l2 - l1)
        return w1 + b * l1, b

    def viscosity(self, temperature: float) -> float:
        """Dynamic viscosity eta at ``temperature`` (deg C), Pa s."""
        t = finite("temperature", temperature)
        t1, e1 = self.temperatures[0], self.viscosities[0]
        if self.law == "exponential":
            return e1 * math.exp(-self.beta * (t - t1))
        if t + _KELVIN <= 0.0:
            raise ModelError(f"temperature {fmt(t)} deg C is below absolute zero")
        a, b = self._walther()
        nu = 10.0 ** (10.0 ** (a - b * math.log10(t + _KELVIN))) - 0.7
        return nu * 1e-6 * self.density

    def temperature_rise(self, heat: FilmHeat) -> float:
        """``dT`` of the heat balance for a film's friction and flows, K."""
        carried = heat.recirculating_flow + 0.5 * heat.side_flow
        if not carried > 0.0:
            raise ModelError(
                "the film carries no oil out of its pressurised region (side and recirculating "
                "flow are 0: the journal is centred and unloaded, or not spinning); the heat "
                "balance has no temperature rise to give")
        return self.heat_fraction * heat.friction_power / (
            self.density * self.specific_heat * carried)

    def heat_carried(self, heat: FilmHeat, rise: float) -> float:
        """Heat the oil carries away at a temperature rise ``rise``, W:
        ``rho c_p rise (Q_r + Q_s / 2)``."""
        return self.density * self.specific_heat * rise * (
            heat.recirculating_flow + 0.5 * heat.side_flow)


# ------------------------------------------------------------------------------ the films
def _thickness(arc: Any, y: float, z: float, phi: float) -> float:
    return arc.clearance - (y - arc.offset[0]) * math.cos(phi) - (z - arc.offset[1]) * math.sin(
        phi)


def _slope(arc: Any, y: float, z: float, phi: float) -> float:
    """dh/dphi on an arc."""
    return (y - arc.offset[0]) * math.sin(phi) - (z - arc.offset[1]) * math.cos(phi)


def _quad(f: Any, a: float, b: float, points: list[float]) -> float:
    from scipy import integrate  # on first use: import rotorcas does not need it

    inside = sorted(p for p in points if a < p < b)
    val, _ = integrate.quad(f, a, b, points=inside or None, epsabs=0.0, epsrel=1e-12,
                            limit=400)
    return float(val)


def _critical(arc: Any, y: float, z: float) -> list[float]:
    """Angles in the arc's range (unwrapped from its start) where h is extreme."""
    g = math.atan2(z - arc.offset[1], y - arc.offset[0])
    out = []
    for c in (g, g + math.pi):
        u = arc.start + (c - arc.start) % TWO_PI
        if arc.start < u < arc.start + arc.extent:
            out.append(u)
    return out


def _couette_integral(bore: Bore, y: float, z: float) -> float:
    """``int dphi / h`` over the lands (grooves excluded), 1/m."""
    total = 0.0
    for i, arc in enumerate(bore.arcs):
        if i in bore.grooves:
            continue
        total += _quad(lambda p, a=arc: 1.0 / _thickness(a, y, z, p), arc.start,
                       arc.start + arc.extent, _critical(arc, y, z))
    return total


def film_heat_short(brg: Any, y: float, z: float, speed: float) -> FilmHeat:
    """:class:`FilmHeat` of a :class:`~rotorcas.ShortBearing` at a steady journal position
    (module notes)."""
    bore, R, L, eta = brg.bore, brg.radius, brg.length, brg.viscosity
    couette = eta * speed * R**2 * L * _couette_integral(bore, y, z)
    pois = 0.0
    values: list[float] = []  # h at the breakpoints round the bore, both sides of each step
    for arc in bore.arcs:
        crit = _critical(arc, y, z)
        pois += _quad(lambda p, a=arc: min(_slope(a, y, z, p), 0.0) ** 2
                      / _thickness(a, y, z, p) ** 3, arc.start, arc.start + arc.extent, crit)
        for p in (arc.start, *crit, arc.start + arc.extent):
            values.append(_thickness(arc, y, z, p))
    pois *= 0.25 * eta * speed * L**3
    v = [values[0]]
    scale = max(abs(h) for h in values)
    for h in values[1:]:
        if abs(h - v[-1]) > 1e-13 * scale:
            v.append(h)
    if len(v) > 1 and abs(v[-1] - v[0]) <= 1e-13 * scale:
        v.pop()
    unit = 0.5 * speed * R * L
    if len(v) == 1:  # h constant round the bore (journal centred in a plain bore): no film
        side, inflow = 0.0, unit * v[0]
    else:
        n = len(v)
        side = unit * sum(max(0.0, v[k] - v[(k + 1) % n]) for k in range(n))
        inflow = unit * sum(v[k] for k in range(n)
                            if v[k] > v[k - 1] and v[k] > v[(k + 1) % n])
    force = couette + pois
    return FilmHeat(friction_power=force * speed * R, friction_force=force,
                    couette_force=couette, poiseuille_force=pois, side_flow=side,
                    recirculating_flow=inflow - side, inflow=inflow)


def film_heat_finite(brg: Any, y: float, z: float, speed: float) -> FilmHeat:
    """:class:`FilmHeat` of a :class:`~rotorcas.FiniteBearing` at a steady journal position,
    from its film pressure on the grid (module notes)."""
    bore, R, L, eta = brg.bore, brg.radius, brg.length, brg.viscosity
    theta, _, p = brg.pressure(y, z, 0.0, 0.0, speed)
    g = brg.film_grid
    n, m = g.n_theta, g.n_axial
    dx, dth = L / m, g.dtheta
    r = np.asarray(g.ratios, dtype=float)  # each cell's width over dth (1: uniform cells)
    r_next = np.roll(r, -1)
    groove = np.asarray(g.groove, dtype=bool)
    h = np.array([_thickness(bore.arcs[a], y, z, t) for a, t in zip(g.arc_centre, theta,
                                                                      strict=True)])
    # face i + 1/2 between cells i and i + 1: the mean of its one-sided thicknesses
    hf = np.array([0.5 * (_thickness(bore.arcs[a], y, z, f) + _thickness(bore.arcs[b], y, z, f))
                   for a, b, f in zip(g.arc_left, g.arc_right, g.faces, strict=True)])
    couette = eta * speed * R**2 * L * _couette_integral(bore, y, z)
    # Simpson's rule along the length (m even)
    w = np.ones(m + 1)
    w[1:m:2], w[2:m:2] = 4.0, 2.0
    w *= dx / 3.0
    pbar = p @ w
    land = ~groove & ~np.roll(groove, -1)
    # a Swift-Stieber film with the step faces' pressures (quadrature "edges"): each side of
    # a step face reaches the face's own pressure through its half cell, with its own h
    # the step faces and their one-sided thicknesses
    steps = np.array(step_faces(bore, g), dtype=int)
    hl = np.array([_thickness(bore.arcs[g.arc_left[i]], y, z, g.faces[i]) for i in steps])
    hr = np.array([_thickness(bore.arcs[g.arc_right[i]], y, z, g.faces[i]) for i in steps])
    # the cells-only film's own flux through a step face (the Rayleigh step's, module notes
    # of reynolds): conductance h_k^3 = (r_L + r_R) / (r_L h_L^-3 + r_R h_R^-3) over the
    # centres' distance, Couette thickness h* (r the half cells' widths, 1 on uniform cells)
    h3k, hstar = np.asarray(hf, dtype=float) ** 3, np.asarray(hf, dtype=float).copy()
    rl, rr = r[steps], r_next[steps]
    h3k[steps] = (rl + rr) / (rl * hl**-3 + rr * hr**-3)
    hstar[steps] = (rl * hl**-2 + rr * hr**-2) / (rl * hl**-3 + rr * hr**-3)
    gap = 0.5 * dth * (r + r_next)  # from centre i to centre i + 1
    # the film with the step faces' own pressures (its faces are the steps; none otherwise)
    faces, pface = brg.step_face_pressure(y, z, 0.0, 0.0, speed)
    if not faces.size:
        hl, hr = hl[:0], hr[:0]
    on_face = np.zeros(n, dtype=bool)
    on_face[faces] = True
    pois = 0.5 * float(np.sum((hf * (np.roll(pbar, -1) - pbar))[land & ~on_face]))
    fbar = pface @ w
    pois += 0.5 * float(np.sum(hl * (fbar - pbar[faces]) + hr * (pbar[(faces + 1) % n] - fbar)))
    dpdx = (4.0 * p[:, 1] - p[:, 2]) / (2.0 * dx)
    side = 2.0 * float(np.sum((h**3 / (12.0 * eta) * dpdx * R * dth * r)[~groove]))
    # recirculating flow per unit length at each axial node: ruptures and land-to-groove faces
    nxt = np.roll(np.arange(n), -1)
    swift = brg.cavitation == "reynolds"
    q = np.zeros(m + 1)
    for j in range(1, m):
        col = p[:, j]
        film = (col > 0.0) & ~groove
        rupture = film & (col[nxt] <= 0.0) & ~groove[nxt]
        into = ~groove & groove[nxt]
        # Swift-Stieber: the film's own flux through the rupture face, Couette plus the
        # pressure flow from the last film cell into the cavitated one (p = 0), which the
        # discrete continuity balances (first order without it: the rupture lies within a
        # cell of the face); Guembel: the Couette flow (its clipped pressure has no
        # rupture condition; the face term would tend to half the pressure flow at h_min)
        rupture &= ~on_face
        q[j] = 0.5 * speed * R * float(np.sum(hstar[rupture]))
        if swift:
            q[j] += float(np.sum(h3k[rupture] / (12.0 * eta * R) * col[rupture]
                                 / gap[rupture]))
        # a step face with its own pressure: a film that ends on it (p = 0 there, whatever
        # the far cell holds) carries the film side's flux through its half cell; one that
        # crosses it and ends in the far cell, the far side's from the face
        left = film[faces]
        ends = left & (pface[:, j] <= 0.0)
        beyond = left & (pface[:, j] > 0.0) & (col[(faces + 1) % n] <= 0.0)
        q[j] += float(np.sum(0.5 * speed * R * hl[ends] + hl[ends] ** 3 / (12.0 * eta * R)
                             * col[faces[ends]] / (0.5 * dth * r[faces[ends]])))
        q[j] += float(np.sum(0.5 * speed * R * hr[beyond] + hr[beyond] ** 3
                             / (12.0 * eta * R) * pface[beyond, j]
                             / (0.5 * dth * r_next[faces[beyond]])))
        q[j] += float(np.sum(0.5 * speed * R * hf[into]
                             - hf[into] ** 3 / (12.0 * eta * R) * (col[nxt][into] - col[into])
                             / (0.5 * dth * r[into])))
    q[0], q[m] = q[1], q[m - 1]  # p = 0 all round at the ends: the rupture's limit
    recirc = float(q @ w)
    if not np.any(p > 0.0):  # no pressurised film at all (centred, unloaded)
        recirc = 0.5 * speed * R * L * float(np.min(h[~groove]))
    force = couette + pois
    return FilmHeat(friction_power=force * speed * R, friction_force=force,
                    couette_force=couette, poiseuille_force=pois, side_flow=side,
                    recirculating_flow=recirc, inflow=side + recirc)
