"""The unbalance response as a problem file asks for it: the keyword arguments of
:func:`~rotorcas.response.unbalance.unbalance_response` from a ``[response]`` table, and the
run that computes and saves it."""

from __future__ import annotations

from collections.abc import Mapping
from pathlib import Path
from typing import Any

import numpy as np

from ..errors import ModelError
from ..model.rotor import Rotor
from ..units import speed_from_table
from .result import UnbalanceResponse
from .unbalance import unbalance_response

__all__ = ["options_from_table", "run_response"]


def options_from_table(table: Mapping[str, Any]) -> dict[str, Any]:
    """Keyword arguments of :func:`unbalance_response` from a problem file's ``[response]``
    table: ``speeds`` / ``speeds_rpm`` / ``speeds_hz`` (a list, or [lo, hi] with
    ``points``), ``probes`` ([[x, angle_rad]], [[x, "major"]] or {x, angle_deg, name}),
    ``operating_range`` / ``operating_range_rpm`` / ``operating_range_hz``, ``amplitude``
    ("0-pk" | "pk-pk"), ``nonlinearity``.  Unknown keys are a ModelError naming them."""
    known = {"speeds", "speeds_rpm", "speeds_hz", "speeds_Hz", "points", "probes",
             "operating_range", "operating_range_rpm", "operating_range_hz",
             "operating_range_Hz", "amplitude", "nonlinearity"}
    unknown = sorted(set(table) - known)
    if unknown:
        raise ModelError(f"[response]: unknown keys {unknown}; known: {sorted(known)}")
    speeds = speed_from_table(table, "speeds")
    if speeds is None:
        raise ModelError("[response]: give speeds (rad/s), speeds_rpm or speeds_hz")
    if "points" in table:
        n = table["points"]
        if isinstance(n, bool) or not isinstance(n, int) or n < 2 or speeds.size != 2:
            raise ModelError(f"[response] points={n!r}: an integer >= 2 with speeds = [lo, hi]")
        speeds = np.linspace(speeds[0], speeds[1], n)
    out: dict[str, Any] = {"speeds": speeds}
    rng = speed_from_table(table, "operating_range", many=True)
    if rng is not None:
        out["operating_range"] = tuple(rng)
    for k in ("probes", "amplitude", "nonlinearity"):
        if k in table:
            out[k] = table[k]
    return out


def run_response(problem_or_rotor: Any, out_dir: str | Path | None = None, figures: bool = True,
                 **options: Any) -> tuple[UnbalanceResponse, list[Path]]:
    """Compute the unbalance response of a Problem (its ``[response]`` table, overridden by
    ``options``) or a Rotor (``options`` as for :func:`unbalance_response`), and save it
    into ``out_dir`` when given.  Returns (result, written paths)."""
    rotor = problem_or_rotor
    opts: dict[str, Any] = {}
    if not isinstance(problem_or_rotor, Rotor):
        rotor = getattr(problem_or_rotor, "rotor", None)
        if not isinstance(rotor, Rotor):
            raise ModelError("run_response needs a Problem or a Rotor")
        table = (getattr(problem_or_rotor, "analyses", None) or {}).get("response")
        if table:
            opts = options_from_table(table)
    opts.update(options)
    if "speeds" not in opts:
        raise ModelError("the response needs speeds: a [response] table or speeds=...")
    result = unbalance_response(rotor, **opts)
    paths = result.save(out_dir, figures=figures) if out_dir is not None else []
    return result, paths
