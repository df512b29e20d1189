"""Every root of the reduced quadratic eigenproblem ``det(lambda^2 M + lambda D + K) = 0``
with a round-off bound on each (the direct and the inverse first-order forms, merged), and
the lowest roots by shift-invert Arnoldi: the solvers behind :func:`rotorcas.modal`.

Every function takes the reduced matrices ``Mr``, ``Dr``, ``Kr`` (n x n, real) of
``M q'' + D q' + K q = 0`` and gives roots as a triple ``(lam, vec, bound)``: the roots
lambda (1/s, complex, 2n of them or fewer), their vectors q (n x count, columns; NaN where
not computed) and an absolute bound on each root's round-off error (1/s).
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np
import scipy.linalg as sla
import scipy.sparse as sp
import scipy.sparse.linalg as spla

from ..errors import ModelError
from .refine import root_vectors

#: Multiple of the machine epsilon in the round-off bounds of the eigenvalues.
_ROUNDOFF = 100 * np.finfo(float).eps

_Roots = tuple[np.ndarray, np.ndarray, np.ndarray]

__all__ = ["DENSE_OPERATOR_UP_TO", "VALUES_FROM", "direct_form", "first_order_matrix",
           "inverse_everywhere", "inverse_form", "merge_forms", "oscillatory", "solve_all",
           "solve_sparse", "surely_inverse_only"]


def solve_all(Mr: np.ndarray, Dr: np.ndarray, Kr: np.ndarray, n_rigid: int,
               need: int | None = None) -> _Roots:
    """Every root lambda of det(lambda^2 M + lambda D + K) = 0, its vector and a bound on its
    round-off error (absolute, 1/s), less the 2 n_rigid roots of the rigid-body modes.

    Two factorisations answer for two ends of the spectrum: the direct form (A, or K v =
    w^2 M v) is accurate to ~ eps |lambda_max| in absolute terms, so it resolves the stiff
    modes; the inverse form (mu = 1/lambda: A^-1, or M v = nu K v) to ~ eps / |lambda_min|
    in mu, so it resolves the slow ones whatever the stiffest part of the model, which is
    what a stability verdict needs.  Each root is taken from the form whose bound is the
    smaller there.  Without rigid-body modes both are computed; with them (K singular) only
    the direct form, less its 2 n_rigid smallest roots.  The general direct form's bound is
    one number known from the norm of its matrix, so when every root of the inverse form
    has the smaller bound (the usual case: its bound grows as |lambda|^2 from ~ eps
    |lambda_min|, the direct one is ~ eps |lambda_max|^2) the direct form would give no root
    to the merge and is not decomposed at all: the same roots, one decomposition.

    ``need``: only the lowest ``need`` oscillatory roots need their vectors (NaN for the
    others).  Those are the slow roots, taken from the inverse form, so the general direct
    form is then solved for its eigenvalues alone, and again with vectors should one of
    those roots come from it after all; from :data:`VALUES_FROM` DOFs the inverse form too
    is solved for its eigenvalues alone and the needed vectors found by inverse iteration
    (:func:`_values_then_vectors`).

    Parameters
    ----------
    Mr, Dr, Kr : numpy.ndarray
        The reduced mass, damping (with gyroscopic) and stiffness matrices, n x n.
    n_rigid : int
        Rigid-body modes of the model (K singular): their 2 n_rigid roots nearest zero are
        dropped.
    need : int, optional
        How many of the lowest oscillatory roots need vectors (default: all do).

    Returns
    -------
    lam, vec, bound : numpy.ndarray
        The roots (2n less 2 n_rigid, fewer for massless coordinates), their vectors (n x
        count; NaN columns for roots beyond ``need`` that did not get one) and their
        round-off bounds, in :func:`merge_forms`'s order.

    Raises
    ------
    ModelError
        The mass matrix is singular and the rotor has a rigid-body mode (neither form
        exists).
    """
    symmetric = not np.any(Dr) and np.allclose(Kr, Kr.T, rtol=0, atol=1e-14 * np.abs(Kr).max())
    if symmetric:
        direct = _direct_symmetric(Mr, Kr)
        inverse = None if n_rigid else _inverse_symmetric(Mr, Kr) or inverse_form(Mr, Dr, Kr)
    else:
        if need is not None and not n_rigid and Mr.shape[0] >= VALUES_FROM:
            found = _values_then_vectors(Mr, Dr, Kr, need)
            if found is not None:
                return found
        inverse = None if n_rigid else inverse_form(Mr, Dr, Kr)
        if inverse is not None and surely_inverse_only(Mr, Dr, Kr, inverse):
            return _sorted(inverse)
        first = first_order_matrix(Mr, Dr, Kr)
        if inverse is not None and (first is None or inverse_everywhere(inverse, *first)):
            # the direct form would contribute no root to the merge: skip its decomposition
            return merge_forms(None, inverse) if first is None else _sorted(inverse)
        if need is not None and first is not None and inverse is not None:
            roots = merge_forms(direct_form(Mr, Dr, Kr, vectors=False, first=first), inverse)
            _, vec = oscillatory(roots[0], roots[1])
            if np.all(np.isfinite(vec[:, :need])):
                return roots
        direct = direct_form(Mr, Dr, Kr, first=first) if first is not None else None
    if direct is not None and n_rigid:
        keep = np.argsort(np.abs(direct[0]), kind="stable")[2 * n_rigid :]
        direct = (direct[0][keep], direct[1][:, keep], direct[2][keep])
    return merge_forms(direct, inverse)


#: from this many reduced DOFs ``modal(..., n_modes=k)`` decomposes the inverse form for its
#: eigenvalues alone and finds the k vectors by inverse iteration (below, the full
#: decomposition with vectors costs less than the k small factorisations)
VALUES_FROM = 48


def _values_then_vectors(Mr: np.ndarray, Dr: np.ndarray, Kr: np.ndarray, need: int
                         ) -> _Roots | None:
    """The roots of :func:`solve_all` when the inverse form gives them all, from its
    eigenvalues alone, with the vectors of the lowest ``need`` oscillatory roots by inverse
    iteration on the quadratic problem (NaN for the others); None otherwise (a root from the
    direct form, or a cluster among the needed roots): the caller then decomposes in full."""
    inverse = inverse_form(Mr, Dr, Kr, vectors=False)
    if inverse is None or not surely_inverse_only(Mr, Dr, Kr, inverse):
        return None
    lam, vec, bound = _sorted(inverse)
    osc = np.flatnonzero((lam.imag > 0) & (lam.imag > 1e-3 * np.abs(lam)))
    want = osc[np.argsort(lam.imag[osc])][:need]
    found = root_vectors(Mr, Dr, Kr, lam[want], lam)
    if found is None:
        return None
    vec[:, want] = found
    return lam, vec, bound


def inverse_everywhere(inverse: _Roots, A: np.ndarray, bound: float) -> bool:
    """Whether :func:`merge_forms` would take every root from the inverse form.

    Parameters
    ----------
    inverse : tuple of numpy.ndarray
        The inverse form's roots (:func:`inverse_form`).
    A : numpy.ndarray
        The direct first-order matrix (:func:`first_order_matrix`), 2n x 2n.
    bound : float
        The direct form's round-off bound, one number for all its roots (known from the
        norm of A before any decomposition).

    Returns
    -------
    bool
        True when all 2n roots are in ``inverse`` and each one's bound is below ``bound``.
    """
    return bool(inverse[0].size == A.shape[0] and np.all(inverse[2] < bound))


def surely_inverse_only(Mr: np.ndarray, Dr: np.ndarray, Kr: np.ndarray, inverse: _Roots
                         ) -> bool:
    """A sufficient test for :func:`inverse_everywhere` without building A.

    The direct form's bound is _ROUNDOFF ||A||_1, and ||A||_1 is at least the 1-norm of any
    of its columns, so a few columns of M^-1 K and M^-1 D (the largest, were M diagonal)
    give a lower bound L.

    Parameters
    ----------
    Mr, Dr, Kr : numpy.ndarray
        The reduced matrices, n x n.
    inverse : tuple of numpy.ndarray
        Their inverse form's roots (:func:`inverse_form`).

    Returns
    -------
    bool
        True only when M is invertible, all 2n roots are in ``inverse`` and every root's
        bound is below _ROUNDOFF L / 2: :func:`inverse_everywhere` would then say True too
        (the factor 2 covers any rounding of the column sums), so the inverse form alone
        gives the merged roots to the bit.  False says nothing.
    """
    n = Mr.shape[0]
    if inverse[0].size != 2 * n:
        return False
    try:
        lu = sla.lu_factor(Mr, check_finite=True)
    except (np.linalg.LinAlgError, ValueError):
        return False
    if not np.all(np.diag(lu[0]) != 0):
        return False
    # the columns of M^-1 X largest with M^-1 taken as its diagonal: |X|^T (1 / |diag M|)
    inv_mass = 1.0 / np.maximum(np.abs(np.diag(Mr)), 1e-300)
    cols = []
    for X in (Kr, Dr):
        pick = np.argsort(inv_mass @ np.abs(X))[-3:]
        cols.append(np.abs(sla.lu_solve(lu, X[:, pick])).sum(axis=0).max())
    low = max(cols[0], 1.0 + cols[1])
    return bool(np.all(inverse[2] < 0.5 * _ROUNDOFF * low))


def _sorted(roots: _Roots) -> _Roots:
    """The roots in the order :func:`merge_forms` gives the inverse form's (ascending |lambda|)."""
    order = np.argsort(np.abs(roots[0]), kind="stable")
    return roots[0][order], roots[1][:, order], roots[2][order]


def merge_forms(direct: _Roots | None, inverse: _Roots | None) -> _Roots:
    """Each root from the form whose bound is the smaller there (see :func:`solve_all`).

    Parameters
    ----------
    direct, inverse : tuple of numpy.ndarray or None
        The roots of the direct form (:func:`direct_form`) and of the inverse form
        (:func:`inverse_form`), None where that form does not exist.

    Returns
    -------
    lam, vec, bound : numpy.ndarray
        As many roots as the direct form has: the slow ones from the inverse form while its
        bound (against the direct form's, interpolated in |lambda|) is the smaller,
        ascending in |lambda|, then the direct form's largest; the one form given, as it
        is, when the other is None.

    Raises
    ------
    ModelError
        Both are None (a singular mass matrix and a rigid-body mode).
    """
    if direct is None and inverse is None:
        raise ModelError("the mass matrix is singular and the rotor has a rigid-body mode: "
                         "every DOF needs mass or inertia, or the rotor supports")
    if direct is None or inverse is None:
        return direct or inverse  # type: ignore[return-value]
    # the slow roots from the inverse form while its bound is the smaller, the rest from the
    # direct form (by count, so that no root is lost or doubled at the switch)
    lam_i, vec_i, b_i = inverse
    lam_d, vec_d, b_d = direct
    total = lam_d.size
    take_i = np.flatnonzero(b_i < np.interp(np.abs(lam_i), np.sort(np.abs(lam_d)),
                                            b_d[np.argsort(np.abs(lam_d))]))
    take_i = take_i[np.argsort(np.abs(lam_i[take_i]), kind="stable")][:total]
    rest = np.argsort(-np.abs(lam_d), kind="stable")[: total - take_i.size]
    return (np.concatenate([lam_i[take_i], lam_d[rest]]),
            np.concatenate([vec_i[:, take_i], vec_d[:, rest]], axis=1),
            np.concatenate([b_i[take_i], b_d[rest]]))


def _pairs(w2: np.ndarray, phi: np.ndarray, bound_w2: np.ndarray) -> _Roots:
    """lambda = +-i sqrt(w2) (real +-sqrt(-w2) for w2 < 0) with the bound carried through the
    square root: e / (2 sqrt|w2|), capped at sqrt(e) near zero."""
    root = np.sqrt(w2.astype(complex))
    lam = np.concatenate([1j * root, -1j * root])
    b = bound_w2 / (np.sqrt(np.abs(w2)) + np.sqrt(bound_w2))
    return lam, np.concatenate([phi, phi], axis=1).astype(complex), np.concatenate([b, b])


def _direct_symmetric(Mr: np.ndarray, Kr: np.ndarray) -> _Roots | None:
    try:
        w2, phi = sla.eigh(0.5 * (Kr + Kr.T), 0.5 * (Mr + Mr.T))
    except np.linalg.LinAlgError:
        return None
    e = _ROUNDOFF * max(float(np.abs(w2).max()), 1e-300) if w2.size else 0.0
    return _pairs(w2, phi, np.full(w2.size, e))


def _inverse_symmetric(Mr: np.ndarray, Kr: np.ndarray) -> _Roots | None:
    """M v = nu K v, symmetric-definite when K is positive definite (None otherwise: a
    divergence, left to the general inverse form)."""
    try:
        nu, phi = sla.eigh(0.5 * (Mr + Mr.T), 0.5 * (Kr + Kr.T))
    except np.linalg.LinAlgError:
        return None
    e = _ROUNDOFF * max(float(np.abs(nu).max()), 1e-300)
    ok = nu > e  # nu = 0: a massless coordinate (w infinite)
    w2 = 1.0 / nu[ok]
    return _pairs(w2, phi[:, ok], e * w2**2)


def first_order_matrix(Mr: np.ndarray, Dr: np.ndarray, Kr: np.ndarray
                 ) -> tuple[np.ndarray, float] | None:
    """The direct first-order matrix and the round-off bound of its eigenvalues.

    Parameters
    ----------
    Mr, Dr, Kr : numpy.ndarray
        The reduced matrices, n x n.

    Returns
    -------
    tuple or None
        ``(A, bound)``: A = [[0, I], [-M^-1 K, -M^-1 D]] (2n x 2n) and _ROUNDOFF ||A||_1,
        the absolute bound (1/s) of each of its eigenvalues; None when M is singular.
    """
    n = Mr.shape[0]
    try:
        lu = sla.lu_factor(Mr, check_finite=True)
        if not np.all(np.diag(lu[0]) != 0):
            return None
        Minv_K, Minv_D = sla.lu_solve(lu, Kr), sla.lu_solve(lu, Dr)
    except (np.linalg.LinAlgError, ValueError):
        return None
    A = np.block([[np.zeros((n, n)), np.eye(n)], [-Minv_K, -Minv_D]])
    return A, _ROUNDOFF * float(np.abs(A).sum(axis=0).max())


def direct_form(Mr: np.ndarray, Dr: np.ndarray, Kr: np.ndarray, vectors: bool = True,
            first: tuple[np.ndarray, float] | None = None) -> _Roots | None:
    """The roots of the direct form: the eigenvalues of A (:func:`first_order_matrix`).

    Accurate to ~ eps ||A|| in absolute terms: the stiff modes.

    Parameters
    ----------
    Mr, Dr, Kr : numpy.ndarray
        The reduced matrices, n x n.
    vectors : bool
        Compute the vectors (False: eigenvalues alone, NaN vectors, a fraction of the cost).
    first : tuple, optional
        ``(A, bound)`` when already built.

    Returns
    -------
    tuple of numpy.ndarray or None
        ``(lam, vec, bound)``: 2n roots in LAPACK's order, their q halves and one bound for
        all; None when M is singular.
    """
    n = Mr.shape[0]
    first = first or first_order_matrix(Mr, Dr, Kr)
    if first is None:
        return None
    A, bound = first
    if not vectors:  # eigenvalues alone: a fraction of the cost
        lam = sla.eigvals(A)
        return lam, np.full((n, lam.size), np.nan, dtype=complex), np.full(lam.size, bound)
    lam, vec = sla.eig(A)
    return lam, vec[:n], np.full(lam.size, bound)


def inverse_form(Mr: np.ndarray, Dr: np.ndarray, Kr: np.ndarray, vectors: bool = True
             ) -> _Roots | None:
    """The roots of the inverse form: mu = 1/lambda, the eigenvalues of A^-1.

    A^-1 = [[-K^-1 D, -K^-1 M], [I, 0]]; mu is accurate to ~ eps ||A^-1||, so lambda to that
    times |lambda|^2: the slow modes, whatever the stiffest part of the model.

    Parameters
    ----------
    Mr, Dr, Kr : numpy.ndarray
        The reduced matrices, n x n.
    vectors : bool
        Compute the vectors (False: eigenvalues alone, NaN vectors).

    Returns
    -------
    tuple of numpy.ndarray or None
        ``(lam, vec, bound)`` in LAPACK's order, less the infinite roots of massless
        coordinates (mu = 0), with bound _ROUNDOFF ||A^-1||_1 |lambda|^2; None when K is
        singular or its factorisation is not finite.
    """
    n = Mr.shape[0]
    try:
        lu = sla.lu_factor(Kr)
    except (np.linalg.LinAlgError, ValueError):
        return None
    if not (np.all(np.isfinite(lu[0])) and np.all(np.diag(lu[0]) != 0)):
        return None
    Ainv = np.block([[-sla.lu_solve(lu, Dr), -sla.lu_solve(lu, Mr)],
                     [np.eye(n), np.zeros((n, n))]])
    if vectors:
        mu, vec = sla.eig(Ainv)
    else:
        mu = sla.eigvals(Ainv)
        vec = np.full((2 * n, mu.size), np.nan, dtype=complex)
    ok = np.abs(mu) > 0  # mu = 0 only for a massless coordinate (lambda infinite)
    lam = 1.0 / mu[ok]
    e_mu = _ROUNDOFF * float(np.abs(Ainv).sum(axis=0).max())
    return lam, vec[n:, ok], e_mu * np.abs(lam) ** 2


def oscillatory(lam: np.ndarray, vec: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """The oscillatory roots: one of each pair (Im > 0), ascending in Im.

    Overdamped roots are dropped: real ones and pairs that gyroscopic coupling splits by a
    tiny Im (Im < 1e-3 |lambda|).  The test is relative to each root itself, so a slow whirl
    survives next to a stiff light part.

    Parameters
    ----------
    lam : numpy.ndarray
        Roots, 1/s.
    vec : numpy.ndarray
        Their vectors, one column each.

    Returns
    -------
    lam, vec : numpy.ndarray
        The kept roots, ascending in Im (the damped natural frequency), and their columns.
    """
    keep = (lam.imag > 0) & (lam.imag > 1e-3 * np.abs(lam))
    lam, vec = lam[keep], vec[:, keep]
    order = np.argsort(lam.imag)
    return lam[order], vec[:, order]


class _Operator(spla.LinearOperator):
    """A LinearOperator whose ``matvec`` is the given function itself: ARPACK's vectors
    go to it as they come, without the generic shape checks and reshaping around every
    product (a fifth of a small model's Arnoldi time)."""

    def __init__(self, matvec: Callable[[np.ndarray], np.ndarray], n: int) -> None:
        super().__init__(np.dtype(float), (n, n))
        self.matvec = matvec  # type: ignore[method-assign]

    def _matvec(self, x: np.ndarray) -> np.ndarray:
        return self.matvec(np.ravel(x))

    def _matmat(self, X: np.ndarray) -> np.ndarray:
        return np.column_stack([self.matvec(np.ascontiguousarray(c)) for c in X.T])


#: ARPACK's relative tolerance on mu = 1/lambda (so on lambda too)
_ARNOLDI_TOL = 1e-12


#: largest backward error of an Arnoldi root accepted (a backward-stable decomposition's
#: are ~1e-15, the benchmark rotors' Arnoldi roots 1e-16..5e-14; on a nearly free rotor,
#: soft supports making the operator's norm 1e10 times its smallest eigenvalue, they reach
#: 1e-3: roots a few percent off, which the full decomposition then replaces)
_BACKWARD_TOL = 1e-10


def _backward_error(M: np.ndarray, D: np.ndarray, K: np.ndarray, lam: np.ndarray,
                    q: np.ndarray) -> float:
    """The largest backward error of the eigenpairs (lam_i, q[:, i]) of the quadratic
    problem, ||P(lam) q|| / ((|lam|^2 ||M|| + |lam| ||D|| + ||K||) ||q||) (Tisseur 2000),
    in 1-norms of the matrices."""
    if lam.size == 0:
        return 0.0
    k = lam.size
    Q = np.hstack([q.real, q.imag])  # real products (n x n by n x 2k): no complex BLAS call

    def times(X: np.ndarray) -> np.ndarray:
        XQ = X @ Q
        return XQ[:, :k] + 1j * XQ[:, k:]

    res = times(K) + times(D) * lam + times(M) * lam**2
    norms = [float(np.abs(X).sum(axis=0).max()) for X in (M, D, K)]
    mag = np.abs(lam)
    scale = (mag**2 * norms[0] + mag * norms[1] + norms[2]) * np.linalg.norm(q, axis=0)
    return float(np.max(np.linalg.norm(res, axis=0) / np.maximum(scale, 1e-300)))


def _inverse_norm_bound(lu: spla.SuperLU) -> float:
    """||K^-1||_1 from its LU, estimated by Higham's method (a few solves with K and
    K^T; the estimate is within a factor of about 3 of the norm and exact for most
    matrices)."""
    op = spla.LinearOperator(lu.shape, matvec=lu.solve,
                             rmatvec=lambda x: lu.solve(x, trans="T"), dtype=float)
    return float(spla.onenormest(op))


#: up to this many reduced DOFs Arnoldi applies the inverse first-order operator as one
#: dense matrix (formed from the sparse LU of K): cheaper than a solve at every step
DENSE_OPERATOR_UP_TO = 128


def solve_sparse(
    Mr: np.ndarray, Dr: np.ndarray, Kr: np.ndarray, n_modes: int, spare_pairs: int = 4
) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray] | None:
    """The lowest modes by Arnoldi on the inverse first-order form (the largest mu = 1/lambda
    of A^-1 = [[-K^-1 D, -K^-1 M], [I, 0]], the same operator as shift-invert about 0),
    applied through a sparse LU of K; None if K cannot be factorised (a rigid-body mode:
    then the dense solver is used).  Returns the oscillatory roots (ascending in Im), their
    vectors, every root Arnoldi found (real ones and both members of each pair: all the
    roots nearer zero than the farthest of them) and a round-off bound on each of those.

    ``spare_pairs``: roots asked beyond the n_modes pairs, in pairs.  Arnoldi takes the
    roots nearest zero, the modes are then ranked by frequency, so a heavily damped mode of
    low frequency but larger |lambda| needs the spare ones to be among them (4 for
    :func:`rotorcas.modal`; the Campbell grid, whose pool already holds twice the tracked
    modes, asks 1: ARPACK's cost grows fast with the roots asked).

    The bound of a root is that of the inverse form (:func:`inverse_form`): eps ||A^-1|| in mu,
    eps ||A^-1|| |lambda|^2 in lambda, with ||A^-1||_1 exact for the dense operator and
    bounded by ||K^-1||_1 (estimated) times the norms of D and M otherwise, plus ARPACK's
    tolerance.  On a nearly free rotor (soft supports: a tiny slowest root, a large
    ||A^-1||) the fast roots are only that accurate, and their real parts scatter by as
    much.

    The state is [q, lambda q / w0] with w0 ~ the slowest |lambda| (the Rayleigh quotient of
    K's deflection under M's inertia load): unscaled, the q half of a slow mode's Krylov
    vectors is ~1/|lambda| of the other and its roots lose ~3 digits (1e-9 instead of 1e-12).

    Parameters
    ----------
    Mr, Dr, Kr : numpy.ndarray
        The reduced matrices, n x n.
    n_modes : int
        Oscillatory modes wanted.
    spare_pairs : int
        Pairs of roots asked beyond them (see above).

    Returns
    -------
    tuple of numpy.ndarray or None
        ``(lam, vec, found, bound)``: the oscillatory roots (at least ``n_modes``, ascending
        in Im) and their vectors, every root found and the bound of each of those; None when
        K cannot be factorised, ARPACK fails, too few oscillatory roots are found, or a
        root's backward error exceeds _BACKWARD_TOL (the caller then decomposes in full).
    """
    n = Mr.shape[0]
    try:
        lu = spla.splu(sp.csc_matrix(Kr))
    except RuntimeError:  # exactly singular
        return None
    u = lu.solve(Mr @ np.ones(n))
    w0 = float(np.sqrt(abs(u @ Kr @ u) / max(abs(u @ Mr @ u), 1e-300)))
    if not (np.isfinite(w0) and w0 > 0):
        w0 = 1.0
    # [D, w0 M] [q; p] = D q + M (w0 p): one product and one solve per step (ARPACK calls
    # this some 70 times, so its overhead is much of a small model's cost)
    DM = np.hstack([Dr, w0 * Mr])
    if n <= DENSE_OPERATOR_UP_TO:
        # the operator itself, dense: one matrix-vector product per step
        A = np.zeros((2 * n, 2 * n))
        A[:n] = lu.solve(DM)
        np.negative(A[:n], out=A[:n])
        A[n:, :n] = np.eye(n) / w0
        op = _Operator(A.dot, 2 * n)
        norm = float(np.abs(A).sum(axis=0).max())
    else:
        DMs, solve = sp.csr_matrix(DM), lu.solve

        def matvec(x: np.ndarray) -> np.ndarray:
            out = np.empty(2 * n)
            out[:n] = solve(DMs @ x)
            np.negative(out[:n], out=out[:n])
            np.multiply(x[:n], 1.0 / w0, out=out[n:])
            return out

        op = _Operator(matvec, 2 * n)
        norm = _inverse_norm_bound(lu) * float(np.abs(DM).sum(axis=0).max()) + 1.0 / w0
    # a fixed start (ARPACK's own is random): the same modes, to the bit, on every call
    v0 = np.random.default_rng(0).standard_normal(2 * n)
    # the two roots of each of n_modes pairs and the spare pairs; should overdamped roots
    # leave fewer than n_modes pairs among them, once more with room for those and 6 more
    extra = 2 * spare_pairs
    for _ in range(2):
        k = min(2 * n_modes + extra, 2 * n - 2)
        try:
            mu, vecs = spla.eigs(op, k=k, which="LM", tol=_ARNOLDI_TOL, v0=v0)
        except (RuntimeError, spla.ArpackError):
            return None
        ok = np.abs(mu) > 0
        found = 1.0 / mu[ok]
        lam, vec = oscillatory(found, vecs[n:, ok])
        if lam.size >= n_modes:
            if _backward_error(Mr, Dr, Kr, found, vecs[:n, ok]) > _BACKWARD_TOL:
                return None  # Arnoldi's roots are not roots of the model: decompose in full
            mag = np.abs(found)
            return lam, vec, found, _ROUNDOFF * norm * mag**2 + _ARNOLDI_TOL * mag
        extra = 2 * n_modes + extra - 2 * lam.size + 6
    return None
