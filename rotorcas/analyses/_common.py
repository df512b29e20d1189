"""Helpers the analyses share: speed grids, the printed harmonics and durations."""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

import numpy as np

from ._base import OptionError

__all__ = ["check_speed_grid", "duration", "harmonic_lines", "speed_grid"]


def speed_grid(speeds: Sequence[float], points: int | None) -> np.ndarray:
    """The speeds an analysis runs at, rad/s: ``speeds`` as given, or with ``points`` that
    many evenly from the first to the last."""
    if points is None:
        return np.asarray(speeds, dtype=float)
    return np.linspace(speeds[0], speeds[-1], points)


def check_speed_grid(speeds: Sequence[float], points: int | None) -> None:
    """``points`` goes with ``speeds = [first, last]`` only."""
    if points is not None and len(speeds) > 2:
        raise OptionError("points", "goes with speeds = [first, last] only, got "
                          f"{len(speeds)} speeds")


def harmonic_lines(rows: list[dict[str, Any]]) -> list[str]:
    """The printed harmonics, one line per station: the major semi-axis of each harmonic's
    orbit ellipse (its largest displacement in any direction), then its Y and Z amplitudes,
    all zero-to-peak."""
    def values(r: dict[str, Any], key: str) -> str:
        return " ".join(f"{1e6 * a:.4g}" for a in r[key])

    out = []
    for r in rows:
        n = len(r["amplitude_y_m"])
        orders = "..".join(dict.fromkeys(("1X", f"{n}X")))
        major = values(r, "major_semi_axis_m") if "major_semi_axis_m" in r else "n/a"
        out.append(f"  x={r['x_m']:g} m  {orders} 0-pk um: major {major} | "
                   f"Y {values(r, 'amplitude_y_m')} | Z {values(r, 'amplitude_z_m')}")
    return out


def duration(seconds: float) -> str:
    """A wall time as one reads it: three significant digits in ms below a second and in s
    below a minute, then minutes and seconds.

    >>> duration(0.0218), duration(0.77), duration(66.5242), duration(3725.0)
    ('21.8 ms', '770 ms', '1 min 6.5 s', '62 min 5 s')
    >>> duration(0.99996), duration(59.99), duration(119.97)
    ('1 s', '1 min 0 s', '2 min 0 s')
    """
    def digits(x: float) -> str:  # three significant digits, no exponent
        return f"{x:.0f}" if x >= 99.5 else f"{x:.3g}"

    if seconds * 1e3 < 999.5:
        return f"{digits(seconds * 1e3)} ms"
    if seconds < 59.95:
        return f"{digits(seconds)} s"
    minutes, rest = divmod(round(seconds, 1), 60.0)
    if rest < 9.95:
        return f"{minutes:.0f} min {rest:.2g} s" if rest >= 1 else f"{minutes:.0f} min 0 s"
    return f"{minutes:.0f} min {round(rest):.0f} s"
