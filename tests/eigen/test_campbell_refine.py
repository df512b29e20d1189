"""Crossings between Campbell grid speeds by inverse iteration on the quadratic problem agree
with the full decomposition at every speed the root finder visits (the method it replaces,
kept as ``trace_campbell(..., refine=False)``), and the iteration refuses roots it cannot
resolve.
"""

from pathlib import Path

import numpy as np
import pytest

import rotorcas as rc
from rotorcas.eigen import roots as rt
from rotorcas.eigen.campbell import trace_campbell
from rotorcas.eigen.modes import linear_system
from rotorcas.eigen.refine import bandwidth, refine_root

ROOT = Path(__file__).resolve().parents[2]

W26 = np.linspace(0.0, 1000.0, 26)


def _cases():
    # (name, rotor from the helpers fixture, speeds, n_modes, every root between grid speeds
    # by inverse iteration)
    yield "ross 6", lambda h: h.rotorcas_rotor(h.spec(6)), W26, 6, True
    yield "ross 24", lambda h: h.rotorcas_rotor(h.spec(24)), W26, 6, True
    yield "ross 48", lambda h: h.rotorcas_rotor(h.spec(48)), W26, 6, True  # Arnoldi on the grid
    yield "films", lambda h: rc.load_problem(ROOT / "problems" / "jeffcott.toml").rotor, \
        np.linspace(100.0, 1200.0, 23), 6, True
    yield "gyroscopic disk", lambda h: h.tip_disk_rotor(), np.linspace(0.0, 3000.0, 31), 4, True
    # the slow whirl beside a stiff light part: inverse iteration cannot resolve it (its
    # steps creep ~1e-11 a step) and leaves every root to the full decomposition
    yield "stiff light part", lambda h: h.cross_coupled(1e5, True), np.linspace(0.0, 1000.0, 11), \
        2, False


CASES = list(_cases())


@pytest.mark.parametrize("name, make, speeds, n_modes, iterated", CASES,
                         ids=[c[0] for c in CASES])
def test_crossings_agree_with_a_full_decomposition_at_every_speed(name, make, speeds,
                                                                   n_modes, iterated, helpers):
    stats: dict = {}
    got = trace_campbell(make(helpers), speeds, n_modes, 1.0, refine=True, stats=stats)
    ref = trace_campbell(make(helpers), speeds, n_modes, 1.0, refine=False)
    if iterated:
        assert stats["iterated"] > 0 and stats["fallbacks"] == 0, stats
    else:
        assert stats["iterated"] == 0 and stats["fallbacks"] > 0, stats
    # the grid is the same computation in both
    for a in ("frequencies", "damping_ratios", "log_decrements", "whirl_ratio", "whirl"):
        np.testing.assert_array_equal(getattr(got, a), getattr(ref, a))
    assert got.stable == ref.stable
    assert len(got.critical_speeds) == len(ref.critical_speeds) > 0
    for a, b in zip(got.critical_speeds, ref.critical_speeds, strict=True):
        assert (a.index, a.whirl, a.order) == (b.index, b.whirl, b.order)
        np.testing.assert_allclose(a.speed, b.speed, rtol=1e-10)
        np.testing.assert_allclose(a.frequency, b.frequency, rtol=1e-10)
        # -2 pi Re/Im: its error is that of Re(lambda), relative to |lambda|
        np.testing.assert_allclose(a.log_decrement, b.log_decrement, rtol=0, atol=1e-10)
    assert len(got.instability_onset) == len(ref.instability_onset)
    for a, b in zip(got.instability_onset, ref.instability_onset, strict=True):
        assert (a.index, a.whirl, a.gains) == (b.index, b.whirl, b.gains)
        # the root of a damping ratio (~1e-2 per 100 rad/s): 1e-10 of it is ~1e-10 rad/s
        np.testing.assert_allclose(a.speed, b.speed, rtol=1e-9)
        np.testing.assert_allclose(a.frequency, b.frequency, rtol=1e-10)


@pytest.mark.parametrize("n_elements, speed", [(6, 480.0), (24, 730.0), (48, 15.0)])
def test_inverse_iteration_converges_to_the_inverse_form_roots(n_elements, speed, helpers):
    """From the roots and vectors 20 rad/s away, every one of the 12 slowest roots of the
    benchmark rotor, against the full decomposition of the inverse first-order form."""
    rotor = helpers.rotorcas_rotor(helpers.spec(n_elements))
    _, M, D, K, _ = linear_system(rotor, speed - 20.0)
    lam0, v0 = rt.oscillatory(*rt.inverse_form(M, D, K)[:2])
    _, M, D, K, _ = linear_system(rotor, speed)
    lam, vec = rt.oscillatory(*rt.inverse_form(M, D, K)[:2])
    band = bandwidth(M, D, K)
    assert band == 7  # the shaft line's elements: banded factorisations
    for k in range(12):
        for b in (band, None):  # banded and dense factorisations
            found = refine_root(M, D, K, lam0[k], v0[:, k], b)
            assert found is not None
            np.testing.assert_allclose(found[0], lam[k], rtol=1e-11)
            v = vec[:, k] / np.linalg.norm(vec[:, k])
            np.testing.assert_allclose(abs(np.vdot(v, found[1])), 1.0, atol=1e-10)


def test_inverse_iteration_refuses_the_unresolved_slow_whirl_beside_a_stiff_part(helpers):
    """Its Newton steps creep one way instead of settling: no root rather than one ~1e-6
    off (as far off as the inverse form's own root is there, by an extended-precision
    residual)."""
    for q in (1e5, 3e4):
        _, M, D, K, _ = linear_system(helpers.cross_coupled(q, True), 0.0)
        lam, vec = rt.oscillatory(*rt.inverse_form(M, D, K)[:2])
        for k in range(2):
            assert refine_root(M, D, K, lam[k] * (1 + 1e-6), vec[:, k]) is None
