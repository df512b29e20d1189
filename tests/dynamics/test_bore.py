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


def _short_rotor(kind, me):
    """A disk between a short bearing of bore ``kind`` and a spring: at 400 rad/s an
    unbalance of 1e-3 kg m drives the journal into its clearance circle within two
    revolutions (a three-lobe bore's films still evaluate past it, each lobe's own
    eccentricity staying below 1; a pocket bore's land film does not)."""
    r = rc.Rotor()
    r.shaft(np.linspace(0, 0.4, 5), diameter=0.02)
    r.disk(0.2, mass=10.0, Ip=0.02, Id=0.01)
    r.bearing(0.0, rc.ShortBearing(kind, length=0.01, diameter=0.02, clearance=50e-6,
                                   viscosity=0.01))
    r.spring(0.4, kyy=2e7, kzz=2e7, cyy=2000, czz=2000)
    r.unbalance(0.2, me=me)
    return r


def test_cvodes_does_not_carry_a_film_past_the_clearance_circle():
    """cvodes stepped on past the clearance circle with a finite lobed-bore force (to
    eccentricity 1.17 here, 1.016 on the industrial train at 10 times its unbalance at
    370 rad/s) and returned as if nothing were wrong.  Now it stops at the first output time
    outside, which is the step where Newmark, which never accepts such a state, gives up;
    and with a tenth of that unbalance both run and agree."""
    w = 400.0
    T = 2 * np.pi / w
    run = dict(t_end=10 * T, dt=T / 64, nonlinearity="film", x0="equilibrium")
    with pytest.raises(rc.ConvergenceError) as cv:
        rc.simulate(_short_rotor("three-lobe", 1e-3), w, method="cvodes", **run)
    assert cv.value.status == "outside the bore"
    msg = str(cv.value)
    assert "bearing at x=0 m out of its clearance circle" in msg
    t_cv = float(re.search(r"circle at t=([\d.e-]+) s", msg).group(1))
    eps = float(re.search(r"eccentricity ratio ([\d.]+)", msg).group(1))
    assert 1.0 <= eps < 1.1
    with pytest.raises(rc.ConvergenceError) as nm:
        rc.simulate(_short_rotor("three-lobe", 1e-3), w, method="newmark", **run)
    t_nm = float(re.search(r"converge at t=([\d.e-]+) s", str(nm.value)).group(1))
    assert abs(t_cv - t_nm) < 0.5 * run["dt"]
    inside = [rc.simulate(_short_rotor("three-lobe", 1e-4), w, method=m, **run)
              for m in ("cvodes", "newmark")]
    top = [s.system.eccentricity(s.q).max() for s in inside]
    assert max(top) < 1.0
    # Newmark's own error at T/64 (second order) against cvodes at rtol 1e-8: 3e-4 measured
    assert abs(top[0] - top[1]) < 3e-3


def test_cvodes_stops_at_the_chunk_where_a_journal_leaves_its_bore():
    """The refusal is judged chunk by chunk: a run that leaves the bore within its first
    revolution stops in the chunk where it does, not at t_end forty revolutions on."""
    w = 400.0
    T = 2 * np.pi / w
    seen = []

    def progress(done, total):
        seen.append((done, total))
        return True

    with pytest.raises(rc.ConvergenceError) as cv:
        rc.simulate(_short_rotor("three-lobe", 1e-3), w, method="cvodes", t_end=40 * T,
                    dt=T / 64, nonlinearity="film", x0="equilibrium", chunk=8,
                    progress=progress)
    assert cv.value.status == "outside the bore"
    t_out = float(re.search(r"circle at t=([\d.e-]+) s", str(cv.value)).group(1))
    assert t_out < T
    # every chunk that ended ended inside; the one that left was the next (8 steps on)
    assert seen and seen[-1][1] == 40 * 64
    assert all(done * T / 64 < t_out for done, _ in seen)
    assert t_out <= (seen[-1][0] + 8) * T / 64 + 1e-12


def test_a_failed_cvodes_film_run_says_a_journal_may_have_reached_its_wall():
    """The pocket bore's film is not a number past the land's circle: cvodes' steps shrink to
    nothing (CV_TOO_MUCH_WORK) where Newmark stops with the journal at eccentricity 0.995.
    The error names where the journals were at the failing chunk's start and points to the
    wall and to Newmark."""
    w = 400.0
    T = 2 * np.pi / w
    run = dict(t_end=10 * T, dt=T / 64, nonlinearity="film", x0="equilibrium")
    with pytest.raises(rc.ConvergenceError) as cv:
        rc.simulate(_short_rotor("pocket", 1e-3), w, method="cvodes", max_steps=20000, **run)
    msg = str(cv.value)
    assert "at t=0 s the journal of the bearing at x=0 m is at eccentricity" in msg
    assert "driven to its wall" in msg and "method='newmark'" in msg
    with pytest.raises(rc.ConvergenceError) as nm:
        rc.simulate(_short_rotor("pocket", 1e-3), w, method="newmark", **run)
    eps = float(re.search(r"is at eccentricity ([\d.]+)", str(nm.value)).group(1))
    assert eps > 0.99
