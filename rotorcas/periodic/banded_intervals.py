"""The condensed interval maps of a collocation by banded solves, in second-order form.

On one interval of a collocation (Butcher matrix a = V diag(lam) V^-1) the stages of the
linear part solve L0 X = 1 kron x + h (a kron Bf) f + h (a e kron g), L0 = I - h (a kron
A0).  In the eigenbasis of a this splits into d shifted problems (I - s_r A0) Y_r = rhs_r,
s_r = h lam_r, and each is, in the second-order variables x = (q, v), one solve with the
banded dynamic stiffness of the model,

    S(s) y2 = M w - s K p,   y1 = p + s y2,   S(s) = M + s D + s^2 K,

for the right-hand side (p, w): O(n) per solve for a finite element shaft line, where the
first-order form (:class:`~rotorcas.periodic.collocation.IntervalOperators`) inverts 2n x 2n
matrices through M^-1.  A conjugate pair of shifts gives conjugate solutions of a real
right-hand side, so one shift of each pair is factorised, all of them in one block-diagonal
banded LU.  The matrices Phi_x and CP, n2 x n2 and (d 2 nb2) x n2, are never needed as such:
:meth:`BandedIntervals.linear` applies them; they are formed (from 2n solves) only if a dense
route asks for them.
"""

from __future__ import annotations

import functools

import numpy as np
import scipy.sparse as sp

from ..dynamics.banded import BandedLU
from ..dynamics.system import DynamicSystem
from .scheme import CollocationScheme, ForcedIntervals, _butcher, _butcher_eig

__all__ = ["BandedIntervals"]


class BandedIntervals(ForcedIntervals):
    """The condensed interval maps of one system, period and scheme from banded solves.

    Parameters
    ----------
    system : DynamicSystem
        Its journals must be coordinates (``system.journal_columns`` not None).
    period : float
        s.
    scheme : CollocationScheme

    The film-force matrices ``Phi_F`` (n2, d nb2) and ``CQ`` (d 2 nb2, d nb2) and the
    unbalance forcing ``phi_g``, ``CRg`` are formed; the linear part is applied by
    :meth:`linear`, and ``Phi_x``, ``CP`` are formed on first access.
    """

    def __init__(self, system: DynamicSystem, period: float, scheme: CollocationScheme) -> None:
        cols = system.journal_columns
        if cols is None:
            raise ValueError("banded interval maps need journals that are coordinates")
        self._mesh(system, period, scheme)
        _, a, b = _butcher(int(scheme.degree), scheme.points)
        n, nb2, d, h = system.n, self.nb2, self.d, self.h
        lam, V, Vi = _butcher_eig(int(scheme.degree), scheme.points)
        shifts = h * lam
        # one shift of each conjugate pair (the one with Im >= 0) and its partner's index
        partner = [int(np.argmin(np.abs(shifts - np.conj(s)))) for s in shifts]
        kept = [r for r in range(d) if shifts[r].imag > 0 or
                (shifts[r].imag == 0 and partner[r] == r)]
        paired = np.array([2.0 if shifts[r].imag > 0 else 1.0 for r in kept])
        P, M, D, K = system.sparse
        self._lu = BandedLU(P.repeated(len(kept)), np.concatenate(
            [(K * shifts[r] ** 2 + D * shifts[r] + M).astype(complex) for r in kept]))
        su = shifts[kept]
        Vu = V[:, kept] * paired  # stages are Re(sum over kept shifts of Vu Y_r)
        beta = Vi.sum(axis=1)[kept]  # rhs of shift r for the start state: beta_r x
        # x_next = x + sum_i w_i (X_i - x), w = b^T a^-1 (e_d for Radau IIA)
        w = np.linalg.solve(a.T, b)
        keep = 1.0 - w.sum()
        wV = w @ Vu
        self._n, self._cols, self._u, self._su, self._beta = n, cols, len(kept), su, beta
        self._jq = np.real(Vu @ beta)
        self._j_stage = np.vstack([Vu * su[None, :], Vu])  # displacement, velocity rows
        self._rhs_v = beta[:, None, None]
        self._rhs_q = (beta * su)[:, None, None]
        self._c_qv = np.array([wV * su, wV])
        self._lin = np.concatenate([np.full(n, keep + float(np.real(wV @ beta))),
                                    np.full(n, keep)])
        self._KM = sp.block_diag([P.csc(K), P.csc(M)], format="csr")
        # the film forces: Bf f = (0, M^-1 E^T f), so the rhs of shift r for the force at
        # stage j is (0, E^T) times s_r (V^-1)_rj: one solve Z_r = S_r^-1 E^T per kept shift
        u = self._u
        Et = np.zeros((n, nb2), dtype=complex)
        Et[cols, np.arange(nb2)] = 1.0
        Z = self._lu.solve(np.tile(Et, (u, 1))).reshape(u, n, nb2)
        Cf = Vu[:, :, None] * (su[:, None] * Vi[kept])[None]  # (d, u, d): stage, shift, force
        ZJ = Z[:, cols]
        CQ = np.empty((d, 2, nb2, d, nb2))
        CQ[:, 0] = np.einsum("lrj,r,raf->lajf", Cf, su, ZJ).real
        CQ[:, 1] = np.einsum("lrj,raf->lajf", Cf, ZJ).real
        self.CQ = CQ.reshape(d * 2 * nb2, d * nb2)
        Wc = np.einsum("l,lrj->rj", w, Cf)
        Phi_F = np.empty((2, n, d, nb2))
        Phi_F[0] = np.einsum("rj,r,rnf->njf", Wc, su, Z).real
        Phi_F[1] = np.einsum("rj,rnf->njf", Wc, Z).real
        self.Phi_F = Phi_F.reshape(2 * n, d * nb2)
        self._forcing(system, V, Vi, shifts, kept, partner, w)

    def _forcing(self, system: DynamicSystem, V: np.ndarray, Vi: np.ndarray,
                 shifts: np.ndarray, kept: list[int], partner: list[int], w: np.ndarray
                 ) -> None:
        """phi_g and CRg: the stages of the forcing h (a e_ch kron g), g = (0, M^-1 u),
        e_ch = exp(i Omega c h), solve (I - s_r A0) Y_r = s_r (V^-1 e_ch)_r g for every
        shift, Y_r = (s_r z_r, z_r) with S_r z_r = u.  The amplitude is complex, so the
        pairs do not halve the work here: S_conj(r)^-1 u = conj(S_r^-1 conj(u))."""
        n, cols, d = self._n, self._cols, self.d
        unb = np.asarray(system.unbalance, dtype=complex)
        sol = self._lu.solve(np.tile(np.stack([unb, np.conj(unb)], axis=1),
                                     (self._u, 1))).reshape(self._u, n, 2)
        z = np.empty((d, n), dtype=complex)
        for i, r in enumerate(kept):
            z[r] = sol[i, :, 0]
            if partner[r] != r:
                z[partner[r]] = np.conj(sol[i, :, 1])
        e_ch = np.exp(1j * self.speed * self.c * self.h)
        amp = shifts * (Vi @ e_ch)  # (d,)
        y2 = V @ (amp[:, None] * z)  # stage velocities (d, n)
        y1 = V @ ((amp * shifts)[:, None] * z)  # stage displacements
        self.CRg = np.concatenate([y1[:, cols], y2[:, cols]], axis=1).ravel()
        self.phi_g = np.concatenate([w @ y1, w @ y2])

    def linear(self, x: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """``(CP x, Phi_x x)`` for boundary states ``x`` (m, n2), as rows: one banded solve
        for all kept shifts and all m states."""
        X = np.asarray(x, dtype=float).T
        n, cols, u, m = self._n, self._cols, self._u, X.shape[1]
        KqMv = self._KM @ X
        rhs = self._rhs_v * KqMv[None, n:] - self._rhs_q * KqMv[None, :n]
        y2 = self._lu.solve(rhs.reshape(u * n, m)).reshape(u, n * m)
        # stage journal rows: (d, 2, nb2, m) as (2 d, nb2 m), the displacement rows taking
        # the start state besides
        S = (self._j_stage @ y2.reshape(u, n, m)[:, cols].reshape(u, -1)).real
        S[: self.d] += np.outer(self._jq, X[cols])
        stages = S.reshape(2, self.d, self.nb2, m).transpose(1, 0, 2, 3).reshape(-1, m)
        end = (self._c_qv @ y2).real.reshape(2 * n, m)
        end += self._lin[:, None] * X
        return stages.T, end.T

    @functools.cached_property
    def _dense(self) -> tuple[np.ndarray, np.ndarray]:
        return self.linear(np.eye(self.n2))

    @property
    def CP(self) -> np.ndarray:  # type: ignore[override]
        """The stage journal rows of the linear part, (d 2 nb2, n2), formed on demand."""
        return self._dense[0].T

    @property
    def Phi_x(self) -> np.ndarray:  # type: ignore[override]
        """The linear part of the transition, (n2, n2), formed on demand."""
        return self._dense[1].T
