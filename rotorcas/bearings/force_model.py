"""What every film-force model offers once it can write its force as a CasADi expression.

:class:`FilmForceModel` turns ``_force_sx`` into compiled functions (force, Jacobian, Hessian,
built once per model and cached), and on top of them the static equilibrium (a damped Newton
solve kept inside the bore) and the linear and quadratic coefficients.
"""

from __future__ import annotations

import math
from functools import cached_property

import casadi as ca
import numpy as np

from .._validate import finite, positive, vector
from ..compiled import fast
from ..errors import ConvergenceError, FilmOverloadError, ModelError
from .results import BearingCoefficients, Equilibrium, QuadraticStiffness, bar_transform

__all__ = ["MAX_ITER", "FilmForceModel"]

_INPUTS = ["y", "z", "ydot", "zdot", "speed"]

# Newton settings: residual relative to |load|; fraction-to-boundary of the reference circle
_TOL = 1e-12
#: Newton iterations of one static solve (each stage of the load continuation has as many)
MAX_ITER = 100
_TAU = 0.99
_ARMIJO = 1e-4
_MAX_HALVINGS = 40
# the centre limit: directions (even, so antipodal pairs cancel), radius / clearance, and a
# phase that keeps the points off the bores' step angles
_CENTRE_DIRECTIONS = 32
_CENTRE_RADIUS = 1e-9
_CENTRE_PHASE = 0.1


class FilmForceModel:
    """Mixin for bearing models; subclasses define the attributes and ``_force_sx`` below.

    Required: ``clearance`` (m), ``eps_max``, ``radius`` (m), ``length`` (m), ``viscosity``
    (Pa s), and ``_force_sx(y, z, ydot, zdot, speed) -> SX (2x1)``.
    """

    clearance: float
    eps_max: float
    radius: float
    length: float
    viscosity: float

    def _force_sx(self, y, z, ydot, zdot, speed):  # pragma: no cover - abstract
        raise NotImplementedError

    # Pickling keeps the defining fields only: the compiled functions (cached properties)
    # are rebuilt where they are needed, e.g. in a sweep's worker process.
    def __getstate__(self) -> dict:
        import dataclasses

        names = {f.name for f in dataclasses.fields(self)}  # type: ignore[arg-type]
        return {k: v for k, v in self.__dict__.items() if k in names}

    def __setstate__(self, state: dict) -> None:
        self.__dict__.update(state)

    # ------------------------------------------------------------------ compiled functions
    @cached_property
    def _graph(self) -> tuple[list[ca.SX], ca.SX]:
        syms = [ca.SX.sym(n) for n in _INPUTS]
        return syms, self._force_sx(*syms)

    @cached_property
    def function(self) -> ca.Function:
        """``film_force(y, z, ydot, zdot, speed) -> F`` (2x1, N), compiled once."""
        syms, F = self._graph
        return ca.Function("film_force", syms, [F], _INPUTS, ["F"])

    @cached_property
    def jacobian_function(self) -> ca.Function:
        """``film_jacobian(y, z, ydot, zdot, speed) -> (F, J)``; J = dF/d[y, z, ydot, zdot]."""
        syms, F = self._graph
        J = ca.jacobian(F, ca.vertcat(*syms[:4]))
        return ca.Function("film_jacobian", syms, [F, J], _INPUTS, ["F", "J"])

    @cached_property
    def hessian_function(self) -> ca.Function:
        """``film_hessian(...) -> (H_Y, H_Z)``: 4x4 Hessians of F_Y, F_Z in [y, z, ydot, zdot]."""
        syms, F = self._graph
        x = ca.vertcat(*syms[:4])
        H = [ca.hessian(F[i], x)[0] for i in range(2)]
        return ca.Function("film_hessian", syms, H, _INPUTS, ["H_Y", "H_Z"])

    # ------------------------------------------------------------------ scales and checks
    def F_eta(self, speed: float) -> float:
        """Force scale ``eta Omega R L^3 / (2 delta^2)``, N.

        The paper's eq. 7c/A5 prints ``eta L^3 Omega / (2 delta^2)``, which lacks the journal
        radius R and is not a force; with R it is, and ``S* = F_J0 / F_eta`` relates to the
        classic Sommerfeld number ``S = (eta N L D / W)(R/delta)^2`` by
        ``S = (D/L)^2 / (2 pi S*)``.
        """
        speed = positive("speed", speed)
        return self.viscosity * speed * self.radius * self.length**3 / (2.0 * self.clearance**2)

    def _check_position(self, y: float, z: float) -> tuple[float, float]:
        y, z = finite("y", y), finite("z", z)
        eps = math.hypot(y, z) / self.clearance
        if eps >= 1.0:
            raise ModelError(
                f"journal position (y, z) = ({y:.6g}, {z:.6g}) m is at or beyond the bore: "
                f"eccentricity ratio |(y, z)|/clearance = {eps:.6g} must be < 1 (minimum film "
                f"thickness {self.clearance * (1.0 - eps):.3g} m <= 0 on the reference circle)"
            )
        return y, z

    # ------------------------------------------------------------------ evaluation
    def force(self, y: float, z: float, ydot: float, zdot: float, speed: float) -> np.ndarray:
        """Film force on the journal ``(F_Y, F_Z)``, N, at position (m) and velocity (m/s)."""
        y, z = self._check_position(y, z)
        ydot, zdot = finite("ydot", ydot), finite("zdot", zdot)
        speed = positive("speed", speed)
        return fast(self.function)(y, z, ydot, zdot, speed)[0].reshape(2)

    def equilibrium(
        self, load: tuple[float, float], speed: float, guess: tuple[float, float] | None = None
    ) -> Equilibrium:
        """Static journal position under an external ``load`` (N, on the journal) at ``speed``.

        Damped Newton on ``F_film(y, z, 0, 0) + load = 0`` with the exact CasADi Jacobian.
        Iterates stay inside the reference circle: each step is cut to 99 % of the way to
        ``|j| = clearance`` (fraction to the boundary) and then halved until the residual norm
        decreases (Armijo).  Without ``guess`` it starts cold at eccentricity 0.5 in the load
        direction turned 45 deg in the direction of rotation (a typical attitude); should that
        fail, it ramps the load up from 5 % (load continuation), which follows the branch a
        slowly applied load would.  A ``guess`` (y, z) in m gets no such fallback.

        Raises
        ------
        ModelError
            Zero or non-finite load, non-positive speed, or a load the film cannot carry below
            ``eps_max`` (the solution, or the continuation path, passes ``eps_max``, or the
            equilibrium branch folds back before it).
        ConvergenceError
            Newton failed (``solver="newton"``; status "max_iter", "line_search",
            "singular_jacobian" or, if even 0.01 % of the load failed in the continuation,
            "continuation_stalled").
        """
        w = vector("load", load, 2)
        wn = float(np.linalg.norm(w))
        if wn == 0.0:
            raise ModelError("load must be nonzero, got (0, 0) N: the attitude is undefined")
        speed = positive("speed", speed)
        if guess is None:
            ang = math.atan2(w[1], w[0]) + 0.25 * math.pi
            u0 = 0.5 * np.array([math.cos(ang), math.sin(ang)])
        else:
            u0 = np.asarray(self._check_position(*vector("guess", guess, 2))) / self.clearance
        u, rn, it, status = self._newton(u0, w, speed)
        if rn > _TOL and guess is None:
            # Ramp the load up from a small fraction, each stage starting from the previous
            # equilibrium: slower, but it follows the branch a slowly applied load follows.
            u, rn, it, status, lam = self.load_continuation(u0, w, speed, it)
            if status == "continuation_stalled" and lam > 0.0:
                # the branch turns back (a fold of the load curve) before eps_max
                raise ModelError(
                    f"load {tuple(float(x) for x in w)} N at speed {speed} rad/s is more than "
                    f"the film carries in that direction below eps_max = {self.eps_max}: the "
                    f"equilibrium branch turns back near {lam * np.linalg.norm(w):.4g} N "
                    f"(eccentricity {np.linalg.norm(u):.4f})"
                )
        eps = float(np.linalg.norm(u))
        if eps > self.eps_max + 1e-9:  # round-off at a load that needs exactly eps_max
            self._capacity_error(w, speed, eps)
        if rn > _TOL:
            raise ConvergenceError(
                f"static equilibrium of {self!r} under load {tuple(float(x) for x in w)} N at "
                f"speed {speed} rad/s "
                f"did not converge (residual {rn:.3g} at eccentricity {eps:.4f}); try a guess",
                solver="newton",
                status=status,
            )
        wn = float(np.linalg.norm(w))
        delta = self.clearance
        y, z = float(u[0] * delta), float(u[1] * delta)
        F = self.force(y, z, 0.0, 0.0, speed)
        load_angle = math.atan2(w[1], w[0])
        attitude = math.remainder(math.atan2(z, y) - load_angle, 2.0 * math.pi)
        f_eta = self.F_eta(speed)
        s_star = wn / f_eta
        sommerfeld = (2.0 * self.radius / self.length) ** 2 / (2.0 * math.pi * s_star)
        return Equilibrium(
            y=y,
            z=z,
            eccentricity=eps,
            attitude=attitude,
            gamma0=attitude - 0.5 * math.pi,
            theta=math.atan2(F[1], F[0]),
            force=F,
            load=w,
            speed=speed,
            F_eta=f_eta,
            S_star=s_star,
            sommerfeld=sommerfeld,
            iterations=it,
            residual=rn,
        )

    def _newton(self, u, w, speed):
        """Damped Newton in u = (y, z)/clearance; returns (u, |r|, iterations, status)."""
        delta, wn, jac = self.clearance, float(np.linalg.norm(w)), fast(self.jacobian_function)

        def residual(u):
            F, J = jac(u[0] * delta, u[1] * delta, 0.0, 0.0, speed)
            return (F.reshape(2) + w) / wn, J[:, :2] * (delta / wn)

        r, J = residual(u)
        rn = float(np.linalg.norm(r))
        for it in range(MAX_ITER):
            if rn <= _TOL:
                return u, rn, it, "converged"
            # the 2x2 step by Cramer's rule (a general solve costs more than the film call, and
            # an exactly singular J gives a non-finite step here instead of an exception)
            det = J[0, 0] * J[1, 1] - J[0, 1] * J[1, 0]
            with np.errstate(divide="ignore", invalid="ignore"):
                d = np.array([r[1] * J[0, 1] - r[0] * J[1, 1],
                              r[0] * J[1, 0] - r[1] * J[0, 0]]) / det
            if not np.all(np.isfinite(d)):
                return u, rn, it, "singular_jacobian"
            ud, dd = float(u @ d), float(d @ d)
            alpha_b = (-ud + math.sqrt(ud**2 + dd * (1.0 - u @ u))) / dd
            alpha = min(1.0, _TAU * alpha_b)
            for _ in range(_MAX_HALVINGS):
                r_new, J_new = residual(u + alpha * d)
                rn_new = float(np.linalg.norm(r_new))
                if np.isfinite(rn_new) and rn_new <= (1.0 - _ARMIJO * alpha) * rn:
                    break
                alpha *= 0.5
            else:
                return u, rn, it, "line_search"
            u, r, J, rn = u + alpha * d, r_new, J_new, rn_new
        return u, rn, MAX_ITER, "converged" if rn <= _TOL else "max_iter"

    def load_continuation(self, u0: np.ndarray, w: np.ndarray, speed: float, spent: int = 0
                          ) -> tuple[np.ndarray, float, int, str, float]:
        """Static equilibrium under ``w`` by load continuation: :meth:`equilibrium`'s
        fallback when its cold-start Newton solve fails.

        Solves under ``lam w`` for lam from 0.05 up to 1, each stage a damped Newton solve
        (as :meth:`equilibrium`'s) from the previous stage's equilibrium; the step in lam
        doubles (up to 0.5) after a stage converges and halves after one fails, down to
        1e-4.  It stops as soon as an accepted stage lies beyond ``eps_max``: the full load
        would too.

        Parameters
        ----------
        u0 : numpy.ndarray
            Start of the first stage, ``(y, z) / clearance``, inside the bore.
        w : numpy.ndarray
            The external load on the journal ``(W_Y, W_Z)``, N, nonzero.
        speed : float
            Spin speed, rad/s, > 0.
        spent : int
            Newton iterations already spent (added to the count returned).

        Returns
        -------
        u : numpy.ndarray
            The last accepted stage's position ``(y, z) / clearance``.
        residual : float
            Its Newton residual relative to ``|w|`` (<= 1e-12) when ``status`` is
            "converged", else inf.
        iterations : int
            ``spent`` plus the Newton iterations of every stage.
        status : str
            "converged" (lam reached 1), "beyond_eps_max" (a stage beyond ``eps_max``) or
            "continuation_stalled" (the step in lam fell below 1e-4).
        lam : float
            The largest fraction of the load solved (0 if not even the first stage was).
        """
        lam, step, u, total = 0.0, 0.05, u0, spent
        while step > 1e-4:
            trial = min(1.0, lam + step)
            u_new, rn, it, _ = self._newton(u, trial * w, speed)
            total += it
            if rn <= _TOL:
                lam, u = trial, u_new
                if lam == 1.0:
                    return u, rn, total, "converged", lam
                if np.linalg.norm(u) > self.eps_max:
                    return u, math.inf, total, "beyond_eps_max", lam
                step = min(2.0 * step, 0.5)
            else:
                step *= 0.5
        return u, math.inf, total, "continuation_stalled", lam

    def _capacity_error(self, w: np.ndarray, speed: float, eps: float) -> None:
        raise FilmOverloadError(
            f"load {tuple(float(x) for x in w)} N at speed {speed} rad/s needs an eccentricity "
            f"ratio above eps_max = {self.eps_max} (reached {eps:.4f}): the film cannot carry it; "
            f"raise the speed, the viscosity or eps_max",
            solver="equilibrium", status="eps_max exceeded",
        )

    def _centre_limit(self, speed: float) -> tuple[np.ndarray, np.ndarray]:
        """Jacobian (2x4) and position Hessians (2x2x2) at the centre, averaged over the
        directions of approach (see :meth:`coefficients`)."""
        r = _CENTRE_RADIUS * self.clearance
        J, H = np.zeros((2, 4)), np.zeros((2, 2, 2))
        for k in range(_CENTRE_DIRECTIONS):
            a = _CENTRE_PHASE + 2.0 * math.pi * k / _CENTRE_DIRECTIONS
            y, z = r * math.cos(a), r * math.sin(a)
            J += fast(self.jacobian_function)(y, z, 0.0, 0.0, speed)[1]
            H += np.stack([h[:2, :2] for h in fast(self.hessian_function)(y, z, 0.0, 0.0, speed)])
        return J / _CENTRE_DIRECTIONS, H / _CENTRE_DIRECTIONS

    def coefficients(
        self, y: float, z: float, speed: float, ydot: float = 0.0, zdot: float = 0.0
    ) -> BearingCoefficients:
        """Stiffness, damping and quadratic stiffness at the state, by CasADi derivatives.

        ``K_ij = -dF_i/dx_j``, ``C_ij = -dF_i/dxdot_j`` in (Y, Z) and in the (Ybar, Zbar) frame
        whose Zbar axis points along the static film force at (y, z) (zero velocity); the six
        eq. 17b coefficients ``-1/2 d2 F_bar_i / dx_bar_j dx_bar_k`` come from the exact
        Hessian with respect to position at the given state.

        At the bearing centre at rest (``y = z = ydot = zdot = 0``) the cavitation boundary
        is undetermined and the film force of a bore with an arc about the centre
        (cylindrical, pocket) is only positively homogeneous there, so its derivatives are
        taken as their limits averaged over the directions of approach: the mean of the
        Jacobian and Hessian at 32 equally spaced points on a circle of radius 1e-9
        clearance (an error of order 1e-9 relative).  The
        mean Jacobian over a small circle is the least-squares linear fit of the force on
        that circle (a describing function); where the force is linear to first order (the
        cylindrical bore: ``K = Omega c0 [[0, 1], [-1, 0]]``, ``C = 2 c0 I``, ``c0 = pi R eta
        L^3 / (4 delta^3)`` for the short bearing) it is the exact derivative.  With no
        static force there (cylindrical bore), theta is 0 by convention.
        """
        y, z = self._check_position(y, z)
        ydot, zdot = finite("ydot", ydot), finite("zdot", zdot)
        speed = positive("speed", speed)
        F = fast(self.function)(y, z, ydot, zdot, speed)[0]
        if y == 0.0 and z == 0.0 and ydot == 0.0 and zdot == 0.0:
            J, H = self._centre_limit(speed)
        else:
            J = fast(self.jacobian_function)(y, z, ydot, zdot, speed)[1]
            H = np.stack([h[:2, :2]
                          for h in fast(self.hessian_function)(y, z, ydot, zdot, speed)])
        F0 = (F if ydot == 0.0 and zdot == 0.0
              else fast(self.function)(y, z, 0.0, 0.0, speed)[0]).reshape(2)
        theta = math.atan2(F0[1], F0[0])
        T = bar_transform(theta)
        K, C = -J[:, :2], -J[:, 2:]
        Hb = np.einsum("ia,abc,jb,kc->ijk", T, H, T, T)
        k = -0.5 * Hb
        quad = QuadraticStiffness(
            theta=theta,
            k_y_yy=float(k[0, 0, 0]),
            k_y_yz=float(k[0, 0, 1]),
            k_y_zz=float(k[0, 1, 1]),
            k_z_yy=float(k[1, 0, 0]),
            k_z_yz=float(k[1, 0, 1]),
            k_z_zz=float(k[1, 1, 1]),
        )
        return BearingCoefficients(
            y=y,
            z=z,
            ydot=ydot,
            zdot=zdot,
            speed=speed,
            theta=theta,
            force=F.reshape(2),
            K=K,
            C=C,
            K_bar=T @ K @ T.T,
            C_bar=T @ C @ T.T,
            T=T,
            quadratic=quad,
        )
