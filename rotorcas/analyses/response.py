"""``[response]``: the unbalance response over speed (``rc.unbalance_response``).

The result (:class:`rotorcas.response.UnbalanceResponse`) writes itself: ``response.json``
(the summary with the API 684 table), the tidy ``response.csv`` (one row per speed and probe,
amplitude and phase lag with their units in the column names), ``response.npz`` and the
figures (Bode, polar, deflected shape, API 684 table): it defines the methods of the
:class:`~rotorcas.results.Result` contract itself, so ``resp.save(dir)`` is what ``rotorcas
run`` writes and no presenter is needed.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from ..dynamics import NONLINEARITIES
from ..errors import ModelError
from ..probes import AXES
from ..response import UnbalanceResponse, unbalance_response
from ..response.result import AMPLITUDE_KINDS, parse_probes
from ._base import (
    SPEED,
    Analysis,
    Context,
    OptionError,
    Options,
    figure_units_option,
    option,
)
from ._common import check_speed_grid, speed_grid

__all__ = ["ANALYSIS", "ResponseOptions", "parse_probe_table"]


def _number(key: str, v: Any) -> float:
    if isinstance(v, bool) or not isinstance(v, int | float) or not math.isfinite(v):
        raise OptionError("probes", f"{key} must be a finite number, got {v!r}")
    return float(v)


def parse_probe_table(value: Any) -> tuple[tuple[Any, ...], ...] | None:
    """The ``probes`` key: ``[[x, angle_rad], [x, "major"], [x, angle_rad, "name"]]`` or
    tables ``{x = 0.2, angle_deg = 90, name = "Z"}`` (``angle`` in rad, or "major" /
    "minor"), as (x, angle, name) tuples.  The stations are checked against the rotor when
    the analysis runs."""
    if value is None:
        return None
    if isinstance(value, str | bytes) or not isinstance(value, Sequence) or not value:
        raise OptionError("probes", "must be a non-empty list of [x, angle_rad], "
                          f"[x, \"major\"] or {{x, angle_deg, name}} tables, got {value!r}")
    out = []
    for i, p in enumerate(value):
        at = f"probes[{i}]"
        if isinstance(p, Mapping):
            unknown = sorted(set(p) - {"x", "angle", "angle_deg", "name"})
            if unknown or "x" not in p or ("angle" in p and "angle_deg" in p):
                raise OptionError("probes", f"{at}: expected keys x and one of angle (rad), "
                                  f"angle_deg, with an optional name; got {sorted(p)}")
            x = _number(f"{at}.x", p["x"])
            a = p.get("angle", p.get("angle_deg", 0.0))
            if not (isinstance(a, str) and a in AXES):
                a = _number(f"{at}.angle", a)
                if "angle_deg" in p:
                    a = math.radians(a)
            name = p.get("name", "")
        elif (isinstance(p, Sequence) and not isinstance(p, str | bytes)
              and len(p) in (2, 3)):
            x = _number(f"{at} x", p[0])
            a = p[1] if isinstance(p[1], str) and p[1] in AXES else _number(f"{at} angle", p[1])
            name = p[2] if len(p) == 3 else ""
        else:
            raise OptionError("probes", f"{at}={p!r}: give [x, angle_rad], [x, \"major\" | "
                              "\"minor\"], [x, angle_rad, name] or {x, angle_deg, name}")
        if not isinstance(name, str):
            raise OptionError("probes", f"{at}: name must be a string, got {name!r}")
        out.append((x, a, name))
    return tuple(out)


@dataclass(frozen=True)
class ResponseOptions(Options):
    """Options of ``[response]`` / ``rotorcas response``.

    ``speeds`` (or ``speeds_rpm`` / ``speeds_hz``) lists the speeds, or with ``points`` gives
    the first and the last of an even grid; ``operating_range`` (or ``operating_range_rpm``
    ...) is [min, max] for the API 684 separation margins.
    """

    speeds: tuple[float, ...] = option(help="spin speeds (with points: the first and last)",
                                       unit="rad/s", ge=0, **SPEED, min_len=2,
                                       increasing=True)
    points: int | None = option(None, help="this many speeds evenly from the first to the last",
                                ge=3)
    probes: tuple[Any, ...] | None = option(
        None, help="[[x, angle_rad] | [x, \"major\"] | {x, angle_deg, name}] (default: Y and "
        "Z at every disk and bearing)", unit="m, rad", parse=parse_probe_table, cli=False)
    operating_range: tuple[float, ...] | None = option(
        None, help="operating speed range [min, max] for the API 684 margins", unit="rad/s",
        gt=0, **SPEED, min_len=2, max_len=2)
    amplitude: str = option("0-pk", help="zero-to-peak or peak-to-peak amplitudes",
                            choices=AMPLITUDE_KINDS)
    nonlinearity: str = option("linear", help="linear: the receptance at each speed; "
                               "otherwise the 1X of the continued periodic orbit",
                               choices=NONLINEARITIES)
    refine: bool = option(True, help="linear response: also solve around each peak (kept "
                          "apart from the speeds asked for: smooth polar and Bode curves)")
    shape_speed: float | None = option(None, help="speed of the deflected-shape figure "
                                       "(default: the first response peak)", unit="rad/s",
                                       ge=0, **SPEED)
    frequency_units: str | None = figure_units_option("speed axis of the figures")

    def grid(self) -> np.ndarray:
        """The speeds the response is computed at, rad/s."""
        return speed_grid(self.speeds, self.points)

    def check(self) -> None:
        check_speed_grid(self.speeds, self.points)
        r = self.operating_range
        if r is not None and r[0] > r[1]:
            raise OptionError("operating_range", f"must be [min, max] with min <= max, got "
                              f"{list(r)}")


def run(ctx: Context, opts: ResponseOptions) -> UnbalanceResponse:
    ctx.options["response"] = opts
    rotor = ctx.rotor
    probes = None
    if opts.probes is not None:
        try:
            # a list: parse_probes reads a tuple of two as one (x, angle) probe
            probes = list(parse_probes([tuple(p) for p in opts.probes], rotor.model,
                                       [d.x for d in rotor.disks]))
        except ModelError as exc:
            file = ctx.problem.path if ctx.problem.path is not None else "<problem>"
            raise ModelError(f"{file}: [response] key 'probes': {exc}") from None
    rng = opts.operating_range
    return unbalance_response(rotor, opts.grid(), probes=probes, nonlinearity=opts.nonlinearity,
                              amplitude=opts.amplitude,
                              operating_range=(rng[0], rng[1]) if rng is not None else None,
                              refine=opts.refine)


def figure_kw(ctx: Context) -> dict[str, Any]:
    opts = ctx.options.get("response")
    if opts is None:
        return {}
    kw: dict[str, Any] = ctx.figure_units("response")
    if opts.shape_speed is not None:
        kw["speed"] = opts.shape_speed
    kw["rotor"] = ctx.rotor  # the deflected shape draws its disks and springs
    return kw


def echo(r: UnbalanceResponse, s: dict[str, Any]) -> list[str]:
    lines = [f"response ({r.nonlinearity}, {r.amplitude_kind}): {r.speeds.size} speeds "
             f"{r.speeds.min():.4g}-{r.speeds.max():.4g} rad/s, {len(r.probes)} probes"]
    # one line per mode (the API 684 figure's rows), not one per probe that shows it,
    # numbered in speed order ("critical 1"), not as the Campbell branches ("mode 3")
    for row in s["api684_modes"]:
        sm = row["actual_separation_margin_percent"]
        req = row["required_separation_margin_percent"]
        met = "" if row["margin_ok"] is None else (" met" if row["margin_ok"] else " NOT met")
        n = len(row["probes"])
        lines.append(f"  critical {row['critical']}: peak {row['critical_speed_rad_s']:.1f} rad/s "
                     f"({row['critical_speed_rpm']:.0f} rpm) at {row['governing_probe']}"
                     + (f" (governing, of {n} probes)" if n > 1 else "") + ": "
                     + (f"AF={af:.3g}" if (af := row["amplification_factor"]) is not None
                        else "AF n/a (a half-power point outside the speeds)")
                     + (f", margin {sm:.1f} % (required {req:.1f} %){met}" if sm is not None
                        and req is not None else ""))
    for b in s.get("bifurcations", []):
        lines.append(f"  {b['kind']} at {b['speed_rad_s']:.2f} rad/s")
    if "unstable_speed_range_rad_s" in s:
        lo, hi = s["unstable_speed_range_rad_s"]
        lines.append(f"  WARNING: the periodic orbit is unstable at speeds in {lo:.4g}-{hi:.4g} "
                     "rad/s: the response there is not what the machine does (see the "
                     "'stable' column)")
    return lines


ANALYSIS = Analysis("response", ResponseOptions, unbalance_response, run,
                    help="unbalance response: Bode, polar, deflected shape, API 684 margins",
                    echo=echo, figure_kw=figure_kw)
