"""Speeds in rpm and Hz in problem files (``speed_rpm``, ``speeds_hz``, "4775rpm") and on the
command line (``--speed 4775rpm``) give the rad/s numbers; bad unit strings and two spellings
of one speed exit 2 naming the key."""

from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np
import pytest

import rotorcas as rc
from rotorcas.analyses import ANALYSES
from rotorcas.cli import main

PROBLEMS = Path(__file__).resolve().parents[2] / "problems"
JEFFCOTT = (PROBLEMS / "jeffcott.toml").read_text()
STATIC = "[static]\nspeed = 500.0\n"
CAMPBELL = "[campbell]\nspeeds = [100.0, 1200.0]\npoints = 23\nn_modes = 6\n"
W = rc.rpm(4775.0)                # 4775 rpm in rad/s (500.037)


def problem(tmp_path: Path, static: str = STATIC, campbell: str = CAMPBELL,
            name: str = "p.toml") -> Path:
    """jeffcott.toml with only the [static] and [campbell] tables, as given."""
    text = JEFFCOTT.split("[static]")[0] + static + "\n" + campbell
    p = tmp_path / name
    p.write_text(text)
    return p


def run(args: list[str], out: Path) -> dict:
    assert main([*args, "--out", str(out), "--quiet"]) == 0
    return json.loads((out / "summary.json").read_text())


def test_the_spellings_are_the_same_speed(tmp_path):
    want = {"speed_rpm = 4775.0": W, "speed_hz = 79.5": 79.5 * 2 * math.pi,
            "speed_Hz = 79.5": 79.5 * 2 * math.pi, 'speed = "4775rpm"': W,
            'speed = "79.5 Hz"': 79.5 * 2 * math.pi, 'speed = "500rad/s"': 500.0}
    for line, w in want.items():
        prob = rc.load_problem(problem(tmp_path, f"[static]\n{line}\n"))
        # exactly the conversion of rotorcas.units
        assert prob.options("static").speed == pytest.approx(w, rel=1e-15), line


def test_rpm_in_the_file_gives_the_rad_s_numbers(tmp_path):
    a = run(["static", str(problem(tmp_path, f"[static]\nspeed = {W!r}\n", name="a.toml"))],
            tmp_path / "a")["static"]
    b = run(["static", str(problem(tmp_path, "[static]\nspeed_rpm = 4775.0\n",
                                   name="b.toml"))], tmp_path / "b")["static"]
    assert b["speed_rad_s"] == a["speed_rad_s"]
    for k in ("y_m", "z_m", "eccentricity", "F_J0_N"):
        np.testing.assert_allclose(b["bearings"][0][k], a["bearings"][0][k], rtol=1e-13)
    np.testing.assert_allclose(b["bearings"][1]["K_N_per_m"], a["bearings"][1]["K_N_per_m"],
                               rtol=1e-12)


def test_hz_campbell_in_the_file_and_on_the_command_line(tmp_path):
    lo, hi = 100.0, 1200.0
    ref = rc.campbell(rc.load_problem(PROBLEMS / "jeffcott.toml").rotor,
                      np.linspace(lo, hi, 5), n_modes=3)
    hz = f"[campbell]\nspeeds_hz = [{lo / (2 * math.pi)!r}, {hi / (2 * math.pi)!r}]\n" \
         "points = 5\nn_modes = 3\n"
    a = run(["campbell", str(problem(tmp_path, campbell=hz))], tmp_path / "a")["campbell"]
    b = run(["campbell", str(problem(tmp_path)), "--speeds", f"{lo / (2 * math.pi)!r}Hz",
             f"{hi * 30 / math.pi!r} rpm", "--points", "5", "--n-modes", "3"],
            tmp_path / "b")["campbell"]
    for s in (a, b):
        np.testing.assert_allclose(s["critical_speeds_rad_s"],
                                   [c.speed for c in ref.critical_speeds], rtol=1e-9)
        np.testing.assert_allclose([o["speed_rad_s"] for o in s["instability_onset"]],
                                   [o.speed for o in ref.instability_onset], rtol=1e-9)


def test_speed_flags_with_units_give_the_rad_s_numbers(tmp_path):
    p = problem(tmp_path)
    a = run(["static", str(p), "--speed", repr(W)], tmp_path / "a")["static"]
    b = run(["static", str(p), "--speed", "4775rpm"], tmp_path / "b")["static"]
    c = run(["static", str(p), "--speed", f"{4775.0 / 60.0!r}Hz"], tmp_path / "c")["static"]
    for s in (b, c):
        np.testing.assert_allclose(s["speed_rad_s"], a["speed_rad_s"], rtol=1e-15)
        np.testing.assert_allclose(s["bearings"][0]["F_J0_N"], a["bearings"][0]["F_J0_N"],
                                   rtol=1e-12)


def test_a_flag_replaces_every_spelling_of_its_key_in_the_file(tmp_path):
    p = problem(tmp_path, "[static]\nspeed_rpm = 3000.0\n")
    s = run(["static", str(p), "--speed", "500"], tmp_path / "o")["static"]
    assert s["speed_rad_s"] == 500.0


def test_response_speeds_in_rpm_give_the_rad_s_response(tmp_path):
    j = JEFFCOTT.split("[response]")[0]
    rad = tmp_path / "rad.toml"
    rad.write_text(j + "[response]\nspeeds = [300.0, 900.0]\npoints = 7\n")
    rpm = tmp_path / "rpm.toml"
    rpm.write_text(j + f"[response]\nspeeds_rpm = [{300 * 30 / math.pi!r}, "
                   f"{900 * 30 / math.pi!r}]\npoints = 7\n")
    run(["response", str(rad)], tmp_path / "a")
    run(["response", str(rpm)], tmp_path / "b")
    run(["response", str(rad), "--speeds", f"{300 / (2 * math.pi)!r}Hz",
         f"{900 / (2 * math.pi)!r}Hz"], tmp_path / "c")
    a = np.genfromtxt(tmp_path / "a" / "response.csv", delimiter=",", names=True, dtype=None,
                      encoding="utf-8")
    for d in ("b", "c"):
        b = np.genfromtxt(tmp_path / d / "response.csv", delimiter=",", names=True,
                          dtype=None, encoding="utf-8")
        np.testing.assert_allclose(b["speed_rad_s"], a["speed_rad_s"], rtol=1e-13)
        np.testing.assert_allclose(b["amplitude_0pk_m"], a["amplitude_0pk_m"], rtol=1e-9)
        np.testing.assert_allclose(b["phase_lag_deg"], a["phase_lag_deg"], rtol=0, atol=1e-7)


# (file's [static] table, key named, words)
BAD_FILE = [
    ('[static]\nspeed = "500rpmm"\n', "key 'speed'", "unknown speed unit 'rpmm'"),
    ('[static]\nspeed = "fast"\n', "key 'speed'", "cannot read 'fast' as a speed"),
    ('[static]\nspeed_rpm = "4775"\n', "key 'speed_rpm'", "the unit, rpm, is in the key"),
    ('[static]\nspeed_rpm = "4775rpm"\n', "key 'speed_rpm'", "expected a number"),
    ("[static]\nspeed = 500.0\nspeed_rpm = 4775.0\n", "keys 'speed' and 'speed_rpm'",
     "once"),
    ("[static]\nspeed_hz = 80.0\nspeed_Hz = 80.0\n", "keys 'speed_hz' and 'speed_Hz'", "once"),
    ("[static]\nspeed_hz = -80.0\n", "key 'speed_hz'", ">= 0"),
    ("[static]\nspeed_rpm = true\n", "key 'speed_rpm'", "number"),
    ("[static]\nspeed_krpm = 4.0\n", "key 'speed_krpm'", "not a known key"),
]


@pytest.mark.parametrize(("table", "key", "words"), BAD_FILE)
def test_bad_speeds_in_the_file_exit_2_naming_the_key(tmp_path, capsys, table, key, words):
    p = problem(tmp_path, table, name="bad.toml")
    assert main(["check", str(p)]) == 2
    err = capsys.readouterr().err
    assert f"bad.toml: [static] {key}" in err and words in err, err


BAD_CAMPBELL = [
    ('[campbell]\nspeeds = ["100rpm", "x"]\n', "key 'speeds[1]'", "cannot read 'x'"),
    ('[campbell]\nspeeds_rpm = [1000.0, "2000"]\n', "key 'speeds_rpm[1]'", "in the key"),
    ('[campbell]\nspeeds_hz = "fast"\n', "key 'speeds_hz'", "list"),
    ("[campbell]\nspeeds_rpm = [5000.0, 1000.0]\n", "key 'speeds_rpm'", "increase"),
]


@pytest.mark.parametrize(("table", "key", "words"), BAD_CAMPBELL)
def test_bad_speed_lists_exit_2_naming_the_key(tmp_path, capsys, table, key, words):
    p = problem(tmp_path, campbell=table, name="bad.toml")
    assert main(["check", str(p)]) == 2
    err = capsys.readouterr().err
    assert f"bad.toml: [campbell] {key}" in err and words in err, err


@pytest.mark.parametrize(("args", "key", "words"), [
    (["static", "--speed", "4775rpmm"], "key 'speed'", "unknown speed unit 'rpmm'"),
    (["static", "--speed", "quick"], "key 'speed'", "cannot read 'quick'"),
    (["campbell", "--speeds", "100", "9e9e9"], "key 'speeds[1]'", "cannot read"),
    (["response", "--speeds", "100rpm", "5000 knots"], "key 'speeds[1]'", "unknown speed unit"),
    (["response", "--shape-speed", "12 furlongs"], "key 'shape_speed'", "unknown speed unit"),
])
def test_bad_unit_flags_exit_2_naming_the_key(tmp_path, capsys, args, key, words):
    cmd, *flags = args
    assert main([cmd, str(PROBLEMS / "jeffcott.toml"), *flags, "--out",
                 str(tmp_path / "o")]) == 2
    err = capsys.readouterr().err
    assert f"[{cmd}] (with the command-line flags) {key}" in err and words in err, err


def test_every_speed_option_takes_the_spellings():
    # every option in rad/s of every analysis: speed, speeds, operating_range, step, ...
    for name, decl in ANALYSES.items():
        for key in decl.options.speed_keys():
            for suffix in ("_rpm", "_hz", "_Hz"):
                assert key + suffix in decl.options.accepted_keys(), (name, key)
    assert "speed" in ANALYSES["static"].options.speed_keys()
    assert "operating_range" in ANALYSES["response"].options.speed_keys()


def test_the_figures_of_one_run_share_the_unit_a_table_states():
    """sarkar2010.toml asks for rpm in [response]: its Bode was in rpm and the continuation's
    response curves in rad/s.  A table without frequency_units takes the run's unit."""
    from rotorcas.analyses import ANALYSES, Context

    sarkar = rc.load_problem(PROBLEMS / "sarkar2010.toml")
    planned = {n: sarkar.options(n) for n in ("response", "continuation")}
    ctx = Context(sarkar, planned=planned)
    for name in ("response", "continuation"):
        ctx.options[name] = planned[name]
        assert ANALYSES[name].figure_kw(ctx)["frequency_units"] == "rpm"
    # the continuation alone still follows the file's [response] table
    alone = Context(sarkar, planned={"continuation": planned["continuation"]})
    alone.options["continuation"] = planned["continuation"]
    assert ANALYSES["continuation"].figure_kw(alone) == {"frequency_units": "rpm"}
    # a table that states its own unit keeps it; a file that states none draws rad/s
    own = sarkar.options("continuation", {"frequency_units": "Hz"})
    alone.options["continuation"] = own
    assert ANALYSES["continuation"].figure_kw(alone) == {"frequency_units": "Hz"}
    jeff = rc.load_problem(PROBLEMS / "jeffcott.toml")
    ctx = Context(jeff, planned={n: jeff.options(n) for n in ("campbell", "continuation")})
    ctx.options.update(ctx.planned)
    assert ANALYSES["campbell"].figure_kw(ctx) == {"frequency_units": "rad/s"}
    assert ANALYSES["continuation"].figure_kw(ctx) == {"frequency_units": "rad/s"}
