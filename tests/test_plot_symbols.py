"""One symbol per component kind in every figure that draws the rotor (issue 24: squares
meant oil films in the deflected shape and clamped supports elsewhere)."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

import rotorcas as rc
from rotorcas import plot_symbols as sym
from rotorcas.plot import mode_shape_figure, rotor_figure, static_figure
from rotorcas.response.figures import deflected_shape_figure

PROBLEMS = Path(__file__).resolve().parents[1] / "problems"


def _marker_key(line):
    m = line.get_marker()
    path = m.vertices.round(6).tobytes() if hasattr(m, "vertices") else m
    return path, line.get_markeredgecolor()


def test_every_kind_has_its_own_marker():
    keys = {}
    for kind, s in sym.SYMBOLS.items():
        marker = s.marker.vertices.round(6).tobytes() if hasattr(s.marker, "vertices") else (
            s.marker)
        keys.setdefault((marker, s.color), []).append(kind)
    assert all(len(v) == 1 for v in keys.values()), keys
    markers = {k: s.marker for k, s in sym.SYMBOLS.items() if isinstance(s.marker, str)}
    # a square is a clamped support, nothing else; a triangle a pinned one
    assert [k for k, m in markers.items() if m == "s"] == ["clamped"]
    assert [k for k, m in markers.items() if m == "^"] == ["pinned"]
    assert set(sym.KINDS) == set(sym.SYMBOLS)
    assert [h.get_label() for h in sym.handles(["unbalance", "disk", "disk"])] == [
        "disk", "unbalance"]


def test_stations_of_a_rotor_and_of_its_model_agree():
    rotor = rc.load_problem(PROBLEMS / "sarkar2010.toml").rotor
    r, m = sym.rotor_stations(rotor), sym.model_stations(rotor.model)
    assert r["disk"] == [0.4745] and "disk" not in m  # a model records no disks
    for kind in ("bearing", "clamped", "pinned", "unbalance", "misalignment", "coupling"):
        np.testing.assert_allclose(m[kind], r[kind], rtol=1e-12, err_msg=kind)
    assert r["misalignment"] == [pytest.approx(0.07)]  # where the driven shaft starts
    assert r["coupling"] == [pytest.approx(0.05)]  # the flexible middle
    aligned = rc.load_problem(PROBLEMS / "sarkar2010.toml").rotor
    aligned.misalign(0.03, parallel=(0.0, 0.0))
    assert "misalignment" not in sym.rotor_stations(aligned)
    assert "misalignment" not in sym.model_stations(aligned.model)


@pytest.fixture(scope="module")
def drawings():
    """Every figure that draws the paper's rotor (plus the Jeffcott rotor's springs)."""
    rotor = rc.load_problem(PROBLEMS / "sarkar2010.toml").rotor
    eq = rc.static(rotor, speed=500.0)
    modes = rc.modal(rotor, speed=500.0, equilibrium=eq, n_modes=2)
    resp = rc.unbalance_response(rotor, np.linspace(300.0, 600.0, 7),
                                 probes=[(0.4745, 0.0, "disk Y")])
    return {"model": rotor_figure(rotor), "static": static_figure(eq),
            "shape": deflected_shape_figure(resp, 450.0, rotor=rotor),
            "shape_model": deflected_shape_figure(resp, 450.0),
            "modes": mode_shape_figure(modes, [0, 1], rotor=rotor)}


def test_a_kind_is_the_same_symbol_in_every_figure(drawings):
    seen = {}
    for name, fig in drawings.items():
        for ax in fig.axes:
            for line in ax.lines:
                kind = line.get_gid()
                if kind not in sym.SYMBOLS:
                    continue
                s = sym.SYMBOLS[kind]
                key = _marker_key(line)
                seen.setdefault(kind, set()).add(key)
                assert line.get_linestyle() == "None", (name, kind)
                assert line.get_label() in (s.label, "journal (y, z)",
                                            "misaligned coupling (step)"), (name, kind)
    assert all(len(keys) == 1 for keys in seen.values()), seen
    assert {"disk", "bearing", "clamped", "pinned", "coupling", "unbalance",
            "misalignment"} <= set(seen)


def test_mode_shapes_explain_the_components_in_one_legend(drawings, figure_checks):
    fig = figure_checks.drawable(drawings["modes"])
    assert len(fig.legends) == 1
    entries = {t.get_text() for t in fig.legends[0].get_texts()}
    assert {"disk", "oil-film bearing", "clamped support", "pinned support", "coupling",
            "unbalance", "shape at t = 0", "where each orbit starts (t = 0)"} <= entries
    assert "misalignment" not in entries  # a static offset, no part of a mode
    for ax in fig.axes:
        figure_checks.assert_legend_explains(ax)
        figure_checks.assert_units(ax)
        gids = {ln.get_gid() for ln in ax.lines}
        assert {"disk", "bearing", "clamped", "pinned", "unbalance"} <= gids
    # without the tick labels: a 3-D axes draws its own, and the tick Text artists it keeps
    # report stale positions (at x = 814 px in an 800 px figure, drawn nowhere)
    figure_checks.assert_inside(fig, ticks=False)
    figure_checks.assert_no_overlap(fig)
