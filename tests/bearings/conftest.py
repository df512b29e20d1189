"""Fixtures of the bearing tests."""

from __future__ import annotations

from collections.abc import Callable
from pathlib import Path

import numpy as np
import pytest
import scipy.sparse as sps
import scipy.sparse.linalg as spla

HERE = Path(__file__).resolve().parent


@pytest.fixture(scope="session")
def reference_kc(load_module) -> Callable[..., dict]:
    """``reference_kc(ld, eps, psi, n_theta, n_axial)``: K and C of the plain bearing by the
    independent solver of reynolds_reference.py (here), loaded by its path."""
    return load_module(HERE / "reynolds_reference.py").reference_kc


def _complementarity(A, f, zero=None, iterations: int = 500):
    """The discrete Swift-Stieber problem ``P >= 0, A P - f >= 0, P (A P - f) = 0`` by the
    package's primal-dual active-set rule, in numpy with scipy's sparse LU, from the full
    film until an update leaves the mask unchanged: ``(P, mask)``.  ``zero``: a slice or
    index array of nodes held at ``P = 0`` (a film start imposed).  Fails the test if the
    mask has not settled after ``iterations``."""
    A = sps.csc_matrix(A)
    d = A.diagonal()
    P = spla.spsolve(A, f)
    mask = np.ones(len(f))
    for _ in range(iterations):
        new = (P - (A @ P - f) / d > 0).astype(float)
        if zero is not None:
            new[zero] = 0.0
        if np.array_equal(new, mask):
            return P, mask.astype(bool)
        mask = new
        D = sps.diags(mask)
        P = spla.spsolve(sps.csc_matrix(D @ A @ D + sps.diags(1 - mask)), mask * f)
    pytest.fail("the numpy active-set iteration did not settle")


@pytest.fixture(scope="session")
def complementarity() -> Callable[..., tuple[np.ndarray, np.ndarray]]:
    """``complementarity(A, f, zero=None)``: an independent numpy solve of the discrete
    Swift-Stieber problem, ``(P, mask)`` (:func:`_complementarity`)."""
    return _complementarity
