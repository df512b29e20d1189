"""Shared fixtures: the paper's example, a Jeffcott rotor on short bearings and the benchmark
machine (problems/industrial_train.toml, 408 reduced coordinates) with its orbit at 400 rad/s."""

from pathlib import Path

import pytest

import rotorcas as rc
from rotorcas.dynamics import dynamic_system

PROBLEMS = Path(__file__).resolve().parents[2] / "problems"


@pytest.fixture(scope="session")
def paper_rotor():
    return rc.load_problem(PROBLEMS / "sarkar2010.toml").rotor


@pytest.fixture(scope="session")
def paper_equilibrium(paper_rotor):
    return rc.static(paper_rotor, 500.0)


@pytest.fixture(scope="session")
def paper_film(paper_rotor, paper_equilibrium):
    return dynamic_system(paper_rotor, 500.0, "film", paper_equilibrium)


@pytest.fixture(scope="session")
def paper_quadratic(paper_rotor, paper_equilibrium):
    return dynamic_system(paper_rotor, 500.0, "quadratic", paper_equilibrium)


@pytest.fixture(scope="session")
def train_rotor():
    return rc.load_problem(PROBLEMS / "industrial_train.toml").rotor


@pytest.fixture(scope="session")
def train_orbit(train_rotor):
    return rc.periodic_orbit(train_rotor, speed=400.0, floquet=False)
