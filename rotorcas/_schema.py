"""Problem-file kinds of values, and input dataclass fields that declare theirs.

A field made by :func:`param` carries, once, what a problem file needs to know of it: its
kind (``NUM``, ``INT``, ``STR``, ``LIST``, ...), its unit and a line of help.  The loader's
schema (:func:`keys`), the writer (:func:`table`) and the documentation read them from the
dataclass, so a new field of a bearing model is a new key of ``[[bearing]]`` with nothing
else to edit.

>>> from dataclasses import dataclass
>>> @dataclass(frozen=True)
... class Pad:
...     width: float = param(kind=NUM, unit="m", help="pad width")
...     pads: int = param(4, kind=INT, help="number of pads")
>>> keys(Pad)
{'width': ('number', True), 'pads': ('integer', False)}
>>> table(Pad(0.05)), table(Pad(0.05, pads=5))
({'width': 0.05}, {'width': 0.05, 'pads': 5})
"""

from __future__ import annotations

import dataclasses
from numbers import Integral
from typing import Any

__all__ = ["INT", "KINDS", "LIST", "NUM", "PAIR", "STR", "TABLE", "declared", "keys", "param",
           "table"]

NUM, STR, LIST, TABLE, INT, PAIR = "number", "string", "list of numbers", "table", "integer", "pair"
KINDS = (NUM, STR, LIST, TABLE, INT, PAIR)


def param(default: Any = dataclasses.MISSING, *, kind: str, unit: str = "",
          help: str = "") -> Any:
    """A dataclass field with its problem-file ``kind`` (one of :data:`KINDS`), ``unit``
    and ``help``; without ``default`` it is required."""
    if kind not in KINDS:
        raise ValueError(f"kind must be one of {KINDS}, got {kind!r}")  # a declaration bug
    meta = {"kind": kind, "unit": unit, "help": help}
    if default is dataclasses.MISSING:
        return dataclasses.field(metadata=meta)
    return dataclasses.field(default=default, metadata=meta)


def declared(cls: Any) -> list[dataclasses.Field]:
    """The fields of dataclass ``cls`` (or of an instance) made by :func:`param`."""
    return [f for f in dataclasses.fields(cls) if "kind" in f.metadata]


def keys(cls: Any) -> dict[str, tuple[str, bool]]:
    """``{name: (kind, required)}`` of the declared fields, in declaration order."""
    return {f.name: (f.metadata["kind"], f.default is dataclasses.MISSING)
            for f in declared(cls)}


def _value(kind: str, v: Any) -> Any:
    if kind == NUM:
        return float(v)
    if kind == INT:
        return int(v)
    if kind == STR:
        return str(v)
    if kind == LIST:
        return [int(x) if isinstance(x, Integral) else float(x) for x in v]
    raise TypeError(f"no problem-file form for kind {kind!r}")  # pragma: no cover


def table(obj: Any) -> dict[str, Any]:
    """The declared fields of ``obj`` as problem-file values: the required ones, and the
    others where they differ from their defaults (those a validation filled in included)."""
    out = {}
    for f in declared(obj):
        v = getattr(obj, f.name)
        if f.default is dataclasses.MISSING or v != f.default:
            out[f.name] = _value(f.metadata["kind"], v)
    return out
