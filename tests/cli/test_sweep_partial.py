"""Sweeps that finish: a failed point is retried from its converged neighbours and otherwise
kept as NaN rows with a reason; what the executor fails to deliver (None, a cancelled or a
hung future) is a failed point too; the command says "partial" (exit 4)."""

from __future__ import annotations

import importlib
import json
import time
from concurrent.futures import Executor, Future, ThreadPoolExecutor
from pathlib import Path

import numpy as np
import pytest

import rotorcas as rc
from rotorcas.cli import main
from rotorcas.periodic.family import RotorFamily

sweep_mod = importlib.import_module("rotorcas.sweeps")
periodic_mod = importlib.import_module("rotorcas.periodic")

PROBLEMS = Path(__file__).resolve().parents[2] / "problems"
SPEEDS = [300.0, 400.0, 500.0]


@pytest.fixture(scope="module")
def jeff():
    return rc.load_problem(PROBLEMS / "jeffcott.toml")


@pytest.fixture(scope="module")
def paper():
    return rc.load_problem(PROBLEMS / "sarkar2010.toml")


@pytest.fixture(scope="module")
def reference(jeff):
    return rc.sweep(jeff, SPEEDS, executor="serial")


def at(tab, speed):
    return tab.columns["speed_rad_s"] == speed


# -- failed points: retried from the neighbours, else NaN rows with the reason --------------
@pytest.mark.parametrize("refuses", [
    lambda g: g is None or g.speed == 500.0,          # the neighbour's orbit is close enough
    lambda g: g is None or g.speed in (400.0, 500.0),  # only through the midpoint (450)
], ids=["direct", "midpoint"])
def test_a_failed_periodic_point_converges_from_its_neighbours_orbit(paper, monkeypatch,
                                                                      refuses):
    real = periodic_mod.periodic_orbit

    def no_orbit_from_here(system, guess=None, **kw):
        if system.speed == 500.0 and refuses(guess):
            raise rc.ConvergenceError("residual nan (test)", solver="fourier", status="nan")
        return real(system, guess=guess, **kw)

    monkeypatch.setattr(periodic_mod, "periodic_orbit", no_orbit_from_here)
    tab = rc.sweep(paper, [400.0, 500.0], [1e-3], analysis="periodic", executor="serial")
    assert not tab.partial and set(tab.columns["reason"]) == {""}
    sel = at(tab, 500.0)
    assert set(tab.columns["retried_from"][sel]) == {"speed=400 rad/s, misalignment=0.001 m"}
    assert set(tab.columns["retried_from"][~sel]) == {""}
    # the same orbit as a solve of its own (the rotor's misalignment is 1 mm)
    monkeypatch.setattr(periodic_mod, "periodic_orbit", real)
    orb = rc.periodic_orbit(paper.rotor, 500.0)
    amp = orb.harmonics(0.2205, 3).amplitude
    np.testing.assert_allclose(tab.columns["amplitude_y_m"][sel], amp[:, 0], rtol=1e-7)
    np.testing.assert_allclose(tab.columns["amplitude_z_m"][sel], amp[:, 1], rtol=1e-7)
    assert list(tab.columns["stable"][sel]) == [orb.stable] * 3


def test_a_point_without_an_orbit_is_a_row_with_its_reason(paper, monkeypatch):
    real = periodic_mod.periodic_orbit

    def none_at_500(system, guess=None, **kw):
        if system.speed == 500.0:
            raise rc.ConvergenceError("residual nan (test)", solver="fourier", status="nan")
        return real(system, guess=guess, **kw)

    monkeypatch.setattr(periodic_mod, "periodic_orbit", none_at_500)
    tab = rc.sweep(paper, [400.0, 500.0], [1e-3], analysis="periodic", executor="serial")
    sel = at(tab, 500.0)
    assert np.isnan(tab.columns["amplitude_y_m"][sel]).all() and sel.sum() == 3
    assert np.isfinite(tab.columns["amplitude_y_m"][~sel]).all()
    assert list(tab.columns["stable"][sel]) == [None] * 3  # unknown, not unstable
    (fail,) = tab.failures
    assert (fail["speed_rad_s"], fail["misalignment_m"]) == (500.0, 1e-3)
    assert fail["reason"].startswith("ConvergenceError: residual nan (test)")
    assert "retried from speed=400 rad/s, misalignment=0.001 m" in fail["reason"]
    assert "via the midpoint" in fail["reason"]
    assert tab.partial and tab.n_points == 2


def test_a_static_point_beyond_the_films_capacity_fails_alone(paper):
    # at 2 rad/s the films cannot carry the misaligned rotor (eps_max): no equilibrium, even
    # from the 500 rad/s one
    tab = rc.sweep(paper, [2.0, 500.0], [1e-3], executor="serial")
    (fail,) = tab.failures
    assert fail["speed_rad_s"] == 2.0 and fail["reason"].startswith("FilmOverloadError")
    assert "retried from speed=500 rad/s" in fail["reason"]
    assert np.isnan(tab.columns["y_m"][at(tab, 2.0)]).all()
    b = rc.static(paper.rotor, 500.0).bearings[0]
    assert tab.columns["F_J0_N"][at(tab, 500.0)][0] == pytest.approx(b.F_J0, rel=1e-9)


def test_a_static_retry_starts_from_the_neighbours_journals(jeff, reference, monkeypatch):
    real = RotorFamily.journals

    def fails_at_400(self, speed, offsets=None):
        if speed == 400.0:
            raise rc.ConvergenceError("no equilibrium from the default start (test)")
        return real(self, speed, offsets)

    monkeypatch.setattr(RotorFamily, "journals", fails_at_400)
    tab = rc.sweep(jeff, SPEEDS, executor="serial")
    assert not tab.partial
    assert set(tab.columns["retried_from"][at(tab, 400.0)]) == {"speed=300 rad/s, "
                                                                "misalignment=0 m"}
    np.testing.assert_allclose(tab.columns["eccentricity"], reference.columns["eccentricity"],
                               rtol=1e-8)


# -- what the executor fails to deliver --------------------------------------------------
def test_a_block_that_returns_none_is_retried_and_else_says_so(jeff, reference, monkeypatch):
    real = sweep_mod.solve_block
    monkeypatch.setattr(sweep_mod, "solve_block",
                        lambda *a: None if a[4] == 400.0 else real(*a))
    with ThreadPoolExecutor(max_workers=2) as pool:
        tab = rc.sweep(jeff, SPEEDS, executor=pool)
    assert not tab.partial and (tab.columns["retried_from"][at(tab, 400.0)] != "").all()
    np.testing.assert_allclose(tab.columns["y_m"], reference.columns["y_m"], rtol=1e-8)

    monkeypatch.setattr(sweep_mod, "retry_point", lambda *a: None)
    with ThreadPoolExecutor(max_workers=2) as pool:
        tab = rc.sweep(jeff, SPEEDS, executor=pool)
    (fail,) = tab.failures
    assert fail["speed_rad_s"] == 400.0 and "returned None" in fail["reason"]
    assert np.isnan(tab.columns["y_m"][at(tab, 400.0)]).all()


class _Synchronous(Executor):
    """Runs each call at once, except at 400 rad/s, where the future is cancelled or left
    running for ever (a worker that never answers)."""

    def __init__(self, fate: str) -> None:
        self.fate = fate

    def submit(self, fn, /, *args, **kwargs):
        f: Future = Future()
        if args[4] == 400.0:
            if self.fate == "cancel":
                f.cancel()
            else:
                f.set_running_or_notify_cancel()
            return f
        f.set_running_or_notify_cancel()
        f.set_result(fn(*args, **kwargs))
        return f


@pytest.mark.parametrize("fate, says", [("cancel", "CancelledError"),
                                        ("hang", "TimeoutError: the block at 400 rad/s")])
def test_a_cancelled_or_hung_future_is_a_failed_point(jeff, reference, monkeypatch, fate,
                                                      says):
    monkeypatch.setattr(sweep_mod, "GRACE", 0.0)
    tab = rc.sweep(jeff, SPEEDS, executor=_Synchronous(fate), timeout=0.05)
    (fail,) = tab.failures
    assert fail["speed_rad_s"] == 400.0 and says in fail["reason"]
    assert "the retry of the sweep point speed=400" in fail["reason"]  # retried, same fate
    keep = ~at(tab, 400.0)
    np.testing.assert_allclose(tab.columns["y_m"][keep], reference.columns["y_m"][keep],
                               rtol=1e-12)


def test_a_point_past_its_timeout_fails_and_the_sweep_goes_on(jeff, monkeypatch):
    real = RotorFamily.journals

    def stuck_at_400(self, speed, offsets=None):
        if speed == 400.0:
            time.sleep(60)  # interrupted by the point's alarm
        return real(self, speed, offsets)

    monkeypatch.setattr(RotorFamily, "journals", stuck_at_400)
    tab = rc.sweep(jeff, [400.0], executor="serial", timeout=0.2)
    (fail,) = tab.failures
    assert fail["reason"] == "TimeoutError: no answer within timeout=0.2 s"


@pytest.mark.parametrize("executor", ["serial", "threads"])
def test_a_bug_in_a_worker_stops_the_sweep_naming_the_point(jeff, monkeypatch, executor):
    real = RotorFamily.journals

    def bug_at_400(self, speed, offsets=None):
        if speed == 400.0:
            raise TypeError("a bug")
        return real(self, speed, offsets)

    monkeypatch.setattr(RotorFamily, "journals", bug_at_400)
    with ThreadPoolExecutor(max_workers=2) as pool, pytest.raises(TypeError) as info:
        rc.sweep(jeff, SPEEDS, executor=pool if executor == "threads" else "serial")
    assert any("speed=400 rad/s, misalignment=0 m" in n for n in info.value.__notes__)


def test_bad_timeout(jeff):
    with pytest.raises(rc.ModelError, match="timeout"):
        rc.sweep(jeff, SPEEDS, executor="serial", timeout=-1.0)


# -- the command --------------------------------------------------------------------------
def sweep_cmd(tmp_path, *speeds):
    return ["sweep", str(PROBLEMS / "sarkar2010.toml"), "--speeds", *speeds,
            "--misalignments", "1e-3", "--executor", "serial", "--out", str(tmp_path / "o"),
            "--quiet"]


def test_a_partial_sweep_exits_4_and_says_so(tmp_path, capsys):
    assert main(sweep_cmd(tmp_path, "2", "500")) == 4
    assert "partial results: sweep: 1 of 2 sweep points failed" in capsys.readouterr().err
    s = json.loads((tmp_path / "o" / "summary.json").read_text())
    assert s["run"]["state"] == "partial"
    assert s["run"]["completed"] == ["sweep"] and s["run"]["partial"] == ["sweep"]
    assert s["sweep"]["points"] == 2 and s["sweep"]["failed_points"] == 1
    assert s["sweep"]["failures"][0]["reason"].startswith("FilmOverloadError")
    csv = (tmp_path / "o" / "sweep.csv").read_text().splitlines()
    assert csv[0].endswith(",retried_from,reason") and "nan" in csv[1]
    assert "FilmOverloadError" in csv[1]


def test_a_sweep_where_every_point_fails_is_a_solver_failure(tmp_path, capsys):
    assert main(sweep_cmd(tmp_path, "2", "3")) == 3
    assert "every one of the 2 sweep points failed" in capsys.readouterr().err
    s = json.loads((tmp_path / "o" / "summary.json").read_text())
    assert s["run"]["state"] == "failed" and s["sweep"]["completed"] is False
    assert (tmp_path / "o" / "sweep.csv").exists()  # with the reasons
