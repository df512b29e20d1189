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


def test_campbell_reads_two_speeds_as_a_range_with_points(helpers):
    """``rc.campbell(r, speeds=(100, 800))`` was a 2-point diagram; (first, last) is the
    range the problem file means by ``speeds = [lo, hi]``, with ``points`` speeds."""
    from rotorcas.eigen.campbell import DEFAULT_POINTS

    rotor = helpers.tip_disk_rotor()
    camp = rc.campbell(rotor, speeds=(100.0, 800.0), n_modes=2)
    np.testing.assert_allclose(camp.speeds, np.linspace(100.0, 800.0, DEFAULT_POINTS),
                               rtol=1e-15)
    assert DEFAULT_POINTS == 21
    np.testing.assert_allclose(rc.campbell(rotor, (100.0, 800.0), n_modes=2, points=8).speeds,
                               np.linspace(100.0, 800.0, 8), rtol=1e-15)
    # points=2: the two speeds alone, when that is really what is meant
    np.testing.assert_allclose(rc.campbell(rotor, (100.0, 800.0), n_modes=2, points=2).speeds,
                               [100.0, 800.0])
    # the range in rpm is converted before it is divided
    np.testing.assert_allclose(
        rc.campbell(rotor, (1000.0, 7000.0), n_modes=2, points=4, units="rpm").speeds,
        rc.rpm(np.linspace(1000.0, 7000.0, 4)), rtol=1e-14)
    # more than two speeds: the grid itself
    grid = np.array([100.0, 150.0, 400.0])
    np.testing.assert_array_equal(rc.campbell(rotor, grid, n_modes=2).speeds, grid)


@pytest.mark.parametrize(("speeds", "points", "words"), [
    ([100.0, 200.0, 300.0], 5, "goes with \\(first, last\\) only"),
    ((100.0, 800.0), 1, "integer >= 2"),
    ((100.0, 800.0), 2.5, "integer >= 2"),
    ((100.0, 800.0), True, "integer >= 2"),
    ([300.0], None, "give \\(first, last\\) with points="),
    ((800.0, 100.0), None, "must increase"),
])
def test_campbell_refuses_ambiguous_speeds(helpers, speeds, points, words):
    with pytest.raises(rc.ModelError, match=words):
        rc.campbell(helpers.tip_disk_rotor(), speeds, n_modes=2, points=points)


def test_the_problem_file_reads_two_speeds_as_the_function_does(helpers):
    """``[campbell] speeds = [lo, hi]`` without points is the same 21-point range."""
    from rotorcas.analyses import ANALYSES, Context
    from rotorcas.eigen.campbell import DEFAULT_POINTS

    class P:  # the least of a Problem the analysis reads
        rotor = helpers.tip_disk_rotor()
        path = None

    opts = ANALYSES["campbell"].options.from_table({"speeds": [100.0, 800.0], "n_modes": 2})
    camp = ANALYSES["campbell"].run(Context(P()), opts)
    np.testing.assert_allclose(camp.speeds, np.linspace(100.0, 800.0, DEFAULT_POINTS))
    np.testing.assert_allclose(opts.grid(), camp.speeds)
