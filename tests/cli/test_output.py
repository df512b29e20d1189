"""What the command prints: the analyses' start, end and time at -v, progress lines off a
terminal, the harmonics as the orbit's major semi-axis with Y and Z, and its help texts."""

from __future__ import annotations

import logging
import re
from pathlib import Path

import numpy as np
import pytest

import rotorcas as rc
from rotorcas.cli import main
from rotorcas.runner import ProgressBar

PROBLEMS = Path(__file__).resolve().parents[2] / "problems"


@pytest.fixture
def rotorcas_logger():
    """The package logger, put back as it was (``-v`` sets its level)."""
    logger = logging.getLogger("rotorcas")
    level = logger.level
    yield logger
    logger.setLevel(level)


def test_verbose_logs_each_analysis_start_end_and_time(tmp_path, capsys, caplog,
                                                       without_tables, rotorcas_logger):
    problem = without_tables(PROBLEMS / "sarkar2010.toml",
                             {"modal", "response", "simulate", "continuation", "sweep"},
                             tmp_path / "paper.toml")
    with caplog.at_level(logging.INFO, logger="rotorcas"):
        assert main(["-v", "run", str(problem), "--out", str(tmp_path / "out")]) == 0
    said = [r.getMessage() for r in caplog.records if r.name == "rotorcas"]
    for name in ("static", "periodic"):
        assert f"{name}: started" in said
        done = [m for m in said if m.startswith(f"{name}: done in ")]
        assert len(done) == 1 and re.fullmatch(rf"{name}: done in [\d.]+ (ms|s)", done[0])
    # the printed durations are read as wall times, not "66524.2 ms"
    printed = capsys.readouterr().out
    assert re.search(r"periodic @ 500 rad/s \(fourier, H=\d+, [\d.]+ (ms|s)\)", printed)


def test_progress_off_a_terminal_is_lines_at_tenths(caplog, monkeypatch, rotorcas_logger):
    monkeypatch.setattr(ProgressBar, "every", 0.0)
    bar = ProgressBar("continuation", start=200.0)
    bar.terminal = False  # as under a pipe or in CI
    with caplog.at_level(logging.INFO, logger="rotorcas"):
        for speed in np.linspace(200.0, 1000.0, 57):
            bar(speed, 1000.0)
    pct = [int(re.search(r"(\d+) %", r.getMessage()).group(1)) for r in caplog.records]
    assert pct == list(range(10, 101, 10))  # each tenth once, in order, from the start speed
    caplog.clear()
    monkeypatch.setattr(ProgressBar, "every", 3600.0)  # a short analysis: no lines at all
    with caplog.at_level(logging.INFO, logger="rotorcas"):
        bar = ProgressBar("simulate")
        bar.terminal = False
        for k in range(11):
            bar(k, 10)
    assert not caplog.records
    quiet = ProgressBar("simulate", quiet=True)
    quiet.terminal = False
    assert quiet(5, 10) is True


def test_printed_harmonics_give_the_major_semi_axis_with_y_and_z(tmp_path, capsys,
                                                                 without_tables):
    problem = without_tables(PROBLEMS / "sarkar2010.toml",
                             {"modal", "response", "simulate", "continuation", "sweep"},
                             tmp_path / "paper.toml")
    assert main(["run", str(problem), "--out", str(tmp_path / "out")]) == 0
    line = next(ln for ln in capsys.readouterr().out.splitlines()
                if ln.startswith("  x=0.4745 m  1X..3X"))
    nums = [float(v) for v in re.findall(r"[-\d.e+]+(?= |$)", line.split("um:")[1])]
    major, y, z = np.array(nums[:3]), np.array(nums[3:6]), np.array(nums[6:9])
    orb = rc.load_problem(problem)  # the same orbit, sampled
    eq = rc.static(orb.rotor, speed=500.0)
    per = rc.periodic_orbit(orb.rotor, equilibrium=eq)
    h = per.harmonics(0.4745, 3)
    np.testing.assert_allclose(y, 1e6 * h.amplitude[:, 0], rtol=1e-3)  # 4 printed digits
    np.testing.assert_allclose(z, 1e6 * h.amplitude[:, 1], rtol=1e-3)
    theta = np.linspace(0.0, 2 * np.pi, 20001)
    for k in range(3):  # the largest displacement of the k-th harmonic's ellipse
        dy = h.amplitude[k, 0] * np.cos(theta + h.phase[k, 0])
        dz = h.amplitude[k, 1] * np.cos(theta + h.phase[k, 1])
        assert major[k] == pytest.approx(1e6 * np.hypot(dy, dz).max(), rel=1e-3)
        assert major[k] >= max(y[k], z[k]) * (1 - 1e-3)


def test_help_shows_defaults_as_typed_and_no_retired_names(capsys):
    with pytest.raises(SystemExit):
        main(["identify", "--help"])
    text = " ".join(capsys.readouterr().out.split())
    assert "(default misalignment unbalance)" in text and "('misalignment'" not in text
    assert "{nested,simultaneous}" in text and "reduced" not in text


def test_a_retired_choice_is_still_accepted_from_a_file():
    opts = rc.analyses.ANALYSES["identify"].options.from_table({"approach": "reduced"})
    assert opts.approach == "reduced"  # identify() maps it to "nested" with a warning
    with pytest.raises(rc.ModelError, match="'nestd' is not one of 'nested', 'simultaneous'"):
        rc.analyses.ANALYSES["identify"].options.from_table({"approach": "nestd"})


def test_a_slow_analysis_on_finite_films_prints_how_to_speed_it_up(tmp_path, capsys,
                                                                   monkeypatch):
    import rotorcas.runner as runner

    text = (PROBLEMS / "sarkar2010_finite.toml").read_text().replace("grid = [48, 8]",
                                                                     "grid = [24, 4]")
    head = text.split("\n[static]", 1)[0]
    problem = tmp_path / "finite.toml"
    problem.write_text(head + "\n[static]\nspeed = 500.0\n")
    monkeypatch.setattr(runner, "SLOW", 0.0)  # every analysis counts as slow
    assert main(["run", str(problem), "--out", str(tmp_path / "out")]) == 0
    hint = [ln for ln in capsys.readouterr().out.splitlines() if ln.startswith("hint:")]
    assert len(hint) == 1 and 'model = "tabulated"' in hint[0] and "x = 0.2205 m" in hint[0]
    monkeypatch.setattr(runner, "SLOW", 3600.0)
    assert main(["run", str(problem), "--out", str(tmp_path / "out2")]) == 0
    assert "hint:" not in capsys.readouterr().out


def test_hopf_prints_the_onset_and_its_kind(tmp_path, capsys):
    assert main(["hopf", str(PROBLEMS / "jeffcott.toml"), "--out", str(tmp_path / "out")]) == 0
    out = capsys.readouterr().out
    h = rc.hopf(rc.load_problem(PROBLEMS / "jeffcott.toml").rotor, speeds=(600.0, 1000.0))
    assert f"hopf: whirl onset at {h.speed:.6g} rad/s" in out and "subcritical" in out
    rho = 1e6 * float(h.amplitude(0.995 * h.speed)[h.reference_journal])
    assert f"0.5 % below it its semi-major axis at x = 0.5 m is {rho:.3g} um" in out
    import json

    s = json.loads((tmp_path / "out" / "summary.json").read_text())["hopf"]
    assert s["kind"] == "subcritical" and s["speed_rad_s"] == pytest.approx(h.speed, rel=1e-12)
    assert (tmp_path / "out" / "hopf.png").stat().st_size > 1000
