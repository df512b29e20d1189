"""Problem-file kinds of values, and input dataclass fields that declare theirs.

A field made by :func:`param` carries, once, what a problem file needs to know of it: its
kind (``NUM``, ``INT``, ``STR``, ``LIST``, ...), its unit, a line of help and, where the
builder checks one, its physical range.  The loader's schema (:func:`keys`), the writer
(:func:`table`), the documentation (:func:`note`) and the builder's range check
(:func:`within`) read them from the dataclass, so a new field of a component or a bearing
model is a new key of its table with nothing else to edit.

>>> from dataclasses import dataclass
>>> @dataclass(frozen=True)
... class Pad:
...     width: float = param(kind=NUM, range=(1e-4, 1.0, "m"), help="pad width")
...     pads: int = param(4, kind=INT, help="number of pads")
>>> keys(Pad)
{'width': ('number', True), 'pads': ('integer', False)}
>>> table(Pad(0.05)), table(Pad(0.05, pads=5))
({'width': 0.05}, {'width': 0.05, 'pads': 5})
>>> note(Pad, "width"), note(Pad, "pads")
(('m', 'pad width; range [0.0001, 1] m'), ('', 'number of pads (default 4)'))
>>> within(Pad, "width", 2.0, "pad width")
Traceback (most recent call last):
...
rotorcas.errors.ModelError: pad width=2.0 m is outside the physical range [0.0001, 1] m
"""

from __future__ import annotations

import dataclasses
import math
from numbers import Integral
from typing import Any

from ._validate import bounded
from .errors import ModelError

__all__ = ["INT", "KINDS", "LIST", "NUM", "PAIR", "STR", "TABLE", "declared", "degree_keys",
           "degree_notes", "degree_schema", "describe_range", "from_degrees", "held", "keys",
           "note", "param", "ranged", "records", "table", "within"]

NUM, STR, LIST, TABLE, INT, PAIR = "number", "string", "list of numbers", "table", "integer", "pair"
KINDS = (NUM, STR, LIST, TABLE, INT, PAIR)


def param(default: Any = dataclasses.MISSING, *, kind: str, unit: str = "", help: str = "",
          range: tuple[float, float, str] | None = None, zero: bool = False,
          signed: bool = False, record: type | None = None) -> Any:
    """A dataclass field with its problem-file ``kind`` (one of :data:`KINDS`), ``unit``
    and ``help``; without ``default`` it is required.

    ``range`` = (lo, hi, unit) is the physical range the builder checks the value (each
    entry of a list or pair) against, ``lo <= |v| <= hi`` (:func:`within`); ``zero``: 0 is
    accepted too, ``signed``: negative values too.  The unit defaults to the range's.  A
    ``TABLE`` is a sub-table holding the declared fields of the dataclass ``record``.
    """
    if kind not in KINDS:
        raise ValueError(f"kind must be one of {KINDS}, got {kind!r}")  # a declaration bug
    if range is not None:
        if unit and unit != range[2]:
            raise ValueError(f"unit {unit!r} differs from the range's {range[2]!r}")
        unit = range[2]
    if (kind == TABLE) != (record is not None):
        raise ValueError("a TABLE field, and only one, names the record of its sub-table")
    meta = {"kind": kind, "unit": unit, "help": help, "range": range, "zero": zero,
            "signed": signed, "record": record}
    if default is dataclasses.MISSING:
        return dataclasses.field(metadata=meta)
    return dataclasses.field(default=default, metadata=meta)


def declared(cls: Any) -> list[dataclasses.Field]:
    """The fields of dataclass ``cls`` (or of an instance) made by :func:`param`."""
    return [f for f in dataclasses.fields(cls) if "kind" in f.metadata]


def _field(cls: Any, name: str) -> dataclasses.Field:
    for f in declared(cls):
        if f.name == name:
            return f
    raise KeyError(f"{getattr(cls, '__name__', cls)} declares no field {name!r}")  # a bug


def keys(cls: Any) -> dict[str, tuple[str, bool]]:
    """``{name: (kind, required)}`` of the declared fields, in declaration order."""
    return {f.name: (f.metadata["kind"], f.default is dataclasses.MISSING)
            for f in declared(cls)}


def ranged(cls: Any) -> list[str]:
    """The names of the declared fields of ``cls`` (or of an instance) that declare a range."""
    return [f.name for f in declared(cls) if f.metadata["range"] is not None]


def degree_notes(cls: Any) -> dict[str, tuple[str, str]]:
    """``{"<name>_deg": (unit, help)}`` of the declared angles, for the documentation."""
    return {alt: ("deg", f"{name} in degrees (instead of {name}, rad)")
            for alt, name in degree_keys(cls).items()}


def degree_schema(cls: Any) -> dict[str, tuple[str, bool]]:
    """``{"<name>_deg": (kind, False)}`` of the declared angles: the optional keys that give
    them in degrees, of the angle's own kind (a number or a pair), as :func:`keys` gives
    the fields."""
    kinds = keys(cls)
    return {alt: (kinds[name][0], False) for alt, name in degree_keys(cls).items()}


def degree_keys(cls: Any) -> dict[str, str]:
    """``{"<name>_deg": name}`` of the declared angles (unit rad): a problem file may give
    an angle in degrees under that key instead (exactly one of the two spellings)."""
    return {f"{f.name}_deg": f.name for f in declared(cls) if f.metadata["unit"] == "rad"}


def from_degrees(table: dict[str, Any], degrees: dict[str, str]) -> dict[str, Any]:
    """``table`` with each ``<name>_deg`` key of ``degrees`` (:func:`degree_keys`) replaced
    by ``name`` in rad (a number, or each entry of a list or pair).

    >>> from_degrees({"x": 0.3, "phase_deg": 90.0}, {"phase_deg": "phase"})
    {'x': 0.3, 'phase': 1.5707963267948966}
    >>> from_degrees({"phase": 0.0, "phase_deg": 90.0}, {"phase_deg": "phase"})
    Traceback (most recent call last):
    ...
    rotorcas.errors.ModelError: phase_deg: give phase (rad) or phase_deg (deg), not both
    """
    out = dict(table)
    for alt, name in degrees.items():
        if alt not in out:
            continue
        if name in out:
            raise ModelError(f"{alt}: give {name} (rad) or {alt} (deg), not both")
        v = out.pop(alt)
        out[name] = [math.radians(x) for x in v] if isinstance(v, list | tuple) else \
            math.radians(v)
    return out


def records(cls: Any) -> dict[str, type]:
    """``{name: record}`` of the declared ``TABLE`` fields: the dataclass of each sub-table."""
    return {f.name: f.metadata["record"] for f in declared(cls) if f.metadata["kind"] == TABLE}


def describe_range(meta: Any) -> str:
    """The accepted range of a declared field's metadata, as the builder's message says it
    (empty if it declares none)."""
    if meta.get("range") is None:
        return ""
    lo, hi, unit = meta["range"]
    u = f" {unit}" if unit else ""
    if meta["signed"] and lo == 0:
        text = f"range [-{hi:g}, {hi:g}]{u}"
    else:
        text = f"{'magnitude' if meta['signed'] else 'range'} [{lo:g}, {hi:g}]{u}"
        text += " of either sign" * meta["signed"] + " (or 0)" * meta["zero"]
    return text


def note(cls: Any, name: str) -> tuple[str, str]:
    """``(unit, help)`` of a declared field for the documentation: its help, its default
    (unless None) and its range."""
    f = _field(cls, name)
    text = f.metadata["help"]
    if f.default is not dataclasses.MISSING and f.default not in (None, ""):
        text += f" (default {_value(f.metadata['kind'], f.default)!r})"  # as a file says it
    rng = describe_range(f.metadata)
    return f.metadata["unit"], "; ".join(t for t in (text, rng) if t)


def within(cls: Any, field: str, value: Any, name: str) -> float:
    """Check ``value`` against the range declared on ``cls.field``; ``name`` is the
    field as the message names it (see :func:`rotorcas._validate.bounded`)."""
    meta = _field(cls, field).metadata
    lo, hi, unit = meta["range"]
    return bounded(name, value, lo, hi, unit, zero=meta["zero"], signed=meta["signed"])


def _value(kind: str, v: Any) -> Any:
    if kind == NUM:
        return float(v)
    if kind == INT:
        return int(v)
    if kind == STR:
        return str(v)
    if kind == LIST:
        return [int(x) if isinstance(x, Integral) else float(x) for x in v]
    if kind == PAIR:  # one number for both planes where they agree, as the builder takes it
        return float(v[0]) if v[0] == v[1] else [float(v[0]), float(v[1])]
    if kind == TABLE:
        return table(v)
    raise TypeError(f"no problem-file form for kind {kind!r}")  # pragma: no cover


def held(f: dataclasses.Field, v: Any) -> Any:
    """The value a record holds for the problem-file value ``v`` of its declared field ``f``
    (as the builder makes it: a pair for one number, tuples for lists, a record for a
    sub-table); raises TypeError or ValueError for a value it cannot be."""
    kind = f.metadata["kind"]
    if kind == PAIR:
        return (float(v), float(v)) if not isinstance(v, list | tuple) else \
            tuple(float(x) for x in v)
    if kind == LIST:
        return tuple(float(x) for x in v)
    if kind == TABLE:
        return f.metadata["record"](**v)
    return _value(kind, v)


def table(obj: Any) -> dict[str, Any]:
    """The declared fields of ``obj`` as problem-file values: the required ones, and the
    others where they differ from their defaults (those a validation filled in included);
    a ``TABLE`` field as the table of its record."""
    out = {}
    for f in declared(obj):
        v = getattr(obj, f.name)
        if f.default is dataclasses.MISSING or v != f.default:
            out[f.name] = _value(f.metadata["kind"], v)
    return out
