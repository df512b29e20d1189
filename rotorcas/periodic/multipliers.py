"""Floquet multipliers of a periodic orbit from the monodromy of the Radau IIA collocation of
its variational equation: all of them from the dense monodromy of a small model (assembled in
second-order form, :mod:`rotorcas.periodic.monodromy`), the leading ones from the
Craig-Bampton reduction (:mod:`rotorcas.periodic.reduced`) or by Arnoldi on the matrix-free
monodromy of the full model (:mod:`rotorcas.periodic.floquet`).  The orbit enters through its
journals' Fourier coefficients, and the film Jacobians at the collocation points are
interpolated from the Fourier solve's samples where their series has decayed.
"""

from __future__ import annotations

import numpy as np

from ..dynamics.system import DynamicSystem
from ..errors import ModelError
from .collocation import CollocationScheme, IntervalOperators, butcher_nodes
from .first_order import journal_jacobians
from .monodromy import RadauMonodromy
from .orbit import fourier_series

__all__ = ["DENSE_BELOW", "FLOQUET", "JACOBIAN_TAIL", "floquet_multipliers",
           "interpolated_jacobians", "journal_coefficients", "journal_states"]

#: the scheme of the Floquet multipliers (their leading moduli accurate to about 1e-8)
FLOQUET = CollocationScheme(intervals=16, degree=6, points="radau")


def journal_coefficients(U: np.ndarray) -> np.ndarray:
    """Two-sided coefficients (m = 0..H) of journal samples U (2nb, N), N = 2H + 1."""
    N = U.shape[1]
    return (np.fft.fft(U, axis=1) / N)[:, : (N - 1) // 2 + 1]


def journal_states(coef: np.ndarray, w0: float, t: np.ndarray) -> np.ndarray:
    """(len(t), 2 nb2): displacements and velocities of the journals at times t."""
    return np.concatenate([fourier_series(coef.T, w0, t),
                           fourier_series(coef.T, w0, t, derivative=True)], axis=1)


#: below this many reduced coordinates the dense monodromy is cheaper than Arnoldi
DENSE_BELOW = 60


def floquet_multipliers(system: DynamicSystem, period: float, journal_coef: np.ndarray,
                        scheme: CollocationScheme = FLOQUET, dense: bool | None = None,
                        warm: dict[str, np.ndarray] | None = None,
                        jacobian_samples: np.ndarray | None = None,
                        reduced: bool | None = None,
                        route: dict[str, str] | None = None) -> np.ndarray:
    """Floquet multipliers of the orbit whose journals have these Fourier coefficients, from
    the monodromy of the Radau IIA collocation of the variational equation.

    ``dense=True``: every multiplier, from the dense monodromy (O(n^3); for Radau points
    assembled in second-order form by :class:`~rotorcas.periodic.monodromy.RadauMonodromy`,
    for Legendre points by the first-order :class:`IntervalOperators`); ``dense=False``:
    the :data:`~rotorcas.periodic.floquet.LEADING` multipliers of largest modulus by
    Arnoldi on the matrix-free monodromy of the full model (:mod:`rotorcas.periodic.floquet`,
    O(n) per product).  ``dense=None`` (default): dense below :data:`DENSE_BELOW`
    coordinates; above, the leading ones from the Craig-Bampton reduction
    (:mod:`rotorcas.periodic.reduced`: a cost that does not grow with the mesh, leading
    moduli within 6e-8 of the full model's on the benchmark machine) unless
    ``reduced=False``, and by Arnoldi when the reduction does not apply or its guards send
    the decision to the full model.
    ``reduced=True`` asks for the reduced route (ModelError if it cannot serve).  ``warm``
    carries the Arnoldi start from one orbit to the next along a branch; ``route``, a dict,
    receives under "floquet" the route taken.

    ``jacobian_samples`` (N_s, nb2, 2 nb2): the film Jacobians at N_s = 2H + 1 equispaced
    times of the period, as the Fourier solve has them.  Where their trigonometric series has
    decayed (the upper third of its harmonics below :data:`JACOBIAN_TAIL` of its largest
    coefficient: what lies beyond the samples' band folds back onto those harmonics, so this
    bounds the interpolation error of a decaying series), the Jacobians at the collocation
    points are interpolated from them instead of evaluated; otherwise they are evaluated.
    """
    auto = dense is None
    if auto:
        dense = system.n < DENSE_BELOW or system.journal_columns is None
    c = butcher_nodes(scheme)
    h = period / scheme.intervals
    tau = (h * np.arange(scheme.intervals)[:, None] + c[None, :] * h).ravel()
    Jf = None
    if jacobian_samples is not None:
        Jf = interpolated_jacobians(jacobian_samples, 2 * np.pi / period, tau, scheme)
    if Jf is None:
        Y = journal_states(journal_coef, 2 * np.pi / period, tau)
        Jf = journal_jacobians(system, Y, scheme.intervals, c.size)
    if reduced or (auto and not dense and reduced is None and system.E.shape[0]):
        from .floquet import LEADING
        from .reduced import reduced_multipliers

        out = reduced_multipliers(system, period, scheme, Jf, journal_coef.shape[1] - 1,
                                  LEADING)
        if out is not None:
            if route is not None:
                route["floquet"] = "reduced: " + out[1]
            return out[0]
        if reduced:
            raise ModelError("the Craig-Bampton route cannot serve this orbit (Legendre "
                             "points, no supported interior, a basis over its budget, a "
                             "multiplier near the unit circle, or a leading vector that "
                             "fails the residual check on the full model); use "
                             "floquet_multipliers(..., reduced=None)")
        dense = False
    if not dense and system.E.shape[0]:
        from .floquet import leading_multipliers

        if route is not None:
            route["floquet"] = "arnoldi on the full model"
        return leading_multipliers(system, period, scheme, Jf, warm=warm)
    if route is not None:
        route["floquet"] = "dense monodromy"
    ops: IntervalOperators | RadauMonodromy
    if scheme.points == "radau":  # assembled in second-order form, without M^-1
        ops = RadauMonodromy(system, period, scheme)
    else:
        ops = IntervalOperators(system, period, scheme)
    mu = np.linalg.eigvals(ops.monodromy(Jf))
    return mu[np.argsort(-np.abs(mu))]


#: largest relative size of the upper third of the harmonics of the film Jacobians' samples
#: for which the collocation points' Jacobians are interpolated (about the interpolation
#: error).  A random relative error of 1e-10 in the Jacobians moves the paper's leading
#: moduli by 1e-10, two orders below the collocation's own error (about 1e-8); the paper's
#: orbit at 500 rad/s has a tail of 2e-12
JACOBIAN_TAIL = 1e-10


def interpolated_jacobians(samples: np.ndarray, w0: float, tau: np.ndarray,
                            scheme: CollocationScheme) -> np.ndarray | None:
    """Jacobians (N, d, nb2, 2 nb2) at the times ``tau`` from equispaced samples, or None
    when the samples' series has not decayed enough for interpolation."""
    Ns = samples.shape[0]
    if Ns < 5 or Ns % 2 == 0 or samples.shape[1] == 0:
        return None
    H = (Ns - 1) // 2
    coef = (np.fft.fft(samples.reshape(Ns, -1), axis=0) / Ns)[: H + 1]
    amp = np.abs(coef).max(axis=1)
    if amp[H - H // 3 :].max() > JACOBIAN_TAIL * amp.max():
        return None
    d = tau.size // scheme.intervals
    return fourier_series(coef, w0, tau).reshape(scheme.intervals, d, *samples.shape[1:])
