"""Post-processing: harmonic amplitudes over whole revolutions, orbit metrics, and the
stations and rows in which the results report their harmonics."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np
from scipy.interpolate import CubicHermiteSpline

from .errors import ModelError

__all__ = ["Harmonics", "bearing_records", "harmonic_rows", "harmonics_from_samples",
           "harmonics_of_signal", "stations"]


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
                     "phase_y_rad": h.phase[:, 0].tolist(), "phase_z_rad": h.phase[:, 1].tolist(),
                     "mean_y_m": float(h.mean[0]), "mean_z_m": float(h.mean[1])})
    return rows
