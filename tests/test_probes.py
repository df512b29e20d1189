"""One Probe for every analysis that reads the rotor through probes (rotorcas.probes)."""

import math
from pathlib import Path

import numpy as np
import pytest

import rotorcas as rc
from rotorcas.identification import data
from rotorcas.response import result

PAPER = Path(__file__).resolve().parents[1] / "problems" / "sarkar2010.toml"


def test_one_probe_class_behind_every_name():
    # the response and the measurements build theirs with the same class
    assert rc.Probe is result.Probe is data.Probe is rc.probes.Probe


def test_the_same_probes_in_the_response_and_in_the_measurements():
    """The same Probe objects go to rc.unbalance_response and rc.synthetic_measurements and
    read the same direction: the linear 1X response at each probe agrees with the 1X
    harmonic of the nonlinear orbit the measurements are made from (a small orbit: 3e-5
    apart), while the disk's Y and Z probes differ by 7 %, so a direction mixed up would
    show."""
    rotor = rc.load_problem(PAPER).rotor
    probes = [rc.Probe(0.2205, 0.0), rc.Probe(0.4745, math.pi / 2, "disk Z"),
              rc.Probe(0.4745, 0.0)]
    resp = rc.unbalance_response(rotor, [400.0, 500.0], probes=probes)
    assert resp.probes == tuple(probes)
    data = rc.synthetic_measurements(rotor, [500.0], probes, harmonics=(1,), static=False)
    assert [(p.x, p.angle) for p in data.probes] == [(p.x, p.angle) for p in probes]
    for p in probes:
        measured = data.value[(data.x == p.x) & (data.angle == p.angle)]
        np.testing.assert_allclose(resp.amplitude(p)[1], measured, rtol=1e-3)
    z, y = resp.amplitude("disk Z")[1], resp.amplitude(probes[2])[1]
    assert abs(z / y - 1) > 0.05


@pytest.mark.parametrize("given", [(0.3, 1.0), (0.3, 1.0, "a"), {"x": 0.3, "angle_deg": 57.0},
                                   rc.Probe(0.3, 1.0)])
def test_the_constructor_forms(given):
    p = rc.probes.as_probe(given)
    assert p.x == 0.3
    assert math.isclose(p.angle, 1.0, rel_tol=0.01)


def test_a_measurement_needs_a_fixed_direction():
    rotor = rc.load_problem(PAPER).rotor
    with pytest.raises(rc.ModelError, match="fixed direction"):
        rc.synthetic_measurements(rotor, [500.0], [rc.Probe(0.4745, "major")])
    with pytest.raises(rc.ModelError, match="major"):
        rc.Probe(0.4745, "diagonal")
