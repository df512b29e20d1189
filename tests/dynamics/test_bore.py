"""A transient that leaves a bore says where and when; a linear start outside a bore is
scaled into it and says so (issue 22)."""

import dataclasses
import re
from pathlib import Path

import numpy as np
import pytest

import rotorcas as rc
from rotorcas.dynamics import LINEAR_START_FRACTION, dynamic_system, integrate
from rotorcas.dynamics.transient import refuse_non_finite

PROBLEMS = Path(__file__).resolve().parents[2] / "problems"
C = 30e-6  # both problems' clearance


def test_a_run_that_leaves_the_bore_names_the_bearing_the_time_and_the_eccentricity():
    # the quadratic model knows no bore: at 1200 rad/s three_support's second journal
    # grows past its clearance until the Newton loop (or the arithmetic) gives up
    rotor = rc.load_problem(PROBLEMS / "three_support.toml").rotor
    with pytest.raises(rc.ConvergenceError) as err:
        rc.simulate(rotor, 1200.0, t_end=0.2, dt=5e-5, revolutions=1,
                    nonlinearity="quadratic")
    msg = str(err.value)
    assert "bearing at x=0.8 m" in msg and "(outside the bore)" in msg
    found = re.search(r"at t=([\d.e-]+) s the journal .* at eccentricity ([\d.e+-]+)", msg)
    assert found is not None
    t, eps = (float(v) for v in found.groups())
    assert 0.0 < t < 0.2 and eps >= 1.0


def test_a_non_finite_state_names_the_bearing_and_the_eccentricity():
    rotor = rc.load_problem(PROBLEMS / "three_support.toml").rotor
    system = dynamic_system(rotor, 1200.0, "quadratic")
    dt = 5e-5
    t = dt * np.arange(5)
    X = np.zeros((5, 3 * system.n))
    j = int(np.argmax(np.abs(system.E[2])))      # y of the journal at x = 0.8 m
    X[3, j] = 25e-6
    X[4, j] = np.nan
    with pytest.raises(rc.ConvergenceError, match=r"non-finite state at t=0\.0002 s") as err:
        refuse_non_finite(X, t, "newmark", system)
    u0 = system.equilibrium.bearings[1]
    eps = np.hypot(u0.y + 25e-6, u0.z) / C
    assert f"bearing at x=0.8 m is at eccentricity {eps:.4g}" in str(err.value)
    assert "at t=0.00015 s, the last finite state" in str(err.value)


def test_a_linear_start_outside_the_bore_is_scaled_into_it():
    rotor = rc.load_problem(PROBLEMS / "sarkar2010.toml").rotor
    rotor.unbalance(0.4745, me=1.25e-2)   # 100 times the paper's
    system = dynamic_system(rotor, 500.0, "film")
    sim = integrate(system, 40 * 5e-5, 5e-5, x0="linear", revolutions=1)
    info = sim.info
    assert "scaled" in info["x0"] and "x=0.2205 m" in info["x0"]
    # the linear orbit, independently: |u0 + Re(U e^{i phi})| over the revolution
    U = system.E @ system.harmonic_response()
    b = system.equilibrium.bearings[0]
    u0 = np.array([b.y, b.z])
    phi = np.linspace(0, 2 * np.pi, 3601)
    du = np.real(U[:, None] * np.exp(1j * phi))
    eps_lin = np.hypot(u0[0] + du[0], u0[1] + du[1]).max() / C
    assert eps_lin > 1.0
    np.testing.assert_allclose(info["x0_eccentricity_linear"], eps_lin, rtol=1e-3)
    room = C - np.hypot(*u0)
    np.testing.assert_allclose(info["x0_scale"],
                               LINEAR_START_FRACTION * room / np.hypot(*du).max(), rtol=1e-4)
    # the start is that orbit at t = 0, scaled: inside the bore
    q0 = sim.q[0]
    np.testing.assert_allclose(q0, info["x0_scale"] * system.harmonic_response().real,
                               rtol=0, atol=1e-12 * np.abs(q0).max())
    assert system.eccentricity(q0)[0, 0] < 1.0 and sim.completed


def test_a_linear_start_inside_the_bores_is_not_scaled():
    rotor = rc.load_problem(PROBLEMS / "sarkar2010.toml").rotor
    sim = rc.simulate(rotor, 500.0, t_end=10 * 5e-5, dt=5e-5, x0="linear", revolutions=1)
    assert sim.info["x0"] == "linear" and "x0_scale" not in sim.info
    assert sim.info["x0_eccentricity"] < 1.0


def test_a_taylor_model_outside_its_bore_says_to_use_the_film():
    # the paper's rotor at ten times its unbalance, 320 rad/s: the quadratic model follows
    # the journal past its clearance, where it has no answer; the film model (the default)
    # keeps it inside and runs
    rotor = rc.load_problem(Path(__file__).parents[2] / "problems" / "sarkar2010.toml").rotor
    rotor = dataclasses.replace(rotor, unbalances=tuple(
        dataclasses.replace(u, me=10 * u.me) for u in rotor.unbalances))
    T = 2 * np.pi / 320.4
    with pytest.raises(rc.ConvergenceError, match="nonlinearity='film'") as err:
        rc.simulate(rotor, speed=320.4, t_end=40 * T, dt=T / 100, nonlinearity="quadratic")
    assert "outside the bore" in str(err.value)
    sim = rc.simulate(rotor, speed=320.4, t_end=40 * T, dt=T / 100)
    assert np.all(np.isfinite(sim.q))
