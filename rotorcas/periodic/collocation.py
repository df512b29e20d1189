"""Piecewise-polynomial collocation of periodic orbits, condensed interval by interval.

On each of ``intervals`` equal intervals of the period the state is a polynomial of degree
``degree`` collocated at Gauss-Legendre or Radau IIA points (the collocation methods as
Runge-Kutta schemes, Butcher coefficients ``a``, ``b``, ``c``).  The linear part of eq. 28
is the same on every interval, so its collocation matrix L0 = I - h (a kron A0) is factorised
once; each interval then condenses exactly onto its boundary state x_k and the journal states
Y at its collocation points:

    Y = CP x_k + CQ F(Y) + Re(cg exp(i Omega t_k)),    x_{k+1} = Phi_x x_k + Phi_F F(Y) + ...

a small Newton problem per interval (4 unknowns per bearing and point).  The periodicity
x_N = x_0 closes a block-cyclic system on the boundary states, solved by cyclic elimination
(the equivalent of multiple shooting); its condensed matrix is I - M with M = G_{N-1} ... G_0
the monodromy matrix, so the Floquet multipliers come with the solution.  The same interval
linearisation gives the monodromy of an orbit found by any other method.
"""

from __future__ import annotations

import functools
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np
from numpy.polynomial import legendre as npleg
from scipy.sparse.linalg import LinearOperator, gmres

from .._validate import choice, fmt
from ..dynamics.system import DynamicSystem
from ..errors import ConvergenceError, ModelError
from .bore import journal_limit
from .first_order import FirstOrder, evaluate, force_kernel

__all__ = [
    "POINTS",
    "CollocationScheme",
    "IntervalMaps",
    "IntervalOperators",
    "butcher",
    "butcher_nodes",
    "condensed_jacobians",
    "solve_collocation",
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


def _shifted_inverses(A0: np.ndarray, shifts: np.ndarray) -> np.ndarray:
    """(I - c A0)^-1 for each shift c, with A0 = [[0, I], [-A, -B]] inverted through the
    n x n Schur complement S = I + c B + c^2 A:
    (I - c A0)^-1 = [[I - c^2 S^-1 A, c S^-1], [-c S^-1 A, S^-1]]."""
    n = A0.shape[0] // 2
    A, B = -A0[n:, :n], -A0[n:, n:]
    I = np.eye(n)
    c = shifts[:, None, None]
    Si = np.linalg.inv(I[None] + c * B[None] + c * c * A[None])
    SiA = Si @ A
    top = np.concatenate([I[None] - c * c * SiA, c * Si], axis=2)
    bottom = np.concatenate([-c * SiA, Si], axis=2)
    return np.concatenate([top, bottom], axis=1)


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


class IntervalOperators(IntervalMaps):
    """The condensed collocation operators of one system, period and scheme."""

    def __init__(self, system: DynamicSystem, period: float, scheme: CollocationScheme) -> None:
        fo = FirstOrder.of(system)
        c, a, b = _butcher(int(scheme.degree), scheme.points)
        N, d = scheme.intervals, c.size
        h = period / N
        n2, nb2 = fo.A0.shape[0], fo.Bf.shape[1]
        w = system.speed
        # L0 = I - h (a kron A0) is block-diagonalised by the eigenvectors of a:
        # L0^-1 = (V kron I) diag((I - h lam_i A0)^-1) (V^-1 kron I), d small inverses.
        lam, V, Vi = _butcher_eig(int(scheme.degree), scheme.points)
        W = _shifted_inverses(fo.A0, h * lam)
        e_ch = np.exp(1j * w * c * h)

        def apply(right: tuple[np.ndarray, np.ndarray | None]) -> np.ndarray:
            """L0^-1 (X kron B) for X = right[0] (d x m) and B = right[1] (n2 x r; None:
            the identity, whose product need not be formed)."""
            X, B = right
            WB = W if B is None else W @ B  # (d, n2, r)
            inner = Vi @ X  # (d, m)
            Z = WB[:, :, None, :] * inner[:, None, :, None]  # (d, n2, m, r)
            blocks = np.tensordot(V, Z, axes=(1, 0))
            return blocks.reshape(d * n2, X.shape[1] * WB.shape[2])

        P = np.real(apply((np.ones((d, 1)), None))).reshape(d, n2, n2)
        Q = np.real(apply((h * a, fo.Bf))).reshape(d, n2, d * nb2)
        Rg = apply((h * a @ e_ch[:, None], fo.g[:, None]))[:, 0].reshape(d, n2)
        # the quadrature x_{k+1} = x_k + h sum_i b_i x'(tau_i) and the journal rows C X_i,
        # block by block rather than through Kronecker products
        A0 = fo.A0
        self.Phi_x = np.eye(n2) + h * A0 @ np.tensordot(b, P, 1)
        self.Phi_F = h * A0 @ np.tensordot(b, Q, 1) + h * np.hstack([bi * fo.Bf for bi in b])
        self.phi_g = h * A0 @ (b @ Rg) + h * (b @ e_ch) * fo.g
        self.CP = (fo.C @ P).reshape(d * fo.C.shape[0], n2)
        self.CQ = (fo.C @ Q).reshape(d * fo.C.shape[0], d * nb2)
        self.CRg = (Rg @ fo.C.T).ravel()
        self.t = h * np.arange(N)
        self.tau = (self.t[:, None] + c[None, :] * h).ravel()
        self.h, self.c, self.d, self.N, self.nb2, self.n2 = h, c, d, N, nb2, n2
        self.speed = w
        self.system = system
        self.kernel = force_kernel(system, N * d) if nb2 else None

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

    def stage_forcing(self) -> np.ndarray:
        """Re(CRg exp(i Omega t_k)) for every interval: (N, d * 2 nb2)."""
        return np.real(np.exp(1j * self.speed * self.t)[:, None] * self.CRg[None, :])


def static_force(system: DynamicSystem) -> float:
    """Largest static film force of the system's journals, N (0 without films)."""
    from ..dynamics.journal import JournalParameters as JP

    if not system.p.size:
        return 0.0
    return float(np.abs(system.p.reshape(-1, JP.SIZE)[:, JP.SLOTS["force"]]).max())


def roundoff_floor(ops: IntervalOperators, G: np.ndarray, F: np.ndarray, other: float) -> float:
    """What the arithmetic can reach in a residual with the term F @ G.T: the dynamic film
    force is the difference F(u0 + u) - F0 of two forces of the static load's size, so it
    carries a round-off of a few ulps of F0 whatever its own size (at low speed or small
    unbalance it is far smaller than F0), and G maps that into the residual."""
    f = static_force(ops.system) + (np.abs(F).max() if F.size else 0.0)
    g = np.abs(G).sum(axis=1).max() if G.size else 0.0
    return float(64 * np.finfo(float).eps * (g * f + other))


def _interval_newton(ops: IntervalOperators, x: np.ndarray, Y: np.ndarray, forcing: np.ndarray,
                     tol: float, max_iter: int = 30) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Solve the condensed interval equations for Y given the boundary states x (N, n2)."""
    N, d, nb2 = ops.N, ops.d, ops.nb2
    if nb2 == 0:  # a linear rotor: nothing to solve inside the intervals
        return (Y, *ops.forces(Y))
    lin = x @ ops.CP.T + forcing
    limit = journal_limit(ops.system)
    for _ in range(max_iter):
        F, Jf = ops.forces(Y)
        R = Y.reshape(N, -1) - lin - F.reshape(N, -1) @ ops.CQ.T
        scale = max(np.abs(Y).max(), 1e-300)
        if not np.all(np.isfinite(R)):
            break
        floor = roundoff_floor(ops, ops.CQ, F, np.abs(lin).max())
        if np.abs(R).max() <= max(tol * scale, floor):
            return Y, F, Jf
        blk = stage_blocks(Jf)
        A = np.eye(d * 2 * nb2)[None] - ops.CQ[None] @ blk
        dY = np.linalg.solve(A, R[..., None])[..., 0].reshape(Y.shape)
        if limit is not None:  # no step out of the bore (the film force is undefined there)
            u, du = Y[..., :nb2].reshape(-1, nb2).T, dY[..., :nb2].reshape(-1, nb2).T
            dY = limit.step(u, -du) * dY
        Y = Y - dY
        # R is the small difference of large terms (the linear part and the condensed film
        # forces cancel), so its round-off floor can lie above tol; the Newton correction
        # measures Y's error directly: once it is below tol, Y is converged (quadratically,
        # its remaining error is of the order of the correction squared)
        if np.abs(dY).max() <= tol * scale:
            return (Y, *ops.forces(Y))
    raise ConvergenceError("the collocation interval equations did not converge (a journal "
                           "state left the bore or the interval Newton stalled); try more "
                           "intervals", solver="newton", status="interval newton max_iter")


#: above this many first-order states the cyclic Newton system is solved matrix-free (GMRES
#: on products with the interval transitions, never formed) instead of through the dense
#: monodromy: N products of 2n x 2n matrices per iteration are most of collocation's cost on
#: a model of hundreds of DOFs
MATRIX_FREE_ABOVE = 200


def solve_collocation(
    system: DynamicSystem,
    period: float,
    scheme: CollocationScheme,
    x0: np.ndarray,
    tol: float = 1e-11,
    max_iter: int = 50,
    journal_states: Callable[[np.ndarray], np.ndarray] | None = None,
    monodromy: bool = False,
) -> tuple[np.ndarray, np.ndarray, np.ndarray | None, int, IntervalOperators]:
    """Periodic collocation solution from the boundary-state guess ``x0`` (N, 2n).

    ``journal_states(t)``, optional: the guess's journal states (u, u') at times t,
    (len(t), 2 nb2), the first iterate of the stage unknowns (without it, the linear
    prediction from x0, which ignores the film and can lie outside the bore).

    Returns ``(x, Y, monodromy, iterations, operators)``: boundary states (N, 2n), journal
    states at the collocation points (N, d, 2 nb2), and the monodromy of the converged
    orbit if ``monodromy`` (else None).  The Newton step's cyclic system
    dx_{k+1} = G_k dx_k + r_k, dx_N = dx_0 is solved through the dense monodromy for small
    models and matrix-free above :data:`MATRIX_FREE_ABOVE` states (GMRES on
    (I - M) dx_0 = s, the products with G_k = Phi_x + Phi_F W_k CP taken without forming
    it), falling back to the dense route if GMRES does not converge.
    """
    ops = IntervalOperators(system, period, scheme)
    N, d, nb2 = ops.N, ops.d, ops.nb2
    forcing = ops.stage_forcing()
    gk = np.real(np.exp(1j * ops.speed * ops.t)[:, None] * ops.phi_g[None, :])
    x = np.asarray(x0, dtype=float).copy()
    Y = (x @ ops.CP.T + forcing).reshape(N, d, 2 * nb2)
    if journal_states is not None and nb2:
        tau = (ops.t[:, None] + ops.c[None, :] * ops.h).ravel()
        Y = np.asarray(journal_states(tau), dtype=float).reshape(N, d, 2 * nb2)
    scale = max(np.abs(x).max(), 1e-300)
    for it in range(1, max_iter + 1):
        Y, F, Jf = _interval_newton(ops, x, Y, forcing, 1e-3 * tol)
        x_next = x @ ops.Phi_x.T + F.reshape(N, -1) @ ops.Phi_F.T + gk
        r = x_next - np.roll(x, -1, axis=0)  # r_k = Phi_k(x_k) - x_{k+1}
        floor = roundoff_floor(ops, ops.Phi_F, F.reshape(N, -1), np.abs(x_next).max())
        if np.abs(r).max() <= max(tol * scale, floor):
            return x, Y, ops.monodromy(Jf) if monodromy else None, it, ops
        x = x + _cyclic_step(ops, Jf, r)
        scale = max(np.abs(x).max(), 1e-300)
    raise ConvergenceError(f"periodic collocation did not converge in {max_iter} iterations",
                           solver="newton", status="max_iter")


def _cyclic_step(ops: IntervalOperators, Jf: np.ndarray, r: np.ndarray) -> np.ndarray:
    """The Newton correction dx (N, n2) of the periodic collocation equations:
    dx_{k+1} = G_k dx_k + r_k with dx_N = dx_0."""
    N, n2 = ops.N, ops.n2
    if n2 > MATRIX_FREE_ABOVE:
        WCP = condensed_jacobians(ops.CQ, Jf, ops.CP)  # (N, d nb2, n2): W_k CP

        def G(k: int, v: np.ndarray) -> np.ndarray:
            return ops.Phi_x @ v + ops.Phi_F @ (WCP[k] @ v)

        s = np.zeros(n2)
        for k in range(N):
            s = G(k, s) + r[k]

        def one_minus_m(v: np.ndarray) -> np.ndarray:
            w = v
            for k in range(N):
                w = G(k, w)
            return v - w

        A = LinearOperator((n2, n2), matvec=one_minus_m, dtype=float)
        dx0, info = gmres(A, s, rtol=1e-13, atol=0.0, restart=60, maxiter=10)
        if info == 0 and np.all(np.isfinite(dx0)):
            dx = np.empty_like(r)
            dx[0] = dx0
            for k in range(N - 1):
                dx[k + 1] = G(k, dx[k]) + r[k]
            return dx
    G_all = ops.transitions(Jf)
    s = np.zeros(n2)
    M = np.eye(n2)
    for k in range(N):
        s = G_all[k] @ s + r[k]
        M = G_all[k] @ M
    try:
        dx0 = np.linalg.solve(np.eye(n2) - M, s)
    except np.linalg.LinAlgError:
        raise ConvergenceError("the periodic collocation system is singular (a Floquet "
                               "multiplier at +1: a fold)", solver="newton",
                               status="singular") from None
    dx = np.empty_like(r)
    dx[0] = dx0
    for k in range(N - 1):
        dx[k + 1] = G_all[k] @ dx[k] + r[k]
    return dx


def butcher_nodes(scheme: CollocationScheme) -> np.ndarray:
    """The collocation nodes c (in (0, 1]) of one interval of ``scheme``."""
    return _butcher(int(scheme.degree), scheme.points)[0]
