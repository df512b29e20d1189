"""``[response]`` / ``rotorcas response``: the table is checked through its declaration, the
command writes what ``UnbalanceResponse.save`` writes, and its numbers are the API's."""

from __future__ import annotations

import csv
import json
import math
from pathlib import Path

import numpy as np
import pytest

import rotorcas as rc
from rotorcas.analyses import ANALYSES, Context
from rotorcas.cli import main

PROBLEMS = Path(__file__).resolve().parents[2] / "problems"
JEFFCOTT = (PROBLEMS / "jeffcott.toml").read_text()
TABLE = "[response]\nspeeds = [100.0, 1200.0]\npoints = 111\noperating_range = [550.0, 650.0]\n"


def jeffcott(tmp_path: Path, table: str, name: str = "p.toml") -> Path:
    """jeffcott.toml with its [response] table replaced by ``table``."""
    assert TABLE in JEFFCOTT
    p = tmp_path / name
    p.write_text(JEFFCOTT.replace(TABLE, table))
    return p


GOOD = [
    "[response]\nspeeds = [100.0, 300.0, 500.0]\n",
    "[response]\nspeeds_rpm = [1000.0, 9000.0]\npoints = 5\n",
    "[response]\nspeeds_hz = [20.0, 150.0]\npoints = 5\noperating_range_hz = [90.0, 100.0]\n",
    '[response]\nspeeds = [100.0, 900.0]\npoints = 5\nprobes = [[0.25, 0.0], [0.25, "major"],'
    ' [0.0, 1.5707963, "left Z"]]\namplitude = "pk-pk"\n',
    '[response]\nspeeds = ["1000rpm", "90Hz"]\nprobes = [{x = 0.25, angle_deg = 45.0, '
    'name = "disk 45"}, {x = 0.5, angle = "minor"}]\nfrequency_units = "Hz"\n',
    '[response]\nspeeds = [400.0, 700.0]\npoints = 3\nnonlinearity = "film"\n'
    'shape_speed_rpm = 5000.0\n',
]


@pytest.mark.parametrize("table", GOOD)
def test_good_tables_pass_check(tmp_path, capsys, table):
    assert main(["check", str(jeffcott(tmp_path, table))]) == 0
    assert "response" in capsys.readouterr().out


# (table, key named, words of the message)
BAD = [
    ("[response]\npoints = 5\n", "speeds", "missing"),
    ("[response]\nspeeds = [100.0, 900.0]\nspeeds_rpm = [1000.0, 9000.0]\n",
     "'speeds' and 'speeds_rpm'", "once"),
    ("[response]\nspeed = [100.0, 900.0]\n", "speed", "did you mean 'speeds'"),
    ("[response]\nspeeds = [900.0, 100.0]\n", "speeds", "increase"),
    ("[response]\nspeeds = [100.0, 500.0, 900.0]\npoints = 9\n", "points", "first, last"),
    ("[response]\nspeeds = [100.0, 900.0]\npoints = 2\n", "points", ">= 3"),
    ('[response]\nspeeds = [100.0, 900.0]\namplitude = "peak"\n', "amplitude", "'pk-pk'"),
    ('[response]\nspeeds = [100.0, 900.0]\nnonlinearity = "lineer"\n', "nonlinearity",
     "did you mean 'linear'"),
    ("[response]\nspeeds = [100.0, 900.0]\noperating_range = [700.0]\n", "operating_range",
     "exactly 2"),
    ("[response]\nspeeds = [100.0, 900.0]\noperating_range_rpm = [7000.0, 6000.0]\n",
     "operating_range_rpm", "min <= max"),
    ('[response]\nspeeds = [100.0, 900.0]\nprobes = [[0.25, "sideways"]]\n', "probes",
     "probes[0] angle"),
    ("[response]\nspeeds = [100.0, 900.0]\nprobes = [{x = 0.25, angle = 1.0, angle_deg = 5.0}]"
     "\n", "probes", "one of angle"),
    ('[response]\nspeeds = [100.0, 900.0]\nprobes = "disk"\n', "probes", "non-empty list"),
    ('[response]\nspeeds = [100.0, 900.0]\nfrequency_units = "rps"\n', "frequency_units",
     "'rpm'"),
    ('[response]\nspeeds = ["100rpm", "9krpm"]\n', "speeds[1]", "unknown speed unit 'krpm'"),
    ('[response]\nspeeds = ["100rpm", "fast"]\n', "speeds[1]", "cannot read 'fast'"),
]


@pytest.mark.parametrize(("table", "key", "words"), BAD)
def test_bad_tables_exit_2_naming_file_table_and_key(tmp_path, capsys, table, key, words):
    p = jeffcott(tmp_path, table, "bad.toml")
    assert main(["check", str(p)]) == 2
    err = capsys.readouterr().err
    assert "bad.toml: [response]" in err and key in err and words in err, err


def test_a_probe_off_the_rotor_is_named_when_the_analysis_runs(tmp_path, capsys):
    p = jeffcott(tmp_path, "[response]\nspeeds = [100.0, 900.0]\nprobes = [[0.27, 0.0]]\n",
                 "off.toml")
    assert main(["response", str(p), "--out", str(tmp_path / "o"), "--quiet"]) == 2
    err = capsys.readouterr().err
    assert "off.toml: [response] key 'probes'" in err and "0.27" in err


@pytest.fixture(scope="module")
def ran(tmp_path_factory):
    root = tmp_path_factory.mktemp("resp")
    out = root / "out"
    assert main(["response", str(PROBLEMS / "jeffcott.toml"), "--out", str(out), "--quiet"]) == 0
    prob = rc.load_problem(PROBLEMS / "jeffcott.toml")
    resp = rc.unbalance_response(prob.rotor, np.linspace(100.0, 1200.0, 111),
                                 operating_range=(550.0, 650.0))
    return out, resp


def test_the_command_writes_what_save_writes(ran, tmp_path):
    out, resp = ran
    paths = resp.save(tmp_path)
    names = {p.name for p in paths}
    assert {"response.json", "response.csv", "response.npz", "response_bode.png",
            "response_polar.png", "response_deflected_shape.png", "response_api684.png"} == names
    for p in paths:
        ran_p = out / p.name
        if p.suffix in (".csv", ".json"):
            assert p.read_text() == ran_p.read_text(), p.name
        elif p.suffix == ".npz":
            with np.load(p) as a, np.load(ran_p) as b:
                for k in a.files:
                    np.testing.assert_array_equal(a[k], b[k])
        else:
            assert ran_p.stat().st_size > 1000
    sec = json.loads((out / "summary.json").read_text())["response"]
    sec.pop("wall_time_s")
    assert sec == json.loads((tmp_path / "response.json").read_text())


def test_summary_carries_the_api684_table_and_the_csv_is_tidy(ran):
    out, resp = ran
    sec = json.loads((out / "summary.json").read_text())["response"]
    rows = sec["api684"]
    assert rows and len(rows) == len(resp.critical_speeds)
    for row, c in zip(rows, resp.critical_speeds, strict=True):
        assert row["critical_speed_rad_s"] == c.speed
        assert row["critical_speed_rpm"] == pytest.approx(c.speed * 30 / math.pi, rel=1e-14)
        assert {"amplification_factor", "required_separation_margin_percent",
                "actual_separation_margin_percent", "margin_ok"} <= set(row)
    with (out / "response.csv").open() as fh:
        table = list(csv.DictReader(fh))
    assert list(table[0]) == ["speed_rad_s", "speed_rpm", "probe", "x_m", "angle_deg",
                              "amplitude_0pk_m", "phase_lag_deg"]
    assert len(table) == 111 * len(resp.probes)   # one row per speed and probe
    first = resp.probes[0]
    amp = np.array([float(r["amplitude_0pk_m"]) for r in table if r["probe"] == first.name])
    np.testing.assert_allclose(amp, resp.amplitude(first), rtol=6e-10)


def test_flags_set_the_amplitude_kind_and_the_speeds(tmp_path):
    out = tmp_path / "pk"
    assert main(["response", str(PROBLEMS / "jeffcott.toml"), "--out", str(out), "--quiet",
                 "--speeds", "300", "700", "--points", "5", "--amplitude", "pk-pk"]) == 0
    with (out / "response.csv").open() as fh:
        table = list(csv.DictReader(fh))
    assert "amplitude_pkpk_m" in table[0] and len(table) == 5 * 6
    resp = rc.unbalance_response(rc.load_problem(PROBLEMS / "jeffcott.toml").rotor,
                                 np.linspace(300.0, 700.0, 5))
    p = resp.probes[0]
    got = [float(r["amplitude_pkpk_m"]) for r in table if r["probe"] == p.name]
    np.testing.assert_allclose(got, 2 * resp.amplitude(p), rtol=6e-10)


def test_figure_options_reach_the_figures(tmp_path):
    prob = rc.load_problem(jeffcott(
        tmp_path, '[response]\nspeeds_rpm = [2000.0, 8000.0]\npoints = 7\n'
        'frequency_units = "rpm"\nshape_speed_rpm = 5000.0\n'))
    decl = ANALYSES["response"]
    ctx = Context(prob)
    resp = decl.run(ctx, prob.options("response"))
    kw = decl.figure_kw(ctx)
    assert kw.pop("rotor") is ctx.rotor  # the deflected shape draws the disks
    assert kw == {"frequency_units": "rpm", "speed": pytest.approx(rc.rpm(5000.0), rel=1e-15)}
    figs = resp.plot(**kw, rotor=ctx.rotor)
    assert "rpm" in figs["bode"].axes[-1].get_xlabel()
    np.testing.assert_allclose(resp.speeds, np.linspace(rc.rpm(2000.0), rc.rpm(8000.0), 7),
                               rtol=1e-15)


def test_probes_from_the_table_are_the_apis(tmp_path):
    prob = rc.load_problem(jeffcott(
        tmp_path, '[response]\nspeeds = [300.0, 500.0, 700.0]\nprobes = [{x = 0.25, '
        'angle_deg = 30.0, name = "d30"}, [0.5, "major"]]\n'))
    resp = ANALYSES["response"].run(Context(prob), prob.options("response"))
    ref = rc.unbalance_response(prob.rotor, [300.0, 500.0, 700.0],
                                probes=[(0.25, math.radians(30.0), "d30"), (0.5, "major")])
    assert [p.name for p in resp.probes] == ["d30", "x=0.5m major"]
    for p in ref.probes:
        np.testing.assert_array_equal(resp.amplitude(p.name), ref.amplitude(p))
        np.testing.assert_array_equal(resp.phase(p.name), ref.phase(p))
