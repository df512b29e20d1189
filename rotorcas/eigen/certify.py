"""A proof that the roots Arnoldi did not compute cannot grow: the stability verdict on every
eigenvalue of ``det(lambda^2 M + lambda D + K) = 0`` from its lowest roots alone.

Shift-invert Arnoldi finds the roots nearest zero; every other root is at least as far out,
``|lambda| >= R``.  For such a root with vector x, the scalar equation
``x^H P(lambda) x = 0`` divided by lambda has the real part

    a (m + k_s / |lambda|^2) = -(d_s + k_c b / |lambda|^2),    lambda = a + i b,

with ``m = x^H M x``, ``d_s = x^H D_s x``, ``k_s = x^H K_s x`` (D_s, K_s the symmetric
parts) and ``k_c = Im(x^H K x)`` from the skew (circulatory) part of K; the gyroscopic and
any other skew part of D drop out exactly.  Since ``|b| / |lambda|^2 <= 1 / R`` and
``|k_c| <= x^H W x`` with W the matrix absolute value of ``i K_skew`` (nonzero only at the
DOFs where K is not symmetric: the cross-coupled bearings), two positive-definiteness tests
settle every such root at once:

1. ``K_s + (R^2 / 4) M > 0``, so ``m + k_s / |lambda|^2 > 3 m / 4``;
2. ``D_s - W / R + tau R M > 0`` with ``tau = 3/4 tol``, so
   ``d_s + k_c b / |lambda|^2 >= -tau R m``,

whence ``a <= (4 / 3) tau R <= tol |lambda|``: no such root's damping ratio is below
``-tol``, which is the verdict's definition of stable.  The second test is the classic
balance of bearing damping against cross-coupling (a mode faster than about
``k_cross / c`` cannot be destabilised by it), made rigorous for every mode at once; on a
2-DOF rotor with cross-coupling q and damping c it is sharp (see the tests).

Both tests (and M > 0, which the argument needs) are Cholesky factorisations, banded, of the
matrices scaled to unit diagonal, less the rounding of forming them and a margin over
Cholesky's own backward error: a success is a proof about the roots beyond R.

What it rests on is that every root nearer zero than R was found: the caller's R is the
farthest of the roots shift-invert Arnoldi returned, and Arnoldi (like every lowest-modes
solver) finds all the roots nearest zero unless its start vector is orthogonal to one of
them to within its tolerance, which a contrived model can arrange (a review built one by
rotating a model against the fixed start vector) but no assembled rotor does.  A failure
proves nothing either way: the caller then decomposes in full or reports the verdict as
unknown.
"""

from __future__ import annotations

import numpy as np
import scipy.linalg as sla
from scipy.sparse.csgraph import connected_components

from .refine import bandwidth

__all__ = ["faster_roots_cannot_grow"]

_EPS = np.finfo(float).eps


def faster_roots_cannot_grow(M: np.ndarray, D: np.ndarray, K: np.ndarray, R: float,
                             tol: float, band: int | None = None) -> bool:
    """True when every root of ``det(lambda^2 M + lambda D + K) = 0`` with
    ``|lambda| >= R`` is proven to have ``Re(lambda) <= tol |lambda|`` (see the module);
    False when the proof does not go through (which proves nothing).

    ``band``: a common bandwidth of M, D and K (every nonzero within it, which is trusted;
    computed when not given): the tests then work on the band alone.  ``M`` must be exactly
    symmetric and positive definite (the reduced mass matrix is); otherwise False.  ``tol``
    must be >= 0 (ValueError otherwise).

    Examples
    --------
    One journal with damping c and cross-coupling q: its forward root grows once q / c
    exceeds its frequency (100 rad/s here), and the roots beyond R are proven not to grow
    exactly when R > q / c.

    >>> import numpy as np
    >>> M, D = np.eye(2), 10.0 * np.eye(2)
    >>> K = np.array([[1e4, 5e3], [-5e3, 1e4]])                    # q / c = 500
    >>> [faster_roots_cannot_grow(M, D, K, R, 1e-9) for R in (501.0, 499.0)]
    [True, False]
    """
    if not (np.isfinite(tol) and tol >= 0):
        raise ValueError(f"tol must be a finite number >= 0, not {tol!r}")
    n = M.shape[0]
    if n == 0:
        return True
    if not (np.isfinite(R) and R > 0):
        return False
    band = min(bandwidth(M, D, K) if band is None else band, n - 1)
    Wi, Wj, Wv = circulatory_bound(K, band)
    if Wi.size:
        band = max(band, int((Wi - Wj).max()))
    if not all(np.array_equal(np.diagonal(M, -k), np.diagonal(M, k))
               for k in range(1, band + 1)):
        return False
    mass, mass_abs = _symmetric_band(M, band)
    k_s, k_s_abs = _symmetric_band(K, band)
    d_s, d_s_abs = _symmetric_band(D, band)
    tau = 0.75 * tol
    stiffness = k_s + (0.25 * R * R) * mass
    stiffness_abs = k_s_abs + (0.25 * R * R) * mass_abs
    damping = d_s + (tau * R) * mass
    damping_abs = d_s_abs + (tau * R) * mass_abs
    np.subtract.at(damping, (Wi - Wj, Wj), Wv / R)
    np.add.at(damping_abs, (Wi - Wj, Wj), np.abs(Wv) / R)
    # the rounding of forming the two matrices (a few eps of each entry's terms), taken off
    # the diagonal row by row: what is left positive definite bounds the exact matrix too
    stiffness[0] -= 4 * _EPS * _row_sums(stiffness_abs)
    damping[0] -= 4 * _EPS * _row_sums(damping_abs)
    return (_positive_definite(mass) and _positive_definite(stiffness)
            and _positive_definite(damping))


def _row_sums(ab: np.ndarray) -> np.ndarray:
    """Row sums of the symmetric matrix with lower band ``ab`` (ab[k, j] = A[j + k, j])."""
    n = ab.shape[1]
    out = ab[0].copy()
    for k in range(1, ab.shape[0]):
        out[k:] += ab[k, : n - k]
        out[: n - k] += ab[k, : n - k]
    return out


def _symmetric_band(X: np.ndarray, band: int) -> tuple[np.ndarray, np.ndarray]:
    """The symmetric part (X + X^T) / 2 in lower band storage (ab[k, j] = A[j + k, j],
    k = 0..band), and the same of (|X| + |X^T|) / 2: the sizes of its entries' terms, for
    their rounding."""
    n = X.shape[0]
    ab, ab_abs = np.zeros((band + 1, n)), np.zeros((band + 1, n))
    for k in range(band + 1):
        low, up = np.diagonal(X, -k), np.diagonal(X, k)
        ab[k, : n - k] = 0.5 * (low + up)
        ab_abs[k, : n - k] = 0.5 * (np.abs(low) + np.abs(up))
    return ab, ab_abs


def circulatory_bound(K: np.ndarray, band: int) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """W >= 0 (real symmetric) with ``|Im(x^H K x)| <= x^H W x`` for every complex x, as its
    lower triangle (rows, columns, values): the matrix absolute value of the Hermitian
    ``i (K - K^T) / 2``, block by block (each block a connected set of the DOFs where K is
    not symmetric, as one bearing's), with its round-off added on the diagonal.  Empty where
    K is symmetric; ``band`` bounds K's nonzeros."""
    rows_list = []
    for k in range(1, band + 1):
        j = np.flatnonzero(np.diagonal(K, -k) != np.diagonal(K, k))
        rows_list += [j, j + k]
    rows = np.unique(np.concatenate(rows_list)) if rows_list else np.zeros(0, dtype=int)
    empty = np.zeros(0, dtype=int)
    if rows.size == 0:
        return empty, empty, np.zeros(0)
    sub = K[np.ix_(rows, rows)]
    skew = 0.5 * (sub - sub.T)
    n_blocks, label = connected_components(skew != 0, directed=False)
    out_i, out_j, out_v = [], [], []
    for b in range(n_blocks):
        pick = np.flatnonzero(label == b)
        w, V = np.linalg.eigh(1j * skew[np.ix_(pick, pick)])
        A = (V * np.abs(w)) @ V.conj().T  # real in exact arithmetic
        # the imaginary round-off (antisymmetric) and eigh's own error, as a diagonal shift
        slack = np.abs(A.imag).sum(axis=1).max() + 8 * pick.size * _EPS * np.abs(w).max()
        Wb = 0.5 * (A.real + A.real.T) + slack * np.eye(pick.size)
        ii, jj = np.tril_indices(pick.size)
        gi, gj = rows[pick][ii], rows[pick][jj]
        swap = gi < gj  # the lower triangle in the global numbering
        gi, gj = np.where(swap, gj, gi), np.where(swap, gi, gj)
        out_i.append(gi)
        out_j.append(gj)
        out_v.append(Wb[ii, jj])
    return np.concatenate(out_i), np.concatenate(out_j), np.concatenate(out_v)


def _positive_definite(ab: np.ndarray) -> bool:
    """The symmetric matrix with lower band ``ab`` (ab[k, j] = A[j + k, j]) proven positive
    definite: the Cholesky factorisation (LAPACK pbtrf) of A scaled to unit diagonal, less a
    margin of 2 n (n + 1) eps that exceeds the factorisation's backward error
    (|E| <= gamma_(n+1) |L| |L^T|, whose entries are at most about 1 here), so a success
    means the scaled A itself is positive definite.  ``ab`` is overwritten."""
    n = ab.shape[1]
    if n == 0:
        return True
    d = ab[0]
    if not (np.all(np.isfinite(ab)) and np.all(d > 0)):
        return False
    s = 1.0 / np.sqrt(d)
    for k in range(1, ab.shape[0]):
        ab[k, : n - k] *= s[k:] * s[: n - k]
    ab[0] = 1.0 - 2.0 * n * (n + 1) * _EPS
    pbtrf = sla.get_lapack_funcs("pbtrf", dtype=float)
    _, info = pbtrf(ab, lower=1, overwrite_ab=True)
    return bool(info == 0)
