"""A station that is not a number or lies outside the rotor is a ModelError naming the value
and the rotor's span, for transients and periodic orbits alike (issue 22: NaN used to give
the rows of node 0, zeros at a clamped end)."""

from pathlib import Path

import numpy as np
import pytest

import rotorcas as rc

PROBLEMS = Path(__file__).resolve().parents[2] / "problems"
BAD = [(float("nan"), r"x=nan m"), (0.9, r"x=0\.9 m"), (-0.01, r"x=-0\.01 m"),
       ("bearing", r"'bearing'")]


@pytest.fixture(scope="module")
def paper():
    return rc.load_problem(PROBLEMS / "sarkar2010.toml").rotor


@pytest.fixture(scope="module")
def sim(paper):
    return rc.simulate(paper, 500.0, t_end=0.02, dt=5e-5, nonlinearity="linear",
                       revolutions=1)


@pytest.mark.parametrize("x, named", BAD)
def test_simulation_refuses_a_station_outside_the_rotor(sim, x, named):
    for lookup in (sim.displacement, sim.harmonics, sim.velocity):
        with pytest.raises(rc.ModelError, match=rf"(?s){named}.*span \[0, 0\.5705\] m"):
            lookup(x)


def test_periodic_orbit_refuses_a_station_outside_the_rotor(paper):
    orb = rc.periodic_orbit(paper, speed=500.0)
    for x, named in BAD:
        with pytest.raises(rc.ModelError, match=rf"(?s){named}.*span \[0, 0\.5705\] m"):
            orb.harmonics(x)
    # the journal itself still answers
    assert np.all(np.isfinite(orb.harmonics(0.2205).amplitude))
