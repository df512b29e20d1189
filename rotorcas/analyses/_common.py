"""Helpers the analyses share: speed grids and the printed harmonics."""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

import numpy as np

from ._base import OptionError

__all__ = ["check_speed_grid", "harmonic_lines", "speed_grid"]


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
    """The printed harmonics, one line per station."""
    return [f"  x={r['x_m']:g} m  Y 1X..3X = " + "  ".join(f"{1e6 * a:.4g}"
                                                          for a in r["amplitude_y_m"]) + " um"
            for r in rows]
