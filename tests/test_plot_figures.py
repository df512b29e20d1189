"""What an engineer reads off the figures of rotorcas.plot (issue 24), checked on the drawn
artists: the static line and its journals, the orbit, the spectrum, the evolution and the
drawing of the model (the 1X deflected shape: tests/response; the symbols shared by every
drawing of the rotor: tests/test_plot_symbols.py)."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

import rotorcas as rc
from rotorcas import plot_symbols as sym
from rotorcas.plot import (
    evolution_figure,
    nonlinearity_text,
    orbit_figure,
    rotor_figure,
    spectrum_figure,
    speed_text,
    static_figure,
)

PROBLEMS = Path(__file__).resolve().parents[1] / "problems"
SPEED = 500.0
JOURNAL = 0.2205


@pytest.fixture(scope="module")
def paper():
    rotor = rc.load_problem(PROBLEMS / "sarkar2010.toml").rotor
    eq = rc.static(rotor, speed=SPEED)
    return rotor, eq


@pytest.fixture(scope="module")
def train():
    rotor = rc.load_problem(PROBLEMS / "industrial_train.toml").rotor
    return rotor, rc.static(rotor, speed=400.0)


@pytest.fixture(scope="module")
def motions(paper):
    rotor, eq = paper
    sim = rc.simulate(rotor, SPEED, t_end=0.25, dt=1e-4, nonlinearity="quadratic",
                      equilibrium=eq)
    orb = rc.periodic_orbit(rotor, SPEED, equilibrium=eq)
    return sim, orb


def _readable(fc, fig, axes=None):
    """The shared checks: texts inside the figure and apart, units (an axis shared with
    another reads its unit there), legends explain."""
    fc.drawable(fig)
    fc.assert_inside(fig)
    fc.assert_no_overlap(fig)
    for ax in axes if axes is not None else fig.axes:
        shared = [n for n in ("x", "y") if getattr(ax, f"get_shared_{n}_axes")().get_siblings(ax)
                  != [ax] and not getattr(ax, f"get_{n}label")()]
        for n in shared:  # its sibling states the unit
            assert any(fc.UNIT.search(getattr(o, f"get_{n}label")())
                       for o in getattr(ax, f"get_shared_{n}_axes")().get_siblings(ax)), n
        fc.assert_units(ax, [n for n in ("x", "y") if n not in shared])
        fc.assert_legend_explains(ax)
        fc.assert_in_axes(fig, ax)
    return fig


def _legend(ax):
    return [t.get_text() for t in ax.get_legend().get_texts()]


def _line(ax, gid):
    return next(ln for ln in ax.lines if ln.get_gid() == gid)


# -- static.png ------------------------------------------------------------------------------
def test_static_gives_the_journals_an_axis_of_their_own(paper, figure_checks):
    _, eq = paper
    fig = static_figure(eq)
    shaft, journals = fig.axes
    _readable(figure_checks, fig)
    b = eq.bearings[0]
    c = eq.model.bearings[0][2].clearance
    # the misalignment step sets the shaft axis to hundreds of micrometres: there the
    # journal's -21.5 um is under 3 % of the range, on its own axis over a quarter of it
    y_um = 1e6 * b.y
    assert y_um == pytest.approx(-21.517, abs=1e-3)
    assert abs(y_um) / np.ptp(shaft.get_ylim()) < 0.03
    lo, hi = journals.get_xlim()
    assert lo <= 1e6 * min(b.y, -c) and hi >= 1e6 * c
    assert abs(y_um) / (hi - lo) > 0.25
    assert journals.get_ylim()[0] <= 1e6 * min(b.z, -c)
    mark = _line(journals, "journal-0")
    np.testing.assert_allclose([mark.get_xdata()[0], mark.get_ydata()[0]],
                               [1e6 * b.y, 1e6 * b.z], rtol=1e-15)
    assert "(-21.5, -12.4)" in " ".join(_legend(journals))
    assert "um" in journals.get_xlabel().replace("$\\mu$m", "um")
    # the shaft line marks the journal at its y and z, with the film's symbol
    ring = _line(shaft, "bearing")
    np.testing.assert_allclose(ring.get_ydata(), [1e6 * b.y, 1e6 * b.z], rtol=1e-15)
    assert ring.get_marker() == sym.SYMBOLS["bearing"].marker
    assert str(SPEED)[:3] in shaft.get_title() and "rpm" in shaft.get_title()


def test_static_labels_the_misalignment_step(paper, figure_checks):
    _, eq = paper
    fig = static_figure(eq)
    shaft = fig.axes[0]
    step = _line(shaft, "misalignment")
    c = eq.model.couplings[0]
    D = 1e6 * eq.displacements.reshape(-1, 4)
    np.testing.assert_allclose(step.get_xdata(), [0.07], rtol=1e-12)
    np.testing.assert_allclose(step.get_ydata(), [(D[c.right, 0] + D[c.driven, 0]) / 2],
                               rtol=1e-12)
    assert D[c.right, 0] - D[c.driven, 0] == pytest.approx(1000.0, rel=1e-9)  # 1 mm in y
    label = next(t for t in shaft.texts if t.get_gid() == "step")
    assert "coupling offset" in label.get_text() and "y +1000" in label.get_text()
    assert "z " not in label.get_text()  # no offset in z
    assert any("misaligned coupling" in t for t in _legend(shaft))
    assert any("clamped" in t for t in _legend(shaft)) and any("pinned" in t
                                                                for t in _legend(shaft))


def test_static_of_a_train_names_every_journal(train, figure_checks):
    _, eq = train
    fig = static_figure(eq)
    shaft, journals = fig.axes
    _readable(figure_checks, fig)
    entries = _legend(journals)
    for b in eq.bearings:
        assert any(f"x = {b.x:g} m" in t for t in entries), b.x
    # two misaligned couplings, each with its offsets (parallel in um, angular in mrad)
    labels = sorted((t for t in shaft.texts if t.get_gid() == "step"),
                    key=lambda t: t.xy[0])
    assert len(labels) == 2
    assert "y +50" in labels[0].get_text() and "z -30" in labels[0].get_text()
    assert "rot_y +0.2 mrad" in labels[0].get_text()
    assert "rot_z -0.2 mrad" in labels[1].get_text()
    # the clearances (50, 55, 60 um) share the axis in micrometres
    assert journals.get_xlim()[1] == pytest.approx(1.1 * 60.0, rel=1e-9)


# -- orbit.png -------------------------------------------------------------------------------
def test_orbit_says_which_model_drew_each_curve_and_the_speed(motions, figure_checks):
    sim, orb = motions
    fig = orb.plot(transient=sim)["orbit"]
    ax = fig.axes[0]
    _readable(figure_checks, fig)
    entries = _legend(ax)
    assert any("periodic orbit" in t and "fourier" in t and "full film forces" in t
               for t in entries), entries
    assert any("transient" in t and "newmark" in t and nonlinearity_text("quadratic") in t
               for t in entries), entries
    title = ax.get_title()
    assert f"x = {JOURNAL:g} m (journal)" in title
    assert speed_text(SPEED) in title and "4774.6 rpm" in title
    drawn = _line(ax, "orbit-0")
    np.testing.assert_allclose(drawn.get_xdata()[:-1], 1e6 * orb.orbit(JOURNAL)[:, 0],
                               rtol=1e-12)
    # the transient alone says its model too
    alone = _readable(figure_checks, sim.plot()["orbit_transient"]).axes[0]
    assert any("newmark" in t and "quadratic" in t for t in _legend(alone))
    assert speed_text(SPEED) in alone.get_title()


def test_orbit_arrow_points_to_the_bearing_centre(figure_checks):
    t = np.linspace(0, 2 * np.pi, 64, endpoint=False)
    xy = 1e-6 * np.column_stack([np.cos(t), 0.5 * np.sin(t)])
    center = np.array([-21.5e-6, -12.4e-6])  # journal relative to the bearing centre
    fig = orbit_figure({"a circle": xy}, "orbit at x = 1 m", clearance=30e-6, center=center,
                       speed=100.0)
    ax = fig.axes[0]
    _readable(figure_checks, fig)
    arrow = next(a for a in ax.texts if a.get_gid() == "to-centre")
    tip = np.asarray(arrow.xyann)
    # from the static position (origin) away from the journal offset: towards the centre
    np.testing.assert_allclose(tip / np.hypot(*tip), -center / np.hypot(*center), rtol=1e-12)
    assert "eps = 0.827" in arrow.get_text()  # hypot(21.5, 12.4) / 30
    assert "100 rad/s (954.93 rpm)" in ax.get_title()


# -- spectrum.png ----------------------------------------------------------------------------
def test_spectrum_stems_are_the_zero_to_peak_amplitudes_of_a_known_signal(figure_checks):
    w = 300.0
    revs, per = 8, 64
    t = 2 * np.pi / w * np.arange(revs * per) / per
    signal = (3e-6 * np.sin(w * t) + 0.5e-6 * np.cos(3 * w * t + 0.3)
              + 1e-8 * np.sin(2.5 * w * t))
    fig = spectrum_figure(t, signal, w, "Y spectrum at x = 1 m")
    ax = fig.axes[0]
    _readable(figure_checks, fig)
    heads = _line(ax, "stem-heads")
    assert heads.get_linestyle() == "None"  # discrete: no line joins the harmonics
    np.testing.assert_allclose(heads.get_xdata(), [1.0, 2.5, 3.0], rtol=1e-12)
    np.testing.assert_allclose(heads.get_ydata(), [3.0, 0.01, 0.5], rtol=1e-9)
    stems = next(c for c in ax.collections if c.get_gid() == "stems")
    tops = [seg[:, 1].max() for seg in stems.get_segments()]
    np.testing.assert_allclose(tops, [3.0, 0.01, 0.5], rtol=1e-9)
    bottoms = [seg[:, 1].min() for seg in stems.get_segments()]
    assert all(b == pytest.approx(ax.get_ylim()[0]) for b in bottoms)  # from the axis
    assert "0-pk" in ax.get_ylabel()
    assert speed_text(w) in ax.get_title() and "2864.8 rpm" in ax.get_title()
    assert [a.get_text() for a in ax.texts] == ["1X", "2X", "3X"]


def test_presented_spectra_name_the_model_and_the_speed(motions, figure_checks):
    sim, orb = motions
    figs = orb.plot()["spectrum"], sim.plot()["spectrum_transient"]
    for fig in figs:  # the long titles too stay inside the figure
        _readable(figure_checks, fig)
    periodic, transient = (fig.axes[0].get_title() for fig in figs)
    assert "fourier" in periodic and "full film forces" in periodic
    assert "newmark" in transient and "quadratic" in transient
    for title in (periodic, transient):
        assert speed_text(SPEED) in title and f"x = {JOURNAL:g} m" in title


# -- evolution.png ---------------------------------------------------------------------------
def _beating(w, revs, per=100):
    t = 2 * np.pi / w * np.arange(revs * per + 1) / per
    amp = 1e-6 * (1.0 + np.exp(-t / (40 * 2 * np.pi / w)))
    return t, amp * np.sin(w * t + 0.2)


def test_evolution_is_an_envelope_per_revolution_and_the_last_ones_in_detail(figure_checks):
    w = 500.0
    t, y = _beating(w, 160)
    fig = evolution_figure(t, y, "evolution at x = 1 m: newmark, full film forces", speed=w)
    ax, dx = fig.axes
    _readable(figure_checks, fig)
    top, bottom = _line(ax, "envelope-max"), _line(ax, "envelope-min")
    assert top.get_xdata().size == 160  # one point per revolution
    k = 17
    rev = slice(100 * k, 100 * (k + 1) + 1)
    assert top.get_ydata()[k] == pytest.approx(1e6 * y[rev].max(), rel=1e-12)
    assert bottom.get_ydata()[k] == pytest.approx(1e6 * y[rev].min(), rel=1e-12)
    # no solid band: the 16000 samples are not drawn on the left
    assert all(ln.get_xdata().size <= 160 for ln in ax.lines)
    detail = _line(dx, "detail")
    T = 2 * np.pi / w
    assert np.ptp(detail.get_xdata()) == pytest.approx(3 * T, rel=1e-9)
    np.testing.assert_allclose(detail.get_ydata(), 1e6 * y[-301:], rtol=1e-15)
    title = fig.get_suptitle()
    assert "newmark" in title and "full film forces" in title and speed_text(w) in title
    assert "3 revolutions" in dx.get_title()


def test_a_short_evolution_draws_its_trace_too(figure_checks):
    w = 500.0
    t, y = _beating(w, 12)
    fig = evolution_figure(t, y, "short", speed=w)
    _readable(figure_checks, fig)
    trace = _line(fig.axes[0], "trace")
    assert trace.get_xdata().size == t.size
    assert _line(fig.axes[0], "envelope-max").get_xdata().size == 12


def test_presented_evolution_names_the_model_and_the_speed(motions, figure_checks):
    sim, _ = motions
    fig = sim.plot()["evolution"]
    _readable(figure_checks, fig)
    title = fig.get_suptitle()
    assert f"x = {JOURNAL:g} m (journal)" in title and "newmark" in title
    assert nonlinearity_text("quadratic") in title and speed_text(SPEED) in title


# -- model.png -------------------------------------------------------------------------------
def test_model_shows_the_unbalance_and_the_misalignment(paper, figure_checks):
    rotor, _ = paper
    fig = rotor_figure(rotor)
    ax = fig.axes[0]
    _readable(figure_checks, fig, axes=[])
    figure_checks.assert_legend_explains(ax)
    figure_checks.assert_in_axes(fig, ax)
    unb = _line(ax, "unbalance")
    np.testing.assert_allclose(unb.get_xdata(), [0.4745])
    label = next(t for t in ax.texts if t.get_gid() == "unbalance-label")
    assert label.get_text() == "me = 1.25e-04 kg m"
    mis = _line(ax, "misalignment")
    np.testing.assert_allclose(mis.get_xdata(), [0.07])  # where the driven shaft starts
    assert next(t for t in ax.texts if t.get_gid() == "misalignment-label").get_text() == (
        "y 1 mm")
    entries = _legend(ax)
    for kind in ("disk", "bearing", "clamped", "pinned", "coupling", "unbalance",
                 "misalignment"):
        assert sym.SYMBOLS[kind].label in entries, kind
    assert "spring to ground" not in entries  # none in this rotor
    assert "x (m)" == ax.get_xlabel()


def test_model_of_a_crowded_train_keeps_its_labels_apart(figure_checks):
    rotor = rc.load_problem(PROBLEMS / "industrial_train.toml").rotor
    rotor.unbalance(1.30769, me=2e-4)
    rotor.unbalance(1.39539, me=3e-5)
    fig = rotor_figure(rotor)
    ax = fig.axes[0]
    figure_checks.drawable(fig)
    figure_checks.assert_inside(fig)
    figure_checks.assert_no_overlap(fig)
    figure_checks.assert_in_axes(fig, ax)
    figure_checks.assert_legend_explains(ax)
    mis = sorted(t.get_text() for t in ax.texts if t.get_gid() == "misalignment-label")
    assert mis == ["y -0.04 mm, z 0.02 mm\nrot_z -0.2 mrad",
                   "y 0.05 mm, z -0.03 mm\nrot_y 0.2 mrad"]
    assert len([t for t in ax.texts if t.get_gid() == "unbalance-label"]) == 4


def test_model_draws_springs_and_point_masses(figure_checks):
    rotor = rc.Rotor()
    rotor.shaft(np.linspace(0.0, 0.6, 7), diameter=0.02)
    rotor.disk(0.2, mass=10.0, Ip=0.1, Id=0.05)
    rotor.spring(0.0, kyy=1e6, kzz=1e6)
    rotor.spring(0.6, kyy=1e6, kzz=1e6)
    rotor.point_mass(0.4, 1.5)
    fig = _readable(figure_checks, rotor_figure(rotor), axes=[])
    ax = fig.axes[0]
    figure_checks.assert_legend_explains(ax)
    np.testing.assert_allclose(_line(ax, "spring").get_xdata(), [0.0, 0.6])
    np.testing.assert_allclose(_line(ax, "point_mass").get_xdata(), [0.4])
    assert {"10 kg", "1.5 kg"} <= {t.get_text() for t in ax.texts}
    assert not any("support" in t or "unbalance" in t for t in _legend(ax))


def test_hopf_figure_draws_the_onset_and_the_whirl_born_there(figure_checks):
    """hopf.png: the equilibrium stable then unstable, the unstable whirl orbit below
    jeffcott's subcritical onset along the normal form's amplitude, every kind explained."""
    h = rc.hopf(rc.load_problem(PROBLEMS / "jeffcott.toml").rotor,
                speeds=(600.0, 1000.0))
    fig = figure_checks.drawable(rc.plot.hopf_figure(h))
    ax = fig.axes[0]
    figure_checks.assert_inside(fig)
    figure_checks.assert_no_overlap(fig)
    figure_checks.assert_units(ax)
    figure_checks.assert_legend_explains(ax)
    whirl = next(ln for ln in ax.lines if ln.get_label().startswith("whirl orbit"))
    assert whirl.get_linestyle() == "--" and "unstable" in whirl.get_label()
    w, rho = (np.asarray(a, float) for a in whirl.get_data())
    assert w.max() <= h.speed * (1 + 1e-12)  # below the onset: subcritical
    np.testing.assert_allclose(rho, [1e6 * h.amplitude(s)[h.reference_journal] for s in w],
                               rtol=1e-12)
    stable, unstable = (next(ln for ln in ax.lines if ln.get_label() == f"equilibrium, {k}")
                        for k in ("stable", "unstable"))
    assert max(stable.get_xdata()) == min(unstable.get_xdata()) == pytest.approx(h.speed)
    assert "subcritical" in ax.get_title() and f"{h.speed:.6g}" in ax.get_title()
