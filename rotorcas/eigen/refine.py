"""One root of the quadratic eigenproblem refined from a nearby estimate, without a full
decomposition: nonlinear inverse iteration on ``P(lambda) = lambda^2 M + lambda D + K``.

Each step factorises the n x n matrix P at the current estimate (banded when the reduced
matrices are, as a shaft line's finite elements make them), so following one tracked branch
between Campbell grid speeds costs a few small factorisations instead of the eigen
decomposition of the 2n x 2n first-order matrix at every speed a root finder visits.
"""

from __future__ import annotations

import functools
from collections.abc import Callable

import numpy as np
import scipy.linalg as sla

__all__ = ["bandwidth", "refine_root", "root_vectors"]

#: Newton steps at most; from a Campbell interpolation the iteration converges in 3 to 5
_MAXIT = 30
#: converged outright when Newton's step is below this many |lambda| (a few ulps)
_CONVERGED = 1e-15
#: below this many |lambda| the steps are at the model's round-off floor: they are then
#: watched for _WATCH more steps, and accepted only if the iterates stay in a small region
#: (noise about the root: the steps' sum, the distance travelled, stays within a few
#: steps) rather than creep one way.  A stiff part's large entries make them creep (the
#: root is not resolved: ~1e-11 per step the same way, 1e-6 off in all): such a root is
#: left to the full decomposition.
_FLOOR = 1e-10
_WATCH = 5
#: ... unless they travel less than this many |lambda| in all (settled at the root)
_SETTLED = 1e-12


def bandwidth(*mats: np.ndarray) -> int:
    """The largest |i - j| over the nonzeros of the matrices (their common band)."""
    pattern = np.zeros(mats[0].shape, dtype=bool)
    for a in mats:
        pattern |= a != 0
    i, j = np.nonzero(pattern)
    return int(np.abs(i - j).max()) if i.size else 0


@functools.lru_cache(maxsize=16)
def _band_entries(n: int, band: int) -> tuple[np.ndarray, np.ndarray]:
    i, j = np.nonzero(np.abs(np.subtract.outer(np.arange(n), np.arange(n))) <= band)
    for a in (i, j):
        a.flags.writeable = False
    return i, j


Solve = Callable[[np.ndarray], np.ndarray]


def _factoriser(M: np.ndarray, D: np.ndarray, K: np.ndarray, band: int | None
                ) -> Callable[[complex], Solve]:
    """``factor(lam)`` -> ``solve(rhs)`` = P(lam)^-1 rhs: the LU of P(lam), banded when the
    band is narrow (LAPACK's getrf/getrs or gbtrf/gbtrs called directly: on these small
    systems the wrappers' checks cost more than the factorisation); raises LinAlgError when
    P(lam) is exactly singular."""
    n = M.shape[0]
    if band is None or 4 * band + 2 >= n:
        getrf, getrs = sla.get_lapack_funcs(("getrf", "getrs"), dtype=complex)

        def dense(lam: complex) -> Solve:
            lu, piv, info = getrf((lam * lam) * M + lam * D + K, overwrite_a=True)
            if info != 0:
                raise np.linalg.LinAlgError("P(lambda) is singular")
            return lambda rhs: np.asarray(getrs(lu, piv, rhs)[0])

        return dense
    gbtrf, gbtrs = sla.get_lapack_funcs(("gbtrf", "gbtrs"), dtype=complex)
    rows, cols = _band_entries(n, band)
    # LAPACK's band storage with band rows above for the fill-in: ab[2 band + i - j, j]
    slot = (2 * band + rows - cols, cols)
    bands = []
    for X in (M, D, K):
        ab = np.zeros((3 * band + 1, n))
        ab[slot] = X[rows, cols]
        bands.append(ab)
    abM, abD, abK = bands

    def banded(lam: complex) -> Solve:
        lu, piv, info = gbtrf((lam * lam) * abM + lam * abD + abK, band, band,
                              overwrite_ab=True)
        if info != 0:
            raise np.linalg.LinAlgError("P(lambda) is singular")
        return lambda rhs: np.asarray(gbtrs(lu, band, band, rhs, piv)[0])

    return banded


def refine_root(M: np.ndarray, D: np.ndarray, K: np.ndarray, lam: complex, v: np.ndarray,
                band: int | None = None) -> tuple[complex, np.ndarray] | None:
    """The root of ``det(lambda^2 M + lambda D + K) = 0`` that nonlinear inverse iteration
    reaches from the estimate ``(lam, v)``, with its (unit) vector; None if it does not
    converge or the vector does not settle (the caller then decomposes in full).

    Each step solves ``P(lam) x = P'(lam) v`` and moves ``lam`` by ``-1 / (v^H x)`` (Newton's
    step on ``v^H P(lam)^-1 P'(lam) v``, quadratically convergent at a simple root).  The
    converged root has a residual ``P(lam) v`` at the round-off of the matrices, the same
    backward accuracy as a root of the inverse first-order form.  Once the steps reach the
    round-off floor (below 1e-10 |lambda|) they are watched for 5 more steps (the root is
    then the mean of those iterates): they must scatter about the root (travel no more than
    3 steps in all) or travel less than 1e-12 |lambda|, not creep one way as they do where
    the floor is too high to resolve the root: then None, not a root of unknown accuracy.

    ``band``: the common bandwidth of M, D, K (:func:`bandwidth`), for banded factorisations.
    """
    factor = _factoriser(M, D, K, band)
    v = np.asarray(v, dtype=complex)
    v = v / np.linalg.norm(v)
    lam = complex(lam)
    steps: list[complex] = []
    iterates: list[complex] = []
    for _ in range(_MAXIT):
        # P'(lam) v by real products: a real matrix times a complex vector is cast whole
        Mv = M @ v.real + 1j * (M @ v.imag)
        rhs = (2.0 * lam) * Mv + (D @ v.real + 1j * (D @ v.imag))
        try:
            x = factor(lam)(rhs)
        except (np.linalg.LinAlgError, ValueError):
            return None  # P(lam) exactly singular: a guess on a root is left to the caller
        den = np.vdot(v, x)
        if not np.isfinite(den) or den == 0:
            return None
        step = 1.0 / den
        lam -= step
        v = x / np.linalg.norm(x)
        if abs(step) <= _CONVERGED * abs(lam):
            return lam, v
        if abs(step) > _FLOOR * abs(lam):
            steps, iterates = [], []
            continue
        steps.append(step)
        iterates.append(lam)
        if len(steps) == _WATCH:
            travel = abs(sum(steps))
            if travel > 3.0 * max(abs(d) for d in steps) and travel > _SETTLED * abs(lam):
                return None  # creeping one way: not resolved
            return complex(np.mean(iterates)), v
    return None


def root_vectors(M: np.ndarray, D: np.ndarray, K: np.ndarray, roots: np.ndarray,
                 others: np.ndarray) -> np.ndarray | None:
    """The (unit) vectors of the given ``roots`` (accurate roots of the quadratic problem,
    e.g. eigenvalues of a full decomposition computed without vectors) by two steps of
    inverse iteration each, as columns; None when a root lies within 1e-4 |lambda| of
    another root in ``others`` (a cluster, whose vectors inverse iteration cannot separate)
    or a vector does not settle.

    With the root accurate to ~1e-13 |lambda| and no other root within 1e-4 |lambda|, each
    step leaves at most 1e-9 of any other vector: two leave the vector at round-off.
    """
    n = M.shape[0]
    out = np.empty((n, roots.size), dtype=complex)
    if roots.size == 0:
        return out
    factor = _factoriser(M, D, K, bandwidth(M, D, K))
    start = np.asarray(np.random.default_rng(1).standard_normal(n), dtype=complex)
    for c, lam in enumerate(roots):
        d = np.abs(others - lam)
        if np.any((d > 0) & (d < 1e-4 * abs(lam))):
            return None
        # P(lam) is singular to working precision at a root: shift off it by a few ulps so
        # that the factorisation never meets an exact zero pivot
        shift = lam * (1.0 + 8 * np.finfo(float).eps)
        try:
            solve = factor(shift)
            x1 = solve(start)
            x1 /= np.linalg.norm(x1)
            x2 = solve(x1)
            x2 /= np.linalg.norm(x2)
        except (np.linalg.LinAlgError, ValueError):
            return None
        if not (np.all(np.isfinite(x2)) and abs(np.vdot(x1, x2)) > 1.0 - 1e-10):
            return None
        out[:, c] = x2
    return out
