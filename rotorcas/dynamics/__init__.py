"""Nonlinear dynamics around the static equilibrium: eq. 28 integrated in time.

``rc.simulate(rotor, speed, t_end, dt, method=..., nonlinearity=...)``
(:mod:`rotorcas.dynamics.transient`) builds the equation of motion
(:mod:`rotorcas.dynamics.system`) and integrates it with average-acceleration Newmark and a
Newton loop per step (the paper's scheme, :mod:`rotorcas.dynamics.newmark`), CasADi's cvodes
or idas, or a fixed-step RK4 (:mod:`rotorcas.dynamics.integrators`); ``integrate`` does the
same for a system already built.  The result is a :class:`Simulation`
(:mod:`rotorcas.dynamics.simulation`), whose spectrum and steadiness come from
:mod:`rotorcas.dynamics.spectrum`.
"""

from .integrators import rk4_stability_limit
from .simulation import Simulation
from .spectrum import Peaks
from .system import NONLINEARITIES, DynamicSystem, dynamic_system
from .transient import LINEAR_START_FRACTION, METHODS, integrate, simulate

__all__ = [
    "LINEAR_START_FRACTION",
    "METHODS",
    "NONLINEARITIES",
    "DynamicSystem",
    "Peaks",
    "Simulation",
    "dynamic_system",
    "integrate",
    "rk4_stability_limit",
    "simulate",
]
