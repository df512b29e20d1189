"""The one symbol convention for rotor components, used by every figure that draws a rotor.

A component kind is always the same marker in the same colour, whatever the figure: the
drawing of the model (:func:`rotorcas.plot.rotor_figure`), the static line
(:func:`rotorcas.plot.static_figure`), the 1X deflected shape
(:func:`rotorcas.response.figures.deflected_shape_figure`) and the 3-D mode shapes
(:func:`rotorcas.plot.mode_shape_figure`).

=============  ===============================  ==========================================
kind           marker                           meaning
=============  ===============================  ==========================================
disk           thick vertical bar, blue         rigid disk (mass, Ip, Id)
point_mass     pentagon, grey                   translational mass
bearing        open ring, red                   oil-film bearing (journal in its film)
clamped        filled square, black             rigid support, translations and rotations
pinned         filled triangle, black           rigid support, translations only
spring         zigzag, orange                   linear spring-damper to ground
coupling       double bar, dark grey            flexible coupling (the paper's CF)
unbalance      star, purple                     unbalance me (kg m)
misalignment   step, teal                       coupling offsets (parallel, angular)
=============  ===============================  ==========================================

Each figure draws every station of one kind as ONE line artist (no connecting line), with
``gid`` the kind and the symbol's label, so that one legend entry explains all of them;
:func:`handles` gives the legend entries of kinds drawn otherwise.
"""

from __future__ import annotations

from collections.abc import Iterable, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np
from matplotlib.lines import Line2D
from matplotlib.path import Path

__all__ = ["KINDS", "SYMBOLS", "Symbol", "draw", "handles", "model_stations",
           "rotor_stations", "style"]

_M, _L = Path.MOVETO, Path.LINETO

#: a vertical zigzag: a spring seen from the side
_SPRING = Path([(0.0, -1.0), (0.0, -0.7), (-0.45, -0.5), (0.45, -0.2), (-0.45, 0.1),
                (0.45, 0.4), (0.0, 0.6), (0.0, 1.0)], [_M] + [_L] * 7)
#: two parallel bars: the two coupling hubs
_COUPLING = Path([(-0.35, -1.0), (-0.35, 1.0), (0.35, -1.0), (0.35, 1.0)], [_M, _L, _M, _L])
#: a step: one shaft end offset from the other
_STEP = Path([(-1.0, -0.5), (0.0, -0.5), (0.0, 0.5), (1.0, 0.5)], [_M, _L, _L, _L])


@dataclass(frozen=True)
class Symbol:
    """How one component kind is drawn.

    Attributes
    ----------
    label : str
        The legend entry.
    marker : str or matplotlib.path.Path
        The marker.
    color : str
        Edge (and, if ``filled``, face) colour.
    size : float
        Marker size, points.
    filled : bool
        Filled face (False: open marker, or a line marker such as a zigzag).
    edge_width : float
        Marker edge width, points.
    """

    label: str
    marker: Any
    color: str
    size: float
    filled: bool = True
    edge_width: float = 1.0

    def style(self, scale: float = 1.0) -> dict[str, Any]:
        """Keyword arguments of ``ax.plot`` drawing this symbol at points (no line)."""
        return {"linestyle": "none", "marker": self.marker, "markersize": self.size * scale,
                "markeredgecolor": self.color,
                "markerfacecolor": self.color if self.filled else "none",
                "markeredgewidth": self.edge_width * (scale if scale > 1 else 1.0),
                "color": self.color}


#: the convention: component kind -> symbol
SYMBOLS: dict[str, Symbol] = {
    "disk": Symbol("disk", "|", "#1f5fbf", 16.0, False, 4.0),
    "point_mass": Symbol("point mass", "p", "0.45", 9.0),
    "bearing": Symbol("oil-film bearing", "o", "#c62828", 11.0, False, 2.2),
    "clamped": Symbol("clamped support", "s", "k", 8.0),
    "pinned": Symbol("pinned support", "^", "k", 9.0),
    "spring": Symbol("spring to ground", _SPRING, "#e67e22", 15.0, False, 1.6),
    "coupling": Symbol("coupling", _COUPLING, "0.3", 13.0, False, 2.5),
    "unbalance": Symbol("unbalance", "*", "#8e24aa", 13.0),
    "misalignment": Symbol("misalignment", _STEP, "#00897b", 13.0, False, 2.2),
}

#: the kinds in legend order
KINDS: tuple[str, ...] = tuple(SYMBOLS)


def style(kind: str, scale: float = 1.0) -> dict[str, Any]:
    """The ``ax.plot`` keywords of component ``kind`` (a key of :data:`SYMBOLS`)."""
    return SYMBOLS[kind].style(scale)


def draw(ax: Any, kind: str, x: Sequence[float], y: Sequence[float] | float = 0.0,
         z: Sequence[float] | float | None = None, scale: float = 1.0,
         label: str | None = None, **kw: Any) -> Line2D | None:
    """Draw every station ``x`` of ``kind`` as one artist at height ``y`` (and ``z`` on a
    3-D axes); None when ``x`` is empty.  The artist's gid is ``kind`` and its label the
    symbol's (or ``label``), so one legend entry explains all the stations."""
    xs = np.atleast_1d(np.asarray(x, dtype=float))
    if xs.size == 0:
        return None
    ys = np.broadcast_to(np.asarray(y, dtype=float), xs.shape)
    opts = {**style(kind, scale), "label": label or SYMBOLS[kind].label, "gid": kind,
            "zorder": 4, **kw}
    if z is None:
        (line,) = ax.plot(xs, ys, **opts)
    else:
        opts.pop("zorder")
        zs = np.broadcast_to(np.asarray(z, dtype=float), xs.shape)
        (line,) = ax.plot(xs, ys, zs, **opts)
    return line


def handles(kinds: Iterable[str], scale: float = 1.0) -> list[Line2D]:
    """Legend entries of ``kinds`` (in :data:`KINDS` order, each once)."""
    want = set(kinds)
    return [Line2D([], [], label=SYMBOLS[k].label, **style(k, scale)) for k in KINDS
            if k in want]


def rotor_stations(rotor: Any) -> dict[str, list[float]]:
    """The stations (m) of every component kind of a :class:`~rotorcas.Rotor` (kinds with
    none are left out); a coupling at its flexible middle, a misalignment where the driven
    shaft starts (the offset is applied there)."""
    out: dict[str, list[float]] = {
        "disk": [d.x for d in rotor.disks],
        "point_mass": [p.x for p in getattr(rotor, "point_masses", ())],
        "bearing": [b.x for b in rotor.bearings],
        "clamped": [s.x for s in rotor.supports if s.kind == "clamped"],
        "pinned": [s.x for s in rotor.supports if s.kind == "pinned"],
        "spring": [s.x for s in getattr(rotor, "springs", ())],
        "coupling": [c.x + c.length / 2 for c in rotor.couplings],
        "unbalance": [u.x for u in rotor.unbalances],
    }
    ends = {round(c.x, 9): c.x_end for c in rotor.couplings}
    out["misalignment"] = [ends.get(round(m.x, 9), m.x) for m in rotor.misalignments
                           if np.any(m.offsets != 0.0)]
    return {k: v for k, v in out.items() if v}


def model_stations(model: Any) -> dict[str, list[float]]:
    """The stations (m) of the component kinds an assembled :class:`~rotorcas.model.Model`
    records: oil-film bearings, rigid supports, couplings (at their middle), unbalances and
    misaligned couplings (where the driven shaft starts).  Disks and springs are not in a
    model: draw them from the rotor (:func:`rotor_stations`)."""
    out: dict[str, list[float]] = {
        "bearing": [b.x for b in model.bearings],
        "clamped": [s.x for s in model.supports if s.kind == "clamped"],
        "pinned": [s.x for s in model.supports if s.kind == "pinned"],
        "coupling": [float(model.x[c.left] + model.x[c.right]) / 2 for c in model.couplings],
        "unbalance": [float(model.x[u.node]) for u in model.unbalances],
    }
    off = np.asarray(model.offsets, dtype=float)
    tied = np.asarray(model.tie_coupling, dtype=int)
    out["misalignment"] = [float(model.x[c.driven]) for i, c in enumerate(model.couplings)
                           if np.any(off[tied == i] != 0.0)]
    return {k: v for k, v in out.items() if v}
