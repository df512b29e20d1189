"""The result of a time integration."""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

import numpy as np

from ..post import Harmonics, harmonics_from_samples
from ..results import Result
from .system import DynamicSystem

__all__ = ["Simulation"]


@dataclass(frozen=True, repr=False)
class Simulation(Result):
    """A transient of eq. 28 from an initial condition.

    Attributes
    ----------
    t : ndarray (n_t,)
        Time, s (t = 0 at the start; the unbalance phase is measured at t = 0).
    q, qdot : ndarray (n_t, n)
        Reduced dynamic coordinates and their rates.
    system : DynamicSystem
        The equation of motion that was integrated.
    method : str
        "newmark", "cvodes", "idas" or "rk4".
    completed : bool
        False if the run was stopped early (Ctrl-C or a progress callback returning False).
    revolutions : int
        Whole revolutions used by :meth:`harmonics` and :attr:`steady` by default.
    steady : bool
        True when the harmonics 1X..3X of every journal and unbalance station changed, between
        the last ``revolutions`` revolutions and the ``revolutions`` before them, by less than
        ``steady_tol`` of themselves, floored at 1e-3 of the 1X amplitude so that a vanishing
        harmonic does not count (a harmonic below a thousandth of 1X at some station is
        therefore only checked to that floor there).
    steady_change : float
        That largest relative change.
    newton_iterations : ndarray or None
        Newmark only: Newton iterations each step needed (corrections above tolerance + 1).
    stats : dict
        Solver statistics.
    info : dict
        How the run started: ``info["x0"]`` says which start (and, for a linear start whose
        orbit leaves a bore, by how much it was scaled into the bores: ``x0_scale``; the
        largest eccentricity of the linear orbit ``x0_eccentricity``).
    """

    t: np.ndarray
    q: np.ndarray
    qdot: np.ndarray
    system: DynamicSystem
    method: str
    completed: bool
    revolutions: int
    steady: bool
    steady_change: float
    newton_iterations: np.ndarray | None = None
    stats: dict[str, Any] = field(default_factory=dict)
    info: dict[str, Any] = field(default_factory=dict)

    @property
    def speed(self) -> float:
        """Spin speed, rad/s."""
        return self.system.speed

    def _rows(self, x: float) -> tuple[np.ndarray, np.ndarray]:
        return self.system.station_rows(x)

    def displacement(self, x: float, total: bool = False) -> np.ndarray:
        """(n_t, 2) Y and Z displacement at station ``x``: dynamic part, or static + dynamic."""
        rows, d0 = self._rows(x)
        d = self.q @ rows.T
        return d + d0 if total else d

    def velocity(self, x: float) -> np.ndarray:
        """(n_t, 2) Y and Z velocity at station ``x``."""
        rows, _ = self._rows(x)
        return self.qdot @ rows.T

    def orbit(self, x: float, revolutions: int | None = None, total: bool = False) -> np.ndarray:
        """The last ``revolutions`` (default :attr:`revolutions`) of the displacement."""
        T = 2 * np.pi / self.speed
        keep = self.t >= self.t[-1] - (revolutions or self.revolutions) * T * (1 + 1e-9)
        return self.displacement(x, total)[keep]

    def resampled(self, x: float, revolutions: int | None = None,
                  samples_per_revolution: int = 128) -> tuple[np.ndarray, np.ndarray]:
        """The last whole revolutions of the displacement at ``x`` on a uniform grid of an
        exact number of samples per revolution (cubic Hermite interpolation of the steps,
        fourth-order accurate): ``(t, d)`` with d (m, 2), ready for an FFT without leakage."""
        from scipy.interpolate import CubicHermiteSpline

        revs = revolutions or self.revolutions
        span = revs * 2 * np.pi / self.speed
        m = revs * samples_per_revolution
        t = self.t[-1] - span + span * np.arange(m) / m
        spline = CubicHermiteSpline(self.t, self.displacement(x), self.velocity(x), axis=0)
        return t, spline(t)

    def harmonics(self, x: float, n: int = 5, revolutions: int | None = None) -> Harmonics:
        """Amplitude and phase of 1X..nX in Y and Z over the last whole revolutions."""
        return harmonics_from_samples(self.t, self.displacement(x), self.velocity(x),
                                      self.speed, n, revolutions or self.revolutions)
