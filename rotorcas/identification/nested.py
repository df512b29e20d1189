"""The nested approach: states solved per speed by Newton, nested inside the iteration on
the unknowns, exact sensitivities by the implicit function theorem, Gauss-Newton /
Levenberg-Marquardt on the unknowns alone (a reduced-space method: the states are
eliminated, the model is not reduced).

The equations are those of :class:`rotorcas.identification.formulation.SpeedBlock` in physical
states (journal positions s, orbit samples U), assembled here in numpy from one compiled
call of the film force and its Jacobian at all samples (the structure: the static equations
involve s only; the orbit equations couple U through L; every measurement is linear in the
DFT of the journal forces F', in s and in the unbalance).  The tests check the Jacobians
against the CasADi graph of the simultaneous approach.
"""

from __future__ import annotations

import logging
from collections.abc import Callable

import casadi as ca
import numpy as np

from .._cache import cached_for
from ..errors import ConvergenceError
from .formulation import SpeedBlock

__all__ = ["BlockEvaluator", "gauss_newton_finish", "gauss_newton_step", "levenberg_marquardt"]

log = logging.getLogger(__name__)


def _kernel(brg: object, count: int) -> ca.Function:
    def build() -> ca.Function:
        return brg.jacobian_function.map(count, "serial")  # type: ignore[attr-defined]

    return cached_for(brg, f"identify_jac:{count}", build)


class BlockEvaluator:
    """Residuals and exact derivatives of one speed in physical states."""

    def __init__(self, blk: SpeedBlock) -> None:
        self.blk = blk
        f, d, N = blk.fixed, blk.data, blk.N
        u = f.unknowns
        nb2 = f.nb2
        self.nb2, self.N, self.nth = nb2, N, u.size
        nt = f.model.offsets.size
        sel = np.flatnonzero(u.offset_index >= 0)
        self.b_fixed = f.model.offsets.copy()
        self.b_fixed[u.offset_index[sel]] = 0.0
        self.S = np.zeros((nt, u.size))
        self.S[u.offset_index[sel], sel] = 1.0
        # orbit forcing, linear in theta: vec(U_unb) = u0 + Wt theta
        self.unb0 = blk.U_bg.T.ravel()
        self.Wt = np.zeros((nb2 * N, u.size))
        for k, (ic, is_) in enumerate(u.unbalance_index):
            self.Wt[:, ic] = np.real(blk.W_unit[k]).T.ravel()
            self.Wt[:, is_] = -np.imag(blk.W_unit[k]).T.ravel()
        # measurements: r = (r0 + A_F vec(F') + A_s s + A_b b + A_t theta) / sigma
        rows_F, rows_s, rows_b, rows_t, r0, sig = [], [], [], [], [], []
        ph = np.exp(-2j * np.pi * np.outer(np.arange(N), np.arange(blk.H + 1)) / N) / N
        for i in range(len(d)):
            node = f.model.node(d.x[i])
            wdir = np.array([np.cos(d.angle[i]), np.sin(d.angle[i])])
            rr = np.array([4 * node, 4 * node + 1])
            if d.quantity[i] == "static":
                rows_F.append(np.zeros(nb2 * N))
                rows_s.append(wdir @ f.D_s[rr])
                rows_b.append(wdir @ f.D_b[rr])
                rows_t.append(np.zeros(u.size))
                r0.append(wdir @ f.D0[rr] - d.value[i])
                sig.append(d.sigma[i])
                continue
            m = int(d.harmonic[i])
            wp = wdir @ f.T[rr]
            G = wp @ blk.R[m]
            a = 2.0 * np.outer(ph[:, m], G).ravel()  # sample-major, complex
            at = np.zeros(u.size, dtype=complex)
            c0 = 0.0 + 0.0j
            if m == 1:
                c0 = wp @ blk.X_bg
                for k, (ic, is_) in enumerate(u.unbalance_index):
                    xk = wp @ blk.X_unit[:, k]
                    at[ic], at[is_] = xk, 1j * xk
            meas = d.value[i] * np.exp(1j * d.phase[i])
            for part in (np.real, np.imag):
                rows_F.append(part(a))
                rows_s.append(np.zeros(nb2))
                rows_b.append(np.zeros(nt))
                rows_t.append(part(at))
                r0.append(part(c0 - meas))
                sig.append(d.sigma[i])
        inv = 1.0 / np.array(sig)
        self.A_F = np.array(rows_F).reshape(-1, nb2 * N) * inv[:, None]
        self.A_s = np.array(rows_s).reshape(-1, nb2) * inv[:, None]
        A_b = np.array(rows_b).reshape(-1, nt) * inv[:, None]
        self.A_t = np.array(rows_t).reshape(-1, u.size) * inv[:, None] + A_b @ self.S
        self.r0 = np.array(r0) * inv + A_b @ self.b_fixed
        self.kernels = [(_kernel(brg, N + 1)) for _, _, brg in f.model.bearings]
        self.I = np.eye(nb2 * N)

    # -- pieces ----------------------------------------------------------------------------
    def _visc(self, theta: np.ndarray) -> np.ndarray:
        u = self.blk.fixed.unknowns
        v = np.ones(self.nb2 // 2)
        v[list(u.viscosity_bearing)] = theta[u.viscosity_index]
        return v

    def static_films(self, s: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Static film forces F_s (nb2) and dFs/ds as stacked (2, 2) blocks (nb2, 2)."""
        Fs, Js = np.zeros(self.nb2), np.zeros((self.nb2, 2))
        for j, (_, _, brg) in enumerate(self.blk.fixed.model.bearings):
            F, J = brg.jacobian_function(s[2 * j], s[2 * j + 1], 0.0, 0.0, self.blk.speed)
            Fs[2 * j : 2 * j + 2], Js[2 * j : 2 * j + 2] = F.full().ravel(), J.full()[:, :2]
        return Fs, Js

    def films(self, s: np.ndarray, U: np.ndarray) -> tuple[np.ndarray, ...]:
        """Static F_s (nb2), dFs/ds (nb2, 2) blocks; sample F (nb2, N), Jy, Jv (N, nb2, 2)."""
        nb2, N, w = self.nb2, self.N, self.blk.speed
        V = U @ self.blk.Dt.T
        Fs, Js = np.zeros(nb2), np.zeros((nb2, 2))
        F, Jy, Jv = np.zeros((nb2, N)), np.zeros((N, nb2, 2)), np.zeros((N, nb2, 2))
        for j, ker in enumerate(self.kernels):
            y = np.concatenate([[s[2 * j]], s[2 * j] + U[2 * j]])
            z = np.concatenate([[s[2 * j + 1]], s[2 * j + 1] + U[2 * j + 1]])
            yd = np.concatenate([[0.0], V[2 * j]])
            zd = np.concatenate([[0.0], V[2 * j + 1]])
            Fo, Jo = ker(y, z, yd, zd, np.full(N + 1, w))
            Fo, Jo = Fo.full(), Jo.full().reshape(2, N + 1, 4)
            Fs[2 * j : 2 * j + 2], Js[2 * j : 2 * j + 2] = Fo[:, 0], Jo[:, 0, :2]
            F[2 * j : 2 * j + 2] = Fo[:, 1:]
            Jy[:, 2 * j : 2 * j + 2] = Jo[:, 1:, :2].transpose(1, 0, 2)
            Jv[:, 2 * j : 2 * j + 2] = Jo[:, 1:, 2:].transpose(1, 0, 2)
        return Fs, Js, F, Jy, Jv

    def static_residual(self, s: np.ndarray, theta: np.ndarray) -> tuple[np.ndarray, ...]:
        """g_s (N), dg_s/ds, dg_s/dtheta."""
        f = self.blk.fixed
        v = self._visc(theta)
        b = self.b_fixed + self.S @ theta
        Fs, Js = self.static_films(s)
        vr = np.repeat(v, 2)
        g = vr * Fs + f.mu0 + f.mu_b @ b + f.mu_s @ s
        Gs = f.mu_s.copy()
        for j in range(self.nb2 // 2):
            Gs[2 * j : 2 * j + 2, 2 * j : 2 * j + 2] += v[j] * Js[2 * j : 2 * j + 2]
        Gt = f.mu_b @ self.S
        u = f.unknowns
        for i, j in zip(u.viscosity_index, u.viscosity_bearing, strict=True):
            Gt[2 * j : 2 * j + 2, i] += Fs[2 * j : 2 * j + 2]
        return g, Gs, Gt

    def orbit_value(self, s: np.ndarray, U: np.ndarray, theta: np.ndarray) -> np.ndarray:
        """g_d alone (for line searches)."""
        blk = self.blk
        vr = np.repeat(self._visc(theta), 2)
        Fs, _, F, _, _ = self.films(s, U)
        Fp = vr[:, None] * (F - Fs[:, None]) + blk.K_ref @ U + blk.C_ref @ (U @ blk.Dt.T)
        return U.T.ravel() - blk.L @ Fp.T.ravel() - self.unb0 - self.Wt @ theta

    def orbit_residual(self, s: np.ndarray, U: np.ndarray, theta: np.ndarray
                       ) -> tuple[np.ndarray, ...]:
        """g_d, dg_d/dU, dg_d/ds, dg_d/dtheta, F' (vec) and dF'/dU, dF'/ds, dF'/dtheta."""
        blk, nb2, N = self.blk, self.nb2, self.N
        v = self._visc(theta)
        vr = np.repeat(v, 2)
        Fs, Js, F, Jy, Jv = self.films(s, U)
        V = U @ blk.Dt.T
        Fp = vr[:, None] * (F - Fs[:, None]) + blk.K_ref @ U + blk.C_ref @ V
        # block (j, l) of dF'/dU: v (Jy_j delta_jl + Jv_j Dt_jl) + K_r delta_jl + C_r Dt_jl
        Jyb = np.zeros((N, nb2, nb2))
        Jvb = np.zeros((N, nb2, nb2))
        for j in range(nb2 // 2):
            sl = slice(2 * j, 2 * j + 2)
            Jyb[:, sl, sl] = v[j] * Jy[:, sl]
            Jvb[:, sl, sl] = v[j] * Jv[:, sl]
        Jyb += blk.K_ref[None]
        Jvb += blk.C_ref[None]
        dF = np.einsum("jab,jl->jalb", Jvb, blk.Dt)
        dF[np.arange(N), :, np.arange(N), :] += Jyb
        dFdU = dF.reshape(N * nb2, N * nb2)
        # through s (Y = s + U at every sample, the static force subtracted)
        ds_blocks = np.zeros((N, nb2, nb2))
        for j in range(nb2 // 2):
            sl = slice(2 * j, 2 * j + 2)
            ds_blocks[:, sl, sl] = v[j] * (Jy[:, sl] - Js[sl][None])
        dFds = ds_blocks.reshape(N * nb2, nb2)
        dFdt = np.zeros((N * nb2, self.nth))
        u = blk.fixed.unknowns
        for i, j in zip(u.viscosity_index, u.viscosity_bearing, strict=True):
            part = np.zeros((nb2, N))
            part[2 * j : 2 * j + 2] = F[2 * j : 2 * j + 2] - Fs[2 * j : 2 * j + 2, None]
            dFdt[:, i] = part.T.ravel()
        fp = Fp.T.ravel()
        g = U.T.ravel() - blk.L @ fp - self.unb0 - self.Wt @ theta
        return (g, self.I - blk.L @ dFdU, -blk.L @ dFds, -blk.L @ dFdt - self.Wt,
                fp, dFdU, dFds, dFdt)

    # -- solves ----------------------------------------------------------------------------
    def solve_states(self, theta: np.ndarray, s: np.ndarray, U: np.ndarray,
                     tol: float = 1e-12, max_iter: int = 40
                     ) -> tuple[np.ndarray, np.ndarray]:
        """Static journals then orbit samples at ``theta`` by damped Newton from (s, U)."""
        from ..equilibrium.common import step_to_boundary

        f = self.blk.fixed
        clear = f.clear[::2]
        s = s.copy()
        for _ in range(max_iter):
            g, Gs, _ = self.static_residual(s, theta)
            if np.abs(g).max() <= tol * f.force_scale:
                break
            ds = np.linalg.solve(Gs, -g)
            alpha = step_to_boundary(s, ds, clear)
            n0 = np.abs(g).max()
            for _ in range(30):
                if np.abs(self.static_residual(s + alpha * ds, theta)[0]).max() < n0:
                    break
                alpha *= 0.5
            s = s + alpha * ds
        else:
            raise ConvergenceError("identify: the static journals do not converge at "
                                   f"{self.blk.speed:g} rad/s", solver="newton",
                                   status="max_iter")
        U = U.copy()
        scale = max(np.abs(U).max(), 1e-300)
        for _ in range(max_iter):
            out = self.orbit_residual(s, U, theta)
            g, GU = out[0], out[1]
            if np.abs(g).max() <= 1e-11 * scale:
                return s, U
            dU = np.linalg.solve(GU, -g).reshape(self.N, self.nb2).T
            alpha, n0 = 1.0, np.abs(g).max()
            for _ in range(30):
                trial = U + alpha * dU
                eps = np.hypot(*(s[:, None] + trial).reshape(-1, 2, self.N).transpose(1, 0, 2))
                if np.all(eps < clear[:, None] * 0.999) and np.abs(
                        self.orbit_value(s, trial, theta)).max() < n0:
                    break
                alpha *= 0.5
            U = U + alpha * dU
            scale = max(np.abs(U).max(), 1e-300)
        raise ConvergenceError(f"identify: the orbit does not converge at {self.blk.speed:g} "
                               "rad/s", solver="newton", status="max_iter")

    def residuals(self, theta: np.ndarray, s: np.ndarray, U: np.ndarray
                  ) -> tuple[np.ndarray, np.ndarray]:
        """Normalised residuals r and dr/dtheta (physical units) at a solved state."""
        _, Gs, Gt = self.static_residual(s, theta)
        ds = -np.linalg.solve(Gs, Gt)
        _, GU, Gds, Gdt, fp, dFdU, dFds, dFdt = self.orbit_residual(s, U, theta)
        dU = -np.linalg.solve(GU, Gds @ ds + Gdt)
        dfp = dFdU @ dU + dFds @ ds + dFdt
        r = self.r0 + self.A_F @ fp + self.A_s @ s + self.A_t @ theta
        J = self.A_F @ dfp + self.A_s @ ds + self.A_t
        return r, J


def levenberg_marquardt(evals: list[BlockEvaluator], theta: np.ndarray, states: list,
                        lower: np.ndarray, upper: np.ndarray, scale: np.ndarray,
                        max_iter: int = 100, step_tol: float = 1e-6
                        ) -> tuple[np.ndarray, list, np.ndarray, np.ndarray, int, str]:
    """Minimise |r|^2 over theta within bounds.  Returns (theta, states, r, J, iterations,
    status).

    Converged when the full Gauss-Newton step is below ``step_tol`` times the standard
    error of every unknown, or the cost reaches zero.  Near the minimum the cost cannot
    rank the last steps: its round-off (~1e-8 relative: the film force's round-off, 1e-16
    of ~1e3 N, seen through the receptance against the sigma of a 1e-13 m 3X amplitude) is
    larger than the decrease of a step of 1e-4 standard errors, while the step itself,
    J^+ r, is exact to ~1e-7 standard errors.  So once no damped step decreases the cost
    and the step is below 1e-3 standard errors, undamped Gauss-Newton steps finish the
    job, judged by the step's own size (it must shrink), not by the cost.
    """

    def evaluate(th: np.ndarray, st: list) -> tuple[list, np.ndarray, np.ndarray]:
        new = [e.solve_states(th, *x) for e, x in zip(evals, st, strict=True)]
        parts = [e.residuals(th, *x) for e, x in zip(evals, new, strict=True)]
        return new, np.concatenate([p[0] for p in parts]), np.vstack([p[1] for p in parts])

    states, r, J = evaluate(theta, states)
    cost, lam = float(r @ r), 1e-3
    status = "max_iter"
    it = 0
    for it in range(1, max_iter + 1):
        Js = J * scale
        A, gvec = Js.T @ Js, Js.T @ r
        if _stationary(Js, r, theta, lower, upper, scale, step_tol) or cost <= 1e-28:
            status = "converged"
            it -= 1
            break
        diag = np.maximum(np.diag(A), 1e-30 * max(np.diag(A).max(), 1e-300))
        free = ~_active(theta, gvec, lower, upper)
        Af = A[np.ix_(free, free)]
        accepted = False
        for _ in range(30):
            step = np.zeros_like(theta)
            step[free] = -np.linalg.solve(Af + lam * np.diag(diag[free]), gvec[free])
            step *= scale
            trial = np.clip(theta + step, lower, upper)
            try:
                st_new, r_new, J_new = evaluate(trial, states)
            except (ConvergenceError, np.linalg.LinAlgError):
                lam *= 10.0
                continue
            c_new = float(r_new @ r_new)
            if c_new < cost:
                accepted = True
                break
            lam *= 10.0
        if not accepted:
            # the cost's round-off hides decreases of steps this small (see above)
            if not _stationary(Js, r, theta, lower, upper, scale, 1e-3):
                status = "no decrease"
                break
            theta, states, r, J, extra, status = gauss_newton_finish(
                evaluate, theta, states, r, J, lower, upper, scale, step_tol)
            it += extra
            break
        theta, states, r, J, cost = trial, st_new, r_new, J_new, c_new
        lam = max(lam / 10.0, 1e-12)
    else:
        if _stationary(J * scale, r, theta, lower, upper, scale, step_tol):
            status = "converged"
    return theta, states, r, J, it, status


def _active(theta: np.ndarray, g: np.ndarray, lower: np.ndarray, upper: np.ndarray
            ) -> np.ndarray:
    """Unknowns on a bound that the descent direction -g pushes against."""
    return ((theta <= lower) & (g > 0)) | ((theta >= upper) & (g < 0))


def gauss_newton_step(Js: np.ndarray, r: np.ndarray, theta: np.ndarray,
                      lower: np.ndarray, upper: np.ndarray) -> tuple[np.ndarray, float]:
    """The Gauss-Newton step in the unknowns off their active bounds, and its size.

    Parameters
    ----------
    Js : numpy.ndarray
        The Jacobian of the residuals in the scaled unknowns (``J * scale``), m x n.
    r : numpy.ndarray
        The residuals, m.
    theta, lower, upper : numpy.ndarray
        The unknowns and their bounds, n: an unknown on a bound that the descent direction
        pushes against is held there.

    Returns
    -------
    step : numpy.ndarray
        The least-squares step ``-J^+ r`` in the scaled unknowns (0 in the held ones).
    size : float
        Its largest component in standard errors (those of ``(Js^T Js)^-1`` of the free
        unknowns); 0 when every unknown is held.
    """
    step = np.zeros_like(theta)
    free = ~_active(theta, Js.T @ r, lower, upper)
    if not free.any():
        return step, 0.0
    Jf = Js[:, free]
    step[free] = np.linalg.lstsq(Jf, -r, rcond=1e-12)[0]
    se = np.sqrt(np.maximum(np.diag(np.linalg.pinv(Jf.T @ Jf, rcond=1e-12)), 0.0))
    return step, float(np.max(np.abs(step[free]) / np.maximum(se, 1e-300)))


def _stationary(Js: np.ndarray, r: np.ndarray, theta: np.ndarray, lower: np.ndarray,
                upper: np.ndarray, scale: np.ndarray, step_tol: float) -> bool:
    """The Gauss-Newton step in the unknowns off their active bounds (scaled) is below
    step_tol standard errors in every one of them."""
    return gauss_newton_step(Js, r, theta, lower, upper)[1] <= step_tol


def gauss_newton_finish(
        evaluate: Callable[[np.ndarray, list], tuple[list, np.ndarray, np.ndarray]],
        theta: np.ndarray, states: list, r: np.ndarray, J: np.ndarray,
        lower: np.ndarray, upper: np.ndarray, scale: np.ndarray, step_tol: float,
        max_steps: int = 10) -> tuple[np.ndarray, list, np.ndarray, np.ndarray, int, str]:
    """Undamped Gauss-Newton steps from a point within 1e-3 standard errors of the
    minimum, each accepted while the step shrinks (the cost cannot tell them apart).

    The iteration converges linearly (a residual problem; about x50 per step on the paper's
    example), so it goes on to 1e-2 ``step_tol``: stopping at the first step below
    ``step_tol`` would leave up to ``step_tol`` standard errors on the table.

    Parameters
    ----------
    evaluate : callable
        ``evaluate(theta, states) -> (states, r, J)``: the residuals and their Jacobian in
        the unknowns at ``theta``, from the given states.
    theta, states, r, J : numpy.ndarray, list, numpy.ndarray, numpy.ndarray
        The start and its states, residuals and Jacobian.
    lower, upper, scale : numpy.ndarray
        The unknowns' bounds and scales (the steps are clipped to the bounds).
    step_tol : float
        Converged below this many standard errors (see above).
    max_steps : int
        Steps at most.

    Returns
    -------
    tuple
        ``(theta, states, r, J, steps, status)`` at the last accepted step; status is
        "converged" when the step fell below ``step_tol`` (or, as before, stays below 1e-3
        standard errors when the state solves' round-off stops it shrinking), else
        "no decrease".
    """
    prev = np.inf
    for k in range(max_steps + 1):
        step, size = gauss_newton_step(J * scale, r, theta, lower, upper)
        if size <= 1e-2 * step_tol or size >= 0.5 * prev or k == max_steps:
            break
        try:
            trial = np.clip(theta + step * scale, lower, upper)
            states_new, r_new, J_new = evaluate(trial, states)
        except (ConvergenceError, np.linalg.LinAlgError):
            break
        theta, states, r, J, prev = trial, states_new, r_new, J_new, size
    log.debug("levenberg_marquardt: finished by %d Gauss-Newton steps, last step %.3g "
              "standard errors", k, size)
    status = "converged" if size <= 1e-3 else "no decrease"
    return theta, states, r, J, k, status
