"""Eigenvalues of the damped gyroscopic rotor, whirl and the stability verdict.

The constraints (rigid supports, coupling ties) are eliminated exactly with the null-space
basis of the model, so ``M q'' + (C + Omega G) q' + K q = 0`` is solved in the reduced
coordinates as the first-order eigenproblem of ``[[0, I], [-M^-1 K, -M^-1 (C + Omega G)]]``.
Oil-film bearings enter through their stiffness and damping at the static equilibrium of the
same speed (computed unless one is given).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np
import scipy.linalg as sla
import scipy.sparse as sp
import scipy.sparse.linalg as spla

from .._validate import nonnegative
from ..errors import ModelError
from ..model.assembly import Model
from ..model.rotor import Rotor
from ..results import Result

__all__ = ["STABILITY_TOL", "Modes", "linear_system", "lowest_modes", "modal",
           "rigid_body_count"]

#: A root grows (unstable) when Re(lambda) > STABILITY_TOL |lambda|, i.e. its damping ratio
#: is below -STABILITY_TOL: relative to the root itself, never to the stiffest mode.
STABILITY_TOL = 1e-9
#: Multiple of the machine epsilon in the round-off bounds of the eigenvalues.
_ROUNDOFF = 100 * np.finfo(float).eps


def linear_system(
    rotor: Rotor | Model, speed: float, equilibrium: Any = None
) -> tuple[Model, np.ndarray, np.ndarray, np.ndarray, sp.csr_matrix]:
    """Reduced ``(model, M, C + Omega G, K, T)`` with bearings linearised at ``equilibrium``.

    Returns dense reduced matrices; ``T`` (sparse) maps reduced to full DOFs.
    """
    from ..dynamics.system import system_builder

    model = rotor.model if isinstance(rotor, Rotor) else rotor
    # the speed-independent reductions T^T (M, K, C, G) T once per model (the builder of
    # the equation of motion); the films add their K, C at the journals
    b = system_builder(model, "linear")
    Kr, Dr = b.K.copy(), b.C + speed * b.G
    if model.bearings:
        if equilibrium is None:
            from ..equilibrium import static

            if not isinstance(rotor, Rotor):
                raise ModelError("a model with oil-film bearings needs its rotor or equilibrium")
            equilibrium = static(rotor, speed=speed)
        for j, brg in enumerate(equilibrium.bearings):
            Ej = b.E[2 * j : 2 * j + 2]
            Kr += Ej.T @ brg.K @ Ej
            Dr += Ej.T @ brg.C @ Ej
    T = model.T
    Mr = b.M
    return model, Mr, Dr, Kr, T


@dataclass(frozen=True, repr=False)
class Modes(Result):
    """Complex modes of the rotor at one speed.

    Attributes
    ----------
    speed : float
        Spin speed, rad/s.
    eigenvalues : ndarray (n,)
        lambda = -zeta w_n + i w_d of the oscillatory modes (Im > 0), ascending in Im.
        Overdamped roots (real, or pairs split by gyroscopic coupling by less than
        ``1e-3 |lambda|``) are left out here, but not from ``all_eigenvalues``.
    frequencies : ndarray (n,)
        Damped natural frequencies Im(lambda), rad/s, ascending.
    damping_ratios : ndarray (n,)
        ``-Re(lambda) / |lambda|``; negative means the mode grows (unstable).
    log_decrements : ndarray (n,)
        -2 pi Re(lambda) / Im(lambda).
    whirl : tuple of str
        "forward" (same sense as the spin, +Y towards +Z) or "backward".
    whirl_ratio : ndarray (n,)
        sum 2 Im(Y conj(Z)) / sum(|Y|^2 + |Z|^2) over the nodes: +1 circular forward,
        -1 circular backward, 0 planar.
    shapes : ndarray (n, n_dofs)
        Complex mode shapes on all DOFs, scaled so the largest translation is 1.
    x : ndarray (n_nodes,)
        Node positions, m (for plotting the shapes).
    all_eigenvalues : ndarray or None
        Every root of the first-order system (real ones and both members of each pair)
        except the rigid-body roots, or None when only the lowest modes were computed.
    rigid_body_modes : int
        Rigid-body modes found from the structure (the rigid motions that the supports,
        springs and films leave free); their zero roots are removed.
    eigenvalue_bounds : ndarray or None
        Round-off bound on each of ``all_eigenvalues``, 1/s.  Without rigid-body modes the
        roots are found as mu = 1/lambda, so the slow modes are exact to round-off whatever
        the stiffest part of the model, and a stiff mode's bound grows as ``|lambda|^2``.
    """

    speed: float
    eigenvalues: np.ndarray
    frequencies: np.ndarray
    damping_ratios: np.ndarray
    log_decrements: np.ndarray
    whirl: tuple[str, ...]
    whirl_ratio: np.ndarray
    shapes: np.ndarray
    x: np.ndarray
    all_eigenvalues: np.ndarray | None = None
    rigid_body_modes: int = 0
    eigenvalue_bounds: np.ndarray | None = None

    @property
    def stable(self) -> bool | None:
        """True when no root grows: Re(lambda) <= 1e-9 |lambda| + its round-off bound for
        every eigenvalue, real ones (a static divergence) included; None (unknown) when only
        the lowest modes were computed (``n_modes`` on a large model: ask ``n_modes=None``
        for a verdict)."""
        if self.all_eigenvalues is None:
            return None
        lam = self.all_eigenvalues
        bound = 0.0 if self.eigenvalue_bounds is None else self.eigenvalue_bounds
        return bool(np.all(lam.real <= STABILITY_TOL * np.abs(lam) + bound))

    @property
    def growth_rate(self) -> float | None:
        """Largest Re(lambda) over every eigenvalue, 1/s (None when not all computed)."""
        if self.all_eigenvalues is None or self.all_eigenvalues.size == 0:
            return None
        return float(self.all_eigenvalues.real.max())

    def shape(self, mode: int, dof: str = "y") -> np.ndarray:
        """The complex shape of ``mode`` along the rotor for DOF ``dof`` (per node)."""
        from ..model.assembly import DOF_NAMES

        k = DOF_NAMES.index(dof)
        return self.shapes[mode, k::4]


def rigid_body_count(model: Model, K_support: sp.spmatrix) -> int:
    """Number of rigid-body modes, from the structure rather than from eigenvalue sizes.

    A rigid motion of the shaft line (y = a + b x, rot_z = b; z = c + d x, rot_y = -d) strains
    no shaft element or coupling, so the rotor has a rigid-body mode exactly when such a
    motion satisfies the constraints (supports, ties) and meets no support stiffness
    ``K_support`` (springs and films).  Both tests are on a 4-column matrix whose columns are
    scaled by their own size, so the verdict does not depend on the stiffest part.
    """
    x = model.x
    R = np.zeros((model.n_dofs, 4))
    R[0::4, 0] = 1.0
    R[0::4, 1] = x
    R[3::4, 1] = 1.0
    R[1::4, 2] = 1.0
    R[1::4, 3] = x
    R[2::4, 3] = -1.0
    if model.K_structure.nnz and np.abs(model.K_structure @ R).max() > 1e-9 * max(
            abs(model.K_structure).max(), 1e-300) * max(1.0, np.abs(x).max()):
        # the line is not one connected elastic body (a floating part): fall back to the
        # rank of the full stiffness
        return _rank_deficiency(model, K_support)
    A = np.vstack([np.asarray(model.constraint_matrix @ R), np.asarray(K_support @ R)])
    A = A / np.maximum(np.abs(A).max(axis=0, keepdims=True), 1e-300)
    sv = np.linalg.svd(A, compute_uv=False) if A.size else np.zeros(0)
    sv = np.concatenate([sv, np.zeros(4 - sv.size)])
    return int(np.sum(sv <= 1e-12 * max(sv.max(), 1e-300))) if sv.max() > 0 else 4


def _rank_deficiency(model: Model, K_support: sp.spmatrix) -> int:
    Kr = model.reduce(model.K_structure + K_support)
    if Kr.size == 0:
        return 0
    w = np.linalg.eigvalsh(0.5 * (Kr + Kr.T))
    return int(np.sum(np.abs(w) <= 1e-12 * np.abs(w).max()))


_Roots = tuple[np.ndarray, np.ndarray, np.ndarray]


def _solve_all(Mr: np.ndarray, Dr: np.ndarray, Kr: np.ndarray, n_rigid: int,
               need: int | None = None) -> _Roots:
    """Every root lambda of det(lambda^2 M + lambda D + K) = 0, its vector and a bound on its
    round-off error (absolute, 1/s), less the 2 n_rigid roots of the rigid-body modes.

    Two factorisations answer for two ends of the spectrum: the direct form (A, or K v =
    w^2 M v) is accurate to ~ eps |lambda_max| in absolute terms, so it resolves the stiff
    modes; the inverse form (mu = 1/lambda: A^-1, or M v = nu K v) to ~ eps / |lambda_min|
    in mu, so it resolves the slow ones whatever the stiffest part of the model, which is
    what a stability verdict needs.  Each root is taken from the form whose bound is the
    smaller there.  Without rigid-body modes both are computed; with them (K singular) only
    the direct form, less its 2 n_rigid smallest roots.  The general direct form's bound is
    one number known from the norm of its matrix, so when every root of the inverse form
    has the smaller bound (the usual case: its bound grows as |lambda|^2 from ~ eps
    |lambda_min|, the direct one is ~ eps |lambda_max|^2) the direct form would give no root
    to the merge and is not decomposed at all: the same roots, one decomposition.

    ``need``: only the lowest ``need`` oscillatory roots need their vectors.  Those are the
    slow roots, taken from the inverse form, so the general direct form is then solved for
    its eigenvalues alone (NaN vectors), and again with vectors should one of those roots
    come from it after all.
    """
    symmetric = not np.any(Dr) and np.allclose(Kr, Kr.T, rtol=0, atol=1e-14 * np.abs(Kr).max())
    if symmetric:
        direct = _direct_symmetric(Mr, Kr)
        inverse = None if n_rigid else _inverse_symmetric(Mr, Kr) or _inverse(Mr, Dr, Kr)
    else:
        first = _first_order(Mr, Dr, Kr)
        inverse = None if n_rigid else _inverse(Mr, Dr, Kr)
        if inverse is not None and (first is None or _inverse_everywhere(inverse, *first)):
            # the direct form would contribute no root to the merge: skip its decomposition
            return _merge(None, inverse) if first is None else _sorted(inverse)
        if need is not None and first is not None and inverse is not None:
            roots = _merge(_direct(Mr, Dr, Kr, vectors=False, first=first), inverse)
            _, vec = _oscillatory(roots[0], roots[1])
            if np.all(np.isfinite(vec[:, :need])):
                return roots
        direct = _direct(Mr, Dr, Kr, first=first) if first is not None else None
    if direct is not None and n_rigid:
        keep = np.argsort(np.abs(direct[0]), kind="stable")[2 * n_rigid :]
        direct = (direct[0][keep], direct[1][:, keep], direct[2][keep])
    return _merge(direct, inverse)


def _inverse_everywhere(inverse: _Roots, A: np.ndarray, bound: float) -> bool:
    """True when :func:`_merge` would take every root from the inverse form: all 2n roots
    are there and each one's bound is below the direct form's (one number, ``bound``, known
    from the norm of A before any decomposition)."""
    return bool(inverse[0].size == A.shape[0] and np.all(inverse[2] < bound))


def _sorted(roots: _Roots) -> _Roots:
    """The roots in the order :func:`_merge` gives the inverse form's (ascending |lambda|)."""
    order = np.argsort(np.abs(roots[0]), kind="stable")
    return roots[0][order], roots[1][:, order], roots[2][order]


def _merge(direct: _Roots | None, inverse: _Roots | None) -> _Roots:
    """Each root from the form whose bound is the smaller there (see :func:`_solve_all`)."""
    if direct is None and inverse is None:
        raise ModelError("the mass matrix is singular and the rotor has a rigid-body mode: "
                         "every DOF needs mass or inertia, or the rotor supports")
    if direct is None or inverse is None:
        return direct or inverse  # type: ignore[return-value]
    # the slow roots from the inverse form while its bound is the smaller, the rest from the
    # direct form (by count, so that no root is lost or doubled at the switch)
    lam_i, vec_i, b_i = inverse
    lam_d, vec_d, b_d = direct
    total = lam_d.size
    take_i = np.flatnonzero(b_i < np.interp(np.abs(lam_i), np.sort(np.abs(lam_d)),
                                            b_d[np.argsort(np.abs(lam_d))]))
    take_i = take_i[np.argsort(np.abs(lam_i[take_i]), kind="stable")][:total]
    rest = np.argsort(-np.abs(lam_d), kind="stable")[: total - take_i.size]
    return (np.concatenate([lam_i[take_i], lam_d[rest]]),
            np.concatenate([vec_i[:, take_i], vec_d[:, rest]], axis=1),
            np.concatenate([b_i[take_i], b_d[rest]]))


def _pairs(w2: np.ndarray, phi: np.ndarray, bound_w2: np.ndarray) -> _Roots:
    """lambda = +-i sqrt(w2) (real +-sqrt(-w2) for w2 < 0) with the bound carried through the
    square root: e / (2 sqrt|w2|), capped at sqrt(e) near zero."""
    root = np.sqrt(w2.astype(complex))
    lam = np.concatenate([1j * root, -1j * root])
    b = bound_w2 / (np.sqrt(np.abs(w2)) + np.sqrt(bound_w2))
    return lam, np.concatenate([phi, phi], axis=1).astype(complex), np.concatenate([b, b])


def _direct_symmetric(Mr: np.ndarray, Kr: np.ndarray) -> _Roots | None:
    try:
        w2, phi = sla.eigh(0.5 * (Kr + Kr.T), 0.5 * (Mr + Mr.T))
    except np.linalg.LinAlgError:
        return None
    e = _ROUNDOFF * max(float(np.abs(w2).max()), 1e-300) if w2.size else 0.0
    return _pairs(w2, phi, np.full(w2.size, e))


def _inverse_symmetric(Mr: np.ndarray, Kr: np.ndarray) -> _Roots | None:
    """M v = nu K v, symmetric-definite when K is positive definite (None otherwise: a
    divergence, left to the general inverse form)."""
    try:
        nu, phi = sla.eigh(0.5 * (Mr + Mr.T), 0.5 * (Kr + Kr.T))
    except np.linalg.LinAlgError:
        return None
    e = _ROUNDOFF * max(float(np.abs(nu).max()), 1e-300)
    ok = nu > e  # nu = 0: a massless coordinate (w infinite)
    w2 = 1.0 / nu[ok]
    return _pairs(w2, phi[:, ok], e * w2**2)


def _first_order(Mr: np.ndarray, Dr: np.ndarray, Kr: np.ndarray
                 ) -> tuple[np.ndarray, float] | None:
    """The direct first-order matrix A = [[0, I], [-M^-1 K, -M^-1 D]] and the round-off
    bound of its eigenvalues (absolute, 1/s), or None when M is singular."""
    n = Mr.shape[0]
    try:
        lu = sla.lu_factor(Mr, check_finite=True)
        if not np.all(np.diag(lu[0]) != 0):
            return None
        Minv_K, Minv_D = sla.lu_solve(lu, Kr), sla.lu_solve(lu, Dr)
    except (np.linalg.LinAlgError, ValueError):
        return None
    A = np.block([[np.zeros((n, n)), np.eye(n)], [-Minv_K, -Minv_D]])
    return A, _ROUNDOFF * float(np.abs(A).sum(axis=0).max())


def _direct(Mr: np.ndarray, Dr: np.ndarray, Kr: np.ndarray, vectors: bool = True,
            first: tuple[np.ndarray, float] | None = None) -> _Roots | None:
    """The roots of the direct form (``first``: its matrix and bound when already built)."""
    n = Mr.shape[0]
    first = first or _first_order(Mr, Dr, Kr)
    if first is None:
        return None
    A, bound = first
    if not vectors:  # eigenvalues alone: a fraction of the cost
        lam = sla.eigvals(A)
        return lam, np.full((n, lam.size), np.nan, dtype=complex), np.full(lam.size, bound)
    lam, vec = sla.eig(A)
    return lam, vec[:n], np.full(lam.size, bound)


def _inverse(Mr: np.ndarray, Dr: np.ndarray, Kr: np.ndarray) -> _Roots | None:
    """mu = 1/lambda, the eigenvalues of A^-1 = [[-K^-1 D, -K^-1 M], [I, 0]]; mu is accurate
    to ~ eps ||A^-1|| and lambda to that times |lambda|^2."""
    n = Mr.shape[0]
    try:
        lu = sla.lu_factor(Kr)
    except (np.linalg.LinAlgError, ValueError):
        return None
    if not (np.all(np.isfinite(lu[0])) and np.all(np.diag(lu[0]) != 0)):
        return None
    Ainv = np.block([[-sla.lu_solve(lu, Dr), -sla.lu_solve(lu, Mr)],
                     [np.eye(n), np.zeros((n, n))]])
    mu, vec = sla.eig(Ainv)
    ok = np.abs(mu) > 0  # mu = 0 only for a massless coordinate (lambda infinite)
    lam = 1.0 / mu[ok]
    e_mu = _ROUNDOFF * float(np.abs(Ainv).sum(axis=0).max())
    return lam, vec[n:, ok], e_mu * np.abs(lam) ** 2


def _oscillatory(lam: np.ndarray, vec: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Keep one root of each oscillatory pair (Im > 0), dropping overdamped roots: real ones
    and pairs that gyroscopic coupling splits by a tiny Im (Im < 1e-3 |lambda|).  The test is
    relative to each root itself, so a slow whirl survives next to a stiff light part."""
    keep = (lam.imag > 0) & (lam.imag > 1e-3 * np.abs(lam))
    lam, vec = lam[keep], vec[:, keep]
    order = np.argsort(lam.imag)
    return lam[order], vec[:, order]


def _solve_sparse(
    Mr: np.ndarray, Dr: np.ndarray, Kr: np.ndarray, n_modes: int
) -> tuple[np.ndarray, np.ndarray] | None:
    """The lowest modes by shift-invert Arnoldi on the pencil (A, B) of the first-order form,
    A = [[0, I], [-K, -D]], B = [[I, 0], [0, M]]; None if the pencil cannot be factorised at
    the shift (a rigid-body mode: then the dense solver is used)."""
    n = Mr.shape[0]
    I = sp.identity(n, format="csc")
    A = sp.bmat([[None, I], [sp.csc_matrix(-Kr), sp.csc_matrix(-Dr)]], format="csc")
    B = sp.bmat([[I, None], [None, sp.csc_matrix(Mr)]], format="csc")
    k = min(2 * n_modes + 8, 2 * n - 2)
    # a fixed start (ARPACK's own is random): the same modes, to the bit, on every call
    v0 = np.random.default_rng(0).standard_normal(2 * n)
    try:
        lam, vec = spla.eigs(A, k=k, M=B, sigma=0.0, which="LM", tol=1e-12, v0=v0)
    except (RuntimeError, spla.ArpackError):
        return None
    lam, vec = _oscillatory(lam, vec[:n])
    if lam.size < n_modes:
        return None
    return lam, vec


def _support_stiffness(model: Model, equilibrium: Any) -> sp.csr_matrix:
    K = (model.K - model.K_structure).tolil()
    if model.bearings and equilibrium is not None:
        for (node, _, _), brg in zip(model.bearings, equilibrium.bearings, strict=True):
            d = model.translation_dofs(node)
            K[np.ix_(d, d)] = K[np.ix_(d, d)].toarray() + brg.K
    return K.tocsr()


def modal(
    rotor: Rotor,
    speed: float,
    equilibrium: Any = None,
    n_modes: int | None = None,
    units: str = "rad/s",
) -> Modes:
    """Damped natural frequencies, damping, whirl, mode shapes and stability at ``speed``.

    Parameters
    ----------
    rotor : Rotor
        The rotor.  Oil-film bearings are linearised at the static equilibrium.
    speed : float
        Spin speed, rad/s (>= 0).
    equilibrium : StaticSolution, optional
        Use these bearing coefficients instead of solving the static problem.
    n_modes : int, optional
        Keep only the lowest ``n_modes`` oscillatory modes.  On a large model (150 reduced
        DOFs or more) they are then found by shift-invert Arnoldi and ``stable`` is None;
        without ``n_modes`` every eigenvalue is computed and judged.
    units : {"rad/s", "rpm", "Hz"}
        Units of ``speed`` (or give a string such as "4775rpm"); results are in rad/s.

    Examples
    --------
    >>> import numpy as np, rotorcas as rc
    >>> rotor = rc.Rotor(beam="euler")
    >>> rotor.shaft(np.linspace(0.0, 1.0, 21), diameter=0.02)
    >>> rotor.support(0.0, "pinned"); rotor.support(1.0, "pinned")
    >>> modes = rc.modal(rotor, speed=0.0, n_modes=2)
    >>> EI, rhoA = rc.STEEL.E * np.pi * 0.02**4 / 64, rc.STEEL.rho * np.pi * 0.01**2
    >>> bool(abs(modes.frequencies[0] / (np.pi**2 * np.sqrt(EI / rhoA)) - 1) < 1e-4)
    True
    >>> modes.stable
    True
    """
    from ..units import parse_speed, to_rad_s

    speed = parse_speed(speed) if isinstance(speed, str) else to_rad_s(speed, units)
    return _modal(rotor, nonnegative("speed", speed), equilibrium, n_modes, SPARSE_FROM)


#: from this many reduced DOFs ``modal(..., n_modes=k)`` finds the lowest modes by Arnoldi
SPARSE_FROM = 150


def lowest_modes(rotor: Rotor, speed: float, n_modes: int) -> Modes:
    """The lowest ``n_modes`` oscillatory modes from the inverse form alone (mu = 1/lambda,
    the form that resolves the slow roots: the same roots as :func:`modal` takes for them),
    one dense eigen decomposition instead of two (from :data:`SPARSE_FROM` reduced DOFs
    shift-invert Arnoldi, as :func:`modal`); ``stable`` is then None.  For locating a
    tracked branch's crossing between Campbell grid speeds, where only its frequency,
    damping and shape are needed.  Falls back to :func:`modal` with a rigid-body mode or a
    singular stiffness."""
    speed = nonnegative("speed", speed)
    model = rotor.model
    equilibrium = None
    if model.bearings:
        from ..equilibrium import static

        equilibrium = static(rotor, speed=speed)
    model, Mr, Dr, Kr, T = linear_system(rotor, speed, equilibrium)
    inverse = None
    if Mr.shape[0] < SPARSE_FROM and _rigid_body_count(model, equilibrium) == 0:
        inverse = _inverse(Mr, Dr, Kr)
    if inverse is None:
        return _modal(rotor, speed, equilibrium, n_modes, SPARSE_FROM)
    lam, vec = _oscillatory(inverse[0], inverse[1])
    lam, vec = lam[:n_modes], vec[:, :n_modes]
    return _modes(model, speed, lam, np.asarray(T @ vec).T)


def _modal(rotor: Rotor, speed: float, equilibrium: Any, n_modes: int | None,
           sparse_from: int) -> Modes:
    return _modal_vectors(rotor, speed, equilibrium, n_modes, sparse_from)[0]


def _modal_vectors(rotor: Rotor, speed: float, equilibrium: Any, n_modes: int | None,
                   sparse_from: int) -> tuple[Modes, np.ndarray]:
    """:func:`modal`'s modes and their vectors in the reduced coordinates (columns)."""
    model = rotor.model if isinstance(rotor, Rotor) else rotor
    if model.bearings and equilibrium is None:
        if not isinstance(rotor, Rotor):
            raise ModelError("a model with oil-film bearings needs its rotor or equilibrium")
        from ..equilibrium import static

        equilibrium = static(rotor, speed=speed)
    model, Mr, Dr, Kr, T = linear_system(rotor, speed, equilibrium)
    n_rigid = _rigid_body_count(model, equilibrium)
    found = None
    n = Mr.shape[0]
    if n_modes is not None and n >= sparse_from and 4 * n_modes < n and n_rigid == 0:
        found = _solve_sparse(Mr, Dr, Kr, n_modes)
    bounds = None
    if found is not None:
        lam, vec = found
        everything = None
    else:
        everything, vec_all, bounds = _solve_all(Mr, Dr, Kr, n_rigid, n_modes)
        lam, vec = _oscillatory(everything, vec_all)
    if n_modes is not None:
        lam, vec = lam[:n_modes], vec[:, :n_modes]
    shapes = np.asarray(T @ vec).T
    return _modes(model, speed, lam, shapes, everything, n_rigid, bounds), vec


def _rigid_body_count(model: Model, equilibrium: Any) -> int:
    """:func:`rigid_body_count` of the model with its films at ``equilibrium``; without
    films it depends on the model alone and is counted once per model."""
    if model.bearings and equilibrium is not None:
        return rigid_body_count(model, _support_stiffness(model, equilibrium))
    from .._cache import cached_for

    return int(cached_for(model, "rigid_body_count", lambda: rigid_body_count(
        model, _support_stiffness(model, None))))


def _modes(model: Model, speed: float, lam: np.ndarray, shapes: np.ndarray,
           everything: np.ndarray | None = None, n_rigid: int = 0,
           bounds: np.ndarray | None = None) -> Modes:
    Y, Z = shapes[:, 0::4], shapes[:, 1::4]
    trans = np.concatenate([Y, Z], axis=1)
    big = np.argmax(np.abs(trans), axis=1) if trans.size else np.zeros(0, dtype=int)
    norm = trans[np.arange(trans.shape[0]), big]
    shapes = shapes / norm[:, None]
    Y, Z = shapes[:, 0::4], shapes[:, 1::4]
    ratio = np.sum(2 * np.imag(Y * np.conj(Z)), axis=1) / np.maximum(
        np.sum(np.abs(Y) ** 2 + np.abs(Z) ** 2, axis=1), 1e-300
    )
    mag = np.abs(lam)
    return Modes(
        speed=float(speed),
        eigenvalues=lam,
        frequencies=lam.imag.copy(),
        damping_ratios=-lam.real / mag,
        log_decrements=-2 * np.pi * lam.real / lam.imag,
        whirl=tuple("forward" if r >= 0 else "backward" for r in ratio),
        whirl_ratio=ratio,
        shapes=shapes,
        x=model.x.copy(),
        all_eigenvalues=everything,
        rigid_body_modes=n_rigid,
        eigenvalue_bounds=bounds,
    )
