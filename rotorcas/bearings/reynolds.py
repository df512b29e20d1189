"""Finite-length film: the isothermal Reynolds equation on the unwrapped film, in CasADi.

Equation
--------
With ``h = delta H`` (delta the reference clearance) and ``p = (eta R^2 / delta^2) P``, the
Reynolds equation with wedge and squeeze terms,
``(1/R^2) d/dtheta(h^3 dp/dtheta) + d/dx(h^3 dp/dx) = 6 eta Omega dh/dtheta + 12 eta dh/dt``,
reads

    d/dtheta(H^3 dP/dtheta) + R^2 d/dx(H^3 dP/dx) = 6 Omega dH/dtheta + 12 dH/dt,

``H = (h0(theta) - y cos theta - z sin theta) / delta``, ``dH/dt = -(ydot cos + zdot sin)/delta``,
periodic in theta, ``P = 0`` at the bearing ends ``x = +-L/2``.  Over the supply grooves of
an axial-groove bore ``P = P_s = p_s delta^2 / (eta R^2)`` (the supply pressure; the groove
runs the full length, ``P = 0`` at its ends too), and the film between the grooves obeys the
equation.

Discretisation
--------------
Finite volumes in theta: ``n_theta`` cells, faces at ``theta_0 + k dtheta`` with ``theta_0`` the
start of the bore's first arc, so that every step of h0 (pocket edges, lobe joints) lies on a
face (uniform cells; graded ones below).  The flux through a face,
``q = 6 Omega H - H^3 dP/dtheta``, is taken from either side (``H_L``, ``H_R`` the one-sided
film thicknesses at the face) with continuity of pressure and flux, which eliminates the
face pressure and gives

    q = -k (P_R - P_L)/dtheta + 6 Omega H*,   k = 2/(H_L^-3 + H_R^-3),
    H* = (H_L^-2 + H_R^-2)/(H_L^-3 + H_R^-3):

the exact flux of a Rayleigh step, and ``k = H^3``, ``H* = H`` on a smooth bore (second order).
A groove's edges are faces too; its cells hold ``P = P_s`` (Dirichlet rows) and the face
between a land cell and a groove cell takes the groove's pressure at the face, half a cell
from the land cell's centre: ``k = 2 H^3``, ``H* = H`` of the land side (the limit of the
formula above for an infinitely deep groove).
Central differences in x on ``n_axial`` intervals.  The scheme is second order in both.

Graded cells (Swift-Stieber only, ``film_grid(grading=...)``, the default film's 0.5 on a
bore with clearance jumps or grooves): each arc between two jumps or groove edges keeps its
cells, their faces placed by a smooth map that makes the cells next to the edges
``1 - grading`` times the mean width ``dtheta`` and those half-way ``1 + grading`` times
(a groove's own cells uniform).  With the cell widths ``w = r dtheta`` and the centres
mid-cell, the half cells ``r_L dtheta / 2`` and ``r_R dtheta / 2`` on either side of a face
give the same Rayleigh-step flux with ``k = 2/(r_L H_L^-3 + r_R H_R^-3)`` and
``H* = (r_L H_L^-2 + r_R H_R^-2)/(r_L H_L^-3 + r_R H_R^-3)``, the axial term and the
squeeze source of a cell scale with its ``r``, and the half-cell conductance to a step
face or groove is ``2 H^3 / r``: the matrix stays a symmetric M-matrix, and on uniform cells
(``r = 1``) every entry is the uniform scheme's, bit for bit.  The widths vary smoothly, so
the scheme stays second order (observed 1.99 at an offset-halves step and 1.8 at a groove
edge, eps 0.9, 72 to 576 cells); the cells it takes from mid-land, where the pressure is
smooth, resolve the steep pressure next to a step or groove edge that a thin film meets at
high eccentricity (``benchmarks/bench_finite.py``).

Force
-----
Guembel: the exact integral of the positive part of the nodal pressures' linear interpolant
around the bore times the normal's (the zero crossing located exactly, one branch-free rule
for every segment), and Simpson's rule along x (exact for the parabolic pressure of the
short-bearing limit).  The nodes are the cell centres and, with ``edges=True``
(``FiniteBearing(quadrature="edges")``), the faces on the steps of h0 and the groove edges
too, at the pressure the scheme implies there (flux continuity from either side,
:func:`_face_pressures`; the groove's P_s at its edges).  At a step the pressure has a kink
on the face, half a cell from the nearest centres, so the centres' interpolant cuts the
corner: an error of the order of the kink times the cell whose coefficient, at the
resolutions in use, is far from its asymptotic value (observed orders 1.4-1.6 and errors of
3-18 % on 72 cells near a pocket's dam or a groove edge at eps 0.9).  With the face nodes the
observed order is 2 from 36-96 cells (``tests/bearings/test_finite_grid_default.py``).
Swift-Stieber: ``P >= 0``; with ``edges=False`` (``FiniteBearing(quadrature="centres")``) the
force is the periodic trapezoid rule on the cell centres around the bore and Simpson's rule
along x.  With ``edges=True`` (``quadrature="edges"``, the default film) the pressure on each
step face is an unknown of the problem (:func:`system_sx` with ``faces``, the cells reaching it
through their half cells) and a node of the trapezoid rule, and the groove edges are nodes at
the groove's pressure.

Guembel cavitation, the exact discrete solve
--------------------------------------------
H does not vary along x, so the discrete operator is ``L_theta (x) I + R^2 diag(H^3) (x) D_xx``
and the sine vectors ``sin(k pi j / n_axial)`` diagonalise ``D_xx`` exactly (discrete sine
transform).  The source does not vary along x either: only the odd modes (the mid-plane
symmetric ones) are excited, with the DST coefficients ``(2/n) cot(k pi / (2 n))`` of a
constant (a groove's ``P_s``, constant along x between the zero ends, too: the groove rows
``P = P_s`` act mode by mode).  Each mode is a cyclic tridiagonal system in theta, solved by
Thomas' algorithm with a Sherman-Morrison corner correction: the whole discrete solve is an
SX expression of size O(n_theta n_axial^2 / 4), differentiated exactly by CasADi.  The
pressures at the nodes are then clipped at zero (Guembel).

Reynolds (Swift-Stieber) cavitation
-----------------------------------
The discrete complementarity problem ``P >= 0, A P - f >= 0, P (A P - f) = 0`` (A the
M-matrix of the discrete operator, negated) is solved by the primal-dual active-set method
(semismooth Newton on ``min(P, A P - f) = 0``), unrolled for a fixed number of iterations in
an MX graph: each iteration solves the film equations on the film nodes with ``P = 0`` on the
cavitated ones (sparse LDL), and once an update leaves the active set unchanged the rest are
skipped (:func:`rotorcas.bearings.active_set.until_settled`: the same result, bit for bit, at
the cost of the iterations needed).  For an M-matrix the iteration converges monotonically in a
finite number of steps and then stays put, so the unrolled graph returns the exact discrete
solution once enough iterations are unrolled (``FiniteBearing.lcp_status`` checks it).  The active
set enters through comparisons, whose derivative is zero: the force is differentiated at its
fixed active set, which is the derivative of the discrete Swift-Stieber model wherever the
active set does not change (everywhere but on a set of measure zero; the force itself is
continuous there).  That derivative is the implicit function's, given to CasADi as the force
function's custom Jacobian: one factorisation solves for the pressures and for the adjoint
of the force with three right-hand sides, where CasADi's own reverse mode through the solve
(the adjoint of every entry of A, and a solve of its own) took 3.1-3.2 times as long for
force + Jacobian on 144 x 8 (870-900 against 280 us).  It serves MX graphs and
``FiniteBearing.jacobian_function`` (the bearing's equilibrium and coefficients, and
every analysis's journal parameters); an SX graph that calls the force (the analyses'
compiled systems) ignores a custom Jacobian and differentiates by CasADi's forward mode,
many directions at once.  Forced through the custom Jacobian there (forward and reverse
mode disabled), which an SX graph evaluates once per direction, a Newmark step took
4.1 ms against 3.3 (``benchmarks/bench_elrod_adams.py``), so it is not.  An extrapolated
film (along x) starts its iteration from the active set of its partner on half the axial
intervals, prolonged along x, in 1-4 updates instead of 3-16, and the partner from that of
the film on half its cells around the bore, prolonged round it (:func:`prolong_around`), in
1-2 instead of 6-11; the problem of an M-matrix has one solution, so the film is the same,
bit for bit.  On a mesh the discrete solution satisfies
``p >= 0`` and, as the mesh is refined, ``dp/dn = 0`` at the rupture boundary (the
obstacle-problem limit).

Where the Swift-Stieber film's discretisation error comes from (L/D 0.5, eps 0.3-0.9,
observed orders against 768 cells around and grids doubling each way; the measurements of
issue 25, item 5):

- along x, central differences, regular order 2 (1.85-2.17 on the cylindrical, pocket and
  offset-halves bores): the force extrapolates along x (``FiniteBearing(extrapolation=
  "richardson")`` for "reynolds": the grid and half its axial intervals);
- at a step whose one side cavitates, the face pressure eliminated (the Rayleigh-step flux
  between the two cells): first order (0.1-0.7 with the journal towards the pocket at eps
  0.3 from 24 to 384 cells, 5.5 % of the load at 48 cells), because it puts the film's end at
  the far cell's centre.  With the face's pressure an unknown of its own (``edges=True``) the
  complementarity problem lets the film end on the face, ``P_f = 0``, with its flux from
  the film side, and the order is 2 plus the other end's irregular share (2.0-2.4 there,
  1.6-2.0 on the offset-halves bore).  Wherever ``P_f > 0`` the two are one scheme
  (eliminating ``P_f`` gives the Rayleigh-step flux), so nothing changes away from the steps'
  film ends.  It also keeps the force continuous: the first version (issue 25) switched a
  one-sided flux on by the far cell's state and jumped by up to 3.5 % of the load where the
  film's end moved onto a step (offset-halves, eps 0.9), which stalled Newmark's Newton loop.
  A step that vanishes (``lobe_offset`` to 0.5, ``preload`` to 0) leaves the face
  unknowns: the force moves by 0.07-0.2 % there, which matters only to a sweep in the
  bore's parameters;
- the same on the offset-lobe bore (steps of 0.87 of the clearance where films end and
  re-form), where the cells-only film's observed order was 1.1-1.4: the step faces bring its
  worst error over the journal's directions from 5.3 % to 2.4 % at 48 x 8;
- the trapezoid rule across the film's ends, which cuts the ``c s^2`` tail wherever the end
  falls among the cells: second order but irregular (observed 0.6-3.9 on the cylindrical
  bore), because the discrete obstacle problem itself puts the end on a node (the pressure's
  error near it is ``c delta^2``, delta the end's distance to the node, a fraction of the cell
  squared that varies with the state): the error around the bore does not cancel by
  Richardson.  A tail located by ``sqrt(p)`` from the last two film nodes (tried in issue 25)
  made the force jump where an end crossed a node (the trapezoid's share of the last segment
  against the tail's, ``p h / 6``) and was removed.  Ends inside the cells in the equations
  themselves (the last film cell's pressure ``c s^2``, ``c`` from the half cell beyond, a cut
  control volume, a Newton step per active-set update; tried in issue 25) make the error
  regular: on the cylindrical bore at eps 0.9, 48 x 8, its spread over one cell of journal
  directions fell from 1.2 % to 0.11 % of the load, it converged at order 2 (1.0 % to
  0.26 % from 48 to 96 cells) and a Richardson step around the bore cancelled it (within
  0.14 % on the smooth bores at 72 x 8 with 48 x 8).  In this MX form it cost 5-7 times a
  plain film per cell, and the plain film on 144 x 8 (extrapolated along x) was as close for
  less, so it is not in the package;
- next to a step or groove edge that a thin film meets at high eccentricity (the pocket's
  dam, eps 0.9: 1.06 % on 144 uniform cells; offset halves and grooves 0.44-0.46 %), a
  pressure too steep for the cells: the graded cells (above) take it to 0.13-0.21 %.  A
  Richardson step around the bore there too, ``(5 F_(144, 8) - F_(144, 4) - F_(72, 8)) / 3``
  (tried in issue 25), took the offset-halves bore to 0.02-0.11 % but the pocket's side to
  0.97-1.23 % (72 cells too coarse for the regular error there), so it is not used.
"""

from __future__ import annotations

import math
from typing import NamedTuple

import casadi as ca
import numpy as np

from ..errors import ModelError
from .active_set import until_settled
from .cells import FilmGrid, film_grid, fits_grid, grading_edges, uniform_cells
from .geometry import TWO_PI, Bore

__all__ = ["FilmGrid", "ReynoldsFilm", "face_fields", "film_grid", "fits_grid", "grading_edges",
           "guembel_force_sx", "guembel_pressure_sx", "prolong_along_x", "prolong_around",
           "reynolds_functions", "step_faces", "system_sx", "uniform_cells"]


def _thickness(bore: Bore, arcs: np.ndarray, angles: np.ndarray, y, z):
    """Dimensionless film thickness H at ``angles`` on the given arcs, SX list."""
    delta = bore.reference_clearance
    out = []
    for a, t in zip(arcs, angles, strict=True):
        arc = bore.arcs[int(a)]
        c, s = math.cos(t), math.sin(t)
        h0 = arc.clearance + arc.offset[0] * c + arc.offset[1] * s
        out.append((h0 - y * c - z * s) / delta)
    return out


def _coefficients(bore: Bore, g: FilmGrid, y, z, ydot, zdot, speed):
    """Face conductances k (i+1/2), cell H^3 and the source (times dtheta^2) per cell."""
    k, hs, Hc = face_fields(bore, g, y, z)
    n = g.n_theta
    delta = bore.reference_clearance
    src = []
    for i in range(n):
        ht = -(ydot * math.cos(g.centres[i]) + zdot * math.sin(g.centres[i])) / delta
        # face i + 1/2 is hs[i], face i - 1/2 is hs[i - 1] (periodic)
        src.append(6.0 * speed * (hs[i] - hs[i - 1]) * g.dtheta + 12.0 * ht * g.dtheta**2)
    return k, [h**3 for h in Hc], src


def face_fields(bore: Bore, g: FilmGrid, y, z):
    """``(k, H*, H_c)``, SX lists: the face conductances and Couette thicknesses of the
    faces i + 1/2 (the exact flux of a Rayleigh step; next to a groove the land side's, the
    groove's pressure half a cell from the land cell's centre) and the cell-centre film
    thicknesses.  The one reading of the face rules for every cavitation model, but for
    the step faces whose pressure :func:`system_sx` keeps as an unknown (``faces``), where
    each side's half cell reads its own thickness."""
    HL = _thickness(bore, g.arc_left, g.faces, y, z)
    HR = _thickness(bore, g.arc_right, g.faces, y, z)
    Hc = _thickness(bore, g.arc_centre, g.centres, y, z)
    k, hs = [], []
    n = g.n_theta
    r = [float(v) for v in g.ratios]  # cell widths over dtheta (1 on a uniform grid)
    for i, (hl, hr) in enumerate(zip(HL, HR, strict=True)):
        # face i + 1/2 between cells i and i + 1 (half widths r_i, r_(i+1) dtheta / 2); a
        # groove on one side: its pressure sits at the face, half a cell from the land
        # cell's centre
        rl, rr = r[i], r[(i + 1) % n]
        gl, gr = bool(g.groove[i]), bool(g.groove[(i + 1) % n])
        if gl != gr:
            h = hr if gl else hl
            k.append(2.0 * h**3 / (rr if gl else rl))
            hs.append(h)
            continue
        il3, ir3 = rl / hl**3, rr / hr**3
        k.append(2.0 / (il3 + ir3))
        hs.append((il3 * hl + ir3 * hr) / (il3 + ir3))
    return k, hs, Hc


def _cyclic_solve(lower, diag, upper, rhs):
    """Solve the cyclic tridiagonal system ``lower_i x_{i-1} + diag_i x_i + upper_i x_{i+1}``
    (indices mod n) by Thomas' algorithm plus a Sherman-Morrison correction for the corners;
    ``diag`` and ``rhs`` may be columns (several systems sharing ``lower`` and ``upper``,
    solved elementwise).

    ``diag`` must be strictly dominant and negative (it is: -(k_- + k_+ + lambda H^3))."""
    n = len(diag)
    gam = -diag[0]
    b = list(diag)
    b[0] = diag[0] - gam
    b[n - 1] = diag[n - 1] - upper[n - 1] * lower[0] / gam
    u = [gam] + [0.0] * (n - 2) + [upper[n - 1]]
    # forward sweep shared by both right-hand sides
    cp, dp, up = [None] * n, [None] * n, [None] * n
    cp[0] = upper[0] / b[0]
    dp[0] = rhs[0] / b[0]
    up[0] = u[0] / b[0]
    for i in range(1, n):
        m = b[i] - lower[i] * cp[i - 1]
        cp[i] = upper[i] / m if i < n - 1 else 0.0
        dp[i] = (rhs[i] - lower[i] * dp[i - 1]) / m
        up[i] = (u[i] - lower[i] * up[i - 1]) / m
    yv, zv = [None] * n, [None] * n
    yv[n - 1], zv[n - 1] = dp[n - 1], up[n - 1]
    for i in range(n - 2, -1, -1):
        yv[i] = dp[i] - cp[i] * yv[i + 1]
        zv[i] = up[i] - cp[i] * zv[i + 1]
    vfac = lower[0] / gam  # v = (1, 0, ..., 0, lower_0 / gam)
    ratio = (yv[0] + vfac * yv[n - 1]) / (1.0 + zv[0] + vfac * zv[n - 1])
    return [yv[i] - ratio * zv[i] for i in range(n)]


def _axial(n_axial: int, length: float, radius: float, dtheta: float):
    """Odd DST modes: (k, lambda_k = -R^2 mu_k dtheta^2 > 0, c_k) and the half-grid nodes
    j = 1..n/2 with their quadrature weights along x, m."""
    dx = length / n_axial
    modes = []
    for k in range(1, n_axial, 2):
        half = k * math.pi / (2 * n_axial)
        lam = radius**2 * dtheta**2 * 4.0 * math.sin(half) ** 2 / dx**2
        modes.append((k, lam, 2.0 / n_axial / math.tan(half)))
    # Simpson's rule (n_axial even), exact for the parabolic profile of the short-bearing
    # limit; the mirror half doubles every node but the mid-plane one
    nodes = list(range(1, n_axial // 2 + 1))
    simpson = [(4.0 if j % 2 else 2.0) * dx / 3.0 for j in nodes]
    weights = [w if 2 * j == n_axial else 2.0 * w for j, w in zip(nodes, simpson, strict=True)]
    return modes, nodes, weights


def _positive_part_weights(p, lengths):
    """Nodal weights of the integral of max(p, 0) n over the periodic line through the nodes
    (``p``: SX of shape (nodes, columns), one column per axial node; segment ``i`` from node
    ``i`` to ``i + 1`` of length ``lengths[i]``), the pressure and the normal n interpolated
    linearly between the nodes and the zero crossing exact.

    One branch-free rule for every segment: with ``a+ = max(a, 0)``, ``a- = max(-a, 0)`` at
    its ends and ``t_a = a+ / (a+ + b-)`` (1 when both ends are positive, the crossing's
    fraction of the segment when the pressure falls through zero, 0 when ``a <= 0``), the
    weights ``a+ (t_a/2 - t_a^2/6) + b+ t_b^2/6`` at node a and its mirror at node b are the
    exact integrals of the positive part times the hat functions in every case (both ends
    positive: ``(2a + b)/6``, ``(a + 2b)/6``), and continuous across the crossings."""
    n = p.shape[0]
    L = ca.repmat(ca.DM(lengths), 1, p.shape[1])
    ap, an = ca.fmax(p, 0.0), ca.fmax(-p, 0.0)
    bp, bn = ca.vertcat(ap[1:, :], ap[0, :]), ca.vertcat(an[1:, :], an[0, :])  # node i + 1
    ta = ap / ca.fmax(ap + bn, 1e-300)
    tb = bp / ca.fmax(bp + an, 1e-300)
    sa, sb = ta * ta / 6.0, tb * tb / 6.0
    wa = L * (ap * (0.5 * ta - sa) + bp * sb)  # segment i's share at node i
    wb = L * (bp * (0.5 * tb - sb) + ap * sa)  # ... and at node i + 1
    return wa + ca.vertcat(wb[n - 1, :], wb[: n - 1, :])


def _edge_faces(bore: Bore, g: FilmGrid) -> list[int]:
    """The faces ``i + 1/2`` that are steps of h0 or groove edges, where the pressure has a
    kink (a step: the flux is continuous, H^3 dP/dtheta jumps) or meets the groove's."""
    out = []
    for i, f in enumerate(g.faces):
        for e in bore.edges:
            d = (f - e) % TWO_PI
            if min(d, TWO_PI - d) < 1e-6 * g.dtheta:
                out.append(i)
                break
    return out


def _face_pressures(bore: Bore, g: FilmGrid, y, z, speed, supply: float = 0.0):
    """``{i: (alpha, beta)}`` on the edge faces: the face pressure the scheme implies,
    ``P_f = P_i + alpha (P_{i+1} - P_i) + beta`` at every axial node (``alpha = 0``,
    ``beta = P_s - P_i`` is flagged by ``alpha is None`` on a groove edge: ``P_f = P_s``).

    From the flux through the face seen from the left cell, ``q = 6 Omega H_L - H_L^3 (P_f -
    P_i) / (dtheta / 2)``, and the face flux of the module notes:
    ``alpha = H_L^-3 / (H_L^-3 + H_R^-3)``, ``beta = 3 Omega dtheta (H_L - H*) / H_L^3``."""
    uniform_cells(g, "the Guembel film's face pressures")
    out = {}
    n = g.n_theta
    for i in _edge_faces(bore, g):
        gl, gr = bool(g.groove[i]), bool(g.groove[(i + 1) % n])
        if gl != gr:
            out[i] = (None, supply)
            continue
        hl = _thickness(bore, g.arc_left[i : i + 1], g.faces[i : i + 1], y, z)[0]
        hr = _thickness(bore, g.arc_right[i : i + 1], g.faces[i : i + 1], y, z)[0]
        il3, ir3 = 1.0 / hl**3, 1.0 / hr**3
        hs = (il3 * hl + ir3 * hr) / (il3 + ir3)
        out[i] = (il3 / (il3 + ir3), 3.0 * speed * g.dtheta * (hl - hs) * il3)
    return out


def _jump(bore: Bore, g: FilmGrid, i: int) -> float:
    """``h0`` right of face ``i + 1/2`` minus left of it, over the reference clearance; 0
    where h0 is continuous (a lobe joint, where only its slope jumps)."""
    hl = float(_thickness(bore, g.arc_left[i : i + 1], g.faces[i : i + 1], 0.0, 0.0)[0])
    hr = float(_thickness(bore, g.arc_right[i : i + 1], g.faces[i : i + 1], 0.0, 0.0)[0])
    return hr - hl if abs(hr - hl) > 1e-9 * (abs(hl) + abs(hr)) else 0.0


def _nodes_round(g: FilmGrid, faces) -> tuple[list[float], list[float]]:
    """The quadrature nodes round the bore, every cell centre followed by face ``i + 1/2``
    where ``i in faces``: their angles and the lengths of the segments from each node to
    the next (rad)."""
    angles, lengths = [], []
    n = g.n_theta
    for i in range(n):
        angles.append(float(g.centres[i]))
        # the centre is mid-cell: half of each of cells i and i + 1 to the next centre
        right, left = 0.5 * g.dtheta * g.ratios[i], 0.5 * g.dtheta * g.ratios[(i + 1) % n]
        if i in faces:
            angles.append(float(g.faces[i]))
            lengths += [float(right), float(left)]
        else:
            lengths.append(float(right + left))  # dtheta exactly on uniform cells
    return angles, lengths


def _force_from_nodes(P, weights, g: FilmGrid, scale: float, faces=None):
    """``-R int int p n dtheta dx`` from the nodal pressures (SX, n_theta x axial nodes), the
    edge faces' pressures (``faces``: ``{i: (alpha, beta)}`` of :func:`_face_pressures`)
    inserted as nodes between cells ``i`` and ``i + 1``."""
    faces = faces or {}
    n = g.n_theta
    angles, lengths = _nodes_round(g, faces)
    rows = []
    for i in range(n):
        rows.append(P[i, :])
        if i in faces:
            alpha, beta = faces[i]
            a, b = P[i, :], P[(i + 1) % n, :]
            rows.append(beta * ca.DM.ones(1, P.shape[1]) if alpha is None
                        else a + alpha * (b - a) + beta)
    W = _positive_part_weights(ca.vertcat(*rows), lengths)
    total = ca.mtimes(W, ca.DM(weights))
    normals = ca.DM(np.vstack([np.cos(angles), np.sin(angles)]))
    return -scale * ca.mtimes(normals, total)


def _guembel_columns(bore: Bore, grid: FilmGrid, radius: float, length: float, y, z, ydot,
                     zdot, speed, supply: float = 0.0):
    """Full-film nodal pressures P (dimensionless), SX of shape (n_theta, n_axial/2) at the
    cell centres and the axial nodes j = 1..n_axial/2, by the exact sine-mode solve, and the
    nodes' weights along x; ``P = supply`` on groove cells."""
    uniform_cells(grid, "the Guembel film")
    k, h3, src = _coefficients(bore, grid, y, z, ydot, zdot, speed)
    n = grid.n_theta
    gr = [bool(v) for v in grid.groove]
    modes, nodes, weights = _axial(grid.n_axial, length, radius, grid.dtheta)
    # a groove cell's row is P = P_s (mode by mode: its DST coefficient c_k P_s)
    lower = [0.0 if gr[i] else k[i - 1] for i in range(n)]
    upper = [0.0 if gr[i] else k[i] for i in range(n)]
    # all the modes at once: every entry below is a column over the modes (elementwise)
    lam = ca.DM([mode[1] for mode in modes])
    ck = ca.DM([mode[2] for mode in modes])
    one = ca.DM.ones(len(modes))
    diag = [-one if gr[i] else -(k[i - 1] + k[i]) * one - lam * h3[i] for i in range(n)]
    rhs = [-ck * supply if gr[i] else ck * src[i] for i in range(n)]
    amps = ca.horzcat(*_cyclic_solve(lower, diag, upper, rhs)).T  # (n_theta, modes)
    sines = np.array([[math.sin(kk * math.pi * j / grid.n_axial) for j in nodes]
                      for kk, _, _ in modes])
    return ca.mtimes(amps, ca.DM(sines)), weights


def guembel_pressure_sx(bore: Bore, grid: FilmGrid, radius: float, length: float, y, z, ydot,
                        zdot, speed, supply: float = 0.0) -> ca.SX:
    """Full-film (unclipped) dimensionless pressure ``P = p delta^2 / (eta R^2)``, SX of shape
    (n_theta, n_axial/2) at the cell centres and the axial nodes j = 1..n_axial/2;
    ``supply`` is the grooves' P_s (dimensionless likewise)."""
    P, _ = _guembel_columns(bore, grid, radius, length, y, z, ydot, zdot, speed, supply)
    return P


def guembel_force_sx(bore: Bore, grid: FilmGrid, radius: float, length: float,
                     viscosity: float, y, z, ydot, zdot, speed, supply: float = 0.0,
                     edges: bool = True) -> ca.SX:
    """Film force ``(F_Y, F_Z)`` (N) of the finite bearing with Guembel cavitation, SX
    (``supply``: the grooves' dimensionless P_s; ``edges``: the face pressures at the steps
    and groove edges are quadrature nodes too, else the cell centres' only)."""
    P, weights = _guembel_columns(bore, grid, radius, length, y, z, ydot, zdot, speed, supply)
    # P -> p: eta R^2 / delta^2; force on the journal -R int int p n
    scale = radius * viscosity * radius**2 / bore.reference_clearance**2
    faces = _face_pressures(bore, grid, y, z, speed, supply) if edges else None
    return _force_from_nodes(P, weights, grid, scale, faces)


def step_faces(bore: Bore, g: FilmGrid) -> list[int]:
    """The faces ``i + 1/2`` on a step of h0 (a jump of the clearance, not a groove edge and
    not a lobe joint where only its slope jumps): where the Swift-Stieber film may end on
    the face itself, whose pressure is then an unknown of the complementarity problem."""
    n = g.n_theta
    return [i for i in _edge_faces(bore, g)
            if not (g.groove[i] or g.groove[(i + 1) % n]) and _jump(bore, g, i) != 0.0]


def system_sx(bore: Bore, grid: FilmGrid, radius: float, length: float, y, z, ydot, zdot,
              speed, supply: float = 0.0, faces: bool = False):
    """The discrete film's linear system ``A P = f`` on the half length, as SX expressions.

    The finite-volume scheme of the module notes, before any cavitation: a Swift-Stieber
    solve (:func:`reynolds_functions`) is the complementarity problem ``P >= 0,
    A P - f >= 0, P (A P - f) = 0`` on it, and a different film start (``P = 0`` imposed on
    chosen nodes) is the same system with those rows replaced.

    Parameters
    ----------
    bore : Bore
        The bore geometry (its ``h0`` and arcs).
    grid : FilmGrid
        Where the film is sampled; ``n_axial`` is even.
    radius, length : float
        Journal radius and bearing length, m.
    y, z, ydot, zdot, speed : casadi.SX
        Journal position (m), velocity (m/s) and spin speed (rad/s), symbols or values.
    supply : float
        The grooves' pressure P_s (dimensionless, as P): their rows read ``P = P_s`` and the
        land rows next to them carry its coupling on the right-hand side, so A stays
        symmetric.
    faces : bool
        Keep the pressure on every step face (:func:`step_faces`) as an unknown of its own
        instead of eliminating it: the cells on either side reach it through their half
        cells (conductance ``2 H^3``, Couette thickness of their side) and its row is the
        flux balance of the face, ``2 H_L^3 (P_f - P_L) + 2 H_R^3 (P_f - P_R) =
        6 Omega (H_L - H_R) dtheta``.  Wherever ``P_f`` is free the same scheme (eliminating
        it gives the Rayleigh-step flux of the module notes); in the complementarity
        problem ``P_f >= 0`` lets the film end on the step, continuously.

    Returns
    -------
    A : casadi.SX
        ``(n, n)`` sparse, ``n = (n_theta + n_faces) * n_axial / 2``: the M-matrix of the
        negated discrete operator, symmetric positive definite (the mid-plane row is
        halved).  The unknown ``P[i, j]`` (theta cell ``i``, axial node ``j = 1..n_axial/2``
        from the end) has index ``i * n_axial / 2 + j - 1``; with ``faces`` the pressure on
        the ``q``-th step face follows them, at ``(n_theta + q) * n_axial / 2 + j - 1``.
    f : casadi.SX
        ``(n, 1)`` right-hand side (wedge and squeeze sources); ``P`` is dimensionless,
        ``p = (eta R^2 / delta^2) P``.
    """
    k, hs, Hc = face_fields(bore, grid, y, z)
    h3 = [h**3 for h in Hc]
    n, m = grid.n_theta, grid.n_axial // 2
    delta = bore.reference_clearance
    gr = [bool(v) for v in grid.groove]
    at_face = {i: q for q, i in enumerate(step_faces(bore, grid))} if faces else {}
    HL = _thickness(bore, grid.arc_left, grid.faces, y, z)
    HR = _thickness(bore, grid.arc_right, grid.faces, y, z)
    rho = radius**2 * grid.dtheta**2 / (length / grid.n_axial) ** 2
    ratio = [float(v) for v in grid.ratios]  # each cell's width over dtheta
    rows, cols, vals, f = [], [], [], []

    def entry(r, c, v):
        rows.append(r)
        cols.append(c)
        vals.append(v)

    for i in range(n):
        left, right = (i - 1) % n, i  # the faces i - 1/2 and i + 1/2
        ht = -(ydot * math.cos(grid.centres[i]) + zdot * math.sin(grid.centres[i])) / delta
        for j in range(1, m + 1):
            r = i * m + j - 1
            if gr[i]:  # a groove node: P = P_s
                entry(r, r, 1.0)
                f.append(supply)
                continue
            ax = rho * ratio[i] * h3[i]
            # the mid-plane node (j = m) mirrors j = m - 1 and couples twice to it; its
            # equation is halved, which keeps A symmetric (positive definite)
            half = 0.5 if j == m else 1.0
            diag = 2.0 * ax
            fr = -half * 12.0 * ht * grid.dtheta**2 * ratio[i]
            # each face: its conductance, Couette thickness and the node across it
            for face, nb, sign in ((right, (i + 1) % n, 1.0), (left, left, -1.0)):
                if face in at_face:  # the step face's own pressure, half a cell away
                    h = HL[face] if sign > 0 else HR[face]
                    kk, hstar, col = 2.0 * h**3 / ratio[i], h, (n + at_face[face]) * m + j - 1
                else:
                    kk, hstar, col = k[face], hs[face], nb * m + j - 1
                fr = fr - half * sign * 6.0 * speed * hstar * grid.dtheta
                diag = diag + kk
                if face not in at_face and gr[nb]:  # the groove's known pressure: to f
                    fr = fr + half * kk * supply
                else:
                    entry(r, col, -half * kk)
            entry(r, r, half * diag)
            if j > 1:
                entry(r, r - 1, -ax)
            if j < m:
                entry(r, r + 1, -ax)
            f.append(fr)
    for i, q in at_face.items():
        a, b = 2.0 * HL[i] ** 3 / ratio[i], 2.0 * HR[i] ** 3 / ratio[(i + 1) % n]
        for j in range(1, m + 1):
            half = 0.5 if j == m else 1.0  # as the cells' mid-plane rows, for symmetry
            r = (n + q) * m + j - 1
            entry(r, r, half * (a + b))
            entry(r, i * m + j - 1, -half * a)
            entry(r, ((i + 1) % n) * m + j - 1, -half * b)
            f.append(half * 6.0 * speed * (HL[i] - HR[i]) * grid.dtheta)
    size = (n + len(at_face)) * m
    sp = ca.Sparsity.triplet(size, size, rows, cols)
    # triplet() sorts the entries: map the values through the same order
    order = np.lexsort((np.array(rows), np.array(cols)))
    A = ca.SX(sp, ca.vertcat(*[vals[q] for q in order]))
    return A, ca.vertcat(*f)


class ReynoldsFilm(NamedTuple):
    """The compiled functions of one Swift-Stieber film (:func:`reynolds_functions`)."""

    active: ca.Function
    force: ca.Function
    state: ca.Function
    force_jacobian: ca.Function


def prolong_along_x(coarse, m: int):
    """A film's active set (1 film, 0 cavitated) on ``m`` axial nodes per row (theta cell
    or step face, ``m`` even) from that of the same film on half the axial intervals
    (``m / 2`` nodes per row, the unknowns' order of :func:`system_sx`), MX or DM: the
    coarse film's nodes are every second fine node; a fine node between two coarse ones is
    in the film if either is, the one next to the end (``P = 0``) if its one neighbour is.
    """
    mc = m // 2
    if m % 2 or mc < 1:
        raise ModelError(f"prolong_along_x needs an even number of axial nodes, got {m}")
    pick = np.zeros((m, mc))  # fine node 2 jc + 1 (0-based): coarse jc; 2 jc: coarse jc
    left = np.zeros((m, mc))  # fine node 2 jc: coarse jc - 1 (coarse 0 next to the end)
    for jc in range(mc):
        pick[2 * jc + 1, jc] = pick[2 * jc, jc] = 1.0
        left[2 * jc, max(jc - 1, 0)] = 1.0
    rows = ca.reshape(coarse, mc, coarse.shape[0] // mc)  # column r: row r's nodes
    fine = ca.fmax(ca.mtimes(ca.DM(pick), rows), ca.mtimes(ca.DM(left), rows))
    return ca.reshape(fine, m * rows.shape[1], 1)


def prolong_around(coarse, n_theta: int, n_faces: int, m: int):
    """A film's active set (1 film, 0 cavitated) on ``n_theta`` cells around the bore (then
    ``n_faces`` step faces; ``m`` axial nodes per row, the unknowns' order of
    :func:`system_sx`) from that of the same film on half the cells (``n_theta`` even, the
    bore's steps on the coarser faces too, so the same step faces in the same order), MX or
    DM: each fine cell takes the state of the coarse cell holding it, each step face its own.
    (Also putting in the film a fine cell whose coarse neighbour on its side is, so that the
    film starts on the film side of its ends, took 1-3 updates on 144 x 4 from 72 x 4 where
    this takes 1-2.)
    """
    nc = n_theta // 2
    if n_theta % 2 or nc < 1:
        raise ModelError(f"prolong_around needs an even number of cells, got {n_theta}")
    pick = np.zeros((n_theta + n_faces, nc + n_faces))
    for i in range(n_theta):
        pick[i, i // 2] = 1.0
    for q in range(n_faces):
        pick[n_theta + q, nc + q] = 1.0
    rows = ca.reshape(coarse, m, coarse.shape[0] // m).T  # row r: theta row r's nodes
    fine = ca.mtimes(ca.DM(pick), rows)
    return ca.reshape(fine.T, m * (n_theta + n_faces), 1)


def reynolds_functions(bore: Bore, grid: FilmGrid, radius: float, length: float,
                       viscosity: float, iterations: int, supply: float = 0.0,
                       edges: bool = False, nested: str | None = None) -> ReynoldsFilm:
    """The :class:`ReynoldsFilm` of a Swift-Stieber film: MX functions of (y, z, ydot, zdot,
    speed), never inlined (they are called inside SX graphs):

    - ``active -> mask``: the film nodes (1) and cavitated ones (0) after ``iterations``
      active-set iterations from the Guembel set, declared constant to differentiation;
    - ``force(y, z, ydot, zdot, speed, mask) -> F`` (2x1, N): one sparse solve of the film
      equations on that active set and the force; CasADi differentiates only this one: in
      an MX graph by its custom Jacobian (the implicit function's derivative, one
      factorisation), in an SX graph by its own forward and reverse modes;
    - ``state -> (P, P_faces, changes, violation)``: the nodal pressures (n_theta x
      n_axial/2, dimensionless), those on the step faces (``edges``: one row per face of
      :func:`step_faces`, else none), how many nodes the next iteration would switch, and
      the largest
      complementarity violation ``max(-min(P, 0), -min(A P - f, 0) on cavitated nodes)``
      relative to max |f| (0 for the exact discrete solution);
    - ``force_jacobian(y, z, ydot, zdot, speed, mask) -> (F, J)``: the force and
      ``J = dF/d(y, z, ydot, zdot)`` (2x4) from one factorisation.

    Splitting the iteration (``active``) from the final solve (``force``) keeps the
    derivatives at the cost of one solve: the iterations are not re-run for them.  The
    groove nodes of an axial-groove bore (``P = supply``, dimensionless) are film nodes
    throughout.

    With ``edges`` the pressure on every step face is a node of the problem
    (:func:`system_sx` with ``faces``), so that the film may end on a step, and the force is
    the trapezoid rule on the cell centres and those faces (a groove edge at the groove's
    pressure) around the bore.

    With ``nested="x"`` (``grid.n_axial`` a multiple of 4), ``active`` and ``state`` take a
    sixth input, ``start``: the mask of the same film on half the axial intervals (``active``
    of that film), from which the iteration starts, prolonged along x
    (:func:`prolong_along_x`) and solved once, instead of from the Guembel set.  The film's
    ends and rupture lines hardly move between the two grids, so the iteration settles in
    1-4 updates instead of 3-16 (144 x 8, L/D 0.5, cylindrical, pocket, three-lobe,
    elliptical and offset-halves bores, eps 0.3-0.9).  With ``nested="theta"``
    (``grid.n_theta`` even, the bore's steps on the faces of half the cells) ``start`` is
    the mask of the same film on half the cells around the bore, prolonged by
    :func:`prolong_around`: 1-2 updates instead of 6-11 on 144 x 4 from 72 x 4 (pocket,
    cylindrical and three-lobe bores, eps 0.3-0.9, four journal directions).  The
    complementarity problem of an M-matrix has one solution, which the iteration reaches
    from any start (Hintermueller, Ito and Kunisch 2003, monotonically from its second
    iterate), so a settled result is the same, bit for bit, from any start.
    """
    if nested not in (None, "x", "theta"):
        raise ModelError(f"nested must be None, 'x' or 'theta', got {nested!r}")
    names = ["y", "z", "ydot", "zdot", "speed"]
    sx = [ca.SX.sym(s) for s in names]
    A_sx, f_sx = system_sx(bore, grid, radius, length, sx[0], sx[1], sx[2], sx[3], sx[4],
                           supply, faces=edges)
    system = ca.Function("film_system", sx, [A_sx, f_sx], names, ["A", "f"])
    mx = [ca.MX.sym(s) for s in names]
    A0, f0 = system(*mx)
    ones = ca.DM.ones(f0.shape[0])
    n, m = grid.n_theta, grid.n_axial // 2
    on_faces = step_faces(bore, grid) if edges else []

    def masked_solve(mask, A=A0, f=f0):
        return ca.solve(_on_active_set(A, mask), mask * f, "ldl")

    groove = ca.DM(np.concatenate([np.repeat(grid.groove.astype(float), m),
                                   np.zeros(len(on_faces) * m)]))

    def next_mask(P, A=A0, f=f0):
        return ca.fmax(ca.if_else(P - (ca.mtimes(A, P) - f) / ca.diag(A) > 0, 1.0, 0.0),
                       groove)

    if nested == "x":  # from the active set of the film on half the axial intervals
        start = ca.MX.sym("start", f0.shape[0] // 2)
        mask0 = ca.fmax(prolong_along_x(start, m), groove)
        P0, inputs = masked_solve(mask0), [*mx, start]
    elif nested == "theta":  # from that of the film on half the cells around the bore
        start = ca.MX.sym("start", (n // 2 + len(on_faces)) * m)
        mask0 = ca.fmax(prolong_around(start, n, len(on_faces), m), groove)
        P0, inputs = masked_solve(mask0), [*mx, start]
    else:  # from the Guembel set: the full film's solve, every node in the film
        mask0, P0, inputs = ones, masked_solve(ones), mx
    # skipped once an update leaves the active set unchanged (the unrolled result, exactly)
    A_sym, f_sym = ca.MX.sym("A", A0.sparsity()), ca.MX.sym("f", f0.shape[0])
    P, mask = until_settled("finite_film_active_set", [A_sym, f_sym], [A0, f0],
                            lambda msk: masked_solve(msk, A_sym, f_sym),
                            lambda P, _: next_mask(P, A_sym, f_sym), P0, mask0, iterations)
    in_names = [*names, "start"] if nested else names
    active = ca.Function("finite_film_active_set", inputs, [ca.stop_diff(mask, 1)], in_names,
                         ["mask"], {"never_inline": True})
    msym = ca.MX.sym("mask", f0.shape[0])
    _, _, weights = _axial(grid.n_axial, length, radius, grid.dtheta)
    scale = radius * viscosity * radius**2 / bore.reference_clearance**2
    W, F0 = _force_weights(bore, grid, on_faces, weights, scale, supply, edges, f0.shape[0])
    custom, force_jacobian = _force_derivatives(sx, A_sx, f_sx, system, W, F0, names)
    force = ca.Function("finite_film_reynolds", [*mx, msym],
                        [ca.mtimes(W, masked_solve(msym)) + F0], [*names, "mask"], ["F"],
                        {"never_inline": True, "jac_penalty": 0, "custom_jacobian": custom})
    lam = ca.mtimes(A0, P) - f0
    changes = ca.sum1(ca.fabs(next_mask(P) - mask))
    fs = ca.fmax(ca.mmax(ca.fabs(f0)), 1e-300)  # no source at all (the centre): no violation
    viol = ca.fmax(ca.mmax(ca.fmax(-P, 0.0)), ca.mmax(ca.fmax(-lam * (1.0 - mask), 0.0))) / fs
    nf = len(on_faces)
    faces = ca.reshape(P[n * m :], m, nf).T if nf else ca.MX(0, m)
    state = ca.Function("finite_film_state", inputs,
                        [ca.reshape(P[: n * m], m, n).T, faces, changes, viol], in_names,
                        ["P", "P_faces", "changes", "violation"])
    return ReynoldsFilm(active, force, state, force_jacobian)


def _on_active_set(A, mask):
    """``A~ = D A D + (I - D)``, ``D = diag(mask)``: the film equations on the film nodes
    and ``P = 0`` on the cavitated ones, symmetric as A (MX)."""
    D = ca.diag(mask)
    return ca.mtimes(D, ca.mtimes(A, D)) + ca.diag(ca.DM.ones(mask.shape[0]) - mask)


def _force_weights(bore: Bore, g: FilmGrid, on_faces: list[int], weights, scale: float,
                   supply: float, edges: bool, size: int) -> tuple[ca.DM, ca.DM]:
    """``(W, F0)``: the Swift-Stieber film's force is ``W P + F0`` (N) of the unknowns ``P``
    (the cells' and, with ``edges``, the step faces' pressures; ``F0`` the groove edges'
    share at the groove's pressure, with ``edges``): the trapezoid rule around the bore
    (:func:`_trapezoid_force`, or the cell centres' periodic one) and Simpson's rule along
    x, linear in P (``P >= 0`` on a settled active set, ``P = 0`` exactly on the cavitated
    nodes)."""
    P = ca.MX.sym("P", size)
    if edges:
        F = _trapezoid_force(P, bore, g, on_faces, weights, scale, supply)
    else:
        n, m = g.n_theta, g.n_axial // 2
        wmat = ca.DM(np.outer(weights, np.ones(n)))
        cells = ca.reshape(P, m, n) * wmat  # column i holds P[i, 1..m]
        cos_c = ca.DM(np.cos(g.centres) * g.ratios)  # each centre's cell width / dtheta
        sin_c = ca.DM(np.sin(g.centres) * g.ratios)
        F = -scale * g.dtheta * ca.vertcat(ca.sum1(ca.mtimes(cells, cos_c)),
                                           ca.sum1(ca.mtimes(cells, sin_c)))
    affine = ca.Function("film_force_weights", [P], [ca.jacobian(F, P), F])
    W, F0 = affine(ca.DM.zeros(size))
    return ca.DM(W), ca.DM(F0)


def _force_derivatives(sx: list[ca.SX], A_sx: ca.SX, f_sx: ca.SX, system: ca.Function,
                       W: ca.DM, F0: ca.DM, names: list[str]) -> tuple[ca.Function, ca.Function]:
    """``(custom_jacobian, force_jacobian)`` of the Swift-Stieber force ``F = W P + F0``
    (``P`` the film's solve on a fixed active set): the first the force function's
    ``custom_jacobian``, so that a derivative an MX graph takes of it (forward, reverse,
    Hessians through this graph of its own) costs one factorisation; the second
    ``(y, z, ydot, zdot, speed, mask) -> (F, J)``, ``J = dF/d(y, z, ydot, zdot)``, force and
    Jacobian from that one factorisation.

    On the active set (``D = diag(mask)``) the film equations read ``A~ P = D f``,
    ``A~ = D A D + (I - D)``, with ``D P = P``; at fixed ``P`` the residual ``r = f - A P``
    moves by ``dr`` with the state, so ``A~ dP = D dr`` and ``dF = W dP = (D lam)^T dr`` with
    ``lam = A~^-1 W^T`` (A~ symmetric): ``P`` and ``lam`` from one solve with three
    right-hand sides, then ``dr^T (D lam)`` by reverse mode of the residual (SX).  The same
    derivative, to round-off, as CasADi's reverse mode through the solve, which forms the
    adjoint of every entry of A and solves again (3.1-3.2 times the time on 144 x 8,
    issue 25)."""
    n, nf = f_sx.shape[0], W.shape[0]
    P_sx, seeds = ca.SX.sym("P", n), ca.SX.sym("seeds", n, nf)
    residual = f_sx - ca.mtimes(A_sx, P_sx)
    vjp = ca.Function("film_residual_vjp", [*sx, P_sx, seeds],
                      [ca.jtimes(residual, ca.vertcat(*sx), seeds, True)])
    mx = [ca.MX.sym(s) for s in names]
    mask, out = ca.MX.sym("mask", n), ca.MX.sym("out_F", nf)
    A, f = system(*mx)
    sol = ca.solve(_on_active_set(A, mask), ca.horzcat(mask * f, W.T), "ldl")
    dF = vjp(*mx, sol[:, 0], ca.mtimes(ca.diag(mask), sol[:, 1:])).T  # d(y, z, ..., speed)
    custom = ca.Function("jac_finite_film_reynolds", [*mx, mask, out],
                         [dF[:, k] for k in range(len(names))] + [ca.MX(nf, n)],
                         [*names, "mask", "out_F"], [f"jac_F_{s}" for s in [*names, "mask"]])
    both = ca.Function("finite_film_reynolds_jacobian", [*mx, mask],
                       [ca.mtimes(W, sol[:, 0]) + F0, dF[:, :4]], [*names, "mask"], ["F", "J"])
    return custom, both


def _trapezoid_force(P, bore: Bore, g: FilmGrid, on_faces: list[int], weights, scale: float,
                     supply: float):
    """``-R int int p n dtheta dx`` of a Swift-Stieber film, MX: the trapezoid rule around
    the bore on the cell centres, the step faces (``on_faces``, their pressures the
    unknowns that follow the cells' in ``P``) and the groove edges (at the groove's
    pressure), Simpson's rule along x.  ``P >= 0`` on a settled active set."""
    n, m = g.n_theta, g.n_axial // 2
    cells = ca.reshape(P[: n * m], m, n)  # column i holds P[i, 1..m]
    at_face = {i: q for q, i in enumerate(on_faces)}
    grooves = {i for i in _edge_faces(bore, g) if bool(g.groove[i]) != bool(g.groove[(i + 1) % n])}
    angles, lengths = _nodes_round(g, at_face.keys() | grooves)
    columns = []
    for i in range(n):
        columns.append(cells[:, i])
        if i in at_face:
            q = at_face[i]
            columns.append(P[(n + q) * m : (n + q + 1) * m])
        elif i in grooves:
            columns.append(ca.MX(ca.DM.ones(m) * supply))
    L = np.asarray(lengths)
    w = 0.5 * (L + np.roll(L, 1))  # node k's share of its two segments
    normals = np.vstack([np.cos(angles), np.sin(angles)]) * w
    along = ca.mtimes(ca.DM(weights).T, ca.horzcat(*columns))  # (1, nodes)
    return -scale * ca.mtimes(ca.DM(normals), along.T)
