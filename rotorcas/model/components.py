"""The component records a :class:`~rotorcas.model.rotor.Rotor` keeps, one frozen dataclass
per kind, and :class:`ShaftLine`: what the assembly reads of a rotor.

The builder (:mod:`rotorcas.model.rotor`) validates and records; the assembly
(:mod:`rotorcas.model.assembly`) turns a record into matrices.  Both speak of these records,
so that neither needs the other's module to name them.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any, Protocol

import numpy as np

from .material import Material

__all__ = [
    "BearingSpec",
    "CouplingSpec",
    "DiskSpec",
    "MisalignmentSpec",
    "PointMassSpec",
    "ShaftLine",
    "ShaftSpec",
    "SpringSpec",
    "SupportSpec",
    "UnbalanceSpec",
]


@dataclass(frozen=True)
class ShaftSpec:
    """A run of shaft elements between consecutive stations (m)."""

    stations: tuple[float, ...]
    diameter: float
    inner_diameter: float = 0.0
    material: Material | None = None


@dataclass(frozen=True)
class CouplingSpec:
    """The paper's coupling (section 2.2) starting at station ``x``.

    Coupling left half (CLH) from x to x + length/2 and right half (CRH) from there to
    x + length, both short beams of the hub ``diameter``; between them the flexible part CF:
    shear springs ``k_shear`` (N/m, in Y and Z) and rotational springs ``k_rot`` (N m/rad,
    about Y and Z) with no translation-rotation coupling.  The driven shaft must start at
    x + length; its first node is tied to the CRH right node by P^T D = b (b = offsets).
    """

    x: float
    k_shear: tuple[float, float]
    k_rot: tuple[float, float]
    length: float = 0.04
    diameter: float = 0.06
    inner_diameter: float = 0.0
    material: Material | None = None

    @property
    def x_end(self) -> float:
        """Station of the driven shaft's first node, m."""
        return self.x + self.length


@dataclass(frozen=True)
class DiskSpec:
    """A rigid disk: mass (kg), polar and diametral inertia (kg m^2)."""

    x: float
    mass: float
    Ip: float
    Id: float


@dataclass(frozen=True)
class PointMassSpec:
    """A concentrated translational mass, kg."""

    x: float
    mass: float


@dataclass(frozen=True)
class SupportSpec:
    """A rigid support: ``clamped`` fixes translations and rotations, ``pinned`` translations."""

    x: float
    kind: str


@dataclass(frozen=True)
class SpringSpec:
    """A linear spring-damper to ground: 8 translational coefficients, optional rotational."""

    x: float
    kyy: float = 0.0
    kyz: float = 0.0
    kzy: float = 0.0
    kzz: float = 0.0
    cyy: float = 0.0
    cyz: float = 0.0
    czy: float = 0.0
    czz: float = 0.0
    k_rot: float = 0.0
    c_rot: float = 0.0

    @property
    def K(self) -> np.ndarray:
        """Translational stiffness [[kyy, kyz], [kzy, kzz]], N/m."""
        return np.array([[self.kyy, self.kyz], [self.kzy, self.kzz]])

    @property
    def C(self) -> np.ndarray:
        """Translational damping [[cyy, cyz], [czy, czz]], N s/m."""
        return np.array([[self.cyy, self.cyz], [self.czy, self.czz]])


@dataclass(frozen=True)
class BearingSpec:
    """An oil-film bearing at station ``x``; ``model`` computes the film force."""

    x: float
    model: Any


@dataclass(frozen=True)
class UnbalanceSpec:
    """Unbalance ``me`` (kg m) at angle ``phase`` (rad, from +Y towards +Z at t = 0)."""

    x: float
    me: float
    phase: float = 0.0


@dataclass(frozen=True)
class MisalignmentSpec:
    """Offsets of the coupling at ``x``: CRH right node = driven shaft first node + offset.

    ``parallel`` = (y, z) in m, ``angular`` = (rot_y, rot_z) in rad (eq. 1-2).
    """

    x: float
    parallel: tuple[float, float] = (0.0, 0.0)
    angular: tuple[float, float] = (0.0, 0.0)

    @property
    def offsets(self) -> np.ndarray:
        """The four offsets in DOF order (y, z, rot_y, rot_z)."""
        return np.array([*self.parallel, *self.angular], dtype=float)


class ShaftLine(Protocol):
    """What :func:`rotorcas.model.assemble` reads of a rotor: its options and its component
    records (a :class:`~rotorcas.model.rotor.Rotor` is one)."""

    @property
    def material(self) -> Material: ...

    @property
    def beam(self) -> str: ...

    @property
    def gravity(self) -> float: ...

    @property
    def rayleigh(self) -> tuple[float, float]: ...

    @property
    def shafts(self) -> tuple[ShaftSpec, ...]: ...

    @property
    def couplings(self) -> tuple[CouplingSpec, ...]: ...

    @property
    def disks(self) -> tuple[DiskSpec, ...]: ...

    @property
    def point_masses(self) -> tuple[PointMassSpec, ...]: ...

    @property
    def supports(self) -> tuple[SupportSpec, ...]: ...

    @property
    def springs(self) -> tuple[SpringSpec, ...]: ...

    @property
    def unbalances(self) -> tuple[UnbalanceSpec, ...]: ...

    @property
    def misalignments(self) -> tuple[MisalignmentSpec, ...]: ...

    @property
    def bearings(self) -> Sequence[BearingSpec]:
        """The oil-film bearings in axial order."""
        ...
