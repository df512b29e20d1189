"""LU factorisations of the banded matrices of a finite element model in reduced coordinates.

Nodes are numbered along the shaft and the coupling ties map a slave DOF onto its neighbour
node, so the reduced M, D, K are banded with a half-bandwidth of about 8 whatever the mesh:
LAPACK's banded LU (gbtrf / gbtrs) then factorises in O(n) and solves in O(n) with far less
overhead per solve than a general sparse LU.  A matrix whose band is not narrow falls back to
SuperLU (scipy.sparse.linalg.splu), a small one (n below 3 bandwidths) to a dense LU.
"""

from __future__ import annotations

import numpy as np
import scipy.linalg as sla
import scipy.sparse as sp
import scipy.sparse.linalg as spla
from scipy.linalg import get_lapack_funcs

from ..errors import ModelError

__all__ = ["BandedLU", "Pattern"]


class Pattern:
    """A CSC sparsity pattern (row indices, column pointers) with its bandwidths."""

    def __init__(self, rows: np.ndarray, indptr: np.ndarray, n: int) -> None:
        self.rows, self.indptr, self.n = rows, indptr, n
        self.cols = np.repeat(np.arange(n), np.diff(indptr))
        self.kl = int(np.max(rows - self.cols, initial=0))
        self.ku = int(np.max(self.cols - rows, initial=0))

    @classmethod
    def of(cls, *dense: np.ndarray) -> Pattern:
        """The union pattern of dense square matrices of the same size."""
        mask = np.zeros(dense[0].shape, dtype=bool)
        for A in dense:
            mask |= A != 0
        cols, rows = np.nonzero(mask.T)  # column-major: CSC order
        n = int(dense[0].shape[0])
        return cls(rows, np.concatenate([[0], np.cumsum(np.bincount(cols, minlength=n))]), n)

    def repeated(self, copies: int) -> Pattern:
        """The pattern of a block-diagonal matrix of ``copies`` blocks of this pattern (banded
        with the same bandwidths: one banded solve then serves several matrices)."""
        nnz = self.rows.size
        rows = np.concatenate([self.rows + k * self.n for k in range(copies)])
        indptr = np.concatenate([[0]] + [self.indptr[1:] + k * nnz for k in range(copies)])
        return Pattern(rows, indptr, copies * self.n)

    def values(self, A: np.ndarray) -> np.ndarray:
        """The entries of dense ``A`` on the pattern."""
        return A[self.rows, self.cols]

    def csc(self, data: np.ndarray) -> sp.csc_matrix:
        return sp.csc_matrix((data, self.rows, self.indptr), shape=(self.n, self.n))


class BandedLU:
    """``A^-1 b`` for the matrix with values ``data`` on ``pattern`` (real or complex)."""

    def __init__(self, pattern: Pattern, data: np.ndarray) -> None:
        n, kl, ku = pattern.n, pattern.kl, pattern.ku
        self.n = n
        self._splu = None
        self._dense = None
        if n <= 3 * (kl + ku):  # a small model: a dense LU costs less than the bookkeeping
            A = np.zeros((n, n), dtype=data.dtype)
            A[pattern.rows, pattern.cols] = data
            self._dense = sla.lu_factor(A, check_finite=False)
            if n and np.min(np.abs(np.diag(self._dense[0]))) == 0.0:
                raise ModelError("the matrix is singular (an undamped resonance or a "
                                 "rigid-body mode)")
            return
        if 8 * (kl + ku) > n:  # not a narrow band: a general sparse LU
            try:
                self._splu = spla.splu(pattern.csc(data))
            except RuntimeError:
                raise ModelError("the matrix is singular (an undamped resonance or a "
                                 "rigid-body mode)") from None
            return
        ab = np.zeros((2 * kl + ku + 1, n), dtype=data.dtype)
        ab[kl + ku + pattern.rows - pattern.cols, pattern.cols] = data
        gbtrf, self._gbtrs = get_lapack_funcs(("gbtrf", "gbtrs"), (ab,))
        self._lu, self._piv, info = gbtrf(ab, kl, ku)
        if info > 0:
            raise ModelError("the matrix is singular (an undamped resonance or a rigid-body "
                             "mode)")
        self.kl, self.ku = kl, ku

    def solve(self, b: np.ndarray) -> np.ndarray:
        """Solve for one right-hand side (n,) or several (n, m)."""
        if self._dense is not None:
            return sla.lu_solve(self._dense, b, check_finite=False)
        if self._splu is not None:
            return self._splu.solve(b)
        b = np.asarray(b, dtype=np.result_type(b, self._lu))
        x, info = self._gbtrs(self._lu, self.kl, self.ku, b, self._piv)
        if info != 0:
            raise ValueError(f"gbtrs: illegal argument {-info}")
        return x
