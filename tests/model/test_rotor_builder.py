"""The Rotor builder: DOF map, lookups and the errors a user meets."""

from pathlib import Path

import numpy as np
import pytest

import rotorcas as rc


def simple():
    rotor = rc.Rotor()
    rotor.shaft(np.linspace(0.0, 0.6, 7), diameter=0.02)
    return rotor


def test_dof_map_and_lookup():
    rotor = simple()
    rotor.coupling(0.6, k_shear=1e8, k_rot=1e5)
    rotor.shaft([0.64, 0.8], diameter=0.02)
    m = rotor.model
    assert m.n_nodes == 7 + 3 + 2
    assert m.dof(0.64, "z") == 4 * m.node(0.64) + 1
    # the driven shaft's first node, not the coupling's right node at the same station
    assert m.node_kind[m.node(0.64)] == "shaft"
    assert m.node_kind[m.node(0.64) - 1] == "coupling"
    assert m.dof_table[4 * m.node(0.64) + 3] == (m.node(0.64), 0.64, "rot_z")
    assert m.ties.shape == (4, 2)


def test_station_without_node_names_station_and_nearest_nodes():
    rotor = simple()
    with pytest.raises(rc.ModelError, match=r"x=0.33 m.*nearest nodes are at 0.3 and 0.4"):
        rotor.disk(0.33, mass=1.0, Ip=0.0, Id=0.0)
    with pytest.raises(rc.ModelError, match=r"x=0\.35"):
        rotor.model.node(0.35)


def test_station_checked_at_assembly_when_shafts_come_later():
    rotor = rc.Rotor()
    rotor.disk(0.25, mass=1.0, Ip=0.0, Id=0.0)
    rotor.shaft([0.0, 0.2, 0.4], diameter=0.02)
    with pytest.raises(rc.ModelError, match=r"disk at x=0.25 m"):
        _ = rotor.model


@pytest.mark.parametrize(
    "call, match",
    [
        (lambda r: r.shaft([0.0, 0.1], diameter=-0.02), "shaft diameter must be > 0"),
        (lambda r: r.shaft([0.0, 0.1], diameter=0.02, inner_diameter=0.03), "inner_diameter"),
        (lambda r: r.shaft([0.1, 0.0], diameter=0.02), "increase"),
        (lambda r: r.support(0.0, "clamp"), "did you mean 'clamped'"),
        (lambda r: r.spring(0.0, kyyy=1.0), "did you mean 'kyy'"),
        (lambda r: r.spring(0.0, kyy=float("nan")), "spring kyy must be finite"),
        (lambda r: r.disk(0.0, mass=-1.0, Ip=0.0, Id=0.0), "disk mass must be >= 0"),
        (lambda r: r.misalign(0.3, parallel=(1e-3, 0.0)), "no coupling at x=0.3"),
        (lambda r: r.coupling(0.1, k_shear=0.0, k_rot=1.0), "k_shear must be > 0"),
        (lambda r: r.bearing(0.0, object()), "force"),
    ],
)
def test_bad_input(call, match):
    with pytest.raises(rc.ModelError, match=match):
        call(simple())


def test_rotor_options_validated():
    with pytest.raises(rc.ModelError, match="did you mean 'euler'"):
        rc.Rotor(beam="eular")
    with pytest.raises(rc.ModelError, match="nu"):
        rc.Material(E=2e11, rho=7800.0, nu=0.6)


def test_shaft_through_coupling_rejected():
    rotor = rc.Rotor()
    rotor.shaft([0.0, 0.1, 0.3], diameter=0.02)
    rotor.coupling(0.1, k_shear=1e8, k_rot=1e5)
    with pytest.raises(rc.ModelError, match="overlaps the coupling"):
        _ = rotor.model


def test_model_rebuilt_after_edit():
    rotor = simple()
    n0 = rotor.model.n_dofs
    rotor.shaft([0.6, 0.7], diameter=0.02)
    assert rotor.model.n_dofs == n0 + 4


def test_gravity_load_and_rayleigh_damping():
    rotor = simple()
    rotor.disk(0.3, mass=2.0, Ip=0.0, Id=0.0)
    rotor.point_mass(0.5, mass=0.5)
    rotor.damping(alpha=2.0, beta=1e-5)
    m = rotor.model
    shaft_mass = rc.STEEL.rho * np.pi * 0.01**2 * 0.6
    assert -m.gravity_load[1::4].sum() == pytest.approx(9.81 * (shaft_mass + 2.5), rel=1e-12)
    assert m.gravity_load[0::4].sum() == 0.0
    np.testing.assert_allclose((m.C - 2.0 * m.M - 1e-5 * m.K_structure).toarray(), 0.0,
                               atol=1e-12)


def test_bearings_listed_in_axial_order():
    class Film:
        clearance = 1e-4

        def force(self, y, z, ydot, zdot, speed):
            return np.zeros(2)

    rotor = simple()
    a, b = Film(), Film()
    rotor.bearing(0.5, a)
    rotor.bearing(0.1, b)
    assert [(br.x, br.model) for br in rotor.bearings] == [(0.1, b), (0.5, a)]


def test_unsupported_rotor_rejected_before_any_solve():
    rotor = simple()
    rotor.support(0.0, "pinned")  # free to rotate about the pin
    with pytest.raises(rc.ModelError, match="rigid-body mode"):
        rc.static(rotor)


def test_changing_an_option_rebuilds_and_validates():
    rotor = simple()
    rotor.support(0.0, "pinned")
    rotor.support(0.6, "pinned")
    sag = rc.static(rotor).displacement(0.3)[1]
    rotor.gravity = 0.0
    assert rc.static(rotor).displacement(0.3)[1] == 0.0 and sag < 0
    f_steel = rc.modal(rotor, 0.0, n_modes=1).frequencies[0]
    rotor.material = rc.Material(E=rc.STEEL.E / 4, rho=rc.STEEL.rho, nu=0.3)
    assert rc.modal(rotor, 0.0, n_modes=1).frequencies[0] == pytest.approx(f_steel / 2,
                                                                           rel=1e-9)
    with pytest.raises(rc.ModelError, match="did you mean 'euler'"):
        rotor.beam = "eulr"
    assert rotor.beam == "timoshenko"  # a refused value leaves the rotor as it was


def test_component_records_are_immutable():
    rotor = simple()
    rotor.disk(0.3, mass=1.0, Ip=0.0, Id=0.0)
    assert isinstance(rotor.disks, tuple)
    with pytest.raises(AttributeError):
        rotor.disks.append(None)  # type: ignore[attr-defined]


def test_rotor_pickles_without_its_compiled_functions():
    import pickle

    rotor = simple()
    rotor.support(0.0, "pinned")
    rotor.support(0.6, "pinned")
    rotor.bearing(0.3, rc.ShortBearing("cylindrical", length=0.01, diameter=0.02,
                                       clearance=30e-6, viscosity=0.03))
    eq = rc.static(rotor, 300.0)
    copy = pickle.loads(pickle.dumps(rotor))
    np.testing.assert_array_equal(rc.static(copy, 300.0).displacements, eq.displacements)


def _journal(d, kind=rc.ShortBearing):
    return kind("cylindrical", length=0.5 * d, diameter=d, clearance=1.5e-3 * d,
                viscosity=0.03)


def test_a_journal_diameter_unlike_the_shaft_is_refused():
    """The issue's case: a 50 mm bearing on a shaft typed as 50 m (and the reverse, and a
    radius given for the diameter) is refused, naming both diameters, the station, the fix."""
    rotor = rc.Rotor()
    rotor.shaft(np.linspace(0.0, 0.6, 7), diameter=50.0)
    with pytest.raises(rc.ModelError, match=r"bearing at x=0.3 m.*diameter=0.05 m.*50.0 m.*"
                                            r"units"):
        rotor.bearing(0.3, _journal(0.05))
    assert rotor.bearing_specs == ()
    with pytest.raises(rc.ModelError, match="a radius"):
        simple().bearing(0.3, _journal(0.01))
    # the shaft given after the bearing: refused there, the rotor unchanged
    late = rc.Rotor()
    late.bearing(0.3, _journal(0.05))
    with pytest.raises(rc.ModelError, match=r"diameter=0.05 m.*0.5 m"):
        late.shaft(np.linspace(0.0, 0.6, 7), diameter=0.5)
    assert late.shafts == ()
    # records set directly are checked at assembly
    direct = simple()
    direct.bearing_specs = (rc.model.rotor.BearingSpec(0.3, _journal(0.05)),)
    with pytest.raises(rc.ModelError, match="journal diameter"):
        direct.model  # noqa: B018


def test_a_journal_close_to_the_shaft_is_accepted_or_warned():
    import warnings

    with warnings.catch_warnings():
        warnings.simplefilter("error")
        simple().bearing(0.3, _journal(0.0205))  # 2.5 %: a ground journal, silent
        shoulder = simple()
        shoulder.shaft([0.6, 0.8], diameter=0.03)
        shoulder.bearing(0.6, _journal(0.03))  # the larger side of a shoulder
        sleeve = simple()
        sleeve.shaft(np.linspace(0.0, 0.6, 7), diameter=0.03, inner_diameter=0.02)
        sleeve.bearing(0.3, _journal(0.03))  # on the sleeve layer
        table = rc.bearings.TabulatedBearing(_journal(0.02), n_eps=8, n_alpha=12)
        simple().bearing(0.3, table)  # through the table's base
    with pytest.warns(UserWarning, match=r"x=0.3 m.*0.025 m.*0.02 m.*factor 1.25"):
        simple().bearing(0.3, _journal(0.025))  # a stepped journal not modelled: warned
    for d in (0.05, 0.02 / 1.6):
        table = rc.bearings.TabulatedBearing(_journal(d), n_eps=8, n_alpha=12)
        with pytest.raises(rc.ModelError, match="journal diameter"):
            simple().bearing(0.3, table)


def test_print_rotor_and_model_summarise_instead_of_dumping_arrays():
    paper = rc.load_problem(Path(__file__).resolve().parents[2] / "problems"
                            / "sarkar2010.toml").rotor
    text = str(paper)
    assert "bearings: 1 at x = 0.2205 m (ShortBearing cylindrical)" in text
    assert "misalignments: 1 at x = 0.03 m (parallel 1000, 0 um, angular 0, 0 mrad)" in text
    assert "unbalances: 1 at x = 0.4745 m (me = 0.000125 kg m)" in text
    m = repr(paper.model)
    assert m.startswith("Model(11 nodes, 44 DOFs, x = 0-0.5705 m, 1 oil-film bearings")
    assert "array" not in m and len(m) < 200
    assert "ShaftSpec(" in repr(paper)  # repr keeps every field
