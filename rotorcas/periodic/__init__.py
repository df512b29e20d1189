"""Periodic steady states without transients: collocation, Fourier, Floquet, continuation.

``rc.periodic_orbit(rotor, speed, nonlinearity=..., method="fourier" | "collocation")``
(:mod:`rotorcas.periodic.steady`) solves for the orbit directly: by trigonometric
collocation condensed onto the journals (:mod:`rotorcas.periodic.fourier`, the fast route,
globalised by :mod:`rotorcas.periodic.robust`) or by piecewise-polynomial collocation
condensed interval by interval (:mod:`rotorcas.periodic.collocation`, the general route).
Its Floquet multipliers (:mod:`rotorcas.periodic.multipliers`) come from the monodromy
matrix of the collocation discretisation (Radau IIA, L-stable, so the stiff overdamped modes
of a finite element model do not pollute the multipliers).  ``rc.continuation`` follows the
orbit over spin speed (:mod:`rotorcas.periodic.continuation`).
"""

from . import presenters as _presenters  # noqa: F401 (registers the results' presenters)
from .multipliers import FLOQUET, floquet_multipliers
from .orbit import PeriodicOrbit, classify_multipliers
from .scheme import CollocationScheme
from .steady import MAX_HARMONICS, max_harmonics, periodic_orbit

__all__ = [
    "FLOQUET",
    "MAX_HARMONICS",
    "CollocationScheme",
    "PeriodicOrbit",
    "classify_multipliers",
    "floquet_multipliers",
    "max_harmonics",
    "periodic_orbit",
]
