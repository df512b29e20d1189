"""examples/identify_misalignment.py runs and its numbers check out."""

from __future__ import annotations

import numpy as np


def test_identify_misalignment_example(tmp_path, load_example):
    mod = load_example("identify_misalignment")
    fit = mod.FIT
    truth = np.array([mod.TRUTH[n] for n in fit.names])
    assert fit.identifiability.identifiable
    assert np.all(np.abs(fit.estimates - truth) <= 3 * fit.standard_errors)
    # 2 % noise on 1 mm: the parallel offset to about 1 %
    assert fit.standard_errors[0] < 0.02 * 1e-3
    lay = mod.LAYOUTS
    # probes at the bearing only: neither plane's parallel and angular offsets separate
    assert lay["bearing Y + bearing Z"]["rank"] == 4
    # a second station in Y separates the Y plane, not the Z plane
    assert set(lay["bearing Y + disk Y"]["not_identifiable"]) == {"parallel_z@0.03",
                                                                  "angular_y@0.03"}
    assert lay["bearing Y, Z + disk Y, Z"]["rank"] == 6
    paths = mod.main(tmp_path)
    assert all(p.stat().st_size > 10_000 for p in paths)
