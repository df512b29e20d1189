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
import scipy.sparse as sp
import scipy.sparse.linalg as spla

from ..dynamics.banded import BandedLU
from ..dynamics.system import DynamicSystem
from ..errors import ConvergenceError
from .collocation import (
    CollocationScheme,
    _butcher,
    _butcher_eig,
    condensed_jacobians,
    force_systems,
)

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
        c, a, b = _butcher(int(scheme.degree), scheme.points)
        N, d = scheme.intervals, c.size
        n, nb2 = system.n, system.E.shape[0]
        cols = system.journal_columns
        if cols is None:
            raise ValueError("the sparse monodromy needs journals that are coordinates")
        h = period / N
        lam, V, self.Vi = _butcher_eig(int(scheme.degree), scheme.points)
        self.V = V
        self.shifts = h * lam
        P, M, D, K = system.sparse
        # (I - c A0)^-1 through S(c) = M + c D + c^2 K; conjugate shifts give conjugate
        # solutions of conjugate right-hand sides, so only one of each pair is factorised
        self._lu: list[tuple[int, bool]] = []
        for i, s in enumerate(self.shifts):
            j = next((src for src, conj in self._lu if not conj
                      and abs(np.conj(self.shifts[src]) - s) <= 1e-12 * abs(s)), None)
            if j is not None and abs(s.imag) > 0 and j not in {src for src, c in self._lu if c}:
                self._lu.append((j, True))
                continue
            self._lu.append((i, False))
        # the factorised shifts as one block-diagonal banded matrix: one solve per interval
        # for all of them (the per-call overhead of a solve is most of its cost here)
        self._unique = [i for i, (_, conj) in enumerate(self._lu) if not conj]
        self._stacked = BandedLU(P.repeated(len(self._unique)), np.concatenate(
            [(K * self.shifts[i] ** 2 + D * self.shifts[i] + M).astype(complex)
             for i in self._unique]))
        # x_{k+1} = x_k + sum_i w_i (X_i - x_k) with w = b^T a^-1 (w = e_d for Radau IIA)
        self.w = np.linalg.solve(a.T, b)
        self.n, self.nb2, self.d, self.N, self.h, self.a = n, nb2, d, N, h, a
        # the stage states are sum_i V[:, i] Yt_i; a conjugate pair contributes twice the
        # real part of one of its members, so only the factorised shifts (_unique) are kept
        paired = {src for src, conj in self._lu if conj}
        self._Vu = V[:, self._unique] * np.array([2.0 if i in paired else 1.0
                                                  for i in self._unique])
        wV = self.w @ self._Vu
        keep = 1.0 - self.w.sum()
        # stage u_i = sum_r Vu[i, r] (beta_r x1 + s_r y2_r), v_i = sum_r Vu[i, r] y2_r with
        # (M + s_r D + s_r^2 K) y2_r = beta_r (M x2 - s_r K x1): M and K act once per
        # interval for every shift
        bu = self.Vi.sum(axis=1)[self._unique]
        su = self.shifts[self._unique]
        self._bu, self._bsu = bu, bu * su
        self._jq = np.real(self._Vu @ bu)
        self._jsq = self._Vu * su[None, :]
        self._jv = self._Vu
        # the end state's linear part in three operations per interval: the start state
        # scaled row-wise (a_q on q, keep on v) plus Re([c_q; c_v] y2)
        a_q = keep + float(np.real(wV @ bu))
        self._c_qv = np.array([wV * su, wV])
        self._lin = np.concatenate([np.full(n, a_q), np.full(n, keep)])[:, None]
        # K acting on q and M on v as one product
        self._KM = sp.block_diag([P.csc(K), P.csc(M)], format="csr")
        self.cols = cols
        # the journal-force columns Q = L0^-1 (h a kron Bf), Bf f = (0, M^-1 E^T f): the mixed
        # right-hand side of shift i for the force f at stage j is h (V^-1 a)_ij E^T e_f, so
        # one solve Z_r = S(c_r)^-1 E^T per factorised shift gives them all
        Et = np.zeros((n, nb2))
        Et[cols, np.arange(nb2)] = 1.0
        u = len(self._unique)
        Z = self._stacked.solve(np.tile(Et.astype(complex), (u, 1))).reshape(u, n, nb2)
        Cf = self._Vu[:, :, None] * (h * (self.Vi @ a))[self._unique][None]  # (d, u, d)
        ZJ = Z[:, cols]  # (u, nb2, nb2)
        CQ = np.empty((d, 2, nb2, d, nb2))
        CQ[:, 0] = np.einsum("lrj,r,raf->lajf", Cf, su, ZJ).real
        CQ[:, 1] = np.einsum("lrj,raf->lajf", Cf, ZJ).real
        self.CQ = CQ.reshape(d * 2 * nb2, d * nb2)
        Wc = np.einsum("l,lrj->rj", self.w, Cf)
        Phi_F = np.empty((2, n, d, nb2))
        Phi_F[0] = np.einsum("rj,r,rnf->njf", Wc, su, Z).real
        Phi_F[1] = np.einsum("rj,rnf->njf", Wc, Z).real
        self.Phi_F = Phi_F.reshape(2 * n, d * nb2)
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
            d, nb2, m = self.d, self.nb2, stages.shape[1]
            rhs = (self._Jf[k] @ stages.reshape(d, 2 * nb2, m)).reshape(d * nb2, m)
            return np.linalg.solve(self._A[k], rhs)
        if self._W is None:
            self._W = condensed_jacobians(self.CQ, self._Jf, systems=self._A)
        return self._W[k] @ stages

    def apply(self, x: np.ndarray) -> np.ndarray:
        """Monodromy times ``x`` (2n,) or (2n, m).

        Every stage's right-hand side on an interval is the interval's start x, so the mixed
        ones are beta_i x: M and K act once, there is one banded solve per conjugate pair of
        shifts, and only the journal rows of the stages and the end state are formed."""
        x = np.asarray(x, dtype=float)
        vec = x.ndim == 1
        x = x.reshape(2 * self.n, -1)
        n, cols, nb2 = self.n, self.cols, self.nb2
        uniq = self._unique
        jq, jsq, jv = self._jq, self._jsq, self._jv
        m = x.shape[1]
        u = len(uniq)
        bu, bsu = self._bu, self._bsu
        stacked = self._stacked
        KM, c_qv, lin = self._KM, self._c_qv, self._lin
        for k in range(self.N):
            KxMx = KM @ x
            rhs = bu[:, None, None] * KxMx[None, n:] - bsu[:, None, None] * KxMx[None, :n]
            y2 = stacked.solve(rhs.reshape(u * n, m)).reshape(u, n, m)
            Yj = y2[:, cols].reshape(u, -1)  # (u, nb2 m)
            stages = np.empty((self.d, 2, nb2 * m))
            stages[:, 0] = np.outer(jq, x[cols].ravel()) + (jsq @ Yj).real
            stages[:, 1] = (jv @ Yj).real
            linear = (c_qv @ y2.reshape(u, -1)).real.reshape(2 * n, m)
            # the real products last: numpy's complex matrix products (its OpenBLAS zgemm)
            # leave the CPU in a state that makes the next LAPACK call of scipy's OpenBLAS,
            # the banded solve, some 8 times slower; a real product clears it
            xn = self.Phi_F @ self._forces(k, stages.reshape(-1, m))
            xn += lin * x
            xn += linear
            x = xn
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
