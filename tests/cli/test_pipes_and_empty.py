"""The command's output going nowhere (``| head -1``) and a problem file with nothing to run."""

from __future__ import annotations

import io
import json
import os
import subprocess
import sys
from pathlib import Path

import pytest

from rotorcas.analyses import ANALYSES
from rotorcas.cli import main

ROOT = Path(__file__).resolve().parents[2]
PROBLEMS = ROOT / "problems"
JEFFCOTT = PROBLEMS / "jeffcott.toml"


class ClosedAt(io.StringIO):
    """A standard output whose reader goes away when ``line`` is written."""

    def __init__(self, line: str) -> None:
        super().__init__()
        self.line = line

    def write(self, s: str) -> int:
        if self.line in s:
            raise BrokenPipeError(32, "Broken pipe")
        return super().write(s)


@pytest.mark.parametrize("closed_at, state, completed, stopped", [
    ("results in", "complete", ["static"], False),       # after the run
    ("static @ 500 rad/s", "complete", ["static"], True),  # printing the finished analysis
    ("rotorcas: jeffcott", "interrupted", [], True),      # before it: stopped, not failed
])
def test_a_closed_stdout_stops_quietly_without_failing_the_run(tmp_path, monkeypatch, capsys,
                                                               closed_at, state, completed,
                                                               stopped):
    monkeypatch.setattr(sys, "stdout", ClosedAt(closed_at))
    out = tmp_path / "o"
    assert main(["static", str(JEFFCOTT), "--out", str(out)]) == 141
    assert capsys.readouterr().err == ""
    run = json.loads((out / "summary.json").read_text())["run"]
    assert run["state"] == state and run["completed"] == completed and "error" not in run
    assert ("broken pipe" in run.get("stopped", "")) is stopped


def test_head_1_in_a_real_pipe(tmp_path):
    env = {**os.environ, "PYTHONPATH": os.pathsep.join([str(ROOT), os.environ.get(
        "PYTHONPATH", "")]), "OPENBLAS_NUM_THREADS": "1", "MPLBACKEND": "Agg"}
    proc = subprocess.Popen([sys.executable, "-m", "rotorcas.cli", "check", str(JEFFCOTT)],
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, env=env, text=True)
    proc.stdout.close()  # the reader is gone before the first line is written
    err = proc.stderr.read()
    proc.stderr.close()
    assert proc.wait(timeout=120) == 141, err
    assert err == ""  # no traceback, no "Exception ignored" from the last flush


def test_a_real_broken_pipe_elsewhere_is_still_an_error(tmp_path, monkeypatch, capsys):
    # only the printed lines' pipe is "stdout closed": another broken pipe is an error
    import rotorcas.analyses.static as decl

    def broken(*args, **kwargs):
        raise BrokenPipeError(32, "Broken pipe (a socket)")

    monkeypatch.setattr(decl, "static", broken)
    out = tmp_path / "o"
    assert main(["static", str(JEFFCOTT), "--out", str(out), "--quiet"]) == 2
    assert "a socket" in capsys.readouterr().err
    assert json.loads((out / "summary.json").read_text())["run"]["state"] == "failed"


def test_run_without_analysis_tables_is_bad_input(tmp_path, capsys, without_tables):
    p = without_tables(JEFFCOTT, set(ANALYSES), tmp_path / "bare.toml")
    assert main(["check", str(p)]) == 0
    assert "analyses: none" in capsys.readouterr().out
    out = tmp_path / "o"
    assert main(["run", str(p), "--out", str(out)]) == 2
    err = capsys.readouterr().err
    assert "bare.toml: has no analysis table" in err and "[static]" in err
    assert "rotorcas static FILE --speed" in err
    assert not out.exists()
    # one analysis with its options as flags still runs
    assert main(["static", str(p), "--speed", "500", "--out", str(out), "--quiet"]) == 0
