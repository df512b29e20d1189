"""Mass-conserving cavitation (Elrod-Adams, after Jakobsson-Floberg and Olsson) on the
finite film's grid.

Model
-----
Where the film is full it obeys the Reynolds equation of :mod:`rotorcas.bearings.reynolds`;
where it has ruptured the pressure is the cavitation pressure ``p_c`` and the gap holds a
fraction ``theta`` of liquid (the rest gas or vapour), carried round by the surfaces at their
mean speed.  One conservation law holds everywhere, in the film's scaling
(``P = p delta^2 / (eta R^2)``, ``H = h / delta``):

    d/dt(12 theta H) + d/dtheta(6 Omega theta H - H^3 dP/dtheta) - R^2 d/dx(H^3 dP/dx) = 0,

with ``P >= P_c``, ``0 <= theta <= 1`` and ``(P - P_c)(1 - theta) = 0``: the complementarity
of Elrod and Adams (1974).  The universal variable ``Phi`` (``P = P_c + max(Phi, 0)``,
``theta = 1 + min(Phi, 0)``) makes it one unknown per cell.  Rupture (``dP/dn = 0``) and
reformation (the flux jump ``h^3/(12 eta) dp/dn = (1 - theta) h V_n`` at a boundary moving
at ``V_n``) are not imposed: the conservation law gives them, which is what Swift-Stieber's
``P >= 0`` everywhere cannot do (it creates and destroys liquid at the reformation boundary).

Discretisation
--------------
The finite volumes of :mod:`rotorcas.bearings.reynolds` (the same cells, face conductances
and ``H*`` at the steps; central differences along x, ``P = 0`` at the ends, the mid-plane
symmetry), with the Couette flux ``6 Omega H* theta`` taken from the upwind cell (the
cavitated zone is a pure transport: first order there, second order in the full film, where
``theta = 1``) and the content ``theta H`` of a cell at its centre.  Over a time step the
content is marched in conservation form, by BDF2 after an implicit Euler first step,

    12 (3 c^{n+1} - 4 c^n + c^{n-1}) / (2 dt) + (div q)^{n+1} = 0,    c = theta H,

which is implicit Euler with the step ``2 dt / 3`` from ``(4 c^n - c^{n-1}) / 3``, so one
solver serves both.  The liquid in the bearing changes by exactly what crosses its ends and
grooves (to round-off: :attr:`FilmMarch.balance`).  In a full film the content rate is the
squeeze of the journal's motion over the step (BDF2 of the positions).  A quasi-static form
(:meth:`ElrodAdamsFilm.state`) replaces the content rate by ``12 theta dH/dt`` (the liquid
fraction frozen over an instant): the memoryless force of the film at a journal state,
exact for a steady journal; for a moving one it is an approximation (the frequency of the
motion decides how the liquid's transport answers), and when the journal squeezes a
cavitated zone faster than the surfaces carry its liquid away it has no solution.

Solution
--------
For a given split of the cells into full ones (unknown ``P``, ``theta = 1``) and cavitated
ones (unknown ``theta``, ``P = P_c``) the equations are linear; the split is found by the
semismooth Newton iteration on ``Phi``: solve, then a full cell whose pressure fell below
``P_c`` cavitates and a cavitated cell whose fraction rose above 1 fills, until the split
repeats (a cycle is reported, :func:`solve_split`).  The matrix of every split of a time
step is a nonsingular M-matrix when the film has a supply (grooves at their pressure, or
ends above the cavitation pressure): off-diagonals are non-positive and each column sums to
its content term, positive (for a steady film to zero, but for the cells next to a
boundary).  Without a supply (``p_c = 0`` on a plain bore)
liquid only leaves the bearing: a steady film would be empty and the problem is singular,
which :class:`ElrodAdamsFilm` refuses.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from functools import cached_property
from typing import cast

import casadi as ca
import numpy as np

from ..compiled import fast
from ..errors import ConvergenceError, ModelError
from .active_set import until_settled
from .cells import FilmGrid, uniform_cells
from .geometry import Bore
from .reynolds import _axial, face_fields

__all__ = ["ElrodAdamsFilm", "FilmMarch", "FilmState", "FilmStep", "jfo_residual",
           "solve_split"]


def jfo_residual(g: FilmGrid, radius: float, length: float, k, hs, Hc3, rate, const,
                 speed, u, mask, Pc, Ps):
    """The discrete conservation law on the half length, affine in ``u`` for a given split.

    Parameters
    ----------
    g : FilmGrid
    radius, length : float
    k, hs : list of SX (n_theta)
        Face conductances and Couette thicknesses of faces i + 1/2.
    Hc3 : list of SX (n_theta)
        Cell-centre H^3 (the axial conductance).
    rate : list of SX (n_theta)
        Coefficient of ``theta`` in the content rate of cell ring i (times ``dtheta^2``):
        ``12 H^{n+1} / dt`` marching, ``12 dH/dt`` quasi-static.
    const : SX (n_theta * n_axial / 2)
        The constant part of the content rate of each cell (``-12 theta^n H^n / dt``
        marching, 0 quasi-static), times ``dtheta^2``.
    speed : SX
        Spin speed, rad/s (the mean surface speed over R).
    u : SX (n)
        Unknowns: ``P - P_c`` of a full cell, ``theta`` of a cavitated one.
    mask : SX (n)
        1 for a full cell, 0 for a cavitated one (groove cells are full).
    Pc, Ps : float or SX
        Cavitation and supply pressures, dimensionless.

    Returns
    -------
    SX (n)
        Residual rows (groove rows ``u - (P_s - P_c)``).
    """
    n, m = g.n_theta, g.n_axial // 2
    rho = radius**2 * g.dtheta**2 / (length / g.n_axial) ** 2
    wp, wm = ca.fmax(speed, 0.0), ca.fmin(speed, 0.0)
    P = [[Pc + mask[i * m + j] * u[i * m + j] for j in range(m)] for i in range(n)]
    th = [[mask[i * m + j] + (1.0 - mask[i * m + j]) * u[i * m + j] for j in range(m)]
          for i in range(n)]
    out = []
    for i in range(n):
        ip, im = (i + 1) % n, i - 1
        for j in range(m):
            r = i * m + j
            if g.groove[i]:
                out.append(u[r] - (Ps - Pc))
                continue
            half = 0.5 if j == m - 1 else 1.0
            ax = rho * Hc3[i]
            circ = (k[im] + k[i]) * P[i][j] - k[im] * P[im][j] - k[i] * P[ip][j]
            # along x: the end (j = -1) is at P = 0; the mid-plane row mirrors j = m - 2
            left = P[i][j - 1] if j > 0 else 0.0
            axial = 2.0 * ax * P[i][j] - ax * left - ax * (P[i][j + 1] if j < m - 1 else left)
            couette = 6.0 * g.dtheta * (hs[i] * (wp * th[i][j] + wm * th[ip][j])
                                        - hs[im] * (wp * th[im][j] + wm * th[i][j]))
            out.append(half * (circ + axial + couette + rate[i] * th[i][j] + const[r]))
    return ca.vertcat(*out)


def solve_split(system, groove: np.ndarray, mask: np.ndarray | None = None,
                iterations: int = 50, factor: bool = False):
    """The semismooth Newton iteration on the universal variable.

    Parameters
    ----------
    system : callable
        ``mask -> (J, b)``: the residual ``J u + b`` of the split ``mask`` (scipy sparse J).
    groove : ndarray of bool
        Cells held full (supply grooves).
    mask : ndarray, optional
        The split to start from (default: every cell full); a march passes the previous
        step's.
    iterations : int
        Most linear solves before :class:`~rotorcas.errors.ConvergenceError`.

    factor : bool
        Also return the LU factors of the final split's matrix (for derivatives).

    Returns
    -------
    u, mask : ndarray
        The unknowns (``P - P_c`` of full cells, ``theta`` of cavitated ones) and the split.
    solves : int
        Linear solves taken (the last one changed nothing).
    lu : scipy.sparse.linalg.SuperLU
        With ``factor=True``, the factors of the final matrix.
    """
    import scipy.sparse.linalg as spl

    mask = np.ones(groove.size) if mask is None else np.asarray(mask, dtype=float).copy()
    mask[groove] = 1.0
    seen = {mask.tobytes()}
    for it in range(1, iterations + 1):
        J, b = system(mask)
        lu = None
        try:
            lu = spl.splu(J)
            u = lu.solve(-b)
        except RuntimeError:  # exactly singular
            u = np.full(b.shape, np.nan)
        if not np.all(np.isfinite(u)):
            raise ConvergenceError(
                "the Elrod-Adams film's linear solve gave a non-finite state: the film has "
                "no supply that reaches its cavitated cells (a singular split)",
                solver="elrod-adams", status="singular")
        new = np.where(mask > 0.5, u > 0.0, u > 1.0).astype(float)
        new[groove] = 1.0
        if np.array_equal(new, mask):
            return (u, mask, it, lu) if factor else (u, mask, it)
        switched = int(np.sum(new != mask))
        if new.tobytes() in seen:
            raise ConvergenceError(
                f"the Elrod-Adams split cycles ({switched} cells switch back and forth between "
                "full and cavitated): the equations have no solution with the liquid "
                "fraction held as it is, which happens to the quasi-static film (fraction "
                "frozen) when the journal squeezes a cavitated zone faster than the "
                "surfaces carry its liquid away; march the film instead (ElrodAdamsFilm."
                "step, or rc.simulate), or shorten the time step of a march",
                solver="elrod-adams", status="cycling")
        seen.add(new.tobytes())
        mask = new
    raise ConvergenceError(
        f"the Elrod-Adams split (full / cavitated cells) has not settled after {iterations} "
        f"solves ({switched} cells switched at the last); shorten the time step or raise "
        "iterations",
        solver="elrod-adams", status="not_converged")


@dataclass(frozen=True)
class FilmState:
    """The film at one instant.

    Attributes
    ----------
    pressure : ndarray (n_theta, n_axial / 2)
        Film pressure, Pa (the cavitation pressure in the cavitated cells), at the cell
        centres and the axial nodes from the end to the mid-plane.
    fraction : ndarray (n_theta, n_axial / 2)
        Liquid fraction theta (1 in the full film).
    force : ndarray (2,)
        Film force on the journal (F_Y, F_Z), N.
    solves : int
        Linear solves the split took.
    """

    pressure: np.ndarray
    fraction: np.ndarray
    force: np.ndarray
    solves: int


@dataclass(frozen=True)
class FilmStep:
    """One time step of the film (:meth:`ElrodAdamsFilm.step`).

    Attributes
    ----------
    force : ndarray (2,)
        Film force on the journal at the end of the step, N.
    jacobian : ndarray (2, 2) or None
        Its derivative in the journal position (y, z) at the end of the step, N/m (the
        content at the start held), when asked for.
    content : ndarray or None
        ``theta H`` of every cell at the end of the step (the next step's start); None for
        a step taken with ``record=False``.
    mask : ndarray
        The split (1 full, 0 cavitated).
    state : FilmState
        Pressure and liquid fraction.
    outflow : float or None
        Net flow out through the ends and grooves at the end of the step, m^3/s (None with
        ``record=False``).
    scheme : str
        "bdf2" or "euler": the content rate the step took (BDF2 falls back to Euler where
        its liquid would turn negative).
    """

    force: np.ndarray
    jacobian: np.ndarray | None
    content: np.ndarray | None
    mask: np.ndarray
    state: FilmState
    outflow: float | None
    scheme: str = "euler"


@dataclass(frozen=True)
class FilmMarch:
    """A film marched through a prescribed journal motion (:meth:`ElrodAdamsFilm.march`).

    Attributes
    ----------
    times : ndarray (N,)
        s.
    force : ndarray (N, 2)
        Film force on the journal, N (the first row at the initial steady film).
    volume : ndarray (N,)
        Liquid in the film over the lands (the grooves are the supply), m^3.
    outflow : ndarray (N - 1,)
        Net flow out through the ends and the grooves at the end of each step, m^3/s
        (negative where the grooves supplied more than the ends lost).
    cavitated : ndarray (N,)
        Fraction of the film's area that is cavitated.
    fraction : ndarray (N, n_theta, n_axial / 2)
        The liquid fraction at every instant.
    pressure : ndarray (N, n_theta, n_axial / 2)
        Film pressure, Pa.
    schemes : tuple of str
        The content rate of each step ("euler" or "bdf2", :meth:`ElrodAdamsFilm.step`).
    """

    times: np.ndarray
    force: np.ndarray
    volume: np.ndarray
    outflow: np.ndarray
    cavitated: np.ndarray
    fraction: np.ndarray
    pressure: np.ndarray
    schemes: tuple[str, ...] = ()

    @property
    def balance(self) -> float:
        """The discrete liquid balance: the largest ``|rate + outflow|`` over the steps
        relative to the largest ``|outflow|``, ``rate`` each step's content rate of the
        film volume (BDF2's ``(3 V^{n+1} - 4 V^n + V^{n-1}) / (2 dt)``, or Euler's).
        Round-off for this scheme: the film gains or loses exactly what crosses its ends
        and grooves."""
        V, dt = self.volume, np.diff(self.times)
        rate = np.diff(V) / dt
        for k, sch in enumerate(self.schemes):
            if sch == "bdf2" and k >= 1:
                rate[k] = (3.0 * V[k + 1] - 4.0 * V[k] + V[k - 1]) / (2.0 * dt[k])
        ref = max(float(np.max(np.abs(self.outflow))), float(np.max(np.abs(rate))), 1e-300)
        return float(np.max(np.abs(rate + self.outflow))) / ref


@dataclass(frozen=True, eq=False)
class ElrodAdamsFilm:
    """The finite film with mass-conserving (Elrod-Adams) cavitation.

    Parameters
    ----------
    bore : Bore
        The bore (its ``h0``, arcs and grooves).
    grid : FilmGrid
        The cells (:func:`rotorcas.bearings.reynolds.film_grid`).
    radius, length, viscosity : float
        Journal radius (m), bearing length (m) and viscosity (Pa s).
    supply_pressure : float
        Gauge pressure in the supply grooves, Pa (the bore's ``grooves``; none on a plain
        bore).
    cavitation_pressure : float
        Gauge pressure of the cavitated film, Pa, at or below the ambient pressure at the
        ends (0).  Below it (a bearing in an oil bath at atmospheric pressure cavitates
        near absolute zero: about -1e5 Pa) the ends feed the cavitated zone; at it, only the
        grooves can, and a plain bore at ``cavitation_pressure = 0`` would run dry: refused.
    iterations : int
        Most linear solves of the split at one state.

    Examples
    --------
    >>> import numpy as np
    >>> from rotorcas.bearings.geometry import axial_groove_bore
    >>> from rotorcas.bearings.reynolds import film_grid
    >>> bore = axial_groove_bore(30e-6, grooves=1, width=np.radians(20), start=np.pi / 2)
    >>> film = ElrodAdamsFilm(bore, film_grid(bore, 54, 8), 0.01, 0.01, 0.03)
    >>> s = film.state(0.0, -0.6 * 30e-6, 0.0, 0.0, 500.0)   # eps 0.6, load down
    >>> bool(s.force[1] > 0), float(s.fraction.min()) < 0.5   # it carries; it cavitated
    (True, True)
    """

    bore: Bore
    grid: FilmGrid
    radius: float
    length: float
    viscosity: float
    supply_pressure: float = 0.0
    cavitation_pressure: float = 0.0
    iterations: int = 50

    def __post_init__(self) -> None:
        uniform_cells(self.grid, "the Elrod-Adams film")
        if not isinstance(self.iterations, int | np.integer) or self.iterations < 1:
            raise ModelError(f"iterations must be a positive integer, got {self.iterations!r}")
        if not math.isfinite(self.cavitation_pressure) or self.cavitation_pressure > 0.0:
            raise ModelError(
                f"cavitation_pressure must be a finite gauge pressure at or below the ambient "
                f"pressure at the bearing's ends (0), got {self.cavitation_pressure!r} Pa")
        if self.supply_pressure < self.cavitation_pressure:
            raise ModelError(
                f"supply_pressure {self.supply_pressure:g} Pa is below the cavitation "
                f"pressure {self.cavitation_pressure:g} Pa")
        if not self.bore.grooves and self.cavitation_pressure == 0.0:
            raise ModelError(
                "an Elrod-Adams film on a bore without supply grooves and with the cavitation "
                "pressure at the ambient one has no supply: liquid leaves through the ends "
                "and nothing refills the cavitated zone, so the steady film is empty.  Give "
                "cavitation_pressure below the ambient (gauge, e.g. -1e5 Pa for ends at "
                "atmospheric pressure and a film cavitating near vacuum) or a bore with "
                "supply grooves (kind='axial-groove')")

    # ------------------------------------------------------------------ scales
    @property
    def pressure_scale(self) -> float:
        """``eta R^2 / delta^2``: p = pressure_scale * P, Pa."""
        return self.viscosity * self.radius**2 / self.bore.reference_clearance**2

    @property
    def _pc(self) -> float:
        return self.cavitation_pressure / self.pressure_scale

    @property
    def _ps(self) -> float:
        return self.supply_pressure / self.pressure_scale

    @cached_property
    def _groove(self) -> np.ndarray:
        return np.repeat(self.grid.groove.astype(bool), self.grid.n_axial // 2)

    @cached_property
    def _half(self) -> np.ndarray:
        """Weight of each half-domain row: 1/2 on the mid-plane nodes (their rows are
        halved; the mirror counts every other node twice)."""
        m = self.grid.n_axial // 2
        w = np.ones(m)
        w[-1] = 0.5
        return np.tile(w, self.grid.n_theta)

    @cached_property
    def _land(self) -> np.ndarray:
        """:attr:`_half` on the lands, 0 in the grooves (the supply's liquid, not the
        film's)."""
        return np.where(self._groove, 0.0, self._half)

    # ------------------------------------------------------------------ SX building blocks
    @cached_property
    def _functions(self) -> dict[str, ca.Function]:
        g = self.grid
        n, m = g.n_theta, g.n_axial // 2
        nc = n * m
        y, z, yd, zd, w, dt = (ca.SX.sym(s) for s in ("y", "z", "ydot", "zdot", "speed", "dt"))
        u, mask, content = (ca.SX.sym(s, nc) for s in ("u", "mask", "content"))
        k, hs, Hc = face_fields(self.bore, g, y, z)
        h3 = [h**3 for h in Hc]
        d2 = g.dtheta**2
        delta = self.bore.reference_clearance
        hdot = [-(yd * math.cos(t) + zd * math.sin(t)) / delta for t in g.centres]
        res_q = jfo_residual(g, self.radius, self.length, k, hs, h3, [12.0 * d2 * h for h in hdot],
                             ca.SX.zeros(nc), w, u, mask, self._pc, self._ps)
        res_m = jfo_residual(g, self.radius, self.length, k, hs, h3,
                             [12.0 * d2 / dt * h for h in Hc], -12.0 * d2 / dt * content, w, u,
                             mask, self._pc, self._ps)
        zero = ca.SX.zeros(nc)
        out = {}
        for name, res, ins, labels in (
                ("steady", res_q, [y, z, yd, zd, w], ["y", "z", "ydot", "zdot", "speed"]),
                ("march", res_m, [y, z, w, dt, content], ["y", "z", "speed", "dt", "content"])):
            J = ca.jacobian(res, u)
            b = ca.substitute(res, u, zero)
            out[name] = ca.Function(f"elrod_adams_{name}", [*ins, mask], [J, b],
                                    [*labels, "mask"], ["J", "b"])
            # the residual's derivative in (y, z) at fixed unknowns: with J, the Jacobian of
            # the force by the implicit function theorem
            out[name + "_yz"] = ca.Function(f"elrod_adams_{name}_yz", [*ins, mask, u],
                                            [ca.jacobian(res, ca.vertcat(y, z))],
                                            [*labels, "mask", "u"], ["R_yz"])
        theta = mask + (1.0 - mask) * u
        Hcol = ca.vertcat(*[ca.repmat(h, m, 1) for h in Hc])
        out["content"] = ca.Function("elrod_adams_content", [y, z, u, mask], [theta * Hcol],
                                     ["y", "z", "u", "mask"], ["content"])
        out["outflow"] = ca.Function("elrod_adams_outflow", [y, z, w, u, mask],
                                     [self._boundary_flux(k, hs, h3, w, u, mask)],
                                     ["y", "z", "speed", "u", "mask"], ["q"])
        return out

    def _boundary_flux(self, k, hs, h3, speed, u, mask):
        """Net outflow through the ends and the groove edges, the half domain, in the rows'
        units (their sum over the rows is minus the content rate)."""
        g = self.grid
        n, m = g.n_theta, g.n_axial // 2
        rho = self.radius**2 * g.dtheta**2 / (self.length / g.n_axial) ** 2
        Pc, Ps = self._pc, self._ps
        wp, wm = ca.fmax(speed, 0.0), ca.fmin(speed, 0.0)
        half = self._half[:m]

        def P(i, j):
            return Ps if g.groove[i] else Pc + mask[i * m + j] * u[i * m + j]

        def th(i, j):
            return 1.0 if g.groove[i] else mask[i * m + j] + (1.0 - mask[i * m + j]) * u[i * m + j]

        q = 0.0
        for i in range(n):
            ip = (i + 1) % n
            if not g.groove[i]:
                q = q + rho * h3[i] * P(i, 0)  # through the end, to P = 0
            if g.groove[i] == g.groove[ip]:
                continue
            for j in range(m):
                # flux through face i + 1/2 in +theta, land to groove or groove to land
                f = (6.0 * g.dtheta * hs[i] * (wp * th(i, j) + wm * th(ip, j))
                     - k[i] * (P(ip, j) - P(i, j)))
                q = q + half[j] * (f if g.groove[ip] else -f)
        return q

    @property
    def _volume_factor(self) -> float:
        """Physical volume per unit of the half-domain content sum, m^3 (both halves)."""
        g = self.grid
        return 2.0 * self.bore.reference_clearance * self.radius * g.dtheta * (
            self.length / g.n_axial)

    # ------------------------------------------------------------------ evaluation
    @cached_property
    def _force_matrix(self) -> np.ndarray:
        """(2, n): the film force (N) of the unknowns ``mask * u`` (``P - P_c`` of every full
        cell, the grooves' included): the periodic trapezoid rule around, Simpson along x;
        the uniform ``P_c`` has no resultant."""
        g = self.grid
        _, _, weights = _axial(g.n_axial, self.length, self.radius, g.dtheta)
        w = np.asarray(weights)
        scale = -self.radius * self.pressure_scale * g.dtheta
        return scale * np.vstack([np.kron(np.cos(g.centres), w), np.kron(np.sin(g.centres), w)])

    @cached_property
    def _patterns(self) -> dict[str, tuple[np.ndarray, np.ndarray, tuple[int, int]]]:
        """``(row, colind, shape)`` of each system's matrix (its CSC pattern, fixed): the
        matrix is rebuilt from its nonzeros alone, without CasADi's conversion."""
        out = {}
        for name in ("steady", "march"):
            sp = self._functions[name].sparsity_out(0)
            out[name] = (np.array(sp.row(), dtype=np.int32),
                         np.array(sp.colind(), dtype=np.int32), (sp.size1(), sp.size2()))
        return out

    def _system(self, name: str, *args):
        import scipy.sparse as sps

        f = fast(self._functions[name])
        row, colind, shape = self._patterns[name]

        def system(mask):
            nz, b = f.nonzeros(*args, mask)
            return sps.csc_matrix((nz, row, colind), shape=shape), b

        return system

    def _state(self, u: np.ndarray, mask: np.ndarray, solves: int) -> FilmState:
        g = self.grid
        n, m = g.n_theta, g.n_axial // 2
        ps = self.pressure_scale
        P = np.where(mask > 0.5, self._pc + u, self._pc)
        P[self._groove] = self._ps
        theta = np.where(mask > 0.5, 1.0, u)
        F = self._force_matrix @ (mask * u)
        return FilmState(ps * P.reshape(n, m), theta.reshape(n, m), F, solves)

    def state(self, y: float, z: float, ydot: float, zdot: float, speed: float,
              mask: np.ndarray | None = None) -> FilmState:
        """The quasi-static film at a journal state (the liquid fraction's own rate
        neglected: exact for a steady journal); ``mask`` a split to start from."""
        u, mask, solves = solve_split(self._system("steady", y, z, ydot, zdot, speed),
                                      self._groove, mask, self.iterations)
        return self._state(u, mask, solves)

    def content(self, y: float, z: float, state: FilmState) -> np.ndarray:
        """The liquid content ``theta H`` of every cell (n_theta * n_axial / 2, the film's
        march state) of ``state`` at the journal position (y, z)."""
        mask = (state.fraction.ravel() >= 1.0).astype(float)
        u = np.where(mask > 0.5, state.pressure.ravel() / self.pressure_scale - self._pc,
                     state.fraction.ravel())
        return np.asarray(self._functions["content"](y, z, u, mask)).ravel()

    def volume(self, content: np.ndarray) -> float:
        """The liquid (m^3) over the lands of the cell contents ``content`` (``theta H``)."""
        return self._volume_factor * float(self._land @ content)

    def step(self, y: float, z: float, speed: float, dt: float, content: np.ndarray,
             previous: np.ndarray | None = None, mask: np.ndarray | None = None,
             jacobian: bool = False, record: bool = True) -> FilmStep:
        """One time step of the film to the journal position (y, z).

        Parameters
        ----------
        y, z : float
            Journal position at the end of the step, m.
        speed : float
            Spin speed, rad/s.
        dt : float
            The step, s.
        content : ndarray
            ``theta H`` of every cell at the start of the step.
        previous : ndarray, optional
            ... one step before: the content rate is then BDF2's
            ``(3 c^{n+1} - 4 c^n + c^{n-1}) / (2 dt)`` (second order; implicit Euler's
            ``(c^{n+1} - c^n) / dt`` without it, and where BDF2 would leave a cell with
            negative liquid).  Either is the conservation law in conservation form, so the
            liquid balance is exact.
        mask : ndarray, optional
            The split to start from (the previous step's).
        jacobian : bool
            Also the force's derivative in (y, z) at the end of the step.
        record : bool
            Also the content and the outflow at the end of the step (False for a trial
            iterate: ``content`` and ``outflow`` are then None).

        Returns
        -------
        FilmStep
        """
        scheme = "euler" if previous is None else "bdf2"
        if previous is None:
            c, h = content, dt
        else:
            c, h = (4.0 * content - previous) / 3.0, 2.0 * dt / 3.0
        start = mask
        u, mask, solves, lu = solve_split(self._system("march", y, z, speed, h, c),
                                          self._groove, start, self.iterations, factor=True)
        if scheme == "bdf2" and np.any((mask < 0.5) & (u < 0.0)):
            # BDF2's start (4 c^n - c^{n-1}) / 3 can be negative where a cell empties fast
            # (a cavity opening under a violent squeeze), and so can the liquid it gives:
            # implicit Euler from c^n >= 0 cannot (its matrix is an M-matrix), so this
            # step is taken by Euler
            scheme, c, h = "euler", content, dt
            u, mask, solves, lu = solve_split(self._system("march", y, z, speed, h, c),
                                              self._groove, start, self.iterations,
                                              factor=True)
        F = self._force_matrix @ (mask * u)
        dF = None
        if jacobian:
            Ryz = fast(self._functions["march_yz"])(y, z, speed, h, c, mask, u)[0]
            du = -lu.solve(Ryz)
            dF = self._force_matrix @ (mask[:, None] * du)
        new, q = None, None
        if record:
            new = fast(self._functions["content"])(y, z, u, mask)[0].ravel()
            q = float(fast(self._functions["outflow"])(y, z, speed, u, mask)[0][0, 0]) * (
                self._flow_factor)
        return FilmStep(F, dF, new, mask, self._state(u, mask, solves), q, scheme)

    @property
    def _flow_factor(self) -> float:
        """Physical flow (m^3/s) per unit of the rows' boundary flux (the rows are
        ``dtheta / dx`` times 12 / delta the physical balance of a cell)."""
        return self._volume_factor / (12.0 * self.grid.dtheta**2)

    def march(self, times, y, z, speed: float, ydot0: float = 0.0, zdot0: float = 0.0,
              scheme: str = "bdf2") -> FilmMarch:
        """March the film through a prescribed journal motion.

        Parameters
        ----------
        times : array (N,)
            Increasing instants, s (uniform for "bdf2").
        y, z : array (N,)
            Journal position at them, m.
        speed : float
            Spin speed, rad/s.
        ydot0, zdot0 : float
            Journal velocity at ``times[0]``, m/s: the film starts quasi-static there.
        scheme : {"bdf2", "euler"}
            The content rate (:meth:`step`): BDF2 after an implicit Euler first step, or
            implicit Euler throughout.

        Returns
        -------
        FilmMarch
        """
        t = np.asarray(times, dtype=float)
        if t.ndim != 1 or t.size < 2 or np.any(np.diff(t) <= 0.0):
            raise ModelError("times must be an increasing 1-d array of at least two instants")
        try:
            y, z = (np.broadcast_to(np.asarray(v, float), t.shape) for v in (y, z))
        except ValueError:
            raise ModelError(f"y and z must be scalars or arrays of the times' shape "
                             f"{t.shape}") from None
        if scheme not in ("bdf2", "euler"):
            raise ModelError(f"scheme must be 'bdf2' or 'euler', got {scheme!r}")
        if scheme == "bdf2" and not np.allclose(np.diff(t), t[1] - t[0], rtol=1e-9, atol=0):
            raise ModelError("scheme='bdf2' needs uniform steps; use scheme='euler'")
        s0 = self.state(y[0], z[0], ydot0, zdot0, speed)
        states, contents = [s0], [self.content(y[0], z[0], s0)]
        flows, schemes = [], []
        mask = None
        for k in range(1, t.size):
            prev = contents[-2] if scheme == "bdf2" and k > 1 else None
            st = self.step(y[k], z[k], speed, t[k] - t[k - 1], contents[-1], prev, mask)
            mask = st.mask
            states.append(st.state)
            contents.append(cast(np.ndarray, st.content))  # recorded
            flows.append(st.outflow)
            schemes.append(st.scheme)
        volumes = np.array([self.volume(c) for c in contents])
        frac = np.array([s.fraction for s in states])
        return FilmMarch(t, np.array([s.force for s in states]), volumes, np.array(flows),
                         np.mean(frac < 1.0, axis=(1, 2)), frac,
                         np.array([s.pressure for s in states]), tuple(schemes))

    # ------------------------------------------------------------------ CasADi graph
    def functions(self, iterations: int) -> tuple[ca.Function, ca.Function, ca.Function]:
        """``(active, force, state)`` MX functions of (y, z, ydot, zdot, speed) for the
        quasi-static film, never inlined (they are called inside SX graphs), as
        :func:`rotorcas.bearings.reynolds.reynolds_functions` for Swift-Stieber:

        - ``active -> mask``: the split after ``iterations`` solves from the full film,
          declared constant to differentiation;
        - ``force(y, z, ydot, zdot, speed, mask) -> F`` (2x1, N): one sparse solve on that
          split and the force; CasADi differentiates only this one;
        - ``state -> (changes, violation)``: cells the next iteration would switch (0 once
          settled) and the largest violation of ``P >= P_c``, ``0 <= theta <= 1`` (0 at
          the discrete solution).
        """
        names = ["y", "z", "ydot", "zdot", "speed"]
        mx = [ca.MX.sym(s) for s in names]
        system = self._functions["steady"]
        groove = ca.DM(self._groove.astype(float))
        nc = self._groove.size

        def solve(mask, syms=mx):
            J, b = system(*syms, mask)
            return ca.solve(J, -b, "qr")

        def next_mask(u, mask):
            grow = ca.if_else(u > 0.0, 1.0, 0.0)
            fill = ca.if_else(u > 1.0, 1.0, 0.0)
            return ca.fmax(mask * grow + (1.0 - mask) * fill, groove)

        # skipped once an update leaves the split unchanged (the unrolled result, exactly)
        ones = ca.DM.ones(nc)
        syms = [ca.MX.sym(s) for s in names]
        u, mask = until_settled("elrod_adams_active_set", syms, mx,
                                lambda msk: solve(msk, syms), next_mask, solve(ones), ones,
                                iterations)
        active = ca.Function("elrod_adams_active_set", mx, [ca.stop_diff(mask, 1)], names,
                             ["mask"], {"never_inline": True})
        msym = ca.MX.sym("mask", nc)
        uf = solve(msym)
        F = ca.mtimes(ca.DM(self._force_matrix), msym * uf)
        force = ca.Function("elrod_adams_force", [*mx, msym], [F], [*names, "mask"], ["F"],
                            {"never_inline": True})
        changes = ca.sum1(ca.fabs(next_mask(u, mask) - mask))
        viol = ca.fmax(ca.mmax(ca.fmax(-mask * u, 0.0)),
                       ca.fmax(ca.mmax(ca.fmax((1.0 - mask) * (u - 1.0), 0.0)),
                               ca.mmax(ca.fmax(-(1.0 - mask) * u, 0.0))))
        state = ca.Function("elrod_adams_state", mx, [changes, viol], names,
                            ["changes", "violation"])
        return active, force, state
