"""The finite-length oil-film bearing: the Reynolds equation on the bore, as a CasADi model."""

from __future__ import annotations

import math
from dataclasses import dataclass, replace
from functools import cached_property
from typing import Any, NamedTuple, cast

import casadi as ca
import numpy as np

from .._validate import choice, fmt, positive
from ..errors import ConvergenceError, ModelError
from ..schema import INT, LIST, NUM, STR, param
from .elrod_adams import ElrodAdamsFilm
from .force_model import _INPUTS, FilmForceModel
from .journal_bearing import JournalBearing
from .reynolds import (
    FilmGrid,
    ReynoldsFilm,
    film_grid,
    fits_grid,
    grading_edges,
    guembel_force_sx,
    guembel_pressure_sx,
    reynolds_functions,
    step_faces,
)
from .thermal import FilmHeat, film_heat_finite

__all__ = ["CAVITATION", "EXTRAPOLATION", "QUADRATURE", "FiniteBearing", "GridError"]

CAVITATION = ("gumbel", "reynolds", "elrod-adams")
EXTRAPOLATION = ("none", "richardson")
QUADRATURE = ("centres", "edges")
_DEFAULT_GRID = {"gumbel": (120, 12), "reynolds": (144, 8), "elrod-adams": (48, 8)}
# extrapolation and quadrature of the default film (a given grid: "none" and "centres"): for
# "gumbel" 120 x 12 extrapolated with 60 x 6, the face pressures at steps and
# groove edges in the force, meets 0.2 % in load and 0.1 deg in attitude up to eps 0.9 on
# every bore at 0.7-1.0 times the cost of the former default, plain 72 x 16
# (benchmarks/bench_finite.py prints both)
_DEFAULT_FILM: dict[str, dict[str, Any]] = {
    "gumbel": {"extrapolation": "richardson", "quadrature": "edges"},
    "reynolds": {"extrapolation": "richardson", "quadrature": "edges", "grading": 0.5}}
# "reynolds": 144 x 8 with the step faces' pressures as unknowns and nodes of the force
# ("edges"), extrapolated along x with 144 x 4 (whose active set starts the fine film's
# iteration), the cells graded towards the clearance jumps and groove edges (0.5 to 1.5
# times the mean width; a bore without them keeps uniform cells): 0.2 % and 0.1 deg up to
# eps 0.9 on the smooth bores within 1 ms, 0.17-0.21 % next to steps and grooves all round
# the bore (0.44-1.06 % on uniform cells) at the same cost (benchmarks/bench_finite.py)
# On a grooved bore the Swift-Stieber default starts from 180 cells (its half, 90, fits the
# default grooves too, for the start from half the cells): 144 graded erred by 0.21 % next
# to a groove edge at eps 0.9, 180 by 0.17 %, at about 1.25 times the cost, within 1 ms
_REYNOLDS_GROOVED_CELLS = 180


class _PlannedFilm(NamedTuple):
    """One Swift-Stieber film of a FiniteBearing's force: its functions, the film whose
    active set its iteration starts from (an index into the plan, None: the Guembel set) and
    its weight in the force (its share times the plan's common denominator; 0: a start
    only)."""

    film: ReynoldsFilm
    start: int | None
    weight: int


@dataclass(frozen=True)
class GridError:
    """The discretisation error of a finite bearing's film force at one state, estimated by
    :meth:`FiniteBearing.grid_error`.

    Attributes
    ----------
    force : ndarray (2,)
        The film force on the bearing's own grid, N.
    extrapolated : ndarray (2,)
        The force with the estimated error removed (Richardson), N.
    error : float
        Estimated error of ``force``, N (the norm of ``force - extrapolated``).
    relative : float
        ``error`` over the extrapolated load.
    attitude_deg : float
        Estimated error of the force's direction, deg.
    other_grid : (int, int)
        The grid the estimate compared with (half the cells each way, or twice where the
        bore's steps do not fit half; twice for an extrapolated film, whose own pair then
        extrapolates with that finer grid).
    order : float
        The order assumed: 2 (the scheme's) for "gumbel" and for "reynolds" with
        ``quadrature="edges"``, 1 for "reynolds" with "centres" (its steps' error), 4 for an
        extrapolated "gumbel" film (its leading error cancelled; an assumption: the
        residual is not monotone in the grid), 2 for an extrapolated "reynolds" film (its
        error around the bore, not regular: an indication).
    """

    force: np.ndarray
    extrapolated: np.ndarray
    error: float
    relative: float
    attitude_deg: float
    other_grid: tuple[int, int]
    order: float


@dataclass(frozen=True)
class FiniteBearing(JournalBearing):
    """Finite-length oil-film journal bearing: the isothermal Reynolds equation, solved on a grid.

    The same bores, dimensions and interface as :class:`~rotorcas.ShortBearing` (``force``,
    ``function``, ``jacobian_function``, ``hessian_function``, ``equilibrium``,
    ``coefficients``, ``fitted``, ``h0``, ``bore``), so it drops into every analysis; only the
    film differs: the Reynolds equation with the circumferential flow kept, discretised as
    described in :mod:`rotorcas.bearings.reynolds` (finite volumes around the bore, every step
    of h0 on a cell face, central differences along the length, p = 0 at the ends; the film
    extends over the whole bore, the pocket included, exactly as ShortBearing treats it).  The
    force, its Jacobian and its Hessian are exact derivatives of the discrete model.

    Parameters
    ----------
    kind, length, diameter, clearance, viscosity, pocket_start, pocket_extent, pocket_depth,
    preload, lobe_offset, lobe_start, eps_max
        The bore and its lubricant, as for :class:`~rotorcas.ShortBearing`: the fields of
        :class:`~rotorcas.bearings.JournalBearing`, the base of both.
    grooves, groove_width, groove_start, supply_pressure
        ``kind="axial-groove"`` (this model only): the two-axial-groove bore of industrial
        machines, ``grooves`` (default 2) axial grooves of ``groove_width`` (rad, default 20
        deg), the first centred at ``groove_start`` (rad, default 0: horizontal grooves),
        where the film pressure is ``supply_pressure`` (Pa, default 0) along the full length;
        the lands between them obey the Reynolds equation with the chosen cavitation.
    grid : (int, int), optional
        ``(n_theta, n_axial)``: cells around the bore (>= 12; each step of the bore and each
        groove edge must fall on a cell face, which any multiple of 12 does for the default
        pocket and lobes, any multiple of 18 for 20-deg grooves at the default positions) and
        intervals along the full length (even, >= 2; the mid-plane symmetry halves the work).
        Default for "gumbel": (120, 12) extrapolated with (60, 6) and the edge quadrature
        (``extrapolation`` and ``quadrature`` default to "richardson" and "edges" without a
        grid, to "none" and "centres" with one); for "reynolds" (144, 8) with the edge
        quadrature, extrapolated along x with (144, 4), graded next to clearance jumps and
        grooves (``grading``), from 180 cells on a grooved bore; for "elrod-adams" the plain
        (48, 8); for an axial-groove bore n_theta moves up to the next value that fits its
        grooves, and its half for an extrapolated "gumbel" film ((144, 12), (180, 8) and
        (54, 8) for the default grooves).  The scheme is second order (observed 2.0 on smooth bores;
        near steps and grooves with ``quadrature="edges"``).  Errors against the converged
        film (L/D 0.25, 0.5 and 1, journal directions -90 to 90 deg by 15, the worst): the
        default "gumbel"
        film within 0.15 % and 0.065 deg on every bore at eps 0.3, 0.6 and 0.9 (0.03 % on
        the cylindrical bore; with the journal anywhere round the pocket, past the dam at
        eps 0.9, up to 0.47 % and 0.32 deg), at 0.7-1.1 times the force + Jacobian time of
        the former default, the plain (72, 16): 0.25-0.66 % and up to 0.15 deg on the
        cylindrical bore (eps 0.3-0.9), up to 1-1.3 % and 0.34 deg on the lobed bores and
        1.7-5.5 % and 0.85 deg on the pocket, offset-halves and grooved bores
        (``benchmarks/bench_finite.py``, ``benchmarks/bench_finite_grids.py``).  For
        "reynolds" (L/D 0.5, journal directions all round the bore by 15 deg, eps 0.3-0.9,
        against the same film on 432 x 24 with uniform cells, itself within 0.01-0.04 % of
        216 x 24 on the smooth bores and 0.16-0.19 % next to steps and grooves): the default
        (144, 8) extrapolated along x within 0.04 % and 0.006 deg on the cylindrical bore
        and 0.12-0.13 % and 0.037 deg on the lobed and elliptical ones; on a bore with
        clearance jumps or grooves its cells are graded towards them (``grading=0.5``):
        0.17-0.18 % and 0.06 deg on the offset-halves and offset-lobe bores and, on 180
        cells, 0.17 % and 0.03 deg on the grooved bore (0.21 % on 144), the issue's goal
        (0.2 % and 0.1 deg at 1 ms up to eps 0.9) met there too; 0.21 % with 0.16 deg with
        the journal towards the pocket (eps 0.3, 135 deg), just short of it; 0.67-0.88 ms
        for force + Jacobian.  On uniform cells ``grid=(144, 8), quadrature="edges",
        extrapolation="richardson"`` (the default before) 0.44-0.46 % next to the offset
        halves and grooves and 1.06 % with 0.37 deg at the pocket's dam (eps 0.9, 150 deg);
        ``grid=(216, 8)`` with uniform cells 0.18-0.20 % at 0.95-1.4 ms.  The former default,
        ``grid=(48, 8), quadrature="edges"``: 0.33 % (cylindrical), 2.3-2.4 % (lobed and
        elliptical) and 3.0-7.4 % (pocket, offset-halves, grooves) at 0.15-0.22 ms; the
        cells-only (48, 8) the same on the smooth bores and 6.4-9.2 % next to steps; the
        edge film ``grid=(72, 8), quadrature="edges", extrapolation="richardson"`` 0.04 %,
        0.77-0.80 % and 1.7-3.6 % at 0.27-0.38 ms.
        Around the bore the Swift-Stieber error is second order but irregular (the film's
        ends fall anywhere among the cells; :mod:`rotorcas.bearings.reynolds`), so the goal
        needs cells, not a Richardson step.
    cavitation : {"gumbel", "reynolds", "elrod-adams"}
        "gumbel": the full-film solution clipped at p = 0, as ShortBearing does (exact
        discrete solve by sine modes along x).  "reynolds": Swift-Stieber, p >= 0 with the
        film equations holding where p > 0 (a linear complementarity problem solved by an
        active-set iteration unrolled in the graph, differentiated at its active set).
        "elrod-adams": mass-conserving cavitation (:mod:`rotorcas.bearings.elrod_adams`):
        the cavitated film holds a fraction of liquid that the surfaces carry round, and
        the film reforms where that liquid fills the gap.  For a steady journal it is
        Swift-Stieber wherever the film reforms only at a supply at ambient pressure (to
        round-off on the same grid and quadrature, ``quadrature="centres"``: the default
        Swift-Stieber film's groove-edge nodes move its force by 0.002-0.07 %;
        ``tests/bearings/test_elrod_adams.py``); it differs where Swift-Stieber creates
        liquid (a groove above ambient, a film that diverges past a groove).  The
        liquid is a state of the film: the transient (``rc.simulate``, Newmark) carries it
        per cell with ``nonlinearity="film"``, where the periodic orbits, cvodes/rk4
        transients and whirl analyses refuse it; the static and linear analyses (and the
        Taylor models "linear" and "quadratic") use the quasi-static film (the liquid
        fraction frozen over an instant: exact for a steady journal, an approximation of
        its damping).  Needs a supply: grooves (``kind="axial-groove"``) or
        ``cavitation_pressure`` below ambient.
    lcp_iterations : int, optional
        "reynolds" and "elrod-adams": active-set iterations unrolled (default
        ``max(8, n_theta // 3)``;
        from the Guembel set the iteration settled within ``n_theta / 9`` at L/D 0.25 and
        0.5 but needed ``n_theta / 4.5`` next to a pocket at L/D 1: the margin is 1.5).
        A bound, not a cost: once an update leaves the active set unchanged the rest are
        skipped (a switch that evaluates only the branch it takes), with the fully unrolled
        result bit for bit, so a call pays for the iterations its state needs (the default
        films' force + Jacobian 1.5-1.9 times faster than unrolled in full).  The fine grid
        of an extrapolated "reynolds" film starts from its partner's active set (1-4
        updates on 144 x 8, where the Guembel set needs 3-16), and the partner from that of
        the film on half its cells around the bore where they fit it (1-2 updates on
        144 x 4 instead of 6-11).
        The numpy-level calls (``force``, ``equilibrium``, ``coefficients``) check that the
        last one changed nothing and raise ConvergenceError otherwise.
    extrapolation : {"none", "richardson"}
        "richardson" for "gumbel": the film force is ``(4 F_h - F_2h) / 3`` of the grid
        and of one with half its cells each way, one expression, so force, Jacobian and
        Hessian stay exact derivatives; the second-order error cancels.  Against a
        288 x 64 extrapolated reference (L/D 0.5 and 1): on 48 x 8 (with 24 x 4, fewer
        cells than the plain default 72 x 16) the load is 14-41 times closer than the
        default's at eps 0.3-0.6 (5e-5 to 2.1e-4, attitude within 0.01 deg) but only 2
        times at eps 0.9 (0.35 %); on 72 x 16, 23-35 times at eps 0.9 (2e-4 to 2.8e-4,
        0.006 deg).  The grid's half must fit the bore (its steps on the coarser faces).
        ``grid_error`` reports the estimated error of the extrapolated force.  Near steps
        and grooves it needs ``quadrature="edges"`` and at least 12 intervals along x (6 on
        the half): the pressure's end layers along x next to a thin film at a step are not
        resolved by 4, where the (8, 4) pair misses by up to 2 %.  For "reynolds" along x
        only, ``(4 F_(n, m) - F_(n, m/2)) / 3`` (each film its own active set): its error
        along x is of regular order 2 (observed 1.85-2.17), around the bore it is not (the
        film's ends fall anywhere among the cells) and does not cancel; needs
        ``quadrature="edges"`` and n_axial a multiple of 4.  Default: "richardson" without a
        grid, "none" with one.
    quadrature : {"centres", "edges"}
        "gumbel": the force from the positive part of the pressure interpolated linearly
        between the cell centres ("centres", the default with a given grid), or between
        the centres and the faces on the steps of h0 and the groove edges at the pressure
        the scheme implies there ("edges": flux continuity; the groove's at its edges; the
        default without a grid).  At a step the pressure
        has a kink on the face and at a groove edge it meets the groove's, half a cell from
        the centres; there "centres" cuts the corner, an error that converges at observed
        orders 1.4-1.6 at 36-144 cells and is 3-18 % of the load at 72 cells next to a
        pocket's dam at eps 0.9; "edges" restores order 2 and costs a node per edge.  The
        same on smooth bores.  "reynolds": "centres" is the trapezoid rule on the cell
        centres of the cells-only scheme; "edges" (the default without a grid) makes the
        pressure on each step face an unknown of the complementarity problem, so the film
        may end on a step, and a node of the trapezoid rule, with the groove edges at the
        groove's pressure.  Where the film covers a step the two are one scheme; where it
        ends there the cells-only scheme puts its end at the far cell's centre, first order
        (5.5 % of the load at 48 cells with the journal towards the pocket at eps 0.3;
        "edges" 1.5 %, order 2 with the film's other end's irregular share).
    grading : float, optional
        "reynolds" only, in [0, 1): cells graded towards the clearance jumps (pocket edges,
        offset halves and lobes) and the groove edges, where a thin film meets a step and
        the pressure is steepest: each arc between two of them keeps its cells, those next
        to the edges ``1 - grading`` times the mean width and those half-way ``1 + grading``
        times, smoothly (:func:`~rotorcas.bearings.reynolds.film_grid`; the scheme stays
        second order).  Default 0.5 for the default film on a bore with such edges, 0
        (uniform) otherwise and with a given grid; a bore without them (cylindrical,
        three-lobe, elliptical) keeps uniform cells whatever it is, and one whose largest
        jump is below a tenth of the clearance takes that share of it (the force moves
        continuously with a bore parameter that takes a jump to zero).  ``grid_error``
        refines the same map.

    Examples
    --------
    >>> import rotorcas as rc
    >>> brg = rc.FiniteBearing("cylindrical", length=0.020, diameter=0.020,
    ...                        clearance=30e-6, viscosity=0.03, grid=(48, 8))
    >>> eq = brg.equilibrium(load=(0.0, -1312.0), speed=500.0)
    >>> round(eq.eccentricity, 3)     # short-bearing theory would say 0.553 at L/D = 1
    0.726
    >>> tag = rc.FiniteBearing("axial-groove", length=0.010, diameter=0.020, clearance=30e-6,
    ...                        viscosity=0.03, cavitation="reynolds", supply_pressure=1e5)
    >>> tag.grid, round(float(np.degrees(tag.groove_width)), 6)   # 20-deg grooves at 0, 180
    ((180, 8), 20.0)
    """

    grid: tuple[int, int] | None = param(
        None, kind=LIST, help="[n_theta, n_axial]: cells around the bore, even intervals along "
                              "it (default [120, 12] for gumbel, extrapolated with its half and "
                              "the edge quadrature; [144, 8] for reynolds, extrapolated "
                              "along x with [144, 4], with the edge quadrature, [180, 8] "
                              "on a grooved bore; [48, 8] for elrod-adams)")
    cavitation: str = param("gumbel", kind=STR, help="gumbel (the full film clipped at p = 0), "
                                                     "reynolds (Swift-Stieber) or elrod-adams "
                                                     "(mass-conserving)")
    lcp_iterations: int | None = param(
        None, kind=INT, help="reynolds and elrod-adams: active-set iterations unrolled "
                             "(default max(8, n_theta // 3))")
    grading: float | None = param(
        None, kind=NUM, help="reynolds: cells graded towards the clearance jumps and groove "
                             "edges, in [0, 1): the cells there are 1 - grading times the "
                             "mean width (default 0.5 on the default grid of a bore with "
                             "jumps or grooves, else 0: uniform)")
    cavitation_pressure: float | None = param(
        None, kind=NUM, unit="Pa",
        help="elrod-adams: gauge pressure of the cavitated film, at or below the ambient at "
             "the ends (default 0; about -1e5 for ends at atmospheric pressure and a film "
             "that cavitates near vacuum)")
    extrapolation: str | None = param(
        None, kind=STR, help="none, or richardson: (4 F_h - F_2h) / 3 with a grid of half "
                             "the cells (reynolds: half the axial intervals; default: "
                             "richardson on the gumbel and reynolds default grids, none on "
                             "a given one)")
    quadrature: str | None = param(
        None, kind=STR, help="centres (the force from the cell-centre pressures) or edges "
                             "(and the face pressures at steps and groove edges; reynolds: "
                             "the step faces' pressures unknowns of the film, so that it may "
                             "end on a step; default: edges on the default grid, centres on "
                             "a given one)")

    def __post_init__(self) -> None:
        super().__post_init__()
        choice("cavitation", self.cavitation, CAVITATION)
        # the default grid takes its film's extrapolation and quadrature, a given grid the
        # plain scheme ("none", "centres"); the Elrod-Adams film has neither
        default = _DEFAULT_FILM.get(self.cavitation) if self.grid is None else None
        if self.extrapolation is None:
            object.__setattr__(self, "extrapolation",
                               default["extrapolation"] if default else "none")
        if self.quadrature is None:
            object.__setattr__(self, "quadrature", default["quadrature"] if default else "centres")
        choice("quadrature", cast(str, self.quadrature), QUADRATURE)
        self._resolve_grading(default)
        if self.cavitation == "elrod-adams" and (self.quadrature != "centres"
                                                 or self.extrapolation != "none"):
            raise ModelError(
                "cavitation='elrod-adams' takes the force by the trapezoid rule on the cell "
                "centres without extrapolation: leave quadrature and extrapolation out (the "
                "mass-conserving film converges at first order where it cavitates, so "
                "neither would pay)")
        grid = self._default_grid() if self.grid is None else self.grid
        try:
            n_theta, n_axial = (int(v) for v in grid)
            ok = all(float(v) == int(v) for v in grid)
        except (TypeError, ValueError):
            ok = False
        if not ok or n_theta < 12 or n_axial < 2 or n_axial % 2:
            raise ModelError(
                f"grid must be (n_theta, n_axial) with integers n_theta >= 12 and n_axial "
                f"even >= 2, got {fmt(self.grid)}"
            )
        object.__setattr__(self, "grid", (n_theta, n_axial))
        if self.cavitation == "gumbel":
            if self.lcp_iterations is not None:
                raise ModelError(
                    f"lcp_iterations={fmt(self.lcp_iterations)} applies to cavitation='reynolds' "
                    "and 'elrod-adams' only"
                )
        else:
            it = max(8, n_theta // 3) if self.lcp_iterations is None else self.lcp_iterations
            if not isinstance(it, int | np.integer) or not 1 <= it <= 500:
                raise ModelError(f"lcp_iterations must be an integer in [1, 500], got {fmt(it)}")
            object.__setattr__(self, "lcp_iterations", int(it))
        film_grid(self.bore, n_theta, n_axial)  # a step off the cell faces raises here
        if self.cavitation == "elrod-adams":
            pc = 0.0 if self.cavitation_pressure is None else self.cavitation_pressure
            object.__setattr__(self, "cavitation_pressure", float(pc))
            self.elrod_adams  # noqa: B018  # a film without a supply raises here
        elif self.cavitation_pressure is not None:
            raise ModelError(
                f"cavitation_pressure={fmt(self.cavitation_pressure)} applies to "
                "cavitation='elrod-adams' only (Guembel and Swift-Stieber cavitate at the "
                "ambient pressure)")
        choice("extrapolation", cast(str, self.extrapolation), EXTRAPOLATION)
        if self.extrapolation == "richardson" and self.cavitation == "reynolds":
            if self.quadrature != "edges" or n_axial % 4:
                raise ModelError(
                    f"extrapolation='richardson' with cavitation='reynolds' extrapolates along "
                    f"the length only, with half the axial intervals (the Swift-Stieber film's "
                    f"error around the bore is second order but irregular, its ends falling "
                    f"anywhere among the cells, and does not cancel): it needs "
                    f"quadrature='edges' and n_axial a multiple of 4, got "
                    f"quadrature={self.quadrature!r}, grid={fmt(self.grid)}")
        elif self.extrapolation == "richardson":
            if n_theta % 2 or n_theta // 2 < 12 or n_axial % 4:
                raise ModelError(
                    f"extrapolation='richardson' combines the grid with one of half its cells: "
                    f"give n_theta even with n_theta / 2 >= 12 and n_axial a multiple of 4, "
                    f"got grid={fmt(self.grid)}, e.g. grid=(48, 8)")
            film_grid(self.bore, n_theta // 2, n_axial // 2)  # the half must fit the bore

    def _resolve_grading(self, default: dict[str, Any] | None) -> None:
        """``grading``: given, in [0, 1) and for "reynolds" only; by default that of the
        default film on a bore with clearance jumps or grooves, else 0 (uniform cells)."""
        grading = self.grading
        if grading is None:
            grading = default.get("grading", 0.0) if default else 0.0
            grading = grading if grading_edges(self.bore) else 0.0
        if (isinstance(grading, bool)
                or not isinstance(grading, int | float | np.integer | np.floating)
                or not 0.0 <= float(grading) < 1.0):
            raise ModelError(f"grading must be a number in [0, 1), got {fmt(grading)}")
        if grading and self.cavitation != "reynolds":
            raise ModelError(
                f"grading={fmt(grading)} applies to cavitation='reynolds' only (the Guembel "
                f"film's sine-mode solve and the Elrod-Adams film take uniform cells): "
                f"leave it out or 0")
        object.__setattr__(self, "grading", float(grading))

    def _default_grid(self) -> tuple[int, int]:
        """The default grid; for a bore with grooves the next n_theta up that puts a face
        on every groove edge (a multiple of 18 for the default 20-deg grooves: 144 for
        "reynolds" as it is, 54 for "elrod-adams"), and on an extrapolated "gumbel" film on
        its half's too (a multiple of 36: 144)."""
        n_theta, n_axial = _DEFAULT_GRID[self.cavitation]
        halved = self.extrapolation == "richardson" and self.cavitation == "gumbel"
        if not self.bore.grooves:
            return n_theta, n_axial
        if self.cavitation == "reynolds":
            n_theta = _REYNOLDS_GROOVED_CELLS
        for n in range(n_theta, 1441):
            if fits_grid(self.bore, n) and (not halved or (n % 2 == 0
                                                           and fits_grid(self.bore, n // 2))):
                return n, n_axial
        raise ModelError(
            f"no n_theta up to 1440 puts a cell face on every groove edge (groove_width="
            f"{fmt(self.groove_width)} rad, groove_start={fmt(self.groove_start)} rad): give "
            f"grid=(n_theta, n_axial) with 360 deg / n_theta dividing the groove width and the "
            f"lands, or round the groove angles"
        )

    @property
    def supply(self) -> float:
        """The grooves' pressure in the film's scaling, ``P_s = p_s delta^2 / (eta R^2)``
        (0 but for an axial-groove bore with a supply pressure)."""
        ps = self.supply_pressure or 0.0
        return ps * self.clearance**2 / (self.viscosity * self.radius**2)

    @cached_property
    def film_grid(self) -> FilmGrid:
        """Cell centres and faces around the bore, axial intervals."""
        n_theta, n_axial = cast(tuple[int, int], self.grid)  # set in __post_init__
        return film_grid(self.bore, n_theta, n_axial, cast(float, self.grading))

    @cached_property
    def _reynolds_films(self) -> list[_PlannedFilm]:
        """The Swift-Stieber films the force combines and the films their iterations start
        from, each starting film after those it starts: the grid's; for an extrapolated
        film the grid's with half the axial intervals (``weight`` -1, the grid's 4, over 3),
        whose active set the grid's film starts from (``nested="x"``: 1-4 updates instead
        of 3-16 on 144 x 8), and the one with half its cells as well, whose active set that
        one starts from (``nested="theta"``, a start only: 1-2 updates instead of 6-11 on
        144 x 4), if half the cells fit the bore.  Every film settles on the same active set
        from any start, so the starts change the cost, not the force."""
        g = self.film_grid
        n, na = g.n_theta, g.n_axial
        edges, its = self.quadrature == "edges", cast(int, self.lcp_iterations)

        def film(grid, nested):
            return reynolds_functions(self.bore, grid, self.radius, self.length,
                                      self.viscosity, its, self.supply, edges, nested)

        if self.extrapolation != "richardson":
            return [_PlannedFilm(film(g, None), None, 1)]
        half_x = film_grid(self.bore, n, na // 2, cast(float, self.grading))
        if n % 2 or n // 2 < 12 or not fits_grid(self.bore, n // 2):
            return [_PlannedFilm(film(g, "x"), 1, 4), _PlannedFilm(film(half_x, None), None, -1)]
        coarse = film_grid(self.bore, n // 2, na // 2, cast(float, self.grading))
        return [_PlannedFilm(film(g, "x"), 1, 4), _PlannedFilm(film(half_x, "theta"), 2, -1),
                _PlannedFilm(film(coarse, None), None, 0)]

    def _reynolds_masks(self, y, z, ydot, zdot, speed, starts_only: bool = False) -> list:
        """The active sets of the films of :attr:`_reynolds_films` (SX, MX or numbers), each
        started from that of its ``start``; with ``starts_only`` only those some film starts
        from (None for the others: a film's ``state`` runs its own iteration)."""
        films = self._reynolds_films
        starts = {p.start for p in films}
        masks: list = [None] * len(films)
        for k in reversed(range(len(films))):
            if not starts_only or k in starts:
                masks[k] = films[k].film.active(y, z, ydot, zdot, speed,
                                                *self._start_of(films[k], masks))
        return masks

    @staticmethod
    def _start_of(planned: _PlannedFilm, masks: list) -> list:
        """The extra input of a planned film's ``active`` and ``state``: the active set it
        starts from, if any."""
        return [] if planned.start is None else [masks[planned.start]]

    def _reynolds_extrapolated(self, evaluate, y, z, ydot, zdot, speed) -> tuple:
        """``evaluate(film, mask)`` (a tuple of outputs) for every film of
        :attr:`_reynolds_films` with a weight on its active set, combined as
        ``sum(weight * out) / sum(weight)`` (``(4 F_h - F_2h) / 3`` along x)."""
        # the active set enters through a comparison, which differentiation sees as a
        # constant: the iterations that found it are evaluated once and never differentiated
        films = self._reynolds_films
        masks = self._reynolds_masks(y, z, ydot, zdot, speed)
        outs = [(p.weight, evaluate(p.film, ca.if_else(mask > 0.5, 1.0, 0.0)))
                for p, mask in zip(films, masks, strict=True) if p.weight]
        if len(outs) == 1:
            return outs[0][1]
        total = float(sum(w for w, _ in outs))
        sums = [float(outs[0][0]) * v for v in outs[0][1]]
        for w, out in outs[1:]:
            sums = [a + float(w) * b for a, b in zip(sums, out, strict=True)]
        return tuple(v / total for v in sums)

    def _reynolds_states(self, y, z, ydot, zdot, speed) -> list:
        """The ``state`` outputs ``(P, P_faces, changes, violation)`` of the films of
        :attr:`_reynolds_films` with a weight, at a state (numbers), the grid's first."""
        films = self._reynolds_films
        masks = self._reynolds_masks(y, z, ydot, zdot, speed, starts_only=True)
        return [p.film.state(y, z, ydot, zdot, speed, *self._start_of(p, masks))
                for p in films if p.weight]

    @cached_property
    def elrod_adams(self) -> ElrodAdamsFilm:
        """The mass-conserving film ("elrod-adams"): its steps, marches and states."""
        return ElrodAdamsFilm(self.bore, self.film_grid, self.radius, self.length,
                              self.viscosity, self.supply_pressure or 0.0,
                              cast(float, self.cavitation_pressure or 0.0))

    @property
    def film_memory(self) -> bool:
        """Whether the film has a state of its own beyond the journal's motion that a
        transient must carry ("elrod-adams": the liquid fraction of every cell)."""
        return self.cavitation == "elrod-adams"

    @cached_property
    def _elrod_adams_functions(self) -> tuple[ca.Function, ca.Function, ca.Function]:
        return self.elrod_adams.functions(cast(int, self.lcp_iterations))

    def _force_sx(self, y, z, ydot, zdot, speed) -> ca.SX:
        if self.cavitation == "elrod-adams":
            active, force, _ = self._elrod_adams_functions
            mask = active(y, z, ydot, zdot, speed)
            return force(y, z, ydot, zdot, speed, ca.if_else(mask > 0.5, 1.0, 0.0))
        if self.cavitation == "gumbel":
            edges = self.quadrature == "edges"
            F = guembel_force_sx(self.bore, self.film_grid, self.radius, self.length,
                                 self.viscosity, y, z, ydot, zdot, speed, self.supply, edges)
            if self.extrapolation == "richardson":
                n_theta, n_axial = cast(tuple[int, int], self.grid)
                half = film_grid(self.bore, n_theta // 2, n_axial // 2)
                F2 = guembel_force_sx(self.bore, half, self.radius, self.length,
                                      self.viscosity, y, z, ydot, zdot, speed, self.supply,
                                      edges)
                F = (4.0 * F - F2) / 3.0
            return F
        return self._reynolds_force(y, z, ydot, zdot, speed)

    def _reynolds_force(self, y, z, ydot, zdot, speed):
        """The Swift-Stieber force, SX or MX (extrapolated along x if so chosen)."""
        return self._reynolds_extrapolated(
            lambda film, mask: (film.force(y, z, ydot, zdot, speed, mask),),
            y, z, ydot, zdot, speed)[0]

    @cached_property
    def jacobian_function(self) -> ca.Function:
        """``film_jacobian(y, z, ydot, zdot, speed) -> (F, J)``; J = dF/d[y, z, ydot, zdot].

        By reverse mode (two adjoint sweeps for the two force components; the forward mode
        that ``ca.jacobian`` picks sweeps the graph four times, 1.5 times the instructions
        for "gumbel"); the same derivative to round-off.  For "reynolds" an MX graph of the
        film functions (their active sets constant), each film's force and Jacobian from
        one factorisation of its film equations (``force_jacobian`` of
        :func:`~rotorcas.bearings.reynolds.reynolds_functions`, the implicit function's
        derivative)."""
        if self.cavitation == "reynolds":
            mx = [ca.MX.sym(n) for n in _INPUTS]
            Fm, Jm = self._reynolds_extrapolated(
                lambda film, mask: tuple(film.force_jacobian(*mx, mask)), *mx)
            return ca.Function("film_jacobian", mx, [Fm, Jm], list(_INPUTS), ["F", "J"])
        syms, F = self._graph
        J = ca.jtimes(F, ca.vertcat(*syms[:4]), ca.SX.eye(2), True).T
        return ca.Function("film_jacobian", syms, [F, J], list(_INPUTS), ["F", "J"])

    def pressure(self, y: float, z: float, ydot: float, zdot: float, speed: float
                 ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Film pressure on the grid: ``(theta, x, p)``, p (Pa) of shape (n_theta, n_axial+1)
        at the cell-centre angles theta (rad) and the axial nodes x (m, ends included)."""
        y, z = self._check_position(y, z)
        g = self.film_grid
        x = np.linspace(-0.5 * self.length, 0.5 * self.length, g.n_axial + 1)
        return g.centres.copy(), x, self._full_length(self._pressure_half(y, z, ydot, zdot,
                                                                          speed))

    def _full_length(self, half: np.ndarray) -> np.ndarray:
        """Pa at the axial nodes, ends included (zero there), from the dimensionless
        pressure on the half length (rows: nodes round the bore; columns: j = 1..n_axial/2,
        the last on the mid-plane), mirrored about the mid-plane."""
        n_axial = self.film_grid.n_axial
        m = n_axial // 2
        full = np.zeros((half.shape[0], n_axial + 1))
        full[:, 1 : m + 1] = half
        full[:, m + 1 : n_axial] = half[:, : m - 1][:, ::-1]
        return self.viscosity * self.radius**2 / self.clearance**2 * full

    def step_face_pressure(self, y: float, z: float, ydot: float, zdot: float, speed: float
                           ) -> tuple[np.ndarray, np.ndarray]:
        """The Swift-Stieber film's pressure on the bore's step faces, where it is an unknown
        of its own (``cavitation="reynolds"``, ``quadrature="edges"``): ``(faces, p)``, the
        faces' indices ``i`` (face ``i + 1/2``, between cells ``i`` and ``i + 1``; angle
        ``film_grid.faces[i]``) and p (Pa) of shape (faces, n_axial + 1) at the axial nodes
        of :meth:`pressure`.  ``p = 0`` where the film ends on the step.  Empty for every
        other film (none of them keeps a step face's pressure)."""
        y, z = self._check_position(y, z)
        g = self.film_grid
        if self.cavitation != "reynolds" or self.quadrature != "edges":
            return np.zeros(0, dtype=int), np.zeros((0, g.n_axial + 1))
        faces = np.array(step_faces(self.bore, g), dtype=int)
        return faces, self._full_length(self._reynolds_states(y, z, ydot, zdot, speed)[0][1]
                                        .full())

    def _pressure_half(self, y, z, ydot, zdot, speed) -> np.ndarray:
        if self.cavitation == "elrod-adams":
            film = self.elrod_adams
            return film.state(y, z, ydot, zdot, speed).pressure / film.pressure_scale
        if self.cavitation == "reynolds":
            return self._reynolds_states(y, z, ydot, zdot, speed)[0][0].full()
        syms = [ca.SX.sym(n) for n in ("y", "z", "ydot", "zdot", "speed")]
        P = guembel_pressure_sx(self.bore, self.film_grid, self.radius, self.length, syms[0],
                                syms[1], syms[2], syms[3], syms[4], self.supply)
        return np.maximum(ca.Function("p", syms, [P])(y, z, ydot, zdot, speed).full(), 0.0)

    def lcp_status(self, y: float, z: float, ydot: float, zdot: float, speed: float
                   ) -> tuple[int, float]:
        """"reynolds": ``(changes, violation)`` of the unrolled active-set iteration at a
        state: nodes the next iteration would switch (0 once converged) and the largest
        complementarity violation relative to the source (round-off once converged)."""
        if self.cavitation == "gumbel":
            return 0, 0.0
        if self.cavitation == "elrod-adams":
            c_ea, v_ea = self._elrod_adams_functions[2](y, z, ydot, zdot, speed)
            return round(float(c_ea)), float(v_ea)
        changes, viol = 0, 0.0
        # an extrapolated film: both of its grids
        for _, _, c, v in self._reynolds_states(y, z, ydot, zdot, speed):
            changes, viol = changes + round(float(c)), max(viol, float(v))
        return changes, viol

    def _check_lcp(self, y, z, ydot, zdot, speed) -> None:
        changes, viol = self.lcp_status(y, z, ydot, zdot, speed)
        if changes or not math.isfinite(viol) or viol > 1e-9:
            what = ("Swift-Stieber active-set" if self.cavitation == "reynolds"
                    else "Elrod-Adams split")
            raise ConvergenceError(
                f"the {what} iteration of {self!r} at (y, z, ydot, zdot) = "
                f"({y:.4g}, {z:.4g}, {ydot:.4g}, {zdot:.4g}), speed {speed:.4g} has not settled "
                f"after lcp_iterations={self.lcp_iterations} ({changes} nodes would still "
                f"switch, violation {viol:.3g}); raise lcp_iterations",
                solver=f"{self.cavitation}-active-set",
                status="not_converged",
            )

    def force(self, y: float, z: float, ydot: float, zdot: float, speed: float) -> np.ndarray:
        F = super().force(y, z, ydot, zdot, speed)
        self._check_lcp(y, z, ydot, zdot, speed)
        return F

    force.__doc__ = FilmForceModel.force.__doc__

    def grid_error(self, y: float, z: float, speed: float, ydot: float = 0.0,
                   zdot: float = 0.0) -> GridError:
        """How far the film force at a state is from that of an infinitely fine grid.

        The force on the bearing's grid and on one with half the cells each way (twice, if
        the bore's steps or grooves do not fall on the coarser faces), Richardson-
        extrapolated at the scheme's order: the difference of two second-order solutions is
        3/4 of the coarser one's error.  For "gumbel" the estimate met the error against a
        288 x 64 extrapolated reference to 0.96-1.00 of it at L/D 0.5 and 1, eps 0.3-0.9, on
        the plain 72 x 16; on coarser grids it underestimates at high eccentricity
        (0.6 of the error at 36 x 8, eps 0.9), where 18 cells are not yet in the asymptotic
        range.  For "reynolds" (order 2 with ``quadrature="edges"``, 1 with "centres") the
        film's ends fall anywhere among the cells and the error is not monotone in the grid:
        the estimate is an indication, not a bound.  On the default, (144, 8) extrapolated
        along x (graded next to steps and grooves), against (288, 16), on every bore at 25
        states (eps 0.3-0.9, directions all round) at L/D 0.5, it was 0.45-2.68 times the
        error against 432 x 24 (median 1.17; 0.76-1.66 on 13 states from -90 to 90 deg on
        uniform cells);
        on the former default (48, 8) with the step faces, against (24, 4), 0.4-6 times
        (median 1.0-1.6; 0.1 of it at worst on the offset lobes); on the edge film (72, 8)
        extrapolated along x, against (144, 16), 0.6-3.3 times (median 1.1-1.3).

        For an extrapolated film (``extrapolation="richardson"``) the comparison is with the
        next finer extrapolated film, twice the cells each way (its pair the grid and its
        double), at order 4 for "gumbel": the error of ``force`` is taken as 16/15 of its
        difference from the finer one (for "reynolds", extrapolated along x only, at order 2:
        4/3 of it).  Not the difference from the plain grid's own force: that is the plain
        grid's error, which the extrapolation removed, 10-100 times the extrapolated film's
        and no use as its estimate.  The extrapolation's residual is not monotone in the grid
        (the clipped film's edge and the bore's steps fall differently among the cells), so
        this is an estimate, not a bound: on 72 x 12 (with 36 x 6) against a 192 x 48
        extrapolated reference (cylindrical, L/D 0.25 and 1, eps 0.3-0.9, journal directions
        -90 to 90 deg) it was 0.99-1.25 of the error.

        Parameters
        ----------
        y, z : float
            Journal position, m.
        speed : float
            Spin speed, rad/s.
        ydot, zdot : float
            Journal velocity, m/s.

        Returns
        -------
        GridError

        Examples
        --------
        >>> import rotorcas as rc
        >>> kw = dict(length=0.02, diameter=0.02, clearance=30e-6, viscosity=0.03)
        >>> y, z = 0.6 * 30e-6 * 0.54, -0.6 * 30e-6 * 0.84            # eps 0.6, L/D 1
        >>> e = rc.FiniteBearing("cylindrical", grid=(72, 16), **kw).grid_error(y, z, 500.0)
        >>> e.other_grid, e.order, 0.001 < e.relative < 0.005     # the plain film: 0.3 %
        ((36, 8), 2.0, True)
        >>> e = rc.FiniteBearing("cylindrical", **kw).grid_error(y, z, 500.0)  # the default
        >>> e.other_grid, e.order, e.relative < 2e-4              # extrapolated: 7e-5
        ((240, 24), 4.0, True)
        """
        n_theta, n_axial = cast(tuple[int, int], self.grid)
        other = None
        if self.extrapolation == "richardson":
            other = replace(self, grid=(2 * n_theta, 2 * n_axial), lcp_iterations=None)
        elif n_theta % 2 == 0 and n_theta // 2 >= 12 and n_axial % 4 == 0:
            try:
                other = replace(self, grid=(n_theta // 2, n_axial // 2), lcp_iterations=None)
            except ModelError:  # a step off the coarser faces
                other = None
        if other is None:
            other = replace(self, grid=(2 * n_theta, 2 * n_axial), lcp_iterations=None)
        F = self.force(y, z, ydot, zdot, speed)
        G = other.force(y, z, ydot, zdot, speed)
        if self.extrapolation == "richardson":
            order = 4.0 if self.cavitation == "gumbel" else 2.0
        else:
            order = 2.0 if self.cavitation == "gumbel" or self.quadrature == "edges" else 1.0
        r = 2.0**order
        coarse = cast(tuple[int, int], other.grid)[0] < n_theta
        # F - F_exact ~ (G - F) / (r - 1) from a coarser G, (F - G) r / (r - 1) from a finer
        err = (G - F) / (r - 1.0) if coarse else (F - G) * r / (r - 1.0)
        ext = F - err
        load = float(np.linalg.norm(ext))
        turn = math.degrees(math.atan2(F[0] * ext[1] - F[1] * ext[0], float(F @ ext)))
        return GridError(force=F, extrapolated=ext, error=float(np.linalg.norm(err)),
                         relative=float(np.linalg.norm(err)) / load if load > 0 else 0.0,
                         attitude_deg=abs(turn), other_grid=cast(tuple[int, int], other.grid),
                         order=order)

    def coefficients(self, y: float, z: float, speed: float, ydot: float = 0.0,
                     zdot: float = 0.0):
        co = super().coefficients(y, z, speed, ydot, zdot)
        if not (y == 0.0 and z == 0.0):
            self._check_lcp(y, z, ydot, zdot, speed)
        return co

    coefficients.__doc__ = FilmForceModel.coefficients.__doc__

    def equilibrium(self, load, speed, guess=None):
        eq = super().equilibrium(load, speed, guess)
        self._check_lcp(eq.y, eq.z, 0.0, 0.0, eq.speed)
        return eq

    equilibrium.__doc__ = FilmForceModel.equilibrium.__doc__

    def film_heat(self, y: float, z: float, speed: float) -> FilmHeat:
        """Friction power and flows of the film at a steady journal position (m) and spin
        speed (rad/s): :class:`~rotorcas.bearings.thermal.FilmHeat`, from the film pressure
        on the bearing's grid (:mod:`rotorcas.bearings.thermal`).

        The Couette shear is integrated exactly over the lands; the pressure-gradient shear,
        the side flow and the recirculating flow come from the grid's pressures, with the
        grid's discretisation error (second order for the side flow and the shear on a smooth
        bore; the Swift-Stieber rupture moves by whole cells, so "reynolds" converges at
        about first order).  Against Raimondi and Boyd's L/D = 1 table (Swift-Stieber, 48 x 8,
        eps 0.2-0.8): eccentricity within 0.0025 and friction variable within 0.7 % at the
        table's Sommerfeld numbers.  The flows agree with an independent solver of the same
        film to 0.8 % (this grid's error; ``tests/bearings/test_thermal.py``); their side flow
        is 8-13 % above the table's because the table's film starts at h_max with p = 0,
        where this film, Swift-Stieber all round, starts 36-42 deg upstream (the same solver
        reproduces the table with that start; module notes of
        :mod:`rotorcas.bearings.thermal`).
        """
        if self.cavitation == "elrod-adams":
            raise ModelError(
                "the effective-temperature model takes the friction and flows of a Guembel "
                "or Swift-Stieber film; with cavitation='elrod-adams' the cavitated film's "
                "shear and flows scale with its liquid fraction, which it does not take: use "
                "cavitation='reynolds' for the thermal solution (they coincide for a steady "
                "journal fed at ambient pressure)")
        y, z = self._check_position(y, z)
        speed = positive("speed", speed)
        self._check_lcp(y, z, 0.0, 0.0, speed)
        return film_heat_finite(self, y, z, speed)
