"""The Campbell refinement's one-decomposition modes agree with rc.modal's."""

import numpy as np
import pytest

import rotorcas as rc
from rotorcas.eigen.modes import lowest_modes


@pytest.mark.parametrize("speed", [0.0, 400.0, 1000.0])
def test_lowest_modes_agree_with_modal(speed, helpers):
    # 100 reduced DOFs, gyroscopic, cross-coupled bearings
    rotor = helpers.rotorcas_rotor(helpers.spec(24))
    ref = rc.modal(rotor, speed, n_modes=12)
    got = lowest_modes(rotor, speed, 12)
    assert got.all_eigenvalues is None and got.stable is None
    np.testing.assert_allclose(got.eigenvalues, ref.eigenvalues, rtol=1e-10)
    np.testing.assert_allclose(got.damping_ratios, ref.damping_ratios, rtol=1e-8, atol=1e-12)
    mac = np.abs(np.sum(np.conj(got.shapes) * ref.shapes, axis=1)) ** 2 / (
        np.sum(np.abs(got.shapes) ** 2, axis=1) * np.sum(np.abs(ref.shapes) ** 2, axis=1))
    np.testing.assert_allclose(mac, 1.0, atol=1e-9)
    assert got.whirl == ref.whirl


def test_lowest_modes_resolve_a_slow_whirl_next_to_a_stiff_part(helpers):
    """The whirl modal's recent fix keeps (|lambda| up to ~5e13 beside it): the same roots,
    near the closed form of the disk on its cross-coupled spring."""
    for q in (1e5, 3e4):
        rotor = helpers.cross_coupled(q, stiff=True)
        ref = rc.modal(rotor, 0.0)
        got = lowest_modes(rotor, 0.0, 2)
        np.testing.assert_allclose(got.eigenvalues, ref.eigenvalues[:2], rtol=1e-10)
        cf = helpers.closed_form(q)
        cf = np.sort_complex(cf[cf.imag > 0])
        np.testing.assert_allclose(np.sort_complex(got.eigenvalues), cf, rtol=1e-5)


@pytest.mark.parametrize("stiff", [False, True])
def test_modal_with_n_modes_skips_the_direct_vectors_and_agrees(stiff, helpers):
    """modal(n_modes=k) solves the direct form for eigenvalues alone: the same lowest modes,
    every eigenvalue and the same verdict as modal() (the slow whirl beside a stiff part
    included)."""
    for rotor, speed in ((helpers.rotorcas_rotor(helpers.spec(24)), 700.0),
                         (helpers.cross_coupled(1e5, stiff), 0.0)):
        ref = rc.modal(rotor, speed)
        got = rc.modal(rotor, speed, n_modes=2)
        np.testing.assert_allclose(got.eigenvalues, ref.eigenvalues[:2], rtol=1e-10)
        np.testing.assert_allclose(got.shapes, ref.shapes[:2], rtol=0, atol=1e-8)
        np.testing.assert_allclose(np.sort_complex(got.all_eigenvalues),
                                   np.sort_complex(ref.all_eigenvalues), rtol=1e-9)
        assert got.stable is ref.stable is not None
    assert rc.modal(helpers.cross_coupled(1e5, True), 0.0, n_modes=2).stable is False
