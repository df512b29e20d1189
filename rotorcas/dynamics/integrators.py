"""First-order integrators of eq. 28: CasADi's cvodes and idas, and a fixed-step RK4 check.

State x = (q, v).  cvodes integrates the ODE q' = v, v' = M^-1 (F(t) + B f_nl - D v - K q)
(BDF, Newton on the dense Jacobian CasADi derives); idas integrates the semi-explicit DAE with
the accelerations a as algebraic variables, M a + D v + K q = F(t) + B f_nl.  Both return the
state on the fixed output grid and raise ConvergenceError when SUNDIALS gives up.  rk4 is the
explicit fixed-step Runge-Kutta scheme the paper used to verify its Newmark results; it
refuses a step beyond its stability limit instead of returning an exploding answer.
"""

from __future__ import annotations

import re
from collections.abc import Callable
from typing import Any

import casadi as ca
import numpy as np

from .._cache import cached_for
from ..errors import ConvergenceError, ModelError
from .stepping import Progress, chunked, outputs_or_interrupt
from .system import DynamicSystem

__all__ = ["rk4_stability_limit", "rk4_step", "sundials"]


def _accel_parts(system: DynamicSystem) -> tuple[np.ndarray, ...]:
    Minv = np.linalg.inv(system.M)
    return (-Minv @ system.K, -Minv @ system.D, Minv @ system.unbalance.real,
            -Minv @ system.unbalance.imag, Minv @ system.E.T)


def rk4_stability_limit(system: DynamicSystem) -> float:
    """Largest stable RK4 step for the linear part: 2.78 / max|lambda| (the real-axis bound,
    slightly below the imaginary-axis bound 2 sqrt 2)."""
    Aq, Av, *_ = _accel_parts(system)
    n = system.n
    A = np.block([[np.zeros((n, n)), np.eye(n)], [Aq, Av]])
    return 2.78 / float(np.max(np.abs(np.linalg.eigvals(A))))


def rk4_step(system: DynamicSystem) -> ca.Function:
    """Compiled RK4 step ``(x, t, Aq, Av, fc, fs, MB, E, p, dt, speed) -> x_next``."""
    n, nb2, n_p = system.n, system.E.shape[0], system.p.size
    f_nl = system.f_nl

    def build() -> ca.Function:
        x = ca.MX.sym("x", 2 * n)
        t = ca.MX.sym("t")
        Aq, Av = ca.MX.sym("Aq", n, n), ca.MX.sym("Av", n, n)
        fc, fs = ca.MX.sym("fc", n), ca.MX.sym("fs", n)
        MB = ca.MX.sym("MB", n, nb2)
        E = ca.MX.sym("E", nb2, n)
        p = ca.MX.sym("p", n_p)
        dt, w = ca.MX.sym("dt"), ca.MX.sym("speed")

        def rhs(tt: ca.MX, xx: ca.MX) -> ca.MX:
            q, v = xx[:n], xx[n:]
            acc = ca.mtimes(Aq, q) + ca.mtimes(Av, v) + fc * ca.cos(w * tt) + fs * ca.sin(w * tt)
            if nb2:
                acc = acc + ca.mtimes(MB, f_nl(ca.mtimes(E, q), ca.mtimes(E, v), p))
            return ca.vertcat(v, acc)

        k1 = rhs(t - dt, x)
        k2 = rhs(t - dt / 2, x + dt / 2 * k1)
        k3 = rhs(t - dt / 2, x + dt / 2 * k2)
        k4 = rhs(t, x + dt * k3)
        xn = x + dt / 6 * (k1 + 2 * k2 + 2 * k3 + k4)
        return ca.Function("rk4_step", [x, t, Aq, Av, fc, fs, MB, E, p, dt, w], [xn],
                           ["x", "t", "Aq", "Av", "fc", "fs", "MB", "E", "p", "dt", "speed"],
                           ["x_next"])

    return cached_for(f_nl, f"rk4:{n}", build)


def rk4_constants(system: DynamicSystem, dt: float) -> list[Any]:
    """Constant inputs of :func:`rk4_step` after checking the stability limit."""
    limit = rk4_stability_limit(system)
    if dt > limit:
        raise ModelError(
            f"rk4 is unstable at dt={dt:g} s: the model's fastest mode needs dt <= {limit:.3g} s; "
            "use a smaller dt, a Craig-Bampton reduction (modes=...) that drops the stiff "
            "modes, or method='newmark' / 'cvodes'"
        )
    return [*_accel_parts(system), system.E, system.p, dt, system.speed]


def sundials(
    system: DynamicSystem,
    method: str,
    x0: np.ndarray,
    t: np.ndarray,
    rtol: float,
    atol: float,
    chunk: int = 2000,
    progress: Progress | None = None,
    max_steps: int = 500000,
    check: Callable[[np.ndarray, np.ndarray], None] | None = None,
) -> tuple[np.ndarray, bool, dict[str, Any]]:
    """Integrate with CasADi's ``cvodes`` or ``idas`` and return the states on ``t``.

    ``check(X, t)``, if given, judges every chunk as it ends (its states, the chunk's start
    included, and their times) and may raise to stop the run there."""
    n, nb2 = system.n, system.E.shape[0]
    Aq, Av, fc, fs, MB = _accel_parts(system)
    xs = ca.SX.sym("x", 2 * n)
    toff = ca.SX.sym("t_offset")
    tt = ca.SX.sym("t")
    q, v = xs[:n], xs[n:]
    w = system.speed
    E = ca.DM(system.E)
    fnl = system.f_nl(ca.mtimes(E, q), ca.mtimes(E, v), system.p) if nb2 else None
    T = tt + toff
    opts = {"abstol": atol, "reltol": rtol, "max_num_steps": int(max_steps),
            "error_on_fail": True}
    acc = (ca.mtimes(ca.DM(Aq), q) + ca.mtimes(ca.DM(Av), v) + ca.DM(fc) * ca.cos(w * T)
           + ca.DM(fs) * ca.sin(w * T))
    if fnl is not None:
        acc = acc + ca.mtimes(ca.DM(MB), fnl)
    if method == "cvodes":
        dae = {"x": xs, "p": toff, "t": tt, "ode": ca.vertcat(v, acc)}
    else:
        opts["calc_ic"] = True
        opts["suppress_algebraic"] = True
        a = ca.SX.sym("a", n)
        Fu = (ca.DM(system.unbalance.real) * ca.cos(w * T)
              - ca.DM(system.unbalance.imag) * ca.sin(w * T))
        if fnl is not None:
            Fu = Fu + ca.mtimes(E.T, fnl)
        alg = (ca.mtimes(ca.DM(system.M), a) + ca.mtimes(ca.DM(system.D), v)
               + ca.mtimes(ca.DM(system.K), q) - Fu)
        dae = {"x": xs, "z": a, "p": toff, "t": tt, "ode": ca.vertcat(v, a), "alg": alg}
    integrators: dict[int, ca.Function] = {}
    out = [np.asarray(x0, dtype=float).reshape(1, -1)]
    x = out[0].ravel()
    # consistent initial accelerations: the start of idas's own initial-condition search
    state = {"x": x, "z": ca.Function("acc", [xs, toff, tt], [acc])(x, t[0], 0.0).full().ravel()}
    stats: dict[str, Any] = {"n_steps": 0}

    def advance(done: int, m: int) -> None:
        grid = t[done + 1 : done + 1 + m] - t[done]
        if method == "idas" and done > 0:
            # later chunks start from a consistent state: give IDAS its derivative
            # (v, a) instead of letting its initial-condition search wander
            F = ca.integrator("eq28", method, dae, 0.0, grid,
                              {**opts, "calc_ic": False,
                               "init_xdot": list(np.concatenate([state["x"][n:],
                                                                 state["z"]]))})
        else:
            if m not in integrators:
                integrators[m] = ca.integrator("eq28", method, dae, 0.0, grid, opts)
            F = integrators[m]
        args = {"x0": state["x"], "p": t[done]}
        if method == "idas":
            args["z0"] = state["z"]
        try:
            res = F(**args)
        except RuntimeError as exc:
            flag = re.search(r'returned "([A-Z_]+)"', str(exc))
            where = f"at t={t[done]:.6g} s {system.journal_report(state['x'][:n])}"
            hint = "loosen rtol/atol, raise max_steps or check the model"
            if system.nonlinearity == "film":
                # past a wall the film force is singular or not a number: the integrator's
                # step shrinks to nothing (CV_TOO_MUCH_WORK) or fails on the NaN
                hint += ("; or a journal was driven to its wall, where the film force is "
                         "singular (Newmark, method='newmark', names the bearing and the "
                         "time; reduce the unbalance)")
            raise ConvergenceError(
                f"{method} failed between t={t[done]:.6g} s and t={t[done + m]:.6g} s "
                f"({exc}); {where}; {hint}",
                solver=method, status=flag.group(1) if flag else "failure",
            ) from None
        outputs_or_interrupt([res.get("xf")] + ([res.get("zf")] if method == "idas" else []))
        X = res["xf"].full().T
        if method == "idas":
            state["z"] = res["zf"].full()[:, -1]
        nsteps = F.stats().get("nsteps", 0)
        stats["n_steps"] += int(sum(nsteps) if isinstance(nsteps, list) else nsteps)
        if check is not None:
            check(np.vstack([state["x"], X]), t[done : done + m + 1])
        out.append(X)
        state["x"] = X[-1]

    completed = chunked(t.size - 1, chunk, progress, advance)
    return np.vstack(out), completed, stats
