"""rc.save_problem writes the rotor from its own records: Python-built rotors save, edits
after loading are kept, comments survive, strings are escaped; reloading gives identical
matrices."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

import rotorcas as rc
from rotorcas.problem import dumps
from rotorcas.saving import rotor_records, same_records

PROBLEMS = Path(__file__).resolve().parents[2] / "problems"
PAPER = PROBLEMS / "sarkar2010.toml"


def identical(a: rc.Rotor, b: rc.Rotor) -> None:
    ma, mb = a.model, b.model
    for name in ("M", "K", "C", "G"):
        assert (getattr(ma, name) != getattr(mb, name)).nnz == 0, name
    np.testing.assert_array_equal(ma.offsets, mb.offsets)
    np.testing.assert_array_equal(ma.gravity_load, mb.gravity_load)
    ra, rb = rotor_records(a), rotor_records(b)
    for k in ra:
        if k != "bearing":
            assert same_records(ra[k], rb[k]), k
    assert [(x.x, type(x.model).__name__) for x in a.bearings] == \
        [(x.x, type(x.model).__name__) for x in b.bearings]


def python_rotor() -> rc.Rotor:
    """Every kind of component, with values that do not print short."""
    r = rc.Rotor(material=rc.Material(E=2.0e11 / 3, rho=7800.1, nu=0.29, name="odd\tsteel"),
                 beam="rayleigh", gravity=9.80665)
    r.shaft([0.0, 0.1 / 3, 0.1], diameter=0.02, inner_diameter=0.004,
            material=rc.Material(E=1.1e11, rho=8900.0, nu=0.34, name="bronze"))
    r.coupling(0.1, k_shear=(1e9, 2e9), k_rot=3e6, length=0.04, diameter=0.05)
    r.shaft(np.linspace(0.14, 0.74, 7), diameter=0.021)
    r.disk(0.44, mass=10.0 / 3, Ip=0.1, Id=0.05)
    r.point_mass(0.24, mass=0.5)
    r.support(0.0, "clamped")
    r.spring(0.74, kyy=1e7, kzz=2e7, kyz=1e5, czz=3e3, k_rot=1e3)
    r.bearing(0.34, rc.ShortBearing("pocket", length=0.01, diameter=0.021, clearance=40e-6,
                                    viscosity=0.02, eps_max=0.95))
    r.bearing(0.64, rc.ShortBearing("three-lobe", length=0.01, diameter=0.021,
                                    clearance=40e-6, viscosity=0.02, preload=0.3))
    r.unbalance(0.44, me=1e-4, phase=np.pi / 7)
    r.misalign(0.1, parallel=(1e-4 / 3, -2e-5), angular=(1e-4, 0.0))
    r.damping(alpha=1.0 / 3, beta=1e-6 / 7)
    return r


def test_python_built_rotor_round_trips_exactly(tmp_path):
    r = python_rotor()
    path = rc.save_problem(r, tmp_path / "built.toml")
    again = rc.load_problem(path)
    identical(r, again.rotor)
    for a, b in zip(r.bearings, again.rotor.bearings, strict=True):
        assert a.model == b.model
    # and it solves the same
    a = rc.static(r, 400.0).bearings[0]
    b = rc.static(again.rotor, 400.0).bearings[0]
    assert (a.y, a.z) == (b.y, b.z)


def test_edited_loaded_rotor_keeps_the_edits_and_the_comments(tmp_path):
    prob = rc.load_problem(PAPER)
    prob.rotor.disk(0.3475, mass=2.5, Ip=0.01, Id=0.005)
    prob.rotor.misalign(0.03, parallel=(0.5e-3, 0.1e-3))
    prob.rotor.damping(alpha=1.0, beta=2e-6)
    prob.rotor.gravity = 9.80665
    text = rc.save_problem(prob, tmp_path / "edited.toml").read_text()
    again = rc.load_problem(tmp_path / "edited.toml")
    identical(prob.rotor, again.rotor)
    assert len(again.rotor.disks) == 2
    np.testing.assert_array_equal(again.rotor.misalignments[0].offsets,
                                  [0.5e-3, 0.1e-3, 0.0, 0.0])
    # the file's comments (the assumptions it documents) are kept
    for line in PAPER.read_text().splitlines():
        if line.startswith("#"):
            assert line in text
    assert again.analyses == prob.analyses
    assert again.data["problem"] == prob.data["problem"]
    # the analyses as edited, validated first
    prob.analyses["static"]["speed"] = 800.0
    prob.analyses["modal"] = {"speed": 600.0, "n_modes": 4}
    again = rc.load_problem(rc.save_problem(prob, tmp_path / "edited2.toml"))
    assert again.analyses["static"]["speed"] == 800.0
    assert again.options("modal").n_modes == 4
    prob.analyses["simulate"]["dt"] = 0.0
    with pytest.raises(rc.ModelError, match=r"\[simulate\] key 'dt'"):
        rc.save_problem(prob, tmp_path / "bad.toml")
    assert not (tmp_path / "bad.toml").exists()


def test_unchanged_problem_saves_its_own_text(tmp_path):
    for path in sorted(PROBLEMS.glob("*.toml")):
        prob = rc.load_problem(path)
        assert dumps(prob, tmp_path / path.name) == path.read_text(), path.name


def test_control_characters_survive(tmp_path):
    prob = rc.load_problem(PAPER)
    nasty = 'tab\t nl\n cr\r bell\x07 del\x7f quote" backslash\\ ünï \U0001f600'
    src = PAPER.read_text().replace('name = "mild steel"', 'name = "x"').replace(
        'name = "sarkar2010"', 'name = "s"')
    (tmp_path / "p.toml").write_text(src)
    prob = rc.load_problem(tmp_path / "p.toml")
    prob.rotor.material = rc.Material(E=2.11e11, rho=7810.0, nu=0.3, name=nasty)
    prob.data["problem"]["description"] = nasty
    again = rc.load_problem(rc.save_problem(prob, tmp_path / "q.toml"))
    assert again.rotor.material.name == nasty
    assert again.data["problem"]["description"] == nasty
    identical(prob.rotor, again.rotor)
    r = python_rotor()
    r.material = rc.Material(E=2e11, rho=7800.0, nu=0.3, name=nasty)
    assert rc.load_problem(rc.save_problem(r, tmp_path / "r.toml")).rotor.material.name == nasty


def test_fitted_bearings_save_their_table(tmp_path):
    brg = rc.ShortBearing("cylindrical", length=0.010, diameter=0.020, clearance=30e-6,
                          viscosity=0.03)
    fit = rc.bearings.fit_load_deflection(rc.bearings.ocvirk_table(np.linspace(0.05, 0.95, 30)))
    r = rc.load_problem(PAPER).rotor
    r.bearing_specs = ()
    r.bearing(0.2205, brg.fitted(fit))
    path = rc.save_problem(r, tmp_path / "fitted.toml")
    assert (tmp_path / "fitted_bearing1_fit.csv").exists()
    again = rc.load_problem(path).rotor.bearings[0].model
    assert isinstance(again, rc.bearings.FittedBearing)
    np.testing.assert_array_equal(again.fit.alpha, fit.alpha)
    np.testing.assert_array_equal(again.fit.nu, fit.nu)
    # a loaded problem with a fit file, saved into another folder, still finds the file
    (tmp_path / "a").mkdir()
    (tmp_path / "b").mkdir()
    rc.bearings.ocvirk_table(np.linspace(0.05, 0.95, 30)).to_csv(tmp_path / "a" / "t.csv")
    text = PAPER.read_text().replace("viscosity = 0.03\n", 'viscosity = 0.03\nfit = "t.csv"\n')
    (tmp_path / "a" / "p.toml").write_text(text)
    prob = rc.load_problem(tmp_path / "a" / "p.toml")
    moved = rc.load_problem(rc.save_problem(prob, tmp_path / "b" / "p.toml"))
    np.testing.assert_array_equal(moved.rotor.bearings[0].model.fit.alpha,
                                  prob.rotor.bearings[0].model.fit.alpha)


def test_a_bearing_model_without_a_file_form_is_refused(tmp_path):
    class Film:
        clearance = 1e-4

        def force(self, y, z, ydot, zdot, speed):
            return (0.0, 0.0)

    r = rc.Rotor()
    r.shaft([0.0, 0.5, 1.0], diameter=0.02)
    r.support(0.0, "pinned")
    r.support(1.0, "pinned")
    r.bearing(0.5, Film())
    with pytest.raises(rc.ModelError, match="Film cannot be written"):
        rc.save_problem(r, tmp_path / "x.toml")


@pytest.mark.parametrize("path", sorted(PROBLEMS.glob("*.toml")), ids=lambda p: p.stem)
def test_every_problem_round_trips_after_an_edit(tmp_path, path):
    prob = rc.load_problem(path)
    prob.rotor.damping(alpha=0.5, beta=1e-6)
    prob.rotor.point_mass(prob.rotor.bearings[0].x, mass=0.125)
    prob.rotor.unbalance(prob.rotor.bearings[0].x, me=1e-5, phase=1.0)
    text = rc.save_problem(prob, tmp_path / path.name).read_text()
    again = rc.load_problem(tmp_path / path.name)
    identical(prob.rotor, again.rotor)
    assert again.analyses == prob.analyses
    head = path.read_text().split("\n[", 1)[0]  # the comments before the first table
    assert text.startswith(head)
