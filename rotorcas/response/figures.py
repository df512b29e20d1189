"""Figures of an unbalance response: Bode, polar (Nyquist), deflected shape, API 684 table.

Every function returns a :class:`matplotlib.figure.Figure` built without pyplot.  Amplitudes
are drawn in micrometres of the result's kind (0-pk or pk-pk, stated on the axis); speeds in
``frequency_units`` ("rad/s", "rpm" or "Hz").
"""

from __future__ import annotations

from typing import Any

import numpy as np
from matplotlib.figure import Figure
from matplotlib.ticker import MultipleLocator

from .. import plot_symbols as sym
from ..units import from_rad_s, unit_label

__all__ = ["api684_figure", "bode_figure", "deflected_shape_figure", "polar_figure"]


def _probes(result: Any, probes: Any) -> list[Any]:
    if probes is None:
        return list(result.probes)
    return [result.probe(p) for p in (probes if isinstance(probes, list | tuple) else [probes])]


def bode_figure(result: Any, probes: Any = None, frequency_units: str = "rad/s",
                log: bool = True) -> Figure:
    """Amplitude (top, log scale) and phase lag (bottom) against speed, one curve per probe,
    with the response peaks and the operating range marked."""
    u = unit_label(frequency_units)
    fig = Figure(figsize=(7.5, 6), layout="constrained")
    ax_a, ax_p = fig.subplots(2, 1, sharex=True)
    order = np.argsort(result.speeds, kind="stable")
    s = from_rad_s(result.speeds, u)[order]
    for i, p in enumerate(_probes(result, probes)):
        c = f"C{i % 10}"
        ax_a.plot(s, 1e6 * result.amplitude(p)[order], "-", color=c, label=p.name)
        # unwrapped along the speed (a lag just below 0 would otherwise jump to 360 deg)
        ph = np.degrees(np.unwrap(np.radians(result.phase(p)[order])))
        ax_p.plot(s, ph - 360.0 * np.round(ph[0] / 360.0), "-", color=c)
        for cs in result.critical_speeds:
            if cs.probe == p.name:
                ax_a.plot([from_rad_s(cs.speed, u)], [1e6 * cs.amplitude], "v", color=c, ms=6)
    if result.operating_range is not None:
        lo, hi = (from_rad_s(v, u) for v in result.operating_range)
        for ax in (ax_a, ax_p):
            ax.axvspan(lo, hi, color="0.85", zorder=0, label=None)
    if log:
        ax_a.set_yscale("log")
    ax_a.set_ylabel(f"amplitude {result.amplitude_kind} ($\\mu$m)")
    ax_p.set_ylabel("phase lag (deg, unwrapped)")
    ax_p.yaxis.set_major_locator(MultipleLocator(90))
    ax_p.set_xlabel(f"spin speed ({u})")
    ax_a.legend(fontsize="small")
    for ax in (ax_a, ax_p):
        ax.grid(alpha=0.3, which="both")
    fig.suptitle(f"unbalance response ({result.nonlinearity}): Bode")
    return fig


def polar_figure(result: Any, probes: Any = None, frequency_units: str = "rad/s") -> Figure:
    """Polar (Nyquist) plot per probe: the 1X vector amplitude at the phase lag, drawn
    clockwise from the top so that the angle labels read the lag in degrees; the speeds of
    the response peaks annotated."""
    u = unit_label(frequency_units)
    ps = _probes(result, probes)
    fig = Figure(figsize=(5.8, 5.6), layout="constrained")
    ax = fig.add_subplot(projection="polar")
    order = np.argsort(result.speeds, kind="stable")
    for i, p in enumerate(ps):
        amp = 1e6 * result.amplitude(p)[order]
        lag = np.radians(result.phase(p)[order])
        ax.plot(lag, amp, "-", color=f"C{i % 10}", label=p.name)
        for cs in result.critical_speeds:
            if cs.probe == p.name:
                k = int(np.argmin(np.abs(result.speeds[order] - cs.speed)))
                ax.annotate(f"{from_rad_s(cs.speed, u):.4g} {u}", (lag[k], amp[k]),
                            fontsize="x-small")
    ax.set_theta_zero_location("N")  # type: ignore[attr-defined]
    # clockwise axis, not -lag on the counter-clockwise one: there the labels read 360 - lag
    # (a 90 deg lag was labelled 270 deg)
    ax.set_theta_direction(-1)  # type: ignore[attr-defined]
    ax.set_title(f"polar plot, amplitude {result.amplitude_kind} ($\\mu$m), phase lag "
                 "clockwise", fontsize="medium")
    ax.legend(fontsize="x-small", loc="lower left", bbox_to_anchor=(-0.15, -0.12))
    return fig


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
    """An API 684-style table: probe, critical speed, AF, required and actual separation
    margin, and whether the margin is met."""
    u = unit_label(frequency_units)
    rows = []
    for c in result.critical_speeds:
        ok = c.margin_ok
        # fixed decimals: with .5g a speed of 4335.0 rpm was printed "4335" beside "4302.1"
        rows.append([c.probe, f"{from_rad_s(c.speed, u):.1f}",
                     "n/a" if c.af is None else f"{c.af:.3g}",
                     "-" if not np.isfinite(c.required_sm) else f"{c.required_sm:.1f}",
                     "-" if not np.isfinite(c.actual_sm) else f"{c.actual_sm:.1f}",
                     "-" if ok is None else ("yes" if ok else "NO")])
    if not rows:
        rows = [["(no response peak in the speed range)", "", "", "", "", ""]]
    fig = Figure(figsize=(8, 0.6 + 0.32 * (len(rows) + 1)), layout="constrained")
    ax = fig.add_subplot()
    ax.axis("off")
    rng = result.operating_range
    title = "API 684 separation margins"
    if rng is not None:
        title += f", operating range {from_rad_s(rng[0], u):.5g}-{from_rad_s(rng[1], u):.5g} {u}"
    ax.set_title(title, fontsize="medium")
    table = ax.table(cellText=rows, colLabels=["probe", f"critical speed ({u})", "AF",
                                               "required SM (%)", "actual SM (%)", "met"],
                     loc="center", cellLoc="center")
    table.auto_set_font_size(False)
    table.set_fontsize(8)
    table.scale(1.0, 1.3)
    return fig
