"""Isotropic elastic materials."""

from __future__ import annotations

from dataclasses import dataclass

from .._validate import fmt, positive
from ..errors import ModelError
from ..schema import NUM, STR, param
from .checks import RANGES

__all__ = ["STEEL", "Material"]


@dataclass(frozen=True)
class Material:
    """An isotropic linear elastic material.

    Parameters
    ----------
    E : float
        Young's modulus, Pa.
    rho : float
        Density, kg/m^3.
    nu : float
        Poisson's ratio, in (-1, 0.5).
    name : str
        A label for reports.

    Examples
    --------
    >>> m = Material(E=2.11e11, rho=7810.0, nu=0.3)
    >>> round(m.G / 1e9, 3)
    81.154
    """

    E: float = param(kind=NUM, range=RANGES["E"], help="Young's modulus")
    rho: float = param(kind=NUM, range=RANGES["rho"], help="density")
    nu: float = param(0.3, kind=NUM, help="Poisson's ratio, in (-1, 0.5)")
    name: str = param("", kind=STR, help="a label for reports")

    def __post_init__(self) -> None:
        positive("Material.E", self.E)
        positive("Material.rho", self.rho)
        if not -1.0 < float(self.nu) < 0.5:
            raise ModelError(f"Material.nu must lie in (-1, 0.5), got {fmt(self.nu)}")

    @property
    def G(self) -> float:
        """Shear modulus E / (2 (1 + nu)), Pa."""
        return self.E / (2.0 * (1.0 + self.nu))


#: The default material: a structural steel, E = 211 GPa, rho = 7810 kg/m^3, nu = 0.3 (the
#: paper's "mild steel" takes the same values).  Give a shaft or the rotor another
#: ``Material(E=..., rho=..., nu=...)`` for other metals.
STEEL = Material(E=2.11e11, rho=7810.0, nu=0.3, name="steel")
