"""Post-processing: harmonic amplitudes over whole revolutions, orbit metrics, and the
stations and rows in which the results report their harmonics."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np
from scipy.interpolate import CubicHermiteSpline

from .errors import ModelError

__all__ = ["Harmonics", "bearing_records", "ellipse_axes", "harmonic_rows",
           "harmonics_from_samples", "harmonics_of_signal", "stations"]


@dataclass(frozen=True)
class Harmonics:
    """Harmonics 1X..nX of a periodic (or settled) response at one station.

    The signal in each direction is ``mean + sum_k amplitude[k] cos(k Omega t + phase[k])``,
    with t the analysis's own time (t = 0 where the unbalance phase is measured).

    Attributes
    ----------
    orders : ndarray (n,)
        1..n (multiples of the spin speed; a subharmonic orbit uses fractional orders).
    frequency : ndarray (n,)
        rad/s.
    amplitude : ndarray (n, 2)
        Zero-to-peak amplitude in Y and Z, m.
    phase : ndarray (n, 2)
        rad.
    mean : ndarray (2,)
        The 0X part (the dynamic shift of the mean position), m.
    """

    orders: np.ndarray
    frequency: np.ndarray
    amplitude: np.ndarray
    phase: np.ndarray
    mean: np.ndarray

    @property
    def axes(self) -> np.ndarray:
        """(n, 2): the major and minor semi-axes of each harmonic's orbit ellipse, m
        (:func:`ellipse_axes`)."""
        return np.stack(ellipse_axes(self.amplitude[:, 0], self.amplitude[:, 1],
                                     self.phase[:, 0], self.phase[:, 1]), axis=-1)


def ellipse_axes(amplitude_y: Any, amplitude_z: Any, phase_y: Any, phase_z: Any
                 ) -> tuple[np.ndarray, np.ndarray]:
    """Major and minor semi-axes of the orbit ``(a_y cos(wt + phi_y), a_z cos(wt + phi_z))``.

    They are the singular values of ``[Re c, Im c]`` with ``c = (a_y e^{i phi_y},
    a_z e^{i phi_z})``: the square roots of the eigenvalues of ``Re(c c^H)``.  The major
    semi-axis is the largest displacement of the harmonic in any direction, the number to
    hold against a clearance or a vibration limit (the Y or Z amplitude alone can miss half
    of it).

    >>> [round(float(v), 12) for v in ellipse_axes(3.0, 3.0, 0.0, np.pi / 2)]  # a circle
    [3.0, 3.0]
    >>> [round(float(v), 12) for v in ellipse_axes(3.0, 4.0, 0.0, 0.0)]  # a line at 53 deg
    [5.0, 0.0]
    """
    ay, az = np.asarray(amplitude_y, float), np.asarray(amplitude_z, float)
    c = np.cos(np.asarray(phase_y, float) - np.asarray(phase_z, float))
    mean = 0.5 * (ay**2 + az**2)
    root = np.sqrt((0.5 * (ay**2 - az**2)) ** 2 + (ay * az * c) ** 2)
    return np.sqrt(mean + root), np.sqrt(np.maximum(mean - root, 0.0))


def harmonics_of_signal(coeffs: np.ndarray, speed: float, n: int, period_multiple: int = 1
                        ) -> Harmonics:
    """Build Harmonics from one-sided FFT coefficients c_m (m = 0.., rows; 2 columns) of a
    window of ``period_multiple`` x base revolutions: order k sits at bin k * period_multiple."""
    orders = np.arange(1, n + 1, dtype=float)
    bins = (orders * period_multiple).astype(int)
    if bins[-1] >= coeffs.shape[0]:
        raise ModelError(f"harmonic {n}X needs more samples per revolution")
    c = coeffs[bins]
    return Harmonics(orders=orders, frequency=orders * speed, amplitude=2 * np.abs(c),
                     phase=np.angle(c), mean=coeffs[0].real.copy())


def harmonics_from_samples(
    t: np.ndarray, y: np.ndarray, ydot: np.ndarray, speed: float, n: int, revolutions: int,
    samples_per_revolution: int = 128,
) -> Harmonics:
    """Harmonics of the last ``revolutions`` whole revolutions of a sampled response.

    The samples (any step) are resampled by cubic Hermite interpolation (values and
    derivatives, fourth-order accurate) onto a uniform grid of exactly ``revolutions`` periods,
    where the FFT has no leakage.
    """
    T = 2 * np.pi / speed
    span = revolutions * T
    if t[-1] - t[0] < span * (1 - 1e-12):
        raise ModelError(
            f"the run covers {(t[-1] - t[0]) / T:.2f} revolutions; harmonics over {revolutions} "
            "whole revolutions need a longer run or fewer revolutions"
        )
    m = revolutions * samples_per_revolution
    tg = t[-1] - span + span * np.arange(m) / m
    spline = CubicHermiteSpline(t, y, ydot, axis=0)
    yg = spline(tg)
    c = np.fft.rfft(yg, axis=0) / m
    # phases relative to t = 0 of the analysis, not to the window start
    k = np.arange(c.shape[0])
    c = c * np.exp(-1j * k[:, None] * (2 * np.pi / span) * tg[0])
    return harmonics_of_signal(c, speed, n, revolutions)


def bearing_records(model: Any) -> list[tuple[float, Any]]:
    """(x, film model) of every oil-film bearing of an assembled model, in axial order."""
    out = []
    for rec in model.bearings:
        x = getattr(rec, "x", None)
        brg = getattr(rec, "model", None)
        if x is None:  # a (node, x, model) record
            x, brg = rec[1], rec[2]
        out.append((float(x), brg))
    return out


def stations(model: Any) -> list[float]:
    """The journals and the unbalance stations, where the results report harmonics."""
    xs = [x for x, _ in bearing_records(model)]
    for rec in model.unbalances:
        node = getattr(rec, "node", None)
        node = rec[0] if node is None else node
        xs.append(float(model.x[node]))
    return sorted(set(xs))


def harmonic_rows(obj: Any, xs: list[float], n: int = 3) -> list[dict[str, Any]]:
    """1X..nX of ``obj.harmonics(x, n)`` at each station, as summary rows (zero-to-peak
    amplitudes)."""
    rows = []
    for x in xs:
        h = obj.harmonics(x, n)
        rows.append({"x_m": x, "amplitude_y_m": h.amplitude[:, 0].tolist(),
                     "amplitude_z_m": h.amplitude[:, 1].tolist(),
                     "major_semi_axis_m": h.axes[:, 0].tolist(),
                     "phase_y_rad": h.phase[:, 0].tolist(), "phase_z_rad": h.phase[:, 1].tolist(),
                     "mean_y_m": float(h.mean[0]), "mean_z_m": float(h.mean[1])})
    return rows
