"""The dense monodromy of a Radau IIA collocation, assembled in second-order form.

The variational equation of an orbit of eq. 28, ``M q'' + D q' + K q = E^T (J_u E q + J_v E
q')``, is collocated on N equal intervals by Radau IIA of degree d (as in
:mod:`rotorcas.periodic.collocation`).  On one interval from the state x = (q, v) the stages
solve ``L0 X = 1 kron x + h (a kron Bf) f`` with L0 = I - h (a kron A0); with a = V diag(lam)
V^-1 this splits into d shifted problems ``(I - s_r A0) Y_r = beta_r x + Bf g_r``, s_r = h
lam_r, beta = V^-1 1, g_r = s_r sum_j (V^-1)_rj f_j, and each is one solve with the dynamic
stiffness of the *second-order* model,

    S(s) Y2 = M w - s K p,   Y1 = p + s Y2,   S(s) = M + s D + s^2 K,

for the right-hand side (p, w).  A conjugate pair of shifts gives conjugate solutions of a real
right-hand side, so the stages are ``X_i = Re sum_r m_r V_ir Y_r`` over one shift of each pair
(m_r = 2) and the real ones (m_r = 1).  Radau IIA is stiffly accurate: the interval's end is
its last stage.  So, with the journal rows C of the stages,

    x_next = Phi_x x + Phi_F f,   C X = CP x + CQ f,   f = blkdiag(J_i) C X,

and the transition of interval k is ``G_k = Phi_x + Phi_F W_k CP``, W_k = blk_k (I - CQ
blk_k)^-1, the same matrices as :class:`~rotorcas.periodic.collocation.IntervalOperators`
builds from the first-order form, but from d/2 factorisations of n x n matrices instead of
inverses of 2n x 2n ones and without M^-1 (which the stiff, light parts of a shaft line make
ill-conditioned).
"""

from __future__ import annotations

import numpy as np

from ..dynamics.system import DynamicSystem
from .scheme import CollocationScheme, IntervalMaps, _butcher, _butcher_eig

__all__ = ["RadauMonodromy"]


class RadauMonodromy(IntervalMaps):
    """The interval matrices of one system, period and Radau IIA scheme.

    Parameters
    ----------
    system : DynamicSystem
    period : float
        s.
    scheme : CollocationScheme
        ``points`` must be "radau".
    """

    def __init__(self, system: DynamicSystem, period: float, scheme: CollocationScheme) -> None:
        if scheme.points != "radau":
            raise ValueError("RadauMonodromy needs Radau IIA points")
        c = _butcher(int(scheme.degree), scheme.points)[0]
        N, d = scheme.intervals, c.size
        h = period / N
        n, nb2 = system.n, system.E.shape[0]
        M, D, K, E = system.M, system.D, system.K, system.E
        lam, V, Vi = _butcher_eig(int(scheme.degree), scheme.points)
        # one shift of each conjugate pair (the one with Im > 0) and the real shifts
        keep = [r for r in range(d) if lam[r].imag >= 0]  # real eigenvalues: imag exactly 0
        weight = np.array([2.0 if lam[r].imag > 0 else 1.0 for r in keep])
        s = h * lam[keep]
        beta = (Vi @ np.ones(d))[keep]
        Vk = V[:, keep] * weight[None, :]  # (d, u)
        u = len(keep)
        # the linear part, y2_r = beta_r S_r^-1 [-s_r K | M] x, and the force part,
        # y2_r = S_r^-1 E^T g_r, from one factorisation per kept shift
        S = M[None] + s[:, None, None] * D[None] + (s * s)[:, None, None] * K[None]
        rhs = np.empty((u, n, 2 * n + nb2), dtype=complex)
        rhs[:, :, :n] = -s[:, None, None] * K[None]
        rhs[:, :, n : 2 * n] = M[None]
        rhs[:, :, 2 * n :] = E.T[None]
        sol = np.linalg.solve(S, rhs)  # one batched LU for the kept shifts
        Y2x = beta[:, None, None] * sol[:, :, : 2 * n]
        Z = sol[:, :, 2 * n :]
        # Y1 = p + s Y2 for the right-hand side (beta x1, beta x2) and (0, E^T g)
        sel_q = np.hstack([np.eye(n), np.zeros((n, n))])  # x -> x1 = q
        EY2x = E @ Y2x  # (u, nb2, 2n)
        CP = np.empty((d, 2, nb2, 2 * n))
        CP[:, 0] = np.real((Vk @ beta)[:, None, None] * (E @ sel_q)[None]
                           + np.einsum("ir,r,rab->iab", Vk, s, EY2x))
        CP[:, 1] = np.real(np.einsum("ir,rab->iab", Vk, EY2x))
        # forces: g_r = s_r sum_j Vi_rj f_j, so stage i gets sum_r m_r V_ir s_r Vi_rj (s_r E Z_r)
        # (displacement) and (E Z_r) (velocity) for the force at stage j
        coef = Vk[:, :, None] * (s[:, None] * Vi[keep])[None]  # (d, u, d): i, r, j
        EZ = E @ Z  # (u, nb2, nb2)
        CQ = np.empty((d, 2, nb2, d, nb2))
        CQ[:, 0] = np.real(np.einsum("irj,r,rab->iajb", coef, s, EZ))
        CQ[:, 1] = np.real(np.einsum("irj,rab->iajb", coef, EZ))
        last = Vk[-1]  # the end of the interval is the last stage
        Phi_x = np.empty((2 * n, 2 * n))
        Phi_x[:n] = np.real(np.sum(last * beta) * sel_q + np.einsum("r,rab->ab", last * s, Y2x))
        Phi_x[n:] = np.real(np.einsum("r,rab->ab", last, Y2x))
        Phi_F = np.empty((2, n, d, nb2))
        Phi_F[0] = np.real(np.einsum("rj,r,rab->ajb", coef[-1], s, Z))
        Phi_F[1] = np.real(np.einsum("rj,rab->ajb", coef[-1], Z))
        self.Phi_x = Phi_x
        self.Phi_F = Phi_F.reshape(2 * n, d * nb2)
        self.CP = CP.reshape(d * 2 * nb2, 2 * n)
        self.CQ = CQ.reshape(d * 2 * nb2, d * nb2)
        self.N, self.d, self.nb2, self.n2 = N, d, nb2, 2 * n
        self.tau = (h * np.arange(N)[:, None] + c[None, :] * h).ravel()
