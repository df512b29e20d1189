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
from ..errors import ModelError
from ..model.rotor import Rotor
from ..post import Harmonics
from ..results import Result
from .bore import WALL, bearing_name, harmonic_amplitudes, harmonic_tail, journal_limit
from .fourier import FourierOperators
from .locate import Bifurcation, locate_all
from .orbit import classify_multipliers, harmonics_of_coefficients
from .tracker import (
    Tracker,
    Warm,
    branch_multipliers,
    branch_samples,
    end_point,
    new_harmonics,
    resampled_at,
)

__all__ = ["Bifurcation", "Branch", "at_wall", "continuation"]

log = logging.getLogger(__name__)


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


def at_wall(ops: FourierOperators, U: np.ndarray, w: float) -> str:
    """Why the branch ends at this point (U, speed w), or "": a journal at its wall
    (eccentricity ratio :data:`~rotorcas.periodic.bore.WALL` or more), where the orbits of
    this unbalance end (the corrector's iterates, kept inside the bore, would approach it
    geometrically without end)."""
    limit = journal_limit(ops.system)
    if limit is None:
        return ""
    eps = limit.eccentricity(U)
    j = int(np.argmax(eps))
    if eps[j] < WALL:
        return ""
    return (f"the journal of {bearing_name(ops.system, j)} reaches its wall (eccentricity "
            f"ratio {eps[j]:.4f}) at {w:.6g} rad/s: the periodic orbits of this unbalance "
            "end there; reduce the unbalance, or check the clearance and the load")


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
    U = branch_samples((first.coefficients @ system0.E.T).T, ops)
    tr = Tracker(family, k, H, max(np.abs(U).max(), 1e-12) * np.sqrt(U.size), w_ref,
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
    warm: Warm = {}
    pts_z: list[np.ndarray] = []
    pts_t: list[np.ndarray] = []
    pts_ops: list[FourierOperators] = []
    pts_u: list[float] = []
    pts_H: list[int] = []
    pts_mu: list[np.ndarray] = []

    def keep(z: np.ndarray, t: np.ndarray, ops: FourierOperators, U: np.ndarray) -> None:
        """Record a branch point (in the tracker's present amplitude unit and harmonics)."""
        pts_z.append(z)
        pts_t.append(t)
        pts_ops.append(ops)
        pts_u.append(tr.u_ref)
        pts_H.append(tr.H)
        pts_mu.append(branch_multipliers(ops, U, warm=warm) if floquet
                      else np.zeros(0, complex))

    keep(z, t, ops, U)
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
            changed = new_harmonics(tr, U, w, t, H_max, harmonic_tol)
            if changed is not None:
                z, t, J, ops = changed
                U = tr.unscaled(z)[0]
        message = at_wall(ops, U, w)
        if message:  # the branch ends at the wall: keep the point, say where and why
            keep(z, t, ops, U)
            break
        Jw = tr.d_speed(U, w, ops.residual_only(U))
        t = tr.tangent(J, Jw, t)
        z, t = tr.rescale(z, t, max(np.abs(U).max(), 1e-12) * np.sqrt(U.size))
        keep(z, t, ops, U)
        # its counts residual evaluations: 4 means three Newton steps
        ds = min(ds * (1.5 if its <= 4 else 1.0 if its <= 5 else 0.6), ds_max)
        if progress is not None and progress(w, hi) is False:
            message = "stopped by the progress callback"
            break
        if (w - hi) * direction >= 0:
            completed = True
            before = pts_z[-2]
            if pts_H[-2] != tr.H:
                before = resampled_at(tr, before, pts_H[-2], tr.H)
            end = end_point(tr, tr.unscaled(before, pts_u[-2]), tr.unscaled(z), hi)
            if end is not None:  # land the last point exactly on the end speed
                pts_z[-1], pts_ops[-1] = end
                U_end = tr.unscaled(end[0])[0]
                pts_mu[-1] = branch_multipliers(end[1], U_end, warm=warm) if floquet else pts_mu[-1]
            break
        if (w - lo) * direction < 0:
            message = "the branch turned back below the start speed"
            break
    # back to one amplitude unit for the whole branch (the stored points used their own)
    u_final = tr.u_ref
    for i, (zi, ti, ui) in enumerate(zip(pts_z, pts_t, pts_u, strict=True)):
        tr.u_ref = ui
        pts_z[i], pts_t[i] = tr.rescale(zi, ti, u_final)
    bifs = locate_all(tr, pts_z, pts_t, pts_mu, pts_H, floquet) if locate else []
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
