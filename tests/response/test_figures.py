"""The unbalance response's figures as an engineer reads them (on the drawn artists, not
pixels): the Bode legend explains the operating band and the peak markers, the polar plot
gives each probe its own axes and scale, passes through the exact response at the speeds
asked for and is smooth at a sharp peak (refined there), its speed labels do not pile up,
and the API 684 table lists each mode once."""

from pathlib import Path

import numpy as np
import pytest
from matplotlib.backends.backend_agg import FigureCanvasAgg

import rotorcas as rc
from rotorcas.analyses import ANALYSES, Context
from rotorcas.response.api684 import group_modes
from rotorcas.response.figures import api684_figure, bode_figure, polar_figure

ROOT = Path(__file__).resolve().parents[2]


def drawn(fig):
    """The figure with a canvas to render its texts on (built without pyplot)."""
    if not hasattr(fig.canvas, "get_renderer"):
        FigureCanvasAgg(fig)
    return fig


@pytest.fixture(scope="module")
def sarkar():
    """sarkar2010.toml's [response]: 100 rpm steps, a peak of AF 48 at 6229 rpm, probes at the
    bearing (small) and the disk (large), the operating range 4500-5000 rpm."""
    problem = rc.load_problem(ROOT / "problems" / "sarkar2010.toml")
    return ANALYSES["response"].run(Context(problem), problem.options("response"))


@pytest.fixture(scope="module")
def coarse(sarkar):
    problem = rc.load_problem(ROOT / "problems" / "sarkar2010.toml")
    return ANALYSES["response"].run(Context(problem),
                                    problem.options("response", {"refine": False}))


def test_refined_speeds_are_kept_apart_and_the_asked_ones_are_exact(sarkar, coarse):
    assert coarse.refined_speeds is None
    np.testing.assert_array_equal(sarkar.speeds, coarse.speeds)
    np.testing.assert_array_equal(sarkar.response, coarse.response)
    extra = sarkar.refined_speeds
    assert 50 <= extra.size <= 400 and np.all(np.diff(extra) > 0)
    assert extra.min() > sarkar.speeds.min() and extra.max() < sarkar.speeds.max()
    # none on top of a speed asked for
    gap = np.min(np.abs(extra[:, None] - sarkar.speeds[None, :]))
    assert gap > 1e-3
    # each refined response is the response at that speed
    rotor = rc.load_problem(ROOT / "problems" / "sarkar2010.toml").rotor
    for k in (0, extra.size // 2, extra.size - 1):
        direct = rc.unbalance_response(rotor, [extra[k]], refine=False)
        np.testing.assert_allclose(sarkar.refined_response[k], direct.response[0],
                                   rtol=1e-8, atol=1e-9 * np.abs(direct.response).max())
    # the half-power band of the sharp peak holds refined speeds, in 4 deg phase steps
    peak = max((c for c in sarkar.critical_speeds if c.probe == "disk Y"),
               key=lambda c: c.amplitude)
    w, _, lag, asked = sarkar.curve("disk Y")
    band = (w >= peak.n1) & (w <= peak.n2)
    assert np.count_nonzero(band & ~asked) >= 20 and np.count_nonzero(band & asked) <= 2
    assert np.max(np.abs(np.diff(lag[band]))) < 6.0
    w0, _, lag0, _ = coarse.curve("disk Y")
    band0 = (w0 >= peak.n1 - 15) & (w0 <= peak.n2 + 15)
    assert np.max(np.abs(np.diff(lag0[band0]))) > 30.0  # the polygon the issue saw


def test_bode_legend_explains_the_band_and_the_peaks(sarkar, figure_checks):
    fig = drawn(bode_figure(sarkar, frequency_units="rpm"))
    ax_a, ax_p = fig.axes[:2]
    figure_checks.assert_inside(fig)
    figure_checks.assert_no_overlap(fig)
    figure_checks.assert_units(ax_a, ("y",))
    figure_checks.assert_units(ax_p)
    figure_checks.assert_legend_explains(ax_a)
    figure_checks.assert_legend_explains(ax_p)
    legend = {t.get_text() for t in fig.legends[0].get_texts()}
    assert "operating range 4500-5000 rpm" in legend
    assert "response peak (critical speed, API 684)" in legend
    assert {p.name for p in sarkar.probes} <= legend
    assert "(rpm)" in ax_p.get_xlabel()
    # the peaks where the result has them, in rpm
    line = next(ln for ln in ax_a.lines if ln.get_gid() == "peaks-disk Y")
    want = [c for c in sarkar.critical_speeds if c.probe == "disk Y"]
    np.testing.assert_allclose(line.get_xdata(), rc.to_rpm(np.array([c.speed for c in want])))
    np.testing.assert_allclose(line.get_ydata(), [1e6 * c.amplitude for c in want])
    # the amplitude curve passes through every speed asked for
    curve = next(ln for ln in ax_a.lines if ln.get_gid() == "amplitude-disk Y")
    x, y = curve.get_data()
    k = np.searchsorted(x, rc.to_rpm(sarkar.speeds))
    np.testing.assert_allclose(y[k], 1e6 * sarkar.amplitude("disk Y"), rtol=1e-12)


def test_polar_plot_one_axes_per_probe_with_its_own_scale(sarkar, figure_checks):
    fig = drawn(polar_figure(sarkar, frequency_units="rpm"))
    polar = [ax for ax in fig.axes if ax.name == "polar"]
    assert [ax.get_title() for ax in polar] == [p.name for p in sarkar.probes]
    for ax, p in zip(polar, sarkar.probes, strict=True):
        top = 1e6 * sarkar.curve(p)[1].max()
        assert ax.get_rmax() == pytest.approx(1.12 * top, rel=1e-9)  # its own scale
        line = next(ln for ln in ax.lines if ln.get_gid() == f"response-{p.name}")
        theta, radius = (np.asarray(v) for v in line.get_data())
        # through the exact response at every speed asked for
        asked = sarkar.curve(p)[3]
        np.testing.assert_allclose(radius[asked], 1e6 * sarkar.amplitude(p), rtol=1e-12)
        np.testing.assert_allclose(np.degrees(theta[asked]), sarkar.phase(p), atol=1e-9)
        assert radius.size == sarkar.speeds.size + sarkar.refined_speeds.size
        figure_checks.assert_legend_explains(ax)
        figure_checks.assert_in_axes(fig, ax)
        # each of its peaks labelled with its speed
        texts = {t.get_text() for t in ax.texts}
        for c in sarkar.critical_speeds:
            if c.probe == p.name:
                assert f"{rc.to_rpm(c.speed):.5g} rpm" in texts
    bearing = polar[0].get_rmax()
    disk = polar[2].get_rmax()
    assert disk > 20 * bearing  # one scale for all would flatten the bearing's response
    figure_checks.assert_inside(fig)
    figure_checks.assert_no_overlap(fig)


def test_polar_labels_do_not_pile_up_on_a_fine_grid(figure_checks):
    """Many peaks and close speeds: labels that cannot be placed clear are left out."""
    problem = rc.load_problem(ROOT / "problems" / "jeffcott.toml")
    resp = ANALYSES["response"].run(Context(problem), problem.options("response"))
    fig = drawn(polar_figure(resp))
    figure_checks.assert_no_overlap(fig)
    figure_checks.assert_inside(fig)
    assert len([ax for ax in fig.axes if ax.name == "polar"]) == len(resp.probes) == 6


def test_the_api684_table_lists_each_mode_once(sarkar, figure_checks):
    modes = sarkar.response_modes
    # the first mode is seen at all four probes (4302-4389 rpm), the second too (6229 rpm)
    assert len(sarkar.critical_speeds) == 8 and len(modes) == 2
    assert [len(m.peaks) for m in modes] == [4, 4]
    for m in modes:
        assert len(set(m.probes)) == len(m.probes)  # a probe shows a mode once
        spare = [c.actual_sm - c.required_sm for c in m.peaks if c.af is not None]
        assert m.governing.actual_sm - m.governing.required_sm == min(spare)
    fig = drawn(api684_figure(sarkar, "rpm"))
    table = fig.axes[0].tables[0]
    cells = table.get_celld()
    n_rows = max(k[0] for k in cells)
    assert n_rows == len(modes)
    for i, m in enumerate(modes, start=1):
        row = [cells[i, j].get_text().get_text() for j in range(7)]
        assert row[0] == str(m.number)
        assert row[1] == f"{rc.to_rpm(m.speed):.1f}"
        assert row[2] == f"{m.af:.3g}"
        assert row[5] == "NO"  # sarkar2010's operating range is too close to both
        assert row[6] == f"{m.governing.probe} (of 4)"
    assert cells[0, 0].get_text().get_text() == "critical"
    figure_checks.assert_inside(fig)
    figure_checks.assert_table_fits(fig, table)
    s = sarkar.summary()
    assert [r["critical"] for r in s["api684_modes"]] == [1, 2]
    from rotorcas.analyses import ANALYSES as A
    lines = A["response"].echo(sarkar, s)
    assert [ln.split(":")[0] for ln in lines[1:]] == ["  critical 1", "  critical 2"]
    assert "at bearing Y (governing, of 4 probes): AF=15.6" in lines[1]
    assert len(s["api684"]) == 8  # the per-probe rows are kept


def test_group_modes_keeps_close_modes_of_one_probe_apart():
    from rotorcas.response.api684 import ResponsePeak

    a = ResponsePeak(100.0, "p", 1.0, 10.0, 95.0, 105.0)
    b = ResponsePeak(103.0, "p", 2.0, 10.0, 98.0, 108.0)   # overlaps a, same probe
    c = ResponsePeak(101.0, "q", 1.5, 10.0, 96.0, 106.0)
    d = ResponsePeak(200.0, "q", 1.5, 20.0, 195.0, 205.0)  # another band
    modes = group_modes([d, b, c, a])
    assert [m.probes for m in modes] == [("p", "q"), ("p",), ("q",)]
    assert [m.number for m in modes] == [1, 2, 3]
    # no margins: the largest AF governs, then the largest amplitude
    assert modes[0].governing is c
