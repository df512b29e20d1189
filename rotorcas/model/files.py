"""The rotor's tables of a problem file, derived from the records' declared fields.

Each array table replays one builder call per table (:data:`COMPONENTS`: ``[[shaft]]`` ->
``rotor.shaft(...)``, ``[[misalignment]]`` -> ``rotor.misalign(...)``, ...) and its keys are
the fields of the record that call keeps (:class:`~rotorcas.model.components.ShaftSpec`,
...), declared once with kind, unit, help and range (:func:`rotorcas.schema.param`).  The
single tables (:data:`SINGLES`) are the rotor's options (``[rotor]``: the declared fields of
:class:`~rotorcas.model.rotor.Rotor`), its default ``[material]`` and its Rayleigh
``[damping]``.  Where a file's form differs from the record's, the declaration says so: a
``pair`` key is one number for both planes or two, a ``table`` key (``material``) is a
sub-table of its record's fields, and ``[damping]`` is the rotor's ``rayleigh`` pair as a
:class:`~rotorcas.model.components.DampingSpec`.

:data:`KEYS` and :data:`NOTES` are the loader's schema and the documentation's notes,
:func:`from_table` gives the builder's keywords of a table and :func:`to_table` turns a
record back into one.  ``[[bearing]]`` is the film models' business
(:mod:`rotorcas.bearings.files`).

>>> spec = ShaftSpec((0.0, 0.1, 0.2), 0.02, material=Material(E=1.1e11, rho=8900.0))
>>> to_table(spec)
{'stations': [0.0, 0.1, 0.2], 'diameter': 0.02, 'material': {'E': 110000000000.0, 'rho': 8900.0}}
>>> rotor = Rotor()
>>> rotor.shaft(**from_table("shaft", to_table(spec)))
>>> rotor.shafts == (spec,)
True
>>> NOTES["coupling"]["k_rot"][0], to_table(CouplingSpec(0.1, (1e9, 1e9), (2e5, 3e5)))
('N m/rad', {'x': 0.1, 'k_shear': 1000000000.0, 'k_rot': [200000.0, 300000.0]})
"""

from __future__ import annotations

import dataclasses
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

from .. import schema
from ..errors import ModelError
from .components import (
    CouplingSpec,
    DampingSpec,
    DiskSpec,
    MisalignmentSpec,
    PointMassSpec,
    ShaftSpec,
    SpringSpec,
    SupportSpec,
    UnbalanceSpec,
)
from .material import Material
from .rotor import Rotor

__all__ = ["COMPONENTS", "DEGREES", "KEYS", "NOTES", "SINGLES", "SUBTABLES", "Component", "Single",
           "TableError", "from_table", "to_table"]


@dataclass(frozen=True)
class Component:
    """An array table: the ``record`` its builder ``method`` keeps in ``Rotor.<attribute>``."""

    record: type
    attribute: str
    method: str


@dataclass(frozen=True)
class Single:
    """A single table: the declared fields of ``record``; ``of(rotor)`` is a rotor's."""

    record: type
    of: Callable[[Rotor], Any]


#: the array tables of the rotor but ``[[bearing]]``, in a file's order
COMPONENTS: dict[str, Component] = {
    "shaft": Component(ShaftSpec, "shafts", "shaft"),
    "coupling": Component(CouplingSpec, "couplings", "coupling"),
    "disk": Component(DiskSpec, "disks", "disk"),
    "point_mass": Component(PointMassSpec, "point_masses", "point_mass"),
    "support": Component(SupportSpec, "supports", "support"),
    "spring": Component(SpringSpec, "springs", "spring"),
    "unbalance": Component(UnbalanceSpec, "unbalances", "unbalance"),
    "misalignment": Component(MisalignmentSpec, "misalignments", "misalign"),
}
#: the single tables of the rotor (only ``[rotor]``'s declared fields, beam and gravity)
SINGLES: dict[str, Single] = {
    "rotor": Single(Rotor, lambda rotor: rotor),
    "material": Single(Material, lambda rotor: rotor.material),
    "damping": Single(DampingSpec, lambda rotor: DampingSpec(*rotor.rayleigh)),
}

_RECORDS: dict[str, type] = {**{name: t.record for name, t in SINGLES.items()},
                             **{name: t.record for name, t in COMPONENTS.items()}}
#: ``{table: {key: (kind, required)}}``, the loader's schema, and ``{table: {key: (unit,
#: help)}}``, the documentation's, of every table above
#: (an angle, unit rad, may also be given as ``<key>_deg``: :data:`DEGREES`)
DEGREES = {name: schema.degree_keys(cls) for name, cls in _RECORDS.items()}
KEYS = {name: {**schema.keys(cls), **schema.degree_schema(cls)}
        for name, cls in _RECORDS.items()}
NOTES = {name: {**{key: schema.note(cls, key) for key in schema.keys(cls)},
                **schema.degree_notes(cls)} for name, cls in _RECORDS.items()}
#: ``{table: {key: record}}`` of the sub-tables (a component's own ``material``)
SUBTABLES = {name: schema.records(cls) for name, cls in _RECORDS.items()
             if schema.records(cls)}


class TableError(ModelError):
    """A value of a table refused; ``key`` names it and ``detail`` says why."""

    def __init__(self, key: str, detail: str) -> None:
        super().__init__(f"{key}: {detail}")
        self.key = key
        self.detail = detail


def from_table(name: str, table: dict[str, Any]) -> dict[str, Any]:
    """The builder keywords of a (validated) table ``name``: its keys (an angle given in
    degrees as ``<key>_deg`` converted to rad), each sub-table made its record.

    Raises
    ------
    TableError
        A sub-table its record refuses (a material with nu = 0.7).
    """
    out = schema.from_degrees(table, DEGREES.get(name, {}))
    for key, record in SUBTABLES.get(name, {}).items():
        if key in out:
            try:
                out[key] = record(**out[key])
            except ModelError as exc:
                raise TableError(key, str(exc)) from None
    return out


def to_table(record: Any) -> dict[str, Any]:
    """The table of a record (or of a rotor's options): its required fields, those off
    their defaults, a sub-table as its record's table (:func:`rotorcas.schema.table`)."""
    if not dataclasses.is_dataclass(record) or not schema.declared(record):
        raise TypeError(f"{type(record).__name__} declares no problem-file fields")  # a bug
    return schema.table(record)
