"""Periodic orbits, collocation and continuation where they used to fail: near resonance, with
large orbits (issue 22).  References: a second discretisation (piecewise-polynomial
collocation against the Fourier solve), a Newmark transient that settles, and the direct
solve against the unbalance homotopy."""

from __future__ import annotations

import dataclasses
import pathlib

import numpy as np
import pytest

import rotorcas as rc
from rotorcas.errors import ConvergenceError, ModelError
from rotorcas.periodic import fourier, robust
from rotorcas.periodic.bore import journal_limit

PROBLEMS = pathlib.Path(__file__).parents[2] / "problems"
JOURNAL = 0.2205


def _paper(unbalance: float = 1.0, misaligned: bool = True) -> rc.Rotor:
    rotor = rc.load_problem(PROBLEMS / "sarkar2010.toml").rotor
    if not misaligned:
        rotor.misalign(0.03, parallel=(0, 0), angular=(0, 0))
    return dataclasses.replace(rotor, unbalances=tuple(
        dataclasses.replace(u, me=u.me * unbalance) for u in rotor.unbalances))


# the points of the issue where the default Fourier solve returned "residual nan" although a
# transient settles on a stable orbit there
FAILED = [(1.0, True, 645.0), (1.0, True, 650.0), (1.0, False, 600.0), (1.0, False, 800.0),
          (10.0, True, 556.8), (10.0, True, 789.7)]


@pytest.mark.parametrize(("unbalance", "misaligned", "speed"), FAILED)
def test_fourier_converges_where_it_failed_and_collocation_agrees(unbalance, misaligned,
                                                                  speed):
    rotor = _paper(unbalance, misaligned)
    orb = rc.periodic_orbit(rotor, speed=speed)
    assert orb.stable is True
    assert orb.info["harmonic_tail"] <= 1e-7
    # the orbit stays inside the bore at every instant
    U = (orb.q(np.linspace(0, orb.period, 1000)) @ orb.system.E.T).T
    assert np.all(journal_limit(orb.system).eccentricity(U) < 1.0)
    # piecewise-polynomial collocation (40 intervals of degree 4: an error of order
    # (h w)^8 ~ 1e-8 of the orbit) solves its own equations to the same orbit
    col = rc.periodic_orbit(rotor, speed=speed, method="collocation", floquet=False)
    a = orb.harmonics(JOURNAL, n=2).amplitude
    b = col.harmonics(JOURNAL, n=2).amplitude
    np.testing.assert_allclose(b, a, rtol=0, atol=1e-5 * a.max())


@pytest.mark.slow
def test_orbit_near_resonance_is_where_the_transient_settles():
    speed = 645.0
    rotor = _paper()
    orb = rc.periodic_orbit(rotor, speed=speed)
    T = 2 * np.pi / speed
    # the leading multiplier is 0.945 per revolution: after 250 revolutions the start has
    # decayed to 7e-7.  Newmark's error is second order in dt, and near resonance it is a
    # few 1e-3 of the amplitude at 200 steps a revolution, so the transient is extrapolated
    # from 100 and 200 steps a revolution (Richardson): what remains is of fourth order,
    # about the square of the difference (1e-5), and the settling error
    amp = {}
    for steps in (100, 200):
        sim = rc.simulate(rotor, speed=speed, t_end=250 * T, dt=T / steps,
                          method="newmark", nonlinearity="film", newton_iterations=12)
        amp[steps] = sim.harmonics(JOURNAL, n=1, revolutions=10).amplitude[0]
    extrapolated = amp[200] + (amp[200] - amp[100]) / 3
    a = orb.harmonics(JOURNAL, n=1).amplitude[0]
    assert np.abs(amp[200] - a).max() > 1e-3 * a.max()  # the raw transient is that far off
    np.testing.assert_allclose(extrapolated, a, rtol=5e-4)


def test_first_iterate_outside_the_bore_is_scaled_into_it():
    orb = rc.periodic_orbit(_paper(), speed=645.0, floquet=False)
    assert "first iterate scaled into the bore" in orb.info["path_notes"]
    # at 500 rad/s the linear start is inside: the common case takes the direct path
    orb = rc.periodic_orbit(_paper(), speed=500.0, floquet=False)
    assert orb.info["path"] == "direct" and "path_notes" not in orb.info


def test_homotopy_reaches_the_orbit_of_the_direct_solve():
    system = rc.periodic_orbit(_paper(), speed=645.0, floquet=False, harmonics=62).system
    ops = fourier.FourierOperators(system, 1, 62)
    limit = journal_limit(system)
    out = robust.Outcome()
    U_h = robust.unbalance_homotopy(ops, 1e-10, limit, out)
    assert out.path.startswith("unbalance homotopy")
    _, U_d, *_ = fourier.solve_fourier(system, 1, 62)
    # both solve R(U) = 0 to 1e-10 of the orbit's size; Newton's matrix has a condition
    # number of a few hundred here, so the orbits agree to about 1e-7 of the amplitude
    np.testing.assert_allclose(U_h, U_d, rtol=0, atol=1e-7 * np.abs(U_d).max())


@pytest.mark.parametrize("unbalance", [30.0, 300.0])
def test_large_unbalance_at_resonance_takes_the_homotopy(unbalance):
    rotor = _paper(unbalance)
    orb = rc.periodic_orbit(rotor, speed=650.0, floquet=False)
    assert orb.info["path"].startswith("unbalance homotopy")
    # the orbit satisfies the collocation equations of a second discretisation too
    col = rc.periodic_orbit(rotor, speed=650.0, method="collocation", floquet=False)
    a = orb.harmonics(JOURNAL, n=1).amplitude
    np.testing.assert_allclose(col.harmonics(JOURNAL, n=1).amplitude, a, rtol=0,
                               atol=1e-5 * a.max())


@pytest.fixture
def early_wall(monkeypatch):
    """The wall test made to bite below the eccentricity the x30 orbit reaches (0.96), on a
    homotopy cut short after three points."""
    monkeypatch.setattr(robust, "WALL", 0.5)
    monkeypatch.setattr(robust, "HOMOTOPY_STEP", (0.25, 1e-3, 3))


def test_a_journal_at_its_wall_is_reported_as_such(early_wall):
    # the error says the journal reached its wall, with the eccentricity and multipliers
    with pytest.raises(ConvergenceError, match="reaches its wall") as err:
        rc.periodic_orbit(_paper(30.0), speed=650.0, floquet=False, harmonics=12)
    assert err.value.status == "wall"
    assert "Floquet multipliers" in str(err.value)


@pytest.mark.parametrize(("kwargs", "match"), [
    ({"harmonics": 0}, "harmonics must be an integer in"),
    ({"harmonics": 5000}, "harmonics must be an integer in"),
    ({"harmonics": 2.5}, "harmonics must be an integer"),
    ({"harmonic_tol": float("nan")}, "harmonic_tol must be finite"),
    ({"harmonic_tol": 0.0}, "harmonic_tol must be in"),
])
def test_bad_harmonic_options_are_refused(kwargs, match):
    with pytest.raises(ModelError, match=match):
        rc.periodic_orbit(_paper(), speed=500.0, **kwargs)


@pytest.mark.parametrize(("problem", "speed"), [("jeffcott", 82.0), ("sarkar2010", 645.0)])
def test_collocation_converges_where_it_failed(problem, speed):
    rotor = rc.load_problem(PROBLEMS / f"{problem}.toml").rotor
    x = rotor.bearings[0].x
    col = rc.periodic_orbit(rotor, speed=speed, method="collocation", floquet=False)
    fou = rc.periodic_orbit(rotor, speed=speed, floquet=False)
    a = fou.harmonics(x, n=1).amplitude
    np.testing.assert_allclose(col.harmonics(x, n=1).amplitude, a, rtol=0, atol=1e-5 * a.max())


@pytest.mark.slow
def test_continuation_covers_the_range_where_it_stopped_at_a_spurious_fold():
    # with the harmonics fixed at the first point's 8, the branch of the x3 rotor reached a
    # tail of several percent near 633 rad/s, showed a fold there and stopped; adapted
    # along the branch, it goes on and has no fold
    br = rc.continuation(_paper(3.0), speeds=(628.0, 638.0), floquet=False)
    assert br.completed and br.speeds[-1] == pytest.approx(638.0)
    assert not [b for b in br.bifurcations if b.kind == "fold"]
    H = br.stats["harmonics_per_point"]
    assert H.max() > 8
    # the tail is within the tolerance wherever the harmonics could still grow, and at the
    # cap (256 for one journal) within ten times it
    top = rc.periodic.max_harmonics(2)
    assert np.all(br.harmonic_tail[H < top] <= 1e-6)
    assert np.all(br.harmonic_tail <= 1e-5)
    # every point is the periodic orbit solved directly at its speed
    i = int(np.argmax(br.stats["harmonics_per_point"]))
    orb = rc.periodic_orbit(_paper(3.0), speed=float(br.speeds[i]), floquet=False,
                            harmonic_tol=1e-6)
    a = orb.harmonics(JOURNAL, n=1).amplitude[0]
    np.testing.assert_allclose(br.amplitude(JOURNAL)[i], a, rtol=1e-5)


@pytest.mark.parametrize(("kwargs", "match"), [
    ({"step": float("nan")}, "step must be finite"),
    ({"step": 0.0}, "step must be > 0"),
    ({"step": 1e4}, "step must be in"),
    ({"speeds": (100.0, 200.0, 300.0)}, r"speeds must be \(start, end\)"),
    ({"speeds": "fast"}, r"speeds must be \(start, end\)"),
    ({"harmonic_tol": float("nan")}, "harmonic_tol must be finite"),
])
def test_bad_continuation_options_are_refused(kwargs, match):
    # each of these hung (nan), ran to max_points (0) or failed with a bare ValueError
    args = {"speeds": (200.0, 300.0), **kwargs}
    with pytest.raises(ModelError, match=match):
        rc.continuation(_paper(), **args)


def test_an_absence_that_repeats_at_two_harmonic_counts_is_reported(early_wall, monkeypatch):
    # the wall is met at the same fraction of the unbalance with 8 and with 16 harmonics:
    # the absence is the rotor's, not the truncation's, and the solve stops there instead of
    # doubling the harmonics up to the cap
    from rotorcas.periodic import steady

    counts = []
    real = steady.solve_fourier

    def spy(system, k, H, *args, **kwargs):
        counts.append(H)
        return real(system, k, H, *args, **kwargs)

    monkeypatch.setattr(steady, "solve_fourier", spy)
    with pytest.raises(ConvergenceError, match="reaches its wall") as err:
        rc.periodic_orbit(_paper(30.0), speed=650.0, floquet=False)
    assert err.value.status == "wall"
    assert counts == [8, 16]
