"""rc.identify's start: zero misalignment on the paper's rotor, the staged start when the
forward model fails at the start at some speeds, and the error when nothing recovers it."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

import rotorcas as rc
import rotorcas.periodic as periodic

PROBLEMS = Path(__file__).resolve().parents[2] / "problems"
BEARING_X, DISK_X = 0.2205, 0.4745
SPEEDS = [400.0, 500.0, 600.0]
PROBES = [(BEARING_X, 0.0), (DISK_X, 0.0)]
Y_PLANE = ("parallel_y", "angular_z")
COMBINED = {"parallel_y@0.03": 1e-3, "angular_z@0.03": 1e-3}


@pytest.fixture(scope="module")
def zero_start():
    """The paper's rotor with combined parallel (1 mm) and angular (1 mrad) offsets in Y,
    its unbalance known, measured by two Y probes at 400-600 rad/s with 2 % noise, and the
    offsets identified from zero.  With no offset the journal carries gravity alone and the
    orbit of the known unbalance at 600 rad/s has no converging Fourier solve, so the start
    fails in the forward model there."""
    rotor = rc.load_problem(PROBLEMS / "sarkar2010.toml").rotor
    rotor.misalign(0.03, parallel=(1e-3, 0.0), angular=(0.0, 1e-3))
    data = rc.synthetic_measurements(rotor, SPEEDS, PROBES, noise=0.02, seed=3)
    return rc.identify(rotor, data, unknowns=("misalignment",), offsets=Y_PLANE)


def test_zero_start_recovers_combined_offsets(zero_start):
    fit = zero_start
    truth = np.array([COMBINED[n] for n in fit.names])
    assert fit.identifiability.identifiable and fit.fit_ok is True
    assert np.all(np.abs(fit.estimates - truth) <= 3 * fit.standard_errors)
    # the forward model converges at every speed from the zero start (issue 22)
    assert fit.start_path == "direct"
    assert fit.summary()["start_path"] == fit.start_path


def test_zero_start_forward_model_converges_directly(zero_start):
    assert zero_start.start_path == "direct"


def _failing_at(monkeypatch, speed: float, only_unloaded: bool) -> None:
    """periodic_orbit fails at ``speed`` (always, or only with no offset at the coupling)."""
    real = periodic.periodic_orbit

    def fake(rotor, **kw):
        w = kw["speed"]
        if w == speed and (not only_unloaded or not np.any(rotor.model.offsets)):
            raise rc.ConvergenceError("the Fourier periodic solve did not converge (residual "
                                      f"nan m at {w:g} rad/s)", solver="newton",
                                      status="not converged")
        return real(rotor, **kw)

    monkeypatch.setattr(periodic, "periodic_orbit", fake)


def test_a_failure_at_the_start_falls_back_to_a_staged_start(paper_rotor, monkeypatch):
    data = rc.synthetic_measurements(paper_rotor, SPEEDS, PROBES, noise=0.02, seed=11)
    direct = rc.identify(paper_rotor, data, offsets=Y_PLANE)
    assert direct.start_path == "direct"
    _failing_at(monkeypatch, 600.0, only_unloaded=True)
    staged = rc.identify(paper_rotor, data, offsets=Y_PLANE)
    assert staged.start_path == "staged: fitted 400, 500 rad/s (converged), then all speeds"
    assert staged.runs[0]["start_path"] == staged.start_path
    # the same minimum from another start: to a small fraction of the error bars
    assert np.all(np.abs(staged.estimates - direct.estimates) <= 1e-3 * direct.standard_errors)


def test_a_start_nothing_recovers_names_the_speed_and_the_start(paper_rotor, monkeypatch):
    data = rc.synthetic_measurements(paper_rotor, SPEEDS, PROBES, noise=0.02, seed=11)
    _failing_at(monkeypatch, 600.0, only_unloaded=False)
    with pytest.raises(rc.ConvergenceError) as err:
        rc.identify(paper_rotor, data, offsets=Y_PLANE)
    msg = str(err.value)
    assert "does not converge at the start at 600 rad/s" in msg
    assert "parallel_y@0.03=0 m, angular_z@0.03=0 rad, unbalance_c@0.4745=0 kg m" in msg
    assert "residual nan" in msg and "still fails at 600 rad/s" in msg
    assert "start=" in msg
    assert err.value.solver == "newton" and err.value.status == "not converged"
    # one speed, failing: there is nothing to fit first
    only = data.subset(data.speed == 600.0)
    with pytest.raises(rc.ConvergenceError, match="no speed converged to fit first"):
        rc.identify(paper_rotor, only, offsets=Y_PLANE)
