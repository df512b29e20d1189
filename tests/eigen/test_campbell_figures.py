"""Figure data of the Campbell diagram (stability), the mode shapes and the rpm axes."""

from pathlib import Path

import numpy as np
import pytest

import rotorcas as rc
from rotorcas.plot import campbell_figure, mode_orbits, mode_shape_figure

ROOT = Path(__file__).resolve().parents[2]


def jeffcott(ky=1e6, kz=1e6):
    r = rc.Rotor()
    r.shaft(np.linspace(0.0, 0.6, 7), diameter=0.02)
    r.disk(0.2, mass=10.0, Ip=0.1, Id=0.05)
    r.spring(0.0, kyy=ky, kzz=kz)
    r.spring(0.6, kyy=ky, kzz=kz)
    return r


def _orbit_lines(fig, n_nodes):
    ax = fig.axes[0]
    lines = {ln.get_gid(): ln for ln in ax.lines if ln.get_gid()}
    return [np.array(lines[f"orbit-{n}"].get_data_3d()) for n in range(n_nodes)]


def test_a_circular_forward_mode_is_drawn_as_circles():
    modes = rc.modal(jeffcott(), speed=800.0)
    i = next(k for k, w in enumerate(modes.whirl) if w == "forward")
    assert modes.whirl_ratio[i] > 1 - 1e-9
    fig = mode_shape_figure(modes, i, rotor=jeffcott())
    x, y, z = mode_orbits(modes, i)
    radius = np.abs(modes.shape(i, "y"))[np.argsort(modes.x)]  # circular: |Y| = |Z| = r
    np.testing.assert_allclose(np.hypot(y, z)[:, 0], radius, rtol=1e-9, atol=1e-12)
    for n, (xs, ys, zs) in enumerate(_orbit_lines(fig, x.size)):
        np.testing.assert_allclose(xs, x[n])
        np.testing.assert_allclose(ys, y[n])
        r = np.hypot(ys, zs)
        np.testing.assert_allclose(r, r.mean(), rtol=1e-9, atol=1e-12)  # a circle
        # forward: the angle grows from +Y towards +Z
        assert np.all(ys[:-1] * np.diff(zs) - zs[:-1] * np.diff(ys) >= -1e-12)
    assert "forward" in fig.axes[0].get_title()
    gids = {ln.get_gid() for ln in fig.axes[0].lines}
    assert {"spring", "disk", "shape-t0"} <= gids


def test_a_planar_mode_is_drawn_as_a_line():
    modes = rc.modal(jeffcott(1e6, 4e6), speed=0.0)
    fig = mode_shape_figure(modes, 0)
    for _, ys, zs in _orbit_lines(fig, modes.x.size):
        sv = np.linalg.svd(np.vstack([ys, zs]), compute_uv=False)
        assert sv[1] <= 1e-9 * max(sv[0], 1e-300)  # rank one: a segment
    assert abs(modes.whirl_ratio[0]) < 1e-9
    with pytest.raises(rc.ModelError, match="kind"):
        mode_shape_figure(modes, 0, kind="cartoon")
    mode_shape_figure(modes, [0, 1], kind="planar")


def test_campbell_figure_shows_the_damping_and_the_onset():
    rotor = rc.load_problem(ROOT / "problems" / "jeffcott.toml").rotor
    camp = rc.campbell(rotor, np.linspace(500.0, 1000.0, 11), n_modes=4)
    fig = campbell_figure(camp, orders=(1.0, 0.5), frequency_units="rpm")
    ax = fig.axes[0]
    for j in range(4):
        sc = next(c for c in ax.collections if c.get_gid() == f"branch-{j}")
        np.testing.assert_allclose(np.asarray(sc.get_array()), camp.log_decrements[:, j])
        np.testing.assert_allclose(sc.get_offsets()[:, 0], rc.to_rpm(camp.speeds))
    onset = [ln for ln in ax.lines if ln.get_gid() == "onset"]
    assert len(onset) == len(camp.instability_onset) == 1
    np.testing.assert_allclose(onset[0].get_xdata()[0], rc.to_rpm(camp.instability_onset[0].speed))
    j = camp.instability_onset[0].index
    bad = next(ln for ln in ax.lines if ln.get_gid() == f"unstable-{j}")
    np.testing.assert_allclose(bad.get_xdata(), rc.to_rpm(camp.speeds[camp.unstable[:, j]]))
    assert "rpm" in ax.get_xlabel() and "rpm" in ax.get_ylabel()
    assert any("instability onset" in t.get_text() for t in ax.texts)
    # the 0.5X line meets the whirling branch near the onset: labelled from the grid
    half = [ln.get_xdata()[0] for ln in ax.lines if ln.get_gid() == "crossing-0.5X"]
    assert half and min(abs(np.array(half) - rc.to_rpm(camp.instability_onset[0].speed))) < 700
    crit = [ln.get_xdata()[0] for ln in ax.lines if ln.get_gid() == "critical"]
    np.testing.assert_allclose(crit, rc.to_rpm(np.array([c.speed for c in camp.critical_speeds])))
