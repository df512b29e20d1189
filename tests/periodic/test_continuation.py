"""Continuation: the Duffing hysteresis loop and the oil-whirl threshold."""

from pathlib import Path

import casadi as ca
import numpy as np
import pytest
from scipy.optimize import brentq, fsolve

import rotorcas as rc
from rotorcas.dynamics.system import DynamicSystem

PROBLEMS = Path(__file__).resolve().parents[2] / "problems"
M, K, C, F, K3 = 1.0, 1e4, 4.0, 10.0, 4.27e6  # w_n = 100 rad/s, zeta = 0.02, hardening


def duffing_family():
    """m y'' + c y' + k y + k3 y^3 = F cos(w t), with z a decoupled linear companion."""
    u, v, p = ca.SX.sym("u", 2), ca.SX.sym("v", 2), ca.SX.sym("p", 1)
    f = ca.Function("cubic", [u, v, p], [ca.vertcat(-p[0] * u[0] ** 3, 0)])
    eye = np.eye(2)

    def family(w):
        return DynamicSystem(speed=w, nonlinearity="cubic", M=M * eye, D=C * eye, K=K * eye,
                             T=eye, E=eye, unbalance=np.array([F, 0.0], complex), f_nl=f,
                             p=np.array([K3]))

    return family


def harmonic_balance_folds():
    """One-term harmonic balance: A^2 [(k - m w^2 + 3/4 k3 A^2)^2 + (c w)^2] = F^2; the folds
    are where that curve has a vertical tangent, dG/dA = 0."""
    def eqs(x):
        A, w = x
        r = K - M * w * w + 0.75 * K3 * A * A
        return [A * A * (r * r + (C * w) ** 2) - F * F,
                2 * A * (r * r + (C * w) ** 2) + 3 * K3 * A**3 * r]

    folds = []
    for guess in ((0.023, 108.0), (0.012, 105.7)):
        sol, _, ok, _ = fsolve(eqs, guess, full_output=True, xtol=1e-13)
        assert ok == 1
        folds.append(sol[1])
    return sorted(folds)


def test_duffing_folds_and_unstable_middle_branch():
    br = rc.continuation(duffing_family(), (60.0, 160.0), step=5.0)
    assert br.completed
    folds = sorted(b.speed for b in br.bifurcations if b.kind == "fold")
    assert len(folds) == 2
    np.testing.assert_allclose(folds, harmonic_balance_folds(), rtol=1e-3)
    # the branch turns back between the folds, and that middle part is unstable
    turning = np.flatnonzero(np.diff(np.sign(np.diff(br.speeds))) != 0)
    assert turning.size == 2
    middle = slice(turning[0] + 2, turning[1])
    assert not br.stable[middle].any()
    assert br.stable[: turning[0]].all() and br.stable[turning[1] + 2 :].all()
    amp = br.amplitude(0, 1)[:, 0]
    assert amp[turning[0] + 1] > amp[turning[1] + 1]  # jump down from the upper fold
    # the located folds carry a multiplier through +1
    lead = np.abs(br.multipliers[middle, 0])
    assert np.all(lead > 1)


def whirl_threshold(rotor):
    def growth(w):
        m = rc.modal(rotor, w, n_modes=6)
        return float(np.max(np.real(m.eigenvalues)))

    return brentq(growth, 600.0, 1000.0, xtol=1e-9)


def test_orbit_loses_stability_at_the_linear_whirl_threshold():
    rotor = rc.load_problem(PROBLEMS / "jeffcott.toml").rotor  # unbalance 1e-6 kg m
    ws = whirl_threshold(rotor)
    br = rc.continuation(rotor, (700.0, 900.0), nonlinearity="film")
    ns = [b for b in br.bifurcations if b.kind == "neimark-sacker"]
    assert len(ns) == 1
    assert ns[0].speed == pytest.approx(ws, rel=1e-5)
    assert abs(abs(ns[0].multiplier) - 1) < 1e-6
    assert br.stable[br.speeds < ws - 1].all() and not br.stable[br.speeds > ws + 1].any()
    # the whirl frequency: the crossing multiplier's angle over the period ~ half speed
    w_whirl = np.angle(ns[0].multiplier) % (2 * np.pi) / (2 * np.pi / ns[0].speed)
    m = rc.modal(rotor, ns[0].speed, n_modes=2)
    assert min(abs(w_whirl - m.frequencies[0]), abs(ns[0].speed - w_whirl - m.frequencies[0])) \
        < 1e-3 * ns[0].speed


def test_continuation_rejects_bad_input():
    with pytest.raises(rc.ModelError, match="two different speeds"):
        rc.continuation(duffing_family(), (100.0, 100.0))
    with pytest.raises(rc.ModelError, match="> 0"):
        rc.continuation(duffing_family(), (-1.0, 100.0))


def test_incomplete_branch_says_so(caplog):
    """rc.continuation from Python: a branch stopped by max_points is marked incomplete,
    with the speed it reached, and a warning is logged; a full one reaches the end."""
    fam = duffing_family()
    with caplog.at_level("WARNING", logger="rotorcas.periodic.continuation"):
        part = rc.continuation(fam, (60.0, 140.0), max_points=4, floquet=False)
    assert not part.complete and not part.completed and part.speeds.size == 4
    assert part.last_speed == part.speeds[-1] < 140.0
    assert any("incomplete" in r.getMessage() and f"{part.last_speed:.6g}" in r.getMessage()
               for r in caplog.records)
    caplog.clear()
    with caplog.at_level("WARNING", logger="rotorcas.periodic.continuation"):
        full = rc.continuation(fam, (60.0, 80.0), floquet=False)
    assert full.complete and full.last_speed == pytest.approx(80.0, rel=1e-9)
    assert not [r for r in caplog.records if "incomplete" in r.getMessage()]


def test_a_rotor_without_films_is_refused_with_the_sweep_to_use_and_its_statics_solve():
    """No journals, nothing for the continuation to follow: a clear error naming the linear
    sweep (it was a bare numpy ValueError); its condensed statics are the journal-held
    solve, equal to the direct KKT solve."""
    from rotorcas.equilibrium.condensed import condensed_statics

    r = rc.Rotor()
    r.shaft(np.linspace(0.0, 0.6, 7), diameter=0.02)
    r.disk(0.3, mass=10.0, Ip=0.1, Id=0.05)
    r.support(0.0, "pinned")
    r.support(0.6, "pinned")
    r.unbalance(0.3, 1e-4)
    with pytest.raises(rc.ModelError, match="unbalance_response"):
        rc.continuation(r, speeds=(200.0, 260.0), nonlinearity="linear", step=20.0)
    s, D, it = condensed_statics(r.model).solve(300.0)
    assert s.size == 0 and it == 0
    np.testing.assert_allclose(D, rc.static(r).displacements, rtol=0, atol=1e-12 * np.abs(D).max())


def test_a_branch_that_runs_into_the_wall_stops_there_and_says_so(monkeypatch):
    # on the train with 10x its unbalance the journal of its third bearing reaches the wall
    # at 367.2 rad/s, the corrector's iterates (kept inside the bore) approaching it without
    # end: the branch stopped after 2000 points.  Here the wall test is made to bite at the
    # eccentricity the paper's orbit passes near its critical speed (0.92 at 650 rad/s from
    # 0.84 at 600), on a short branch: the branch must stop at the first point at or past
    # it, keep that point, and say which bearing, where and why
    from rotorcas.dynamics import dynamic_system
    from rotorcas.periodic import march
    from rotorcas.periodic.bore import journal_limit
    from rotorcas.periodic.orbit import fourier_series

    monkeypatch.setattr(march, "WALL", 0.88)
    rotor = rc.load_problem(PROBLEMS / "sarkar2010.toml").rotor
    b = rc.continuation(rotor, (600.0, 700.0), floquet=False)
    assert not b.complete
    assert "reaches its wall" in b.message and "the bearing at x=" in b.message
    assert f"{b.last_speed:.6g} rad/s" in b.message
    eps = []
    for coef, w in zip(b.coefficients, b.speeds, strict=True):
        system = dynamic_system(rotor, float(w), "film")
        q = fourier_series(coef, float(w), np.linspace(0.0, 2 * np.pi / w, 64, endpoint=False))
        eps.append(journal_limit(system).eccentricity((q @ system.E.T).T).max())
    # the points' own samples are at 2H + 1 times: 64 others see the same maximum to about
    # the orbit's curvature between samples, far below the 1e-3 margins here
    assert max(eps[:-1]) < 0.88 <= eps[-1] + 1e-3
