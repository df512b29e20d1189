"""response_deflected_shape.png (issue 24): the legend hides no marker, names only the
components the rotor has, and the markers are the package's symbols."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

import rotorcas as rc
from rotorcas import plot_symbols as sym
from rotorcas.response.figures import deflected_shape_figure

PROBLEMS = Path(__file__).resolve().parents[2] / "problems"


@pytest.fixture(scope="module")
def jeffcott():
    rotor = rc.load_problem(PROBLEMS / "jeffcott.toml").rotor
    return rotor, rc.unbalance_response(rotor, np.linspace(300.0, 600.0, 7))


def _texts(fig):
    ax = fig.axes[0]
    return [ax.get_title(), *(t.get_text() for t in ax.get_legend().get_texts())]


def test_the_legend_names_only_what_the_rotor_has_and_hides_no_marker(jeffcott,
                                                                        figure_checks):
    rotor, resp = jeffcott
    fig = figure_checks.drawable(deflected_shape_figure(resp, 450.0, rotor=rotor))
    ax = fig.axes[0]
    figure_checks.assert_inside(fig)
    figure_checks.assert_no_overlap(fig)
    figure_checks.assert_units(ax)
    figure_checks.assert_legend_explains(ax)
    figure_checks.assert_legend_hides_no_marker(ax)
    # two oil films, a disk, an unbalance; no rigid support, so no support is named
    assert not any("support" in t or "triangle" in t or "square" in t for t in _texts(fig))
    kinds = {ln.get_gid() for ln in ax.lines} & set(sym.SYMBOLS)
    assert kinds == {"bearing", "disk", "unbalance"}
    films = next(ln for ln in ax.lines if ln.get_gid() == "bearing")
    np.testing.assert_allclose(films.get_xdata(), [0.0, 0.5])
    assert films.get_marker() == sym.SYMBOLS["bearing"].marker != "s"
    assert ax.get_title() == "1X deflected shape at 450 rad/s"
    # the components lie below the curves (which are >= 0 but the minor semi-axis)
    shape = resp.deflected_shape(450.0)
    for ln in ax.lines:
        if ln.get_gid() in sym.SYMBOLS:
            assert np.all(np.asarray(ln.get_ydata()) < 0), ln.get_gid()
    major = next(ln for ln in ax.lines if ln.get_gid() == "major")
    np.testing.assert_allclose(major.get_ydata(), 1e6 * shape.major, rtol=1e-12)


def test_without_the_rotor_the_model_s_components_are_drawn(jeffcott, figure_checks):
    _, resp = jeffcott
    fig = figure_checks.drawable(deflected_shape_figure(resp, 450.0, "rpm"))
    ax = fig.axes[0]
    figure_checks.assert_legend_explains(ax)
    figure_checks.assert_legend_hides_no_marker(ax)
    kinds = {ln.get_gid() for ln in ax.lines} & set(sym.SYMBOLS)
    assert kinds == {"bearing", "unbalance"}  # a model records no disks
    assert ax.get_title() == "1X deflected shape at 4297.2 rpm (450 rad/s)"


def test_the_paper_rotor_shows_its_supports_and_misalignment(figure_checks):
    rotor = rc.load_problem(PROBLEMS / "sarkar2010.toml").rotor
    resp = rc.unbalance_response(rotor, np.linspace(400.0, 500.0, 3),
                                 probes=[(0.4745, 0.0, "disk Y")])
    fig = figure_checks.drawable(resp.plot(rotor=rotor, speed=450.0)["deflected_shape"])
    ax = fig.axes[0]
    figure_checks.assert_inside(fig)
    figure_checks.assert_no_overlap(fig)
    figure_checks.assert_legend_explains(ax)
    figure_checks.assert_legend_hides_no_marker(ax)
    by = {ln.get_gid(): ln for ln in ax.lines}
    assert by["clamped"].get_marker() == "s" and by["pinned"].get_marker() == "^"
    np.testing.assert_allclose(by["clamped"].get_xdata(), [0.0])
    np.testing.assert_allclose(by["misalignment"].get_xdata(), [0.07])
    np.testing.assert_allclose(by["disk"].get_xdata(), [0.4745])
    with pytest.raises(rc.ModelError, match="rotor"):
        resp.plot(rotors=rotor)
