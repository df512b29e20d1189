"""Every root from one decomposition when the direct form would give none to the merge: the
same roots, vectors and bounds, to the bit, as the two-form computation it replaces."""

import sys
from pathlib import Path

import numpy as np
import pytest

import rotorcas as rc
from rotorcas.eigen import modes as md

ROOT = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT / "benchmarks"))
sys.path.insert(0, str(Path(__file__).resolve().parent))

from ross_reference import rotorcas_rotor, spec  # noqa: E402
from test_campbell_stability import cross_coupled  # noqa: E402


def _cases():
    yield "ross 6", rotorcas_rotor(spec(6)), 500.0, True
    yield "ross 24", rotorcas_rotor(spec(24)), 700.0, True
    yield "stiff light part", cross_coupled(1e5, stiff=True), 0.0, True
    yield "films", rc.load_problem(ROOT / "problems" / "jeffcott.toml").rotor, 800.0, True
    # a whirl at 3e-3 rad/s: the direct form's bound is the smaller for the stiffest roots
    yield "soft spring", cross_coupled(1e-5, stiff=False, k=1e-4, c=1e-4), 0.0, False


@pytest.mark.parametrize("name, rotor, speed, skipped", list(_cases()),
                         ids=[c[0] for c in _cases()])
def test_one_decomposition_gives_the_two_form_roots(name, rotor, speed, skipped):
    _, M, D, K, _ = md.linear_system(rotor, speed)
    inverse = md._inverse(M, D, K)
    A, bound = md._first_order(M, D, K)
    assert md._inverse_everywhere(inverse, A, bound) is skipped
    # the two-form computations _solve_all did before (need: direct eigenvalues alone)
    for need, vectors in ((None, True), (4, False)):
        ref = md._merge(md._direct(M, D, K, vectors=vectors), md._inverse(M, D, K))
        got = md._solve_all(M, D, K, 0, need)
        for a, b in zip(got, ref, strict=True):
            np.testing.assert_array_equal(a, b)
