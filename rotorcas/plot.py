"""Matplotlib figures.  Every function returns a :class:`matplotlib.figure.Figure` built
without pyplot (so no GUI backend is ever touched); save it with ``fig.savefig(path)``."""

from __future__ import annotations

from typing import Any

import numpy as np
from matplotlib.colors import TwoSlopeNorm
from matplotlib.figure import Figure

from .errors import ModelError
from .units import from_rad_s, unit_label

__all__ = [
    "campbell_figure",
    "critical_speed_map_figure",
    "evolution_figure",
    "journal_locus_figure",
    "mode_orbits",
    "mode_shape_figure",
    "orbit_figure",
    "response_curve_figure",
    "rotor_figure",
    "spectrum_figure",
]


def _mode_title(modes: Any, i: int, u: str) -> str:
    return (f"mode {i + 1}: {from_rad_s(modes.frequencies[i], u):.5g} {u}, "
            f"{modes.whirl[i]} (whirl ratio {modes.whirl_ratio[i]:+.2f}), "
            f"zeta = {modes.damping_ratios[i]:.3g}")


def mode_orbits(modes: Any, mode: int, points: int = 73) -> tuple[np.ndarray, np.ndarray,
                                                                    np.ndarray]:
    """The orbit of every node in ``mode`` over one period: (x (n_nodes,), y, z (n_nodes,
    points)), y + i z = Re(Y e^{i t}) + i Re(Z e^{i t}) for t in [0, 2 pi]."""
    t = np.linspace(0.0, 2 * np.pi, points)
    Y, Z = modes.shape(mode, "y"), modes.shape(mode, "z")
    e = np.exp(1j * t)
    order = np.argsort(modes.x, kind="stable")
    return (modes.x[order], np.real(np.outer(Y, e))[order], np.real(np.outer(Z, e))[order])


def mode_shape_figure(modes: Any, which: int | list[int] = 0, dof: str = "y",
                      kind: str = "orbits", rotor: Any = None,
                      frequency_units: str = "rad/s") -> Figure:
    """Mode shapes drawn as what they are.

    ``kind="orbits"`` (default): a 3-D view along the rotor of each node's orbit ellipse over
    one period of the complex shape (Y, Z), the shape at t = 0 as a line through the nodes,
    a dot where each orbit starts and the whirl sense in the title (forward: blue, backward:
    red).  With ``rotor`` the bearings (red bars), disks (blue discs) and supports (black
    triangles) are drawn on the axis.  A circular forward mode gives circles, a planar mode
    straight segments.  ``kind="planar"``: the real parts of Y and Z along x (``dof`` solid,
    the other dashed), the old 2-D view.
    """
    if kind not in ("orbits", "planar"):
        raise ModelError(f"mode_shape_figure kind={kind!r} is not one of 'orbits', 'planar'")
    u = unit_label(frequency_units)
    idx = [which] if isinstance(which, int) else list(which)
    if kind == "planar":
        fig = Figure(figsize=(7, 3.2 * len(idx)), layout="constrained")
        other = "z" if dof == "y" else "y"
        order = np.argsort(modes.x, kind="stable")
        for k, i in enumerate(idx):
            ax = fig.add_subplot(len(idx), 1, k + 1)
            ax.plot(modes.x[order], modes.shape(i, dof).real[order], "-o", ms=3, label=dof)
            ax.plot(modes.x[order], modes.shape(i, other).real[order], "--", label=other)
            ax.axhline(0.0, color="0.6", lw=0.8)
            ax.set_title(_mode_title(modes, i, u), fontsize="medium")
            ax.set_xlabel("x (m)")
            ax.set_ylabel("shape")
            ax.legend(loc="best", fontsize="small")
        return fig
    fig = Figure(figsize=(8, 4.2 * len(idx)), layout="constrained")
    for k, i in enumerate(idx):
        ax = fig.add_subplot(len(idx), 1, k + 1, projection="3d")
        x, y, z = mode_orbits(modes, i)
        color = "C0" if modes.whirl[i] == "forward" else "C3"
        for n in range(x.size):
            ax.plot(np.full(y.shape[1], x[n]), y[n], z[n], "-", color=color, lw=0.9,
                    gid=f"orbit-{n}")
            ax.plot([x[n]], [y[n, 0]], [z[n, 0]], "o", color=color, ms=2.5)
        ax.plot(x, y[:, 0], z[:, 0], "-", color="k", lw=1.2, gid="shape-t0")
        ax.plot([x.min(), x.max()], [0, 0], [0, 0], "-", color="0.6", lw=0.8)
        if rotor is not None:
            _draw_components(ax, rotor)
        ax.set_xlabel("x (m)")
        ax.set_ylabel("Y")
        ax.set_zlabel("Z")
        ax.set_title(_mode_title(modes, i, u) + ("  [forward: +Y towards +Z]" if k == 0
                                                 else ""), fontsize="medium")
    return fig


def _draw_components(ax: Any, rotor: Any) -> None:
    for b in rotor.bearings:
        ax.plot([b.x, b.x], [0, 0], [-0.25, 0.25], "-", color="C3", lw=4, alpha=0.6,
                gid="bearing")
    for sp in getattr(rotor, "springs", ()):
        ax.plot([sp.x, sp.x], [0, 0], [-0.25, 0.25], "-", color="C1", lw=3, alpha=0.6,
                gid="spring")
    for dk in rotor.disks:
        t = np.linspace(0, 2 * np.pi, 40)
        ax.plot(np.full(t.size, dk.x), 0.15 * np.cos(t), 0.15 * np.sin(t), "-", color="C0",
                lw=2, gid="disk")
    for sup in rotor.supports:
        ax.plot([sup.x], [0], [-0.3], "k^", ms=8, gid="support")


#: branch colours of the Campbell diagram: distinct, and none red or green (the damping
#: colour scale's ends)
BRANCH_COLORS = ("C0", "C1", "C4", "C5", "C9", "C6", "C8", "navy", "goldenrod", "teal",
                 "C7", "k")


def campbell_figure(camp: Any, orders: tuple[float, ...] = (1.0,),
                    frequency_units: str = "rad/s") -> Figure:
    """Campbell diagram with its stability.

    Each tracked branch is a line of its own colour, forward whirl solid and backward
    dashed, named "mode <number> F|B" in the legend (the numbering of the printed output
    and summary.json: branch j is mode j + 1), with markers coloured by the log decrement
    (red: little or negative damping); unstable points (damping ratio below -1e-9) get a
    red cross, every instability onset a vertical line labelled with its speed and mode
    where the label crosses no branch.  The lines frequency = order x speed are drawn for
    ``orders`` (labelled inside the axes) and their crossings with the branches are
    labelled, each label placed clear of the others and of the lines: the critical speeds
    the Campbell computed (circles, exact) and, for the other orders, the grid's linear
    interpolation (squares, "~").
    """
    from ._labels import place, renderer

    u = unit_label(frequency_units)
    fig = Figure(figsize=(9, 6.4), layout="constrained")
    ax = fig.add_subplot()
    s = from_rad_s(camp.speeds, u)
    F = from_rad_s(camp.frequencies, u)
    logdec = (camp.log_decrements if getattr(camp, "log_decrements", None) is not None
              else 2 * np.pi * camp.damping_ratios)
    finite = logdec[np.isfinite(logdec)]
    vmax = float(np.percentile(np.abs(finite), 95)) if finite.size else 1.0
    norm = TwoSlopeNorm(vcenter=0.0, vmin=-max(vmax, 1e-6), vmax=max(vmax, 1e-6))
    sc = None
    branches = []
    handles: list[Any] = []
    for j in range(F.shape[1]):
        fw = camp.whirl_ratio[:, j].mean() >= 0
        label = f"mode {j + 1} {'F' if fw else 'B'}"
        color = BRANCH_COLORS[j % len(BRANCH_COLORS)]
        (line,) = ax.plot(s, F[:, j], "-" if fw else "--", color=color, lw=1.6, label=label,
                          gid=f"line-{j}")
        branches.append(line)
        handles.append(line)
        sc = ax.scatter(s, F[:, j], c=logdec[:, j], cmap="RdYlGn", norm=norm, s=16,
                        zorder=3, edgecolors="none", gid=f"branch-{j}", label=label)
    marks: dict[str, Any] = {}
    for j in range(F.shape[1]):
        bad = camp.damping_ratios[:, j] < -1e-9
        if np.any(bad):
            marks["unstable"] = ax.plot(s[bad], F[bad, j], "x", color="C3", ms=8, mew=1.5,
                                        zorder=4, gid=f"unstable-{j}",
                                        label="unstable (damping ratio < 0)")[0]
    fmax = float(np.nanmax(F))
    ymax = 1.05 * fmax
    ax.set_xlim(s[0], s[-1])
    ax.set_ylim(0, ymax)
    order_lines = []
    for o in orders:
        order_lines.append(ax.plot(s, o * s, ":", color="k", lw=1, gid=f"order-{o:g}X")[0])
    labels: list[tuple[str, tuple[float, float], Any]] = []
    for c in camp.critical_speeds:
        cs = from_rad_s(c.speed, u)
        marks["critical"] = ax.plot([cs], [c.order * cs], "ko", mfc="none", ms=7, zorder=5,
                                    gid="critical",
                                    label=f"{c.order:g}X critical speed (exact)")[0]
        labels.append((f"{_speed_text(cs)} (mode {c.number})", (cs, c.order * cs),
                       "critical"))
    computed = {c.order for c in camp.critical_speeds}
    for o in orders:
        if o in computed:
            continue
        # crossings with the other order lines: interpolated on the grid (marked ~)
        g = F - o * s[:, None]
        for j in range(F.shape[1]):
            for i in np.flatnonzero(np.sign(g[:-1, j]) * np.sign(g[1:, j]) < 0):
                t = g[i, j] / (g[i, j] - g[i + 1, j])
                cs = s[i] + t * (s[i + 1] - s[i])
                marks[f"crossing-{o:g}"] = ax.plot(
                    [cs], [o * cs], "ks", mfc="none", ms=5, zorder=5, gid=f"crossing-{o:g}X",
                    label=f"{o:g}X crossing (~: between grid speeds)")[0]
                labels.append((f"~{_speed_text(cs)}", (cs, o * cs), "crossing"))
    onsets = list(getattr(camp, "instability_onset", ()))
    for on in onsets:
        v = from_rad_s(on.speed, u)
        marks[f"onset-{on.gains}"] = ax.axvline(
            v, color="C3", lw=1.2, ls="-.", gid="onset",
            label="stable again" if on.gains else "instability onset")
    if sc is not None:
        fig.colorbar(sc, ax=ax, label="log decrement (red: unstable)")
    ax.set_xlabel(f"spin speed ({u})")
    ax.set_ylabel(f"damped natural frequency ({u})")
    ax.grid(alpha=0.3)
    handles += [marks[k] for k in sorted(marks)]
    fig.legend(handles=handles, loc="outside lower center", ncol=min(len(handles), 5),
               fontsize="small", title="mode, whirl (F forward: solid, B backward: dashed); "
               "markers", title_fontsize="small")
    r = renderer(fig)
    taken = [t.get_window_extent(r) for t in (ax.xaxis.label, ax.yaxis.label)]
    avoid = branches + order_lines + [ln for ln in ax.lines if ln.get_gid() == "onset"]
    # the order lines' labels, inside the axes where each line leaves them
    for o, ln in zip(orders, order_lines, strict=True):
        x_end = min(float(s[-1]), ymax / o)
        place(ax, f"{o:g}X", (x_end, o * x_end), r, taken, avoid=branches, force=True,
              candidates=((-4, -6, "right", "top"), (-8, 4, "right", "bottom"),
                          (-14, -14, "right", "top"), (-20, 8, "right", "bottom")),
              fontsize="small")
    for text, xy, _ in labels:
        # a thin leader to the marker: a label pushed away from the lines still points at it
        place(ax, text, xy, r, taken, avoid=avoid, force=True, fontsize="x-small",
              candidates=_ABOVE_LEFT_FIRST,
              arrowprops={"arrowstyle": "-", "lw": 0.6, "color": "0.35", "shrinkA": 0,
                          "shrinkB": 4})
    # each onset's label beside its line, at the first height where it crosses no branch
    for on in onsets:
        v = from_rad_s(on.speed, u)
        text = (f"{'stable again' if on.gains else 'instability onset'} {v:.5g} {u} "
                f"(mode {on.number} {on.whirl})")
        for frac in np.linspace(0.95, 0.05, 19):
            if place(ax, text, (v, frac * ymax), r, taken, avoid=avoid, fontsize="small",
                     color="C3", candidates=((-4, 0, "right", "center"),
                                             (4, 0, "left", "center"))) is not None:
                break
        else:
            place(ax, text, (v, 0.95 * ymax), r, taken, avoid=avoid, force=True,
                  fontsize="small", color="C3",
                  candidates=((-4, 0, "right", "center"), (4, 0, "left", "center")))
    return fig


def _speed_text(v: float) -> str:
    """4 significant digits, whole numbers from 10000 on ("10816", not "1.082e+04")."""
    return f"{v:.4g}" if abs(v) < 1e4 else f"{v:.0f}"


#: label offsets of a crossing: above-left first (the order line rises to the right, so
#: that side keeps the label off it), then around
_ABOVE_LEFT_FIRST = ((-5, 5, "right", "bottom"), (5, -5, "left", "top"),
                     (-8, 10, "right", "bottom"), (8, -10, "left", "top"),
                     (6, 0, "left", "center"), (-6, 0, "right", "center"),
                     (0, 8, "center", "bottom"), (0, -8, "center", "top"),
                     (-14, 18, "right", "bottom"), (14, -18, "left", "top"),
                     (-24, 28, "right", "bottom"), (24, -28, "left", "top"))


def critical_speed_map_figure(ucs: Any, frequency_units: str = "rad/s") -> Figure:
    """Undamped critical speeds against bearing stiffness (log-log), with each oil film's
    K_yy and K_zz at its equilibrium drawn at frequency = speed: where they meet a mode's
    curve, that mode is a 1X critical speed."""
    u = unit_label(frequency_units)
    fig = Figure(figsize=(7, 5), layout="constrained")
    ax = fig.add_subplot()
    for j in range(ucs.frequencies.shape[1]):
        ax.loglog(ucs.stiffness, from_rad_s(ucs.frequencies[:, j], u), "-", color=f"C{j}",
                  label=f"mode {j + 1}")
    for i, (name, film) in enumerate(ucs.films.items()):
        w = from_rad_s(film["speeds"], u)
        ax.loglog(np.abs(film["kyy"]), w, "--", color="k", lw=1.2 - 0.3 * i,
                  label=f"film {name} |K_yy|")
        ax.loglog(np.abs(film["kzz"]), w, ":", color="k", lw=1.2 - 0.3 * i,
                  label=f"film {name} |K_zz|")
    ax.set_xlabel("bearing stiffness (N/m)")
    ax.set_ylabel(f"undamped critical speed ({u})")
    ax.set_title("undamped critical-speed map")
    ax.legend(fontsize="small")
    ax.grid(alpha=0.3, which="both")
    return fig


def orbit_figure(orbits: dict[str, np.ndarray], title: str = "", clearance: float | None = None,
                 center: np.ndarray | None = None) -> Figure:
    """Orbits (Y, Z) of a station, one curve per label (fig. 8a), in micrometres.

    ``orbits`` maps a label to an (n, 2) array in m; with ``clearance`` and ``center`` (the
    static journal position relative to the bearing centre) the orbit is drawn around the
    static position with an arrow towards the bearing centre.
    """
    fig = Figure(figsize=(5.4, 5), layout="constrained")
    ax = fig.add_subplot()
    styles = ["-", "--", ":", "-."]
    for i, (label, xy) in enumerate(orbits.items()):
        closed = np.vstack([xy, xy[:1]])
        ax.plot(1e6 * closed[:, 0], 1e6 * closed[:, 1], styles[i % 4], lw=1.4, label=label)
    ax.plot([0], [0], "k+", ms=10)
    ax.set_xlabel(r"$\Delta y$ ($\mu$m)")
    ax.set_ylabel(r"$\Delta z$ ($\mu$m)")
    ax.set_aspect("equal", adjustable="datalim")
    ax.grid(alpha=0.3)
    ax.legend(fontsize="small")
    ax.set_title(title or "orbit around the static equilibrium")
    return fig


def spectrum_figure(t: np.ndarray, signal: np.ndarray, speed: float, title: str = "",
                    max_order: float = 5.5, marks: tuple[int, ...] = (1, 2, 3)) -> Figure:
    """Amplitude spectrum of a settled signal (fig. 8b), frequency in multiples of the speed,
    with the 1X, 2X and 3X lines marked.  ``signal`` is sampled uniformly at ``t`` over whole
    revolutions (use the last revolutions of a transient, or one period of an orbit)."""
    fig = Figure(figsize=(6.4, 3.6), layout="constrained")
    ax = fig.add_subplot()
    n = signal.size
    dt = t[1] - t[0]
    amp = 2 * np.abs(np.fft.rfft(signal)) / n
    order = np.fft.rfftfreq(n, dt) * 2 * np.pi / speed
    keep = (order > 0) & (order <= max_order)
    ax.semilogy(order[keep], 1e6 * np.maximum(amp[keep], 1e-30), "o-", ms=3, lw=0.8)
    for m in marks:
        ax.axvline(m, color="C3", lw=0.8, ls="--")
        ax.annotate(f"{m}X", (m, ax.get_ylim()[1]), ha="center", va="bottom", fontsize="small",
                    color="C3", annotation_clip=False)
    ax.set_xlabel("frequency / spin speed")
    ax.set_ylabel(r"amplitude ($\mu$m)")
    ax.set_title(title or "spectrum", pad=14)
    ax.grid(alpha=0.3, which="both")
    return fig


def evolution_figure(t: np.ndarray, y: np.ndarray, title: str = "") -> Figure:
    """The evolution of a response from its initial condition (fig. 9): displacement
    history, in micrometres, with its running envelope per revolution."""
    fig = Figure(figsize=(7.5, 3.4), layout="constrained")
    ax = fig.add_subplot()
    ax.plot(t, 1e6 * y, lw=0.6)
    ax.set_xlabel("t (s)")
    ax.set_ylabel(r"$\Delta y$ ($\mu$m)")
    ax.set_title(title or "evolution from the initial condition")
    ax.grid(alpha=0.3)
    return fig


def response_curve_figure(branch: object, x: float, harmonics: tuple[int, ...] = (1, 2, 3),
                          direction: int = 0, frequency_units: str = "rad/s") -> Figure:
    """Response curves of a continuation branch: amplitude of each harmonic at station ``x``
    against speed (in ``frequency_units``), stable solid, unstable dashed, unknown stability
    (no Floquet multipliers, ``stable`` None) dotted grey; each bifurcation a black square
    with its kind and speed, the label kept inside its axes (left of the point near the
    right edge), and the marker kinds in a legend."""
    u = unit_label(frequency_units)
    fig = Figure(figsize=(7, 2.6 * len(harmonics)), layout="constrained")
    speeds = from_rad_s(branch.speeds, u)  # type: ignore[attr-defined]
    stable = branch.stable  # type: ignore[attr-defined]
    unknown = np.array([v is None for v in stable], dtype=bool)
    styles = {"stable": ("-", "C0", "stable"), "unstable": ("--", "C3", "unstable"),
              "unknown": (":", "0.5", "stability unknown (no Floquet multipliers)")}
    lo, hi = float(np.min(speeds)), float(np.max(speeds))
    for i, h in enumerate(harmonics):
        ax = fig.add_subplot(len(harmonics), 1, i + 1)
        amp = 1e6 * branch.amplitude(x, harmonic=h)[:, direction]  # type: ignore[attr-defined]
        for j in range(speeds.size - 1):
            if unknown[j] or unknown[j + 1]:
                gid = "unknown"
            elif stable[j] and stable[j + 1]:
                gid = "stable"
            else:
                gid = "unstable"
            style, color, label = styles[gid]
            ax.plot(speeds[j : j + 2], amp[j : j + 2], style, color=color, lw=1.3, gid=gid,
                    label=label)
        for b in branch.bifurcations:  # type: ignore[attr-defined]
            k = min(b.after_point, speeds.size - 2)
            bs = from_rad_s(b.speed, u)
            a = np.interp(bs, sorted(speeds[k : k + 2]), amp[k : k + 2]
                          if speeds[k] <= speeds[k + 1] else amp[k : k + 2][::-1])
            name = b.kind.replace("neimark-sacker", "Neimark-Sacker")
            ax.plot([bs], [a], "ks", ms=5, gid="bifurcation", label=f"bifurcation ({name})")
            # inside the axes: to the left of the point in the right third of the range
            right = hi > lo and (bs - lo) / (hi - lo) > 0.66
            ax.annotate(f"{name} {bs:.5g} {u}", (bs, a), textcoords="offset points",
                        xytext=(-6 if right else 6, 6), ha="right" if right else "left",
                        va="bottom", fontsize="x-small", annotation_clip=True)
        ax.set_ylabel(f"{h}X {'YZ'[direction]} 0-pk ($\\mu$m)")
        ax.grid(alpha=0.3)
        if h > 1:
            ax.set_yscale("log")
        ax.margins(y=0.18)
    # one legend for the figure: every line style and marker kind once
    handles: dict[str, Any] = {}
    for ax in fig.axes:
        for ln in ax.lines:
            handles.setdefault(str(ln.get_label()), ln)
    fig.legend(list(handles.values()), list(handles), loc="outside lower center",
               ncol=min(len(handles), 3), fontsize="small")
    fig.axes[-1].set_xlabel(f"spin speed ({u})")
    note = ("; stability unknown (no Floquet multipliers)" if unknown.all()
            else "; stability partly unknown" if unknown.any() else "")
    fig.suptitle(f"continuation: periodic-orbit harmonics at x = {x:g} m, "
                 f"{'YZ'[direction]} direction{note}", fontsize="medium")
    return fig


def journal_locus_figure(table: object, clearance: float) -> Figure:
    """Static journal position for each speed as the misalignment varies (fig. 7), in
    micrometres inside the clearance circle.  ``table`` has columns speed, misalignment,
    y, z (one bearing)."""
    fig = Figure(figsize=(5.6, 5.2), layout="constrained")
    ax = fig.add_subplot()
    cols = table.columns  # type: ignore[attr-defined]
    phi = np.linspace(0, 2 * np.pi, 200)
    ax.plot(1e6 * clearance * np.cos(phi), 1e6 * clearance * np.sin(phi), "k-", lw=0.8)
    for i, w in enumerate(np.unique(cols["speed_rad_s"])):
        sel = cols["speed_rad_s"] == w
        order = np.argsort(cols["misalignment_m"][sel])
        ax.plot(1e6 * cols["y_m"][sel][order], 1e6 * cols["z_m"][sel][order], "o-", ms=3,
                color=f"C{i % 10}", label=f"{w:g} rad/s")
    ax.plot([0], [0], "k+")
    ax.set_aspect("equal")
    ax.set_xlabel(r"journal y ($\mu$m)")
    ax.set_ylabel(r"journal z ($\mu$m)")
    ax.set_title("journal centre vs misalignment (markers: increasing offset)")
    ax.legend(fontsize="small")
    ax.grid(alpha=0.3)
    return fig


def rotor_figure(rotor: object) -> Figure:
    """A drawing of the finite element model (the paper's fig. 6): shaft elements by
    diameter, coupling halves and springs, disks, supports and oil-film bearings, nodes."""
    model = rotor.model  # type: ignore[attr-defined]
    fig = Figure(figsize=(9, 3.2), layout="constrained")
    ax = fig.add_subplot()
    for s in rotor.shafts:  # type: ignore[attr-defined]
        st = np.asarray(s.stations)
        ax.fill_between(st, -s.diameter / 2, s.diameter / 2, color="0.75", lw=0)
    for c in rotor.couplings:  # type: ignore[attr-defined]
        xm = c.x + c.length / 2
        for a, b in ((c.x, xm), (xm, c.x_end)):
            ax.fill_between([a, b], -c.diameter / 2, c.diameter / 2, color="0.45", lw=0)
        ax.plot([xm, xm], [-c.diameter / 2, c.diameter / 2], "w-", lw=2)
        ax.annotate("coupling", (xm, c.diameter / 2), ha="center", va="bottom", fontsize="small")
    dmax = max([s.diameter for s in rotor.shafts] + [0.02])  # type: ignore[attr-defined]
    for dk in rotor.disks:  # type: ignore[attr-defined]
        h = max(2.5 * dmax, 0.04)
        ax.fill_between([dk.x - 0.004, dk.x + 0.004], -h, h, color="C0")
        ax.annotate(f"{dk.mass:g} kg", (dk.x, h), ha="center", va="bottom", fontsize="small")
    for sp in rotor.supports:  # type: ignore[attr-defined]
        ax.plot([sp.x], [-1.6 * dmax], "k^" if sp.kind == "pinned" else "ks", ms=9)
        ax.annotate(sp.kind, (sp.x, -2.4 * dmax), ha="center", va="top", fontsize="small")
    for b in rotor.bearings:  # type: ignore[attr-defined]
        ax.plot([b.x, b.x], [-1.3 * dmax, 1.3 * dmax], "C3-", lw=5, alpha=0.6)
        ax.annotate("oil film", (b.x, 1.4 * dmax), ha="center", va="bottom", fontsize="small",
                    color="C3")
    ax.plot(model.x, np.zeros_like(model.x), "k.", ms=4)
    ax.set_xlabel("x (m)")
    ax.set_yticks([])
    ax.set_title(f"finite element model: {model.n_nodes} nodes, {model.n_dofs} DOFs, "
                 f"{model.T.shape[1]} after the constraints")
    ax.set_ylim(-4 * dmax, 4 * dmax)
    return fig


def static_figure(eq: Any) -> Figure:
    """The static equilibrium (:class:`~rotorcas.equilibrium.StaticSolution`): the shaft
    line's deflection in y and z along x, with the rigid supports and the oil-film bearings
    marked, and every journal's centre inside its clearance circle (in clearances, so that
    bearings of different clearance share one circle)."""
    model = eq.model
    D = eq.displacements.reshape(-1, 4)
    fig = Figure(figsize=(10, 3.8), layout="constrained")
    grid = fig.add_gridspec(1, 3)
    ax = fig.add_subplot(grid[0, : 2 if eq.bearings else 3])
    ax.plot(model.x, 1e6 * D[:, 0], "C0.-", ms=3, label="y")
    ax.plot(model.x, 1e6 * D[:, 1], "C1.-", ms=3, label="z")
    for r in eq.reactions:
        ax.plot([r.x], [0.0], "k^" if r.kind == "pinned" else "ks", ms=7)
    for b in eq.bearings:
        ax.axvline(b.x, color="C3", lw=4, alpha=0.3)
    ax.axhline(0.0, color="k", lw=0.6)
    ax.set_xlabel("x (m)")
    ax.set_ylabel(r"static displacement ($\mu$m)")
    ax.set_title(f"static equilibrium at {eq.speed:g} rad/s (red: oil films, black: supports)")
    ax.legend(fontsize="small")
    ax.grid(alpha=0.3)
    if eq.bearings:
        jx = fig.add_subplot(grid[0, 2])
        phi = np.linspace(0, 2 * np.pi, 200)
        jx.plot(np.cos(phi), np.sin(phi), "k-", lw=0.8)
        clearances = {x: brg.clearance for _, x, brg in model.bearings}
        for i, b in enumerate(eq.bearings):
            c = clearances[b.x]
            jx.plot([b.y / c], [b.z / c], "o", color=f"C{(i + 3) % 10}",
                    label=f"x = {b.x:g} m, eps = {b.eccentricity:.3f}")
        jx.plot([0], [0], "k+")
        jx.set_aspect("equal")
        jx.set_xlim(-1.1, 1.1)
        jx.set_ylim(-1.1, 1.1)
        jx.set_xlabel("journal y / clearance")
        jx.set_ylabel("journal z / clearance")
        jx.set_title("journal centres")
        jx.legend(fontsize="x-small", loc="upper left", bbox_to_anchor=(1.0, 1.0))
    return fig
