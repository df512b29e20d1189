"""Sweeps that fail or are interrupted stop at once, workers included; warm starts that fail
are retried cold."""

from __future__ import annotations

import importlib
import json
import os
import signal
import subprocess
import sys
import textwrap
import time
from pathlib import Path

import numpy as np
import pytest

import rotorcas as rc

# the module behind rc.sweep
sweep_mod = importlib.import_module("rotorcas.sweeps")

PROBLEMS = Path(__file__).resolve().parents[2] / "problems"


def sigint_as_at_a_terminal() -> None:
    """In the child before exec: SIGINT to its default, as in a terminal.  A test run started
    in the background of a non-interactive shell (a CI job) inherits SIGINT ignored, which
    the command rightly keeps ignoring; the test wants to send it a Ctrl-C."""
    signal.signal(signal.SIGINT, signal.SIG_DFL)


def alive(pid: int) -> bool:
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    # a zombie is gone for our purposes (it holds no resources but its exit status)
    try:
        with open(f"/proc/{pid}/stat") as f:
            return f.read().split()[2] != "Z"
    except OSError:
        return False


def test_warm_start_failure_is_retried_cold(monkeypatch):
    # issue 16 item 6: a point whose warm start (the previous misalignment's orbit) fails is
    # solved cold.  The robust Fourier solve no longer fails from that guess (at 505 rad/s
    # it did), so the warm start's failure is provoked: every solve with a guess fails
    import rotorcas.periodic as periodic

    real = periodic.periodic_orbit

    def failing_warm(system, *args, guess=None, **kwargs):
        if guess is not None:
            raise rc.ConvergenceError("provoked warm-start failure", solver="newton",
                                      status="provoked")
        return real(system, *args, **kwargs)

    monkeypatch.setattr(periodic, "periodic_orbit", failing_warm)
    p = rc.load_problem(PROBLEMS / "sarkar2010.toml")
    tab = rc.sweep(p, [505.0], [0.0, 1e-3], analysis="periodic", executor="serial")
    mis = tab.columns["misalignment_m"]
    np.testing.assert_array_equal(tab.columns["cold_start"], mis == 1e-3)
    for m in (0.0, 1e-3):
        alone = rc.sweep(p, [505.0], [m], analysis="periodic", executor="serial")
        assert not alone.columns["cold_start"].any()
        np.testing.assert_allclose(tab.columns["amplitude_y_m"][mis == m],
                                   alone.columns["amplitude_y_m"], rtol=1e-9, atol=1e-15)


def _slow_or_failing(key, payload, analysis, nonlinearity, speed, *rest):
    """A block that fails at once at speed 1 and otherwise runs long (records its pid)."""
    folder = Path(os.environ["SWEEP_TEST_DIR"])
    if speed == 1.0:
        raise rc.ConvergenceError("block at 1 rad/s failed", solver="test", status="boom")
    (folder / f"started_{os.getpid()}_{speed:g}").write_text("")
    time.sleep(60)
    (folder / f"finished_{speed:g}").write_text("")
    return []


def test_a_failed_block_cancels_the_rest_and_stops_the_workers(tmp_path, monkeypatch):
    monkeypatch.setenv("SWEEP_TEST_DIR", str(tmp_path))
    # the pool forks after the patch, so its workers run the patched block
    monkeypatch.setattr(sweep_mod, "solve_block", _slow_or_failing)
    p = rc.load_problem(PROBLEMS / "jeffcott.toml")
    with pytest.raises(rc.ConvergenceError, match="block at 1 rad/s failed"):
        # the slow block comes first: the failure must not wait for it
        rc.sweep(p, [2.0, 1.0, 3.0, 4.0, 5.0])
    started = [f.name for f in tmp_path.glob("started_*")]
    assert not list(tmp_path.glob("finished_*"))
    # blocks 4 and 5 never started (cancelled); the workers of the slow ones are gone
    assert {n.split("_")[2] for n in started} <= {"2", "3"}
    assert all(not alive(int(n.split("_")[1])) for n in started)


def _dies(key, payload, analysis, nonlinearity, speed, *rest):
    os._exit(1)  # as if the OOM killer took the worker


def test_a_worker_that_dies_is_a_solver_failure_naming_the_fix(monkeypatch):
    monkeypatch.setattr(sweep_mod, "solve_block", _dies)
    p = rc.load_problem(PROBLEMS / "jeffcott.toml")
    with pytest.raises(rc.ConvergenceError, match=r"a sweep worker process died.*serial"):
        rc.sweep(p, [100.0, 200.0, 300.0])


SCRIPT = textwrap.dedent("""
    import os, sys, time
    from pathlib import Path
    import importlib
    from rotorcas.cli import main

    sweep_mod = importlib.import_module("rotorcas.sweeps")

    def slow(key, payload, analysis, nonlinearity, speed, *rest):
        Path(os.environ["SWEEP_TEST_DIR"], f"started_{os.getpid()}_{speed:g}").write_text("")
        time.sleep(60)
        return []

    sweep_mod.solve_block = slow
    sys.exit(main(sys.argv[1:]))
""")


@pytest.mark.slow
def test_ctrl_c_stops_a_process_pool_sweep_and_its_workers(tmp_path):
    env = {**os.environ, "SWEEP_TEST_DIR": str(tmp_path), "OPENBLAS_NUM_THREADS": "1"}
    proc = subprocess.Popen(
        [sys.executable, "-c", SCRIPT, "sweep", str(PROBLEMS / "sarkar2010.toml"), "--out",
         str(tmp_path / "o"), "--quiet"], env=env, stderr=subprocess.PIPE, text=True,
        start_new_session=True, preexec_fn=sigint_as_at_a_terminal)
    try:
        for _ in range(600):  # wait until a worker runs a block
            if list(tmp_path.glob("started_*")):
                break
            time.sleep(0.1)
        assert list(tmp_path.glob("started_*")), "no block started"
        # Ctrl-C in a terminal: SIGINT to the whole process group
        os.killpg(proc.pid, signal.SIGINT)
        _, err = proc.communicate(timeout=30)
    finally:
        if proc.poll() is None:
            os.killpg(proc.pid, signal.SIGKILL)
    assert proc.returncode == 130, err
    assert "interrupted" in err and "Traceback" not in err
    workers = {int(f.name.split("_")[1]) for f in tmp_path.glob("started_*")}
    assert workers and not any(alive(pid) for pid in workers)
    s = json.loads((tmp_path / "o" / "summary.json").read_text())
    assert s["run"]["state"] == "interrupted" and s["run"]["completed"] == []
    assert "sweep" not in s
