"""Shared rotors for the identification tests."""

from __future__ import annotations

from pathlib import Path

import pytest

import rotorcas as rc

PROBLEMS = Path(__file__).resolve().parents[2] / "problems"
BEARING_X, DISK_X = 0.2205, 0.4745


@pytest.fixture(scope="module")
def paper_rotor() -> rc.Rotor:
    """The paper's example (1 mm parallel misalignment in Y, 1.25e-4 kg m at the disk)."""
    return rc.load_problem(PROBLEMS / "sarkar2010.toml").rotor


@pytest.fixture(scope="module")
def line_rotor() -> rc.Rotor:
    """misaligned_line.toml with every offset of both couplings non-zero and a phased
    unbalance, so that every unknown has a relative error to check."""
    rotor = rc.load_problem(PROBLEMS / "misaligned_line.toml").rotor
    rotor.misalign(0.04, parallel=(2e-4, -1e-4), angular=(5e-4, -5e-4))
    rotor.misalign(0.28, parallel=(1e-4, 5e-5), angular=(-1e-3, 1e-3))
    rotor.unbalances = ()
    rotor.unbalance(0.64, 8e-5, phase=0.7)
    return rotor

