"""``[sweep]``: a grid of speeds x misalignments (``rc.sweep``); the table presents itself
(:class:`rotorcas.sweeps.SweepPresenter`).

A sweep with points that failed (rows with NaN and a reason) is saved and is "partial": its
summary says how many points failed and why, and ``rotorcas`` exits 4 after the other
analyses.  A sweep in which every point failed is a solver failure (exit 3), saved too.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

from ..dynamics import NONLINEARITIES
from ..sweeps import ANALYSES, SweepTable, sweep
from ._base import SPEED, Analysis, Context, Options, option

__all__ = ["ANALYSIS", "SweepOptions"]


@dataclass(frozen=True)
class SweepOptions(Options):
    """Options of ``[sweep]`` / ``rotorcas sweep``."""

    speeds: tuple[float, ...] = option(help="spin speeds", unit="rad/s", gt=0, **SPEED,
                                       min_len=1)
    misalignments: tuple[float, ...] | None = option(
        None, help="parallel Y offsets of the coupling (default: the rotor's own)", unit="m",
        ge=-1.0, le=1.0)
    analysis: str = option("static", help="journal positions or periodic-orbit harmonics",
                           choices=ANALYSES)
    nonlinearity: str = option("film", help="periodic: bearing model", choices=NONLINEARITIES)
    x: float | None = option(None, help="periodic: station of the harmonics (default: the "
                             "journals)", unit="m")
    coupling: int = option(0, help="the coupling misaligned (axial order)", ge=0, le=10_000)
    harmonics: int = option(3, help="periodic: 1X..nX", ge=1, le=1000)
    executor: str = option("process", help="a local process pool or this process",
                           choices=("process", "serial"))
    timeout: float | None = option(None, help="seconds a point may take before it fails "
                                   "(default: no limit)", unit="s", gt=0)


def run(ctx: Context, opts: SweepOptions) -> SweepTable:
    kw = opts.kwargs()
    speeds = kw.pop("speeds")
    kw["executor"] = None if kw["executor"] == "process" else "serial"
    if kw["misalignments"] is not None:
        kw["misalignments"] = list(kw["misalignments"])
    return sweep(ctx.problem, list(speeds), progress=ctx.bar("sweep"), **kw)


def echo(tab: SweepTable, s: dict[str, Any]) -> list[str]:
    lines = [f"sweep ({tab.analysis}): {tab.n_rows} rows -> sweep.csv"]
    for f in tab.failures[:5]:
        lines.append(f"  failed at {f['speed_rad_s']:g} rad/s, {f['misalignment_m']:g} m: "
                     f"{f['reason']}")
    if len(tab.failures) > 5:
        lines.append(f"  ... and {len(tab.failures) - 5} more (the reason column of sweep.csv)")
    return lines


def partial(tab: SweepTable) -> str | None:
    """Some points failed: the others are an answer, the failed ones rows with a reason."""
    n = len(tab.failures)
    if not n or n == tab.n_points:
        return None
    return (f"{n} of {tab.n_points} sweep points failed; their rows in sweep.csv hold NaN "
            "and the reason")


def incomplete(tab: SweepTable, opts: SweepOptions) -> str | None:
    """No point converged: nothing of the sweep is an answer."""
    fails = tab.failures
    if not fails or len(fails) < tab.n_points:
        return None
    return (f"every one of the {tab.n_points} sweep points failed (the reasons are in "
            f"sweep.csv); the first, at {fails[0]['speed_rad_s']:g} rad/s and "
            f"{fails[0]['misalignment_m']:g} m: {fails[0]['reason']}")


ANALYSIS = Analysis("sweep", SweepOptions, sweep, run,
                    help="grid of speeds x misalignments on a process pool", echo=echo,
                    partial=partial, incomplete=incomplete)
