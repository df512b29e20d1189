"""Analysis settings are validated through their declarations, before anything runs; the
CLI's flags come from the options; internal errors are not reported as bad input."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest

import rotorcas as rc
from rotorcas.analyses import ANALYSES, OptionError, speed_spellings
from rotorcas.analyses.simulate import SimulateOptions
from rotorcas.cli import main

PROBLEMS = Path(__file__).resolve().parents[2] / "problems"
FILES = sorted(PROBLEMS.glob("*.toml"))
PAPER = (PROBLEMS / "sarkar2010.toml").read_text()


@pytest.mark.parametrize("path", FILES, ids=lambda p: p.stem)
def test_every_analysis_table_of_every_problem_validates(path, capsys):
    prob = rc.load_problem(path)
    for name in prob.analyses:
        opts = prob.options(name)
        assert isinstance(opts, ANALYSES[name].options)
        # the table's values are the options' values (lists become tuples; speeds in rpm
        # or Hz become rad/s; structured values such as probes are normalised, and tested
        # with their analysis)
        spelled = {s: (k, u) for k in opts.speed_keys()
                   for s, u in speed_spellings(k).items()}
        for key, value in prob.analyses[name].items():
            field, unit = spelled.get(key, (key, "rad/s"))
            got = getattr(opts, field)
            if isinstance(value, list) and value and isinstance(value[0], dict):
                continue
            if unit != "rad/s":
                np.testing.assert_allclose(got, rc.units.to_rad_s(value, unit), rtol=1e-15)
                continue
            assert (list(got) if isinstance(got, tuple) else got) == value
    assert main(["check", str(path)]) == 0


# (table, old line, new line, key, words of the message)
BAD = [
    ("simulate", "dt = 5e-5", "dt = 0", "dt", "> 0"),
    ("simulate", 'method = "newmark"', 'method = "foo"', "method", "'newmark'"),
    ("modal", "n_modes = 8", "n_modes = 0", "n_modes", ">= 1"),
    ("periodic", 'speed = 500.0\nnonlinearity = "film"',
     'speed = 500.0\nnonlinearity = "film"\nharmonics = 0', "harmonics", ">= 1"),
    ("continuation", "speeds = [200.0, 1000.0]", "speeds = [200.0]", "speeds", "exactly 2"),
    ("continuation", "speeds = [200.0, 1000.0]", "speeds = [200.0, 200.0]", "speeds",
     "two different"),
    ("continuation", "speeds = [200.0, 1000.0]", "speeds = [200.0, -1000.0]", "speeds", "> 0"),
    ("simulate", "dt = 5e-5", "dt = 5.0", "dt", "t_end"),
    ("simulate", "t_end = 2.0", "t_end = -2.0", "t_end", "> 0"),
    ("simulate", "t_end = 2.0", "t_end = 0.05", "t_end", "covers 3.98 revolutions"),
    ("simulate", 'nonlinearity = "quadratic"', 'nonlinearity = "quadratc"', "nonlinearity",
     "did you mean 'quadratic'"),
    ("simulate", "dt = 5e-5", "dt = 5e-5\nmodes = 2.5", "modes", "integer"),
    ("static", 'method = "newton"', 'method = "newtn"', "method", "did you mean 'newton'"),
    ("sweep", 'analysis = "static"', 'analysis = "modal"', "analysis", "'periodic'"),
    ("sweep", "speeds = [300.0, 500.0, 700.0]", "speeds = []", "speeds", "at least 1"),
    ("sweep", "speeds = [300.0, 500.0, 700.0]", 'speeds = "fast"', "speeds", "list"),
    ("modal", "speed = 500.0\nn_modes", "n_modes", "speed", "missing"),
    ("periodic", 'speed = 500.0\nnonlinearity = "film"',
     'speed = 500.0\nnonlinearity = "film"\nfloquet = 1', "floquet", "true or false"),
]


@pytest.mark.parametrize("table, old, new, key, words", BAD,
                         ids=[f"{b[0]}-{b[3]}-{i}" for i, b in enumerate(BAD)])
def test_bad_settings_exit_2_naming_file_table_and_key(tmp_path, capsys, table, old, new, key,
                                                       words):
    assert old in PAPER
    p = tmp_path / "bad.toml"
    p.write_text(PAPER.replace(old, new, 1))
    assert main(["check", str(p)]) == 2
    err = capsys.readouterr().err
    assert f"bad.toml: [{table}] key '{key}'" in err and words in err, err
    # and `run` stops before the first analysis: nothing is written
    out = tmp_path / "out"
    assert main(["run", str(p), "--out", str(out), "--quiet"]) == 2
    assert not out.exists() or not any(out.iterdir())


def test_options_check_their_ranges_in_python():
    with pytest.raises(OptionError, match=r"dt: must be > 0, got 0\.0") as err:
        SimulateOptions(speed=500.0, t_end=1.0, dt=0.0)
    assert err.value.key == "dt"
    assert isinstance(err.value, rc.ModelError)
    ok = SimulateOptions(speed=500.0, t_end=1.0, dt=1e-4, modes=3)
    assert ok.to_table() == {"speed": 500.0, "t_end": 1.0, "dt": 1e-4, "modes": 3}


def test_flags_come_from_the_options(tmp_path, capsys):
    # a flag the analysis does not have is an argparse error, not a TypeError
    with pytest.raises(SystemExit) as exc:
        main(["campbell", str(PROBLEMS / "jeffcott.toml"), "--speed", "300"])
    assert exc.value.code == 2
    assert "unrecognized arguments: --speed" in capsys.readouterr().err
    with pytest.raises(SystemExit) as exc:
        main(["simulate", str(PROBLEMS / "sarkar2010.toml"), "--method", "foo"])
    assert exc.value.code == 2 and "invalid choice: 'foo'" in capsys.readouterr().err
    # a flag's value is checked like the file's
    assert main(["simulate", str(PROBLEMS / "sarkar2010.toml"), "--dt", "0", "--out",
                 str(tmp_path / "o")]) == 2
    err = capsys.readouterr().err
    assert "[simulate] (with the command-line flags) key 'dt': must be > 0" in err
    # every analysis has its subcommand and one flag per option (but those declared
    # cli=False: structured tables such as [response] probes, a data file's own flag)
    for name, decl in ANALYSES.items():
        with pytest.raises(SystemExit):
            main([name, "--help"])
        text = capsys.readouterr().out
        for f, _, _ in decl.options.spec():
            flag = f"--{f.name.replace('_', '-')}"
            assert flag in text or not f.metadata["cli"], (name, f.name)
            if not f.metadata["cli"] and decl.cli_args is None:
                assert flag not in text, (name, f.name)


def test_campbell_from_flags_alone(tmp_path):
    out = tmp_path / "c"
    assert main(["campbell", str(PROBLEMS / "jeffcott.toml"), "--speeds", "100", "900",
                 "--points", "5", "--n-modes", "2", "--out", str(out), "--quiet"]) == 0
    s = json.loads((out / "summary.json").read_text())
    assert "critical_speeds_rad_s" in s["campbell"]
    assert (out / "campbell.csv").read_text().count("\n") == 6


def test_internal_error_is_not_bad_input(tmp_path, capsys, monkeypatch):
    import rotorcas.analyses.static as decl

    def broken(*args, **kwargs):
        raise TypeError("an internal bug")

    monkeypatch.setattr(decl, "static", broken)
    assert main(["static", str(PROBLEMS / "jeffcott.toml"), "--out", str(tmp_path / "o"),
                 "--quiet"]) == 1
    err = capsys.readouterr().err
    assert "internal error" in err and "Traceback" in err and "TypeError: an internal bug" in err


def test_version_and_verbose(tmp_path, capsys, caplog):
    import logging

    with pytest.raises(SystemExit) as exc:
        main(["--version"])
    assert exc.value.code == 0
    assert capsys.readouterr().out.strip() == f"rotorcas {rc.__version__}"
    try:
        with caplog.at_level(logging.INFO, logger="rotorcas"):
            assert main(["-v", "static", str(PROBLEMS / "jeffcott.toml"), "--out",
                         str(tmp_path / "o"), "--quiet"]) == 0
        assert f"output folder {tmp_path / 'o'}" in caplog.text
    finally:
        logging.getLogger("rotorcas").setLevel(logging.NOTSET)
