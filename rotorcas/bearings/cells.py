"""Where a finite film is sampled: cells round the bore and intervals along its length.

Every step of h0 (pocket edges, offset halves and lobes, lobe joints) and every groove edge
lies on a cell face.  The cells are uniform or, for the Swift-Stieber film, graded towards
the clearance jumps and groove edges (:func:`film_grid`'s ``grading``); the schemes on them
are in :mod:`rotorcas.bearings.reynolds`.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ..errors import ModelError
from .geometry import TWO_PI, Bore

__all__ = ["FilmGrid", "film_grid", "fits_grid", "grading_edges", "uniform_cells"]


@dataclass(frozen=True, eq=False)
class FilmGrid:
    """Where the film is sampled: cell centres and faces in theta, nodes along x.

    Attributes
    ----------
    n_theta, n_axial : int
        Cells around the bore and intervals along the length.
    dtheta : float
        Mean cell width ``2 pi / n_theta``, rad (every cell's on a uniform grid).
    centres, faces : ndarray
        Cell-centre angles (n_theta) and the angle of face i + 1/2 (n_theta), rad.
    arc_centre, arc_left, arc_right : ndarray of int
        Bore arc holding each centre, and the arcs on either side of each face.
    groove : ndarray of bool
        Cells inside a supply groove (pressure prescribed); all False but for an
        axial-groove bore.
    ratios : ndarray
        Each cell's width over ``dtheta`` (all 1 on a uniform grid; see :func:`film_grid`'s
        ``grading``); ``dtheta`` is then the mean width, ``2 pi / n_theta``.
    """

    n_theta: int
    n_axial: int
    dtheta: float
    centres: np.ndarray
    faces: np.ndarray
    arc_centre: np.ndarray
    arc_left: np.ndarray
    arc_right: np.ndarray
    groove: np.ndarray
    ratios: np.ndarray

    @property
    def graded(self) -> bool:
        """Whether the cells differ in width."""
        return bool(np.any(self.ratios != 1.0))


def uniform_cells(grid: FilmGrid, what: str) -> None:
    """Raise ModelError if ``grid`` is graded: ``what`` (the Guembel and Elrod-Adams films)
    takes uniform cells only."""
    if grid.graded:
        raise ModelError(f"{what} takes uniform cells: build its grid with grading=0 (graded "
                         f"cells serve the Swift-Stieber film, cavitation='reynolds')")


def film_grid(bore: Bore, n_theta: int, n_axial: int, grading: float = 0.0) -> FilmGrid:
    """The grid for ``bore``; raises ModelError if a step of h0 or a groove edge misses the
    cell faces.

    ``grading`` in [0, 1): cells graded towards the steps of h0 and the groove edges (the
    clearance jumps, not the lobe joints where only its slope jumps).  Each arc between two
    such edges keeps the cells a uniform grid gives it (a groove's, which hold its pressure,
    uniform), with its faces at
    ``theta = e + L s(k / n)``, ``s(u) = u - grading sin(2 pi u) / (2 pi)``, so that the
    cells next to the edges are ``1 - grading`` times the mean width and those half-way
    ``1 + grading`` times, the widths varying smoothly (the second-order scheme stays second
    order) and the same map refined by any grid with more cells; a bore without such edges
    keeps the uniform grid.  A bore whose largest jump is below a tenth of the reference
    clearance takes that share of ``grading`` (:func:`_grading_share`): the faces move
    continuously with a bore parameter that takes the jump to zero, and so does the force.
    """
    origin = bore.arcs[0].start
    dth = TWO_PI / n_theta
    edge = _edge_off_faces(bore, n_theta)
    if edge is not None:
        what = "groove edge" if bore.grooves else "step"
        raise ModelError(
            f"grid n_theta={n_theta} puts no cell face on the {what} of the bore at "
            f"{math.degrees(edge):.6g} deg ({math.degrees(origin):.6g} deg is a face): "
            f"choose n_theta so that 360 deg / n_theta divides the angles between the bore's "
            f"{what}s (a multiple of 12 fits the default pocket and three-lobe bores, a "
            f"multiple of 36 the default 20-deg grooves; fits_grid() of "
            f"rotorcas.bearings.reynolds tells whether an n_theta fits)"
        )
    if not 0.0 <= grading < 1.0:
        raise ModelError(f"grading must be in [0, 1), got {grading!r}")
    knots = sorted({round(((e - origin) % TWO_PI) / dth) % n_theta for e in grading_edges(bore)})
    grading *= _grading_share(bore)
    if grading == 0.0 or not knots:
        faces = origin + dth * np.arange(1, n_theta + 1)
        centres = origin + dth * (np.arange(n_theta) + 0.5)
        ratios = np.ones(n_theta)
    else:  # each arc between two knots (face indices k: the face at origin + k dth)
        at = np.empty(n_theta + 1)
        for a, b in zip(knots, [*knots[1:], knots[0] + n_theta], strict=True):
            u = np.arange(b - a + 1) / (b - a)
            middle = origin + dth * 0.5 * (a + b)  # a groove's cells hold its pressure:
            in_groove = bore.arc_index(middle % TWO_PI) in bore.grooves  # left uniform
            vals = a + (b - a) * (u if in_groove else _graded(u, grading))
            for i, v in zip(range(a, b + 1), vals, strict=True):
                at[i % n_theta] = v - n_theta * (i // n_theta)
        at[n_theta] = at[0] + n_theta
        # faces[i] is face i + 1/2, the right face of cell i (cell i from at[i] to at[i + 1])
        lo, hi = origin + dth * at[:-1], origin + dth * at[1:]
        faces, centres, ratios = hi, 0.5 * (lo + hi), (at[1:] - at[:-1])
    tiny = 1e-6 * dth
    return FilmGrid(
        n_theta=n_theta,
        n_axial=n_axial,
        dtheta=dth,
        centres=centres,
        faces=faces,
        arc_centre=np.array([bore.arc_index(t % TWO_PI) for t in centres]),
        arc_left=np.array([bore.arc_index((t - tiny) % TWO_PI) for t in faces]),
        arc_right=np.array([bore.arc_index((t + tiny) % TWO_PI) for t in faces]),
        groove=np.array([bore.arc_index(t % TWO_PI) in bore.grooves for t in centres],
                        dtype=bool),
        ratios=ratios,
    )


def _graded(u: np.ndarray, grading: float) -> np.ndarray:
    """The faces' positions in an arc between two edges, ``u`` in [0, 1] uniform."""
    return u - grading * np.sin(TWO_PI * u) / TWO_PI


def _grading_share(bore: Bore) -> float:
    """The share of the grading a bore takes: 1 with a groove or a clearance jump of at least
    a tenth of the reference clearance, the largest jump over that below it, so that the
    grid, and the force, move continuously with a bore parameter that takes a jump to zero
    (a lobe offset to 0.5, a pocket's depth to 0)."""
    if bore.grooves:
        return 1.0
    jumps = [abs(st.h0_after - st.h0_before) for st in bore.steps]
    return min(1.0, max(jumps, default=0.0) / (0.1 * bore.reference_clearance))


def grading_edges(bore: Bore) -> list[float]:
    """The angles where the clearance jumps (steps of h0) or a groove starts or ends."""
    out = [st.angle for st in bore.steps
           if abs(st.h0_after - st.h0_before) > 1e-9 * bore.reference_clearance]
    for i in bore.grooves:
        a = bore.arcs[i]
        out += [a.start, a.start + a.extent]
    return out


def fits_grid(bore: Bore, n_theta: int) -> bool:
    """Whether ``n_theta`` cells put a face on every step and groove edge of ``bore``."""
    return _edge_off_faces(bore, n_theta) is None


def _edge_off_faces(bore: Bore, n_theta: int) -> float | None:
    """The first step or groove edge of ``bore`` that ``n_theta`` uniform cells put on no
    face (None if every one is on a face)."""
    origin = bore.arcs[0].start
    dth = TWO_PI / n_theta
    for edge in bore.edges:
        k = ((edge - origin) % TWO_PI) / dth
        if abs(k - round(k)) > 1e-9 * n_theta:
            return edge
    return None
