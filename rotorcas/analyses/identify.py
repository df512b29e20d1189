"""``[identify]``: misalignment and unbalance from measured vibration (``rc.identify``).

``rotorcas identify PROBLEM.toml --data MEASUREMENTS.csv`` (or ``data = "m.csv"`` in the
``[identify]`` table, resolved against the problem file's folder).  The work is
:func:`rotorcas.identification.run_identify`'s; the result
(:class:`rotorcas.Identification`) writes itself (``identification_summary.json``,
``identification.csv`` with the estimates, standard errors and correlations,
``identification_residuals.csv`` and the figures): it defines the methods of the
:class:`~rotorcas.results.Result` contract itself.

``rotorcas run`` identifies only when the table names a data file; otherwise the section
of summary.json says it was skipped and why.
"""

from __future__ import annotations

import argparse
import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from ..errors import ModelError
from ..identification import Identification, identify, run_identify
from ..identification.solve import APPROACHES
from ..results import Presenter, Result, register_presenter
from ._base import Analysis, Context, OptionError, Options, option

__all__ = ["ANALYSIS", "IdentifyOptions", "Skipped"]

UNKNOWNS = ("misalignment", "unbalance", "viscosity")
OFFSETS = ("parallel_y", "parallel_z", "angular_y", "angular_z")


def _names(key: str, choices: tuple[str, ...]) -> Any:
    def parse(value: Any) -> tuple[str, ...]:
        if isinstance(value, str):
            value = [value]
        if not isinstance(value, Sequence) or not value or not all(
                isinstance(v, str) for v in value):
            raise OptionError(key, f"must be a non-empty list of {', '.join(map(repr, choices))}"
                              f", got {value!r}")
        bad = [v for v in value if v not in choices]
        if bad:
            raise OptionError(key, f"{bad[0]!r} is not one of {', '.join(map(repr, choices))}")
        return tuple(value)
    return parse


def _number_table(key: str, pair: bool) -> Any:
    def number(v: Any, at: str) -> float:
        if isinstance(v, bool) or not isinstance(v, int | float) or not math.isfinite(v):
            raise OptionError(key, f"{at}: must be a finite number, got {v!r}")
        return float(v)

    def parse(value: Any) -> tuple[tuple[str, Any], ...] | None:
        if value is None:
            return None
        if not isinstance(value, Mapping):
            form = "[lower, upper]" if pair else "value"
            raise OptionError(key, f"must be a table {{name = {form}}}, got {value!r}")
        out: list[tuple[str, Any]] = []
        for name, v in value.items():
            if pair:
                if (isinstance(v, str) or not isinstance(v, Sequence) or len(v) != 2):
                    raise OptionError(key, f"{name}: must be [lower, upper], got {v!r}")
                lo, hi = number(v[0], name), number(v[1], name)
                if not lo < hi:
                    raise OptionError(key, f"{name}: lower must be below upper, got {list(v)}")
                out.append((str(name), (lo, hi)))
            else:
                out.append((str(name), number(v, name)))
        return tuple(out)
    return parse


@dataclass(frozen=True)
class IdentifyOptions(Options):
    """Options of ``[identify]`` / ``rotorcas identify --data MEASUREMENTS.csv``."""

    data: str | None = option(None, help="the measurement CSV (relative to the problem file; "
                              "on the command line: --data)", cli=False)
    unknowns: tuple[str, ...] = option(("misalignment", "unbalance"), help="what to identify",
                                       parse=_names("unknowns", UNKNOWNS))
    couplings: tuple[float, ...] | None = option(None, help="coupling stations with unknown "
                                                 "offsets (default: all)", unit="m",
                                                 min_len=1)
    offsets: tuple[str, ...] = option(OFFSETS, help="which offsets are unknown at those "
                                      "couplings", parse=_names("offsets", OFFSETS))
    stations: tuple[float, ...] | None = option(None, help="unbalance stations (default: the "
                                                "rotor's unbalances, else its disks)", unit="m",
                                                min_len=1)
    bounds: tuple[Any, ...] | None = option(
        None, help="{name = [lower, upper]} by name, kind and plane or kind (SI units)",
        parse=_number_table("bounds", pair=True), cli=False)
    start: tuple[Any, ...] | None = option(
        None, help="{name = value}: start values (default zeros)",
        parse=_number_table("start", pair=False), cli=False)
    starts: int = option(1, help="number of starts (the others random)", ge=1)
    seed: int | None = option(0, help="seed of the random starts", ge=0)
    harmonics: int | None = option(None, help="retained harmonics H of the orbit", ge=1)
    rank_tol: float = option(1e-7, help="relative singular value below which a direction is "
                             "not identifiable", gt=0, lt=1)
    approach: str = option("nested", help="Gauss-Newton on the unknowns with the states "
                           "solved inside (nested), or Ipopt on all (simultaneous)",
                           choices=APPROACHES, renamed={"reduced": "nested"})
    max_iter: int = option(100, help="iteration limit", ge=1)
    misfit_p: float = option(1e-3, help="p-value of the fit's chi-square below which the fit "
                             "is flagged as a misfit (the model does not explain the data "
                             "within their sigma)", gt=0, lt=1)
    skip_without_data: bool = option(True, help="with no data file: skip (rotorcas run) "
                                     "instead of stopping with an error", cli=False)

    def kwargs(self) -> dict[str, Any]:
        """Keyword arguments of :func:`rotorcas.identify` (tables as dicts)."""
        out = super().kwargs()
        for k in ("data", "skip_without_data"):
            out.pop(k)
        for k in ("bounds", "start"):
            if out[k] is not None:
                out[k] = dict(out[k])
        return out


@dataclass(frozen=True, repr=False)
class Skipped(Result):
    """An analysis the run left out, and why (its summary.json section says so)."""

    analysis: str
    reason: str


class SkippedPresenter(Presenter):
    name = "skipped"

    def summary(self, r: Skipped) -> dict[str, Any]:
        return {"skipped": True, "reason": r.reason}


register_presenter(Skipped, SkippedPresenter())


def data_path(ctx: Context, opts: IdentifyOptions) -> Path | None:
    """The measurement file: the table's is relative to the problem file's folder."""
    if opts.data is None:
        return None
    path = Path(opts.data)
    if not path.is_absolute() and ctx.problem.path is not None:
        path = Path(ctx.problem.path).parent / path
    return path


def run(ctx: Context, opts: IdentifyOptions) -> Identification | Skipped:
    path = data_path(ctx, opts)
    file = ctx.problem.path if ctx.problem.path is not None else "<problem>"
    if path is None:
        if opts.skip_without_data:
            return Skipped("identify", "the [identify] table names no data file: add "
                           "data = \"MEASUREMENTS.csv\" or run 'rotorcas identify PROBLEM "
                           "--data MEASUREMENTS.csv'")
        raise ModelError(f"{file}: [identify] key 'data': is missing: pass --data "
                         "MEASUREMENTS.csv or add data = \"MEASUREMENTS.csv\" to the table")
    if not path.is_file():
        raise ModelError(f"{file}: [identify] key 'data': {path} is not a file")
    return run_identify(ctx.rotor, path, None, **opts.kwargs())


def echo(r: Identification | Skipped, s: dict[str, Any]) -> list[str]:
    if isinstance(r, Skipped):
        return [f"identify: skipped ({r.reason})"]
    lines = [f"identify: {s['measurements']} measurements, rank {s['fisher_rank']}/"
             f"{len(r.names)}, {r.status}",
             f"  fit: {r.goodness}"]
    poor = r.fit_ok is False
    lines.append("  standard errors (1 sigma) assume the model is right"
                 + ("; the fit is poor, so they understate the uncertainty (in brackets: "
                    "misfit-inflated by sqrt(chi2/dof), an indication only):" if poor else ":"))
    for n, u, v, e, ei in zip(r.names, r.units, r.estimates, r.standard_errors,
                              r.inflated_standard_errors, strict=True):
        extra = f"  [misfit-inflated +- {ei:.2e}]" if poor else ""
        lines.append(f"  {n:>22} = {v: .5e} +- {e:.2e} {u}{extra}" if np.isfinite(v)
                     else f"  {n:>22}: not identifiable from these probes")
    return lines


def add_data(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--data", type=Path, default=None, metavar="MEASUREMENTS.csv",
                        help="the measurements (columns speed_rad_s, x_m, angle_rad, quantity,"
                             " harmonic, value_m, phase_rad, sigma_m); relative to the current"
                             " folder (the table's data key: to the problem file)")


def cli_table(args: argparse.Namespace) -> dict[str, Any]:
    # the subcommand asks for the identification: no data is an error, not a skip
    out: dict[str, Any] = {"skip_without_data": False}
    if args.data is not None:
        out["data"] = str(Path(args.data).resolve())
    return out


ANALYSIS = Analysis("identify", IdentifyOptions, identify, run,
                    help="identify misalignment and unbalance from measured vibration",
                    echo=echo, cli_args=add_data, cli_table=cli_table)
