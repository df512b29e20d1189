"""A block-diagonal stack of banded matrices solves as the matrices one by one."""

import numpy as np

import rotorcas as rc
from rotorcas.dynamics import dynamic_system
from rotorcas.dynamics.banded import BandedLU

from ..periodic.conftest import PROBLEMS


def test_repeated_pattern_solves_each_block_as_its_own_matrix():
    system = dynamic_system(rc.load_problem(PROBLEMS / "industrial_train.toml").rotor, 400.0,
                            "film")
    P, M, D, K = system.sparse
    shifts = [1e-3 + 2e-3j, 4e-4 - 1e-3j, 2e-3]
    data = [(K * s * s + D * s + M).astype(complex) for s in shifts]
    stacked = BandedLU(P.repeated(3), np.concatenate(data))
    assert (stacked.kl, stacked.ku) == (P.kl, P.ku)  # the same band: the banded route
    rng = np.random.default_rng(5)
    b = rng.normal(size=(3 * P.n, 2)) + 1j * rng.normal(size=(3 * P.n, 2))
    x = stacked.solve(b)
    for k, values in enumerate(data):
        rows = slice(k * P.n, (k + 1) * P.n)
        alone = BandedLU(P, values).solve(b[rows])
        # the same eliminations as the block factorised alone (no pivot crosses a block)
        np.testing.assert_allclose(x[rows], alone, rtol=0, atol=1e-14 * np.abs(alone).max())
        # and the solution of the matrix (dense LU; these are conditioned to about 1e6)
        ref = np.linalg.solve(P.csc(values).toarray(), b[rows])
        np.testing.assert_allclose(x[rows], ref, rtol=0, atol=1e-10 * np.abs(ref).max())
