"""Stability verdicts on every eigenvalue (issue 16, 1a), the Campbell diagram's damping and
instability onset, and the undamped critical-speed map."""

from pathlib import Path

import numpy as np
import pytest

import rotorcas as rc

ROOT = Path(__file__).resolve().parents[2]


@pytest.mark.parametrize("stiff", [False, True])
def test_a_slow_whirl_next_to_a_stiff_light_part_decides_the_stability(stiff, helpers):
    for q, verdict in ((1e5, False), (3e4, True)):  # threshold q = c w = 6e4
        modes = rc.modal(helpers.cross_coupled(q, stiff), 0.0)
        if stiff:  # the old filter (Im > 1e-7 max|lambda|) would have thrown the whirl away
            assert np.abs(modes.all_eigenvalues).max() * 1e-7 > 1e3
        assert modes.stable is verdict
        ref = helpers.closed_form(q)
        ref = ref[ref.imag > 0]
        got = modes.eigenvalues[:2]
        np.testing.assert_allclose(np.sort(got.imag), np.sort(ref.imag), rtol=1e-5)
        np.testing.assert_allclose(np.sort(got.real), np.sort(ref.real), rtol=1e-3)


@pytest.mark.parametrize("damped", [False, True])
def test_a_static_divergence_is_unstable(damped):
    """Negative support stiffness: real roots +-sqrt(|k|/m), no oscillatory mode at all."""
    r = rc.Rotor(material=rc.Material(E=2.11e11, rho=1e-6, nu=0.3), beam="euler")
    r.shaft([0.0, 0.05], diameter=0.05)
    r.disk(0.0, mass=10.0, Ip=0.0, Id=0.0)
    r.spring(0.0, kyy=-1e5, kzz=2e6, cyy=50.0 if damped else 0.0, k_rot=1e4)
    modes = rc.modal(r, 0.0)
    assert modes.stable is False
    lam = modes.all_eigenvalues
    grow = lam[np.abs(lam.imag) <= 1e-9 * np.abs(lam)].real.max()
    c = 50.0 if damped else 0.0
    np.testing.assert_allclose(grow, (-c + np.sqrt(c**2 + 4 * 10.0 * 1e5)) / 20.0, rtol=1e-6)
    r2 = rc.Rotor(material=rc.Material(E=2.11e11, rho=1e-6, nu=0.3), beam="euler")
    r2.shaft([0.0, 0.05], diameter=0.05)
    r2.disk(0.0, mass=10.0, Ip=0.0, Id=0.0)
    r2.spring(0.0, kyy=1e5, kzz=2e6, cyy=50.0 if damped else 0.0, k_rot=1e4)
    assert rc.modal(r2, 0.0).stable is True


def test_rigid_body_modes_are_counted_from_the_structure():
    """A free-free beam: 4 rigid-body modes removed, the first bending frequency is
    4.7300^2 sqrt(EI / rho A) / L^2."""
    L, D = 1.0, 0.02
    r = rc.Rotor(beam="euler")
    r.shaft(np.linspace(0.0, L, 41), diameter=D)
    modes = rc.modal(r, 0.0)
    assert modes.rigid_body_modes == 4
    EI, rhoA = rc.STEEL.E * np.pi * D**4 / 64, rc.STEEL.rho * np.pi * D**2 / 4
    np.testing.assert_allclose(modes.frequencies[0], 4.730041**2 * np.sqrt(EI / rhoA) / L**2,
                               rtol=1e-5)
    r.support(0.0, "pinned")
    assert rc.modal(r, 0.0).rigid_body_modes == 2  # rotation about the pin, both planes
    r.spring(L, kyy=1e5, kzz=1e5)
    assert rc.modal(r, 0.0).rigid_body_modes == 0


def test_jeffcott_instability_onset_is_the_neimark_sacker_point():
    rotor = rc.load_problem(ROOT / "problems" / "jeffcott.toml").rotor
    camp = rc.campbell(rotor, np.linspace(100.0, 1200.0, 23), n_modes=6)
    assert len(camp.instability_onset) == 1
    onset = camp.instability_onset[0]
    assert onset.whirl == "forward" and not onset.gains
    # about half the speed: oil whirl
    np.testing.assert_allclose(onset.frequency / onset.speed, 0.52, atol=0.02)
    br = rc.continuation(rotor, speeds=(780.0, 840.0), nonlinearity="film")
    ns = [b.speed for b in br.bifurcations if b.kind == "neimark-sacker"]
    assert len(ns) == 1
    np.testing.assert_allclose(onset.speed, ns[0], rtol=1e-5)
    # the verdicts on every eigenvalue agree with the tracked branch
    assert list(camp.stable) == [bool(w < onset.speed) for w in camp.speeds]
    j = onset.index
    np.testing.assert_array_equal(camp.unstable[:, j], camp.speeds > onset.speed)
    np.testing.assert_allclose(
        camp.log_decrements, 2 * np.pi * camp.damping_ratios / np.sqrt(1 - camp.damping_ratios**2),
        rtol=1e-9, atol=1e-12)


def test_an_undamped_rotor_has_no_onset():
    r = rc.Rotor()
    r.shaft(np.linspace(0.0, 0.6, 7), diameter=0.02)
    r.disk(0.3, mass=10.0, Ip=0.1, Id=0.05)
    r.support(0.0, "pinned")
    r.support(0.6, "pinned")
    camp = rc.campbell(r, np.linspace(0.0, 1000.0, 11), n_modes=2)
    assert camp.instability_onset == () and all(camp.stable)


def test_critical_speed_map_against_a_rigid_rotor_on_springs():
    """A short, stiff, light shaft with a disk in the middle on two springs k: the bounce
    mode is sqrt(2 k / m) at low k; at high k the frequencies tend to the pinned shaft's."""
    r = rc.Rotor(material=rc.Material(E=2e16, rho=1e-6, nu=0.3), beam="euler")
    r.shaft(np.linspace(0.0, 0.4, 5), diameter=0.05)
    r.disk(0.2, mass=10.0, Ip=0.0, Id=0.0)
    r.point_mass(0.0, 1.0)
    r.point_mass(0.4, 1.0)
    r.spring(0.0, kyy=1e6, kzz=1e6)
    r.spring(0.4, kyy=1e6, kzz=1e6)
    k = np.logspace(3, 5, 3)
    ucs = rc.critical_speed_map(r, k, n_modes=2)
    np.testing.assert_allclose(ucs.frequencies[:, 0], np.sqrt(2 * k / 12.0), rtol=1e-6)
    # rocking of the two end masses about the middle: J = 2 (0.2)^2, stiffness 2 k 0.2^2
    np.testing.assert_allclose(ucs.frequencies[:, 1], np.sqrt(k / 1.0), rtol=2e-5)
    fig = ucs.plot(frequency_units="rpm")
    ax = fig.axes[0]
    assert ax.get_xscale() == "log" and ax.get_yscale() == "log"


def test_critical_speed_map_overlays_the_films():
    rotor = rc.load_problem(ROOT / "problems" / "jeffcott.toml").rotor
    ws = np.linspace(300.0, 900.0, 4)
    ucs = rc.critical_speed_map(rotor, np.logspace(5, 9, 6), n_modes=2, film_speeds=ws)
    assert set(ucs.films) == {"x=0 m", "x=0.5 m"}
    eq = rc.static(rotor, speed=600.0)
    film = ucs.films["x=0 m"]
    np.testing.assert_allclose(np.interp(600.0, ws, film["kyy"]), eq.bearings[0].K[0, 0],
                               rtol=0.2)
    eq = rc.static(rotor, speed=ws[2])
    np.testing.assert_allclose(film["kzz"][2], eq.bearings[0].K[1, 1], rtol=1e-8)


def test_one_mode_numbering_in_the_results_the_summary_and_the_figure(tmp_path):
    """The command said "mode 3 (forward) becomes unstable" where the result gave
    ``mode=2``: ``number`` (1-based) is what every output shows, ``index`` the column."""
    import json
    import warnings

    from rotorcas.cli import main
    from rotorcas.plot import campbell_figure

    problem = ROOT / "problems" / "jeffcott.toml"
    camp = rc.campbell(rc.load_problem(problem).rotor, (100.0, 1200.0), points=23, n_modes=6)
    onset = camp.instability_onset[0]
    assert onset.number == onset.index + 1
    # index: the branch's column (the whirling branch loses its damping there)
    j = onset.index
    assert camp.damping_ratios[0, j] > 0 > camp.damping_ratios[-1, j]
    with pytest.warns(DeprecationWarning, match=r"\.index .* \.number"):
        assert onset.mode == onset.index
    out = tmp_path / "run"
    with warnings.catch_warnings():
        warnings.simplefilter("error", DeprecationWarning)  # the runner reads no .mode
        assert main(["campbell", str(problem), "--out", str(out), "--quiet"]) == 0
    s = json.loads((out / "summary.json").read_text())["campbell"]
    assert s["instability_onset"][0]["mode"] == onset.number
    assert [c["mode"] for c in s["critical_speeds"]] == [c.number for c in camp.critical_speeds]
    # campbell.csv: column mode<number>_rad_s is the branch
    import csv
    rows = list(csv.DictReader((out / "campbell.csv").open()))
    np.testing.assert_allclose([float(r[f"mode{onset.number}_rad_s"]) for r in rows],
                               camp.frequencies[:, j], rtol=1e-9)
    # the printed line
    from rotorcas.analyses import ANALYSES
    lines = ANALYSES["campbell"].echo(camp, s)
    assert f"  mode {onset.number} (forward) becomes unstable at {onset.speed:.2f} rad/s" in \
        lines[1]
    assert f"(mode {camp.critical_speeds[0].number} " in lines[0]
    # the figure's legend names branch j "mode j + 1"
    fig = campbell_figure(camp)
    line = next(ln for ln in fig.axes[0].lines if ln.get_gid() == f"line-{j}")
    assert line.get_label().startswith(f"mode {onset.number} ")
