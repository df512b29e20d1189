"""The result contract: probes, the deflected shape, repr, summary, tables, figures, save."""

import json
import math

import numpy as np
import pytest

import rotorcas as rc
from rotorcas.response import options_from_table, run_response


def rotor():
    r = rc.Rotor()
    r.shaft(np.linspace(0.0, 0.8, 9), diameter=0.03)
    r.disk(0.3, mass=6.0, Ip=0.03, Id=0.015)
    r.spring(0.0, kyy=2e6, kzz=4e6, cyy=200.0, czz=300.0)
    r.spring(0.8, kyy=2e6, kzz=4e6, cyy=200.0, czz=300.0)
    r.unbalance(0.3, me=1e-4)
    return r


SPEEDS = np.linspace(50.0, 1500.0, 60)


def test_major_minor_axes_of_an_elliptic_orbit():
    r = rc.unbalance_response(rotor(), SPEEDS, probes=[(0.3, "major"), (0.3, "minor")])
    Y, Z = r.station(0.3)
    t = np.linspace(0, 2 * np.pi, 4001)[:, None]
    y, z = np.real(Y * np.exp(1j * t)), np.real(Z * np.exp(1j * t))
    radius = np.hypot(y, z)
    np.testing.assert_allclose(r.amplitude("x=0.3m major"), radius.max(axis=0), rtol=1e-6)
    np.testing.assert_allclose(r.amplitude("x=0.3m minor"), radius.min(axis=0), rtol=1e-6)
    # anisotropic supports: the orbits are ellipses, not circles
    assert np.max(r.amplitude(1) / r.amplitude(0)) < 0.99
    # the deflected shape's semi-axes agree with the probes
    cs = r.deflected_shape(SPEEDS[20])
    node = r.model.node(0.3)
    np.testing.assert_allclose(cs.major[node], r.amplitude(0)[20], rtol=1e-12)
    np.testing.assert_allclose(abs(cs.minor[node]), r.amplitude(1)[20], rtol=1e-9)


def test_deflected_shape_between_grid_points_is_solved_there():
    r = rc.unbalance_response(rotor(), SPEEDS, probes=[(0.3, 0.0)])
    w = 0.5 * (SPEEDS[10] + SPEEDS[11])
    shape = r.deflected_shape(w)
    other = rc.unbalance_response(rotor(), [w], probes=[(0.3, 0.0)])
    np.testing.assert_allclose(shape.Y, other.response[0, 0::4], rtol=1e-12)


def test_result_contract(tmp_path):
    r = rc.unbalance_response(rotor(), SPEEDS, probes=[(0.3, 0.0, "disk Y"), (0.3, math.pi / 2)],
                              operating_range=(700.0, 900.0))
    text = repr(r)
    assert text.startswith("UnbalanceResponse(linear, 60 speeds") and len(text) < 200
    s = r.summary()
    json.dumps(s)
    assert s["amplitude_kind"] == "0-pk" and s["api684"]
    assert {"critical_speed_rad_s", "amplification_factor", "required_separation_margin_percent",
            "actual_separation_margin_percent"} <= set(s["api684"][0])
    path = r.to_csv(tmp_path / "resp.csv")
    lines = path.read_text().splitlines()
    assert lines[0] == ("speed_rad_s,speed_rpm,probe,x_m,angle_deg,amplitude_0pk_m,"
                        "phase_lag_deg")
    assert len(lines) == 1 + 2 * SPEEDS.size
    row = lines[1].split(",")
    np.testing.assert_allclose(float(row[5]), r.amplitude(0)[0], rtol=1e-9)
    cols = r.columns()
    assert cols["probe"][0] == "disk Y"
    figs = r.plot(speed=800.0)
    assert set(figs) == {"bode", "polar", "deflected_shape", "api684"}
    # the vector at the lag on a clockwise axis, so that the angle labels read the lag (the
    # figure drew -lag on the counter-clockwise axis: a 90 deg lag was labelled 270 deg)
    ax = figs["polar"].axes[0]
    theta, radius = ax.lines[0].get_data()
    _, amp, lag, asked = r.curve(0)  # the speeds asked for and those refined at the peaks
    np.testing.assert_allclose(radius, 1e6 * amp, rtol=1e-12)
    np.testing.assert_allclose(np.degrees(theta), lag, atol=1e-9)
    np.testing.assert_allclose(radius[asked], 1e6 * r.amplitude(0), rtol=1e-12)
    np.testing.assert_allclose(np.degrees(theta[asked]), r.phase(0), atol=1e-9)
    assert ax.get_theta_direction() == -1 and ax.get_theta_offset() == pytest.approx(np.pi / 2)
    major = figs["deflected_shape"].axes[0].lines[0].get_ydata()
    np.testing.assert_allclose(major, 1e6 * r.deflected_shape(800.0).major, rtol=1e-12)
    table = figs["api684"].axes[0].tables[0]
    assert table[0, 2].get_text().get_text() == "AF"
    modes = r.response_modes  # one row per mode
    speeds = [table[i, 1].get_text().get_text() for i in range(1, len(modes) + 1)]
    assert speeds == [f"{m.speed:.1f}" for m in modes]  # one decimal each
    assert len(modes) + 1 == max(k[0] for k in table.get_celld()) + 1
    paths = r.save(tmp_path / "out")
    assert {p.name for p in paths} >= {"response.json", "response.csv", "response.npz",
                                       "response_bode.png"}
    assert json.loads((tmp_path / "out" / "response.json").read_text()) == s
    try:
        import pandas  # noqa: F401
    except ImportError:
        return
    df = r.to_dataframe()
    assert df.shape == (2 * SPEEDS.size, 7)


@pytest.mark.parametrize("probes, match", [
    ([(0.33, 0.0)], "nearest"), ([(0.3, "diagonal")], "major"), ([(0.3,)], "probes"),
    ([{"x": 0.3, "angel": 1.0}], "angle_deg"), ([(0.3, 0.0, "a"), (0.3, 1.0, "a")], "unique")])
def test_bad_probes(probes, match):
    with pytest.raises(rc.ModelError, match=match):
        rc.unbalance_response(rotor(), SPEEDS, probes=probes)


def test_no_unbalance_is_a_clear_error():
    r = rotor()
    r.unbalances = ()
    with pytest.raises(rc.ModelError, match="unbalance"):
        rc.unbalance_response(r, SPEEDS)


def test_options_from_a_response_table_and_run_response(tmp_path):
    opts = options_from_table({"speeds_rpm": [500.0, 14000.0], "points": 40,
                               "probes": [[0.3, 0.0], {"x": 0.3, "angle_deg": 90.0}],
                               "operating_range_rpm": [6000.0, 8000.0], "amplitude": "pk-pk"})
    np.testing.assert_allclose(opts["speeds"], rc.rpm(np.linspace(500.0, 14000.0, 40)))
    np.testing.assert_allclose(opts["operating_range"], rc.rpm(np.array([6000.0, 8000.0])))
    result, paths = run_response(rotor(), tmp_path, figures=False, **opts)
    assert result.amplitude_kind == "pk-pk" and len(paths) == 3
    np.testing.assert_allclose(result.probes[1].angle, math.pi / 2)
    with pytest.raises(rc.ModelError, match="speedz"):
        options_from_table({"speedz": [1.0, 2.0]})
    with pytest.raises(rc.ModelError, match="points"):
        options_from_table({"speeds": [1.0, 2.0, 3.0], "points": 5})


def test_run_response_on_a_problem_with_a_response_table(tmp_path):
    import dataclasses
    from pathlib import Path

    problem = rc.load_problem(Path(__file__).resolve().parents[2] / "problems" / "jeffcott.toml")
    problem = dataclasses.replace(problem, analyses={"response": {
        "speeds_rpm": [3000.0, 9000.0], "points": 31, "probes": [[0.25, "major"]],
        "operating_range_rpm": [5500.0, 7000.0]}})
    result, paths = run_response(problem, tmp_path)
    assert all(p.parent == tmp_path for p in paths)
    direct = rc.unbalance_response(problem.rotor, np.linspace(3000.0, 9000.0, 31), units="rpm",
                                   probes=[(0.25, "major")], operating_range=(5500.0, 7000.0))
    np.testing.assert_allclose(result.amplitude(0), direct.amplitude(0), rtol=1e-9)
    assert (tmp_path / "response.json").exists() and (tmp_path / "response_api684.png").exists()
    summary = json.loads((tmp_path / "response.json").read_text())
    # a maximum is flat: its speed is known to about the square root of the response's
    # round-off (the films' statics converge to 1e-12), i.e. ~1e-8 relative
    assert summary["api684"][0]["critical_speed_rad_s"] == pytest.approx(
        direct.critical_speeds[0].speed, rel=1e-7)
