"""The ``[[bearing]]`` table of a problem file, derived from the film models' declared fields.

:data:`FILE_MODELS` names the film models a file describes (the table's ``model`` key; the
first is the default).  Their fields, declared once with kind, unit and help
(:func:`rotorcas.schema.param`), are the table's keys (:data:`KEYS`, :data:`NOTES`); the
loader builds a model from a table with :func:`from_table` and the writer turns one back
into a table with :func:`to_table`, so every bearing that loads also saves.  The keys
around the film, ``x`` and ``fit`` (a file name), are the problem file's business
(:mod:`rotorcas.problem`, :mod:`rotorcas.saving`).

>>> brg = from_table({"model": "finite", "kind": "cylindrical", "length": 0.02,
...                   "diameter": 0.02, "clearance": 3e-5, "viscosity": 0.03, "grid": [24, 4]})
>>> to_table(brg)["grid"], from_table(to_table(brg)) == brg
([24, 4], True)
>>> from_table({"kind": "pocket", "length": 0.01, "diameter": 0.02, "clearance": 3e-5,
...             "viscosity": 0.03, "grid": [24, 4]})
Traceback (most recent call last):
...
rotorcas.errors.ModelError: grid needs model = 'finite' (this table's model is 'short')
"""

from __future__ import annotations

import dataclasses
from typing import Any

from .. import schema
from ..errors import ModelError
from ..schema import NUM, STR
from .finite_bearing import FiniteBearing
from .short_bearing import ShortBearing

__all__ = ["DEFAULT_MODEL", "FILE_MODELS", "KEYS", "NOTES", "from_table", "to_table"]

#: the film models a problem file describes, by the name its ``model`` key gives them
FILE_MODELS: dict[str, type] = {"short": ShortBearing, "finite": FiniteBearing}
#: the film model of a table without a ``model`` key
DEFAULT_MODEL = next(iter(FILE_MODELS))


def _note(cls: type, key: str, users: str = "") -> tuple[str, str]:
    """(unit, help) of a declared field, the models that take it added."""
    unit, text = schema.note(cls, key)
    return unit, text + (f"; model = {users}" if users else "")


def _keys() -> tuple[dict[str, tuple[str, bool]], dict[str, tuple[str, str]]]:
    models = {name: {f.name: f for f in schema.declared(cls)}
              for name, cls in FILE_MODELS.items()}
    default = FILE_MODELS[DEFAULT_MODEL]
    keys: dict[str, tuple[str, bool]] = {"x": (NUM, True)}
    notes = {"x": ("m", "station of the journal")}
    for key, f in models[DEFAULT_MODEL].items():  # the fields every model shares first
        if all(key in own for own in models.values()):
            keys[key] = (f.metadata["kind"], f.default is dataclasses.MISSING)
            notes[key] = _note(default, key)
    keys["model"] = (STR, False)
    notes["model"] = ("", "the film: " + ", ".join(
        f"{n} ({c.__name__})" for n, c in FILE_MODELS.items()) + f"; {DEFAULT_MODEL} if not "
        "given")
    for name, own in models.items():
        for key, f in own.items():
            if key not in keys:  # a model's own field: optional in the table
                users = " or ".join(repr(n) for n, o in models.items() if key in o)
                keys[key] = (f.metadata["kind"], False)
                notes[key] = _note(FILE_MODELS[name], key, users)
    for name, cls in FILE_MODELS.items():  # an angle in degrees, as <key>_deg
        for alt, key in schema.degree_keys(cls).items():
            if alt not in keys:
                keys[alt] = (keys[key][0], False)
                notes[alt] = schema.degree_notes(cls)[alt]
    keys["fit"] = (STR, False)
    notes["fit"] = ("", "load-deflection table (CSV, relative to the file): the fitted F-hat "
                        "of eq. 12-13")
    return keys, notes


#: ``{key: (kind, required)}`` of ``[[bearing]]``: x, the shared fields, model, each model's
#: own fields, fit; and ``{key: (unit, help)}`` of the same keys (for the documentation)
KEYS, NOTES = _keys()


def from_table(table: dict[str, Any]) -> Any:
    """The film model of a ``[[bearing]]`` table's keys (``model`` and the model's fields,
    an angle in degrees as ``<key>_deg``; without ``x`` and ``fit``).

    Raises
    ------
    ModelError
        An unknown ``model``, a key of another model, or the model's own checks.
    """
    keys = dict(table)
    model = keys.pop("model", DEFAULT_MODEL)
    cls = FILE_MODELS.get(model)
    if cls is None:
        raise ModelError(f"model must be {' or '.join(map(repr, FILE_MODELS))}, got {model!r}")
    keys = schema.from_degrees(keys, schema.degree_keys(cls))
    foreign = [k for k in keys if k not in schema.keys(cls)]
    if foreign:
        owners = [n for n, c in FILE_MODELS.items() if all(k in schema.keys(c) for k in foreign)]
        need = " or ".join(f"model = {n!r}" for n in owners) or "another model"
        listed = ", ".join(foreign[:-1]) + " and " * (len(foreign) > 1) + foreign[-1]
        raise ModelError(f"{listed} need{'s' * (len(foreign) == 1)} {need} (this table's "
                         f"model is {model!r})")
    return cls(**keys)


def to_table(film: Any) -> dict[str, Any]:
    """The ``[[bearing]]`` keys of a film model: ``model`` unless it is the default, then its
    fields (those off their defaults, the defaults its checks filled in included).

    Raises
    ------
    ModelError
        ``film`` is not one of :data:`FILE_MODELS` (a fitted bearing is its ``bearing`` plus
        a ``fit`` file, which the writer handles).
    """
    model = next((name for name, cls in FILE_MODELS.items() if type(film) is cls), None)
    if model is None:
        known = " and ".join(cls.__name__ for cls in FILE_MODELS.values())
        raise ModelError(f"a {type(film).__name__} cannot be written to a problem file (only "
                         f"{known} and their fitted forms can)")
    return {**({} if model == DEFAULT_MODEL else {"model": model}), **schema.table(film)}
