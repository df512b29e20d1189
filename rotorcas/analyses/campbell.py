"""``[campbell]``: modal frequencies over speed (``rc.campbell``); the result presents itself
(:class:`rotorcas.eigen.campbell.CampbellPresenter`)."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

from ..eigen.campbell import DEFAULT_POINTS, Campbell, campbell, campbell_speeds
from ._base import SPEED, Analysis, Context, Options, figure_units_option, option
from ._common import check_speed_grid

__all__ = ["ANALYSIS", "CampbellOptions"]


@dataclass(frozen=True)
class CampbellOptions(Options):
    """Options of ``[campbell]`` / ``rotorcas campbell``.

    ``speeds = [first, last]`` is an even grid of ``points`` speeds (default
    :data:`~rotorcas.eigen.campbell.DEFAULT_POINTS`), as ``rc.campbell(rotor, (first, last))``
    reads it; more than two speeds are the grid itself."""

    speeds: tuple[float, ...] = option(help="spin speeds: [first, last] (with points) or the "
                                       "grid itself (more than two)", unit="rad/s", ge=0,
                                       **SPEED, min_len=2, increasing=True)
    points: int | None = option(None, help="this many speeds evenly from the first to the last "
                                f"(default {DEFAULT_POINTS} when two speeds are given)",
                                ge=2, le=100_000)
    n_modes: int = option(8, help="branches tracked", ge=1, le=1000)
    order: float = option(1.0, help="critical speeds where frequency = order x speed", gt=0,
                          le=100)
    frequency_units: str | None = figure_units_option("axes of the figure")

    def grid(self) -> np.ndarray:
        """The speeds the diagram is computed at, rad/s."""
        return campbell_speeds(self.speeds, self.points)

    def check(self) -> None:
        check_speed_grid(self.speeds, self.points)


def run(ctx: Context, opts: CampbellOptions) -> Campbell:
    ctx.options["campbell"] = opts
    return campbell(ctx.rotor, opts.speeds, n_modes=opts.n_modes, order=opts.order,
                    points=opts.points)


def echo(c: Campbell, summary: dict[str, Any]) -> list[str]:
    # mode numbers are 1-based, as summary.json, campbell.csv and the figure give them
    lines = ["campbell: critical speeds " + ", ".join(
        f"{x['speed_rad_s']:.1f} (mode {x['mode']} {x['whirl']}"
        + (f", log dec {x['log_decrement']:.3g}" if x["log_decrement"] is not None else "")
        + ")" for x in summary["critical_speeds"])]
    for o in summary["instability_onset"]:
        lines.append(f"  mode {o['mode']} ({o['whirl']}) becomes {o['becomes']} at "
                     f"{o['speed_rad_s']:.2f} rad/s ({o['speed_rpm']:.0f} rpm)")
    return lines


ANALYSIS = Analysis("campbell", CampbellOptions, campbell, run,
                    help="Campbell diagram with stability and critical speeds", echo=echo,
                    figure_kw=lambda ctx: ctx.figure_units("campbell"))
