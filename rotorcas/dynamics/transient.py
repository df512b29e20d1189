"""Transient integration of eq. 28: :func:`simulate` builds the equation of motion around
the static equilibrium (:mod:`rotorcas.dynamics.system`) and :func:`integrate` steps it with
average-acceleration Newmark and a Newton loop per step (the paper's scheme,
:mod:`rotorcas.dynamics.newmark`), CasADi's cvodes or idas, or a fixed-step RK4
(:mod:`rotorcas.dynamics.integrators`), then judges whether the tail is steady
(:mod:`rotorcas.dynamics.spectrum`)."""

from __future__ import annotations

import logging
from typing import Any

import numpy as np

from .._validate import choice, fmt, positive
from ..equilibrium import StaticSolution
from ..errors import ConvergenceError, ModelError
from ..model.rotor import Rotor
from .banded import BandedLU
from .film_memory import FilmHistory, film_history_stats, newmark_memory
from .integrators import rk4_constants, rk4_step, sundials
from .newmark import NEWTON_CAP, newmark_banded, newmark_compiled, use_banded
from .simulation import Simulation
from .spectrum import harmonic_change, period_multiple
from .stepping import Progress, run_chunks
from .system import DynamicSystem, dynamic_system, refuse_memory

__all__ = ["LINEAR_START_FRACTION", "METHODS", "integrate", "refuse_non_finite",
           "refuse_outside_bores", "simulate", "station_signals"]

_log = logging.getLogger(__name__)

METHODS = ("newmark", "cvodes", "idas", "rk4")


#: a linear start whose orbit leaves a bore is scaled to this fraction of the clearance
#: that the static position leaves
LINEAR_START_FRACTION = 0.9


def _linear_start(system: DynamicSystem) -> tuple[np.ndarray, np.ndarray, dict[str, Any]]:
    """The linear steady-state orbit at t = 0, scaled into the bores if it leaves one."""
    X = system.harmonic_response()
    q0, v0 = X.real.copy(), (1j * system.speed * X).real.copy()
    info: dict[str, Any] = {"x0": "linear"}
    journals = system.journals
    if journals is None or system.E.size == 0:
        return q0, v0, info
    xs, clearance = journals
    U = (system.E[: system.journal_rows] @ X).reshape(-1, 2)  # complex (y, z) per journal
    u0 = system.journal_positions.reshape(-1, 2)
    phase = np.exp(1j * np.linspace(0.0, 2 * np.pi, 361))
    orbit = np.real(U[:, :, None] * phase)              # (nb, 2, phases)
    eps = np.hypot(u0[:, :1] + orbit[:, 0], u0[:, 1:] + orbit[:, 1]).max(axis=1) / clearance
    info["x0_eccentricity"] = float(eps.max())
    if eps.max() < 1.0:
        return q0, v0, info
    room = clearance - np.hypot(u0[:, 0], u0[:, 1])
    reach = np.hypot(orbit[:, 0], orbit[:, 1]).max(axis=1)
    scale = float(np.min(LINEAR_START_FRACTION * room / np.maximum(reach, 1e-300)))
    j = int(np.argmax(eps))
    info.update(x0_scale=scale, x0_eccentricity_linear=float(eps[j]), x0=(
        f"linear, scaled by {scale:.3g}: the linear unbalance orbit reaches eccentricity "
        f"{eps[j]:.3g} at the bearing at x={xs[j]:g} m (outside the bore), so the start is "
        f"that orbit scaled to {LINEAR_START_FRACTION:g} of the clearance the static "
        "position leaves in every bore"))
    _log.info("simulate: %s", info["x0"])
    return scale * q0, scale * v0, info


def _initial_state(system: DynamicSystem, x0: Any
                   ) -> tuple[np.ndarray, np.ndarray, dict[str, Any]]:
    n = system.n
    if hasattr(x0, "state") and hasattr(x0, "floquet_multipliers"):  # a PeriodicOrbit
        return (*_initial_state(system, x0.state(0.0))[:2], {"x0": "periodic orbit"})
    if isinstance(x0, str):
        choice("x0", x0, ("equilibrium", "linear"))
        if x0 == "equilibrium":
            return np.zeros(n), np.zeros(n), {"x0": "equilibrium"}
        return _linear_start(system)
    arr = np.asarray(x0, dtype=float).reshape(-1)
    if arr.size != 2 * n or not np.all(np.isfinite(arr)):
        raise ModelError(f"x0 must be 'equilibrium', 'linear' or {2 * n} finite numbers (q, v)")
    return arr[:n].copy(), arr[n:].copy(), {"x0": "given"}


def refuse_non_finite(X: np.ndarray, t: np.ndarray, method: str, system: DynamicSystem
                      ) -> None:
    """Refuse a transient whose states turned non-finite, saying when and where.

    Parameters
    ----------
    X : numpy.ndarray
        ``(n_t, n_states)`` states of the transient, displacements first (``system.n``).
    t : numpy.ndarray
        ``(n_t,)`` times, s.
    method : str
        The integrator's name, for the message and the error's ``solver``.
    system : DynamicSystem
        The system integrated (its journals name the bearings).

    Raises
    ------
    ConvergenceError
        Some state is not finite: the message names the first such time and, at the last
        finite state before it, every journal's bearing and eccentricity
        (``DynamicSystem.journal_report``); ``solver=method``, ``status="non-finite
        state"``.
    """
    bad = ~np.all(np.isfinite(X), axis=1)
    if not np.any(bad):
        return
    k = int(np.argmax(bad))
    last = max(k - 1, 0)
    where = (f": at t={t[last]:.6g} s, the last finite state, "
             f"{system.journal_report(X[last, : system.n])}")
    raise ConvergenceError(
        f"{method} produced a non-finite state at t={t[k]:.6g} s{where} (a journal reaching "
        "its bore makes the film force singular); reduce the unbalance or dt",
        solver=method, status="non-finite state")


def refuse_outside_bores(q: np.ndarray, t: np.ndarray, method: str, system: DynamicSystem
                         ) -> None:
    """Refuse a film-model transient that carried a journal out of its clearance circle.

    The film models are defined inside it (eccentricity ratio < 1; the bore's wall for the
    cylindrical bore), but a lobed or pocket bore's film functions still evaluate past it,
    so cvodes, idas and rk4 can step on there with a finite force that the model does not
    stand behind; Newmark never accepts such a state
    (:class:`~rotorcas.dynamics.newmark.NewtonTest`) and the periodic orbits stop there.
    The Taylor models know no bore and pass.

    Parameters
    ----------
    q : numpy.ndarray
        ``(n_t, system.n)`` displacements of the transient.
    t : numpy.ndarray
        ``(n_t,)`` times, s.
    method : str
        The integrator's name, for the message and the error's ``solver``.
    system : DynamicSystem
        The system integrated.

    Raises
    ------
    ConvergenceError
        Some journal's eccentricity ratio (static position included) reached 1: the message
        names the first such time, the bearing and the eccentricity, and the largest of the
        run; ``solver=method``, ``status="outside the bore"``.
    """
    ecc = system.eccentricity(q) if system.nonlinearity == "film" else None
    if ecc is None or system.journals is None:  # no rotor model, no journals: nothing to judge
        return
    out = np.any(ecc >= 1.0, axis=1)
    if not np.any(out):
        return
    k = int(np.argmax(out))
    j = int(np.argmax(ecc[k]))
    top = np.unravel_index(int(np.argmax(ecc)), ecc.shape)
    xs = system.journals[0]
    raise ConvergenceError(
        f"{method} carried the journal of the bearing at x={xs[j]:g} m out of its clearance "
        f"circle at t={t[k]:.6g} s (eccentricity ratio {ecc[k, j]:.4g}; {ecc[top]:.4g} at the "
        f"bearing at x={xs[top[1]]:g} m at t={t[top[0]]:.6g} s), where its film model is not "
        "defined (the wall of a cylindrical bore; a lobed bore's films are evaluated there but "
        "the model stops at the circle, as Newmark and the periodic orbits do), so the run "
        "from that time has no meaning.  The unbalance drives the journal into its clearance "
        "at this speed (rc.periodic_orbit reports 'no periodic orbit inside the bore'); reduce "
        "the unbalance, or raise the film's capacity (clearance, length, viscosity)",
        solver=method, status="outside the bore")


def station_signals(system: DynamicSystem, q: np.ndarray, qd: np.ndarray
                    ) -> list[tuple[np.ndarray, np.ndarray]]:
    """(displacement, velocity) (n_t, 2) at every journal and unbalance station (at every
    journal of a system built without a rotor model): where steadiness is judged."""
    model = system.model
    if model is None:
        rows = [system.E[i : i + 2] for i in range(0, system.journal_rows, 2)]
    else:
        nodes = sorted({n for n, _, _ in model.bearings} | {n for n, _, _ in model.unbalances})
        rows = [system.T[4 * node : 4 * node + 2] for node in nodes]
    return [(q @ r.T, qd @ r.T) for r in rows]


def _steady(t: np.ndarray, system: DynamicSystem, q: np.ndarray, qd: np.ndarray,
            revolutions: int, steady_tol: float) -> tuple[int | None, float, list[float]]:
    """(period in revolutions or None, harmonic change over that period, mismatch per k)."""
    signals = station_signals(system, q, qd)
    if not signals:
        return None, float("inf"), []
    k, mismatch = period_multiple(t, signals, system.speed, revolutions, steady_tol)
    return k, harmonic_change(t, signals, system.speed, revolutions, k), mismatch


def simulate(
    rotor: Rotor,
    speed: float,
    t_end: float,
    dt: float,
    method: str = "newmark",
    nonlinearity: str = "film",
    x0: Any = "equilibrium",
    equilibrium: StaticSolution | None = None,
    modes: int | None = None,
    rtol: float = 1e-8,
    atol: float = 1e-13,
    newton_iterations: int = NEWTON_CAP,
    revolutions: int = 10,
    steady_tol: float = 5e-3,
    progress: Progress | None = None,
    chunk: int = 500,
    max_steps: int = 500000,
) -> Simulation:
    """Integrate the unbalance response around the static equilibrium (eq. 28).

    Parameters
    ----------
    rotor : Rotor
        With its unbalances, misalignment and bearings.
    speed : float
        Spin speed, rad/s.
    t_end, dt : float
        Duration and step (the output interval for cvodes/idas), s.
    method : {"newmark", "cvodes", "idas", "rk4"}
        Integrator (see the module docstrings).
    nonlinearity : {"film", "quadratic", "quadratic-full", "linear"}
        Bearing model (see :mod:`rotorcas.dynamics.system`).  The default is the full film
        force, as for :func:`rotorcas.periodic_orbit`; ``"quadratic"`` is the paper's model
        (eq. 29-31), a Taylor expansion about the equilibrium that holds for small orbits
        only: with a large orbit near a critical speed it can carry the journal out of its
        bore (the paper's rotor at 666 rad/s), which the film cannot.
    x0 : "equilibrium", "linear", PeriodicOrbit or array (2n,)
        Start at rest at the equilibrium (as the paper), on the linear steady-state orbit, on
        a periodic orbit of the same system (at its t = 0), or at given reduced (q, v).  A
        linear orbit that leaves a bore (eccentricity >= 1 with the static position added)
        is scaled so that it stays within 0.9 of the clearance the static position leaves
        in every bore; ``sim.info["x0"]`` says so and by how much (``"x0_scale"``).
    equilibrium : StaticSolution, optional
        Reuse a static solution of the same speed.
    modes : int, optional
        Craig-Bampton reduction keeping the journals and this many interior modes; its error on
        the journals' receptance is in ``sim.system.reduction_error``.
    rtol, atol : float
        cvodes/idas tolerances (atol in m and m/s).
    newton_iterations : int
        Newmark: the cap on Newton iterations per step.  Every step runs 4 (compiled); a
        step whose last correction exceeds what it can reach (the larger of 1e-9 of the
        largest journal displacement, a thousandth of the step's truncation error estimate
        and a few ulps of the clearance; see :class:`rotorcas.dynamics.newmark.NewtonTest`)
        is redone with 8, 16, ... up to this cap; ConvergenceError if it still fails.
    revolutions : int
        Window (whole revolutions, rounded up to whole periods of the response) of the
        harmonics, the spectral peaks and the steady-state check.
    steady_tol : float
        Steady-state criterion, for the period and the harmonics (see :class:`Simulation`).
    progress : callable, optional
        ``progress(done_steps, total_steps)``, called after each compiled chunk; return False
        to stop.  Ctrl-C also stops cleanly: the result then has ``completed=False``.
    chunk : int
        Steps per compiled chunk.
    max_steps : int
        cvodes/idas: internal steps allowed per output chunk.

    Returns
    -------
    Simulation

    Raises
    ------
    ConvergenceError
        A Newmark step's Newton loop fails at the cap, or the state turns non-finite (the
        message names the bearing, the time and the eccentricity its journal had reached),
        or cvodes/idas fail, or (film model) cvodes/idas/rk4 carry a journal out of its
        clearance circle (``status="outside the bore"``: a lobed bore's film functions
        evaluate there, but the model is defined inside it).

    Examples
    --------
    >>> import numpy as np, rotorcas as rc
    >>> r = rc.Rotor()
    >>> r.shaft(np.linspace(0.0, 0.6, 7), diameter=0.02)
    >>> r.disk(0.3, mass=10.0, Ip=0.1, Id=0.05)
    >>> r.spring(0.0, kyy=1e7, kzz=1e7, cyy=3e3, czz=3e3)
    >>> r.spring(0.6, kyy=1e7, kzz=1e7, cyy=3e3, czz=3e3)
    >>> r.unbalance(0.3, me=1e-4)
    >>> sim = rc.simulate(r, speed=500.0, t_end=0.2, dt=5e-5, nonlinearity="linear",
    ...                   x0="linear", revolutions=5)
    >>> sim.harmonics(0.3, n=3).amplitude.shape, sim.steady
    ((3, 2), True)
    """
    system = dynamic_system(rotor, speed, nonlinearity, equilibrium, modes)
    return integrate(system, t_end, dt, method, x0, rtol, atol, newton_iterations, revolutions,
                     steady_tol, progress, chunk, max_steps)


def integrate(
    system: DynamicSystem,
    t_end: float,
    dt: float,
    method: str = "newmark",
    x0: Any = "equilibrium",
    rtol: float = 1e-8,
    atol: float = 1e-13,
    newton_iterations: int = NEWTON_CAP,
    revolutions: int = 10,
    steady_tol: float = 5e-3,
    progress: Progress | None = None,
    chunk: int = 500,
    max_steps: int = 500000,
) -> Simulation:
    """Integrate an already built :class:`DynamicSystem` (same options as :func:`simulate`)."""
    choice("method", method, METHODS)
    t_end, dt = positive("t_end", t_end), positive("dt", dt)
    if method == "newmark" and (not isinstance(newton_iterations, int | np.integer)
                                or newton_iterations < 1):
        raise ModelError(f"newton_iterations must be a positive integer, got "
                         f"{fmt(newton_iterations)}: Newmark needs at least one Newton iteration "
                         "per step")
    if method == "newmark":
        newton_iterations = int(newton_iterations)
    if method in ("cvodes", "idas"):
        positive("rtol", rtol)
        positive("atol", atol)
    if method != "newmark":
        refuse_memory(system, f"the {method} transient")
    t = _time_grid(t_end, dt)
    n = system.n
    q0, v0, info = _initial_state(system, x0)
    iterations = None
    stats: dict[str, Any] = {}
    films = None
    if method == "newmark":
        q, qd, completed, iterations, stats, films = _newmark(system, q0, v0, t, dt,
                                                              newton_iterations, chunk, progress)
    elif method == "rk4":
        consts = rk4_constants(system, dt)
        X, _, completed = run_chunks(rk4_step(system), np.concatenate([q0, v0]), t, consts,
                                     chunk, progress)
        refuse_non_finite(X, t, "rk4", system)
        q, qd = X[:, :n], X[:, n:]
        refuse_outside_bores(q, t, "rk4", system)
    else:
        # judged chunk by chunk: a run that leaves the bore stops at the chunk where it does
        X, completed, stats = sundials(
            system, method, np.concatenate([q0, v0]), t, rtol, atol, chunk, progress,
            max_steps, check=lambda X, tc: refuse_outside_bores(X[:, :n], tc, method, system))
        q, qd = X[:, :n], X[:, n:]
    tt = t[: q.shape[0]]
    period, change, mismatch = _steady(tt, system, q, qd, revolutions, steady_tol)
    info["period_multiple"] = period
    info["period_mismatch"] = mismatch
    return Simulation(
        t=tt, q=q, qdot=qd, system=system, method=method, completed=bool(completed),
        revolutions=revolutions, steady=bool(period is not None and change <= steady_tol),
        steady_change=change, newton_iterations=iterations, stats=stats, info=info,
        period_multiple=period, films=films,
    )


def _time_grid(t_end: float, dt: float) -> np.ndarray:
    """The output times 0, dt, ..., t_end (a whole number of steps)."""
    n_steps = round(t_end / dt)
    if n_steps < 1 or abs(n_steps * dt - t_end) > 1e-9 * t_end:
        raise ModelError(f"t_end={t_end:g} must be a whole number of steps dt={dt:g}")
    return dt * np.arange(n_steps + 1)


def _newmark(system: DynamicSystem, q0: np.ndarray, v0: np.ndarray, t: np.ndarray, dt: float,
             newton_iterations: int, chunk: int, progress: Progress | None
             ) -> tuple[np.ndarray, np.ndarray, bool, np.ndarray | None, dict[str, Any],
                        FilmHistory | None]:
    """Newmark from (q0, v0), with the banded factorisation where the system's band pays
    and the films' own states marched where a film has one (:mod:`.film_memory`):
    (q, qdot, completed, Newton iterations per step or None, stats, film history or
    None)."""
    n = system.n
    stats: dict[str, Any] = {}
    films = None
    if system.memory:
        run, films = newmark_memory(system, dt, newton_iterations, q0, v0, t, chunk, progress)
        stats["newmark"] = "film memory"
        stats.update(film_history_stats(films))
        return (*_newmark_result(system, run, t, stats), films)
    f0 = system.forcing(np.zeros(1))[0]
    if system.E.size:
        u, v = system.E @ q0, system.E @ v0
        f0 = f0 + system.E.T @ system.f_nl(u, v, system.p).full().ravel()
    x_start = np.concatenate([q0, v0, np.zeros(n)])
    if use_banded(system):
        P, Mv, _, _ = system.sparse
        x_start[2 * n :] = BandedLU(P, Mv).solve(f0 - system.D @ v0 - system.K @ q0)
        run = newmark_banded(system, dt, newton_iterations, x_start, t, chunk, progress)
        stats["newmark"] = "banded"
    else:
        x_start[2 * n :] = np.linalg.solve(system.M, f0 - system.D @ v0 - system.K @ q0)
        run = newmark_compiled(system, dt, newton_iterations, x_start, t, chunk, progress)
        stats["newmark"] = "compiled"
    return (*_newmark_result(system, run, t, stats), films)


def _newmark_result(system: DynamicSystem, run: Any, t: np.ndarray, stats: dict[str, Any]
                    ) -> tuple[np.ndarray, np.ndarray, bool, np.ndarray | None, dict[str, Any]]:
    """(q, qdot, completed, Newton iterations per step or None, stats) of a Newmark run;
    ConvergenceError at a non-finite state."""
    n = system.n
    X = run.X
    refuse_non_finite(X, t, "newmark", system)
    iterations = None
    if system.E.size and run.iterations.size:
        iterations = run.iterations
        stats["newton_iterations_mean"] = float(iterations.mean())
        stats["newton_iterations_max"] = int(iterations.max())
        stats["newton_steps_redone"] = run.redone
    return X[:, :n], X[:, n : 2 * n], run.completed, iterations, stats
