"""What an engineer reads off a figure, checked on the drawn artists (not on pixels).

Loaded by the ``figure_checks`` fixture of tests/conftest.py.  Each check draws the figure
once (so text extents are the rendered ones) and raises AssertionError naming what is
wrong: a label outside the figure, two text boxes on top of each other, an axis without a
unit, a marker kind the legend does not explain.
"""

from __future__ import annotations

import re
from collections.abc import Iterable, Sequence

import numpy as np
from matplotlib.axes import Axes
from matplotlib.figure import Figure
from matplotlib.lines import Line2D
from matplotlib.text import Text
from matplotlib.transforms import Bbox

#: a unit as the axis labels give it: "[um]", "(rad/s)", "[-]" ...
UNIT = re.compile(r"[\[(][^\])]+[\])]")


def _render(fig: Figure) -> None:
    fig.canvas.draw()


def texts(fig: Figure, ticks: bool = False) -> list[Text]:
    """The visible, non-empty text artists of ``fig``: titles, axis labels, annotations,
    legend entries, figure texts (and tick labels with ``ticks``)."""
    out: list[Text] = [t for t in fig.texts if t.get_visible() and t.get_text().strip()]
    if getattr(fig, "_suptitle", None) is not None:
        out.append(fig._suptitle)
    for ax in fig.axes:
        if not ax.get_visible():
            continue
        cands: list[Text] = [ax.title, ax._left_title, ax._right_title, ax.xaxis.label,
                             ax.yaxis.label, *ax.texts]
        if hasattr(ax, "zaxis"):
            cands.append(ax.zaxis.label)
        leg = ax.get_legend()
        if leg is not None and leg.get_visible():
            cands += list(leg.get_texts())
            cands.append(leg.get_title())
        if ticks:
            cands += _shown_ticks(ax)
        out += [t for t in cands if t.get_visible() and t.get_text().strip()]
    for leg in fig.legends:
        out += [t for t in leg.get_texts() if t.get_text().strip()]
    seen: set[int] = set()
    return [t for t in out if not (id(t) in seen or seen.add(id(t)))]


def _shown_ticks(ax: Axes) -> list[Text]:
    """The tick labels of ``ax`` at locations inside its view limits (matplotlib keeps
    labels for ticks just outside, never drawn)."""
    out: list[Text] = []
    for axis, lim in ((ax.xaxis, ax.get_xlim()), (ax.yaxis, ax.get_ylim())):
        lo, hi = sorted(lim)
        span = (hi - lo) * 1e-9
        for loc, lab in zip(axis.get_majorticklocs(), axis.get_majorticklabels(), strict=False):
            if lo - span <= loc <= hi + span:
                out.append(lab)
    return out


def _extent(fig: Figure, t: Text) -> Bbox:
    return t.get_window_extent(renderer=fig.canvas.get_renderer())


def assert_inside(fig: Figure, ticks: bool = True, tol: float = 1.0) -> None:
    """Every text lies inside the figure (nothing clipped at its edge); ``tol`` pixels."""
    _render(fig)
    box = fig.bbox
    for t in texts(fig, ticks=ticks):
        e = _extent(fig, t)
        if (e.x0 < box.x0 - tol or e.y0 < box.y0 - tol or e.x1 > box.x1 + tol
                or e.y1 > box.y1 + tol):
            raise AssertionError(f"text {t.get_text()!r} at {e.bounds} leaves the figure "
                                 f"{box.bounds}")


def assert_in_axes(fig: Figure, ax: Axes, gids_or_texts: Iterable[Text] | None = None,
                   tol: float = 1.0) -> None:
    """The annotations of ``ax`` (its ``ax.texts``, or those given) lie inside its frame:
    a label the frame clips is a label the reader cannot read."""
    _render(fig)
    frame = ax.get_window_extent()
    for t in (ax.texts if gids_or_texts is None else gids_or_texts):
        if not (t.get_visible() and t.get_text().strip()):
            continue
        e = _extent(fig, t)
        if (e.x0 < frame.x0 - tol or e.y0 < frame.y0 - tol or e.x1 > frame.x1 + tol
                or e.y1 > frame.y1 + tol):
            raise AssertionError(f"annotation {t.get_text()!r} at {e.bounds} is outside its "
                                 f"axes {frame.bounds}")


def lines_crossing(fig: Figure, text: Text, lines: Iterable[Line2D]) -> list[Line2D]:
    """The drawn lines (not marker-only) of ``lines`` that pass through the box of ``text``:
    a label across a curve is misread as that curve's."""
    _render(fig)
    box = _extent(fig, text)
    out = []
    for ln in lines:
        if not ln.get_visible() or ln.get_linestyle() in ("None", "", " ", "none"):
            continue
        path = ln.get_transform().transform_path(ln.get_path())
        if path.intersects_bbox(box, filled=True):
            out.append(ln)
    return out


def assert_table_fits(fig: Figure, table, tol: float = 1.0) -> None:
    """Every cell's text of a matplotlib table lies inside its cell (a header wider than
    its column is cut by the neighbour) and every cell inside the figure."""
    _render(fig)
    r = fig.canvas.get_renderer()
    for (row, col), cell in table.get_celld().items():
        box = cell.get_window_extent(r)
        text = cell.get_text()
        if not text.get_text().strip():
            continue
        e = text.get_window_extent(r)
        if e.x0 < box.x0 - tol or e.x1 > box.x1 + tol:
            raise AssertionError(f"table cell ({row}, {col}) {text.get_text()!r} is wider "
                                 f"than its cell ({e.width:.0f} > {box.width:.0f} px)")
        if box.x0 < fig.bbox.x0 - tol or box.x1 > fig.bbox.x1 + tol:
            raise AssertionError(f"table cell ({row}, {col}) leaves the figure")


def overlaps(fig: Figure, ticks: bool = False, pad: float = 0.0) -> list[tuple[str, str]]:
    """Pairs of texts whose boxes intersect (by more than ``pad`` pixels each way)."""
    _render(fig)
    items = [(t.get_text(), _extent(fig, t)) for t in texts(fig, ticks=ticks)]
    bad = []
    for i, (a, ea) in enumerate(items):
        for b, eb in items[i + 1:]:
            w = min(ea.x1, eb.x1) - max(ea.x0, eb.x0)
            h = min(ea.y1, eb.y1) - max(ea.y0, eb.y0)
            if w > pad and h > pad:
                bad.append((a, b))
    return bad


def assert_no_overlap(fig: Figure, ticks: bool = False, pad: float = 0.5) -> None:
    """No two text boxes of ``fig`` on top of each other."""
    bad = overlaps(fig, ticks=ticks, pad=pad)
    if bad:
        raise AssertionError(f"{len(bad)} overlapping text pair(s), e.g. {bad[:3]}")


def assert_units(ax: Axes, axes: Sequence[str] = ("x", "y")) -> None:
    """Each named axis label of ``ax`` is present and states a unit in brackets."""
    for name in axes:
        label = getattr(ax, f"get_{name}label")()
        if not UNIT.search(label):
            raise AssertionError(f"{name} axis label {label!r} states no unit")


def _has_marker(artist) -> bool:
    m = getattr(artist, "get_marker", lambda: None)()
    return m not in (None, "", "None", " ", "none")


def assert_legend_explains(ax: Axes) -> None:
    """Every marker kind drawn in ``ax`` (a Line2D with markers, a scatter collection) that
    carries a label has an entry in a legend of the axes or the figure; unlabelled marker
    artists are refused unless their gid starts with ``"_"`` (decoration, explained
    elsewhere)."""
    leg = ax.get_legend()
    fig = ax.get_figure()
    entries = {t.get_text() for t in (leg.get_texts() if leg is not None else [])}
    for fl in fig.legends:
        entries |= {t.get_text() for t in fl.get_texts()}
    marked = [a for a in ax.lines if _has_marker(a) and a.get_visible()
              and len(np.atleast_1d(a.get_xdata()))]
    marked += [c for c in ax.collections if c.get_visible() and type(c).__name__ ==
               "PathCollection" and len(c.get_offsets())]
    for a in marked:
        gid = a.get_gid() or ""
        if gid.startswith("_"):
            continue
        label = a.get_label()
        if not label or label.startswith("_"):
            raise AssertionError(f"a marker artist (gid {gid!r}) in {ax.get_title()!r} has no "
                                 "legend label")
        if label not in entries:
            raise AssertionError(f"marker kind {label!r} is not in the legend of "
                                 f"{ax.get_title()!r} (entries: {sorted(entries)})")


def drawable(fig: Figure) -> Figure:
    """``fig`` with an Agg canvas, so that the checks can render it (the package builds its
    figures without pyplot, on matplotlib's base canvas, which has no renderer)."""
    if not hasattr(fig.canvas, "get_renderer"):
        from matplotlib.backends.backend_agg import FigureCanvasAgg

        FigureCanvasAgg(fig)
    return fig


def marker_points(ax: Axes) -> list[tuple[str, np.ndarray]]:
    """(label, display coordinates (n, 2)) of every visible 2-D line artist of ``ax`` that
    draws markers."""
    out = []
    for a in ax.lines:
        if not (a.get_visible() and _has_marker(a)):
            continue
        xy = np.column_stack([np.atleast_1d(a.get_xdata()), np.atleast_1d(a.get_ydata())])
        if xy.size:
            out.append((a.get_label(), a.get_transform().transform(xy.astype(float))))
    return out


def assert_legend_hides_no_marker(ax: Axes) -> None:
    """No marker drawn in ``ax`` lies under its legend (or a figure legend)."""
    fig = ax.get_figure()
    _render(fig)
    boxes = [leg.get_window_extent(fig.canvas.get_renderer())
             for leg in [ax.get_legend(), *fig.legends] if leg is not None]
    for label, pts in marker_points(ax):
        for box in boxes:
            inside = ((pts[:, 0] > box.x0) & (pts[:, 0] < box.x1) & (pts[:, 1] > box.y0)
                      & (pts[:, 1] < box.y1))
            if np.any(inside):
                raise AssertionError(f"the legend at {box.bounds} hides a marker of {label!r} "
                                     f"at {pts[inside][0]}")
