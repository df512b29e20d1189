"""Placing annotations where they can be read: inside their axes, clear of the other texts
and of the drawn curves (first of the candidate offsets that fits), on the rendered extents
of a figure built without pyplot."""

from __future__ import annotations

from collections.abc import Iterable, Sequence
from typing import Any

from matplotlib.axes import Axes
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure
from matplotlib.lines import Line2D
from matplotlib.text import Text
from matplotlib.transforms import Bbox

__all__ = ["AROUND", "place", "renderer"]

#: offsets (points) and alignments around a point, nearest first: right, left, above, below,
#: then the diagonals, then twice as far
AROUND: tuple[tuple[float, float, str, str], ...] = tuple(
    (k * dx, k * dy, ha, va) for k in (1.0, 2.2, 3.6, 5.5)
    for dx, dy, ha, va in ((6, 0, "left", "center"), (-6, 0, "right", "center"),
                           (0, 6, "center", "bottom"), (0, -6, "center", "top"),
                           (5, 5, "left", "bottom"), (-5, 5, "right", "bottom"),
                           (5, -5, "left", "top"), (-5, -5, "right", "top")))


def renderer(fig: Figure) -> Any:
    """The figure's renderer after a draw (the layout settled); an Agg canvas is attached
    to a figure that has none that can render (it still saves with ``savefig``)."""
    if not hasattr(fig.canvas, "get_renderer"):
        FigureCanvasAgg(fig)
    fig.canvas.draw()
    return fig.canvas.get_renderer()  # type: ignore[attr-defined]


def _text_box(t: Any, r: Any) -> Bbox:
    """The box of an annotation's text, without its leader line (its position is the
    offset one once ``update_positions`` has run)."""
    t.update_positions(r)
    return Text.get_window_extent(t, r)


def _overlaps(a: Bbox, b: Bbox, pad: float = 1.0) -> bool:
    return (min(a.x1, b.x1) - max(a.x0, b.x0) > -pad
            and min(a.y1, b.y1) - max(a.y0, b.y0) > -pad)


def _crosses(line: Line2D, box: Bbox) -> bool:
    if not line.get_visible() or line.get_linestyle() in ("None", "", " ", "none"):
        return False
    path = line.get_transform().transform_path(line.get_path())
    return bool(path.intersects_bbox(box, filled=True))


def place(ax: Axes, text: str, xy: tuple[float, float], r: Any,
          taken: list[Bbox], avoid: Iterable[Line2D] = (),
          candidates: Sequence[tuple[float, float, str, str]] = AROUND,
          force: bool = False, **kw: Any) -> Text | None:
    """Annotate ``xy`` (data coordinates) with ``text`` at the first of ``candidates``
    (offset in points, ha, va) whose box lies inside the axes, meets no box in ``taken``
    and crosses no line of ``avoid``; the box is appended to ``taken``.  None when no
    candidate fits, unless ``force``: then, of the candidates inside the figure and clear
    of ``taken``, one inside the axes if any, crossing the fewest lines (failing all, the
    first candidate)."""
    frame = ax.get_window_extent(r)
    fig_box = ax.get_figure().bbox  # type: ignore[union-attr]
    lines = list(avoid)
    best: tuple[tuple[int, int], tuple[float, float, str, str]] | None = None
    for cand in candidates:
        dx, dy, ha, va = cand
        t = ax.annotate(text, xy, xytext=(dx, dy), textcoords="offset points", ha=ha, va=va,
                        **kw)
        t.set_in_layout(False)
        box = _text_box(t, r)
        inside = (box.x0 >= frame.x0 and box.x1 <= frame.x1 and box.y0 >= frame.y0
                  and box.y1 <= frame.y1)
        in_fig = (box.x0 >= fig_box.x0 and box.x1 <= fig_box.x1 and box.y0 >= fig_box.y0
                  and box.y1 <= fig_box.y1)
        if in_fig and not any(_overlaps(box, b) for b in taken):
            n = sum(_crosses(ln, box) for ln in lines)
            if n == 0 and inside:
                taken.append(box)
                return t
            # forced: inside the axes first, then the fewest crossings
            score = (0 if inside else 1, n)
            if best is None or score < best[0]:
                best = (score, cand)
        t.remove()
    if not force:
        return None
    dx, dy, ha, va = best[1] if best is not None else candidates[0]
    t = ax.annotate(text, xy, xytext=(dx, dy), textcoords="offset points", ha=ha, va=va, **kw)
    t.set_in_layout(False)
    taken.append(_text_box(t, r))
    return t
