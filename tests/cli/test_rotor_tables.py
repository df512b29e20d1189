"""The rotor tables of a problem file are the component records' declared fields (issue 23):
the keys the loader accepts are the fields of the record its builder call keeps (and that
call's keywords), every key has its unit and help for the reference, the range a field
declares is the one the builder refuses values outside of, and every shipped problem, its
rotor written back from the records alone, loads to identical matrices."""

from __future__ import annotations

import dataclasses
import inspect
import re
from pathlib import Path

import numpy as np
import pytest

import rotorcas as rc
from rotorcas.model import files as rotor_files
from rotorcas.model.checks import RANGES
from rotorcas.problem import COMPONENTS, NOTES, SINGLE
from rotorcas.saving import rotor_records
from rotorcas.schema import LIST, declared

PROBLEMS = Path(__file__).resolve().parents[2] / "problems"

# every table, every optional key off its default (x of disk, unbalance and point mass on
# a node; the spring on the free end)
FULL = """\
[problem]
name = "full"
description = "every rotor table"

[rotor]
beam = "rayleigh"
gravity = 9.80665

[material]
E = 2.0e11
rho = 7800.0
nu = 0.29
name = "steel"

[[shaft]]
stations = [0.0, 0.05, 0.1]
diameter = 0.02
inner_diameter = 0.004
material = {E = 1.1e11, rho = 8900.0, nu = 0.34, name = "bronze"}

[[coupling]]
x = 0.1
k_shear = [1e9, 2e9]
k_rot = 3e6
length = 0.03
diameter = 0.05
inner_diameter = 0.01
material = {E = 2.1e11, rho = 7850.0}

[[shaft]]
stations = [0.13, 0.33, 0.53, 0.73]
diameter = 0.02

[[disk]]
x = 0.33
mass = 3.0
Ip = 0.02
Id = 0.01

[[point_mass]]
x = 0.13
mass = 0.4

[[support]]
x = 0.0
kind = "clamped"

[[spring]]
x = 0.73
kyy = 1e7
kyz = -1e5
kzy = 2e5
kzz = 2e7
cyy = 100.0
cyz = -5.0
czy = 6.0
czz = 300.0
k_rot = 1e3
c_rot = 0.5

[[bearing]]
x = 0.53
kind = "cylindrical"
length = 0.01
diameter = 0.02
clearance = 40e-6
viscosity = 0.02

[[unbalance]]
x = 0.33
me = 1e-4
phase = -0.5

[[misalignment]]
x = 0.1
parallel = [1e-4, -2e-5]
angular = [0.0, 1e-4]

[damping]
alpha = 0.5
beta = 1e-6
"""


def _full(tmp_path, old: str = "", new: str = "") -> Path:
    assert old in FULL
    path = tmp_path / "full.toml"
    path.write_text(FULL.replace(old, new, 1))
    return path


def identical(a: rc.Rotor, b: rc.Rotor) -> None:
    ma, mb = a.model, b.model
    for name in ("M", "K", "C", "G"):
        assert (getattr(ma, name) != getattr(mb, name)).nnz == 0, name
    np.testing.assert_array_equal(ma.offsets, mb.offsets)
    np.testing.assert_array_equal(ma.gravity_load, mb.gravity_load)
    assert rotor_records(a) == rotor_records(b)


def test_every_component_table_takes_the_fields_of_its_record_and_builder():
    assert set(COMPONENTS) == {*rotor_files.COMPONENTS, "bearing"}
    for name, comp in rotor_files.COMPONENTS.items():
        fields = dataclasses.fields(comp.record)
        angles = [f"{f.name}_deg" for f in fields if f.metadata.get("unit") == "rad"]
        assert list(COMPONENTS[name]) == [f.name for f in fields] + angles, name
        assert {k for k, (_, req) in COMPONENTS[name].items() if req} == \
            {f.name for f in fields if f.default is dataclasses.MISSING}, name
        # the builder call the table replays takes exactly these keywords
        params = inspect.signature(getattr(rc.Rotor, comp.method)).parameters
        named = [p for p in params if p != "self" and params[p].kind != params[p].VAR_KEYWORD]
        if name == "spring":  # x, then the coefficients as **keywords
            assert named == ["x"]
        else:
            assert named == [f.name for f in fields], name
        # and the builder keeps its calls in the declared attribute
        assert comp.attribute in {f.name for f in dataclasses.fields(rc.Rotor)}
    assert SINGLE["material"] == {"E": ("number", True), "rho": ("number", True),
                                  "nu": ("number", False), "name": ("string", False)}
    assert list(SINGLE["material"]) == [f.name for f in dataclasses.fields(rc.Material)]
    assert list(SINGLE["damping"]) == [p for p in inspect.signature(rc.Rotor.damping).parameters
                                       if p != "self"]
    assert list(SINGLE["rotor"]) == ["beam", "gravity"]
    assert rotor_files.SUBTABLES == {"shaft": {"material": rc.Material},
                                     "coupling": {"material": rc.Material}}


def _accepted(tmp_path, label: str) -> list[str]:
    """The keys the loader lists as accepted for the table written ``label``."""
    path = _full(tmp_path, label + "\n", label + "\nbogus_key = 1\n")
    with pytest.raises(rc.ModelError, match="is not a known key") as err:
        rc.load_problem(path)
    return str(err.value).split("; accepted: ", 1)[1].split(", ")


@pytest.mark.parametrize("name", [*SINGLE, *COMPONENTS])
def test_the_loader_accepts_exactly_the_declared_keys(tmp_path, name):
    label = f"[[{name}]]" if name in COMPONENTS else f"[{name}]"
    schema = {**SINGLE, **COMPONENTS}[name]
    assert _accepted(tmp_path, label) == list(schema)
    if name in COMPONENTS and name != "bearing":
        fields = dataclasses.fields(rotor_files.COMPONENTS[name].record)
        assert _accepted(tmp_path, label) == [f.name for f in fields] + [
            f"{f.name}_deg" for f in fields if f.metadata.get("unit") == "rad"]
    # each required key, left out, is missing
    for key, (_, required) in schema.items():
        if not required:
            continue
        block = FULL.split(label + "\n", 1)[1].split("\n\n", 1)[0]
        line = next(x for x in block.splitlines() if x.startswith(f"{key} ="))
        path = _full(tmp_path, label + "\n" + block, label + "\n" + block.replace(line, ""))
        with pytest.raises(rc.ModelError, match=re.escape(f"key '{key}': is missing")):
            rc.load_problem(path)


def test_every_key_has_its_unit_and_help():
    for group in (SINGLE, COMPONENTS):
        for name, schema in group.items():
            assert set(NOTES[name]) == set(schema), name
            for key, (unit, text) in NOTES[name].items():
                assert text, (name, key)
    for name, cls in [*((n, c.record) for n, c in rotor_files.COMPONENTS.items()),
                      *((n, s.record) for n, s in rotor_files.SINGLES.items())]:
        for f in declared(cls):
            rng = f.metadata["range"]
            if rng is not None:  # a ranged field's unit is its range's
                assert f.metadata["unit"] == rng[2] and rng in RANGES.values(), (name, f.name)
                assert _shown(rng) in NOTES[name][f.name][1], (name, f.name)
    assert NOTES["shaft"]["diameter"] == ("m", "outer diameter; range [1e-06, 100] m")
    assert NOTES["spring"]["cyz"][0] == "N s/m" and NOTES["coupling"]["k_rot"][0] == "N m/rad"
    assert NOTES["unbalance"]["me"][0] == "kg m" and NOTES["damping"]["alpha"][0] == "1/s"


def _shown(rng: tuple[float, float, str]) -> str:
    """What the builder's messages and the notes both say of a range (from 0, a signed one
    reads [-hi, hi] in the notes)."""
    lo, hi, unit = rng
    return f"[{lo:g}, {hi:g}] {unit}" if lo > 0 else f", {hi:g}] {unit}"


def _ranged() -> list[tuple[str, str, tuple[float, float, str]]]:
    out = []
    for name, cls in [*((n, c.record) for n, c in rotor_files.COMPONENTS.items()),
                      *((n, s.record) for n, s in rotor_files.SINGLES.items())]:
        out += [(name, f.name, f.metadata["range"]) for f in declared(cls)
                if f.metadata["range"] is not None]
    return out


@pytest.mark.parametrize(("name", "key", "rng"), _ranged(), ids=lambda v: str(v)[:20])
def test_the_declared_range_is_what_the_builder_refuses(tmp_path, name, key, rng):
    """Each declared range, crossed through a file at either end, stops the load naming that
    range: the documentation's range is the builder's."""
    label = f"[[{name}]]" if name in COMPONENTS else f"[{name}]"
    block = FULL.split(label + "\n", 1)[1].split("\n\n", 1)[0]
    line = next(x for x in block.splitlines() if x.startswith(f"{key} ="))
    lo, hi, _ = rng
    shown = _shown(rng)
    bad = [10.0 * hi] + ([0.1 * lo] if lo > 0 else [])
    for value in bad:
        kind = COMPONENTS.get(name, SINGLE.get(name))[key][0]
        if kind == LIST:  # the last entry (shaft stations increase)
            old = line.split("=", 1)[1].strip().strip("[]").split(",")
            text = "[" + ", ".join([*old[:-1], repr(value)]) + "]"
        else:
            text = repr(value)
        path = _full(tmp_path, label + "\n" + block,
                     label + "\n" + block.replace(line, f"{key} = {text}"))
        with pytest.raises(rc.ModelError, match=re.escape(shown)):
            rc.load_problem(path)


def test_a_file_with_every_table_round_trips(tmp_path):
    prob = rc.load_problem(_full(tmp_path))
    # what the file says is what the rotor holds, defaults filled in by the declarations
    assert prob.rotor.couplings[0].k_rot == (3e6, 3e6)
    assert prob.rotor.couplings[0].material == rc.Material(E=2.1e11, rho=7850.0)
    assert prob.rotor.material.nu == 0.29 and prob.rotor.rayleigh == (0.5, 1e-6)
    again = rc.load_problem(rc.save_problem(prob.rotor, tmp_path / "out.toml"))
    identical(prob.rotor, again.rotor)
    assert again.rotor.bearings[0].model == prob.rotor.bearings[0].model
    # the writer's tables are the file's, keys at their defaults left out
    data = again.data
    assert data["coupling"][0]["k_rot"] == 3e6 and data["coupling"][0]["k_shear"] == [1e9, 2e9]
    assert data["coupling"][0]["material"] == {"E": 2.1e11, "rho": 7850.0}
    for name in rotor_files.COMPONENTS:
        assert data[name] == prob.data[name], name


def test_material_nu_may_be_left_out(tmp_path):
    """Material's own default; files that give nu load as before."""
    path = _full(tmp_path, "nu = 0.29\n", "")
    assert rc.load_problem(path).rotor.material == rc.Material(2.0e11, 7800.0, name="steel")


@pytest.mark.parametrize("path", sorted(PROBLEMS.glob("*.toml")), ids=lambda p: p.stem)
def test_every_shipped_problem_round_trips_through_the_writer(tmp_path, path):
    """Every table written from the rotor's records (none kept from the file's text)."""
    prob = rc.load_problem(path)
    again = rc.load_problem(rc.save_problem(prob.rotor, tmp_path / path.name))
    identical(prob.rotor, again.rotor)
    for a, b in zip(prob.rotor.bearings, again.rotor.bearings, strict=True):
        assert type(a.model) is type(b.model)
        if not isinstance(a.model, rc.bearings.FittedBearing):
            assert a.model == b.model
    # and as a problem whose record snapshot is lost: its analyses and comments kept
    fresh = dataclasses.replace(prob, records=None)
    (tmp_path / "again").mkdir()
    text = rc.save_problem(fresh, tmp_path / "again" / path.name).read_text()
    moved = rc.load_problem(tmp_path / "again" / path.name)
    identical(prob.rotor, moved.rotor)
    assert moved.analyses == prob.analyses
    assert text.startswith(path.read_text().split("\n[", 1)[0])


def test_an_edited_table_keeps_the_keys_its_file_gave_at_their_defaults(tmp_path):
    """Only what changed is rewritten: `beam = "timoshenko"` and a coupling's `length =
    0.04` (both the defaults) stay when gravity and the coupling's stiffness are edited."""
    prob = rc.load_problem(PROBLEMS / "misaligned_line.toml")
    assert prob.data["rotor"] == {"beam": "timoshenko"}
    assert prob.data["coupling"][0]["length"] == 0.04  # CouplingSpec's default
    prob.rotor.gravity = 9.80665
    first = prob.rotor.couplings[0]
    prob.rotor.couplings = (dataclasses.replace(first, k_shear=(4e8, 4e8)),
                            *prob.rotor.couplings[1:])
    again = rc.load_problem(rc.save_problem(prob, tmp_path / "edited.toml"))
    identical(prob.rotor, again.rotor)
    assert again.data["rotor"] == {"beam": "timoshenko", "gravity": 9.80665}
    assert again.data["coupling"][0] == {**prob.data["coupling"][0], "k_shear": 4e8}
    # a key edited to its default goes (the file said otherwise)
    prob.rotor.couplings = (dataclasses.replace(first, diameter=0.06),
                            *prob.rotor.couplings[1:])
    again = rc.load_problem(rc.save_problem(prob, tmp_path / "edited2.toml"))
    assert "diameter" not in again.data["coupling"][0]
    assert again.rotor.couplings[0].diameter == 0.06
    identical(prob.rotor, again.rotor)


@pytest.mark.parametrize("table, key, rad", [
    ("unbalance", "phase", "0.5235987755982988"),
    ("misalignment", "angular", "[0.0, -0.0017453292519943296]"),
])
def test_an_angle_may_be_given_in_degrees(tmp_path, table, key, rad):
    """Every angle of a table (unit rad) also takes ``<key>_deg``, as probes take
    ``angle_deg``; the two spellings load the same rotor, and both at once are refused."""
    deg = "30.0" if key == "phase" else "[0.0, -0.1]"
    text = (PROBLEMS / "sarkar2010.toml").read_text()
    head, rest = text.split(f"[[{table}]]\n", 1)
    block, tail = rest.split("\n\n", 1) if "\n\n" in rest else (rest, "")
    lines = [ln for ln in block.splitlines() if not ln.startswith(f"{key} =")]

    def write(extra: str, stem: str) -> Path:
        p = tmp_path / f"{stem}.toml"
        p.write_text(head + f"[[{table}]]\n" + "\n".join([*lines, extra]) + "\n\n" + tail)
        return p

    in_rad = rc.load_problem(write(f"{key} = {rad}", "rad")).rotor
    in_deg = rc.load_problem(write(f"{key}_deg = {deg}", "deg")).rotor
    assert in_rad == in_deg
    assert NOTES[table][f"{key}_deg"][0] == "deg"
    both = write(f"{key} = {rad}\n{key}_deg = {deg}", "both")
    with pytest.raises(rc.ModelError, match=rf"give {key} \(rad\) or {key}_deg \(deg\), not "
                                            "both"):
        rc.load_problem(both)
