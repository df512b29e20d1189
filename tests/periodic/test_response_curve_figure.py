"""response_curves.png (``rc.plot.response_curve_figure``): the Neimark-Sacker labels inside
their axes, a legend for every line style and marker kind, units on every axis, and the speed
axis in the run's unit."""

from pathlib import Path

import numpy as np
import pytest
from matplotlib.backends.backend_agg import FigureCanvasAgg

import rotorcas as rc
from rotorcas.plot import response_curve_figure as _response_curve_figure

ROOT = Path(__file__).resolve().parents[2]


def response_curve_figure(*args, **kw):
    """The figure with a canvas to render its texts on (the figures are built without
    pyplot)."""
    fig = _response_curve_figure(*args, **kw)
    FigureCanvasAgg(fig)
    return fig


@pytest.fixture(scope="module")
def branch():
    rotor = rc.load_problem(ROOT / "problems" / "jeffcott.toml").rotor
    # the whirl onset near the right edge: where its label was clipped
    return rc.continuation(rotor, speeds=(795.0, 810.0), nonlinearity="film")


def test_the_bifurcation_labels_stay_inside_their_axes(branch, figure_checks):
    ns = [b for b in branch.bifurcations if b.kind == "neimark-sacker"]
    assert len(ns) == 1
    fig = response_curve_figure(branch, 0.0)
    figure_checks.assert_inside(fig)
    figure_checks.assert_no_overlap(fig)
    for ax in fig.axes:
        labels = [t for t in ax.texts if "Neimark-Sacker" in t.get_text()]
        assert len(labels) == 1 and f"{ns[0].speed:.5g} rad/s" in labels[0].get_text()
        figure_checks.assert_in_axes(fig, ax)
        figure_checks.assert_legend_explains(ax)
        figure_checks.assert_units(ax, ("y",))
        marker = next(ln for ln in ax.lines if ln.get_gid() == "bifurcation")
        np.testing.assert_allclose(marker.get_xdata(), [ns[0].speed], rtol=1e-12)
    figure_checks.assert_units(fig.axes[-1])
    legend = {t.get_text() for t in fig.legends[0].get_texts()}
    assert {"stable", "unstable", "bifurcation (Neimark-Sacker)"} <= legend


def test_the_speed_axis_takes_the_unit_asked(branch, figure_checks):
    fig = response_curve_figure(branch, 0.0, frequency_units="rpm")
    ax = fig.axes[-1]
    assert "(rpm)" in ax.get_xlabel()
    xs = np.concatenate([ln.get_xdata() for ln in ax.lines if ln.get_gid() != "bifurcation"])
    np.testing.assert_allclose([xs.min(), xs.max()], rc.to_rpm(np.array([795.0, 810.0])),
                               rtol=1e-9)
    assert any(" rpm" in t.get_text() for t in ax.texts)
    figure_checks.assert_inside(fig)
    for a in fig.axes:
        figure_checks.assert_in_axes(fig, a)
