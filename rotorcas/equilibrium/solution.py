"""The result of a static analysis."""

from __future__ import annotations

import warnings
from dataclasses import dataclass
from typing import Any

import numpy as np

from ..model.assembly import Model
from ..results import Result

__all__ = ["BearingState", "StaticSolution", "SupportReaction"]


@dataclass(frozen=True)
class BearingState:
    """One oil-film bearing at the static equilibrium.

    Attributes
    ----------
    x : float
        Station, m.
    node : int
        Node index.
    y, z : float
        Journal centre relative to the bearing centre, m.
    eccentricity : float
        eps0 = |(y, z)| / clearance.
    gamma0 : float
        The paper's angle of the journal centre from the Ybar axis (Zbar along the static
        film force), rad.
    attitude : float
        Angle from the load on the journal (minus the film force) to the journal
        displacement, positive in the direction of rotation, rad.
    theta : float
        Direction of the static film force from +Y towards +Z, rad (the paper's theta).
    force : ndarray (2,)
        Film force on the journal (F_Y, F_Z), N.
    F_J0 : float
        Its magnitude, N.
    K, C : ndarray (2, 2)
        Film stiffness and damping in (Y, Z) at the equilibrium.
    quadratic : object
        The six displacement-dependent stiffnesses (eq. 17b) in the (Ybar, Zbar) frame.
    model : object
        The bearing model.
    """

    x: float
    node: int
    y: float
    z: float
    eccentricity: float
    gamma0: float
    attitude: float
    theta: float
    force: np.ndarray
    F_J0: float
    K: np.ndarray
    C: np.ndarray
    quadratic: Any
    model: Any


@dataclass(frozen=True)
class SupportReaction:
    """Force (F_Y, F_Z, N) and moment (M_Y, M_Z, N m) a rigid support exerts on the rotor."""

    x: float
    kind: str
    force: np.ndarray
    moment: np.ndarray


@dataclass(frozen=True, repr=False)
class StaticSolution(Result):
    """Static equilibrium of a rotor.

    Attributes
    ----------
    speed : float
        Spin speed, rad/s (the films depend on it).
    displacements : ndarray (n_dofs,)
        Static displacement of every DOF (the paper's D_0), m and rad.  (``D``, its old
        name, still reads it with a DeprecationWarning: ``D`` is the damping matrix of a
        :class:`~rotorcas.dynamics.DynamicSystem`.)
    multipliers : ndarray (n_ties,)
        Lagrange multipliers of the coupling ties (eq. 19b), four per coupling in DOF order
        (y, z, rot_y, rot_z), N or N m.
    misalignment_forces : ndarray (n_dofs,)
        F_ma = -P lambda (eq. 22).
    static_forces : ndarray (n_dofs,)
        F_st = F_wt + F_ma (eq. 23).
    weight : ndarray (n_dofs,)
        F_wt, the consistent weight.
    bearings : tuple of BearingState
        Oil-film bearings in axial order.
    reactions : tuple of SupportReaction
        Rigid supports in axial order.
    method : str
        "linear", "newton" or "ipopt".
    iterations : int
        Iterations of the solver (outer iterations for "ipopt").
    status : str
        The solver's final status.
    residual : float
        Infinity norm of the out-of-balance force at the solution, N.
    model : Model
        The assembled model (for station lookups).
    """

    speed: float
    displacements: np.ndarray
    multipliers: np.ndarray
    misalignment_forces: np.ndarray
    static_forces: np.ndarray
    weight: np.ndarray
    bearings: tuple[BearingState, ...]
    reactions: tuple[SupportReaction, ...]
    method: str
    iterations: int
    status: str
    residual: float
    model: Model

    def displacement(self, x: float) -> np.ndarray:
        """(y, z, rot_y, rot_z) at station ``x`` (the shaft node there)."""
        n = self.model.node(x)
        return self.displacements[4 * n : 4 * n + 4].copy()

    @property
    def D(self) -> np.ndarray:
        """Deprecated: :attr:`displacements`."""
        warnings.warn("StaticSolution.D is now StaticSolution.displacements (D is the damping "
                      "matrix of a DynamicSystem)", DeprecationWarning, stacklevel=2)
        return self.displacements
