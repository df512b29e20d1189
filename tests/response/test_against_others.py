"""The unbalance response against two independent routes: rotorcas's periodic orbit
(linear, the Fourier solver's own receptance and static solver) and ROSS 2.3."""

import importlib.util
import json
from pathlib import Path

import numpy as np
import pytest

import rotorcas as rc

ROOT = Path(__file__).resolve().parents[2]
JEFFCOTT = ROOT / "problems" / "jeffcott.toml"


def test_linear_response_equals_the_linear_periodic_orbit():
    rotor = rc.load_problem(JEFFCOTT).rotor
    speeds = np.array([250.0, 480.0, 620.0, 800.0, 1100.0])
    stations = (0.0, 0.25)
    resp = rc.unbalance_response(rotor, speeds[::-1], probes=[(0.25, 0.0)])  # any order
    for i, w in enumerate(speeds[::-1]):
        orb = rc.periodic_orbit(rotor, speed=w, nonlinearity="linear", floquet=False)
        for x in stations:
            h = orb.harmonics(x, n=1)
            ref = h.amplitude[0] * np.exp(1j * h.phase[0])  # 1X of Y and Z
            Y, Z = resp.station(x)
            np.testing.assert_allclose([Y[i], Z[i]], ref, rtol=1e-10)


def test_film_response_goes_through_the_continuation_and_tends_to_the_linear_one():
    """The film path's 1X differs from the linear response by the nonlinearity: the film's
    quadratic terms make 0X and 2X at order me^2 and feed back into 1X at order me^3 (with the
    cubic terms), so the relative difference goes as me^2: halving me quarters it."""
    diffs = []
    for me in (2e-6, 1e-6):
        rotor = rc.load_problem(JEFFCOTT).rotor
        rotor.unbalances = ()
        rotor.unbalance(0.25, me=me)
        film = rc.unbalance_response(rotor, np.linspace(600.0, 640.0, 3), probes=[(0.25, 0.0)],
                                     nonlinearity="film")
        assert film.nonlinearity == "film" and film.stable is not None
        lin = rc.unbalance_response(rotor, film.speeds, probes=[(0.25, 0.0)])
        P, Q = film.complex_amplitude(0), lin.complex_amplitude(0)
        diffs.append(np.max(np.abs(P - Q) / np.abs(Q)))
    assert 1e-7 < diffs[1] < 1e-3
    np.testing.assert_allclose(diffs[0] / diffs[1], 4.0, rtol=0.02)


def _reference():
    return json.loads((Path(__file__).parent / "data" / "ross_unbalance.json").read_text())


def test_agrees_with_ross(ross_reference):
    """Numbers stored from ROSS 2.3's run_unbalance_response by benchmarks/ross_reference.py
    (the rotor, its conventions and the script are there): every node, Y and Z, complex."""
    ref = _reference()
    rotor = ross_reference.rotorcas_rotor(ref["spec"])
    speeds = np.array(ref["speeds_rad_s"])
    resp = rc.unbalance_response(rotor, speeds, probes=[(0.0, 0.0)])
    x = ref["spec"]["stations"]
    for node, v in ref["nodes"].items():
        Y, Z = resp.station(x[int(node)])
        np.testing.assert_allclose(Y, np.array(v["x_re"]) + 1j * np.array(v["x_im"]), rtol=1e-9)
        np.testing.assert_allclose(Z, np.array(v["y_re"]) + 1j * np.array(v["y_im"]), rtol=1e-9)


@pytest.mark.skipif(importlib.util.find_spec("ross") is None, reason="ROSS not installed")
def test_stored_ross_numbers_are_current(ross_reference):
    ref = _reference()
    r = ross_reference.ross_rotor(ref["spec"])
    resp = ross_reference.ross_response(r, ref["spec"], np.array(ref["speeds_rad_s"][:5]))
    v = ref["nodes"]["3"]
    np.testing.assert_allclose(resp.forced_resp[r.number_dof * 3][:5],
                               (np.array(v["x_re"]) + 1j * np.array(v["x_im"]))[:5], rtol=1e-12)


def test_film_response_past_a_stability_loss_says_so(tmp_path):
    """A nonlinear response through jeffcott's Neimark-Sacker point (809.32 rad/s) is not the
    machine's response above it: the summary gives the unstable speeds and the bifurcation,
    the CSV a ``stable`` column (true/false), and the command's echo a warning."""
    from rotorcas.analyses.response import echo

    rotor = rc.load_problem(JEFFCOTT).rotor
    resp = rc.unbalance_response(rotor, np.linspace(790.0, 830.0, 5), probes=[(0.25, 0.0)],
                                 nonlinearity="film")
    s = resp.summary()
    assert s["all_stable"] is False
    lo, hi = s["unstable_speed_range_rad_s"]
    stable = np.asarray(resp.stable, dtype=bool)
    np.testing.assert_allclose([lo, hi], [resp.speeds[~stable].min(), resp.speeds.max()])
    assert lo > 809.3 and hi == pytest.approx(830.0)
    (b,) = s["bifurcations"]
    assert b["kind"] == "neimark-sacker"
    np.testing.assert_allclose(b["speed_rad_s"], 809.32, atol=0.01)
    rows = resp.to_csv(tmp_path / "r.csv").read_text().splitlines()
    assert rows[0].split(",")[-1] == "stable"
    flags = [r.split(",")[-1] for r in rows[1:]]
    assert set(flags) == {"true", "false"}
    assert len(flags) == resp.speeds.size
    assert any("WARNING" in line and "unstable" in line for line in echo(resp, s))
    json.dumps(s)
