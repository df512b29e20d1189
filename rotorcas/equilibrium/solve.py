"""``static``: the static equilibrium under weight and misalignment, by algorithm 2.4a
(:mod:`rotorcas.equilibrium.newton`, with the linear rotor condensed onto the journals by
:mod:`rotorcas.equilibrium.condensed`) or eq. 5 with Ipopt (:mod:`rotorcas.equilibrium.ipopt`),
checked against the films' eps_max and returned as a
:class:`~rotorcas.equilibrium.solution.StaticSolution`."""

from __future__ import annotations

import numpy as np

from .._validate import choice, finite, fmt, positive
from ..errors import ConvergenceError, ModelError
from ..model.assembly import Model
from ..model.rotor import Rotor
from .common import bearing_states, check_eps_max, journal_dofs
from .condensed import condensed_statics
from .ipopt import ipopt_equilibrium
from .linear import check_supported, kkt_solve, reactions_from_multipliers
from .newton import newton_equilibrium
from .solution import StaticSolution

__all__ = ["METHODS", "static"]

METHODS = ("newton", "ipopt")


def static(
    rotor: Rotor,
    speed: float | None = None,
    method: str = "newton",
    tol: float = 1e-10,
    max_iter: int = 100,
    warm_start: StaticSolution | None = None,
) -> StaticSolution:
    """Static equilibrium under weight and misalignment.

    Parameters
    ----------
    rotor : Rotor
        The rotor (supports, springs, couplings with their misalignment, oil-film bearings).
    speed : float, optional
        Spin speed, rad/s.  Required (> 0) when the rotor has oil-film bearings, whose load
        capacity grows with it; a rotor without films may omit it (its equilibrium does
        not depend on the speed, and is reported at 0).
    method : {"newton", "ipopt"}
        Algorithm 2.4a or eq. 5 with Ipopt (see :mod:`rotorcas.equilibrium`).
    tol : float
        Convergence: out-of-balance force below ``tol`` times the largest load or multiplier.
    max_iter : int
        Iteration limit (outer iterations for "ipopt").
    warm_start : StaticSolution, optional
        Start from this solution (e.g. a neighbouring speed) instead of the stiff start.

    Returns
    -------
    StaticSolution

    Raises
    ------
    ModelError
        The rotor has a rigid-body mode, or the input is invalid.
    ConvergenceError
        A film cannot carry its load below eps_max, or a solver failed (with its status).

    Examples
    --------
    >>> import numpy as np, rotorcas as rc
    >>> rotor = rc.Rotor(beam="euler")
    >>> rotor.shaft(np.linspace(0.0, 1.0, 11), diameter=0.02)
    >>> rotor.support(0.0, "pinned"); rotor.support(1.0, "pinned")
    >>> eq = rc.static(rotor)
    >>> w = rc.STEEL.rho * np.pi * 0.01**2 * 9.81
    >>> EI = rc.STEEL.E * np.pi * 0.02**4 / 64
    >>> bool(np.isclose(eq.displacement(0.5)[1], -5 * w / (384 * EI)))
    True
    """
    choice("static method", method, METHODS)
    model = rotor.model
    if speed is None:
        if model.bearings:
            raise ModelError(
                "rc.static(rotor) needs the spin speed of a rotor with oil-film bearings: "
                "their load capacity grows with it (no speed carries a load); give it, e.g. "
                "rc.static(rotor, speed=500.0) for 500 rad/s, or rc.rpm(4775) from rpm")
        speed = 0.0
    speed = finite("speed", speed)
    positive("tol", tol)
    if not isinstance(max_iter, int | np.integer) or max_iter < 1:
        raise ModelError(f"max_iter must be a positive integer, got {fmt(max_iter)}")
    if model.bearings:
        positive("speed (the oil films need the journal to spin)", speed)
    check_supported(model)
    load = model.gravity_load.copy()
    nf = model.fixed.size
    D, lam, it, status, res = _solve(model, speed, load, method, tol, max_iter, warm_start)
    if model.bearings:
        check_eps_max(model, D, speed, method)
    lam_ties = lam[nf:]
    F_ma = -model.tie_forces(lam_ties)
    return StaticSolution(
        speed=float(speed),
        displacements=D,
        multipliers=lam_ties,
        misalignment_forces=F_ma,
        static_forces=load + F_ma,
        weight=load,
        bearings=bearing_states(model, D, speed) if model.bearings else (),
        reactions=reactions_from_multipliers(model, lam[:nf]),
        method=method,
        iterations=int(it),
        status=status,
        residual=float(res),
        model=model,
    )


def _solve(model: Model, speed: float, load: np.ndarray, method: str, tol: float,
           max_iter: int, warm_start: StaticSolution | None
           ) -> tuple[np.ndarray, np.ndarray, int, str, float]:
    """(D, multipliers, iterations, status, residual) by the chosen method."""
    if method == "newton":
        if model.bearings:
            return _newton(model, speed, load, tol, max_iter, warm_start)
        D, lam = kkt_solve(model, model.K, load)
        return D, lam, 1, "direct KKT solve", 0.0
    s0 = None
    if warm_start is not None and model.bearings:
        s0 = warm_start.displacements[journal_dofs(model)]
    return ipopt_equilibrium(model, speed, load, tol, max_iter, s0)


def _newton(model: Model, speed: float, load: np.ndarray, tol: float, max_iter: int,
            warm_start: StaticSolution | None) -> tuple[np.ndarray, np.ndarray, int, str, float]:
    """Algorithm 2.4a with the linear rotor condensed exactly onto the journals.

    The rotor is linear but for the films, so Newton's method on the inflated system (K D +
    P lam = F + E F_film, P^T D = b) is Newton's method on the journal positions s alone
    once D and lam are eliminated: D = D_0 + D_b b + D_s s, from one sparse factorisation of
    the journal-held KKT system per model (:mod:`rotorcas.equilibrium.condensed`).  The stiff
    start of the paper is the journal-held solve.  Should the condensed iteration fail
    (not a journal beyond eps_max), the paper's scheme on the full inflated system decides.
    """
    statics = condensed_statics(model)
    s0 = None if warm_start is None else warm_start.displacements[journal_dofs(model)]
    try:
        _, D, lam, it, res = statics.solve_full(speed, None, s0, tol, max_iter)
        return D, lam, it, "converged", res
    except ConvergenceError as err:
        if err.status == "eps_max exceeded":
            raise
    x0 = None
    if warm_start is not None:
        x0 = np.concatenate([warm_start.displacements, _all_multipliers(warm_start)])
    return newton_equilibrium(model, speed, load, tol, max_iter, x0)


def _all_multipliers(sol: StaticSolution) -> np.ndarray:
    """Support then tie multipliers of a previous solution (for a warm start)."""
    model = sol.model
    on_rotor = np.zeros(model.n_dofs)
    for r in sol.reactions:
        node = model.node(r.x)
        on_rotor[4 * node : 4 * node + 4] = np.concatenate([r.force, r.moment])
    lam_fixed = -on_rotor[model.fixed]
    return np.concatenate([lam_fixed, sol.multipliers])
