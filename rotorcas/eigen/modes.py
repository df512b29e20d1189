"""Eigenvalues of the damped gyroscopic rotor, whirl and the stability verdict.

The constraints (rigid supports, coupling ties) are eliminated exactly with the null-space
basis of the model, so ``M q'' + (C + Omega G) q' + K q = 0`` is solved in the reduced
coordinates as the first-order eigenproblem of ``[[0, I], [-M^-1 K, -M^-1 (C + Omega G)]]``.
Oil-film bearings enter through their stiffness and damping at the static equilibrium of the
same speed (computed unless one is given).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any, ClassVar

import numpy as np
import scipy.sparse as sp

from .._validate import nonnegative
from ..errors import ModelError
from ..model.assembly import Model
from ..model.rotor import Rotor
from ..results import Presenter, Result, register_presenter
from .certify import faster_roots_cannot_grow
from .refine import bandwidth
from .roots import inverse_form, oscillatory, solve_all, solve_sparse

__all__ = ["STABILITY_TOL", "Modes", "ModesPresenter", "linear_system", "lowest_modes", "modal",
           "rigid_body_count"]

#: A root grows (unstable) when Re(lambda) > STABILITY_TOL |lambda|, i.e. its damping ratio
#: is below -STABILITY_TOL: relative to the root itself, never to the stiffest mode.
STABILITY_TOL = 1e-9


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
    lowest_verdict : bool or None
        When only the lowest roots were computed (``all_eigenvalues`` None): False if one of
        them grows; True if none does and every root not computed (all farther from zero,
        as Arnoldi finds the roots nearest zero) is proven not to grow by
        :func:`~rotorcas.eigen.certify.faster_roots_cannot_grow` (from the roots asked, or
        twice or four times as many); None when that proof does not go through.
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
    lowest_verdict: bool | None = None

    @property
    def stable(self) -> bool | None:
        """True when no root grows: Re(lambda) <= 1e-9 |lambda| + its round-off bound for
        every eigenvalue, real ones (a static divergence) included.  When only the lowest
        modes were computed (``n_modes`` on a large model) the verdict on those and a proof
        for the rest (``lowest_verdict``), None (unknown) where the proof does not go
        through: ask ``n_modes=None`` for a verdict from every eigenvalue."""
        if self.all_eigenvalues is None:
            return self.lowest_verdict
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
        DOFs or more) they are then found by shift-invert Arnoldi, and ``stable`` judges
        the roots found and proves the rest cannot grow (the bearings' damping outweighs
        their cross-coupling at those speeds of vibration), or is None where that proof
        fails; without ``n_modes`` every eigenvalue is computed and judged.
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
    shift-invert Arnoldi, as :func:`modal`); ``stable`` is then None (on the Arnoldi path
    as :func:`modal` gives it).  For locating a
    tracked branch's crossing between Campbell grid speeds, where only its frequency,
    damping and shape are needed.  Falls back to :func:`modal` with a rigid-body mode or a
    singular stiffness."""
    speed = nonnegative("speed", speed)
    equilibrium = film_equilibrium(rotor, speed)
    model, Mr, Dr, Kr, T = linear_system(rotor, speed, equilibrium)
    inverse = None
    if Mr.shape[0] < SPARSE_FROM and _rigid_body_count(model, equilibrium) == 0:
        inverse = inverse_form(Mr, Dr, Kr)
    if inverse is None:
        return _modal_vectors(rotor, speed, equilibrium, n_modes, SPARSE_FROM,
                              verdict=False)[0]
    lam, vec = oscillatory(inverse[0], inverse[1])
    lam, vec = lam[:n_modes], vec[:, :n_modes]
    return _modes(model, speed, lam, np.asarray(T @ vec).T)


def film_equilibrium(rotor: Rotor, speed: float) -> Any:
    """The static equilibrium at ``speed`` where the films' coefficients are taken (None
    for a rotor without oil films)."""
    if not rotor.model.bearings:
        return None
    from ..equilibrium import static

    return static(rotor, speed=speed)


def _modal(rotor: Rotor, speed: float, equilibrium: Any, n_modes: int | None,
           sparse_from: int) -> Modes:
    return _modal_vectors(rotor, speed, equilibrium, n_modes, sparse_from)[0]


def _modal_vectors(rotor: Rotor, speed: float, equilibrium: Any, n_modes: int | None,
                   sparse_from: int, verdict: bool = True, spare_pairs: int = 4
                   ) -> tuple[Modes, np.ndarray]:
    """:func:`modal`'s modes and their vectors in the reduced coordinates (columns);
    ``verdict=False``: on the Arnoldi path no stability proof (``stable`` None);
    ``spare_pairs``: see :func:`~rotorcas.eigen.roots.solve_sparse`."""
    model = rotor.model if isinstance(rotor, Rotor) else rotor
    if model.bearings and equilibrium is None:
        if not isinstance(rotor, Rotor):
            raise ModelError("a model with oil-film bearings needs its rotor or equilibrium")
        from ..equilibrium import static

        equilibrium = static(rotor, speed=speed)
    model, Mr, Dr, Kr, T = linear_system(rotor, speed, equilibrium)
    n_rigid = _rigid_body_count(model, equilibrium)
    found = bounds = judged = None
    n = Mr.shape[0]
    if n_modes is not None and n >= sparse_from and 4 * n_modes < n and n_rigid == 0:
        found = solve_sparse(Mr, Dr, Kr, n_modes, spare_pairs)
        if found is not None and verdict:
            judged = _arnoldi_verdict(Mr, Dr, Kr, found[2], found[3], n_modes,
                                      linear_band(model))
    if found is not None:
        lam, vec, _, _ = found
        everything = None
    else:
        everything, vec_all, bounds = solve_all(Mr, Dr, Kr, n_rigid, n_modes)
        lam, vec = oscillatory(everything, vec_all)
    if n_modes is not None:
        lam, vec = lam[:n_modes], vec[:, :n_modes]
    shapes = np.asarray(T @ vec).T
    return _modes(model, speed, lam, shapes, everything, n_rigid, bounds, judged), vec


def _arnoldi_verdict(Mr: np.ndarray, Dr: np.ndarray, Kr: np.ndarray, near: np.ndarray,
                     bounds: np.ndarray, n_modes: int, band: int) -> bool | None:
    """:func:`_lowest_verdict` from Arnoldi's roots for ``n_modes`` (with their round-off
    ``bounds``); where the proof fails, from twice and four times as many roots (a larger
    radius), while they are fewer than a quarter of the DOFs."""
    verdict = _lowest_verdict(Mr, Dr, Kr, near, bounds, band)
    ask = n_modes
    for _ in range(_MORE_ROOTS):
        ask *= 2
        if verdict is not None or 4 * ask >= Mr.shape[0]:
            break
        more = solve_sparse(Mr, Dr, Kr, ask, spare_pairs=1)
        if more is None:
            break
        verdict = _lowest_verdict(Mr, Dr, Kr, more[2], more[3], band)
    return verdict


#: where the proof fails for the roots asked, Arnoldi is asked for twice and four times as
#: many (their radius is then larger) before the verdict is left unknown
_MORE_ROOTS = 2


def _lowest_verdict(Mr: np.ndarray, Dr: np.ndarray, Kr: np.ndarray, near: np.ndarray,
                    bounds: np.ndarray, band: int | None = None) -> bool | None:
    """The verdict from the roots nearest zero (every one Arnoldi found, each with its
    round-off bound): False if one of them grows beyond its bound (the rule of
    :attr:`Modes.stable`), True if none does and the others, all at least as far from zero
    as the farthest found, are proven not to grow; None otherwise."""
    mag = np.abs(near)
    if np.any(near.real > STABILITY_TOL * mag + bounds):
        return False
    # the farthest root found is known to its bound: the proof from just inside it
    far = int(np.argmax(mag))
    R = float(mag[far] - bounds[far])
    proven = faster_roots_cannot_grow(Mr, Dr, Kr, R, STABILITY_TOL, band)
    return True if proven else None


def linear_band(model: Model) -> int:
    """A common bandwidth of the reduced M, C + Omega G and K of :func:`linear_system` at
    every speed and equilibrium (the films' blocks included), once per model."""
    from .._cache import cached_for
    from ..dynamics.system import system_builder

    def build() -> int:
        b = system_builder(model, "linear")
        mats = [np.asarray(x) for x in (b.M, b.K, b.C, b.G)]
        if model.bearings:
            E = np.asarray(b.E)
            films = np.zeros_like(mats[0])
            for j in range(len(model.bearings)):
                Ej = np.abs(E[2 * j : 2 * j + 2]) != 0
                films = films + (Ej.T.astype(float) @ np.ones((2, 2)) @ Ej.astype(float))
            mats.append(films)
        return bandwidth(*mats)

    return int(cached_for(model, "linear_band", build))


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
           bounds: np.ndarray | None = None, verdict: bool | None = None) -> Modes:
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
        lowest_verdict=verdict,
    )


class ModesPresenter(Presenter):
    """Frequencies, damping ratios and whirl; the first four mode shapes drawn."""

    name = "modal"
    units: ClassVar[dict[str, str]] = {"speed": "rad/s"}

    def summary(self, m: Modes) -> dict[str, Any]:
        return {"speed_rad_s": m.speed, "stable": m.stable, "stability_from": verdict_basis(m),
                "modes": [
            {"frequency_rad_s": float(f), "damping_ratio": float(z), "whirl": w}
            for f, z, w in zip(m.frequencies, m.damping_ratios, m.whirl, strict=True)]}

    def table(self, m: Modes) -> dict[str, np.ndarray]:
        return {"frequency_rad_s": m.frequencies, "damping_ratio": m.damping_ratios,
                "whirl_ratio": m.whirl_ratio}

    def figures(self, m: Modes, modes: int = 4, **kw: Any) -> dict[str, Any]:
        """``rotor=``: draw its bearings, disks and supports on the shapes (the run does)."""
        from ..plot import mode_shape_figure

        if not m.frequencies.size:
            return {}
        return {"mode_shapes": mode_shape_figure(m, list(range(min(modes, m.frequencies.size))),
                                                 **kw)}


register_presenter(Modes, ModesPresenter())


def verdict_basis(m: Modes) -> str:
    """What ``m.stable`` was judged from, in words for the summary."""
    if m.all_eigenvalues is not None:
        return "every eigenvalue"
    if m.stable is False:
        return "a growing root among the lowest"
    if m.stable:
        return "the lowest roots, and a proof that the others cannot grow"
    return "unknown: only the lowest roots were computed and the proof for the others failed"
