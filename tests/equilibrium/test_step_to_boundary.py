"""The fraction-to-boundary step for many journal states at once equals the journal loop."""

import numpy as np

from rotorcas.equilibrium.common import step_to_boundary


def _one_by_one(s, ds, clearances, fraction=0.9):
    alpha = 1.0
    for j, c in enumerate(clearances):
        p, d = s[2 * j : 2 * j + 2] / c, ds[2 * j : 2 * j + 2] / c
        eps = float(np.hypot(*p))
        limit = eps + fraction * (1.0 - eps)
        a, b, cc = d @ d, 2 * p @ d, p @ p - limit**2
        if a <= 0 or np.hypot(*(p + d)) <= limit:
            continue
        alpha = min(alpha, max((-b + np.sqrt(max(b * b - 4 * a * cc, 0.0))) / (2 * a), 0.0))
    return alpha


def test_samples_at_once_equal_the_minimum_over_samples():
    rng = np.random.default_rng(4)
    clear = np.array([1e-4, 2e-4, 5e-5])
    for _ in range(50):
        m = int(rng.integers(1, 9))
        s = rng.uniform(-0.7, 0.7, size=(6, m)) * np.repeat(clear, 2)[:, None]
        ds = rng.normal(size=(6, m)) * np.repeat(clear, 2)[:, None] * rng.uniform(0, 3)
        ref = min(_one_by_one(s[:, k], ds[:, k], clear) for k in range(m))
        # the same arithmetic, summed in another order: equal to round-off
        assert np.isclose(step_to_boundary(s, ds, clear), ref, rtol=1e-13, atol=0)
        assert np.isclose(step_to_boundary(s[:, 0], ds[:, 0], clear),
                          _one_by_one(s[:, 0], ds[:, 0], clear), rtol=1e-13, atol=0)
    # a step that stays well inside is taken whole; a zero step too
    assert step_to_boundary(np.zeros(2), np.array([1e-6, 0.0]), np.array([1e-4])) == 1.0
    assert step_to_boundary(np.zeros(2), np.zeros(2), np.array([1e-4])) == 1.0
    # a step straight at the wall stops at 90 % of the way from the centre
    assert np.isclose(step_to_boundary(np.zeros(2), np.array([2e-4, 0.0]), np.array([1e-4])),
                      0.45, rtol=1e-14)
