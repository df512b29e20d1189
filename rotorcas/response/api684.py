"""Amplification factors (half-power method) and separation margins as in API 684 / API 617.

API 684 (2nd ed., 2005, sec. 2.8.3 / API 617 sec. 2.6.2.10): the amplification factor of a
peak of the unbalance response is ``AF = N_c / (N_2 - N_1)``, N_1 and N_2 the speeds where
the amplitude is the peak's over sqrt(2) (the half-power points).  A mode with AF < 2.5 is
critically damped and needs no separation margin; otherwise a critical speed below the
operating range needs ``SM = min(16, 17 (1 - 1 / (AF - 1.5)))`` percent of the minimum
operating speed, one above it ``SM = min(26, 10 + 17 (1 - 1 / (AF - 1.5)))`` percent of the
maximum continuous speed.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np
from scipy.optimize import brentq, minimize_scalar

__all__ = ["ResponseMode", "ResponsePeak", "actual_margin", "find_peaks", "group_modes",
           "required_margin"]

AF_CRITICALLY_DAMPED = 2.5


def required_margin(af: float | None, below: bool) -> float:
    """API 684 required separation margin, percent, for a critical speed below (``below``)
    or above the operating range; 0 for AF < 2.5 (critically damped); NaN if AF is unknown."""
    if af is None or not np.isfinite(af):
        return float("nan")
    if af < AF_CRITICALLY_DAMPED:
        return 0.0
    base = 17.0 * (1.0 - 1.0 / (af - 1.5))
    return float(min(16.0, base) if below else min(26.0, 10.0 + base))


def actual_margin(speed: float, operating_range: tuple[float, float]) -> tuple[float, bool]:
    """(separation margin percent, critical below the range).  The margin is measured from the
    nearer end of the range, negative inside it."""
    lo, hi = operating_range
    if speed <= lo:
        return 100.0 * (lo - speed) / lo, True
    if speed >= hi:
        return 100.0 * (speed - hi) / hi, False
    below = (speed - lo) < (hi - speed)
    return (-100.0 * (speed - lo) / lo if below else -100.0 * (hi - speed) / hi), below


@dataclass(frozen=True)
class ResponsePeak:
    """A peak of the unbalance response at one probe (a critical speed, API 684).

    Attributes
    ----------
    speed : float
        Peak speed N_c, rad/s (refined between the grid points when the response can be
        re-evaluated, otherwise by a parabola through the three highest grid points).  A
        maximum is flat, so N_c is known to about the square root of the response's
        round-off (~1e-8 relative with oil films); the half-power speeds, on the flanks, to
        round-off.
    probe : str
        The probe's label.
    amplitude : float
        Peak amplitude, m, of the result's kind (0-pk or pk-pk).
    af : float or None
        Amplification factor N_c / (N_2 - N_1); None when a half-power point lies outside
        the computed speed range.
    n1, n2 : float or None
        The half-power speeds, rad/s.
    required_sm, actual_sm : float
        Separation margins, percent (NaN without an operating range or AF).
    below : bool or None
        The critical speed lies below the operating range (None without a range).
    """

    speed: float
    probe: str
    amplitude: float
    af: float | None
    n1: float | None
    n2: float | None
    required_sm: float = float("nan")
    actual_sm: float = float("nan")
    below: bool | None = None

    @property
    def margin_ok(self) -> bool | None:
        """Actual margin >= required (None when either is unknown)."""
        if not (np.isfinite(self.required_sm) and np.isfinite(self.actual_sm)):
            return None
        return bool(self.actual_sm >= self.required_sm)


@dataclass(frozen=True)
class ResponseMode:
    """One mode of the response as the probes see it: the peaks of the probes that show it,
    and the one that governs its API 684 row.

    Peaks of different probes belong to one mode when their half-power bands overlap
    (every pair of them); a probe shows a mode once (two peaks of one probe are two modes).
    The governing peak is the conservative one: the smallest margin to spare (actual minus
    required separation margin); where the margins are unknown, the largest AF; failing
    both, the largest amplitude.

    Attributes
    ----------
    number : int
        1-based, in order of the governing peaks' speeds: the 1st, 2nd ... critical speed
        (printed and tabled as "critical 1", not to be read as a Campbell branch's mode
        number, which counts the tracked branches).
    peaks : tuple of ResponsePeak
        One per probe that shows the mode, by speed.
    governing : ResponsePeak
        The peak whose speed, AF and margins the mode's row reports.
    """

    number: int
    peaks: tuple[ResponsePeak, ...]
    governing: ResponsePeak

    @property
    def speed(self) -> float:
        """The governing peak's speed, rad/s."""
        return self.governing.speed

    @property
    def af(self) -> float | None:
        """The governing peak's amplification factor."""
        return self.governing.af

    @property
    def probes(self) -> tuple[str, ...]:
        """The probes that show the mode."""
        return tuple(c.probe for c in self.peaks)


def _band(c: ResponsePeak) -> tuple[float, float]:
    """The half-power band of a peak; a missing side mirrors the known one (a zero width
    without either)."""
    lo = c.n1 if c.n1 is not None else (2 * c.speed - c.n2 if c.n2 is not None else c.speed)
    hi = c.n2 if c.n2 is not None else (2 * c.speed - c.n1 if c.n1 is not None else c.speed)
    return lo, hi


def _governs(c: ResponsePeak) -> tuple[float, float, float]:
    """Sort key, smallest first: the least margin to spare, then the largest AF, then the
    largest amplitude."""
    spare = c.actual_sm - c.required_sm
    return (spare if np.isfinite(spare) else np.inf,
            -(c.af if c.af is not None else -np.inf), -c.amplitude)


def group_modes(peaks: tuple[ResponsePeak, ...] | list[ResponsePeak]) -> tuple[ResponseMode, ...]:
    """The peaks of all probes grouped by mode (see :class:`ResponseMode`): in order of
    speed, each peak joins the first mode whose peaks' half-power bands all overlap its own
    and that its probe does not show yet, else starts a mode."""
    groups: list[list[ResponsePeak]] = []
    for c in sorted(peaks, key=lambda c: (c.speed, c.probe)):
        lo, hi = _band(c)
        for g in groups:
            if c.probe in {m.probe for m in g}:
                continue
            if all(lo <= _band(m)[1] and _band(m)[0] <= hi for m in g):
                g.append(c)
                break
        else:
            groups.append([c])
    rows = sorted(((min(g, key=_governs), g) for g in groups), key=lambda r: r[0].speed)
    return tuple(ResponseMode(k + 1, tuple(g), gov) for k, (gov, g) in enumerate(rows))


def _refine_peak(f: Callable[[float], float], a: float, b: float, guess: float) -> float:
    res = minimize_scalar(lambda s: -f(s), bounds=(a, b), method="bounded",
                          options={"xatol": 1e-11 * max(abs(guess), 1.0)})
    return float(res.x) if -res.fun >= f(guess) else guess


def _parabola(s: np.ndarray, a: np.ndarray, i: int) -> tuple[float, float]:
    x, y = s[i - 1 : i + 2], a[i - 1 : i + 2]
    c = np.polyfit(x - x[1], y, 2)
    if c[0] >= 0:
        return float(s[i]), float(a[i])
    xm = -c[1] / (2 * c[0])
    return float(x[1] + xm), float(np.polyval(c, xm))


def find_peaks(speeds: np.ndarray, amp: np.ndarray, label: str,
               evaluate: Callable[[float], float] | None,
               operating_range: tuple[float, float] | None) -> list[ResponsePeak]:
    """Interior local maxima of ``amp`` over increasing ``speeds`` with their AF and margins.

    ``evaluate(speed) -> amplitude`` re-evaluates the response between grid points, so the peak
    and the half-power points are found by a bounded minimisation and by Brent's method on the
    exact response rather than read off the grid; without it the grid is interpolated.
    """
    out = []
    n = speeds.size
    for i in range(1, n - 1):
        if not (amp[i] > amp[i - 1] and amp[i] >= amp[i + 1]):
            continue
        if evaluate is not None:
            nc = _refine_peak(evaluate, float(speeds[i - 1]), float(speeds[i + 1]),
                              float(speeds[i]))
            peak = float(evaluate(nc))
        else:
            nc, peak = _parabola(speeds, amp, i)
        level = peak / np.sqrt(2.0)
        n1 = _half_power(speeds, amp, i, level, -1, evaluate, nc)
        n2 = _half_power(speeds, amp, i, level, +1, evaluate, nc)
        af = nc / (n2 - n1) if n1 is not None and n2 is not None else None
        req = act = float("nan")
        below = None
        if operating_range is not None:
            act, below = actual_margin(nc, operating_range)
            req = required_margin(af, below)
        out.append(ResponsePeak(nc, label, peak, af, n1, n2, req, act, below))
    return out


def _half_power(speeds: np.ndarray, amp: np.ndarray, i: int, level: float, side: int,
                evaluate: Callable[[float], float] | None, nc: float) -> float | None:
    """The half-power speed on ``side`` of the peak at ``nc``: bracketed by the peak and the
    first grid point beyond it whose amplitude is below ``level``."""
    beyond = np.flatnonzero((speeds > nc) if side > 0 else (speeds < nc))
    beyond = beyond if side > 0 else beyond[::-1]
    below = [j for j in beyond if amp[j] < level]
    if not below:
        return None
    j = int(below[0])
    if evaluate is not None:
        a, b = sorted((float(speeds[j]), nc))
        return float(brentq(lambda s: evaluate(s) - level, a, b, xtol=1e-12 * b, rtol=1e-14))
    k = j - side  # the grid point before it, towards the peak (above the level)
    if not 0 <= k < speeds.size or amp[k] < level:
        return None
    a, b = sorted((float(speeds[j]), float(speeds[k])))
    ya, yb = (amp[j], amp[k]) if speeds[j] < speeds[k] else (amp[k], amp[j])
    return float(a + (level - ya) * (b - a) / (yb - ya))
