"""Speed units: helpers, the string parser, problem-table keys and figure axes."""

import numpy as np
import pytest

import rotorcas as rc
from rotorcas.units import parse_speed, speed_from_table, speeds_to_rad_s


def test_conversions_are_exact_inverses():
    np.testing.assert_allclose(rc.rpm(4775.0), 4775.0 * 2 * np.pi / 60, rtol=1e-15)
    np.testing.assert_allclose(rc.hz(80.0), 160 * np.pi, rtol=1e-15)
    np.testing.assert_allclose(rc.to_rpm(rc.rpm(np.array([1.0, 3000.0]))), [1.0, 3000.0],
                               rtol=1e-15)
    np.testing.assert_allclose(rc.to_hz(rc.hz(50.0)), 50.0, rtol=1e-15)
    np.testing.assert_allclose(rc.units.convert_speed(60.0, "rpm", "Hz"), 1.0, rtol=1e-15)


@pytest.mark.parametrize("text, value", [
    ("4775rpm", 4775 * np.pi / 30), ("4775 RPM", 4775 * np.pi / 30), ("80Hz", 160 * np.pi),
    ("80 hz", 160 * np.pi), ("500rad/s", 500.0), ("500", 500.0), (500, 500.0),
    ("1.5e3 rpm", 1500 * np.pi / 30), ("2 rev/s", 4 * np.pi)])
def test_parse_speed(text, value):
    np.testing.assert_allclose(parse_speed(text), value, rtol=1e-15)


@pytest.mark.parametrize("bad", ["4775 rmp", "fast", "80 kHz", "rpm", "", True, None, [1.0]])
def test_bad_speed_strings_name_the_key(bad):
    with pytest.raises(rc.ModelError, match="--speed"):
        parse_speed(bad, key="--speed")


def test_speed_from_table():
    assert speed_from_table({}) is None
    np.testing.assert_allclose(speed_from_table({"speed_rpm": 4775}), rc.rpm(4775.0))
    np.testing.assert_allclose(speed_from_table({"speed_hz": 80}), rc.hz(80.0))
    np.testing.assert_allclose(speed_from_table({"speed": "80Hz"}), rc.hz(80.0))
    np.testing.assert_allclose(speed_from_table({"speeds_rpm": [600, 1200]}, "speeds"),
                               rc.rpm(np.array([600.0, 1200.0])))
    with pytest.raises(rc.ModelError, match="speed and speed_rpm"):
        speed_from_table({"speed": 1.0, "speed_rpm": 2.0})
    with pytest.raises(rc.ModelError, match="speeds_rpm"):
        speed_from_table({"speeds_rpm": [600, "fast"]}, "speeds")
    with pytest.raises(rc.ModelError, match="speed_rpm"):
        speed_from_table({"speed_rpm": "600rpm"})
    with pytest.raises(rc.ModelError, match="speeds"):
        speeds_to_rad_s([1.0, 2.0], "furlongs")


def _rotor():
    rotor = rc.Rotor(beam="euler")
    rotor.shaft(np.linspace(0.0, 0.6, 7), diameter=0.02)
    rotor.disk(0.3, mass=5.0, Ip=0.0, Id=0.0)
    rotor.spring(0.3, cyy=20.0, czz=20.0)
    rotor.support(0.0, "pinned")
    rotor.support(0.6, "pinned")
    rotor.unbalance(0.3, me=1e-4)
    return rotor


def test_rpm_and_hz_inputs_give_the_rad_s_numbers():
    rotor = _rotor()
    w = np.linspace(50.0, 400.0, 15)
    a = rc.unbalance_response(rotor, w, probes=[(0.3, 0.0)], operating_range=(300.0, 350.0))
    b = rc.unbalance_response(rotor, rc.to_rpm(w), probes=[(0.3, 0.0)], units="rpm",
                              operating_range=tuple(rc.to_rpm(np.array([300.0, 350.0]))))
    c = rc.unbalance_response(rotor, [f"{v}Hz" for v in rc.to_hz(w)], probes=[(0.3, 0.0)],
                              operating_range=("300rad/s", "350 rad/s"))
    for r in (b, c):
        np.testing.assert_allclose(r.speeds, a.speeds, rtol=1e-14)
        np.testing.assert_allclose(r.amplitude(0), a.amplitude(0), rtol=1e-12)
        np.testing.assert_allclose(r.critical_speeds[0].af, a.critical_speeds[0].af, rtol=1e-9)
        np.testing.assert_allclose(r.critical_speeds[0].actual_sm,
                                   a.critical_speeds[0].actual_sm, rtol=1e-9)
    with pytest.raises(rc.ModelError, match="speeds"):
        rc.unbalance_response(rotor, w, units="rps?")
    with pytest.raises(rc.ModelError, match=r"speeds\[1\]"):
        rc.unbalance_response(rotor, ["100rpm", "fast"])


def test_figures_in_rpm():
    rotor = _rotor()
    w = np.linspace(50.0, 400.0, 15)
    r = rc.unbalance_response(rotor, w, probes=[(0.3, 0.0)])
    fig = r.plot(frequency_units="rpm")["bode"]
    ax = fig.axes[1]
    assert "rpm" in ax.get_xlabel()
    # the curve runs through the speeds asked for and those refined around the peak
    asked = r.curve(0)[3]
    assert asked.sum() == w.size < asked.size
    np.testing.assert_allclose(ax.lines[0].get_xdata()[asked], rc.to_rpm(w), rtol=1e-14)
    lag = np.mod(ax.lines[0].get_ydata()[asked], 360.0)  # drawn unwrapped
    np.testing.assert_allclose(lag, r.phase(0), rtol=0, atol=1e-9)
    with pytest.raises(rc.ModelError, match="frequency_units"):
        r.plot(frequency_units="knots")


def test_modal_and_campbell_take_rpm():
    rotor = _rotor()
    a = rc.modal(rotor, 300.0)
    b = rc.modal(rotor, rc.to_rpm(300.0), units="rpm")
    c = rc.modal(rotor, f"{rc.to_hz(300.0)!r}Hz")
    for m in (b, c):
        np.testing.assert_allclose(m.speed, 300.0, rtol=1e-14)
        np.testing.assert_allclose(m.frequencies, a.frequencies, rtol=1e-12)
    w = np.linspace(0.0, 600.0, 5)
    ca = rc.campbell(rotor, w, n_modes=2)
    cb = rc.campbell(rotor, rc.to_rpm(w), n_modes=2, units="rpm")
    np.testing.assert_allclose(cb.frequencies, ca.frequencies, rtol=1e-12)
    with pytest.raises(rc.ModelError, match="campbell speeds"):
        rc.campbell(rotor, w, units="rmp")
