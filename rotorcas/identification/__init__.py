"""Identification: misalignment and unbalance from measured vibration (the inverse problem).

``rc.identify(rotor, data, unknowns=("misalignment", "unbalance"))`` fits the forward model
(the static equilibrium and the condensed Fourier periodic orbit of every measured speed) to
probe readings by weighted least squares in Ipopt, and reports the estimates with standard
errors, correlations and what the probes cannot separate.  ``rc.synthetic_measurements``
makes data from the forward model; ``rc.Measurements.read("m.csv")`` and
``measurements.to_csv(path)`` read and write the CSV format
(:mod:`rotorcas.identification.data`).
"""

from __future__ import annotations

from .data import (
    COLUMNS,
    Measurements,
    read_measurements,
    synthetic_measurements,
    write_measurements,
)
from .result import Identifiability, Identification
from .run import run_identify
from .solve import identify

# kept for scripts written when the helpers hung on the function (rc.identify.read_measurements);
# the documented forms are rc.Measurements.read / .to_csv and rc.synthetic_measurements
identify.read_measurements = read_measurements  # type: ignore[attr-defined]
identify.write_measurements = write_measurements  # type: ignore[attr-defined]
identify.synthetic_measurements = synthetic_measurements  # type: ignore[attr-defined]
identify.Measurements = Measurements  # type: ignore[attr-defined]

__all__ = [
    "COLUMNS",
    "Identifiability",
    "Identification",
    "Measurements",
    "identify",
    "read_measurements",
    "run_identify",
    "synthetic_measurements",
    "write_measurements",
]
