"""``[hopf]``: the balanced rotor's whirl onset as a Hopf point with its criticality
(``rc.hopf``); the result presents itself (:class:`rotorcas.eigen.hopf.HopfPresenter`)."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

from ..eigen.campbell import DEFAULT_POINTS
from ..eigen.hopf import HopfPoint, hopf
from ..units import from_rad_s
from ._base import SPEED, Analysis, Context, Options, figure_units_option, option
from ._common import check_speed_grid

__all__ = ["ANALYSIS", "HopfOptions"]


@dataclass(frozen=True)
class HopfOptions(Options):
    """Options of ``[hopf]`` / ``rotorcas hopf``: the speeds a Campbell diagram scans for
    the first onset, from which Newton on the defining system starts."""

    speeds: tuple[float, ...] = option(help="speeds scanned for the onset: [first, last] (with "
                                       "points) or the grid itself", unit="rad/s", ge=0,
                                       **SPEED, min_len=2, increasing=True)
    points: int | None = option(None, help="this many speeds evenly from the first to the last "
                                f"(default {DEFAULT_POINTS} when two speeds are given)",
                                ge=2, le=100_000)
    tol: float = option(1e-11, help="Newton tolerance on the defining system (relative)",
                        gt=0, lt=1e-3)
    frequency_units: str | None = figure_units_option()

    def check(self) -> None:
        check_speed_grid(self.speeds, self.points)


def run(ctx: Context, opts: HopfOptions) -> HopfPoint:
    ctx.options["hopf"] = opts
    return hopf(ctx.rotor, speeds=opts.speeds, points=opts.points, tol=opts.tol)


def echo(h: HopfPoint, s: dict[str, Any]) -> list[str]:
    lines = [f"hopf: whirl onset at {h.speed:.6g} rad/s ({from_rad_s(h.speed, 'rpm'):.0f} "
             f"rpm), whirl ratio {h.whirl_frequency_ratio:.4f} ({h.whirl}), {h.kind} "
             f"(l1 = {h.lyapunov:.4g} 1/m^2)"]
    if h.cycle_side is not None:
        near = h.speed * (1.005 if h.cycle_side == "above" else 0.995)
        rho = 1e6 * float(h.amplitude(near)[h.reference_journal])
        what = ("a stable whirl grows from the onset" if h.cycle_side == "above" else
                "an unstable whirl exists below the onset: a large enough disturbance whirls "
                "there already (hysteresis)")
        lines.append(f"  {what}; 0.5 % {h.cycle_side} it its semi-major axis at x = "
                     f"{h.journal_x[h.reference_journal]:g} m is {rho:.3g} um (normal form)")
    if h.others_stable is False:
        lines.append("  another mode is already unstable at this speed: this is not where the "
                     "equilibrium first loses its stability")
    return lines


ANALYSIS = Analysis("hopf", HopfOptions, hopf, run,
                    help="whirl onset as a Hopf point, supercritical or subcritical",
                    echo=echo, figure_kw=lambda ctx: ctx.figure_units("hopf"))
