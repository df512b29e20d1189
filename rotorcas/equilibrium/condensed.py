"""The rotor's linear statics condensed onto the journal centres, for fast repeated solves.

With the journals held at s, the constrained energy minimum of the linear rotor (eq. 5 with
the journal constraints, as in :mod:`rotorcas.equilibrium.ipopt`) is affine in s and in the tie
offsets b:  D = D_0 + D_b b + D_s s, and likewise the multipliers and the journal forces mu.
One sparse factorisation gives all the columns; then every speed or misalignment of a sweep,
a continuation or a periodic solve costs a Newton solve on 2 unknowns per bearing.  The
equations are those of :func:`rotorcas.static` and the answers agree with it to round-off.
"""

from __future__ import annotations

import weakref
from dataclasses import dataclass

import numpy as np
import scipy.sparse as sp
import scipy.sparse.linalg as spla

from .._cache import cached_for
from ..errors import ConvergenceError
from ..model.assembly import Model
from .common import check_eps_max, film_forces, journal_dofs, journal_newton, journal_start
from .linear import check_supported

__all__ = ["CondensedStatics", "condensed_statics"]


@dataclass(frozen=True)
class _Affine:
    base: np.ndarray
    per_offset: np.ndarray
    per_journal: np.ndarray

    def __call__(self, b: np.ndarray, s: np.ndarray) -> np.ndarray:
        return self.base + self.per_offset @ b + self.per_journal @ s


class CondensedStatics:
    """Affine maps (offsets b, journals s) -> (D, multipliers, journal forces mu).

    Parameters
    ----------
    model : Model
        The assembled rotor (its gravity load is the static load).
    """

    def __init__(self, model: Model) -> None:
        check_supported(model)
        self._model: Model | None = model
        self._model_ref = weakref.ref(model)
        n = model.n_dofs
        jd = journal_dofs(model)
        Cm = model.constraint_matrix
        nc, nj, nt = Cm.shape[0], jd.size, model.ties.shape[0]
        Ej = sp.csr_matrix((np.ones(nj), (np.arange(nj), jd)), shape=(nj, n))
        A = sp.bmat([[model.K, Cm.T, Ej.T], [Cm, None, None], [Ej, None, None]], format="csc")
        lu = spla.splu(A)
        rhs = np.zeros((n + nc + nj, 1 + nt + nj))
        rhs[:n, 0] = model.gravity_load
        nf = model.fixed.size
        rhs[n + nf + np.arange(nt), 1 + np.arange(nt)] = 1.0
        rhs[n + nc + np.arange(nj), 1 + nt + np.arange(nj)] = 1.0
        sol = lu.solve(rhs)
        if not np.all(np.isfinite(sol)):
            raise ConvergenceError("the journal-held statics are singular", solver="splu",
                                   status="singular")

        def affine(rows: slice) -> _Affine:
            return _Affine(sol[rows, 0], sol[rows, 1 : 1 + nt], sol[rows, 1 + nt :])

        self.D = affine(slice(0, n))
        self.lam = affine(slice(n, n + nc))
        self.mu = affine(slice(n + nc, n + nc + nj))
        self.clearances = np.array([brg.clearance for _, _, brg in model.bearings])

    @property
    def model(self) -> Model:
        """The model (held weakly once cached by :func:`condensed_statics`, so that the
        cache does not keep every model of a sweep alive)."""
        model = self._model if self._model is not None else self._model_ref()
        if model is None:
            raise ReferenceError("the model of these condensed statics no longer exists")
        return model

    def solve(self, speed: float, offsets: np.ndarray | None = None, s0: np.ndarray | None = None,
              tol: float = 1e-10, max_iter: int = 100) -> tuple[np.ndarray, np.ndarray, int]:
        """Journal positions ``s`` and displacements ``D`` at ``speed`` for tie ``offsets``
        (default: the model's misalignment).  Raises ConvergenceError like rc.static."""
        s, D, _, it, _ = self.solve_full(speed, offsets, s0, tol, max_iter)
        return s, D, it

    def solve_full(self, speed: float, offsets: np.ndarray | None = None,
                   s0: np.ndarray | None = None, tol: float = 1e-10, max_iter: int = 100
                   ) -> tuple[np.ndarray, np.ndarray, np.ndarray, int, float]:
        """``(s, D, multipliers, iterations, residual)``: as :meth:`solve`, with every
        constraint's multiplier (supports, then ties) and the final film force mismatch."""
        b = self.model.offsets if offsets is None else np.asarray(offsets, dtype=float)
        if not self.model.bearings:  # no film: the journal-held solve is the solution
            s = np.zeros(0)
            return s, self.D(b, s), self.lam(b, s), 0, 0.0
        mu_S = self.mu.per_journal
        if s0 is None:
            s0 = journal_start(self.model, -self.mu(b, np.zeros(mu_S.shape[1])), speed)

        def outer(s: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
            F, J = film_forces(self.model, s, speed)
            return F + self.mu(b, s), J + mu_S

        scale = max(np.abs(self.model.gravity_load).max(), np.abs(self.mu(b, s0)).max(), 1.0)
        s, out, it, status = journal_newton(outer, np.asarray(s0, dtype=float).copy(),
                                            self.clearances, tol, scale, max_iter)
        D = self.D(b, s)
        check_eps_max(self.model, D, speed, "newton")
        if status != "converged":
            raise ConvergenceError(
                f"the condensed static solve did not converge at {speed:g} rad/s",
                solver="newton", status=status)
        return s, D, self.lam(b, s), it, float(np.abs(out[0]).max())


def condensed_statics(model: Model) -> CondensedStatics:
    """The :class:`CondensedStatics` of ``model``, built once per model."""
    def build() -> CondensedStatics:
        statics = CondensedStatics(model)
        statics._model = None  # the cache holds the model weakly: it frees with the model
        return statics

    return cached_for(model, "condensed_statics", build)
