"""The complementarity films' active-set iterations stop once the active set repeats
(rotorcas.bearings.active_set): the settled result against an independent numpy solve of
the same discrete problem, and the iteration bound costing nothing once settled."""

import casadi as ca
import numpy as np
import pytest

import rotorcas as rc
from rotorcas.bearings.active_set import until_settled
from rotorcas.bearings.reynolds import reynolds_functions, system_sx

C = 30e-6
KW = dict(length=0.010, diameter=0.020, clearance=C, viscosity=0.03)


def _state(eps, deg, squeeze=(0.0, 0.0)):
    p = np.radians(deg)
    return (eps * C * np.cos(p), eps * C * np.sin(p), squeeze[0] * C * 500.0,
            squeeze[1] * C * 500.0, 500.0)


def test_until_settled_returns_the_iterate_where_the_mask_repeats():
    # a toy iteration: the mask grows by one entry per step up to the entries where a > 0
    a = ca.MX.sym("a", 6)

    def solve(mask):
        return mask * a

    def next_mask(P, mask):
        grown = ca.vertcat(1.0, mask[:-1])  # one more entry on
        return ca.fmin(grown, ca.if_else(a > 0, 1.0, 0.0))

    values = np.array([1.0, 2.0, 3.0, -1.0, 5.0, 6.0])
    x0 = ca.DM.zeros(6)
    for bound, expected_mask in ((1, [1, 0, 0, 0, 0, 0]), (2, [1, 1, 0, 0, 0, 0]),
                                 (50, [1, 1, 1, 0, 0, 0])):
        P, mask = until_settled("toy", [a], [ca.DM(values)], solve, next_mask, x0, x0, bound)
        f = ca.Function("f", [], [P, mask])
        Pn, mn = (np.asarray(v).ravel() for v in f.call([]))
        np.testing.assert_array_equal(mn, expected_mask)
        np.testing.assert_array_equal(Pn, np.array(expected_mask) * values)


class _CountingSolve(ca.Callback):
    """``mask * a``, counting its evaluations."""

    def __init__(self, n):
        ca.Callback.__init__(self)
        self.n, self.calls = n, 0
        self.construct("counting_solve", {})

    def get_n_in(self):
        return 2

    def get_n_out(self):
        return 1

    def get_sparsity_in(self, i):
        return ca.Sparsity.dense(self.n, 1)

    def get_sparsity_out(self, i):
        return ca.Sparsity.dense(self.n, 1)

    def eval(self, arg):
        self.calls += 1
        return [arg[0] * arg[1]]


def test_until_settled_skips_the_iterations_after_the_settling_one():
    a, mask0 = ca.MX.sym("a", 6), ca.MX.sym("mask0", 6)
    counting = _CountingSolve(6)

    def next_mask(P, mask):
        return ca.fmin(ca.vertcat(1.0, mask[:-1]), ca.if_else(a > 0, 1.0, 0.0))

    P, mask = until_settled("counted", [a], [a], lambda msk: counting(msk, a), next_mask,
                            mask0, mask0, 50)
    f = ca.Function("f", [a, mask0], [P, mask])
    out = f(ca.DM([1.0, 2.0, 3.0, -1.0, 5.0, 6.0]), ca.DM.zeros(6))
    np.testing.assert_array_equal(np.asarray(out[1]).ravel(), [1, 1, 1, 0, 0, 0])
    # three growing updates; the fourth finds the mask unchanged and keeps the third's
    # solve: 3 of the 50 solves
    assert counting.calls == 3


def test_until_settled_runs_every_iteration_of_a_cycling_mask():
    # a mask that flips every update never settles: the result is the unrolled loop's
    a = ca.MX.sym("a", 2)
    for bound in (1, 2, 3, 4, 7):
        P, mask = until_settled("flip", [a], [ca.DM([2.0, 3.0])], lambda msk: msk * a,
                                lambda P, msk: 1.0 - msk, ca.DM.zeros(2), ca.DM([1.0, 0.0]),
                                bound)
        Pn, mn = (np.asarray(v).ravel() for v in ca.Function("f", [], [P, mask]).call([]))
        unrolled = [1.0, 0.0] if bound % 2 == 0 else [0.0, 1.0]
        np.testing.assert_array_equal(mn, unrolled)
        np.testing.assert_array_equal(Pn, np.array(unrolled) * [2.0, 3.0])


@pytest.mark.parametrize("kind", ["pocket", "offset-halves", "three-lobe"])
@pytest.mark.parametrize("state", [(0.9, -50.0, (0.0, 0.0)), (0.6, 30.0, (-0.4, 0.1))])
def test_settled_swift_stieber_film_is_the_discrete_complementarity_solution(kind, state,
                                                                             complementarity):
    brg = rc.FiniteBearing(kind, cavitation="reynolds", grid=(48, 8), quadrature="edges", **KW)
    s = _state(*state)
    A, f = system_sx(brg.bore, brg.film_grid, brg.radius, brg.length, *s, faces=True)
    P_ref, mask_ref = complementarity(np.array(ca.evalf(A)), np.array(ca.evalf(f)).ravel())
    active, _, state_fn, _ = reynolds_functions(brg.bore, brg.film_grid, brg.radius,
                                                brg.length, brg.viscosity, 16, edges=True)
    P, P_faces, changes, _ = state_fn(*s)
    P = np.concatenate([np.asarray(P).ravel(), np.asarray(P_faces).ravel()])
    assert float(changes) == 0
    np.testing.assert_array_equal(np.asarray(active(*s)).ravel() > 0.5, mask_ref)
    # LDL against LU on a matrix of condition ~1e5: round-off far below 1e-9 of the peak
    np.testing.assert_allclose(P, P_ref, rtol=0, atol=1e-9 * np.abs(P_ref).max())


@pytest.mark.parametrize("cavitation, kind, extra", [
    ("reynolds", "pocket", {}),
    ("elrod-adams", "axial-groove", {"supply_pressure": 1e5}),
])
def test_the_iteration_bound_changes_nothing_once_settled(cavitation, kind, extra):
    s = _state(0.9, -50.0, (0.2, -0.1))
    out = []
    for bound in (None, 200):
        brg = rc.FiniteBearing(kind, cavitation=cavitation, lcp_iterations=bound, **extra,
                               **KW)
        assert brg.lcp_status(*s)[0] == 0
        out.append([np.asarray(v) for v in brg.jacobian_function(*s)])
    for a, b in zip(*out, strict=True):
        np.testing.assert_array_equal(a, b)  # bit for bit: the skipped steps repeat the last
