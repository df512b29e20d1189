"""What the rotor is: materials, element matrices, the Rotor builder and its assembly.

Imports run one way: the component records (:mod:`rotorcas.model.components`) and the
station lookups (:mod:`rotorcas.model.stations`) serve both the builder
(:mod:`rotorcas.model.rotor`) and the assembly (:mod:`rotorcas.model.assembly`); the
builder assembles its record on demand (``rotor.model``), the assembly never names the
builder.
"""

from .assembly import DOF_NAMES, Model, assemble
from .elements import disk_matrices, section, shaft_element, shear_coefficient
from .material import STEEL, Material
from .rotor import Rotor

__all__ = [
    "DOF_NAMES",
    "STEEL",
    "Material",
    "Model",
    "Rotor",
    "assemble",
    "disk_matrices",
    "section",
    "shaft_element",
    "shear_coefficient",
]
