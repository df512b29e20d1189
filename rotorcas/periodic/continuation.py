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

from .._validate import fmt, positive
from ..dynamics.system import DynamicSystem
from ..errors import ConvergenceError, ModelError
from ..model.rotor import Rotor
from ..post import Harmonics
from ..results import Result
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
        return (self.residual(U, w + h)[0] - R) / h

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
            last = (R, J, dz[:-1] * self.u_ref, float(dz[-1] * self.w_ref))
            z = z + dz
        return None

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
        return zc, self.tangent(J, self.d_speed(Uc, wc, ops.residual(Uc)[0]), t), ops


#: the monitoring scheme along a branch: moduli good to ~1e-4; close to the unit circle,
#: and when locating a bifurcation, the accurate default of periodic_orbit is used
MONITOR = (16, 4)


#: Arnoldi starts carried along a branch, per scheme (see rotorcas.periodic.floquet)
_Warm = dict[str, dict[str, np.ndarray]]


def _floquet(ops: FourierOperators, U: np.ndarray, accurate: bool = False,
             warm: _Warm | None = None) -> np.ndarray:
    from . import FLOQUET, _journal_coefficients, floquet_multipliers
    from .collocation import CollocationScheme

    period = 2 * np.pi / ops.w0
    coef = _journal_coefficients(U)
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
    harmonic_tol: float = 1e-7,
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
        Fixed number of harmonics; by default chosen at the first point by ``harmonic_tol``
        (see :func:`rotorcas.periodic_orbit`); the tail is recorded at every point.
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
    lo, hi = (float(v) for v in speeds)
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
    ds_max = (step if step is not None else w_ref / 50) / w_ref

    from . import periodic_orbit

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
        amp = np.abs(np.fft.fft(U, axis=1)[:, 1 : H + 1]).max(axis=0)
        return float(amp[H // 2 :].max() / max(amp.max(), 1e-300))

    z = tr.scaled(U, lo)
    warm: _Warm = {}
    pts_z, pts_t, pts_ops, pts_u = [z], [t], [ops], [tr.u_ref]
    pts_mu = [_floquet(ops, U, warm=warm) if floquet else np.zeros(0, complex)]
    ds = ds_max / 4
    completed, message = False, ""
    while len(pts_z) < max_points:
        res = tr.correct(z + ds * t, t, Jw)
        if res is None:
            ds *= 0.5
            if ds < 1e-9:
                message = f"the corrector failed near {tr.unscaled(z)[1]:.6g} rad/s"
                break
            continue
        z, J, ops, its = res
        U, w = tr.unscaled(z)
        Jw = tr.d_speed(U, w, ops.residual(U)[0])
        t = tr.tangent(J, Jw, t)
        z, t = tr.rescale(z, t, max(np.abs(U).max(), 1e-12) * np.sqrt(U.size))
        pts_z.append(z)
        pts_t.append(t)
        pts_u.append(tr.u_ref)
        pts_ops.append(ops)
        pts_mu.append(_floquet(ops, U, warm=warm) if floquet else np.zeros(0, complex))
        # its counts residual evaluations: 4 means three Newton steps
        ds = min(ds * (1.5 if its <= 4 else 1.0 if its <= 5 else 0.6), ds_max)
        if progress is not None and progress(w, hi) is False:
            message = "stopped by the progress callback"
            break
        if (w - hi) * direction >= 0:
            completed = True
            end = _end_point(tr, tr.unscaled(pts_z[-2], pts_u[-2]), tr.unscaled(z), hi)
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
    bifs = _locate_all(tr, pts_z, pts_t, pts_mu, floquet) if locate else []
    Us = [tr.unscaled(zi)[0] for zi in pts_z]
    if not completed:
        # a Python caller gets the partial branch back: say so where it will be seen
        log.warning("continuation %s -> %s rad/s is incomplete: it stopped at %.6g rad/s "
                    "after %d points (%s); nothing is known beyond", fmt(lo), fmt(hi),
                    tr.unscaled(pts_z[-1])[1], len(pts_z),
                    message or f"max_points={max_points} reached")
    return Branch(
        speeds=np.array([tr.unscaled(zi)[1] for zi in pts_z]),
        coefficients=np.array([o.coefficients(Ui) for o, Ui in zip(pts_ops, Us, strict=True)]),
        multipliers=np.array(pts_mu) if floquet else np.zeros((len(pts_z), 0), complex),
        stable=(np.array([classify_multipliers(m)[0] for m in pts_mu]) if floquet
                else np.full(len(pts_z), None, dtype=object)),
        bifurcations=tuple(bifs), harmonic_tail=np.array([tail(Ui) for Ui in Us]),
        completed=completed, period_multiple=k, T=system0.T, model=system0.model,
        message=message, stats={"points": len(pts_z), "evaluations": tr.evaluations,
                                "harmonics": H},
    )


def _locate_all(tr: _Tracker, pts_z: list[np.ndarray], pts_t: list[np.ndarray],
                pts_mu: list[np.ndarray], floquet: bool) -> list[Bifurcation]:
    """Folds (the tangent's speed component changes sign) and multipliers leaving or
    entering the unit circle between neighbouring points, by regula falsi on the arclength."""
    out: list[Bifurcation] = []
    for i in range(len(pts_z) - 1):
        za, ta = pts_z[i], pts_t[i]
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
            out.append(_unlocated(tr, pts_z[i], pts_z[i + 1], pts_mu[i], pts_mu[i + 1], fold,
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
