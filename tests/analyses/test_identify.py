"""``[identify]`` / ``rotorcas identify PROBLEM --data CSV``: the table is checked through its
declaration, the data file is found, and the command recovers the paper example's
misalignment from the shipped measurements within their standard errors."""

from __future__ import annotations

import importlib.util
import json
from pathlib import Path

import numpy as np
import pytest

import rotorcas as rc
from rotorcas.cli import main
from rotorcas.identification import run_identify

PROBLEMS = Path(__file__).resolve().parents[2] / "problems"
IDENT = PROBLEMS / "sarkar2010_identify.toml"
DATA = PROBLEMS / "data" / "sarkar2010_measurements.csv"
TEXT = IDENT.read_text()
TABLE = ('[identify]\ndata = "data/sarkar2010_measurements.csv"    # relative to this file\n'
         'unknowns = ["misalignment", "unbalance"]\noffsets = ["parallel_y", "angular_z"]\n')
# what the measurements were made with (problems/sarkar2010.toml)
TRUTH = {"parallel_y@0.03": 1e-3, "angular_z@0.03": 0.0, "unbalance_c@0.4745": 1.25e-4,
         "unbalance_s@0.4745": 0.0}


def variant(tmp_path: Path, table: str, name: str = "p.toml") -> Path:
    assert TABLE in TEXT
    p = tmp_path / name
    p.write_text(TEXT.replace(TABLE, table))
    return p


def test_the_shipped_problem_checks():
    assert main(["check", str(IDENT)]) == 0


# (table, key named, words of the message)
BAD = [
    ('[identify]\nunknowns = ["misalign"]\n', "unknowns", "'misalign' is not one of"),
    ('[identify]\nunknowns = []\n', "unknowns", "non-empty list"),
    ('[identify]\noffsets = ["parallel_x"]\n', "offsets", "'parallel_x' is not one of"),
    ("[identify]\nbounds = {parallel_y = [1e-3, -1e-3]}\n", "bounds", "lower must be below"),
    ('[identify]\nbounds = {parallel_y = "wide"}\n', "bounds", "[lower, upper]"),
    ('[identify]\nstart = {parallel_y = "one"}\n', "start", "finite number"),
    ("[identify]\nstarts = 0\n", "starts", ">= 1"),
    ('[identify]\napproach = "simultanous"\n', "approach", "did you mean 'simultaneous'"),
    ("[identify]\ndata = 5\n", "data", "string"),
    ("[identify]\nrank_tol = 2.0\n", "rank_tol", "< 1"),
    ("[identify]\ncouplings = []\n", "couplings", "at least 1"),
    ("[identify]\nsped = 3\n", "sped", "not a known key"),
    ("[identify]\nmisfit_p = 0.0\n", "misfit_p", "> 0"),
]


@pytest.mark.parametrize(("table", "key", "words"), BAD)
def test_bad_tables_exit_2_naming_file_table_and_key(tmp_path, capsys, table, key, words):
    p = variant(tmp_path, table, "bad.toml")
    assert main(["check", str(p)]) == 2
    err = capsys.readouterr().err
    assert f"bad.toml: [identify] key '{key}'" in err and words in err, err


@pytest.fixture(scope="module")
def identified(tmp_path_factory):
    root = tmp_path_factory.mktemp("ident")
    out = root / "out"
    # the data file given on the command line, relative to the current folder
    assert main(["identify", str(IDENT), "--data", str(DATA), "--out", str(out),
                 "--quiet"]) == 0
    return out, json.loads((out / "summary.json").read_text())["identify"]


def test_identify_from_the_command_recovers_the_misalignment(identified):
    _, s = identified
    assert s["identifiable"] is True and s["fisher_rank"] == 4
    est = {u["name"]: u for u in s["unknowns"]}
    assert set(est) == set(TRUTH)
    for name, truth in TRUTH.items():
        v, e = est[name]["estimate"], est[name]["standard_error"]
        assert abs(v - truth) <= 3 * e, (name, v, truth, e)
    # and the error bars are tight enough to say something (2 % noise)
    assert est["parallel_y@0.03"]["standard_error"] < 0.05e-3
    assert est["unbalance_c@0.4745"]["standard_error"] < 0.05 * 1.25e-4
    assert s["chi2"] / s["dof"] < 3


def test_the_command_writes_what_run_identify_writes(identified, tmp_path):
    out, s = identified
    fit = run_identify(rc.load_problem(IDENT), DATA, tmp_path,
                       offsets=("parallel_y", "angular_z"))
    mine = fit.summary()
    assert mine.pop("time_s") > 0 and s.pop("time_s") > 0 and s.pop("wall_time_s") > 0
    assert json.loads(json.dumps(mine)) == s
    for f in ("identification.csv", "identification_residuals.csv"):
        assert (tmp_path / f).read_text() == (out / f).read_text(), f
    for f in ("identification_spectra.png", "identification_static.png"):
        assert (out / f).stat().st_size > 1000


def test_run_finds_the_tables_data_file_from_any_folder(tmp_path, monkeypatch, capsys):
    monkeypatch.chdir(tmp_path)   # data = "data/..." is relative to the problem file
    assert main(["run", str(IDENT), "--out", "o"]) == 0
    out = capsys.readouterr().out
    assert "parallel_y@0.03" in out
    # the goodness of fit and what the error bars assume are in the command's output
    assert "fit: chi2 = " in out and "on 38 degrees of freedom" in out and "p = " in out
    assert "assume the model is right" in out and "MISFIT" not in out
    s = json.loads((tmp_path / "o" / "summary.json").read_text())
    assert s["identify"]["identifiable"] is True
    assert s["identify"]["fit_ok"] is True and s["identify"]["dof"] == 38


def test_run_skips_identify_without_a_data_file(tmp_path, capsys):
    p = variant(tmp_path, '[identify]\noffsets = ["parallel_y", "angular_z"]\n')
    out = tmp_path / "o"
    assert main(["run", str(p), "--out", str(out)]) == 0
    assert "identify: skipped" in capsys.readouterr().out
    s = json.loads((out / "summary.json").read_text())["identify"]
    assert s["skipped"] is True and "--data" in s["reason"]
    assert not list(out.glob("identification*"))


def test_the_subcommand_without_data_is_an_error_naming_the_key(tmp_path, capsys):
    p = variant(tmp_path, '[identify]\noffsets = ["parallel_y", "angular_z"]\n', "nodata.toml")
    assert main(["identify", str(p), "--out", str(tmp_path / "o")]) == 2
    err = capsys.readouterr().err
    assert "nodata.toml: [identify] key 'data'" in err and "--data" in err
    assert main(["identify", str(p), "--data", str(tmp_path / "missing.csv"),
                 "--out", str(tmp_path / "o")]) == 2
    assert "missing.csv is not a file" in capsys.readouterr().err


def test_the_measurements_are_what_the_kept_script_makes(tmp_path):
    path = PROBLEMS / "data" / "make_sarkar2010_measurements.py"
    spec = importlib.util.spec_from_file_location("make_meas", path)
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    made = rc.identify.read_measurements(mod.main(tmp_path / "m.csv"))
    shipped = rc.identify.read_measurements(DATA)
    # the same data to a millionth of their noise; not 1e-9 relative: the smallest entries
    # (3X amplitudes of ~1e-13 m beside an orbit of ~1e-5 m) carry the forward model's
    # round-off, ~1e-16 of the orbit, i.e. ~1e-9 of themselves and so of their sigma
    tol = 1e-6 * shipped.sigma
    np.testing.assert_array_less(np.abs(made.value - shipped.value), tol)
    np.testing.assert_array_less(np.abs(made.phase - shipped.phase) * shipped.value, tol)
    np.testing.assert_allclose(made.sigma, shipped.sigma, rtol=1e-6)
    assert mod.TRUTH == TRUTH


def test_flags_name_the_unknowns(tmp_path):
    p = variant(tmp_path, "[identify]\n")
    out = tmp_path / "o"
    assert main(["identify", str(p), "--data", str(DATA), "--offsets", "parallel_y",
                 "angular_z", "--out", str(out), "--quiet"]) == 0
    s = json.loads((out / "summary.json").read_text())["identify"]
    assert [u["name"] for u in s["unknowns"]] == list(TRUTH)
    assert main(["identify", str(p), "--data", str(DATA), "--offsets", "parallel_w",
                 "--out", str(out), "--quiet"]) == 2
