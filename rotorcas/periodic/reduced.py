"""Leading Floquet multipliers of a large model from its Craig-Bampton reduction.

Only the journals are nonlinear, so the variational equation of an orbit is the linear rotor
plus periodic film Jacobians at the journal DOFs.  Keeping those DOFs physical and the
interior's fixed-interface modes below a cut-off (:func:`~rotorcas.dynamics.reduction.
fixed_interface_basis`) gives a model whose size follows the bearings and the frequency band
of the orbit, not the mesh; its dense monodromy (:class:`~rotorcas.periodic.monodromy.
RadauMonodromy`, the same collocation as for the full model) then costs the same at any
mesh density.  The cut-off is :data:`CUTOFF` times the larger of the orbit's highest
harmonic and the highest natural frequency among the least-damped modes (a slow orbit's
leading Floquet modes live at the rotor's frequencies, not its harmonics'); one
residual-inertia vector per journal DOF stands in for the modes above it (without them the
error falls slowly with the cut-off: 1e-5 on the benchmark machine's 11th multiplier with
58 modes, 5e-7 with them).

This is a modal truncation, so its error is stated and guarded:

- measured against the full model's multipliers (the matrix-free Arnoldi route), the 12
  leading moduli agree to 6e-8 or better on the benchmark machine at 100 and 408 DOFs from
  60 to 600 rad/s (52-72 modes), the complex values to 5e-7; on the paper's example (forced,
  ``reduced=True``) to 6e-10 and 2e-8 (tests/periodic/test_reduced_floquet.py checks 1e-6);
- the leading Floquet vector, lifted to the full model, must be one of its multipliers'
  vectors: its relative residual on the full matrix-free monodromy (one product) must be
  below :data:`RESIDUAL_GUARD`, else the full route is used (a basis without
  fixed-interface modes is off by 1e-2 and fails it);
- when a returned modulus is within :data:`NEAR_BOUNDARY` of 1, where a small error could
  change the stability verdict, the full route decides.
"""

from __future__ import annotations

from dataclasses import replace

import numpy as np
import scipy.linalg as sla

from .._cache import cached_for
from ..dynamics.reduction import FixedInterfaceBasis, fixed_interface_basis
from ..dynamics.system import DynamicSystem
from ..errors import ConvergenceError, ModelError
from .first_order import FirstOrder
from .monodromy import RadauMonodromy
from .scheme import CollocationScheme

__all__ = ["CUTOFF", "MAX_MODES", "MIN_MODES", "NEAR_BOUNDARY", "RESIDUAL_GUARD",
           "band_frequency", "reduced_multipliers", "reduced_system"]

#: fixed-interface modes below CUTOFF x max(highest harmonic, highest natural frequency of the
#: least-damped modes) are kept
CUTOFF = 8.0
#: and at least this many
MIN_MODES = 8
#: a returned modulus this close to 1 is left to the full model
NEAR_BOUNDARY = 1e-3
#: largest relative residual of the lifted leading Floquet vector on the full monodromy
RESIDUAL_GUARD = 1e-3
#: the reduction is used only when it keeps fewer than this fraction of the coordinates
WORTHWHILE = 0.9
#: and at most this many fixed-interface modes: the dense monodromy of a larger basis costs
#: more than Arnoldi on the full model of a few hundred DOFs (and a rotor without structural
#: damping, whose high interior modes all count as least damped, stops here after one
#: bounded Lanczos run)
MAX_MODES = 100


def reduced_system(system: DynamicSystem, modes: int, cutoff: float = 0.0,
                   most: int | None = None) -> tuple[DynamicSystem, FixedInterfaceBasis]:
    """The Galerkin projection of ``system`` on its Craig-Bampton basis with the lowest
    ``modes`` fixed-interface modes (and every one below ``cutoff`` rad/s; ModelError over
    ``most``), and the basis (q = basis.Psi q_r).

    The journals stay coordinates (the first 2 nb reduced coordinates), so the film
    Jacobians act on the reduced model unchanged."""
    basis = fixed_interface_basis(system, cutoff, modes, most)
    Psi = basis.Psi
    P, Mv, Dv, Kv = system.sparse
    M, D, K = (Psi.T @ (P.csc(v) @ Psi) for v in (Mv, Dv, Kv))
    nb2 = system.E.shape[0]
    E = np.zeros((nb2, Psi.shape[1]))
    E[np.arange(nb2), np.arange(nb2)] = 1.0

    def lifted() -> np.ndarray:
        T = system.T @ Psi
        T.flags.writeable = False
        return T

    T = cached_for((system.T, Psi), "T Psi", lifted)  # every system of a model shares T
    red = replace(system, M=M, D=D, K=K, T=T, E=E,
                  unbalance=Psi.T @ system.unbalance, reduction=basis.describe(system.n))
    return red, basis


def band_frequency(system: DynamicSystem, count: int) -> float:
    """The highest damped natural frequency (rad/s) among the ``2 count`` least-damped
    eigenvalues of the linear ``system`` (the films linearised at the equilibrium): the
    Floquet modes with the largest multipliers live near those frequencies."""
    lam = np.linalg.eigvals(FirstOrder.of(system).A0)
    return float(np.abs(lam[np.argsort(-lam.real)][: 2 * count].imag).max())


def reduced_multipliers(system: DynamicSystem, period: float, scheme: CollocationScheme,
                        Jf: np.ndarray, harmonics: int, count: int
                        ) -> tuple[np.ndarray, str] | None:
    """The ``count`` leading multipliers from the reduced model and a description of the
    route, or None when the full model must decide.

    The basis keeps every fixed-interface mode below :data:`CUTOFF` times the larger of
    the orbit's highest harmonic and the :func:`band_frequency` of the reduced model (so
    that a slow orbit keeps the modes its least-damped Floquet modes need; the cut-off is
    raised until the reduced model's band frequency no longer raises it), and at least
    :data:`MIN_MODES`.  None when: the scheme is not Radau IIA (the dense reduced monodromy
    is assembled for Radau points), the interior is not supported with the journals held,
    the basis would keep :data:`WORTHWHILE` of the coordinates or more than
    :data:`MAX_MODES` modes, a returned modulus is within
    :data:`NEAR_BOUNDARY` of 1, or the lifted leading Floquet vector's residual on the full
    monodromy exceeds :data:`RESIDUAL_GUARD` (a reduction that misses it)."""
    if scheme.points != "radau" or system.journal_columns is None or harmonics < 1:
        return None
    nb2 = system.E.shape[0]
    # nb2 journal DOFs and <= nb2 residual vectors besides the modes
    most = min(int(WORTHWHILE * system.n) - 2 * nb2, MAX_MODES)
    cut = CUTOFF * harmonics * 2 * np.pi / period
    try:
        for _ in range(4):
            red, basis = reduced_system(system, MIN_MODES, cut, most)
            wanted = CUTOFF * band_frequency(red, count)
            if wanted <= cut:
                break
            cut = wanted
        else:
            return None
    except (ModelError, ConvergenceError, np.linalg.LinAlgError):
        return None
    Phi = RadauMonodromy(red, period, scheme).monodromy(Jf)
    mu = np.linalg.eigvals(Phi)
    mu = mu[np.argsort(-np.abs(mu))]
    if np.min(np.abs(np.abs(mu[:count]) - 1.0)) < NEAR_BOUNDARY:
        return None
    # the guard: the lifted leading vector against the full matrix-free monodromy
    from .floquet import SparseMonodromy

    nr, Psi = red.n, basis.Psi
    vr = _eigenvector(Phi, mu[0])
    v = np.concatenate([Psi @ vr[:nr], Psi @ vr[nr:]])
    Pv = SparseMonodromy(system, period, scheme, Jf).apply(np.column_stack([v.real, v.imag]))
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
