"""docs/own_machine.rst stays true: its problem file and its Python script build the same
rotor, and the output the page shows is what the command prints (numbers to their printed
digits; wall times excluded)."""

from __future__ import annotations

import re
from pathlib import Path

import numpy as np
import pytest

import rotorcas as rc
from rotorcas.cli import main

HERE = Path(__file__).resolve().parents[1] / "docs" / "own_machine"
NUMBER = re.compile(r"(?<![\w.])[-+]?\d+(?:\.\d+)?(?:e[-+]?\d+)?(?![\w.])")
TIME = re.compile(r"\d+(?:\.\d+)? (?:ms|s)\b")


def numbers(line: str) -> list[float]:
    return [float(v) for v in NUMBER.findall(TIME.sub("", line))]


def test_the_file_and_the_script_build_the_same_rotor(load_module):
    script = load_module(HERE / "blower.py")
    assert script.blower() == rc.load_problem(HERE / "blower.toml").rotor


def test_the_page_shows_what_the_command_prints(tmp_path, capsys):
    assert main(["run", str(HERE / "blower.toml"), "--out", str(tmp_path / "out")]) == 0
    got = capsys.readouterr().out.splitlines()
    shown = (HERE / "blower_output.txt").read_text().splitlines()
    assert len(got) == len(shown)
    for a, b in zip(got[:-1], shown[:-1], strict=True):  # the last line names the folder
        assert TIME.sub("", re.sub(NUMBER, "#", a)) == TIME.sub("", re.sub(NUMBER, "#", b))
        x, y = numbers(a), numbers(b)
        # printed to 4-5 significant digits: a last-digit change is round-off on another
        # machine, anything more a changed result the page must be regenerated for
        np.testing.assert_allclose(x, y, rtol=2e-3, atol=2e-3, err_msg=a)


@pytest.mark.slow
def test_the_finite_film_numbers_of_the_page(load_module):
    """The page quotes the journals' eccentricities on finite films (the static equilibrium
    only: the orbit's first call compiles for 25 s)."""
    script = load_module(HERE / "blower.py")
    text = (Path(__file__).resolve().parents[1] / "docs" / "own_machine.rst").read_text()
    quoted = re.search(r"FiniteBearing: journal eccentricity ([\d.]+), ([\d.]+)", text)
    eq = rc.static(script.blower(rc.FiniteBearing), speed=rc.rpm(3000.0))
    np.testing.assert_allclose([b.eccentricity for b in eq.bearings],
                               [float(quoted[1]), float(quoted[2])], atol=6e-5)
