"""Trigonometric collocation condensed onto the journals (harmonic balance in time samples).

At N = 2H + 1 equispaced times of the period the unknowns are the journals' dynamic
displacements U (2 per bearing and time).  The linear rotor is exact at every harmonic m of
the base frequency w0: its dynamic stiffness Z(m w0) = K - (m w0)^2 M + i m w0 D condenses it
onto the journals through the receptance H_m = E Z(m w0)^-1 E^T, so

    U = L F(U, U') + U_unb,       L = block-circulant sum_m H_m exp(i m w0 (t_j - t_l)) / N,

with U' from spectral differentiation and U_unb the linear unbalance response.  Newton works
on these 2 nb N unknowns only; the whole orbit is recovered afterwards,
Q_m = Z(m w0)^-1 (F_unb,m + E^T F_m).  No transient is integrated.
"""

from __future__ import annotations

import numpy as np

from ..dynamics.system import DynamicSystem
from .bore import harmonic_amplitudes, harmonic_tail, journal_limit
from .first_order import evaluate, force_kernel
from .robust import Outcome, solve_robust

__all__ = ["FourierOperators", "dense_receptances", "harmonic_amplitudes", "harmonic_tail",
           "receptances", "solve_fourier"]


#: below this many reduced coordinates the receptances are taken by dense batched solves
DENSE_BELOW = 60


def receptances(system: DynamicSystem, w0: float, H: int, k: int, banded: bool | None = None,
                start: int = 0) -> tuple[np.ndarray, np.ndarray]:
    """``(R, X_unb)``: R[m] = Z(m w0)^-1 E^T for m = start..H (n x 2nb each) and the unbalance
    response X_unb = Z(k w0)^-1 F_unb (zeros if k < start), from one banded LU of Z(m w0)
    per harmonic (the reduced matrices of a finite element model are banded, so this is O(n)
    per harmonic).  ``banded=None`` uses :func:`dense_receptances` below
    :data:`DENSE_BELOW` coordinates.
    """
    n, nb2 = system.n, system.E.shape[0]
    if (n < DENSE_BELOW) if banded is None else not banded:
        # a small model: one batched dense solve costs less
        return dense_receptances(system, w0, H, k, start)
    R = np.empty((H + 1 - start, n, nb2), dtype=complex)
    X_unb = np.zeros(n, dtype=complex)
    for m in range(start, H + 1):
        rhs = np.zeros((n, nb2 + 1), dtype=complex)
        rhs[:, :nb2] = system.E.T
        if m == k:
            rhs[:, -1] = system.unbalance
        sol = system.factorized(1j * m * w0).solve(rhs)
        R[m - start] = sol[:, :nb2]
        if m == k:
            X_unb = sol[:, -1]
    return R, X_unb


def dense_receptances(system: DynamicSystem, w0: float, H: int, k: int, start: int = 0
                      ) -> tuple[np.ndarray, np.ndarray]:
    """The same as :func:`receptances` by dense batched solves (the reference, O(n^3))."""
    nb2 = system.E.shape[0]
    w = w0 * np.arange(start, H + 1)
    Z = (system.K[None] - (w**2)[:, None, None] * system.M[None]
         + 1j * w[:, None, None] * system.D[None])
    rhs = np.zeros((w.size, system.n, nb2 + 1), dtype=complex)
    rhs[:, :, :nb2] = system.E.T
    if start <= k:
        rhs[k - start, :, -1] = system.unbalance
    sol = np.linalg.solve(Z, rhs)
    X_unb = sol[k - start, :, -1] if start <= k else np.zeros(system.n, dtype=complex)
    return sol[:, :, :nb2], X_unb


class FourierOperators:
    """Receptances, the condensed operator L and spectral differentiation for one system.

    ``reuse``: the operators of the same system and period at fewer harmonics, whose
    receptances are taken over (the harmonics m w0 they share are the same).
    """

    def __init__(self, system: DynamicSystem, period_multiple: int, H: int,
                 reuse: FourierOperators | None = None) -> None:
        if H < period_multiple:
            raise ValueError("H must reach the forcing harmonic")
        self.system = system
        self.k, self.H, self.N = period_multiple, H, 2 * H + 1
        w0 = system.speed / period_multiple
        self.w0 = w0
        nb2 = system.E.shape[0]
        N = self.N
        self.t = (2 * np.pi / w0) * np.arange(N) / N
        self.R: np.ndarray
        self.X_unb: np.ndarray
        if (reuse is not None and reuse.system is system and reuse.k == period_multiple
                and reuse.H < H):
            R_new, _ = receptances(system, w0, H, period_multiple, start=reuse.H + 1)
            self.R, self.X_unb = np.concatenate([reuse.R, R_new]), reuse.X_unb
        else:
            self.R, self.X_unb = receptances(system, w0, H, period_multiple)
        Hm = system.E @ self.R
        # L and Dt are block circulant: block (j, l) depends on (j - l) mod N only, through
        # exp(i m w0 (t_j - t_l)) = exp(2 pi i m (j - l) / N)
        ms = np.arange(1, H + 1)
        ph = np.exp(2j * np.pi * np.outer(ms, np.arange(N)) / N)  # (H, N): m, lag q
        per_lag = np.real(Hm[0])[None] + 2 * np.real(np.tensordot(ph.T, Hm[1:], axes=1))
        lag = (np.arange(N)[:, None] - np.arange(N)[None, :]) % N
        self.L = per_lag[lag].transpose(0, 2, 1, 3).reshape(N * nb2, N * nb2) / N
        self.Dt = (-(2.0 / N) * ((ms * w0) @ np.imag(ph)))[lag]
        self.U_unb = np.real(np.outer(system.E @ self.X_unb, np.exp(1j * system.speed * self.t)))
        self.kernel = force_kernel(system, N)
        self.nb2 = nb2
        # (U, F, Ju, Jv) of the last residual: the forces and Jacobians at the solution
        self._last: tuple[np.ndarray, ...] | None = None

    def residual(self, U: np.ndarray, load: float = 1.0) -> tuple[np.ndarray, np.ndarray]:
        """R(U) (vec, sample-major) and dR/dU, with the unbalance scaled by ``load`` (the
        homotopy parameter of :mod:`rotorcas.periodic.robust`; 1 is the rotor's own)."""
        R, _, Ju, Jv = self._residual(U, load)
        nb2, N = self.nb2, self.N
        # dF/dU: block diagonal in the displacements, and through U' = U Dt^T the velocity
        # Jacobians spread along the rows of Dt: block (j, l) = Ju_j delta_jl + Jv_j Dt[j, l].
        # L dF from that structure: N small products and one with Dt, not the dense
        # (N nb2)^3 product (8x fewer operations with six bearings)
        L3 = self.L.reshape(N * nb2, N, nb2).transpose(1, 0, 2)  # (sample j, row, a)
        LdF = L3 @ Ju + (self.Dt.T @ (L3 @ Jv).reshape(N, -1)).reshape(N, N * nb2, nb2)
        J = np.eye(N * nb2) - LdF.transpose(1, 0, 2).reshape(N * nb2, N * nb2)
        return R, J

    def residual_only(self, U: np.ndarray, load: float = 1.0) -> np.ndarray:
        """R(U) without its Jacobian (whose assembly costs more than the residual)."""
        return self._residual(U, load)[0]

    def _residual(self, U: np.ndarray, load: float) -> tuple[np.ndarray, ...]:
        V = U @ self.Dt.T
        F, Ju, Jv = evaluate(self.kernel, U, V, self.system.p)
        self._last = (U.copy(), F, Ju, Jv)
        return U.T.ravel() - self.L @ F.T.ravel() - load * self.U_unb.T.ravel(), F, Ju, Jv

    def _evaluated(self, U: np.ndarray) -> tuple[np.ndarray, ...]:
        """(F, Ju, Jv) at the samples U: the last residual's if it was evaluated there."""
        if self._last is not None and np.array_equal(self._last[0], U):
            return self._last[1:]
        return evaluate(self.kernel, U, U @ self.Dt.T, self.system.p)

    def forces(self, U: np.ndarray) -> np.ndarray:
        """Journal forces at the samples, (2 nb, N)."""
        return self._evaluated(U)[0]

    def jacobian_samples(self, U: np.ndarray) -> np.ndarray:
        """Film Jacobians [dF/dU, dF/dU'] at the samples, (N, 2 nb, 4 nb)."""
        _, Ju, Jv = self._evaluated(U)
        return np.concatenate([Ju, Jv], axis=2)

    def coefficients(self, U: np.ndarray) -> np.ndarray:
        """Q_m (m = 0..H) of the full reduced coordinates from the converged journals."""
        N = self.N
        Fm = np.fft.fft(self.forces(U), axis=1)[:, : self.H + 1] / N  # two-sided F_m
        Q = np.array([self.R[m] @ Fm[:, m] for m in range(self.H + 1)])
        Q[self.k] += 0.5 * self.X_unb
        return Q


def solve_fourier(
    system: DynamicSystem,
    period_multiple: int,
    H: int,
    U0: np.ndarray | None = None,
    tol: float = 1e-10,
    max_iter: int = 50,
    grow_above: float | None = None,
    reuse: FourierOperators | None = None,
    report: Outcome | None = None,
) -> tuple[np.ndarray | None, np.ndarray, int, float, FourierOperators]:
    """Newton on the journal samples.  Returns ``(Q, U, iterations, residual, operators)``.

    The Newton is globalised (:func:`~rotorcas.periodic.robust.damped_newton`: no step into
    NaN or out of the bore), starts from ``U0`` or the linear response scaled into the bore,
    and when it fails the orbit is followed from the static equilibrium by homotopy in the
    unbalance (:func:`~rotorcas.periodic.robust.unbalance_homotopy`); ``report`` (an
    :class:`~rotorcas.periodic.robust.Outcome`) receives the path taken.  Raises
    ConvergenceError, saying why, when neither reaches the orbit.

    With ``grow_above``, Newton stops early, returning ``Q = None`` and the next iterate,
    once the harmonic tail of the orbit it converges to (see :func:`harmonic_tail`) is
    certain to exceed ``grow_above``: the caller then needs more harmonics, and the
    converged solution at H would only serve as its guess.  "Certain" bounds the converged
    amplitudes by the current ones plus twice the Newton step (its error, once Newton
    converges quadratically).  ``reuse``: see :class:`FourierOperators`.
    """
    ops = FourierOperators(system, period_multiple, H, reuse)
    out = report if report is not None else Outcome()
    if ops.nb2 == 0:
        U = ops.U_unb.copy() if U0 is None else np.asarray(U0, dtype=float).copy()
        out.iterations, out.residual = 0, 0.0
        return ops.coefficients(U), U, 0, 0.0, ops
    Q, U = solve_robust(ops, U0, tol, max_iter, journal_limit(system), grow_above, out)
    coef = None if Q is None else ops.coefficients(U)
    return coef, U, out.iterations, out.residual, ops
