"""Pseudo-arclength continuation of periodic orbits over spin speed.

The unknowns are the journal samples U of the Fourier formulation and the speed; the
corrector solves R(U, speed) = 0 with the arclength condition t . (z - z_pred) = 0, so the
branch is followed through folds (jumps), where the speed turns back.  dR/dspeed comes from
a finite difference of the whole speed dependence (static equilibrium, film coefficients,
receptances, unbalance).  Floquet multipliers are computed at every point; a fold (the
tangent's speed component changes sign) or a multiplier leaving the unit circle between two
points is located by regula falsi on the arclength and classified as fold (+1),
period-doubling (-1) or Neimark-Sacker (complex pair).
"""

from __future__ import annotations

import logging
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from .._validate import finite, fmt, positive
from ..dynamics.system import DynamicSystem
from ..errors import ConvergenceError, ModelError
from ..model.rotor import Rotor
from ..post import Harmonics
from ..results import Result
from .bore import harmonic_amplitudes, harmonic_tail, journal_limit
from .fourier import FourierOperators
from .orbit import (
    STABILITY_TOL,
    classify_multipliers,
    crossing_kind,
    fourier_series,
    harmonics_of_coefficients,
)

__all__ = ["Bifurcation", "Branch", "continuation"]

log = logging.getLogger(__name__)


@dataclass(frozen=True)
class Bifurcation:
    """A fold, or a loss or gain of stability, on a branch.

    ``located`` is False when the regula falsi between the two branch points failed: the
    speed is then the linear interpolation of the test function between them.
    """

    speed: float
    kind: str
    multiplier: complex
    after_point: int
    located: bool = True


@dataclass(frozen=True, repr=False)
class Branch(Result):
    """A branch of periodic orbits.

    Attributes
    ----------
    speeds : ndarray (n,)
        Spin speed of every point, rad/s (not monotonic past a fold).
    coefficients : ndarray (n, H + 1, nq) complex
        The orbits' Fourier coefficients of the reduced coordinates (see PeriodicOrbit).
    multipliers : ndarray (n, k) complex
        Floquet multipliers by decreasing modulus.
    stable : ndarray (n,)
        bool per point; with ``floquet=False`` an object array of None (unknown).
    bifurcations : tuple of Bifurcation
        Folds, period doublings and Neimark-Sacker points, located by regula falsi.
    harmonic_tail : ndarray (n,)
        Largest upper-half harmonic over the largest, per point.
    completed : bool
        False if the continuation stopped before the end of the speed range (``message``
        says why); ``complete`` is the same flag.
    T : ndarray
        Reduced -> full DOF map (for station lookups); model as in the systems.
    """

    speeds: np.ndarray
    coefficients: np.ndarray
    multipliers: np.ndarray
    stable: np.ndarray
    bifurcations: tuple[Bifurcation, ...]
    harmonic_tail: np.ndarray
    completed: bool
    period_multiple: int
    T: np.ndarray
    model: Any = None
    message: str = ""
    stats: dict[str, Any] = field(default_factory=dict)

    @property
    def complete(self) -> bool:
        """Whether the branch reached the requested end speed (its last point is there or
        past it).  A branch that is not complete says nothing about the speeds beyond
        ``last_speed``: no bifurcation found there is not "no bifurcation"."""
        return bool(self.completed)

    @property
    def last_speed(self) -> float:
        """Speed of the last point, rad/s (where an incomplete branch stopped); NaN if empty."""
        return float(self.speeds[-1]) if self.speeds.size else float("nan")

    def _rows(self, x: float | int) -> np.ndarray:
        if self.model is None:
            i = int(x)
            return self.T[i : i + 2]
        node = self.model.node(x)
        return self.T[4 * node : 4 * node + 2]

    def amplitude(self, x: float, harmonic: int = 1) -> np.ndarray:
        """(n, 2) zero-to-peak amplitude in Y and Z of the given multiple of the speed at
        station ``x`` (for a system built by hand, ``x`` is a reduced coordinate index)."""
        m = round(harmonic * self.period_multiple)
        if m >= self.coefficients.shape[1]:
            return np.zeros((self.speeds.size, 2))
        return 2 * np.abs(self.coefficients[:, m, :] @ self._rows(x).T)

    def harmonics(self, x: float, point: int, n: int = 5) -> Harmonics:
        """1X..nX at one point of the branch."""
        return harmonics_of_coefficients(self.coefficients[point] @ self._rows(x).T,
                                         float(self.speeds[point]), n, self.period_multiple)


class _Tracker:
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
_Warm = dict[str, dict[str, np.ndarray]]


def _floquet(ops: FourierOperators, U: np.ndarray, accurate: bool = False,
             warm: _Warm | None = None) -> np.ndarray:
    from .collocation import CollocationScheme
    from .multipliers import FLOQUET, floquet_multipliers, journal_coefficients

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


def _end_point(tr: _Tracker, a: tuple[np.ndarray, float], b: tuple[np.ndarray, float],
               w_end: float) -> tuple[np.ndarray, FourierOperators] | None:
    """Newton at the fixed speed ``w_end`` from the chord between the last two points
    (U, speed); None (keep the overshooting point) if it does not converge."""
    (Ua, wa), (Ub, wb) = a, b
    f = (w_end - wa) / (wb - wa) if wb != wa else 1.0
    U = Ua + f * (Ub - Ua)
    for _ in range(12):
        R, J, ops = tr.residual(U, w_end)
        if np.abs(R).max() <= tr.tol * max(np.abs(U).max(), 1e-300):
            return tr.scaled(U, w_end), ops
        try:
            U = U + np.linalg.solve(J, -R).reshape(-1, tr.nb2).T
        except np.linalg.LinAlgError:
            return None
    return None


def _unstable_count(mu: np.ndarray) -> int:
    return int(np.sum(np.abs(mu) > 1 + STABILITY_TOL))


def _samples(journal_coef: np.ndarray, ops: FourierOperators) -> np.ndarray:
    """Journal samples at the operators' times from coefficients (2nb, H + 1)."""
    return fourier_series(journal_coef.T, ops.w0, ops.t).T


def continuation(
    rotor: Rotor | Callable[[float], DynamicSystem],
    speeds: tuple[float, float],
    nonlinearity: str = "film",
    step: float | None = None,
    max_points: int = 2000,
    harmonics: int | None = None,
    harmonic_tol: float = 1e-6,
    period_multiple: int = 1,
    floquet: bool = True,
    locate: bool = True,
    tol: float = 1e-9,
    progress: Callable[[float, float], Any] | None = None,
) -> Branch:
    """Follow the periodic orbit from ``speeds[0]`` to ``speeds[1]`` by pseudo-arclength.

    Parameters
    ----------
    rotor : Rotor or callable
        The rotor, or ``speed -> DynamicSystem`` (a family built by hand, e.g. a Duffing
        oscillator).
    speeds : (float, float)
        Start and end speed, rad/s (either order).
    nonlinearity : str
        As for :func:`rotorcas.simulate` (rotors only).
    step : float, optional
        Largest step, in the scaled arclength expressed as a speed, rad/s (default 1/50 of
        the range); the step shrinks automatically where the orbit changes fast or turns.
    max_points : int
        Safety limit on the number of points.
    harmonics : int, optional
        Fixed number of harmonics.  By default chosen at the first point by
        ``harmonic_tol`` (see :func:`rotorcas.periodic_orbit`) and adapted along the branch:
        where the tail (recorded at every point) exceeds ``harmonic_tol`` the point is
        re-solved at more harmonics (near a critical speed the paper's rotor needs 140 where
        8 served at 200 rad/s: with 8 its tail reached 7.5 % and the branch showed a
        spurious fold), and where the orbit is smooth again at fewer.
        ``stats["harmonics_per_point"]`` gives the count of every point.
    harmonic_tol : float
        That tolerance (default 1e-6: a 1X error of about that size, at a third of the cost
        of 1e-7 along the paper's branch).
    period_multiple : int
        Follow a 1/k subharmonic orbit.
    floquet : bool
        Multipliers and stability at every point (needed to find period doublings and
        Neimark-Sacker points; folds are found from the tangent either way).
    locate : bool
        Locate the bifurcations between points.
    tol : float
        Newton tolerance relative to the orbit's amplitude.
    progress : callable, optional
        ``progress(speed, end_speed)`` after every point; return False to stop.

    Returns
    -------
    Branch
    """
    positive("tol", tol)
    if not isinstance(max_points, int | np.integer) or max_points < 2:
        raise ModelError(f"max_points must be an integer >= 2, got {fmt(max_points)}")
    if not 0.0 < finite("harmonic_tol", harmonic_tol) < 1.0:
        raise ModelError(f"harmonic_tol must be in (0, 1), got {fmt(harmonic_tol)}")
    try:
        pair = [float(v) for v in speeds]
    except (TypeError, ValueError):
        pair = []
    if len(pair) != 2:
        raise ModelError(f"continuation speeds must be (start, end) in rad/s, got "
                         f"{fmt(speeds)}; to solve at given speeds use rc.sweep or "
                         "rc.periodic_orbit at each")
    lo, hi = pair
    positive("continuation start speed", lo)
    positive("continuation end speed", hi)
    if lo == hi:
        raise ModelError("continuation needs two different speeds")
    if isinstance(rotor, Rotor):
        from .family import RotorFamily

        family: Callable[[float], DynamicSystem] = RotorFamily(rotor, nonlinearity)
    elif callable(rotor):
        family = rotor
    else:
        raise ModelError("continuation needs a Rotor or a callable speed -> DynamicSystem")
    k = int(period_multiple)
    direction = 1.0 if hi > lo else -1.0
    w_ref = abs(hi - lo)
    if step is not None and not 0.0 < positive("step", step) <= w_ref:
        raise ModelError(f"step must be in (0, {w_ref:g}] rad/s (the speed range), got "
                         f"{fmt(step)}")
    ds_max = (step if step is not None else w_ref / 50) / w_ref

    from .steady import max_harmonics, periodic_orbit

    first = periodic_orbit(family(lo), period_multiple=k, harmonics=harmonics,
                           harmonic_tol=harmonic_tol, floquet=False, tol=tol)
    H = first.info["harmonics"]
    system0 = first.system
    if not system0.E.shape[0]:
        raise ModelError(
            "continuation follows the orbit of the oil-film journals, and this rotor has none: "
            "its response is linear in the unbalance, so sweep it with "
            "rc.unbalance_response(rotor, speeds) (or rc.periodic_orbit at each speed)")
    ops = FourierOperators(system0, k, H)
    U = _samples((first.coefficients @ system0.E.T).T, ops)
    tr = _Tracker(family, k, H, max(np.abs(U).max(), 1e-12) * np.sqrt(U.size), w_ref,
                  system0.E.shape[0], tol)
    R, J, ops = tr.residual(U, lo)
    Jw = tr.d_speed(U, lo, R)
    ref = np.zeros(U.size + 1)
    ref[-1] = direction
    t = tr.tangent(J, Jw, ref)

    def tail(U: np.ndarray) -> float:
        return harmonic_tail(harmonic_amplitudes(U))

    H_max = H if harmonics is not None else max_harmonics(system0.E.shape[0], k)
    H_start = H
    z = tr.scaled(U, lo)
    warm: _Warm = {}
    pts_z, pts_t, pts_ops, pts_u, pts_H = [z], [t], [ops], [tr.u_ref], [tr.H]
    pts_mu = [_floquet(ops, U, warm=warm) if floquet else np.zeros(0, complex)]
    ds = ds_max / 4
    completed, message = False, ""
    while len(pts_z) < max_points:
        res = tr.correct(tr.predictor(z, t, ds, ops), t, Jw)
        if res is None:
            ds *= 0.5
            if ds < 1e-9:
                message = f"the corrector failed near {tr.unscaled(z)[1]:.6g} rad/s"
                break
            continue
        z, J, ops, its = res
        U, w = tr.unscaled(z)
        if harmonics is None and ((tr.H < H_max and tail(U) > harmonic_tol)
                                  or (tr.H > H_start and tail(U) < 1e-3 * harmonic_tol)):
            # the orbit has outgrown its harmonics (near a critical speed, pressed against
            # the film), or become smooth again: go on at another count, from this point
            # re-solved there
            changed = _new_harmonics(tr, U, w, t, H_max, harmonic_tol)
            if changed is not None:
                z, t, J, ops = changed
                U = tr.unscaled(z)[0]
        Jw = tr.d_speed(U, w, ops.residual_only(U))
        t = tr.tangent(J, Jw, t)
        z, t = tr.rescale(z, t, max(np.abs(U).max(), 1e-12) * np.sqrt(U.size))
        pts_z.append(z)
        pts_t.append(t)
        pts_u.append(tr.u_ref)
        pts_ops.append(ops)
        pts_H.append(tr.H)
        pts_mu.append(_floquet(ops, U, warm=warm) if floquet else np.zeros(0, complex))
        # its counts residual evaluations: 4 means three Newton steps
        ds = min(ds * (1.5 if its <= 4 else 1.0 if its <= 5 else 0.6), ds_max)
        if progress is not None and progress(w, hi) is False:
            message = "stopped by the progress callback"
            break
        if (w - hi) * direction >= 0:
            completed = True
            before = pts_z[-2] if pts_H[-2] == tr.H else _at(tr, pts_z[-2], pts_H[-2], tr.H)
            end = _end_point(tr, tr.unscaled(before, pts_u[-2]), tr.unscaled(z), hi)
            if end is not None:  # land the last point exactly on the end speed
                pts_z[-1], pts_ops[-1] = end
                U_end = tr.unscaled(end[0])[0]
                pts_mu[-1] = _floquet(end[1], U_end, warm=warm) if floquet else pts_mu[-1]
            break
        if (w - lo) * direction < 0:
            message = "the branch turned back below the start speed"
            break
    # back to one amplitude unit for the whole branch (the stored points used their own)
    u_final = tr.u_ref
    for i, (zi, ti, ui) in enumerate(zip(pts_z, pts_t, pts_u, strict=True)):
        tr.u_ref = ui
        pts_z[i], pts_t[i] = tr.rescale(zi, ti, u_final)
    bifs = _locate_all(tr, pts_z, pts_t, pts_mu, pts_H, floquet) if locate else []
    Us = [tr.unscaled(zi)[0] for zi in pts_z]
    H_top = max(pts_H)
    coefficients = np.zeros((len(Us), H_top + 1, system0.n), complex)
    for i, (o, Ui) in enumerate(zip(pts_ops, Us, strict=True)):
        coefficients[i, : o.H + 1] = o.coefficients(Ui)  # zero beyond a point's harmonics
    if not completed:
        # a Python caller gets the partial branch back: say so where it will be seen
        log.warning("continuation %s -> %s rad/s is incomplete: it stopped at %.6g rad/s "
                    "after %d points (%s); nothing is known beyond", fmt(lo), fmt(hi),
                    tr.unscaled(pts_z[-1])[1], len(pts_z),
                    message or f"max_points={max_points} reached")
    return Branch(
        speeds=np.array([tr.unscaled(zi)[1] for zi in pts_z]),
        coefficients=coefficients,
        multipliers=np.array(pts_mu) if floquet else np.zeros((len(pts_z), 0), complex),
        stable=(np.array([classify_multipliers(m)[0] for m in pts_mu]) if floquet
                else np.full(len(pts_z), None, dtype=object)),
        bifurcations=tuple(bifs), harmonic_tail=np.array([tail(Ui) for Ui in Us]),
        completed=completed, period_multiple=k, T=system0.T, model=system0.model,
        message=message, stats={"points": len(pts_z), "evaluations": tr.evaluations,
                                "harmonics": H_top, "harmonics_per_point": np.array(pts_H)},
    )


def _at(tr: _Tracker, z: np.ndarray, H_from: int, H_to: int) -> np.ndarray:
    """z (stored at H_from harmonics) at H_to."""
    H_now = tr.H
    tr.H = H_from
    try:
        return tr.resampled(z, H_to)
    finally:
        tr.H = H_now


def _new_harmonics(tr: _Tracker, U: np.ndarray, w: float, t: np.ndarray, H_max: int,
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
            H = min(H_max, (3 * H + 1) // 2)
            counts.append(H)
    else:
        fits = [H for H in _COUNTS if H < tr.H and H >= 2 * tr.k
                and amp[H // 2 : H].max() <= 0.1 * harmonic_tol * top]
        counts = fits[:1]
    z = tr.scaled(U, w)
    t_phys = t.copy()
    t_phys[:-1] *= tr.u_ref  # the tangent's journal part in metres, for resampling
    ops = None
    for H in counts:
        z_H = _at(tr, z, tr.H, H)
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
    t_new = _at(tr, t_phys, tr.H, ops.H)
    tr.H = ops.H
    tr.u_ref = max(np.abs(U_new).max(), 1e-12) * np.sqrt(U_new.size)
    t_new[:-1] /= tr.u_ref
    _, J = ops.residual(U_new)
    return tr.scaled(U_new, w), t_new / np.linalg.norm(t_new), J, ops


#: the harmonic counts a branch shrinks back to (the growth sequence of periodic_orbit)
_COUNTS = (8, 12, 18, 27, 41, 62, 93, 140, 210)


def _locate_all(tr: _Tracker, pts_z: list[np.ndarray], pts_t: list[np.ndarray],
                pts_mu: list[np.ndarray], pts_H: list[int], floquet: bool
                ) -> list[Bifurcation]:
    """Folds (the tangent's speed component changes sign) and multipliers leaving or
    entering the unit circle between neighbouring points, by regula falsi on the arclength."""
    out: list[Bifurcation] = []
    for i in range(len(pts_z) - 1):
        za, ta = pts_z[i], pts_t[i]
        tr.H = pts_H[i + 1]
        if pts_H[i] != tr.H:  # the harmonics grew at point i + 1: locate at its count
            za, ta = _at(tr, za, pts_H[i], tr.H), _at(tr, ta, pts_H[i], tr.H)
            ta = ta / np.linalg.norm(ta)
        span = float(ta @ (pts_z[i + 1] - za))
        fold = np.sign(ta[-1]) != np.sign(pts_t[i + 1][-1])
        counts = (_unstable_count(pts_mu[i]), _unstable_count(pts_mu[i + 1])) if floquet else (0, 0)
        if not fold and counts[0] == counts[1]:
            continue
        k_cross = min(counts)

        def test(s: float, za: np.ndarray = za, ta: np.ndarray = ta, fold: bool = fold,
                 k_cross: int = k_cross) -> tuple[float, Any]:
            z, t, ops = tr.point(za, ta, s)
            if fold:
                return float(t[-1] * np.sign(ta[-1])), (z, None)
            mu = _floquet(ops, tr.unscaled(z)[0], accurate=True)
            return float(np.abs(mu[k_cross]) - 1.0), (z, mu)

        try:
            z, mu = _regula_falsi(test, 0.0, span)
        except ConvergenceError:
            out.append(_unlocated(tr, za, pts_z[i + 1], pts_mu[i], pts_mu[i + 1], fold,
                                  k_cross, i))
            continue
        w = tr.unscaled(z)[1]
        if fold:
            out.append(Bifurcation(w, "fold", complex(1.0), i))
            continue
        crossing = mu[k_cross]
        out.append(Bifurcation(w, crossing_kind(crossing, 1e-6), complex(crossing), i))
    return out


def _unlocated(tr: _Tracker, za: np.ndarray, zb: np.ndarray, mu_a: np.ndarray,
               mu_b: np.ndarray, fold: bool, k_cross: int, i: int) -> Bifurcation:
    """The event between two points when locating it failed: speed by linear interpolation
    of |mu| - 1 (or halfway, for a fold), kind from the multiplier that crossed."""
    wa, wb = tr.unscaled(za)[1], tr.unscaled(zb)[1]
    if fold or not (mu_a.size and mu_b.size):
        return Bifurcation(0.5 * (wa + wb), "fold", complex(1.0), i, located=False)
    ga, gb = abs(mu_a[k_cross]) - 1.0, abs(mu_b[k_cross]) - 1.0
    f = ga / (ga - gb) if ga != gb else 0.5
    crossing = mu_b[k_cross] if abs(gb) < abs(ga) else mu_a[k_cross]
    return Bifurcation(wa + f * (wb - wa), crossing_kind(crossing, 1e-6), complex(crossing), i,
                       located=False)


def _regula_falsi(f: Callable[[float], tuple[float, Any]], a: float, b: float,
                  xtol: float = 1e-10, ftol: float = 1e-12, max_iter: int = 60) -> Any:
    """Illinois regula falsi on f(s)[0] over [a, b]; returns f(s)[1] at the root."""
    fa, data = f(a)
    fb, _ = f(b)
    if fa == 0.0:
        return data
    if np.sign(fa) == np.sign(fb):
        raise ConvergenceError("no sign change to locate", solver="continuation",
                               status="bracket")
    side = 0
    for _ in range(max_iter):
        s = (a * fb - b * fa) / (fb - fa)
        fs, data = f(s)
        if abs(fs) < ftol or abs(b - a) < xtol:
            return data
        if np.sign(fs) == np.sign(fb):
            b, fb = s, fs
            if side == -1:
                fa /= 2
            side = -1
        else:
            a, fa = s, fs
            if side == 1:
                fb /= 2
            side = 1
    raise ConvergenceError("regula falsi did not converge", solver="continuation",
                           status="max_iter")
