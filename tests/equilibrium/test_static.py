"""Static equilibrium: misalignment multipliers against beam theory, Ipopt against Newton,
oil-film journals against the single-bearing equilibrium."""

from pathlib import Path

import numpy as np
import pytest

import rotorcas as rc
from rotorcas.problem import load_problem

PROBLEMS = Path(__file__).resolve().parents[2] / "problems"
E = 2.11e11
D = 0.02
EI = E * np.pi * D**4 / 64


def misaligned_line(parallel=(0.0, 0.0), angular=(0.0, 0.0), gravity=0.0):
    """Clamped at 0, pinned at L = 1 m; a coupling at a = 0.3-0.34 m whose hubs are the shaft
    itself and whose springs are stiff: one continuous clamped-pinned beam with the tie's
    offset as a dislocation."""
    r = rc.Rotor(material=rc.Material(E=E, rho=7810.0, nu=0.3), beam="euler", gravity=gravity)
    r.shaft(np.linspace(0.0, 0.3, 7), diameter=D)
    r.coupling(0.3, k_shear=1e12, k_rot=1e10, length=0.04, diameter=D)
    r.shaft(np.linspace(0.34, 1.0, 12), diameter=D)
    r.support(0.0, "clamped")
    r.support(1.0, "pinned")
    if any(parallel) or any(angular):
        r.misalign(0.3, parallel=parallel, angular=angular)
    return r


def pin_reaction(shift, L=1.0):
    """Clamped at 0, pinned at L, the part beyond the tie rigidly displaced so that its end
    would sit at ``shift``: the pin pulls it back, shift + R L^3 / (3 EI) = 0."""
    return -3 * EI * shift / L**3


@pytest.mark.parametrize("v, beta", [(1e-3, 0.0), (0.0, 2e-3), (1e-3, 2e-3)])
def test_tie_multiplier_equals_beam_theory(v, beta):
    """Parallel v and angular beta (about Z) at the coupling: the driven part is shifted by
    -v and turned by -beta, so its far end would sit at -v - beta (L - x_tie)."""
    eq = rc.static(misaligned_line(parallel=(v, 0.0), angular=(0.0, beta)))
    R = pin_reaction(-v - beta * (1.0 - 0.34))
    assert eq.reactions[1].force[0] == pytest.approx(R, rel=1e-6)  # the pin pushes back
    assert eq.reactions[0].force[0] == pytest.approx(-R, rel=1e-6)  # the clamp balances it
    # the tie passes the shear and the moment R (L - x_tie) to the driven part: F_ma on the
    # driven first node is +lambda, on the coupling node -lambda (eq. 22)
    lam_y, lam_rz = eq.multipliers[0], eq.multipliers[3]
    assert lam_y == pytest.approx(-R, rel=1e-6)
    assert lam_rz == pytest.approx(-R * (1.0 - 0.34), rel=1e-6)
    m = eq.model
    Fma = eq.misalignment_forces
    assert Fma[m.ties[0, 0]] == pytest.approx(-lam_y) and Fma[m.ties[0, 1]] == pytest.approx(lam_y)


def test_superposition_in_both_planes():
    cases = {"p": dict(parallel=(1e-3, -5e-4)), "a": dict(angular=(1e-3, 2e-3)),
             "pa": dict(parallel=(1e-3, -5e-4), angular=(1e-3, 2e-3))}
    sols = {k: rc.static(misaligned_line(**v)) for k, v in cases.items()}
    # the stiff coupling springs (1e12 N/m) condition the KKT system to ~1e9
    D = {k: sol.displacements for k, sol in sols.items()}
    np.testing.assert_allclose(D["pa"], D["p"] + D["a"], rtol=1e-7,
                               atol=1e-8 * np.abs(D["pa"]).max())
    np.testing.assert_allclose(sols["pa"].multipliers, sols["p"].multipliers
                               + sols["a"].multipliers, rtol=1e-7, atol=1e-6)
    # Z plane: rot_y = -dz/dx, so an angular offset rot_y turns the driven part upwards:
    # its far end would sit at -v_z + rot_y (L - x_tie)
    R_z = pin_reaction(5e-4 + 1e-3 * (1.0 - 0.34))
    assert sols["pa"].reactions[1].force[1] == pytest.approx(R_z, rel=1e-6)
    assert sols["pa"].multipliers[1] == pytest.approx(-R_z, rel=1e-6)


def test_linear_ipopt_multipliers_equal_kkt():
    r = rc.Rotor(gravity=9.81)
    r.shaft(np.linspace(0.0, 0.3, 7), diameter=D)
    r.coupling(0.3, k_shear=1e9, k_rot=1e6)
    r.shaft(np.linspace(0.34, 1.0, 12), diameter=D)
    r.support(0.0, "clamped")
    r.support(1.0, "pinned")
    r.spring(0.64, kyy=1e6, kzz=2e6)
    r.disk(0.82, mass=5.0, Ip=0.02, Id=0.01)
    r.misalign(0.3, parallel=(1e-3, 2e-4), angular=(-1e-3, 5e-4))
    kkt = rc.static(r, method="newton")
    ipo = rc.static(r, method="ipopt")
    assert kkt.status == "direct KKT solve"
    np.testing.assert_allclose(ipo.multipliers, kkt.multipliers, rtol=1e-8)
    # Both solve the KKT system [[K, A^T], [A, 0]] of this linear problem; its condition
    # number with the rows and columns equilibrated (scaled by 1/sqrt|diag|, which removes
    # the mixed units of translations and rotations, as the factorisations effectively do)
    # is about 5e5, so each solution carries a round-off of kappa eps max|D| (2e-13 m here,
    # against 2e-14 and 6e-14 measured on two machines); a real error of 1e-6 relative
    # (2e-9 m) is 1e4 times larger.
    m = r.model
    A = m.constraint_matrix
    A = A.toarray() if hasattr(A, "toarray") else np.asarray(A)
    KKT = np.block([[m.K.toarray(), A.T], [A, np.zeros((A.shape[0], A.shape[0]))]])
    sc = 1.0 / np.sqrt(np.maximum(np.abs(np.diag(KKT)), 1.0))
    kappa = np.linalg.cond(KKT * sc[:, None] * sc[None, :])
    atol = kappa * np.finfo(float).eps * np.abs(kkt.displacements).max()
    np.testing.assert_allclose(ipo.displacements, kkt.displacements, rtol=1e-8, atol=atol)
    for a, b in zip(ipo.reactions, kkt.reactions, strict=True):
        np.testing.assert_allclose(a.force, b.force, rtol=1e-8)
        np.testing.assert_allclose(a.moment, b.moment, rtol=1e-8, atol=1e-10)


def short_bearing(**kw):
    return rc.ShortBearing("cylindrical", length=0.010, diameter=0.020, clearance=30e-6,
                           viscosity=kw.pop("viscosity", 0.03), **kw)


def test_determinate_journal_equals_single_bearing_equilibrium():
    r = rc.Rotor(beam="euler")
    r.shaft(np.linspace(0, 0.6, 13), diameter=0.02)
    r.disk(0.45, mass=10.0, Ip=0.1, Id=0.05)
    brg = short_bearing()
    r.bearing(0.0, brg)
    r.support(0.6, "pinned")
    W = 10 * 9.81 * 0.15 / 0.6 + rc.STEEL.rho * np.pi * 1e-4 * 0.6 * 9.81 / 2
    ref = brg.equilibrium(load=(0.0, -W), speed=500.0)
    for method in ("newton", "ipopt"):
        b = rc.static(r, speed=500.0, method=method).bearings[0]
        np.testing.assert_allclose([b.y, b.z], [ref.y, ref.z], rtol=1e-10)
        assert b.F_J0 == pytest.approx(W, rel=1e-10)
        assert b.attitude == pytest.approx(ref.attitude, rel=1e-9)


def assert_same(a, b, rtol=1e-8):
    np.testing.assert_allclose(a.displacements, b.displacements, rtol=rtol,
                               atol=rtol * np.abs(a.displacements).max())
    if a.multipliers.size:
        np.testing.assert_allclose(a.multipliers, b.multipliers, rtol=rtol,
                                   atol=rtol * np.abs(a.multipliers).max())
    for ra, rb in zip(a.reactions, b.reactions, strict=True):
        np.testing.assert_allclose(ra.force, rb.force, rtol=rtol, atol=rtol * 1e3)
    for ba, bb in zip(a.bearings, b.bearings, strict=True):
        for name in ("y", "z", "eccentricity", "theta", "F_J0", "attitude", "gamma0"):
            assert getattr(ba, name) == pytest.approx(getattr(bb, name), rel=rtol), name
        np.testing.assert_allclose(ba.K, bb.K, rtol=rtol)
        np.testing.assert_allclose(ba.C, bb.C, rtol=rtol)
        np.testing.assert_allclose(ba.quadratic.tensor(), bb.quadratic.tensor(), rtol=rtol,
                                   atol=rtol * np.abs(ba.quadratic.tensor()).max())


def test_paper_example_ipopt_equals_newton_and_matches_the_paper():
    rotor = load_problem(PROBLEMS / "sarkar2010.toml").rotor
    nw = rc.static(rotor, speed=500.0, method="newton")
    ip = rc.static(rotor, speed=500.0, method="ipopt")
    assert_same(nw, ip)
    b = nw.bearings[0]
    assert b.F_J0 == pytest.approx(1312.0, rel=5e-4)
    assert np.degrees(b.theta) == pytest.approx(2.0, abs=0.01)
    assert b.eccentricity == pytest.approx(0.828, abs=1e-3)
    # the film force pushes the journal back towards +Y: the driven shaft starts 1 mm lower
    assert b.y < 0 and b.force[0] > 0


def three_support_rotor(viscosity=0.03, rigid=False):
    r = rc.Rotor(beam="timoshenko")
    r.shaft(np.linspace(0.0, 0.8, 17), diameter=0.025)
    r.disk(0.2, mass=6.0, Ip=0.03, Id=0.015)
    r.disk(0.6, mass=8.0, Ip=0.04, Id=0.02)
    if rigid:
        r.support(0.0, "pinned")
        r.support(0.8, "pinned")
    else:
        r.bearing(0.0, short_bearing(viscosity=viscosity))
        r.bearing(0.8, short_bearing(viscosity=viscosity))
    r.spring(0.4, kyy=2e6, kzz=2e6)
    return r


def test_three_supports_ipopt_equals_newton():
    r = three_support_rotor()
    assert_same(rc.static(r, 400.0, "newton"), rc.static(r, 400.0, "ipopt"))


def test_stiff_film_limit_is_the_rigid_support_solution():
    """As the films stiffen (viscosity up), the journals go to their centres like eps ~ 1/eta
    and the load sharing of the indeterminate rotor goes to that on rigid supports."""
    ref = np.array([r.force for r in rc.static(three_support_rotor(rigid=True)).reactions])
    eps, err = [], []
    for eta in (0.3, 3.0, 30.0):
        sol = rc.static(three_support_rotor(viscosity=eta), 400.0)
        eps.append([b.eccentricity for b in sol.bearings])
        err.append(np.abs(np.array([b.force for b in sol.bearings]) - ref).max()
                   / np.abs(ref).max())
    eps = np.array(eps)
    np.testing.assert_allclose(eps[:-1] / eps[1:], 10.0, rtol=0.02)
    assert err[-1] < 1e-4
    assert err[0] / err[1] > 9 and err[1] / err[2] > 9


@pytest.mark.parametrize("method", ["newton", "ipopt"])
def test_cold_start_reaches_high_eccentricity(method):
    rotor = load_problem(PROBLEMS / "sarkar2010.toml").rotor
    b = rc.static(rotor, speed=40.0, method=method).bearings[0]  # slow: a thin film
    assert 0.945 < b.eccentricity < 0.98


def test_misalignment_pushes_the_journal():
    rotor = load_problem(PROBLEMS / "sarkar2010.toml").rotor
    pos = {}
    for v in (0.5e-3, 1e-3):
        rotor.misalign(0.03, parallel=(v, 0.0))
        pos[v] = rc.static(rotor, 500.0).bearings[0]
    assert pos[1e-3].y < pos[0.5e-3].y < 0  # driven shaft pushed to -Y, journal follows
    rotor.misalign(0.03, parallel=(0.0, 1e-3))  # now the driven shaft starts 1 mm lower
    b = rc.static(rotor, 500.0).bearings[0]
    assert b.z < pos[1e-3].z and abs(b.force[1]) > 1000.0


def test_overload_names_bearing_load_and_speed():
    rotor = load_problem(PROBLEMS / "sarkar2010.toml").rotor
    expected = r"x=0.2205 m.*load of 1[23]\d\d N at speed 2 rad/s.*eps_max"
    for method in ("newton", "ipopt"):
        with pytest.raises(rc.ConvergenceError, match=expected):
            rc.static(rotor, speed=2.0, method=method)


def test_rotor_on_one_bearing_is_unsupported():
    r = rc.Rotor()
    r.shaft(np.linspace(0, 0.5, 6), diameter=0.02)
    r.bearing(0.0, short_bearing())
    with pytest.raises(rc.ModelError, match="rigid-body mode"):
        rc.static(r, speed=500.0)


def test_speed_required_with_films():
    with pytest.raises(rc.ModelError, match="speed"):
        rc.static(three_support_rotor(), speed=0.0)


def test_D_is_the_old_name_of_displacements():
    # D is the damping matrix of a DynamicSystem; the static one is `displacements`
    r = rc.Rotor()
    r.shaft(np.linspace(0.0, 1.0, 5), diameter=D)
    r.support(0.0, "pinned")
    r.support(1.0, "pinned")
    eq = rc.static(r)
    with pytest.warns(DeprecationWarning, match="displacements"):
        old = eq.D
    assert old is eq.displacements
    np.testing.assert_array_equal(eq.displacement(0.5), eq.displacements[8:12])


def test_a_rotor_with_films_needs_a_speed_and_one_without_does_not():
    paper = load_problem(PROBLEMS / "sarkar2010.toml").rotor
    with pytest.raises(rc.ModelError, match=r"needs the spin speed .* rc\.static\(rotor, "
                                            r"speed=500\.0\)"):
        rc.static(paper)
    np.testing.assert_array_equal(rc.static(paper, 500.0).displacements,
                                  rc.static(paper, speed=500.0).displacements)
    rigid = rc.Rotor()
    rigid.shaft(np.linspace(0.0, 1.0, 5), diameter=0.02)
    rigid.support(0.0, "pinned")
    rigid.support(1.0, "pinned")
    eq = rc.static(rigid)  # no film: the equilibrium does not depend on the speed
    assert eq.speed == 0.0
    np.testing.assert_array_equal(eq.displacements, rc.static(rigid, 300.0).displacements)
    # the orbit takes its speed from the equilibrium it is given
    orb = rc.periodic_orbit(paper, equilibrium=rc.static(paper, 500.0), floquet=False)
    assert orb.speed == 500.0
