"""The transient's period and spectral peaks (issue 22, item 4).

three_support at 1060 rad/s lies between its period doublings (1034.6 and 1093.6 rad/s): the
journals whirl at 1/2X with about 16 um while 1X is 1.3 um.  Over an even number of
revolutions such an orbit repeats exactly, so one-revolution harmonics called it steady and
showed only the small 1X; the period is now found first and the peaks read from the spectrum.
"""

from pathlib import Path

import numpy as np
import pytest

import rotorcas as rc
from rotorcas.analyses.simulate import echo
from rotorcas.dynamics.simulation import SimulationPresenter
from rotorcas.dynamics.spectrum import period_multiple, spectrum_peaks

PROBLEMS = Path(__file__).resolve().parents[2] / "problems"


def _signal(t, w, parts):
    """(y, ydot) (n_t, 2) of sum a cos(r w t + phi) in Y and b sin(r w t) in Z."""
    y = sum(np.column_stack([a * np.cos(r * w * t + f), b * np.sin(r * w * t)])
            for r, a, b, f in parts)
    yd = sum(np.column_stack([-a * r * w * np.sin(r * w * t + f), b * r * w * np.cos(r * w * t)])
             for r, a, b, f in parts)
    return y, yd


def test_quasi_periodic_signal_has_no_period_and_its_peaks_are_found():
    w = 300.0
    t = np.linspace(0.0, 40 * 2 * np.pi / w, 40 * 200 + 1)
    y, yd = _signal(t, w, [(0.43, 3e-6, 2e-6, 0.3), (1.0, 1e-6, 0.0, 0.0)])
    k, mismatch = period_multiple(t, [(y, yd)], w, revolutions=10, tol=5e-3)
    assert k is None and min(mismatch) > 5e-3  # 7 x 0.43 = 3.01 comes closest
    p = spectrum_peaks(t, y, yd, w, revolutions=10, period=None)
    assert p.period_multiple is None and p.order.size == 2
    # Hann window, peak offset by parabolic interpolation of the log-magnitude: a line
    # between two bins (0.43 X is 0.3 bin off at 10 revolutions) is placed to 0.02 bin
    # (0.002 X) and its amplitude restored to 1 % (measured 0.7 % at worst over offsets)
    np.testing.assert_allclose(p.order, [0.43, 1.0], atol=0.002)
    np.testing.assert_allclose(p.amplitude, [[3e-6, 2e-6], [1e-6, 0.0]], rtol=0.01,
                               atol=0.01 * 1e-6)


def test_period_two_signal_gives_exact_lines_at_half_orders():
    w = 300.0
    t = np.linspace(0.0, 30 * 2 * np.pi / w, 30 * 97 + 1)
    y, yd = _signal(t, w, [(0.5, 4e-6, 1e-6, 0.0), (1.0, 1e-6, 2e-7, 1.0),
                           (1.5, 3e-8, 0.0, 0.0)])
    k, _ = period_multiple(t, [(y, yd)], w, revolutions=9, tol=5e-3)
    assert k == 2
    p = spectrum_peaks(t, y, yd, w, revolutions=9, period=k)
    assert p.revolutions == 10  # 9 rounded up to whole periods
    np.testing.assert_array_equal(p.order, [0.5, 1.0, 1.5])
    # cubic Hermite resampling of 97 steps per revolution: error (w dt)^4 ~ 2e-6 relative
    np.testing.assert_allclose(p.amplitude, [[4e-6, 1e-6], [1e-6, 2e-7], [3e-8, 0.0]],
                               rtol=1e-4, atol=1e-4 * 4e-6)


@pytest.fixture(scope="module")
def doubled():
    rotor = rc.load_problem(PROBLEMS / "three_support.toml").rotor
    return rc.simulate(rotor, 1060.0, t_end=0.6, dt=1e-4, nonlinearity="film")


def test_period_doubled_transient_reports_its_half_frequency_whirl(doubled):
    sim = doubled
    assert sim.period_multiple == 2 and sim.window == 10
    for x in (0.0, 0.8):
        p = sim.peaks(x)
        assert p.order[0] == 0.5 and p.order[1] == 1.0
        half = p.amplitude[0].max()
        assert half > 5 * p.amplitude[1].max() and half > 10e-6
        # a second reading: numpy's FFT of the resampled displacement over 20 revolutions
        # (the orbit repeats to 1e-3 of its range every 2 revolutions)
        _, d = sim.resampled(x, revolutions=20)
        c = 2 * np.abs(np.fft.rfft(d, axis=0)) / d.shape[0]
        np.testing.assert_allclose(p.amplitude[:2], c[[10, 20]], rtol=5e-3)
        np.testing.assert_allclose(p.amplitude[1], sim.harmonics(x, 1).amplitude[0],
                                   rtol=1e-12)
        # the Hann-windowed reading (no period assumed) finds the same whirl
        h = spectrum_peaks(sim.t, sim.displacement(x), sim.velocity(x), sim.speed, 10, None)
        np.testing.assert_allclose(h.order[0], 0.5, atol=0.002)
        np.testing.assert_allclose(h.amplitude[0], p.amplitude[0], rtol=0.01)


def test_the_summary_shows_the_period_and_the_peaks(doubled):
    s = SimulationPresenter().summary(doubled)
    assert s["period_multiple"] == 2
    first = s["peaks"][0]
    assert first["x_m"] == 0.0 and first["order"][0] == 0.5
    assert first["amplitude_y_m"][0] > 10e-6
    lines = "\n".join(echo(doubled, s))
    assert "period 2 revolutions" in lines and "0.5X" in lines


def test_synchronous_response_is_period_one_with_the_linear_1x():
    rotor = rc.load_problem(PROBLEMS / "sarkar2010.toml").rotor
    sim = rc.simulate(rotor, 500.0, t_end=0.3, dt=5e-5, nonlinearity="linear", x0="linear")
    assert sim.period_multiple == 1 and sim.steady
    xb = 0.2205
    p = sim.peaks(xb)
    assert p.order[0] == 1.0
    # the frequency-domain 1X (the receptance solve) against the transient's line: Newmark's
    # phase error (w dt)^2 / 12 = 5e-5
    rows, _ = sim.system.station_rows(xb)
    np.testing.assert_allclose(p.amplitude[0], np.abs(rows @ sim.system.harmonic_response()),
                               rtol=1e-3)
    assert np.all(p.amplitude[1:] < 1e-3 * p.amplitude[0].max())
