"""The identification's own model against rc.static and rc.periodic_orbit, and its exact
sensitivities against finite differences."""

from __future__ import annotations

from pathlib import Path

import casadi as ca
import numpy as np
import pytest

import rotorcas as rc
from rotorcas.identification.formulation import Fixed, build_graph, make_blocks
from rotorcas.identification.nested import BlockEvaluator
from rotorcas.identification.solve import forward_states
from rotorcas.identification.unknowns import build_unknowns

PROBLEMS = Path(__file__).resolve().parents[2] / "problems"
BEARING_X, DISK_X = 0.2205, 0.4745
LINE_TRUTH = np.array([2e-4, -1e-4, 5e-4, -5e-4, 1e-4, 5e-5, -1e-3, 1e-3,
                       8e-5 * np.cos(0.7), 8e-5 * np.sin(0.7)])  # as the line_rotor fixture

H = 14


@pytest.fixture(scope="module")
def line_case(line_rotor):
    probes = [(x, a) for x in (0.08, 0.4, 0.64, 0.84) for a in (0.0, 0.5 * np.pi)]
    data = rc.synthetic_measurements(line_rotor, [300.0, 450.0], probes, harmonics_used=H)
    unk = build_unknowns(line_rotor, ("misalignment", "unbalance"), None, None, None)
    fixed = Fixed.of(line_rotor.model, unk)
    _, states, refs = forward_states(line_rotor, unk, LINE_TRUTH, data.speeds, H)
    blocks = make_blocks(fixed, data, H, refs)
    return data, unk, fixed, states, blocks


def test_equations_hold_at_the_forward_solution(line_case):
    """At rc.static's journals and rc.periodic_orbit's samples, the identification's
    static and orbit equations vanish and its predictions equal the synthetic data."""
    _, _, fixed, states, blocks = line_case
    for blk in blocks:
        ev = BlockEvaluator(blk)
        s, U = states[blk.speed]
        g_s = ev.static_residual(s, LINE_TRUTH)[0]
        np.testing.assert_allclose(g_s, 0.0, atol=1e-8 * fixed.force_scale)
        g_d = ev.orbit_value(s, U, LINE_TRUTH)
        np.testing.assert_allclose(g_d, 0.0, atol=1e-9 * np.abs(U).max())
        r, _ = ev.residuals(LINE_TRUTH, s, U)
        # the data's sigma is 1e-3 |value|: r = 1e-3 would be a 1e-6 relative disagreement
        np.testing.assert_allclose(r, 0.0, atol=2e-4)


def test_casadi_graph_equals_the_numpy_evaluator(line_case):
    """The simultaneous approach's CasADi graph and the nested approach's numpy assembly
    are two implementations of the same equations."""
    _, unk, fixed, states, blocks = line_case
    graph = build_graph(fixed, blocks)
    fun = ca.Function("f", [graph.z], [graph.g, graph.r])
    theta = LINE_TRUTH * 1.1
    z = [theta / unk.scale]
    rs = []
    for blk in blocks:
        ev = BlockEvaluator(blk)
        s, U = ev.solve_states(theta, *states[blk.speed])
        z.append(blk.scaled_states(s, U))
        rs.append(ev.residuals(theta, s, U)[0])
    g, r = (np.asarray(v.full()).ravel() for v in fun(np.concatenate(z)))
    np.testing.assert_allclose(g, 0.0, atol=1e-9)
    np.testing.assert_allclose(r, np.concatenate(rs), rtol=1e-9, atol=1e-9 * np.abs(r).max())


def test_sensitivities_against_finite_differences(paper_rotor):
    """dr/dtheta by the implicit function theorem against central differences of the
    re-solved states, for offsets, unbalance and a viscosity factor."""
    probes = [(BEARING_X, 0.3), (DISK_X, 1.2)]
    data = rc.synthetic_measurements(paper_rotor, [500.0], probes, harmonics_used=12)
    unk = build_unknowns(paper_rotor, ("misalignment", "unbalance", "viscosity"), None, None,
                         None)
    fixed = Fixed.of(paper_rotor.model, unk)
    theta = np.array([8e-4, 1e-4, 2e-4, -3e-4, 1e-4, 3e-5, 1.1])
    _, states, refs = forward_states(paper_rotor, unk, theta, data.speeds, 12)
    ev = BlockEvaluator(make_blocks(fixed, data, 12, refs)[0])
    s, U = states[500.0]
    _, J = ev.residuals(theta, *ev.solve_states(theta, s, U))
    for i in range(theta.size):
        h = 1e-4 * max(abs(theta[i]), unk.scale[i])
        up, dn = theta.copy(), theta.copy()
        up[i] += h
        dn[i] -= h
        r_up = ev.residuals(up, *ev.solve_states(up, s, U))[0]
        r_dn = ev.residuals(dn, *ev.solve_states(dn, s, U))[0]
        fd = (r_up - r_dn) / (2 * h)
        np.testing.assert_allclose(J[:, i], fd, rtol=1e-5, atol=1e-6 * np.abs(fd).max(),
                                   err_msg=unk.names[i])
