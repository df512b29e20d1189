"""Leading Floquet multipliers of a large model from its Craig-Bampton reduction.

Only the journals are nonlinear, so the variational equation of an orbit is the linear rotor
plus periodic film Jacobians at the journal DOFs.  Keeping those DOFs physical and the
interior's fixed-interface modes below a cut-off (:func:`~rotorcas.dynamics.reduction.
fixed_interface_basis`) gives a model whose size follows the bearings and the frequency band
of the orbit, not the mesh; its dense monodromy (:class:`~rotorcas.periodic.monodromy.
RadauMonodromy`, the same collocation as for the full model) then costs the same at any
mesh density.  The cut-off is :data:`CUTOFF` times the orbit's highest harmonic; one
residual-inertia vector per journal DOF stands in for the modes above it (without them the
error falls slowly with the cut-off: 1e-5 on the benchmark machine's 11th multiplier with
58 modes, 5e-7 with them).

This is a modal truncation, so its error is stated and guarded:

- measured against the full model's multipliers (the matrix-free Arnoldi route), the 12
  leading moduli agree to 6e-8 on the benchmark machine at 408 DOFs, 2e-8 at 100 DOFs and
  2e-8 on the paper's example, the complex values to 5e-7, 2e-7 and 6e-7
  (tests/periodic/test_reduced_floquet.py checks 1e-6);
- the leading Floquet vector, lifted to the full model, must be one of its multipliers'
  vectors: its relative residual on the full matrix-free monodromy (one product) must be
  below :data:`RESIDUAL_GUARD`, else the full route is used;
- when the leading modulus is within :data:`NEAR_BOUNDARY` of 1, where a small error could
  change the stability verdict, the full route decides.
"""

from __future__ import annotations

from dataclasses import replace

import numpy as np
import scipy.linalg as sla

from .._cache import cached_for
from ..dynamics.reduction import fixed_interface_basis
from ..dynamics.system import DynamicSystem
from ..errors import ConvergenceError, ModelError
from .collocation import CollocationScheme
from .monodromy import RadauMonodromy

__all__ = ["CUTOFF", "NEAR_BOUNDARY", "RESIDUAL_GUARD", "reduced_multipliers",
           "reduced_system"]

#: fixed-interface modes below CUTOFF x (highest harmonic of the orbit) are kept
CUTOFF = 8.0
#: a leading modulus this close to 1 is left to the full model
NEAR_BOUNDARY = 1e-3
#: largest relative residual of the lifted leading Floquet vector on the full monodromy
RESIDUAL_GUARD = 1e-2
#: the reduction is used only when it keeps fewer than this fraction of the coordinates
WORTHWHILE = 0.9


def reduced_system(system: DynamicSystem, cutoff: float) -> tuple[DynamicSystem, np.ndarray]:
    """The Galerkin projection of ``system`` on its Craig-Bampton basis with every
    fixed-interface mode below ``cutoff`` rad/s, and the basis Psi (q = Psi q_r).

    The journals stay coordinates (the first 2 nb reduced coordinates), so the film
    Jacobians act on the reduced model unchanged."""
    basis = fixed_interface_basis(system, cutoff)
    Psi = basis.Psi
    P, Mv, Dv, Kv = system.sparse
    M, D, K = (Psi.T @ (P.csc(v) @ Psi) for v in (Mv, Dv, Kv))
    nb2 = system.E.shape[0]
    E = np.zeros((nb2, Psi.shape[1]))
    E[np.arange(nb2), np.arange(nb2)] = 1.0
    # T Psi once per (T, basis): every system of a model shares its T
    T = cached_for((system.T, Psi), "T Psi", lambda: system.T @ Psi)
    red = replace(system, M=M, D=D, K=K, T=T, E=E,
                  unbalance=Psi.T @ system.unbalance, reduction=basis.describe(system.n))
    return red, Psi


def reduced_multipliers(system: DynamicSystem, period: float, scheme: CollocationScheme,
                        Jf: np.ndarray, harmonics: int, count: int
                        ) -> tuple[np.ndarray, str] | None:
    """The ``count`` leading multipliers from the reduced model and a description of the
    route, or None when the full model must decide (no supported interior, no real
    reduction, a leading modulus near 1, or the guard's residual too large)."""
    if system.journal_columns is None or harmonics < 1:
        return None
    w0 = 2 * np.pi / period
    try:
        red, Psi = reduced_system(system, CUTOFF * harmonics * w0)
    except (ModelError, ConvergenceError):
        return None
    if red.n >= WORTHWHILE * system.n:
        return None
    ops = RadauMonodromy(red, period, scheme)
    Phi = ops.monodromy(Jf)
    mu = np.linalg.eigvals(Phi)
    mu = mu[np.argsort(-np.abs(mu))]
    if abs(abs(mu[0]) - 1.0) < NEAR_BOUNDARY:
        return None
    # the guard: the lifted leading vector against the full matrix-free monodromy
    from .floquet import SparseMonodromy

    nr = red.n
    vr = _eigenvector(Phi, mu[0])
    v = np.concatenate([Psi @ vr[:nr], Psi @ vr[nr:]])
    full = SparseMonodromy(system, period, scheme, Jf)
    Pv = full.apply(np.column_stack([v.real, v.imag]))
    res = np.linalg.norm(Pv[:, 0] + 1j * Pv[:, 1] - mu[0] * v) / (abs(mu[0]) * np.linalg.norm(v))
    if not res <= RESIDUAL_GUARD:
        return None
    return mu[:count], f"{red.reduction}; leading vector's residual {res:.1e}"


def _eigenvector(A: np.ndarray, mu: complex) -> np.ndarray:
    """The eigenvector of ``A`` for its computed eigenvalue ``mu``: two steps of inverse
    iteration from a fixed start (the shift is exact to rounding, so they converge)."""
    n = A.shape[0]
    lu = sla.lu_factor(A - (mu + 1e-14 * max(abs(mu), 1.0)) * np.eye(n), check_finite=False)
    v = np.ones(n, dtype=complex)
    for _ in range(2):
        v = sla.lu_solve(lu, v, check_finite=False)
        v /= np.linalg.norm(v)
    return v
