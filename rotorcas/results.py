"""Results that summarise, tabulate, plot and save themselves.

Every analysis result (``StaticSolution``, ``Modes``, ``Campbell``, ``Simulation``,
``PeriodicOrbit``, ``Branch``, ``SweepTable``, ...) derives from :class:`Result`, which gives
it one contract:

``repr(result)``
    class name, key scalars (with units) and array shapes; never a whole array.
``result.summary() -> dict``
    JSON-serialisable numbers, the ones ``rotorcas`` prints, units in the key names
    (``"speed_rad_s"``).
``result.to_dataframe()``
    the result's table as a :class:`pandas.DataFrame` (``pip install "rotorcas[pandas]"``).
``result.to_csv(path) -> Path``
    the same table as CSV: 10 significant digits, units in the column names, booleans as
    ``true`` / ``false``.
``result.plot(**kw) -> dict[str, Figure]``
    its figures by name (the file stem ``save`` gives them).
``result.save(directory) -> list[Path]``
    what ``rotorcas run`` writes for that analysis (arrays ``.npz``, ``.csv``, figures ``.png``).

The code behind these lives in a :class:`Presenter` registered for the result class
(:func:`register_presenter`) beside it, in the result's own module, when that module is
imported (``StaticPresenter`` in :mod:`rotorcas.equilibrium.solution`, ``ModesPresenter`` in
:mod:`rotorcas.eigen.modes`, the periodic orbit's and the branch's in
:mod:`rotorcas.periodic.presenters`, ...), so that a result presents itself whatever else is
imported; this module, at the bottom of the package, imports none of them.  A result class
either registers a presenter that way or defines the methods itself (its own methods win over
the mixin's), as :class:`~rotorcas.UnbalanceResponse` and :class:`~rotorcas.Identification`
do.

Examples
--------
>>> import numpy as np, rotorcas as rc
>>> rotor = rc.Rotor(beam="euler")
>>> rotor.shaft(np.linspace(0.0, 1.0, 11), diameter=0.02)
>>> rotor.support(0.0, "pinned"); rotor.support(1.0, "pinned")
>>> modes = rc.modal(rotor, speed=0.0, n_modes=2)
>>> repr(modes).startswith("Modes(speed=0 rad/s")
True
>>> sorted(modes.summary())
['modes', 'speed_rad_s', 'stability_from', 'stable']
"""

from __future__ import annotations

import csv
import dataclasses
import math
import os
from collections.abc import Callable, Mapping
from pathlib import Path
from typing import TYPE_CHECKING, Any, ClassVar

import numpy as np

if TYPE_CHECKING:
    from matplotlib.figure import Figure

__all__ = [
    "PRESENTER_ATTR",
    "Presenter",
    "Result",
    "atomic_write",
    "atomic_write_text",
    "csv_cell",
    "presenter_for",
    "register_presenter",
    "to_plain",
    "write_csv",
]

DPI = 110


class Presenter:
    """How one result class is summarised, tabulated, drawn and saved.

    Subclasses override what applies; the defaults give a summary of the scalar fields and no
    table or figure.

    Attributes
    ----------
    name : str
        File stem of the outputs (``"static"`` -> ``static.npz``, ``static.csv``).
    units : dict
        Field name -> unit, for the repr.
    headline : tuple of str
        Properties shown first in the repr (a simulation's ``speed``).
    """

    name: str = "result"
    units: ClassVar[Mapping[str, str]] = {}
    #: properties (not fields) shown first in the repr, e.g. ("speed",)
    headline: ClassVar[tuple[str, ...]] = ()

    def summary(self, result: Any, /) -> dict[str, Any]:
        """JSON-serialisable numbers, units in the key names."""
        out: dict[str, Any] = {}
        for f in _fields(result):
            v = getattr(result, f)
            if _is_scalar(v):
                unit = self.units.get(f, "")
                out[f + (f"_{unit.replace('/', '_per_').replace(' ', '_')}" if unit else "")] = v
        return to_plain(out)

    def table(self, result: Any, /) -> dict[str, np.ndarray]:
        """Column name (units in it) -> 1-D array, all of one length."""
        raise NotImplementedError(f"{type(result).__name__} has no table")

    def csv_name(self, result: Any, /) -> str:
        """File name of :meth:`table` in :meth:`save`."""
        return f"{self.name}.csv"

    def arrays(self, result: Any, /) -> dict[str, np.ndarray]:
        """The arrays of ``<name>.npz`` (none: no npz)."""
        return {}

    def figures(self, result: Any, /, *args: Any, **kw: Any) -> dict[str, Figure]:
        """Figure name (its file stem) -> Figure."""
        return {}

    def save(self, result: Any, directory: Path, /, **kw: Any) -> list[Path]:
        """Write the npz, the CSV and the figures into ``directory``; return the paths."""
        directory.mkdir(parents=True, exist_ok=True)
        paths = []
        arrays = self.arrays(result)
        if arrays:
            paths.append(atomic_savez(directory / f"{self.name}.npz", arrays))
        try:
            table = self.table(result)
        except NotImplementedError:
            table = None
        if table is not None:
            paths.append(write_csv(directory / self.csv_name(result), table))
        for stem, fig in self.figures(result, **kw).items():
            path = directory / f"{stem}.png"
            fig.savefig(path, dpi=DPI)
            paths.append(path)
        return paths


#: the attribute of a result class that holds its presenter: the registry is the classes
#: themselves, not a module-level table, because a test runner that imports this module a
#: second time (as pytest's importlib mode can, importing the file by its path to collect
#: its doctests) would register into one table and look up in the other
PRESENTER_ATTR = "_rotorcas_presenter"


def register_presenter(cls: type, presenter: Presenter) -> Presenter:
    """Present instances of ``cls`` (and its subclasses) with ``presenter``.

    Call it beside the class, in the module that defines it (or in one that module's
    package always imports), so that the presenter is there as soon as the class is."""
    setattr(cls, PRESENTER_ATTR, presenter)
    return presenter


def presenter_for(result: Any) -> Presenter:
    """The presenter registered for ``type(result)`` or a base class (a generic one if none)."""
    for cls in type(result).__mro__:
        found = cls.__dict__.get(PRESENTER_ATTR)
        if found is not None:
            return found
    return Presenter()


class Result:
    """Mixin giving a result dataclass its presentation (see the module docstring).

    Hook it up with ``@dataclass(frozen=True, repr=False) class X(Result): ...`` (``repr=False``
    so that the compact repr is used).
    """

    def __repr__(self) -> str:
        pres = presenter_for(self)
        units = pres.units
        parts = [f"{h}={_brief(getattr(self, h), units.get(h, ''))}" for h in pres.headline]
        for f in _fields(self):
            if f.startswith("_"):
                continue
            v = getattr(self, f)
            parts.append(f"{f}={_brief(v, units.get(f, ''))}")
        return f"{type(self).__name__}({', '.join(parts)})"

    def summary(self) -> dict[str, Any]:
        """JSON-serialisable numbers, the ones ``rotorcas`` prints, units in the key names."""
        return presenter_for(self).summary(self)

    def table(self) -> dict[str, np.ndarray]:
        """The result's table: column name (with its unit) -> array."""
        return presenter_for(self).table(self)

    def to_dataframe(self) -> Any:
        """The table as a :class:`pandas.DataFrame` (pandas is the optional extra ``pandas``)."""
        try:
            import pandas as pd
        except ImportError:  # pragma: no cover - depends on the installation
            raise ImportError("to_dataframe needs pandas: pip install 'rotorcas[pandas]' "
                              "(or use .table() / .to_csv(), which do not)") from None
        return pd.DataFrame(self.table())

    def to_csv(self, path: str | Path) -> Path:
        """Write the table as CSV (10 significant digits, units in the column names)."""
        return write_csv(Path(path), self.table())

    def plot(self, **kw: Any) -> dict[str, Figure]:
        """The result's figures, by name (keywords go to the presenter, e.g. ``x=``)."""
        return presenter_for(self).figures(self, **kw)

    def save(self, directory: str | Path, **kw: Any) -> list[Path]:
        """Write what ``rotorcas run`` writes for this analysis into ``directory``."""
        return presenter_for(self).save(self, Path(directory), **kw)


# -- helpers -----------------------------------------------------------------------------------
def _fields(obj: Any) -> list[str]:
    if dataclasses.is_dataclass(obj):
        return [f.name for f in dataclasses.fields(obj) if f.repr]
    return [k for k in vars(obj) if not k.startswith("_")]


def _is_scalar(v: Any) -> bool:
    return v is None or isinstance(v, bool | int | float | str | np.generic)


def _brief(v: Any, unit: str = "") -> str:
    u = f" {unit}" if unit else ""
    if isinstance(v, bool) or v is None:
        return repr(v)
    if isinstance(v, int | float | np.integer | np.floating):
        return f"{float(v):.6g}{u}" if isinstance(v, float | np.floating) else f"{v}{u}"
    if isinstance(v, str):
        return repr(v) if len(v) <= 40 else repr(v[:37] + "...")
    if isinstance(v, np.ndarray):
        return f"array{v.shape}" if v.ndim else _brief(v.item(), unit)
    if isinstance(v, tuple | list):
        if len(v) <= 4 and all(_is_scalar(x) for x in v):
            return "(" + ", ".join(_brief(x) for x in v) + (",)" if len(v) == 1 else ")")
        return f"{type(v).__name__}(len={len(v)})"
    if isinstance(v, dict):
        if len(v) <= 4 and all(_is_scalar(x) for x in v.values()):
            return "{" + ", ".join(f"{k!r}: {_brief(x)}" for k, x in v.items()) + "}"
        return f"dict(len={len(v)})"
    return f"<{type(v).__name__}>"


def to_plain(obj: Any) -> Any:
    """Nested dicts/lists of numpy scalars and arrays -> JSON-serialisable Python objects
    (non-finite floats become None, which JSON can hold)."""
    if isinstance(obj, dict):
        return {str(k): to_plain(v) for k, v in obj.items()}
    if isinstance(obj, list | tuple):
        return [to_plain(v) for v in obj]
    if isinstance(obj, np.ndarray):
        return to_plain(obj.tolist())
    if isinstance(obj, np.generic):
        return to_plain(obj.item())
    if isinstance(obj, complex):
        return {"re": obj.real, "im": obj.imag}
    if isinstance(obj, float) and not math.isfinite(obj):
        return None
    return obj


def csv_cell(v: Any) -> Any:
    """A value as :func:`write_csv` writes it in a cell through the csv module.

    Parameters
    ----------
    v : Any
        One entry of a column.

    Returns
    -------
    Any
        "true"/"false" for a boolean, a Python int for an integer, the text of a float to 10
        significant digits (``%.10g``, as the fast path writes it), anything else as it is.
    """
    if isinstance(v, bool | np.bool_):
        return "true" if v else "false"
    if isinstance(v, int | np.integer):
        return int(v)
    if isinstance(v, float | np.floating):
        return f"{float(v):.10g}"
    return v


def atomic_write(path: Path, write: Callable[[Path], None]) -> Path:
    """Write a file through a temporary one in the same folder, then rename it into place.

    A reader (or a crash) never sees half a file: ``path`` holds either its old content or
    all of the new.

    Parameters
    ----------
    path : pathlib.Path
        The file to write; its folder is made if missing.
    write : callable
        ``write(tmp)`` writes the whole content to the path it is given (a hidden file
        beside ``path``).

    Returns
    -------
    pathlib.Path
        ``path``.

    Raises
    ------
    BaseException
        Whatever ``write`` or the rename raises (an interrupt included): the temporary file
        is removed first and ``path`` is left as it was.
    """
    path.parent.mkdir(parents=True, exist_ok=True)
    # a hidden name in the same folder (os.replace is atomic within one file system); opened
    # normally so that the file gets the usual permissions
    tmp = path.with_name(f".{path.name}.{os.getpid()}.tmp")
    try:
        write(tmp)
        os.replace(tmp, path)
    except BaseException:
        tmp.unlink(missing_ok=True)
        raise
    return path


def atomic_write_text(path: Path, text: str) -> Path:
    """Write ``text`` (UTF-8) to ``path`` atomically."""
    def write(p: Path) -> None:
        p.write_text(text, encoding="utf-8")
    return atomic_write(path, write)


def atomic_savez(path: Path, arrays: Mapping[str, np.ndarray]) -> Path:
    """``np.savez`` to ``path`` atomically.  A verdict array of True/False/None (stability
    unknown without Floquet multipliers) is stored as 1.0/0.0/NaN: an object array would
    need ``allow_pickle=True`` to load."""
    def write(p: Path) -> None:
        with p.open("wb") as fh:
            np.savez(fh, **{k: _loadable(v) for k, v in arrays.items()})  # type: ignore[arg-type]
    return atomic_write(path, write)


def _loadable(value: Any) -> Any:
    a = np.asarray(value)
    if a.dtype == object and all(v is None or isinstance(v, bool | np.bool_) for v in a.flat):
        return np.array([np.nan if v is None else float(v) for v in a.flat]).reshape(a.shape)
    return value


def write_csv(path: Path, columns: Mapping[str, Any]) -> Path:
    """Write a table (column name -> 1-D sequence) as CSV, 10 significant digits,
    booleans as true/false; atomically."""
    names = list(columns)
    cols = [np.asarray(columns[k]) for k in names]
    n = {c.shape[0] for c in cols}
    if len(n) > 1:
        raise ValueError(f"columns of different lengths: {dict(zip(names, n, strict=False))}")

    numeric = all(c.dtype.kind in "fiu" for c in cols) and not any(
        ch in k for k in names for ch in ',"\n')

    def write(p: Path) -> None:
        with p.open("w", newline="", encoding="utf-8") as fh:
            if numeric and cols:  # the fast path, same text as the csv module's
                fmt = ["%.10g" if c.dtype.kind == "f" else "%d" for c in cols]
                np.savetxt(fh, np.column_stack(cols) if len(cols) > 1 else cols[0][:, None],
                           fmt=fmt, delimiter=",", header=",".join(names), comments="")
                return
            w = csv.writer(fh, lineterminator="\n")
            w.writerow(names)
            for row in zip(*cols, strict=True):
                w.writerow([csv_cell(v) for v in row])
    return atomic_write(path, write)
