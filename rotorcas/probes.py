"""Displacement probes: where along the rotor a reading is taken, and in which direction.

One :class:`Probe` serves every analysis that reads the rotor through probes: the unbalance
response (:func:`rotorcas.unbalance_response`, ``probes=``) and the identification's
measurements (:func:`rotorcas.synthetic_measurements`, :attr:`rotorcas.Measurements.probes`).
A proximity probe at station ``x`` (m) pointing at ``angle`` (rad, from +Y towards +Z) reads
``cos(angle) y(x, t) + sin(angle) z(x, t)``.

Examples
--------
>>> import rotorcas as rc
>>> rc.Probe(0.2205, 0.0)
Probe(x=0.2205, angle=0.0, name='x=0.2205m 0deg')
>>> rc.Probe(0.2205, "major", "disk").angle_deg
'major'
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import Any

from ._validate import finite
from .errors import ModelError

__all__ = ["AXES", "Probe", "as_probe"]

#: the angles that follow the 1X orbit instead of a fixed direction: its ellipse's axes
AXES = ("major", "minor")


@dataclass(frozen=True)
class Probe:
    """A displacement probe at station ``x`` (m).

    ``angle`` is the probe's direction in rad from +Y towards +Z (0: a Y probe, pi/2: a Z
    probe), or "major" / "minor": the axis of the 1X orbit ellipse at each speed (the
    unbalance response reads those; a measurement needs a fixed direction).  ``name`` labels
    the probe in tables and figures (default ``"x=0.2205m 0deg"``).

    Examples
    --------
    >>> import rotorcas as rc
    >>> rc.Probe(0.4745, 1.5707963267948966).angle_deg
    90.0
    """

    x: float
    angle: float | str
    name: str = ""

    def __post_init__(self) -> None:
        object.__setattr__(self, "x", finite("probe x", self.x))
        if isinstance(self.angle, str):
            if self.angle not in AXES:
                raise ModelError(f"probe angle {self.angle!r} is not a number (rad) nor one of "
                                 f"{', '.join(map(repr, AXES))}")
        else:
            object.__setattr__(self, "angle", finite("probe angle (rad)", self.angle))
        if not isinstance(self.name, str):
            raise ModelError(f"probe name must be a string, got {self.name!r}")
        if not self.name:
            a = self.angle if isinstance(self.angle, str) else f"{math.degrees(self.angle):g}deg"
            object.__setattr__(self, "name", f"x={self.x:g}m {a}")

    @property
    def angle_deg(self) -> float | str:
        """The angle in degrees, or "major" / "minor"."""
        return self.angle if isinstance(self.angle, str) else math.degrees(self.angle)


def as_probe(p: Any, at: str = "probe") -> Probe:
    """A :class:`Probe` from a Probe, an ``(x, angle)`` or ``(x, angle, name)`` tuple, or a
    dict ``{x, angle (rad) | angle_deg, name}``; ``at`` names it in the error."""
    if isinstance(p, Probe):
        return p
    if isinstance(p, Mapping):
        unknown = set(p) - {"x", "angle", "angle_deg", "name"}
        if unknown or "x" not in p:
            raise ModelError(f"{at}: expected keys x, angle (rad) or angle_deg, name; "
                             f"got {sorted(p)}")
        if "angle_deg" in p and not isinstance(p["angle_deg"], str):
            angle: Any = math.radians(finite(f"{at}.angle_deg", p["angle_deg"]))
        else:
            angle = p.get("angle", p.get("angle_deg", 0.0))
        return Probe(p["x"], angle, p.get("name", ""))
    if isinstance(p, Sequence) and not isinstance(p, str) and len(p) in (2, 3):
        return Probe(*p)
    raise ModelError(f"{at}={p!r}: give (x, angle_rad), (x, 'major'), (x, angle, name) or "
                     "{x, angle_deg, name}")
