"""Leading Floquet multipliers without the dense monodromy of the full model.

The monodromy of the Radau IIA collocation of the variational equation (see
:mod:`rotorcas.periodic.collocation`) is ``G_{N-1} ... G_0`` with, on every interval,

    G_k dx = x_next(L0^-1 (1 kron dx)) + Phi_F W_k C L0^-1 (1 kron dx),

where L0 = I - h (a kron A0) is the collocation matrix of the *linear* rotor (the same on
every interval), C picks the journal states and W_k = J_k (I - CQ J_k)^-1 is the small
journal block of interval k (J_k: the film Jacobians at its collocation points).  L0^-1 is
block-diagonalised by the eigenvectors of the Butcher matrix a, and each block
(I - c A0)^-1 is, in the second-order variables, one sparse solve with the banded dynamic
stiffness S(c) = M + c D + c^2 K.  So a monodromy-vector product costs N d sparse banded
solves (O(n) each), and ARPACK (scipy.sparse.linalg.eigs) finds the multipliers of largest
modulus, which are the ones that decide stability: the rotor's stiff, damped modes give
multipliers near 0.  The dense monodromy is never formed; the multipliers are those of the
same discretisation, so they agree with its dense eigenvalues to the Arnoldi tolerance.
"""

from __future__ import annotations

import numpy as np
import scipy.sparse.linalg as spla

from ..dynamics.system import DynamicSystem
from ..errors import ConvergenceError
from .banded_intervals import BandedIntervals
from .scheme import CollocationScheme, condensed_jacobians, force_systems

__all__ = ["SparseMonodromy", "leading_multipliers"]

#: multipliers returned by the sparse route (all of them if the state is smaller)
LEADING = 12


class SparseMonodromy:
    """The monodromy of one orbit as a matrix-free operator on the state (q, v).

    Parameters
    ----------
    system : DynamicSystem
        The equation of motion (its journals must be a selection of coordinates).
    period : float
        s.
    scheme : CollocationScheme
        The collocation of the variational equation.
    Jf : ndarray (N, d, nb2, 2 nb2)
        The film Jacobians [dF/du, dF/dv] at the collocation points, interval by interval
        (:func:`~rotorcas.periodic.first_order.journal_jacobians`).
    """

    def __init__(self, system: DynamicSystem, period: float, scheme: CollocationScheme,
                 Jf: np.ndarray) -> None:
        if system.journal_columns is None:
            raise ValueError("the sparse monodromy needs journals that are coordinates")
        self.maps = BandedIntervals(system, period, scheme)
        self.n, self.N = system.n, scheme.intervals
        self.CQ, self.Phi_F = self.maps.CQ, self.maps.Phi_F
        # W_k = blk (I - CQ blk)^-1, so that dF = W_k (C X^P dx): formed on the first product
        # of more than a few vectors (Arnoldi makes dozens); a product or two (the guard of
        # the reduced route) solves with I - blk CQ instead
        self._Jf = Jf
        self._A = force_systems(self.CQ, Jf)
        self._W: np.ndarray | None = None
        self.matvecs = 0

    def _forces(self, k: int, stages: np.ndarray) -> np.ndarray:
        """The journal forces of interval ``k`` for its stage journal states (rows)."""
        if self._W is None and self.matvecs < 2:
            d, nb2, m = self.maps.d, self.maps.nb2, stages.shape[1]
            rhs = (self._Jf[k] @ stages.reshape(d, 2 * nb2, m)).reshape(d * nb2, m)
            return np.linalg.solve(self._A[k], rhs)
        if self._W is None:
            self._W = condensed_jacobians(self.CQ, self._Jf, systems=self._A)
        return self._W[k] @ stages

    def apply(self, x: np.ndarray) -> np.ndarray:
        """Monodromy times ``x`` (2n,) or (2n, m): per interval, one banded solve for all
        kept shifts (:meth:`BandedIntervals.linear`) and the small journal systems."""
        x = np.asarray(x, dtype=float)
        vec = x.ndim == 1
        x = x.reshape(2 * self.n, -1)
        for k in range(self.N):
            stages, end = self.maps.linear(x.T)
            # the real product last: numpy's complex matrix products (its OpenBLAS zgemm)
            # leave the CPU in a state that makes the next LAPACK call of scipy's OpenBLAS,
            # the banded solve, some 8 times slower; a real product clears it
            x = end.T + self.Phi_F @ self._forces(k, stages.T)
        self.matvecs += 1
        return x.ravel() if vec else x


def leading_multipliers(system: DynamicSystem, period: float, scheme: CollocationScheme,
                        Jf: np.ndarray, count: int = LEADING, tol: float = 1e-10,
                        warm: dict[str, np.ndarray] | None = None) -> np.ndarray:
    """The ``count`` Floquet multipliers of largest modulus, by decreasing modulus, from
    ARPACK on the matrix-free :class:`SparseMonodromy`.

    ``warm``: a dict carried along a branch; its "v0" (the sum of the last orbit's leading
    Floquet vectors) starts the Arnoldi iteration, which then needs about one factorisation
    instead of two or three, and is replaced by this orbit's.

    ``tol`` is ARPACK's relative accuracy of the Ritz values; with a 40-vector basis the
    benchmark machine's 12 leading multipliers need about 41 monodromy products at 1e-10
    (59 at 1e-12 with 30 vectors) and agree with the dense monodromy's to about 1e-12."""
    op = SparseMonodromy(system, period, scheme, Jf)
    n2 = 2 * op.n
    k = min(count, n2 - 2)
    A = spla.LinearOperator((n2, n2), matvec=op.apply, dtype=float)
    v0 = None if warm is None else warm.get("v0")
    if v0 is None or v0.shape != (n2,):
        v0 = np.random.default_rng(0).standard_normal(n2)  # fixed: the same answer each call
    try:
        out = spla.eigs(A, k=k, which="LM", tol=tol, ncv=min(n2 - 1, max(2 * k + 1, 40)),
                        v0=v0, return_eigenvectors=warm is not None)
    except spla.ArpackNoConvergence as err:
        raise ConvergenceError("ARPACK did not converge on the Floquet multipliers; use the "
                               "dense monodromy (floquet_multipliers(..., dense=True))",
                               solver="arpack", status="no convergence") from err
    if warm is not None:
        mu, vecs = out
        warm["v0"] = np.real(vecs @ np.ones(vecs.shape[1]))
    else:
        mu = out
    return mu[np.argsort(-np.abs(mu))]
