"""The rotorcas command: outputs, summaries and exit codes."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import pytest

import rotorcas as rc
from rotorcas.cli import main

PROBLEMS = Path(__file__).resolve().parents[2] / "problems"
PAPER = (PROBLEMS / "sarkar2010.toml").read_text()


@pytest.fixture
def paper_without(without_tables):
    """``paper_without(tmp_path, *tables)``: the paper's problem without the listed tables
    (the slower analyses)."""
    return lambda tmp_path, *tables: without_tables(PROBLEMS / "sarkar2010.toml",
                                                    set(tables), tmp_path / "paper.toml")


def test_run_writes_summary_arrays_and_figures(tmp_path, capsys, paper_without):
    problem = paper_without(tmp_path, "modal", "simulate", "continuation", "sweep")
    out = tmp_path / "out"
    assert main(["run", str(problem), "--out", str(out)]) == 0
    printed = capsys.readouterr().out
    assert "eps0=0.8282" in printed and "F_J0=  1311.55 N" in printed
    summary = json.loads((out / "summary.json").read_text())
    b = summary["static"]["bearings"][0]
    assert b["F_J0_N"] == pytest.approx(1311.55, abs=0.01)
    assert b["theta_deg"] == pytest.approx(2.0, abs=0.01)
    per = summary["periodic"]
    assert per["stable"] is True and per["harmonics_used"] >= 8
    h = per["harmonics"][0]
    assert h["x_m"] == pytest.approx(0.2205) and len(h["amplitude_y_m"]) == 3
    assert h["amplitude_y_m"][0] > h["amplitude_y_m"][1] > h["amplitude_y_m"][2] > 0
    for f in ("static.npz", "static_nodes.csv", "periodic.npz", "periodic_orbit.csv",
              "orbit.png", "spectrum.png", "model.png"):
        assert (out / f).stat().st_size > 0


@pytest.mark.parametrize("name", ["bearing_types", "jeffcott", "misaligned_line",
                                  "three_support"])
def test_run_every_ready_made_problem(tmp_path, name):
    out = tmp_path / name
    assert main(["run", str(PROBLEMS / f"{name}.toml"), "--out", str(out), "--quiet"]) == 0
    summary = json.loads((out / "summary.json").read_text())
    asked = list(rc.load_problem(PROBLEMS / f"{name}.toml").analyses)
    assert set(summary) - {"problem", "description", "run"} == set(asked)
    assert summary["run"] == {"analyses": asked, "completed": asked, "state": "complete"}


def test_subcommand_with_overrides(tmp_path):
    out = tmp_path / "o"
    assert main(["static", str(PROBLEMS / "three_support.toml"), "--out", str(out),
                 "--speed", "800", "--quiet"]) == 0
    s = json.loads((out / "summary.json").read_text())
    assert list(s) == ["problem", "description", "run", "static"]
    assert s["static"]["speed_rad_s"] == 800.0


def test_check_validates_only(capsys):
    assert main(["check", str(PROBLEMS / "jeffcott.toml")]) == 0
    assert "valid" in capsys.readouterr().out


@pytest.mark.parametrize(
    "old, new, key",
    [("clearance = 30e-6", "clearence = 30e-6", "clearence"),
     ("mass = 10.0", "mass = nan", "mass"),
     ("clearance = 30e-6", "clearance = -30e-6", "clearance")],
)
def test_broken_file_exits_2_naming_the_key(tmp_path, capsys, old, new, key):
    p = tmp_path / "bad.toml"
    p.write_text(PAPER.replace(old, new, 1))
    assert main(["check", str(p)]) == 2
    err = capsys.readouterr().err
    assert key in err and "bad.toml" in err


@pytest.mark.parametrize("table", ["modal", "static"])
def test_check_refuses_a_zero_speed_with_oil_films(tmp_path, capsys, table):
    """[modal] speed = 0 on a rotor with films passed `check` (the option accepts 0 for a
    rotor without films) and failed inside `run`, after the earlier analyses, without the
    file or the table named."""
    head, rest = PAPER.split(f"[{table}]\n", 1)
    p = tmp_path / "zero.toml"
    p.write_text(head + f"[{table}]\n" + rest.replace("speed = 500.0", "speed = 0.0", 1))
    assert main(["check", str(p)]) == 2
    err = capsys.readouterr().err
    assert f"[{table}] key 'speed'" in err and "zero.toml" in err and "spin" in err
    assert main(["modal", str(PROBLEMS / "sarkar2010.toml"), "--speed", "0",
                 "--out", str(tmp_path / "o")]) == 2
    assert "[modal] (with the command-line flags) key 'speed'" in capsys.readouterr().err
    assert not (tmp_path / "o").exists()


def test_an_unknown_flag_is_reported_with_the_subcommands_usage(capsys):
    """`rotorcas campbell FILE --speed 300` printed the top-level usage (no flags listed)."""
    with pytest.raises(SystemExit) as exc:
        main(["campbell", str(PROBLEMS / "sarkar2010.toml"), "--speed", "300"])
    assert exc.value.code == 2
    err = capsys.readouterr().err
    assert err.startswith("usage: rotorcas campbell") and "--speeds SPEEDS" in err
    assert "rotorcas campbell: error: unrecognized arguments: --speed 300" in err
    assert "(did you mean --speeds?)" in err
    with pytest.raises(SystemExit) as exc:
        main(["static", str(PROBLEMS / "sarkar2010.toml"), "--bogus"])
    assert exc.value.code == 2
    err = capsys.readouterr().err
    assert "rotorcas static: error: unrecognized arguments: --bogus" in err
    assert "did you mean" not in err


def test_solver_failure_exits_3(tmp_path, capsys):
    p = tmp_path / "slow.toml"
    p.write_text(PAPER.replace("speed = 500.0\nmethod", "speed = 2.0\nmethod", 1))
    assert main(["static", str(p), "--out", str(tmp_path / "o"), "--quiet"]) == 3
    assert "eps_max" in capsys.readouterr().err


def test_missing_speed_is_bad_input(tmp_path, capsys, paper_without):
    p = paper_without(tmp_path, "modal")
    assert main(["modal", str(p), "--out", str(tmp_path / "o")]) == 2
    assert "--speed" in capsys.readouterr().err


def test_console_script_is_installed_or_module_runs(tmp_path):
    r = subprocess.run([sys.executable, "-m", "rotorcas.cli", "check",
                        str(PROBLEMS / "sarkar2010.toml")], capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
