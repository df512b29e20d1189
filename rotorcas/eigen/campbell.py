"""Campbell diagrams with their stability: tracked branches, log decrements, critical speeds
and the speed where a branch loses its damping (the instability onset)."""

from __future__ import annotations

import itertools
import warnings
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

import numpy as np
from scipy.optimize import brentq, linear_sum_assignment

from .._validate import finite, nonnegative
from ..errors import ModelError
from ..model.rotor import Rotor
from ..results import Presenter, Result, register_presenter, to_plain
from ..units import from_rad_s
from .modes import (
    SPARSE_FROM,
    STABILITY_TOL,
    Modes,
    _modal_vectors,
    film_equilibrium,
    linear_band,
    linear_system,
    lowest_modes,
)
from .refine import refine_root

__all__ = ["DEFAULT_POINTS", "Campbell", "CampbellPresenter", "CriticalSpeed",
           "InstabilityOnset", "campbell", "campbell_speeds", "trace_campbell"]

#: speeds of a Campbell diagram given as (first, last) without ``points`` (the function and
#: the problem file's ``[campbell]`` table alike)
DEFAULT_POINTS = 21


class _Numbered:
    """The one mode numbering: ``number`` (1-based) is what the command prints ("mode 3"),
    summary.json's ``"mode"``, the figure's legend ("mode 3 F") and campbell.csv's column
    ``mode3_rad_s``; ``index`` = number - 1 is the branch's column in the diagram's arrays
    (``camp.frequencies[:, onset.index]``)."""

    index: int

    @property
    def number(self) -> int:
        """The mode number, 1-based, as printed (``index + 1``)."""
        return self.index + 1

    @property
    def mode(self) -> int:
        """Deprecated: the 0-based branch index (it read as a mode number one below the
        printed one); use ``index`` (0-based column) or ``number`` (1-based, as printed)."""
        warnings.warn(f"{type(self).__name__}.mode is the 0-based branch index {self.index} "
                      f"while the output prints 'mode {self.number}': use .index for the "
                      "column of the arrays or .number for the printed mode number",
                      DeprecationWarning, stacklevel=2)
        return self.index


@dataclass(frozen=True)
class CriticalSpeed(_Numbered):
    """A branch crossing the line frequency = order x speed, with the branch's log decrement
    there (from the modes at that speed).

    ``index`` is the branch's column in the diagram's arrays (0-based); ``number`` = index
    + 1 is the mode number every output prints (see :class:`Campbell`)."""

    speed: float
    index: int
    whirl: str
    order: float
    frequency: float = float("nan")
    log_decrement: float = float("nan")


@dataclass(frozen=True)
class InstabilityOnset(_Numbered):
    """Where a tracked branch's damping ratio crosses zero (located by Brent's method on the
    branch's damping, not read off the speed grid).

    ``index`` is the branch's column in the diagram's arrays (0-based); ``number`` = index
    + 1 is the mode number every output prints ("mode 3 (forward) becomes unstable at ...").
    ``gains`` is True when the branch becomes stable at that speed (damping from negative to
    positive) instead of losing its stability."""

    speed: float
    index: int
    whirl: str
    frequency: float
    gains: bool = False


@dataclass(frozen=True, repr=False)
class Campbell(Result):
    """Modal frequencies tracked over speed, with their damping.

    Mode numbers are 1-based everywhere they are shown: branch j (column j of the arrays)
    is "mode j + 1" in the printed lines, summary.json's ``"mode"``, the figure's legend and
    campbell.csv's ``mode<j+1>_rad_s``; a critical speed or an onset carries both, as
    ``index`` (j) and ``number`` (j + 1).

    Attributes
    ----------
    speeds : ndarray (n_speeds,)
        rad/s.
    frequencies, damping_ratios, log_decrements, whirl_ratio : ndarray (n_speeds, n_modes)
        Tracked branch by branch (by mode-shape correlation), not merely sorted.
    whirl : ndarray (n_speeds, n_modes) of str
    critical_speeds : tuple of CriticalSpeed
        Where a branch crosses frequency = order x speed (1X by default), refined by Brent's
        method on the branch.
    instability_onset : tuple of InstabilityOnset
        Every speed where a branch's damping ratio crosses zero (losing or regaining
        stability), refined by Brent's method on the branch's damping.
    stable : tuple of (bool or None)
        The verdict at each speed on every eigenvalue (real roots included).  From 64
        reduced DOFs the lowest roots come from Arnoldi, and the others are proven not to
        grow (:func:`~rotorcas.eigen.certify.faster_roots_cannot_grow`: the bearings'
        damping outweighs their cross-coupling at those frequencies); where that proof
        fails, every eigenvalue is computed below 150 DOFs, and the verdict is None above.
    """

    speeds: np.ndarray
    frequencies: np.ndarray
    damping_ratios: np.ndarray
    whirl: np.ndarray
    whirl_ratio: np.ndarray
    critical_speeds: tuple[CriticalSpeed, ...]
    log_decrements: np.ndarray | None = None
    instability_onset: tuple[InstabilityOnset, ...] = ()
    stable: tuple[bool | None, ...] = ()

    @property
    def unstable(self) -> np.ndarray:
        """(n_speeds, n_modes) bool: the branch grows there (damping ratio < -1e-9)."""
        return self.damping_ratios < -STABILITY_TOL


def _mac(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    num = np.abs(np.conj(a) @ b.T) ** 2
    den = np.outer(np.sum(np.abs(a) ** 2, axis=1), np.sum(np.abs(b) ** 2, axis=1))
    return num / den


def campbell_speeds(speeds: Any, points: int | None = None, units: str = "rad/s",
                    key: str = "campbell speeds") -> np.ndarray:
    """The speeds of a Campbell diagram, rad/s, as :func:`campbell` reads them.

    Two speeds are the first and the last of an even grid of ``points`` (default
    :data:`DEFAULT_POINTS`; ``points=2`` for the two speeds alone); more than two are the
    grid itself, which ``points`` cannot go with.  Refused with a ModelError saying what to
    give: fewer than two speeds, speeds that do not increase, ``points`` with a grid, or
    ``points`` that is not an integer >= 2.
    """
    from ..units import speeds_to_rad_s

    w = speeds_to_rad_s(speeds, units, key)
    if w.ndim != 1 or w.size < 2:
        raise ModelError(f"{key}: give (first, last) with points=, or a grid of more than two "
                         f"increasing speeds; got {speeds!r}")
    if points is not None:
        if isinstance(points, bool) or not isinstance(points, int | np.integer) or points < 2:
            raise ModelError(f"{key}: points={points!r} must be an integer >= 2 (the number of "
                             "speeds from the first to the last)")
        if w.size > 2:
            raise ModelError(f"{key}: points={points} goes with (first, last) only, but "
                             f"{w.size} speeds were given (a grid): drop points, or give the "
                             "first and the last speed")
    if np.any(np.diff(w) <= 0):
        raise ModelError(f"{key} must increase: (first, last) with first < last, or a grid of "
                         f"increasing values; got {speeds!r}")
    if w.size == 2:
        return np.linspace(w[0], w[1], DEFAULT_POINTS if points is None else int(points))
    return w


def campbell(
    rotor: Rotor,
    speeds: Any,
    n_modes: int = 8,
    order: float = 1.0,
    units: str = "rad/s",
    points: int | None = None,
) -> Campbell:
    """Campbell diagram over ``speeds`` (in ``units``: "rad/s", "rpm" or "Hz"; results in
    rad/s) with critical speeds at ``order`` X and the stability of every branch.

    ``speeds`` is either ``(first, last)``, a range of ``points`` even speeds (default
    :data:`DEFAULT_POINTS` = 21, as a problem file's ``[campbell] speeds = [lo, hi]``), or an
    array of more than two increasing speeds, the grid itself (then without ``points``).
    The diagram of two speeds alone is ``points=2``.

    Branches are followed by maximum mode-shape correlation (MAC) between neighbouring
    speeds, so a forward and a backward branch keep their identity where they cross.
    Branch j is "mode j + 1" wherever a mode number is shown (see :class:`Campbell`).

    Examples
    --------
    >>> import numpy as np, rotorcas as rc
    >>> rotor = rc.Rotor()
    >>> rotor.shaft(np.linspace(0.0, 0.6, 7), diameter=0.02)
    >>> rotor.disk(0.3, mass=10.0, Ip=0.1, Id=0.05)
    >>> rotor.support(0.0, "pinned"); rotor.support(0.6, "pinned")
    >>> camp = rc.campbell(rotor, np.linspace(0.0, 1000.0, 11), n_modes=2)
    >>> camp.frequencies.shape, camp.instability_onset
    ((11, 2), ())
    >>> rc.campbell(rotor, (0.0, 1000.0), n_modes=2, points=6).speeds
    array([   0.,  200.,  400.,  600.,  800., 1000.])
    """
    speeds = campbell_speeds(speeds, points, units)
    for s in speeds:
        nonnegative("campbell speed", s)
    order = finite("order", order)
    return trace_campbell(rotor, speeds, n_modes, order, refine=True)


def trace_campbell(rotor: Rotor, speeds: np.ndarray, n_modes: int, order: float,
                   refine: bool, stats: dict[str, int] | None = None) -> Campbell:
    """:func:`campbell` on validated speeds, choosing how roots between them are found.

    Parameters
    ----------
    rotor : Rotor
        The rotor.
    speeds : numpy.ndarray
        At least 2 increasing speeds, rad/s, >= 0 (not checked here).
    n_modes : int
        Branches tracked.
    order : float
        The excitation order of the critical speeds (finite, not checked here).
    refine : bool
        True (what :func:`campbell` does): a root between grid speeds by inverse iteration
        from the branch's known roots, the full decomposition only where that is refused.
        False: the full decomposition at every speed the root finder visits (the reference
        the inverse iteration is tested against).
    stats : dict, optional
        Receives ``"iterated"``, the roots between grid speeds found by inverse iteration,
        and ``"fallbacks"``, those found by the full decomposition after all (both 0 with
        ``refine=False``).

    Returns
    -------
    Campbell
        The diagram; its grid (frequencies, damping, whirl) does not depend on ``refine``.
    """
    pool = 2 * n_modes + 4
    freqs, zetas, ratios, logdec, stable, lams, vecs = [], [], [], [], [], [], []
    prev = None
    for s in speeds:
        m, vec = _grid_modes(rotor, s, pool)
        if prev is None:
            idx = np.arange(min(n_modes, m.frequencies.size))
        else:
            cost = -_mac(prev, m.shapes)
            _, idx = linear_sum_assignment(cost)
        if idx.size < n_modes:
            raise ModelError(f"the rotor has only {idx.size} oscillatory modes; ask fewer")
        prev = m.shapes[idx]
        freqs.append(m.frequencies[idx])
        zetas.append(m.damping_ratios[idx])
        ratios.append(m.whirl_ratio[idx])
        logdec.append(m.log_decrements[idx])
        stable.append(m.stable)
        lams.append((m.eigenvalues[idx], m.eigenvalues))
        vecs.append(vec[:, idx])
    F = np.array(freqs)
    Zt = np.array(zetas)
    R = np.array(ratios)
    whirl = np.where(R >= 0, "forward", "backward")
    branch = _BranchPicker(rotor, speeds, F, whirl, pool, lams if refine else None, vecs)
    crit = _critical_speeds(branch, order)
    onset = _onsets(branch, Zt)
    if stats is not None:
        stats.update(iterated=branch.iterated, fallbacks=branch.fallbacks)
    return Campbell(speeds, F, Zt, whirl, R, tuple(crit), np.array(logdec), tuple(onset),
                    tuple(stable))


#: from this many reduced DOFs the Campbell grid takes its modes from shift-invert Arnoldi
#: and its verdict from :func:`~rotorcas.eigen.certify.faster_roots_cannot_grow` (below,
#: one dense decomposition costs less than Arnoldi)
ARNOLDI_FROM = 64


def _grid_modes(rotor: Rotor, speed: float, pool: int) -> tuple[Modes, np.ndarray]:
    """The lowest ``pool`` modes at a grid speed, with the verdict on every eigenvalue:
    from :data:`ARNOLDI_FROM` reduced DOFs by Arnoldi and the proof that the roots it did
    not find cannot grow; where that proof fails on a model below :data:`SPARSE_FROM` DOFs,
    from the full decomposition after all (above, the verdict is then None, as
    :func:`~rotorcas.modal` gives it)."""
    eq = film_equilibrium(rotor, speed)
    # one spare pair: the pool already holds more than twice the tracked modes
    m, vec = _modal_vectors(rotor, speed, eq, pool, ARNOLDI_FROM, spare_pairs=1)
    if m.stable is None and vec.shape[0] < SPARSE_FROM:
        m, vec = _modal_vectors(rotor, speed, eq, pool, SPARSE_FROM)
    return m, vec


def _damping(lam: complex) -> float:
    return float(-lam.real / abs(lam))


def _log_decrement(lam: complex) -> float:
    return float(-2 * np.pi * lam.real / lam.imag)


class _BranchPicker:
    """The root of branch j at any speed between two grid points.

    Found by inverse iteration on the quadratic eigenproblem at that speed, started from the
    branch's roots already known nearest that speed (its grid roots, then those the root
    finder has visited) and the nearest one's vector; accepted when it converges near the
    line between the branch's grid roots (closer than half the distance to any other root
    of the pool at either grid point) with the branch's whirl sense.  At a grid speed the
    grid's root itself.  Otherwise, or with ``lams`` None, as before: the full lowest modes
    at that speed, and of those of the branch's whirl the one whose frequency is closest to
    the interpolated frequency."""

    def __init__(self, rotor: Rotor, speeds: np.ndarray, F: np.ndarray, whirl: np.ndarray,
                 pool: int, lams: list[tuple[np.ndarray, np.ndarray]] | None,
                 vecs: list[np.ndarray]) -> None:
        self.rotor, self.speeds, self.F, self.whirl, self.pool = rotor, speeds, F, whirl, pool
        self.lams, self.vecs = lams, vecs
        self._cache: dict[float, Modes] = {}
        self._roots: dict[tuple[float, int], complex] = {}
        self._known: dict[tuple[int, int, int], list[tuple[float, complex, np.ndarray]]] = {}
        self.iterated = self.fallbacks = 0  # roots by inverse iteration, and not accepted

    def modes(self, s: float) -> Modes:
        if s not in self._cache:  # frequencies and damping only: no stability verdict
            self._cache[s] = lowest_modes(self.rotor, s, self.pool)
        return self._cache[s]

    def root(self, i: int, j: int, s: float, i2: int | None = None) -> complex:
        """The root of branch j at speed s between grid points i and i2 (default i + 1)."""
        key = (float(s), j)
        if key not in self._roots:
            b = i + 1 if i2 is None else i2
            lam = None
            if self.lams is not None:
                lam = self._grid_root(self.lams, i, j, s, b)
                if lam is None:
                    lam = self._iterate(self.lams, i, j, s, b)
                    self.iterated += lam is not None
                    self.fallbacks += lam is None
            if lam is None:
                m, k = self._closest(i, j, s, b)
                lam = complex(m.eigenvalues[k])
            self._roots[key] = lam
        return self._roots[key]

    def _grid_root(self, lams: list[tuple[np.ndarray, np.ndarray]], i: int, j: int,
                   s: float, b: int) -> complex | None:
        """At a grid speed the grid's own root (of the full decomposition there)."""
        for g in (i, b):
            if s == self.speeds[g]:
                return complex(lams[g][0][j])
        return None

    def _iterate(self, lams: list[tuple[np.ndarray, np.ndarray]], i: int, j: int, s: float,
                 b: int) -> complex | None:
        (li, pool_i), (lb, pool_b) = lams[i], lams[b]
        sp = self.speeds
        t = (s - sp[i]) / (sp[b] - sp[i])
        line = li[j] + (lb[j] - li[j]) * t
        # start from the two roots of the branch already known nearest s (the grid's, then
        # those Brent's method has visited, ever closer to s): a better start, fewer steps
        known = self._known.setdefault((i, j, b), [(sp[i], li[j], self.vecs[i][:, j]),
                                                   (sp[b], lb[j], self.vecs[b][:, j])])
        (s0, l0, v0), (s1, l1, _) = sorted(known, key=lambda p: abs(p[0] - s))[:2]
        guess = l0 + (l1 - l0) * (s - s0) / (s1 - s0)
        model, M, D, K, T = linear_system(self.rotor, s, film_equilibrium(self.rotor, s))
        found = refine_root(M, D, K, guess, v0, linear_band(model))
        if found is None:
            return None
        lam, v = found
        # the branch's root: near the line between its grid roots, well inside the gap to
        # every other root there, with its whirl sense
        gap = min(_gap(pool_i, li[j]), _gap(pool_b, lb[j]))
        if not abs(lam - line) < 0.5 * gap or lam.imag <= 0:
            return None
        shape = np.asarray(T @ v)
        Y, Z = shape[0::4], shape[1::4]
        forward = bool(np.sum(2 * np.imag(Y * np.conj(Z))) >= 0)
        if forward != (str(self.whirl[i, j]) == "forward"):
            return None
        known.append((s, lam, v))
        return lam

    def _closest(self, i: int, j: int, s: float, b: int) -> tuple[Modes, int]:
        m = self.modes(s)
        sp, F = self.speeds, self.F
        guess = F[i, j] + (F[b, j] - F[i, j]) * (s - sp[i]) / (sp[b] - sp[i])
        sense = str(self.whirl[i, j])
        cand = [k for k, w in enumerate(m.whirl) if w == sense] or list(range(len(m.whirl)))
        return m, min(cand, key=lambda k: abs(m.frequencies[k] - guess))

    def refine(self, i: int, j: int, value: Callable[[complex, float], float],
               i2: int | None = None) -> float:
        """The root of ``value`` on branch j between grid points i and i2 (default i + 1)."""
        b = i + 1 if i2 is None else i2

        def f(s: float) -> float:
            return value(self.root(i, j, s, b), s)

        return float(brentq(f, self.speeds[i], self.speeds[b], xtol=1e-12, rtol=1e-13))


def _gap(pool: np.ndarray, lam: complex) -> float:
    """Distance from ``lam`` to the nearest other root of the pool (inf if none)."""
    d = np.abs(pool - lam)
    d = d[d > 0]
    return float(d.min()) if d.size else np.inf


def _crossings(g: np.ndarray) -> np.ndarray:
    return np.flatnonzero(np.sign(g[:-1]) * np.sign(g[1:]) < 0)


def _critical_speeds(branch: _BranchPicker, order: float) -> list[CriticalSpeed]:
    out = []
    sp, F = branch.speeds, branch.F
    g = F - order * sp[:, None]
    for j in range(F.shape[1]):
        for i in _crossings(g[:, j]):
            s = branch.refine(i, j, lambda lam, s: float(lam.imag - order * s))
            lam = branch.root(i, j, s)
            out.append(CriticalSpeed(s, j, str(branch.whirl[i, j]), order, order * s,
                                     _log_decrement(lam)))
    return sorted(out, key=lambda c: c.speed)


def _onsets(branch: _BranchPicker, zeta: np.ndarray) -> list[InstabilityOnset]:
    """Sign changes of each branch's damping ratio beyond round-off (|zeta| > 1e-9 on both
    sides: an undamped rotor's ratios scatter around zero and cross nothing)."""
    out = []
    for j in range(zeta.shape[1]):
        sign = np.where(zeta[:, j] > STABILITY_TOL, 1, np.where(zeta[:, j] < -STABILITY_TOL,
                                                                 -1, 0))
        nz = np.flatnonzero(sign)
        for a, b in itertools.pairwise(nz):
            if sign[a] == sign[b]:
                continue
            s = branch.refine(int(a), j, lambda lam, s: _damping(lam), int(b))
            lam = branch.root(int(a), j, s, int(b))
            out.append(InstabilityOnset(s, j, str(branch.whirl[a, j]), float(lam.imag),
                                        gains=bool(sign[a] < 0)))
    return sorted(out, key=lambda c: c.speed)


class CampbellPresenter(Presenter):
    """Critical speeds; the tracked frequencies as the table and the diagram."""

    name = "campbell"

    def summary(self, c: Campbell) -> dict[str, Any]:
        return to_plain({"critical_speeds_rad_s": [x.speed for x in c.critical_speeds],
                "critical_whirl": [x.whirl for x in c.critical_speeds],
                "critical_speeds": [
                    {"speed_rad_s": x.speed, "speed_rpm": from_rad_s(x.speed, "rpm"),
                     "mode": x.number, "whirl": x.whirl, "order": x.order,
                     "log_decrement": x.log_decrement} for x in c.critical_speeds],
                "instability_onset": [
                    {"speed_rad_s": o.speed, "speed_rpm": from_rad_s(o.speed, "rpm"),
                     "mode": o.number, "whirl": o.whirl, "frequency_rad_s": o.frequency,
                     "becomes": "stable" if o.gains else "unstable"}
                    for o in c.instability_onset],
                "stable": list(c.stable)})

    def table(self, c: Campbell) -> dict[str, np.ndarray]:
        out = {"speed_rad_s": c.speeds}
        for j in range(c.frequencies.shape[1]):
            out[f"mode{j + 1}_rad_s"] = c.frequencies[:, j]
        return out

    def arrays(self, c: Campbell) -> dict[str, np.ndarray]:
        return {"speeds": c.speeds, "frequencies": c.frequencies}

    def figures(self, c: Campbell, **kw: Any) -> dict[str, Any]:
        from ..plot import campbell_figure

        return {"campbell": campbell_figure(c, **kw)}


register_presenter(Campbell, CampbellPresenter())
