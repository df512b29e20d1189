"""The Fourier problem of a family of orbits over speed, R(U, speed) = 0, in the scaled
variables of pseudo-arclength continuation: its corrector and tangent, the predictor kept
inside the bores, the harmonic count adapted to the orbit, and the Floquet multipliers
monitored along a branch (used by :mod:`rotorcas.periodic.continuation` and
:mod:`rotorcas.periodic.locate`).
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np

from ..dynamics.system import DynamicSystem
from ..errors import ConvergenceError, ModelError
from .bore import grown, harmonic_amplitudes, harmonic_tail, journal_limit
from .fourier import FourierOperators
from .orbit import STABILITY_TOL, fourier_series

__all__ = ["COUNTS", "MONITOR", "Tracker", "Warm", "branch_multipliers", "branch_samples",
           "end_point", "new_harmonics", "resampled_at", "unstable_count"]


class Tracker:
    """The Fourier problem R(U, speed) = 0 of a family, in scaled variables
    z = (U / u_ref, speed / w_ref), with its corrector, tangent and Floquet pieces."""

    def __init__(self, family: Callable[[float], DynamicSystem], k: int, H: int,
                 u_ref: float, w_ref: float, nb2: int, tol: float) -> None:
        self.family, self.k, self.H = family, k, H
        self.u_ref, self.w_ref, self.nb2, self.tol = u_ref, w_ref, nb2, tol
        self.evaluations = 0

    def scaled(self, U: np.ndarray, w: float) -> np.ndarray:
        return np.concatenate([U.T.ravel() / self.u_ref, [w / self.w_ref]])

    def unscaled(self, z: np.ndarray, u_ref: float | None = None) -> tuple[np.ndarray, float]:
        """(U, speed) of z, with z's amplitude unit ``u_ref`` (default: the current one)."""
        u = self.u_ref if u_ref is None else u_ref
        return (z[:-1] * u).reshape(-1, self.nb2).T, float(z[-1] * self.w_ref)

    # u_ref includes sqrt(number of samples): the arclength measures the rms change of the
    # journal samples in units of the current amplitude, and the speed in units of its range

    def rescale(self, z: np.ndarray, t: np.ndarray, u_ref: float) -> tuple[np.ndarray,
                                                                            np.ndarray]:
        """Change u_ref (the amplitude unit) and express z and t in the new scaling."""
        f = self.u_ref / u_ref
        self.u_ref = u_ref
        z, t = z.copy(), t.copy()
        z[:-1] *= f
        t[:-1] *= f
        return z, t / np.linalg.norm(t)

    def residual(self, U: np.ndarray, w: float) -> tuple[np.ndarray, np.ndarray,
                                                          FourierOperators]:
        self.evaluations += 1
        ops = FourierOperators(self.family(w), self.k, self.H)
        R, J = ops.residual(U)
        return R, J, ops

    def d_speed(self, U: np.ndarray, w: float, R: np.ndarray) -> np.ndarray:
        """dR/dspeed by a forward difference of the whole speed dependence."""
        h = 1e-6 * max(abs(w), 1.0)
        self.evaluations += 1
        ops = FourierOperators(self.family(w + h), self.k, self.H)
        return (ops.residual_only(U) - R) / h

    def _extended(self, J: np.ndarray, Jw: np.ndarray, row: np.ndarray) -> np.ndarray:
        return np.vstack([np.hstack([J, (Jw * self.w_ref / self.u_ref)[:, None]]), row[None]])

    def tangent(self, J: np.ndarray, Jw: np.ndarray, ref: np.ndarray) -> np.ndarray:
        """Unit tangent oriented like ``ref``."""
        rhs = np.zeros(J.shape[0] + 1)
        rhs[-1] = 1.0
        t = np.linalg.solve(self._extended(J, Jw, ref), rhs)
        return t / np.linalg.norm(t)

    def correct(self, z_pred: np.ndarray, t: np.ndarray, Jw: np.ndarray
                ) -> tuple[np.ndarray, np.ndarray, FourierOperators, int] | None:
        """Pseudo-arclength Newton from ``z_pred``.  dR/dspeed starts at ``Jw`` (from the
        last point) and gets a secant (Broyden) update of that column at every iteration,
        the rest of the Jacobian being exact: superlinear convergence without another
        finite difference."""
        z = z_pred.copy()
        Jw = Jw.copy()
        last = None
        for it in range(1, 12):
            U, w = self.unscaled(z)
            if w <= 0:
                return None
            try:
                R, J, ops = self.residual(U, w)
            except (ConvergenceError, ModelError):
                return None
            if not np.all(np.isfinite(R)):
                return None  # a journal outside its bore: the caller shortens the step
            if last is not None:
                R0, J0, dU, dw = last
                if abs(dw) > 1e-14 * max(abs(w), 1.0):
                    Jw += (R - R0 - J0 @ dU - Jw * dw) / dw
            g = float(t @ (z - z_pred))
            if np.abs(R).max() <= self.tol * max(np.abs(U).max(), 1e-300) and abs(g) < 1e-12:
                return z, J, ops, it
            try:
                dz = np.linalg.solve(self._extended(J, Jw, t),
                                     -np.concatenate([R / self.u_ref, [g]]))
            except np.linalg.LinAlgError:
                return None
            if not np.all(np.isfinite(dz)):
                return None
            # damped so that every journal stays inside 90 % of its remaining clearance:
            # near a fold pressed against the film, a full step lands outside the bore
            limit = journal_limit(ops.system)
            alpha = 1.0 if limit is None else limit.step(U, self.unscaled(dz)[0])
            dz = alpha * dz
            last = (R, J, dz[:-1] * self.u_ref, float(dz[-1] * self.w_ref))
            z = z + dz
        return None

    def resampled(self, z: np.ndarray, H: int) -> np.ndarray:
        """A point or tangent z (scaled, at the tracker's current H) expressed at H
        harmonics: its journal samples re-interpolated by their trigonometric series."""
        U = z[:-1].reshape(-1, self.nb2).T
        coef = (np.fft.fft(U, axis=1) / U.shape[1])[:, : (U.shape[1] - 1) // 2 + 1]
        w0 = 1.0  # the sample times are fractions of the period: any frequency serves
        tt = (2 * np.pi / w0) * np.arange(2 * H + 1) / (2 * H + 1)
        V = fourier_series(coef.T, w0, tt).T
        return np.concatenate([V.T.ravel(), z[-1:]])

    def predictor(self, z: np.ndarray, t: np.ndarray, ds: float,
                  ops: FourierOperators) -> np.ndarray:
        """z + ds t, shortened so that the journals stay within half of their remaining
        clearance (a predictor outside the bore gives the corrector nothing to work on)."""
        limit = journal_limit(ops.system)
        if limit is not None:
            U = self.unscaled(z)[0]
            ds *= limit.step(U, ds * self.unscaled(t)[0], 0.5)
        return z + ds * t

    def point(self, z: np.ndarray, t: np.ndarray, s: float) -> tuple[np.ndarray, np.ndarray,
                                                                      FourierOperators]:
        """The branch point at arclength ``s`` from (z, t), and its tangent."""
        U, w = self.unscaled(z)
        Jw = self.d_speed(U, w, self.residual(U, w)[0])
        res = self.correct(z + s * t, t, Jw)
        if res is None:
            raise ConvergenceError("the corrector failed while locating a bifurcation",
                                   solver="continuation", status="corrector")
        zc, J, ops, _ = res
        Uc, wc = self.unscaled(zc)
        return zc, self.tangent(J, self.d_speed(Uc, wc, ops.residual_only(Uc)), t), ops


#: the monitoring scheme along a branch: moduli good to ~1e-4; close to the unit circle,
#: and when locating a bifurcation, the accurate default of periodic_orbit is used
MONITOR = (16, 4)


#: Arnoldi starts carried along a branch, per scheme (see rotorcas.periodic.floquet)
Warm = dict[str, dict[str, np.ndarray]]


def branch_multipliers(ops: FourierOperators, U: np.ndarray, accurate: bool = False,
             warm: Warm | None = None) -> np.ndarray:
    from .multipliers import FLOQUET, floquet_multipliers, journal_coefficients
    from .scheme import CollocationScheme

    period = 2 * np.pi / ops.w0
    coef = journal_coefficients(U)
    samples = ops.jacobian_samples(U)  # interpolated to the collocation points if smooth
    if not accurate:
        cheap = CollocationScheme(MONITOR[0] * ops.k, MONITOR[1], "radau")
        mu = floquet_multipliers(ops.system, period, coef, cheap,
                                 warm=None if warm is None else warm.setdefault("cheap", {}),
                                 jacobian_samples=samples)
        if np.min(np.abs(np.abs(mu) - 1.0)) > 1e-3:
            return mu
    scheme = CollocationScheme(FLOQUET.intervals * ops.k, FLOQUET.degree, FLOQUET.points)
    return floquet_multipliers(ops.system, period, coef, scheme,
                               warm=None if warm is None else warm.setdefault("accurate", {}),
                               jacobian_samples=samples)


def end_point(tr: Tracker, a: tuple[np.ndarray, float], b: tuple[np.ndarray, float],
               w_end: float) -> tuple[np.ndarray, FourierOperators] | None:
    """The orbit at the fixed speed ``w_end`` by the damped Newton of
    :func:`~rotorcas.periodic.robust.damped_newton` (one set of operators at that speed)
    from the chord between the last two points (U, speed); None (keep the overshooting
    point) if it does not converge."""
    from .robust import NewtonStall, damped_newton

    (Ua, wa), (Ub, wb) = a, b
    f = (w_end - wa) / (wb - wa) if wb != wa else 1.0
    tr.evaluations += 1
    ops = FourierOperators(tr.family(w_end), tr.k, tr.H)
    try:
        _, U = damped_newton(ops, Ua + f * (Ub - Ua), tr.tol, 12, journal_limit(ops.system))
    except NewtonStall:
        return None
    return tr.scaled(U, w_end), ops


def unstable_count(mu: np.ndarray) -> int:
    return int(np.sum(np.abs(mu) > 1 + STABILITY_TOL))


def branch_samples(journal_coef: np.ndarray, ops: FourierOperators) -> np.ndarray:
    """Journal samples at the operators' times from coefficients (2nb, H + 1)."""
    return fourier_series(journal_coef.T, ops.w0, ops.t).T


def resampled_at(tr: Tracker, z: np.ndarray, H_from: int, H_to: int) -> np.ndarray:
    """z (stored at H_from harmonics) at H_to."""
    H_now = tr.H
    tr.H = H_from
    try:
        return tr.resampled(z, H_to)
    finally:
        tr.H = H_now


def new_harmonics(tr: Tracker, U: np.ndarray, w: float, t: np.ndarray, H_max: int,
                   harmonic_tol: float) -> tuple[np.ndarray, np.ndarray, np.ndarray,
                                                 FourierOperators] | None:
    """The branch point (U, w) re-solved at another harmonic count: more, until its tail is
    below ``harmonic_tol`` (or H_max), when it exceeds it; fewer, the fewest whose predicted
    tail (from the amplitudes the point has) stays below a tenth of it, when the orbit has
    become smooth again (past a critical speed).  Returns ``(z, t, J, ops)`` in the
    tracker's new H and amplitude unit, or None (the tracker unchanged)."""
    from .robust import NewtonStall, damped_newton

    amp = harmonic_amplitudes(U)
    top = max(amp.max(), 1e-300)
    grow = harmonic_tail(amp) > harmonic_tol
    if grow:
        counts = []
        H = tr.H
        while H < H_max:
            H = grown(H, H_max)
            counts.append(H)
    else:
        fits = [H for H in COUNTS if H < tr.H and H >= 2 * tr.k
                and amp[H // 2 : H].max() <= 0.1 * harmonic_tol * top]
        counts = fits[:1]
    z = tr.scaled(U, w)
    t_phys = t.copy()
    t_phys[:-1] *= tr.u_ref  # the tangent's journal part in metres, for resampling
    ops = None
    for H in counts:
        z_H = resampled_at(tr, z, tr.H, H)
        ops_H = FourierOperators(tr.family(w), tr.k, H)
        try:
            _, U_H = damped_newton(ops_H, (z_H[:-1] * tr.u_ref).reshape(-1, tr.nb2).T,
                                   tr.tol, 30, journal_limit(ops_H.system))
        except NewtonStall:
            break
        ops, U_new = ops_H, U_H
        if harmonic_tail(harmonic_amplitudes(U_H)) <= harmonic_tol:
            break
    if ops is None:
        return None
    t_new = resampled_at(tr, t_phys, tr.H, ops.H)
    tr.H = ops.H
    tr.u_ref = max(np.abs(U_new).max(), 1e-12) * np.sqrt(U_new.size)
    t_new[:-1] /= tr.u_ref
    _, J = ops.residual(U_new)
    return tr.scaled(U_new, w), t_new / np.linalg.norm(t_new), J, ops


#: the harmonic counts a branch shrinks back to (the growth sequence of periodic_orbit)
COUNTS = (8, 12, 18, 27, 41, 62, 93, 140, 210)
