"""Average-acceleration Newmark (beta = 1/4, gamma = 1/2) with a Newton loop at each step.

The paper iterates at each step "until the nonlinear force is consistent"; here that loop is
Newton's method with the CasADi Jacobian of the journal forces, and it works on the journal
unknowns alone: with the effective stiffness S = 4 M/dt^2 + 2 D/dt + K factorised once,

    q+ = r + S^-1 B f(u+, u+'),    r = S^-1 (M (4 q/dt^2 + 4 v/dt + a) + D (2 q/dt + v) + F(t+))

so u+ = E q+ solves the 2 nb equations u - E r - W f(u, 2 (u - E q)/dt - E v) = 0 with
W = E S^-1 B.  The step (dense products with the factorised operators plus the small Newton
loop) is one compiled CasADi function; the corrections of every Newton iteration are returned
so the caller can check convergence and report how many iterations a step needed.
"""

from __future__ import annotations

import casadi as ca
import numpy as np
import scipy.linalg as sla

from .._cache import cached_for
from .._compiled import fast
from .stepping import Progress, chunked
from .system import DynamicSystem

__all__ = ["journal_newton_function", "newmark_banded", "newmark_operators", "newmark_step",
           "use_banded"]


def journal_newton_function(system: DynamicSystem, n_newton: int) -> ca.Function:
    """``(ul, Eq, Ev, W, p, dt) -> (f, corrections)``: the Newton loop of one Newmark step on
    the journal unknowns (compiled once per set of bearings, nonlinearity and iterations)."""
    nb2, n_p = system.E.shape[0], system.p.size
    f_nl = system.f_nl

    def build() -> ca.Function:
        ul, Eq, Ev = (ca.SX.sym(s, nb2) for s in ("ul", "Eq", "Ev"))
        W = ca.SX.sym("W", nb2, nb2)
        p = ca.SX.sym("p", n_p)
        dt = ca.SX.sym("dt")
        us = ca.SX.sym("u", nb2)
        G = us - ul - ca.mtimes(W, f_nl(us, 2.0 / dt * (us - Eq) - Ev, p))
        resid = ca.Function("G", [us, ul, Eq, Ev, W, p, dt], [G, ca.jacobian(G, us)])
        u = ul
        corr = []
        for _ in range(n_newton):
            Gk, Jk = resid(u, ul, Eq, Ev, W, p, dt)
            du = -ca.solve(Jk, Gk)
            u = u + du
            corr.append(ca.norm_inf(du))
        f = f_nl(u, 2.0 / dt * (u - Eq) - Ev, p)
        return ca.Function("journal_newton", [ul, Eq, Ev, W, p, dt], [f, ca.vertcat(*corr)],
                           ["ul", "Eq", "Ev", "W", "p", "dt"], ["f", "corrections"])

    return cached_for(f_nl, f"journal_newton:{nb2}:{n_newton}", build)


def newmark_step(system: DynamicSystem, n_newton: int) -> ca.Function:
    """The compiled Newmark step for this system's size, bearings and nonlinearity."""
    n, nb2, n_p = system.n, system.E.shape[0], system.p.size
    f_nl = system.f_nl

    def build() -> ca.Function:
        newton = journal_newton_function(system, n_newton)

        x = ca.MX.sym("x", 3 * n)
        t = ca.MX.sym("t")
        Pq, Pv, Pa = (ca.MX.sym(s, n, n) for s in ("Pq", "Pv", "Pa"))
        c, s = ca.MX.sym("c", n), ca.MX.sym("s", n)
        SB = ca.MX.sym("SB", n, nb2)
        E = ca.MX.sym("E", nb2, n)
        Wm = ca.MX.sym("W", nb2, nb2)
        pm = ca.MX.sym("p", n_p)
        dtm, w = ca.MX.sym("dt"), ca.MX.sym("speed")
        q, v, a = x[:n], x[n : 2 * n], x[2 * n :]
        r = (ca.mtimes(Pq, q) + ca.mtimes(Pv, v) + ca.mtimes(Pa, a)
             + c * ca.cos(w * t) + s * ca.sin(w * t))
        if nb2:
            fj, corr_out = newton(ca.mtimes(E, r), ca.mtimes(E, q), ca.mtimes(E, v), Wm, pm, dtm)
            qn = r + ca.mtimes(SB, fj)
        else:
            qn, corr_out = r, ca.MX.zeros(max(n_newton, 1))
        vn = 2.0 / dtm * (qn - q) - v
        an = 4.0 / dtm**2 * (qn - q - dtm * v) - a
        return ca.Function(
            "newmark_step",
            [x, t, Pq, Pv, Pa, c, s, SB, E, Wm, pm, dtm, w],
            [ca.vertcat(qn, vn, an), corr_out],
            ["x", "t", "Pq", "Pv", "Pa", "c", "s", "SB", "E", "W", "p", "dt", "speed"],
            ["x_next", "corrections"],
        )

    return cached_for(f_nl, f"newmark:{n}:{n_newton}", build)


def newmark_operators(system: DynamicSystem, dt: float) -> list[np.ndarray | float]:
    """Constant inputs of :func:`newmark_step` after one factorisation of S."""
    M, D, K = system.M, system.D, system.K
    S = 4.0 / dt**2 * M + 2.0 / dt * D + K
    lu = sla.lu_factor(S)
    Pq = sla.lu_solve(lu, 4.0 / dt**2 * M + 2.0 / dt * D)
    Pv = sla.lu_solve(lu, 4.0 / dt * M + D)
    Pa = sla.lu_solve(lu, M)
    c = sla.lu_solve(lu, system.unbalance.real)
    s = sla.lu_solve(lu, -system.unbalance.imag)
    E = system.E
    SB = sla.lu_solve(lu, E.T) if E.size else np.zeros((system.n, 0))
    W = E @ SB
    return [Pq, Pv, Pa, c, s, SB, E, W, system.p, dt, system.speed]


#: from this many reduced coordinates (and a narrow band) Newmark steps in Python with a
#: banded factorisation: its O(n) step beats the dense O(n^2) products of the compiled one
BANDED_FROM = 120


def use_banded(system: DynamicSystem) -> bool:
    """Whether :func:`newmark_banded` is the cheaper route for this system."""
    if system.n < BANDED_FROM:
        return False
    P = system.sparse[0]
    return 8 * (P.kl + P.ku) <= system.n


def newmark_banded(system: DynamicSystem, dt: float, n_newton: int, x0: np.ndarray,
                   t: np.ndarray, chunk: int, progress: Progress | None
                   ) -> tuple[np.ndarray, np.ndarray, bool]:
    """The same average-acceleration steps as :func:`newmark_step`, with the effective
    stiffness S = 4 M/dt^2 + 2 D/dt + K factorised once as a banded LU and the linear rotor
    advanced by sparse products and one banded solve per step (O(n)); the Newton loop on
    the journal unknowns is the same compiled function.

    Returns ``(X, corrections, completed)``: X (steps done + 1, 3n) holds (q, v, a).
    """
    n, nb2 = system.n, system.E.shape[0]
    P, Mv, Dv, _ = system.sparse
    Ms, Ds = P.csc(Mv), P.csc(Dv)
    lu = system.factorized(0.0, m=4.0 / dt**2, d=2.0 / dt)
    E = system.E
    SB = lu.solve(E.T.copy()) if nb2 else np.zeros((n, 0))
    W = E @ SB
    fc, fs = system.unbalance.real, -system.unbalance.imag
    newton = fast(journal_newton_function(system, n_newton))
    n_steps = t.size - 1
    X = np.empty((n_steps + 1, 3 * n))
    X[0] = x0
    corr = np.zeros((n_steps, max(n_newton, 1)))
    w, p = system.speed, system.p

    def advance(done: int, m: int) -> None:
        q, v, a = X[done, :n], X[done, n : 2 * n], X[done, 2 * n :]
        for i in range(done, done + m):
            tn = t[i + 1]
            rhs = (Ms @ (4.0 / dt**2 * q + 4.0 / dt * v + a) + Ds @ (2.0 / dt * q + v)
                   + fc * np.cos(w * tn) + fs * np.sin(w * tn))
            qn = lu.solve(rhs)
            if nb2:
                # through buffers: the generic call's conversions cost more than the step (a
                # Ctrl-C raises KeyboardInterrupt when the call returns; chunked() keeps the
                # chunks done)
                fj, cj = newton(E @ qn, E @ q, E @ v, W, p, dt)
                qn = qn + SB @ fj.ravel()
                corr[i] = cj.ravel()
            vn = 2.0 / dt * (qn - q) - v
            an = 4.0 / dt**2 * (qn - q - dt * v) - a
            X[i + 1, :n], X[i + 1, n : 2 * n], X[i + 1, 2 * n :] = qn, vn, an
            q, v, a = qn, vn, an
        state["done"] = done + m

    state = {"done": 0}
    completed = chunked(n_steps, chunk, progress, advance)
    k = state["done"]
    return X[: k + 1], corr[:k], completed
