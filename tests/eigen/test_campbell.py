"""Campbell diagram and critical speeds against closed forms."""

import numpy as np
import pytest

import rotorcas as rc

E = 2.11e11


def synchronous_critical_speeds(L=0.3, D=0.02, m=5.0, Ip=0.04, Id=0.02):
    """w = Omega in det([[k11 - m w^2, k12], [k12, k22 - (Id -/+ Ip) w^2]]) = 0."""
    EI = E * np.pi * D**4 / 64
    k11, k12, k22 = 12 * EI / L**3, -6 * EI / L**2, 4 * EI / L
    out = {}
    for sense, J in (("forward", Id - Ip), ("backward", Id + Ip)):
        # (k11 - m s)(k22 - J s) - k12^2 = 0 with s = w^2
        roots = np.roots([m * J, -(m * k22 + J * k11), k11 * k22 - k12**2])
        out[sense] = np.sort(np.sqrt(roots[(np.isreal(roots)) & (roots.real > 0)].real))
    return out


def test_campbell_critical_speeds_of_a_gyroscopic_disk(helpers):
    rotor = helpers.tip_disk_rotor()
    ref = synchronous_critical_speeds()
    camp = rc.campbell(rotor, np.linspace(0.0, 3000.0, 31), n_modes=4)
    assert camp.frequencies.shape == (31, 4)
    crit = {(c.whirl, round(c.speed, 3)) for c in camp.critical_speeds}
    # Id < Ip: the forward conical branch rises faster than 1X and never crosses it,
    # leaving one forward and two backward crossings below 3000 rad/s
    expected = [("forward", s) for s in ref["forward"] if s < 3000] + [
        ("backward", s) for s in ref["backward"] if s < 3000
    ]
    assert len(camp.critical_speeds) == len(expected) == len(crit)
    for sense, s in expected:
        got = [c.speed for c in camp.critical_speeds if c.whirl == sense]
        assert min(abs(np.array(got) - s)) / s < 1e-8


def test_campbell_tracks_branches_through_a_crossing(helpers):
    """Branches keep their whirl sense over speed even where they cross."""
    camp = rc.campbell(helpers.tip_disk_rotor(), np.linspace(100.0, 3000.0, 30), n_modes=4)
    for j in range(4):
        assert len(set(camp.whirl[:, j])) == 1
    fw = camp.whirl[0] == "forward"
    assert np.all(np.diff(camp.frequencies[:, fw], axis=0) >= -1e-9)
    assert np.all(np.diff(camp.frequencies[:, ~fw], axis=0) <= 1e-9)


def test_campbell_rejects_bad_speeds(helpers):
    with pytest.raises(rc.ModelError, match="increasing"):
        rc.campbell(helpers.tip_disk_rotor(), [100.0, 50.0])
