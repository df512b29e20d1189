"""Writing problem files: a Rotor's own records -> TOML tables, comments kept (tomlkit).

The tables come from the rotor as it is now (its component records, one table per builder
call), so a rotor built in Python saves, and edits made after loading are kept.  Each
record is written from the fields it declares, as the loader reads them
(:mod:`rotorcas.model.files`, :mod:`rotorcas.bearings.files`): its required keys and those
off their defaults.  When the problem was read from a file, the file's text is updated in
place: tables whose records did not change keep their text and comments; changed ones are
rewritten.
"""

from __future__ import annotations

import os
import sys
from pathlib import Path
from typing import Any

import tomlkit
from tomlkit.items import AoT

from . import schema
from .errors import ModelError
from .model import Rotor
from .model import files as rotor_files

if sys.version_info >= (3, 11):
    import tomllib
else:  # pragma: no cover
    import tomli as tomllib

__all__ = ["KINDS", "rotor_records", "rotor_tables", "same_records", "to_toml"]

#: problem-file array table -> the Rotor attribute holding its records
KINDS = {**{name: c.attribute for name, c in rotor_files.COMPONENTS.items()},
         "bearing": "bearing_specs"}


def rotor_records(rotor: Rotor) -> dict[str, Any]:
    """A snapshot of what the rotor holds, per problem-file table (to tell edits apart): the
    records of each array table, the table of each single one."""
    snap: dict[str, Any] = {k: tuple(getattr(rotor, a)) for k, a in KINDS.items()}
    for k, single in rotor_files.SINGLES.items():
        snap[k] = rotor_files.to_table(single.of(rotor))
    return snap


def same_records(a: Any, b: Any) -> bool:
    """Whether two records, or two tuples of records, are equal, as the writer tells edits.

    Parameters
    ----------
    a, b : Any
        Records (component or bearing specs, tables), or tuples of them.

    Returns
    -------
    bool
        True when they are the same object, tuples of the same length whose entries are
        pairwise the same, or equal by ``==``; False when ``==`` cannot answer (records
        holding arrays, such as a fitted bearing's): such a record counts as changed.
    """
    if a is b:
        return True
    if isinstance(a, tuple) and isinstance(b, tuple):
        return len(a) == len(b) and all(same_records(x, y) for x, y in zip(a, b, strict=True))
    try:
        return bool(a == b)
    except (ValueError, TypeError):  # records holding arrays (a fitted bearing)
        return False


def _bearing(spec: Any, index: int, dest: Path | None) -> dict[str, Any]:
    from .bearings import FittedBearing, files

    brg = spec.model
    fit = None
    if isinstance(brg, FittedBearing):  # write its load-deflection table next to the file
        if dest is None:
            raise ModelError("a fitted bearing saves its load-deflection table next to the "
                             "problem file: give save_problem a path")
        fit = dest.with_name(f"{dest.stem}_bearing{index + 1}_fit.csv")
        brg.fit.to_csv(fit)
        brg = brg.bearing
    try:
        film = files.to_table(brg)
    except ModelError as exc:
        raise ModelError(f"bearing #{index + 1}: {exc}") from None
    out: dict[str, Any] = {"x": float(spec.x), **film}
    if fit is not None:
        out["fit"] = fit.name
    return out


def _table(kind: str, rec: Any, index: int, dest: Path | None) -> dict[str, Any]:
    if kind == "bearing":
        return _bearing(rec, index, dest)
    return rotor_files.to_table(rec)


def rotor_tables(rotor: Rotor, dest: Path | None = None, data: dict[str, Any] | None = None,
                 snapshot: dict[str, Any] | None = None, src: Path | None = None
                 ) -> dict[str, Any]:
    """The problem-file tables of ``rotor``.

    With ``data`` and ``snapshot`` (the tables and the records of a loaded problem), tables
    whose records have not changed are taken from ``data`` as written (``fit`` file names
    re-pointed from ``src``, the folder they were read from, to ``dest``'s folder).
    """
    now = rotor_records(rotor)
    old = snapshot or {}
    data = data or {}
    out: dict[str, Any] = {}
    for name, single in rotor_files.SINGLES.items():
        if name in old and same_records(old[name], now[name]):
            if name in data:
                out[name] = data[name]
        else:
            table = _as_written(now[name], data.get(name), single.of(rotor))
            if table:  # a table of defaults only says nothing
                out[name] = table
    for name in KINDS:
        items = data.get(name, [])
        before = old.get(name) or ()
        usable = name in old and len(before) == len(items)
        tables = []
        for i, rec in enumerate(now[name]):
            if usable and i < len(before) and same_records(before[i], rec):
                t = dict(items[i])
                if "fit" in t and src is not None and dest is not None:
                    t["fit"] = _relocate(src / t["fit"], dest.parent)
                tables.append(t)
            else:
                table = _table(name, rec, i, dest)
                if usable and i < len(items) and name != "bearing":
                    table = _as_written(table, items[i], rec)
                tables.append(table)
        if tables:
            out[name] = tables
    return out


def _as_written(table: dict[str, Any], old: dict[str, Any] | None, record: Any
                ) -> dict[str, Any]:
    """``table``, with each key of the file's version of it (``old``) whose value the record
    still holds kept as the file wrote it: an edit of one key leaves the others' spelling
    (``k_rot = [2e5, 2e5]``) and those given at their defaults (``beam = "timoshenko"``)."""
    out = dict(table)
    fields = {f.name: f for f in schema.declared(record)}
    for key, value in (old or {}).items():
        if key not in fields:
            continue
        try:
            same = same_records(schema.held(fields[key], value), getattr(record, key))
        except (TypeError, ValueError):  # not a value of this field any more
            same = False
        if same:
            out[key] = value
    return out


def _relocate(path: Path, folder: Path) -> str:
    try:
        return Path(os.path.relpath(path.resolve(), folder.resolve())).as_posix()
    except ValueError:  # another drive
        return str(path.resolve())


def _item(value: Any) -> Any:
    if isinstance(value, dict):
        t = tomlkit.table()
        for k, v in value.items():
            t[k] = tomlkit.inline_table() if isinstance(v, dict) else _item(v)
            if isinstance(v, dict):
                t[k].update(v)
        return t
    return value


def _aot(items: list[dict[str, Any]]) -> AoT:
    aot = tomlkit.aot()
    for d in items:
        aot.append(_item(d))
    return aot


def _plain(v: Any) -> Any:
    return v.unwrap() if hasattr(v, "unwrap") else v


def _merge(box: Any, new: dict[str, Any]) -> None:
    """Make the tomlkit container ``box`` hold ``new``, touching only what differs."""
    for key in [k for k in box if k not in new]:
        del box[key]
    for key, val in new.items():
        is_aot = isinstance(val, list) and val and all(isinstance(v, dict) for v in val)
        if key in box:
            cur = box[key]
            plain = _plain(cur)
            if plain == val and (type(plain) is type(val) or isinstance(val, list | dict)):
                continue  # unchanged: keep its text (an array of tables split by others too)
            if isinstance(val, dict) and isinstance(cur, dict):
                _merge(cur, val)
                continue
            if is_aot and isinstance(cur, AoT) and len(cur) == len(val):
                for t, v in zip(cur, val, strict=True):
                    _merge(t, v)
                continue
        if is_aot:
            box[key] = _aot(val)
        elif isinstance(val, dict):
            if isinstance(box, tomlkit.TOMLDocument):
                box[key] = _item(val)
            else:  # a table inside a table (a material): inline
                inline = tomlkit.inline_table()
                inline.update(val)
                box[key] = inline
        else:
            box[key] = val


def to_toml(data: dict[str, Any], order: list[str], source: str | None = None) -> str:
    """TOML text of problem tables; with ``source`` (the text they were read from) that text
    updated in place, its comments and layout kept where the tables did not change."""
    ordered = {k: data[k] for k in order if k in data}
    if source is not None and tomllib.loads(source) == ordered:
        return source  # nothing changed (tomlkit regroups arrays of tables split by others)
    doc = tomlkit.parse(source) if source is not None else tomlkit.document()
    _merge(doc, ordered)
    return tomlkit.dumps(doc)
