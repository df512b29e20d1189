"""Every root from one decomposition when the direct form would give none to the merge: the
same roots, vectors and bounds, to the bit, as the two-form computation it replaces."""

from pathlib import Path

import numpy as np
import pytest

import rotorcas as rc
from rotorcas.eigen import roots as rt
from rotorcas.eigen.modes import STABILITY_TOL, linear_system

ROOT = Path(__file__).resolve().parents[2]


def _cases():
    # (name, rotor from the helpers fixture, speed, skipped)
    yield "ross 6", lambda h: h.rotorcas_rotor(h.spec(6)), 500.0, True
    yield "ross 24", lambda h: h.rotorcas_rotor(h.spec(24)), 700.0, True
    yield "stiff light part", lambda h: h.cross_coupled(1e5, stiff=True), 0.0, True
    yield "films", lambda h: rc.load_problem(ROOT / "problems" / "jeffcott.toml").rotor, 800.0, \
        True
    # a whirl at 3e-3 rad/s: the direct form's bound is the smaller for the stiffest roots
    yield "soft spring", lambda h: h.cross_coupled(1e-5, stiff=False, k=1e-4, c=1e-4), 0.0, False


@pytest.mark.parametrize("name, make, speed, skipped", list(_cases()),
                         ids=[c[0] for c in _cases()])
def test_one_decomposition_gives_the_two_form_roots(name, make, speed, skipped, helpers):
    _, M, D, K, _ = linear_system(make(helpers), speed)
    inverse = rt.inverse_form(M, D, K)
    A, bound = rt.first_order_matrix(M, D, K)
    assert rt.inverse_everywhere(inverse, A, bound) is skipped
    # the cheap sufficient test (a lower bound of ||A||) decides the same in these cases
    assert rt.surely_inverse_only(M, D, K, inverse) is skipped
    # the two-form computations solve_all did before (need: direct eigenvalues alone);
    # with ``need`` from VALUES_FROM DOFs see the next test
    cases = [(None, True)] + [(4, False)] * (M.shape[0] < rt.VALUES_FROM or not skipped)
    for need, vectors in cases:
        ref = rt.merge_forms(rt.direct_form(M, D, K, vectors=vectors), rt.inverse_form(M, D, K))
        got = rt.solve_all(M, D, K, 0, need)
        for a, b in zip(got, ref, strict=True):
            np.testing.assert_array_equal(a, b)


def _isotropic(n_elements):
    """An isotropic damped rotor at rest: every root double (the two planes)."""
    r = rc.Rotor(beam="timoshenko")
    r.shaft(np.linspace(0.0, 1.2, n_elements + 1), diameter=0.05)
    r.disk(0.4, mass=20.0, Ip=0.3, Id=0.15)
    r.spring(0.0, kyy=1e7, kzz=1e7, cyy=1e3, czz=1e3)
    r.spring(1.2, kyy=1e7, kzz=1e7, cyy=1e3, czz=1e3)
    return r


@pytest.mark.parametrize("name, make, speed", [
    ("ross 24", lambda h: h.rotorcas_rotor(h.spec(24)), 700.0),
    ("ross 48", lambda h: h.rotorcas_rotor(h.spec(48)), 0.0),
    ("double roots", lambda h: _isotropic(24), 0.0)], ids=["ross 24", "ross 48", "double roots"])
def test_eigenvalues_alone_with_vectors_by_inverse_iteration(name, make, speed, helpers):
    """From VALUES_FROM DOFs the needed vectors come from inverse iteration after an
    eigenvalues-only decomposition: against the decomposition with vectors, the same roots
    (to 1e-11), bounds, verdict and vectors (|v^H v_ref| = 1 to 1e-10); with double roots
    (which inverse iteration cannot separate) the full decomposition itself."""
    _, M, D, K, _ = linear_system(make(helpers), speed)
    assert M.shape[0] >= rt.VALUES_FROM
    need = 16
    ref = rt.solve_all(M, D, K, 0)
    got = rt.solve_all(M, D, K, 0, need)
    # the two LAPACK paths (eigenvalues alone, eigenvalues with vectors) round differently,
    # and on the largest roots of these stiff models by how much depends on the BLAS threads
    # (7e-11 relative with two): every root agrees within its own round-off bound, and to
    # 1e-9 relative
    assert np.all(np.abs(got[0] - ref[0]) <= ref[2])
    np.testing.assert_allclose(got[0], ref[0], rtol=1e-9)
    np.testing.assert_allclose(got[2], ref[2], rtol=1e-10)
    ok = ref[0].real <= STABILITY_TOL * np.abs(ref[0]) + ref[2]
    assert np.array_equal(got[0].real <= STABILITY_TOL * np.abs(got[0]) + got[2], ok)
    lam, vec = rt.oscillatory(got[0], got[1])
    lam_r, vec_r = rt.oscillatory(ref[0], ref[1])
    np.testing.assert_allclose(lam[:need], lam_r[:need], rtol=1e-11)
    dot = np.abs(np.sum(np.conj(vec[:, :need]) * vec_r[:, :need], axis=0)) / (
        np.linalg.norm(vec[:, :need], axis=0) * np.linalg.norm(vec_r[:, :need], axis=0))
    np.testing.assert_allclose(dot, 1.0, rtol=0, atol=1e-10)
    if name == "double roots":
        np.testing.assert_array_equal(got[1], ref[1])
    else:
        assert np.isnan(vec[:, need:]).all()


@pytest.mark.parametrize("speed", [0.0, 500.0, 1000.0])
def test_arnoldi_lowest_modes_agree_with_the_dense_decomposition(speed, helpers):
    """From SPARSE_FROM DOFs modal(n_modes=k) takes the lowest modes from Arnoldi on the
    inverse form: the dense decomposition's roots to 1e-11 and their vectors."""
    _, M, D, K, _ = linear_system(helpers.rotorcas_rotor(helpers.spec(48)), speed)
    got = rt.solve_sparse(M, D, K, 16)
    lam, vec = rt.oscillatory(*rt.solve_all(M, D, K, 0)[:2])
    np.testing.assert_allclose(got[0][:16], lam[:16], rtol=1e-11)
    dot = np.abs(np.sum(np.conj(got[1][:, :16]) * vec[:, :16], axis=0)) / (
        np.linalg.norm(got[1][:, :16], axis=0) * np.linalg.norm(vec[:, :16], axis=0))
    np.testing.assert_allclose(dot, 1.0, rtol=0, atol=1e-12)
