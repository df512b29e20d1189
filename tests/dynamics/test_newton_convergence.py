"""Newmark's Newton loop: converged where the arithmetic allows, with more iterations where a
step needs them (issue 22).

With zero misalignment the paper's rotor on the exact film ("film" nonlinearity) has steps
whose Newton loop needed 5-6 iterations from the linear predictor (corrections 1e-8, 5e-9,
2e-10, 1e-11, 3e-13 m, ...): the former fixed 4 iterations failed there.  The reference is
the same transient with 16 iterations at every step (converged to round-off, 1e-22 m).
From the Taylor predictor (the start now) they need 3.
"""

from pathlib import Path

import numpy as np
import pytest

import rotorcas as rc
import rotorcas.dynamics.newmark as nm
from rotorcas.dynamics import dynamic_system, integrate

PROBLEMS = Path(__file__).resolve().parents[2] / "problems"


def aligned_paper():
    rotor = rc.load_problem(PROBLEMS / "sarkar2010.toml").rotor
    rotor.misalign(0.03, parallel=(0.0, 0.0), angular=(0.0, 0.0))
    return rotor


@pytest.mark.parametrize("rotor, speed, steps", [
    (aligned_paper, 500.0, 400),
    (lambda: rc.load_problem(PROBLEMS / "three_support.toml").rotor, 800.0, 300)])
def test_hard_steps_get_more_iterations_and_match_a_fully_converged_run(
        monkeypatch, rotor, speed, steps):
    system = dynamic_system(rotor(), speed, "film")
    dt = 5e-5
    # from the Taylor predictor these steps need 3 iterations (from the linear predictor,
    # 5-6): a base of 2 makes steps fail the test and be redone, as hard steps are
    monkeypatch.setattr(nm, "NEWTON_BASE", 2)
    sim = integrate(system, steps * dt, dt)
    assert sim.stats["newton_iterations_max"] > 2 and sim.stats["newton_steps_redone"] >= 1
    assert sim.completed
    monkeypatch.setattr(nm, "NEWTON_BASE", 16)
    ref = integrate(system, steps * dt, dt)
    assert ref.stats["newton_steps_redone"] == 0
    # each step's iteration error is below its last correction, at most the test's
    # tolerance (~1e-9 max|u|); Newmark's error propagation is stable (amplification <= 1),
    # so after n steps they add up to at most n times that
    u = np.abs(ref.q @ system.E.T).max()
    np.testing.assert_allclose(sim.q @ system.E.T, ref.q @ system.E.T, rtol=0,
                               atol=steps * 1e-9 * u)


def test_tolerance_is_the_largest_of_relative_truncation_and_round_off():
    system = dynamic_system(aligned_paper(), 500.0, "film")
    test = nm.NewtonTest(system, 5e-5)
    n = system.n
    x_prev, X = np.zeros(3 * n), np.zeros((2, 3 * n))
    # at rest the round-off floor of the clearance (30 um) is all that is left
    np.testing.assert_allclose(test.tolerance(x_prev, X), 16 * np.finfo(float).eps * 30e-6)
    j = int(np.argmax(np.abs(system.E[0])))
    X[0, j], X[1, j] = 1e-6, 2e-6                   # displacement: 1e-9 of the running max
    X[1, 2 * n + j] = 4.8e3                         # a jump of the journal acceleration
    tau = (5e-5) ** 2 / 12 * 4.8e3
    np.testing.assert_allclose(test.tolerance(x_prev, X), [1e-15, 1e-3 * tau], rtol=1e-12)


def test_a_large_orbit_against_a_stiff_film_is_followed():
    # the paper's rotor at 10x its unbalance, 665.8 rad/s: a stable orbit at eccentricity
    # 0.93 (IDAS from it stays on it: 1X within 4e-7 over 60 revolutions).  From the linear
    # predictor Newmark's undamped Newton overshot out of the bore there, from rest and from
    # the orbit, even with 32 iterations and half the step; from the Taylor predictor it
    # follows the orbit.  Over 20 revolutions from the orbit the 1X agrees with the orbit to
    # Newmark's period error, about (omega dt)^2 / 12 = 8e-5 at 200 steps a revolution
    rotor = rc.load_problem(PROBLEMS / "sarkar2010.toml").rotor
    unbalances, rotor.unbalances = rotor.unbalances, ()
    for u in unbalances:
        rotor.unbalance(u.x, me=10 * u.me, phase=u.phase)
    w = 665.8
    orb = rc.periodic_orbit(rotor, speed=w, floquet=False)
    T = 2 * np.pi / w
    sim = rc.simulate(rotor, w, t_end=20 * T, dt=T / 200, method="newmark", x0=orb)
    a = orb.harmonics(0.2205, n=1).amplitude[0]
    np.testing.assert_allclose(sim.harmonics(0.2205, n=1).amplitude[0], a, rtol=1e-3)
