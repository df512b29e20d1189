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


@pytest.fixture(scope="module")
def jeffcott_campbell():
    rotor = rc.load_problem(ROOT / "problems" / "jeffcott.toml").rotor
    return rc.campbell(rotor, (100.0, 1200.0), points=23, n_modes=6)


def _drawn(fig):
    from matplotlib.backends.backend_agg import FigureCanvasAgg

    if not hasattr(fig.canvas, "get_renderer"):
        FigureCanvasAgg(fig)
    return fig


@pytest.mark.parametrize(("orders", "units"), [((1.0,), "rad/s"), ((1.0, 0.5), "rpm")])
def test_campbell_figure_reads_as_the_issue_asks(jeffcott_campbell, figure_checks, orders,
                                                 units):
    """Distinct colours per branch (forward solid, backward dashed), no overlapping labels,
    the order labels inside the axes, the onset label clear of every branch."""
    camp = jeffcott_campbell
    fig = _drawn(campbell_figure(camp, orders=orders, frequency_units=units))
    ax = fig.axes[0]
    lines = [next(ln for ln in ax.lines if ln.get_gid() == f"line-{j}") for j in range(6)]
    assert len({ln.get_color() for ln in lines}) == 6
    assert not {"C3", "C2"} & {ln.get_color() for ln in lines}  # red/green: the damping's
    for j, ln in enumerate(lines):
        forward = camp.whirl_ratio[:, j].mean() >= 0
        assert ln.get_linestyle() == ("-" if forward else "--")
        assert ln.get_label() == f"mode {j + 1} {'F' if forward else 'B'}"
    assert {"forward", "backward"} == set(camp.whirl.ravel())
    figure_checks.assert_inside(fig)
    figure_checks.assert_no_overlap(fig)
    figure_checks.assert_in_axes(fig, ax)
    figure_checks.assert_units(ax)
    figure_checks.assert_legend_explains(ax)
    for o in orders:
        assert sum(t.get_text() == f"{o:g}X" for t in ax.texts) == 1
    onset = [t for t in ax.texts if t.get_text().startswith("instability onset")]
    assert len(onset) == 1
    on = camp.instability_onset[0]
    v = rc.to_rpm(on.speed) if units == "rpm" else on.speed
    assert f"{v:.5g} {units}" in onset[0].get_text()
    assert f"(mode {on.number} forward)" in onset[0].get_text()
    assert figure_checks.lines_crossing(fig, onset[0], lines) == []
    # every critical speed labelled once, with its mode number
    for c in camp.critical_speeds:
        cs = rc.to_rpm(c.speed) if units == "rpm" else c.speed
        assert sum(t.get_text() == f"{cs:.4g} (mode {c.number})" for t in ax.texts) == 1


def test_the_checks_catch_a_label_across_a_branch(jeffcott_campbell, figure_checks):
    """lines_crossing is not vacuous: the old vertical onset label crossed the branches."""
    fig = _drawn(campbell_figure(jeffcott_campbell))
    ax = fig.axes[0]
    on = jeffcott_campbell.instability_onset[0]
    t = ax.annotate("instability onset", (on.speed, 0.5 * ax.get_ylim()[1]), rotation=90,
                    ha="right", va="center")
    lines = [ln for ln in ax.lines if (ln.get_gid() or "").startswith("line-")]
    assert figure_checks.lines_crossing(fig, t, lines)
