"""Collocation schemes and the condensed interval maps they lead to.

A collocation of degree d at Gauss-Legendre or Radau IIA points is the Runge-Kutta scheme of
Butcher coefficients ``a``, ``b``, ``c`` (:func:`butcher`).  Condensed onto its boundary state
x and the journal forces f at its points, one interval of eq. 28 reads

    x_next = Phi_x x + Phi_F f,   C X = CP x + CQ f,   f = blk C X,

(:class:`IntervalMaps`), whatever the route that builds the matrices: the first-order form
(:class:`~rotorcas.periodic.collocation.IntervalOperators`), the dense second-order Radau
assembly (:class:`~rotorcas.periodic.monodromy.RadauMonodromy`) or banded solves
(:class:`~rotorcas.periodic.banded_intervals.BandedIntervals`).
"""

from __future__ import annotations

import functools
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.polynomial import legendre as npleg

from .._validate import choice, fmt
from ..compiled import fast
from ..dynamics.system import DynamicSystem
from ..errors import ModelError
from .first_order import evaluate, force_kernel, force_only_kernel

__all__ = [
    "POINTS",
    "CollocationScheme",
    "ForcedIntervals",
    "IntervalMaps",
    "butcher",
    "butcher_nodes",
    "condensed_jacobians",
    "force_systems",
    "stage_blocks",
]

POINTS = ("radau", "legendre")


@functools.lru_cache(maxsize=64)
def _butcher(degree: int, points: str) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    return butcher(degree, points)


@functools.lru_cache(maxsize=64)
def _butcher_eig(degree: int, points: str) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(lam, V, V^-1) with a = V diag(lam) V^-1 for the collocation matrix a (read-only)."""
    lam, V = np.linalg.eig(_butcher(degree, points)[1])
    out = (lam, V, np.linalg.inv(V))
    for arr in out:
        arr.flags.writeable = False
    return out


def butcher(degree: int, points: str) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Collocation points c, matrix a and weights b of Gauss-Legendre or Radau IIA collocation.

    >>> c, a, b = butcher(2, "radau")
    >>> [round(float(v), 12) for v in c]
    [0.333333333333, 1.0]
    """
    choice("points", points, POINTS)
    if not isinstance(degree, int | np.integer) or not 1 <= degree <= 12:
        raise ModelError(f"degree must be an integer in [1, 12], got {fmt(degree)}")
    if points == "legendre":
        c = (npleg.legroots([0] * degree + [1]) + 1) / 2
    else:  # right Radau points: zeros of P_d - P_{d-1} on [-1, 1], mapped to [0, 1]
        coef = np.zeros(degree + 1)
        coef[degree], coef[degree - 1] = 1.0, -1.0
        c = (np.sort(npleg.legroots(coef).real) + 1) / 2
        c[-1] = 1.0
    d = c.size
    a, b = np.zeros((d, d)), np.zeros(d)
    for j in range(d):
        others = np.delete(c, j)
        poly = np.poly1d(np.poly(others)) / np.prod(c[j] - others)
        prim = np.polyint(poly)
        b[j] = prim(1.0) - prim(0.0)
        a[:, j] = prim(c) - prim(0.0)
    return c, a, b


@dataclass(frozen=True)
class CollocationScheme:
    """Intervals, degree and point family of a collocation discretisation."""

    intervals: int = 40
    degree: int = 4
    points: str = "radau"

    def __post_init__(self) -> None:
        if not isinstance(self.intervals, int | np.integer) or self.intervals < 2:
            raise ModelError(f"intervals must be an integer >= 2, got {fmt(self.intervals)}")
        choice("points", self.points, POINTS)
        if not isinstance(self.degree, int | np.integer) or not 1 <= self.degree <= 12:
            raise ModelError(f"degree must be an integer in [1, 12], got {fmt(self.degree)}")


def stage_blocks(Jf: np.ndarray) -> np.ndarray:
    """Block-diagonal journal Jacobians (N, d nb2, d 2 nb2) of every interval from the
    Jacobians Jf (N, d, nb2, 2 nb2) at its collocation points."""
    N, d, nb2 = Jf.shape[0], Jf.shape[1], Jf.shape[2]
    blk = np.zeros((N, d * nb2, d * 2 * nb2))
    for i in range(d):
        blk[:, i * nb2 : (i + 1) * nb2, i * 2 * nb2 : (i + 1) * 2 * nb2] = Jf[:, i]
    return blk


def force_systems(CQ: np.ndarray, Jf: np.ndarray) -> np.ndarray:
    """I - blk_k CQ of every interval (N, d nb2, d nb2): the system whose solution gives
    the journal forces of interval k from blk_k times its stage journal states."""
    N, d, nb2 = Jf.shape[0], Jf.shape[1], Jf.shape[2]
    # blk times a matrix stage by stage: blk is block-diagonal, one (nb2, 2 nb2) per stage
    return np.eye(d * nb2)[None] - (Jf @ CQ.reshape(d, 2 * nb2, d * nb2)[None]).reshape(
        N, d * nb2, d * nb2)


def condensed_jacobians(CQ: np.ndarray, Jf: np.ndarray, right: np.ndarray | None = None,
                        systems: np.ndarray | None = None) -> np.ndarray:
    """W_k = blk_k (I - CQ blk_k)^-1 of every interval (blk_k: :func:`stage_blocks` of the
    Jacobians Jf at its collocation points), so that the journal forces of a perturbation
    are W_k times its stage journal states; as (I - blk_k CQ)^-1 blk_k (the same matrix:
    blk (I - CQ blk) = (I - blk CQ) blk), a system of the d nb2 forces instead of the
    2 d nb2 states.  With ``right`` (2 d nb2, m), W_k @ right instead, as
    (I - blk_k CQ)^-1 (blk_k right), which never forms W_k.  ``systems``: the
    :func:`force_systems` of CQ and Jf, when the caller already has them."""
    N, d, nb2 = Jf.shape[0], Jf.shape[1], Jf.shape[2]
    # the small systems by their inverses: numpy's batched solve costs about 10 us per
    # system of this size in overhead, three times its inverse and product
    Ai = np.linalg.inv(force_systems(CQ, Jf) if systems is None else systems)
    if right is None:
        return Ai @ stage_blocks(Jf)
    m = right.shape[1]
    return Ai @ (Jf @ right.reshape(d, 2 * nb2, m)[None]).reshape(N, d * nb2, m)


class IntervalMaps:
    """The transitions and monodromy of a collocation whose intervals condense to

        x_next = Phi_x x + Phi_F f,   C X = CP x + CQ f,   f = blk C X

    (attributes ``Phi_x``, ``Phi_F``, ``CP``, ``CQ`` and the sizes ``n2``), so that
    G_k = Phi_x + Phi_F W_k CP with W_k = blk_k (I - CQ blk_k)^-1."""

    Phi_x: np.ndarray
    Phi_F: np.ndarray
    CP: np.ndarray
    CQ: np.ndarray
    n2: int

    def transitions(self, Jf: np.ndarray) -> np.ndarray:
        """G_k = dx_{k+1}/dx_k of every interval given the force Jacobians at its points."""
        return self.Phi_x[None] + self.Phi_F[None] @ condensed_jacobians(self.CQ, Jf, self.CP)

    def monodromy(self, Jf: np.ndarray) -> np.ndarray:
        """Product G_{N-1} ... G_0."""
        G = self.transitions(Jf)
        M = G[0]
        for Gk in G[1:]:
            M = Gk @ M
        return M

    def linear(self, x: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """``(CP x, Phi_x x)`` for the boundary states ``x`` (m, n2), as rows: the stage
        journal states and the end states of the intervals' linear parts."""
        return x @ self.CP.T, x @ self.Phi_x.T

    def transition(self, k: int, v: np.ndarray, W: np.ndarray) -> np.ndarray:
        """G_k v for one state v (n2,), given W = :func:`condensed_jacobians` (CQ, Jf)."""
        stages, end = self.linear(v[None])
        return end[0] + self.Phi_F @ (W[k] @ stages[0])


class ForcedIntervals(IntervalMaps):
    """:class:`IntervalMaps` of one system, period and scheme with what a collocation solve
    needs besides: the unbalance forcing of the stages and of the end state (``CRg`` and
    ``phi_g``, complex amplitudes of exp(i Omega t_k)) and the film forces at the points."""

    phi_g: np.ndarray
    CRg: np.ndarray

    def _mesh(self, system: DynamicSystem, period: float, scheme: CollocationScheme) -> None:
        c = _butcher(int(scheme.degree), scheme.points)[0]
        N, d = scheme.intervals, c.size
        h = period / N
        self.t = h * np.arange(N)
        self.tau = (self.t[:, None] + c[None, :] * h).ravel()
        self.h, self.c, self.d, self.N = h, c, d, N
        self.nb2, self.n2 = system.E.shape[0], 2 * system.n
        self.speed = system.speed
        self.system = system

    @functools.cached_property
    def kernel(self) -> Any:
        """The compiled film forces and Jacobians at all N d points (None without films)."""
        return force_kernel(self.system, self.N * self.d) if self.nb2 else None

    def forces(self, Y: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Journal forces and their Jacobians at all collocation points.

        ``Y`` is (N, d, 2 nb2) with (u, v) per point; returns F (N, d, nb2) and
        Jf (N, d, nb2, 2 nb2).
        """
        N, d, nb2 = self.N, self.d, self.nb2
        if self.kernel is None:  # no bearing
            return np.zeros((N, d, 0)), np.zeros((N, d, 0, 0))
        flat = Y.reshape(N * d, 2 * nb2).T
        F, Ju, Jv = evaluate(self.kernel, flat[:nb2], flat[nb2:], self.system.p)
        Jf = np.concatenate([Ju, Jv], axis=2).reshape(N, d, nb2, 2 * nb2)
        return F.T.reshape(N, d, nb2), Jf

    @functools.cached_property
    def force_only(self) -> Any:
        """The compiled film forces alone at all N d points (None without films)."""
        return force_only_kernel(self.system, self.N * self.d) if self.nb2 else None

    def forces_only(self, Y: np.ndarray) -> np.ndarray:
        """Journal forces (N, d, nb2) at all collocation points, without Jacobians."""
        N, d, nb2 = self.N, self.d, self.nb2
        if self.force_only is None:
            return np.zeros((N, d, 0))
        flat = Y.reshape(N * d, 2 * nb2).T
        return fast(self.force_only)(flat[:nb2], flat[nb2:], self.system.p)[0].T.reshape(
            N, d, nb2)

    def stage_forcing(self) -> np.ndarray:
        """Re(CRg exp(i Omega t_k)) for every interval: (N, d * 2 nb2)."""
        return np.real(np.exp(1j * self.speed * self.t)[:, None] * self.CRg[None, :])

    def end_forcing(self) -> np.ndarray:
        """Re(phi_g exp(i Omega t_k)) for every interval: (N, n2)."""
        return np.real(np.exp(1j * self.speed * self.t)[:, None] * self.phi_g[None, :])


def butcher_nodes(scheme: CollocationScheme) -> np.ndarray:
    """The collocation nodes c (in (0, 1]) of one interval of ``scheme``."""
    return _butcher(int(scheme.degree), scheme.points)[0]
