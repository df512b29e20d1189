"""Pieces shared by the static solvers: film kernels, journal limits, bearing states."""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

import casadi as ca
import numpy as np

from .._cache import cached_for
from ..compiled import fast
from ..errors import ConvergenceError, FilmOverloadError, ModelError
from ..model.assembly import Model
from .solution import BearingState

__all__ = [
    "bearing_states",
    "check_eps_max",
    "film_forces",
    "film_kernel",
    "journal_dofs",
    "journal_newton",
    "journal_start",
    "step_to_boundary",
]


def film_kernel(brg: Any) -> ca.Function:
    """``(s[2], speed) -> (F[2], dF/ds[2x2])``: static film force on the journal and its
    Jacobian, compiled once per bearing model."""

    def build() -> ca.Function:
        s = ca.SX.sym("s", 2)
        w = ca.SX.sym("speed")
        F = brg.function(s[0], s[1], 0, 0, w)
        return ca.Function("film_static", [s, w], [F, ca.jacobian(F, s)], ["s", "speed"],
                           ["F", "dFds"])

    return cached_for(brg, "film_static", build)


def journal_dofs(model: Model) -> np.ndarray:
    """Translation DOFs of every oil-film bearing node, (y, z) per bearing, in axial order."""
    return np.array([d for node, _, _ in model.bearings for d in model.translation_dofs(node)],
                    dtype=int)


def step_to_boundary(s: np.ndarray, ds: np.ndarray, clearances: np.ndarray,
                     fraction: float = 0.9) -> float:
    """Largest alpha in (0, 1] keeping every journal within ``fraction`` of its remaining
    distance to the reference circle: eps(s + alpha ds) <= eps + fraction (1 - eps).

    ``s`` and ``ds`` are (2 nb,) (y, z per bearing) or (2 nb, m) for m states at once (the
    samples of an orbit); alpha is then the smallest over them.
    """
    c = np.asarray(clearances, dtype=float).reshape(-1, 1, 1)
    p = np.asarray(s, dtype=float).reshape(c.shape[0], 2, -1) / c
    d = np.asarray(ds, dtype=float).reshape(c.shape[0], 2, -1) / c
    eps = np.hypot(p[:, 0], p[:, 1])
    limit = eps + fraction * (1.0 - eps)
    a = (d * d).sum(axis=1)
    b = 2.0 * (p * d).sum(axis=1)
    cc = (p * p).sum(axis=1) - limit**2
    moving = (a > 0) & (np.hypot(p[:, 0] + d[:, 0], p[:, 1] + d[:, 1]) > limit)
    if not moving.any():
        return 1.0
    a, b, cc = a[moving], b[moving], cc[moving]
    root = (-b + np.sqrt(np.maximum(b * b - 4.0 * a * cc, 0.0))) / (2.0 * a)
    return float(min(1.0, np.maximum(root, 0.0).min()))


def bearing_states(model: Model, D: np.ndarray, speed: float) -> tuple[BearingState, ...]:
    """Post-process the journals of a static solution."""
    out = []
    for node, x, brg in model.bearings:
        y, z = D[4 * node], D[4 * node + 1]
        co = brg.coefficients(y, z, speed=speed)
        F = np.asarray(brg.force(y, z, 0.0, 0.0, speed), dtype=float).reshape(2)
        theta = float(np.arctan2(F[1], F[0]))
        journal = float(np.arctan2(z, y))
        load_dir = theta - np.pi
        attitude = float(np.angle(np.exp(1j * (journal - load_dir))))
        ybar = np.array([np.sin(theta), -np.cos(theta)])
        zbar = np.array([np.cos(theta), np.sin(theta)])
        gamma0 = float(np.arctan2(np.array([y, z]) @ zbar, np.array([y, z]) @ ybar))
        out.append(
            BearingState(
                x=float(x), node=int(node), y=float(y), z=float(z),
                eccentricity=float(np.hypot(y, z) / brg.clearance), gamma0=gamma0,
                attitude=attitude, theta=theta, force=F, F_J0=float(np.hypot(*F)),
                K=np.asarray(co.K, dtype=float), C=np.asarray(co.C, dtype=float),
                quadratic=co.quadratic, model=brg,
            )
        )
    return tuple(out)


def check_eps_max(model: Model, D: np.ndarray, speed: float, solver: str) -> None:
    """ConvergenceError naming the bearing, its load and the speed if a journal is beyond
    its eps_max (the load is what the film carries there)."""
    for node, x, brg in model.bearings:
        s = D[4 * node : 4 * node + 2]
        eps = float(np.hypot(*s) / brg.clearance)
        eps_max = float(getattr(brg, "eps_max", 0.98))
        if eps > eps_max:
            load = ""
            if eps < 1.0:
                F = fast(film_kernel(brg))(s, speed)[0].ravel()
                load = f" a load of {np.hypot(*F):.4g} N"
            raise FilmOverloadError(
                f"the oil-film bearing at x={x:g} m cannot carry{load or ' its load'} at speed "
                f"{speed:g} rad/s below eps_max={eps_max:g} (the journal reaches eps={eps:.4f}); "
                "raise the speed, the viscosity or the bearing length, or reduce the load or "
                "misalignment",
                solver=solver, status="eps_max exceeded",
            )


def film_forces(model: Model, s: np.ndarray, speed: float) -> tuple[np.ndarray, np.ndarray]:
    """Static film forces at journal positions ``s`` (2 per bearing) and their block-diagonal
    Jacobian dF/ds."""
    nb2 = 2 * len(model.bearings)
    F, J = np.zeros(nb2), np.zeros((nb2, nb2))
    for j, (_, _, brg) in enumerate(model.bearings):
        f, dfds = fast(film_kernel(brg))(s[2 * j : 2 * j + 2], speed)
        F[2 * j : 2 * j + 2] = f.ravel()
        J[2 * j : 2 * j + 2, 2 * j : 2 * j + 2] = dfds
    return F, J


def journal_start(model: Model, carried: np.ndarray, speed: float) -> np.ndarray:
    """Where each journal would sit if its own film alone carried ``carried`` (the force the
    journal must exert on the rotor, 2 per bearing): the start after the stiff start."""
    s = np.zeros(carried.size)
    for j, (_, _, brg) in enumerate(model.bearings):
        c = carried[2 * j : 2 * j + 2]
        try:
            eq = brg.equilibrium(load=-c, speed=speed)
            s[2 * j : 2 * j + 2] = (eq.y, eq.z)
        except (ModelError, ConvergenceError):  # a start guess only; the Newton loop decides
            s[2 * j : 2 * j + 2] = 0.5 * brg.clearance * -c / max(float(np.hypot(*c)), 1e-300)
    return s


def journal_newton(
    outer: Callable[[np.ndarray], tuple[Any, ...]],
    s: np.ndarray,
    clearances: np.ndarray,
    tol: float,
    scale: float,
    max_iter: int,
    first: tuple[Any, ...] | None = None,
) -> tuple[np.ndarray, tuple[Any, ...], int, str]:
    """Damped Newton on the journal positions: ``outer(s) -> (r, J, ...)`` with r the film
    force mismatch (N) and J = dr/ds.  Steps keep every journal inside its clearance and are
    halved until |r| decreases; converged when |r| <= tol * scale.  ``first`` = outer(s) if
    the caller already has it.

    Returns ``(s, outer(s), iterations, status)``.
    """
    out = outer(s) if first is None else first
    status, it = "max_iter", 0
    if np.abs(out[0]).max() <= tol * scale:
        return s, out, 0, "converged"
    for it in range(1, max_iter + 1):
        r, J = out[0], out[1]
        try:
            ds = np.linalg.solve(J, -r)
        except np.linalg.LinAlgError:
            return s, out, it, "singular journal Jacobian"
        alpha = step_to_boundary(s, ds, clearances)
        norm0 = np.abs(r).max()
        for _ in range(40):
            trial = outer(s + alpha * ds)
            if np.abs(trial[0]).max() < (1 - 1e-4 * alpha) * norm0:
                break
            alpha *= 0.5
        else:
            return s, out, it, "line search failed"
        s, out = s + alpha * ds, trial
        if np.abs(out[0]).max() <= tol * scale:
            status = "converged"
            break
    return s, out, it, status
