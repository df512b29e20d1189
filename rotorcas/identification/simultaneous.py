"""The simultaneous approach: Ipopt on the unknowns and every speed's states together.

The variables are z = (theta / scale, the scaled states of each speed), the equations of
:class:`rotorcas.identification.formulation.SpeedBlock` are equality constraints and the
objective is half the squared normalised residuals, with the exact Hessian.  Its answer is
polished by the nested approach's Gauss-Newton iteration
(:func:`rotorcas.identification.nested.levenberg_marquardt`).
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

import casadi as ca
import numpy as np

from .formulation import Graph
from .unknowns import UnknownSet

__all__ = ["IPOPT_OK", "SimultaneousNLP"]

#: Ipopt's return statuses the identification accepts (then polished by Gauss-Newton)
IPOPT_OK = ("Solve_Succeeded", "Solved_To_Acceptable_Level")


class SimultaneousNLP:
    """Ipopt on the unknowns and the states of every speed together, the static and orbit
    equations as equality constraints (the MX graph of
    :func:`~rotorcas.identification.formulation.build_graph`; expanding it to
    SX costs ~20 s of Hessian construction on the paper's example, more than the whole
    solve)."""

    def __init__(self, graph: Graph, unknowns: UnknownSet, ipopt: Mapping[str, Any]) -> None:
        self.graph, self.unknowns = graph, unknowns
        z, g, r = graph.z, graph.g, graph.r
        nth = graph.n_theta
        self.n_theta = nth
        # The residual sensitivities span ~1e10 (a 3X amplitude's sigma against a static
        # position's), so Ipopt's dual infeasibility stalls at round-off, ~1e-4 scaled: accept
        # when the objective stops changing (1e-10 relative) and let the Gauss-Newton polish
        # (exact sensitivities) certify and finish.
        opts: dict[str, Any] = {"ipopt.print_level": 0, "print_time": False, "ipopt.sb": "yes",
                                "ipopt.tol": 1e-9, "ipopt.acceptable_tol": 1e-2,
                                "ipopt.acceptable_obj_change_tol": 1e-10,
                                "ipopt.acceptable_iter": 3,
                                "ipopt.max_iter": 200, "ipopt.mu_strategy": "adaptive"}
        opts.update({k if k.startswith("ipopt.") or k == "expand" else f"ipopt.{k}": v
                     for k, v in dict(ipopt).items()})
        nlp: dict[str, Any] = {"x": z, "f": 0.5 * ca.dot(r, r), "g": g}
        self.solver = ca.nlpsol("identify", "ipopt", nlp, opts)
        lo, hi = [unknowns.lower / unknowns.scale], [unknowns.upper / unknowns.scale]
        for blk in graph.blocks:
            nb2 = blk.fixed.nb2
            # the disk map keeps the journals inside; these bounds stop at eps = 0.995
            lo += [-10 * np.ones(nb2 * (1 + blk.N))]
            hi += [10 * np.ones(nb2 * (1 + blk.N))]
        self.lbz, self.ubz = np.concatenate(lo), np.concatenate(hi)

    def solve(self, theta: np.ndarray, states: list, blocks: list
              ) -> tuple[np.ndarray, list, str, int]:
        """Ipopt from (theta, states); returns (theta, states, status, iterations)."""
        u = self.unknowns
        z0 = np.concatenate([theta / u.scale] + [blk.scaled_states(*x)
                                                 for blk, x in zip(blocks, states, strict=True)])
        sol = self.solver(x0=z0, lbx=self.lbz, ubx=self.ubz, lbg=0.0, ubg=0.0)
        stats = self.solver.stats()
        z = np.asarray(sol["x"].full(), dtype=float).ravel()
        out, pos = [], self.n_theta
        for blk in blocks:
            out.append(blk.states(z[pos : pos + blk.n_states]))
            pos += blk.n_states
        return (z[: self.n_theta] * u.scale, out, str(stats.get("return_status")),
                int(stats.get("iter_count", 0)))
