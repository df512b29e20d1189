"""``run_identify``: the identification as the command line will run it."""

from __future__ import annotations

import inspect
from pathlib import Path
from typing import Any

from ..errors import ModelError
from .data import read_measurements
from .result import Identification
from .solve import identify

__all__ = ["run_identify"]


def run_identify(problem: Any, data_path: str | Path, out_dir: str | Path | None = None,
                 **options: Any) -> Identification:
    """Read the measurements, identify, and write the result to ``out_dir``.

    For ``rotorcas identify PROBLEM.toml --data MEASUREMENTS.csv [--out DIR]`` and an
    ``[identify]`` table of the problem file, whose keys are the options below.

    Parameters
    ----------
    problem : Problem, Rotor, str or Path
        A loaded problem (its ``.rotor``), a rotor, or the path of a problem file.
    data_path : str or Path
        The measurement CSV (columns ``speed_rad_s, x_m, angle_rad, quantity, harmonic,
        value_m, phase_rad, sigma_m``; see :mod:`rotorcas.identification.data`).
    out_dir : str or Path, optional
        Where to write ``identification_summary.json``, ``identification.csv`` (estimates,
        standard errors, correlations), ``identification_residuals.csv`` and the figures
        ``identification_spectra.png``, ``identification_static.png``; nothing is written
        when None.
    **options
        Passed to :func:`rotorcas.identify`:

        - ``unknowns``: list of "misalignment", "unbalance", "viscosity";
        - ``couplings``: coupling stations, m; ``offsets``: a subset of "parallel_y",
          "parallel_z", "angular_y", "angular_z";
        - ``stations``: unbalance stations, m;
        - ``bounds``: {name: [lower, upper]}; ``starts`` (int); ``start``: {name: value};
          ``seed``;
        - ``harmonics`` (H of the orbit); ``rank_tol``; ``approach`` ("nested" or
          "simultaneous"); ``max_iter``; ``ipopt``: {option: value};
        - ``misfit_p``: the p-value of the chi-square below which the fit is flagged as
          a misfit (default 1e-3).

    Returns
    -------
    Identification
    """
    from ..model.rotor import Rotor

    if isinstance(problem, str | Path):
        from ..problem import load_problem

        problem = load_problem(problem)
    rotor = problem if isinstance(problem, Rotor) else getattr(problem, "rotor", None)
    if not isinstance(rotor, Rotor):
        raise ModelError(f"run_identify needs a Problem, a Rotor or a problem file, got "
                         f"{type(problem).__name__}")
    # the options are identify()'s keyword arguments: its signature is their one declaration
    allowed = set(list(inspect.signature(identify).parameters)[2:])
    unknown = sorted(set(options) - allowed)
    if unknown:
        raise ModelError(f"[identify] option(s) {', '.join(unknown)} not known; the options "
                         f"are {', '.join(sorted(allowed))}")
    if "bounds" in options and options["bounds"] is not None:
        options["bounds"] = {k: tuple(v) for k, v in dict(options["bounds"]).items()}
    result = identify(rotor, read_measurements(data_path), **options)
    if out_dir is not None:
        result.save(out_dir)
    return result
