"""Figures of an unbalance response: Bode, polar (Nyquist), deflected shape, API 684 table.

Every function returns a :class:`matplotlib.figure.Figure` built without pyplot.  Amplitudes
are drawn in micrometres of the result's kind (0-pk or pk-pk, stated on the axis); speeds in
``frequency_units`` ("rad/s", "rpm" or "Hz").
"""

from __future__ import annotations

from typing import Any

import numpy as np
from matplotlib.figure import Figure
from matplotlib.lines import Line2D
from matplotlib.ticker import MultipleLocator

from .. import plot_symbols as sym
from ..units import from_rad_s, unit_label

__all__ = ["api684_figure", "bode_figure", "deflected_shape_figure", "polar_figure"]


def _probes(result: Any, probes: Any) -> list[Any]:
    if probes is None:
        return list(result.probes)
    return [result.probe(p) for p in (probes if isinstance(probes, list | tuple) else [probes])]


def _peak_legend() -> Line2D:
    return Line2D([], [], ls="none", marker="v", color="k", ms=6,
                  label="response peak (critical speed, API 684)")


def bode_figure(result: Any, probes: Any = None, frequency_units: str = "rad/s",
                log: bool = True) -> Figure:
    """Amplitude (top, log scale) and phase lag (bottom) against speed, one curve per probe
    (through the speeds asked for and those refined around the peaks), with the response
    peaks (triangles) and the operating range (grey band) marked and explained in the
    legend."""
    u = unit_label(frequency_units)
    fig = Figure(figsize=(8.6, 6), layout="constrained")
    ax_a, ax_p = fig.subplots(2, 1, sharex=True)
    handles: list[Any] = []
    for i, p in enumerate(_probes(result, probes)):
        c = f"C{i % 10}"
        w, amp, lag, _ = result.curve(p)
        s = from_rad_s(w, u)
        handles += ax_a.plot(s, 1e6 * amp, "-", color=c, label=p.name, gid=f"amplitude-{p.name}")
        # unwrapped along the speed (a lag just below 0 would otherwise jump to 360 deg)
        ph = np.degrees(np.unwrap(np.radians(lag)))
        ax_p.plot(s, ph - 360.0 * np.round(ph[0] / 360.0), "-", color=c, gid=f"phase-{p.name}")
        peaks = [cs for cs in result.critical_speeds if cs.probe == p.name]
        if peaks:
            ax_a.plot(from_rad_s(np.array([cs.speed for cs in peaks]), u),
                      [1e6 * cs.amplitude for cs in peaks], "v", color=c, ms=6,
                      gid=f"peaks-{p.name}", label=_peak_legend().get_label())
    if result.critical_speeds:
        handles.append(_peak_legend())
    if result.operating_range is not None:
        lo, hi = (from_rad_s(v, u) for v in result.operating_range)
        label = f"operating range {lo:.5g}-{hi:.5g} {u}"
        for ax in (ax_a, ax_p):
            band = ax.axvspan(lo, hi, color="0.85", zorder=0, label=label, gid="operating")
        handles.append(band)
    if log:
        ax_a.set_yscale("log")
    ax_a.set_ylabel(f"amplitude {result.amplitude_kind} ($\\mu$m)")
    ax_p.set_ylabel("phase lag (deg, unwrapped)")
    ax_p.yaxis.set_major_locator(MultipleLocator(90))
    ax_p.set_xlabel(f"spin speed ({u})")
    fig.legend(handles=handles, loc="outside right upper", fontsize="small")
    for ax in (ax_a, ax_p):
        ax.grid(alpha=0.3, which="both")
    fig.suptitle(f"unbalance response ({result.nonlinearity}): Bode")
    return fig


def _grid(n: int) -> tuple[int, int]:
    cols = 2 if n == 4 else min(n, 3)
    return -(-n // cols), cols


def polar_figure(result: Any, probes: Any = None, frequency_units: str = "rad/s") -> Figure:
    """Polar (Nyquist) plot, one polar axes per probe with its own radial scale (a bearing
    probe's response is not flattened by the disk's): the 1X vector amplitude at the phase
    lag, drawn clockwise from the top so that the angle labels read the lag in degrees,
    through the speeds asked for and those refined around each peak (so a sharp resonance
    is a circle, not the grid's polygon).  The response peaks (triangles) and the first and
    last speeds (open circles) are labelled with their speeds, each label placed clear of
    the others and of the curve, or left out when it cannot be; the operating range is the
    grey stretch of the curve."""
    from .._labels import renderer

    u = unit_label(frequency_units)
    ps = _probes(result, probes)
    rows, cols = _grid(len(ps))
    fig = Figure(figsize=(4.1 * cols + 0.4, 3.9 * rows + 0.9), layout="constrained")
    marks: list[tuple[Any, list[tuple[float, str, float, float]]]] = []
    rng = result.operating_range
    for i, p in enumerate(ps):
        ax = fig.add_subplot(rows, cols, i + 1, projection="polar")
        w, amp, lag, _ = result.curve(p)
        r, th = 1e6 * amp, np.radians(lag)
        ax.plot(th, r, "-", color=f"C{i % 10}", lw=1.3, gid=f"response-{p.name}")
        if rng is not None:
            inside = (w >= rng[0]) & (w <= rng[1])
            if np.any(inside):
                ax.plot(th[inside], r[inside], "-", color="0.5", lw=5, alpha=0.45, zorder=1,
                        gid="operating", label="operating range")
        # the lag at a peak from the unwrapped curve (dense there: refined)
        unwrapped = np.unwrap(th)
        todo: list[tuple[float, str, float, float]] = []
        peaks = sorted((c for c in result.critical_speeds if c.probe == p.name),
                       key=lambda c: -c.amplitude)
        for c in peaks:
            t = float(np.interp(c.speed, w, unwrapped))
            ax.plot([t], [1e6 * c.amplitude], "v", color="k", ms=6, zorder=4, gid="peak",
                    label=_peak_legend().get_label())
            todo.append((0.0, f"{from_rad_s(c.speed, u):.5g} {u}", t, 1e6 * c.amplitude))
        for k in (0, -1):
            ax.plot([th[k]], [r[k]], "o", mfc="white", mec="k", ms=4.5, zorder=4, gid="end",
                    label="first and last speed")
            todo.append((1.0, f"{from_rad_s(w[k], u):.5g} {u}", float(th[k]), float(r[k])))
        ax.set_theta_zero_location("N")  # type: ignore[attr-defined]
        # clockwise axis, not -lag on the counter-clockwise one: there the labels read
        # 360 - lag (a 90 deg lag was labelled 270 deg)
        ax.set_theta_direction(-1)  # type: ignore[attr-defined]
        top = 1.12 * float(np.max(r)) if np.max(r) > 0 else 1.0
        ax.set_rlim(0, top)  # type: ignore[attr-defined]
        ax.tick_params(labelsize="x-small")
        ax.set_title(p.name, fontsize="medium")
        marks.append((ax, todo))
    handles = [Line2D([], [], color="0.3", lw=1.3, label=f"1X response ({u} as labelled)"),
               _peak_legend(),
               Line2D([], [], ls="none", marker="o", mfc="white", mec="k", ms=4.5,
                      label="first and last speed")]
    if rng is not None:
        handles.append(Line2D([], [], color="0.5", lw=5, alpha=0.45,
                              label=f"operating range {from_rad_s(rng[0], u):.5g}-"
                                    f"{from_rad_s(rng[1], u):.5g} {u}"))
    fig.legend(handles=handles, loc="outside lower center", ncol=min(len(handles), 2),
               fontsize="small")
    title = fig.suptitle(f"polar plot: amplitude {result.amplitude_kind} ($\\mu$m, each probe "
                         "its own scale), phase lag clockwise (deg)", fontsize="medium")
    _label_polar(fig, marks, renderer(fig), title)
    return fig


def _label_polar(fig: Figure, marks: list[tuple[Any, list[tuple[float, str, float, float]]]],
                 r: Any, title: Any) -> None:
    """The speed labels of the polar plot, peaks first (largest first), then the first and
    last speed; a label that fits nowhere is left out (its marker stays)."""
    from .._labels import place

    taken = [t.get_window_extent(r) for t in fig.texts]
    taken.append(title.get_window_extent(r))
    for ax, _ in marks:
        taken.append(ax.title.get_window_extent(r))
        taken += [t.get_window_extent(r) for t in ax.get_xticklabels() + ax.get_yticklabels()
                  if t.get_text()]
    for ax, todo in marks:
        curves = [ln for ln in ax.lines if (ln.get_gid() or "").startswith("response-")]
        for kind, text, t, rad in sorted(todo, key=lambda m: m[0]):
            # a peak's speed is always given (on the curve if it must), an end's when it fits
            place(ax, text, (t, rad), r, taken, avoid=curves, fontsize="x-small",
                  force=kind == 0.0)


def deflected_shape_figure(result: Any, speed: float, frequency_units: str = "rad/s",
                           rotor: Any = None) -> Figure:
    """The 1X deflected shape at ``speed`` (rad/s): the orbit ellipses' major semi-axis along
    the rotor (and minor, + forward, - backward), Y and Z amplitudes.

    Below the curves, the rotor's components in the package's symbols
    (:mod:`rotorcas.plot_symbols`: one marker per kind in every figure): those the model
    records (oil-film bearings, rigid supports, couplings, unbalances, misalignments), and
    with ``rotor`` its disks, point masses and springs too.  One legend, outside the axes so
    that it hides no marker, explains the curves and the components drawn (only those).
    """
    u = unit_label(frequency_units)
    shape = result.deflected_shape(speed)
    f = result._factor
    fig = Figure(figsize=(9.5, 4.2), layout="constrained")
    ax = fig.add_subplot()
    ax.plot(shape.x, 1e6 * f * shape.major, "-o", ms=3, color="C0", label="major semi-axis",
            gid="major")
    ax.plot(shape.x, 1e6 * f * shape.minor, "--", color="C1",
            label="minor semi-axis\n(+ forward, - backward)", gid="minor")
    ax.plot(shape.x, 1e6 * f * np.abs(shape.Y), ":", color="C2", label="|Y|", gid="Y")
    ax.plot(shape.x, 1e6 * f * np.abs(shape.Z), ":", color="C3", label="|Z|", gid="Z")
    ax.axhline(0.0, color="0.5", lw=0.8)
    top = 1e6 * f * max(float(np.abs(shape.major).max()), 1e-30)
    where = (sym.rotor_stations(rotor) if rotor is not None
             else sym.model_stations(result.model))
    for kind in sym.KINDS:
        if kind in where:
            # the loads on a row of their own: an unbalance sits on a disk
            row = -0.27 if kind in ("unbalance", "misalignment") else -0.13
            sym.draw(ax, kind, where[kind], row * top)
    ax.set_ylim(-0.38 * top, 1.12 * top)
    ax.set_xlabel("x (m)")
    ax.set_ylabel(f"amplitude {result.amplitude_kind} ($\\mu$m)")
    at = f"{from_rad_s(shape.speed, u):.5g} {u}"
    if u != "rad/s":
        at += f" ({shape.speed:.5g} rad/s)"
    ax.set_title(f"1X deflected shape at {at}", fontsize="medium")
    ax.legend(fontsize="small", loc="upper left", bbox_to_anchor=(1.01, 1.0), labelspacing=0.8)
    ax.grid(alpha=0.3)
    return fig


def api684_figure(result: Any, frequency_units: str = "rad/s") -> Figure:
    """An API 684-style table, one row per mode (not one per probe that shows it): the
    mode's critical speed, AF, required and actual separation margin and whether the margin
    is met, from the probe peak that governs it (the least margin to spare; see
    :class:`~rotorcas.response.api684.ResponseMode`), and how many probes show the mode."""
    u = unit_label(frequency_units)
    rows = []
    for m in result.response_modes:
        c = m.governing
        ok = c.margin_ok
        # fixed decimals: with .5g a speed of 4335.0 rpm was printed "4335" beside "4302.1"
        rows.append([str(m.number), f"{from_rad_s(c.speed, u):.1f}",
                     "n/a" if c.af is None else f"{c.af:.3g}",
                     "-" if not np.isfinite(c.required_sm) else f"{c.required_sm:.1f}",
                     "-" if not np.isfinite(c.actual_sm) else f"{c.actual_sm:.1f}",
                     "-" if ok is None else ("yes" if ok else "NO"),
                     c.probe + (f" (of {len(m.peaks)})" if len(m.peaks) > 1 else "")])
    if not rows:
        rows = [["-", "(no response peak in the speed range)", "", "", "", "", ""]]
    fig = Figure(figsize=(8.6, 1.1 + 0.32 * (len(rows) + 1)), layout="constrained")
    ax = fig.add_subplot()
    ax.axis("off")
    ax.set_xticks([])
    ax.set_yticks([])
    rng = result.operating_range
    title = "API 684 separation margins, one row per mode (critical 1, 2 ... by speed)"
    if rng is not None:
        title += f", operating range {from_rad_s(rng[0], u):.5g}-{from_rad_s(rng[1], u):.5g} {u}"
    ax.set_title(title, fontsize="medium")
    table = ax.table(cellText=rows, colLabels=["critical", f"critical speed ({u})", "AF",
                                               "required SM (%)", "actual SM (%)", "met",
                                               "governing probe (of n)"],
                     colWidths=[0.09, 0.17, 0.08, 0.15, 0.14, 0.07, 0.30],
                     loc="center", cellLoc="center")
    table.auto_set_font_size(False)
    table.set_fontsize(8)
    table.scale(1.0, 1.3)
    fig.text(0.5, 0.01, "each mode's row is its governing probe peak: the least margin to "
             "spare (else the largest AF)", ha="center", va="bottom", fontsize="x-small")
    return fig
