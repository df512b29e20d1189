"""The measurement CSV through the Measurements class: read, write, read back."""

from __future__ import annotations

from pathlib import Path

import numpy as np

import rotorcas as rc
from rotorcas.identification import read_measurements

CSV = Path(__file__).resolve().parents[2] / "problems" / "data" / "sarkar2010_measurements.csv"


def test_measurements_read_and_write_round_trip(tmp_path):
    data = rc.Measurements.read(CSV)
    ref = read_measurements(CSV)
    back = rc.Measurements.read(data.to_csv(tmp_path / "m.csv"))
    for name in ("speed", "x", "angle", "harmonic", "value", "phase", "sigma"):
        np.testing.assert_array_equal(getattr(data, name), getattr(ref, name))
        np.testing.assert_allclose(getattr(back, name), getattr(data, name), rtol=1e-9)
    assert list(back.quantity) == list(data.quantity) and len(data.speed) > 0
