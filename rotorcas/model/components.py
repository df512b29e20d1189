"""The component records a :class:`~rotorcas.model.rotor.Rotor` keeps, one frozen dataclass
per kind, and :class:`ShaftLine`: what the assembly reads of a rotor.

The builder (:mod:`rotorcas.model.rotor`) validates and records; the assembly
(:mod:`rotorcas.model.assembly`) turns a record into matrices.  Both speak of these records,
so that neither needs the other's module to name them.  Each field declares, once, its
problem-file kind, unit, help and the physical range the builder checks
(:func:`rotorcas.schema.param`): the component tables of a problem file, their writer and
their documentation derive from them (:mod:`rotorcas.model.files`).
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any, Protocol

import numpy as np

from ..schema import LIST, NUM, PAIR, STR, TABLE, param
from .checks import RANGES
from .material import Material

__all__ = [
    "SUPPORTS",
    "BearingSpec",
    "CouplingSpec",
    "DampingSpec",
    "DiskSpec",
    "MisalignmentSpec",
    "PointMassSpec",
    "ShaftLine",
    "ShaftSpec",
    "SpringSpec",
    "SupportSpec",
    "UnbalanceSpec",
]


def _at(help: str = "station along X") -> Any:
    """The ``x`` of a component: a station, checked by the builder against the range."""
    return param(kind=NUM, range=RANGES["station"], signed=True, help=help)


_MATERIAL_HELP = ("its own material, {E, rho, nu, name} as in [material] (default: the "
                  "rotor's)")


@dataclass(frozen=True)
class ShaftSpec:
    """A run of shaft elements between consecutive stations (m)."""

    stations: tuple[float, ...] = param(
        kind=LIST, range=RANGES["station"], signed=True,
        help="stations along X, strictly increasing: one element between consecutive ones")
    diameter: float = param(kind=NUM, range=RANGES["diameter"], help="outer diameter")
    inner_diameter: float = param(0.0, kind=NUM, range=RANGES["diameter"], zero=True,
                                  help="bore of a hollow shaft (0: solid), < diameter")
    material: Material | None = param(None, kind=TABLE, record=Material, help=_MATERIAL_HELP)


@dataclass(frozen=True)
class CouplingSpec:
    """The paper's coupling (section 2.2) starting at station ``x``.

    Coupling left half (CLH) from x to x + length/2 and right half (CRH) from there to
    x + length, both short beams of the hub ``diameter``; between them the flexible part CF:
    shear springs ``k_shear`` (N/m, in Y and Z) and rotational springs ``k_rot`` (N m/rad,
    about Y and Z) with no translation-rotation coupling.  The driven shaft must start at
    x + length; its first node is tied to the CRH right node by P^T D = b (b = offsets).
    """

    x: float = _at("station of the coupling's left end (where the driving shaft ends)")
    k_shear: tuple[float, float] = param(
        kind=PAIR, range=RANGES["k_shear"],
        help="shear stiffness of the flexible part: one value for Y and Z, or [Y, Z]")
    k_rot: tuple[float, float] = param(
        kind=PAIR, range=RANGES["k_rot"],
        help="rotational stiffness of the flexible part: one value, or [about Y, about Z]")
    length: float = param(0.04, kind=NUM, range=RANGES["element"],
                          help="CLH + CRH: the driven shaft starts at x + length")
    diameter: float = param(0.06, kind=NUM, range=RANGES["diameter"],
                            help="hub diameter of the two halves")
    inner_diameter: float = param(0.0, kind=NUM, range=RANGES["diameter"], zero=True,
                                  help="bore of the halves (0: solid), < diameter")
    material: Material | None = param(None, kind=TABLE, record=Material, help=_MATERIAL_HELP)

    @property
    def x_end(self) -> float:
        """Station of the driven shaft's first node, m."""
        return self.x + self.length


@dataclass(frozen=True)
class DiskSpec:
    """A rigid disk: mass (kg), polar and diametral inertia (kg m^2)."""

    x: float = _at()
    mass: float = param(kind=NUM, range=RANGES["mass"], zero=True, help="mass")
    Ip: float = param(kind=NUM, range=RANGES["inertia"], zero=True,
                      help="polar moment of inertia (about X)")
    Id: float = param(kind=NUM, range=RANGES["inertia"], zero=True,
                      help="diametral moment of inertia (about Y and Z)")


@dataclass(frozen=True)
class PointMassSpec:
    """A concentrated translational mass, kg."""

    x: float = _at()
    mass: float = param(kind=NUM, range=RANGES["mass"],
                        help="mass acting on the translations only")


#: the kinds of rigid support
SUPPORTS = ("clamped", "pinned")


@dataclass(frozen=True)
class SupportSpec:
    """A rigid support: ``clamped`` fixes translations and rotations, ``pinned`` translations."""

    x: float = _at()
    kind: str = param(kind=STR, help="clamped (translations and rotations fixed: a motor's "
                                     "deep-groove ball bearing) or pinned (translations fixed: "
                                     "self-aligning)")


def _coefficient(range: str, help: str) -> Any:
    return param(0.0, kind=NUM, range=RANGES[range], zero=True, signed=True, help=help)


@dataclass(frozen=True)
class SpringSpec:
    """A linear spring-damper to ground: 8 translational coefficients, optional rotational."""

    x: float = _at()
    kyy: float = _coefficient("k", "stiffness: force along Y per displacement along Y")
    kyz: float = _coefficient("k", "stiffness: force along Y per displacement along Z")
    kzy: float = _coefficient("k", "stiffness: force along Z per displacement along Y")
    kzz: float = _coefficient("k", "stiffness: force along Z per displacement along Z")
    cyy: float = _coefficient("c", "damping: force along Y per velocity along Y")
    cyz: float = _coefficient("c", "damping: force along Y per velocity along Z")
    czy: float = _coefficient("c", "damping: force along Z per velocity along Y")
    czz: float = _coefficient("c", "damping: force along Z per velocity along Z")
    k_rot: float = _coefficient("k_rot", "rotational stiffness about Y and Z")
    c_rot: float = _coefficient("c_rot", "rotational damping about Y and Z")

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
    """An oil-film bearing at station ``x``; ``model`` computes the film force (its keys in a
    problem file are the model's fields: :mod:`rotorcas.bearings.files`)."""

    x: float
    model: Any


@dataclass(frozen=True)
class UnbalanceSpec:
    """Unbalance ``me`` (kg m) at angle ``phase`` (rad, from +Y towards +Z at t = 0)."""

    x: float = _at()
    me: float = param(kind=NUM, range=RANGES["me"], zero=True,
                      help="unbalance: mass times eccentricity")
    phase: float = param(0.0, kind=NUM, range=RANGES["phase"], zero=True, signed=True,
                         help="angle of the unbalance at t = 0, from +Y towards +Z")


@dataclass(frozen=True)
class MisalignmentSpec:
    """Offsets of the coupling at ``x``: CRH right node = driven shaft first node + offset.

    ``parallel`` = (y, z) in m, ``angular`` = (rot_y, rot_z) in rad (eq. 1-2).
    """

    x: float = _at("station of the misaligned coupling (its x)")
    parallel: tuple[float, float] = param(
        (0.0, 0.0), kind=LIST, range=RANGES["parallel"], zero=True, signed=True,
        help="[y, z]: parallel offsets of the coupling's right node from the driven shaft's "
             "first node")
    angular: tuple[float, float] = param(
        (0.0, 0.0), kind=LIST, range=RANGES["angular"], zero=True, signed=True,
        help="[rot_y, rot_z]: angular offsets, likewise")

    @property
    def offsets(self) -> np.ndarray:
        """The four offsets in DOF order (y, z, rot_y, rot_z)."""
        return np.array([*self.parallel, *self.angular], dtype=float)


@dataclass(frozen=True)
class DampingSpec:
    """Rayleigh damping of the rotor structure, C = alpha M + beta K_structure (a rotor holds
    it as its ``rayleigh`` pair)."""

    alpha: float = param(0.0, kind=NUM, range=RANGES["alpha"], zero=True,
                         help="mass-proportional coefficient")
    beta: float = param(0.0, kind=NUM, range=RANGES["beta"], zero=True,
                        help="stiffness-proportional coefficient (shaft and coupling elements)")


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
