"""The Campbell section of summary.json carries the stability (instability onsets, log
decrements at the critical speeds) and the run draws the mode shapes with the rotor's
bearings, disks and supports."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest

import rotorcas as rc
from rotorcas.analyses import ANALYSES, Context
from rotorcas.cli import main

PROBLEMS = Path(__file__).resolve().parents[2] / "problems"


@pytest.fixture(scope="module")
def jeffcott():
    return rc.load_problem(PROBLEMS / "jeffcott.toml")


def test_campbell_summary_lists_the_whirl_onset_and_the_damping(jeffcott, tmp_path, capsys):
    out = tmp_path / "c"
    assert main(["campbell", str(PROBLEMS / "jeffcott.toml"), "--out", str(out)]) == 0
    assert "becomes unstable at 809.32 rad/s" in capsys.readouterr().out
    s = json.loads((out / "summary.json").read_text())["campbell"]
    camp = rc.campbell(jeffcott.rotor, np.linspace(100.0, 1200.0, 23), n_modes=6)
    assert [o["speed_rad_s"] for o in s["instability_onset"]] == [
        o.speed for o in camp.instability_onset]
    onset = s["instability_onset"][0]
    # the oil-whirl threshold of jeffcott.toml (the continuation's Neimark-Sacker point)
    assert onset["speed_rad_s"] == pytest.approx(809.32, abs=0.01)
    assert onset["whirl"] == "forward" and onset["becomes"] == "unstable"
    assert s["stable"][0] is True and s["stable"][-1] is False
    # the log decrement at each critical speed is the branch's mode there (a second,
    # independent modal solve at that speed)
    assert len(s["critical_speeds"]) == len(camp.critical_speeds) >= 2
    for row in s["critical_speeds"]:
        m = rc.modal(jeffcott.rotor, row["speed_rad_s"])
        k = int(np.argmin(np.abs(m.frequencies - row["order"] * row["speed_rad_s"])))
        assert m.whirl[k] == row["whirl"]
        np.testing.assert_allclose(row["log_decrement"], m.log_decrements[k], rtol=1e-6)


def test_campbell_figure_units_come_from_the_table(jeffcott):
    decl = ANALYSES["campbell"]
    ctx = Context(jeffcott)
    opts = jeffcott.options("campbell", {"frequency_units": "rpm", "points": 4})
    camp = decl.run(ctx, opts)
    kw = decl.figure_kw(ctx)
    assert kw == {"frequency_units": "rpm"}
    ax = camp.plot(**kw)["campbell"].axes[0]
    assert "rpm" in ax.get_xlabel()
    np.testing.assert_allclose(ax.get_xlim()[1], rc.to_rpm(1200.0), rtol=1e-12)


def test_the_run_draws_the_mode_shapes_with_the_rotor(jeffcott):
    decl = ANALYSES["modal"]
    ctx = Context(jeffcott)
    modes = decl.run(ctx, jeffcott.options("modal"))
    kw = decl.figure_kw(ctx)
    assert kw["rotor"] is jeffcott.rotor
    fig = modes.plot(**kw)["mode_shapes"]
    gids = {line.get_gid() for ax in fig.axes for line in ax.lines}
    assert {"bearing", "disk"} <= gids
    assert "bearing" not in {line.get_gid() for ax in modes.plot()["mode_shapes"].axes
                             for line in ax.lines}


def test_modal_summary_says_whether_and_how_the_rotor_is_stable(jeffcott, tmp_path, capsys):
    """summary.json's modal section carries the verdict and what it was judged from: every
    eigenvalue on a small model; on the 408-DOF train with n_modes the lowest roots and the
    proof for the others, unstable at 1000 rad/s (as the full decomposition says)."""
    out = tmp_path / "m"
    assert main(["modal", str(PROBLEMS / "jeffcott.toml"), "--speed", "500", "--out",
                 str(out)]) == 0
    assert capsys.readouterr().out.count("; stable") == 1
    s = json.loads((out / "summary.json").read_text())["modal"]
    assert s["stable"] is True and s["stability_from"] == "every eigenvalue"
    train = rc.load_problem(PROBLEMS / "industrial_train.toml")
    for speed, verdict in ((300.0, True), (1000.0, False)):
        summary = rc.modal(train.rotor, speed, n_modes=6).summary()
        assert summary["stable"] is verdict
        assert summary["stability_from"] == (
            "the lowest roots, and a proof that the others cannot grow" if verdict
            else "a growing root among the lowest")
