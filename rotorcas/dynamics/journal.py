"""The equilibrium data of one journal that the nonlinear force needs, as a named record.

The compiled journal-force function takes them as a flat parameter vector (so that one
function serves every speed and misalignment); :class:`JournalParameters` is the only place
that knows the layout: ``pack`` writes the vector, ``unpack`` reads it back (from numpy or
from CasADi symbols), and the two builders of the equation of motion (from a static solution
and from the condensed statics of a speed family) both fill the record.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any, ClassVar

import numpy as np

from ..compiled import fast

__all__ = ["JournalParameters"]

#: (name, size) of every slot, in the order of the packed vector
_LAYOUT = (("speed", 1), ("position", 2), ("force", 2), ("K", 4), ("C", 4), ("theta", 1),
           ("k_zzz", 1), ("k", 8))


def _slices() -> dict[str, slice]:
    out, i = {}, 0
    for name, size in _LAYOUT:
        out[name] = slice(i, i + size)
        i += size
    return out


@dataclass(frozen=True)
class JournalParameters:
    """A journal at its static equilibrium.

    Attributes
    ----------
    speed : float
        rad/s.
    position : ndarray (2,)
        Static journal centre (y, z) from the bearing centre, m.
    force : ndarray (2,)
        Static film force on the journal, N.
    K, C : ndarray (2, 2)
        The film's linear stiffness and damping there (N/m, N s/m).
    theta : float
        Direction of the static film force from +Y, rad.
    k_zzz : float
        The paper's k_zbar,zbarzbar (eq. 17b), N/m^2.
    k : ndarray (2, 2, 2)
        All displacement-dependent stiffnesses, F_i = -k_ijk du_j du_k in (Y, Z), N/m^2.

    Examples
    --------
    >>> import numpy as np
    >>> jp = JournalParameters(500.0, np.array([1e-6, -2e-5]), np.array([0.0, 1e3]),
    ...                        np.eye(2), np.eye(2), 1.57, -1e14, np.zeros((2, 2, 2)))
    >>> p = jp.pack(); p.size == JournalParameters.SIZE
    True
    >>> float(JournalParameters.unpack(p).position[1])
    -2e-05
    """

    speed: float
    position: np.ndarray
    force: np.ndarray
    K: np.ndarray
    C: np.ndarray
    theta: float
    k_zzz: float
    k: np.ndarray

    SIZE: ClassVar[int] = sum(size for _, size in _LAYOUT)
    SLOTS: ClassVar[dict[str, slice]] = _slices()

    def pack(self) -> np.ndarray:
        """The flat parameter vector (SIZE,) of the compiled journal force."""
        return np.concatenate([[self.speed], np.ravel(self.position), np.ravel(self.force),
                               np.ravel(self.K), np.ravel(self.C), [self.theta, self.k_zzz],
                               np.ravel(self.k)]).astype(float)

    @classmethod
    def unpack(cls, p: np.ndarray) -> JournalParameters:
        """The record from its packed vector."""
        p = np.asarray(p, dtype=float)
        s = cls.SLOTS
        return cls(float(p[s["speed"]][0]), p[s["position"]].copy(), p[s["force"]].copy(),
                   p[s["K"]].reshape(2, 2), p[s["C"]].reshape(2, 2), float(p[s["theta"]][0]),
                   float(p[s["k_zzz"]][0]), p[s["k"]].reshape(2, 2, 2))

    @classmethod
    def symbolic(cls, p: Any) -> dict[str, Any]:
        """The slots of a symbolic (CasADi) packed vector, by name; K and C as 2x2
        (row-major, as :meth:`pack` writes them)."""
        import casadi as ca

        out = {name: p[sl] for name, sl in cls.SLOTS.items()}
        out["K"] = ca.reshape(out["K"], 2, 2).T
        out["C"] = ca.reshape(out["C"], 2, 2).T
        return out

    @classmethod
    def pack_all(cls, journals: list[JournalParameters]) -> np.ndarray:
        """Concatenated vectors of several journals (axial order)."""
        return np.concatenate([j.pack() for j in journals]) if journals else np.zeros(0)

    @classmethod
    def positions(cls, p: np.ndarray) -> np.ndarray:
        """Static journal positions (2 per bearing) from a concatenated vector."""
        return np.asarray(p, dtype=float).reshape(-1, cls.SIZE)[:, cls.SLOTS["position"]].ravel()

    @classmethod
    def of_bearing(cls, brg: Any, y: float, z: float, speed: float, quadratic: bool = True
                   ) -> JournalParameters:
        """From the film model at the journal position (y, z): force, K, C by one CasADi
        Jacobian, the quadratic stiffnesses by its Hessians (zeros with ``quadratic=False``:
        the "linear" and "film" models do not use them)."""
        F, J = fast(brg.jacobian_function)(y, z, 0.0, 0.0, speed)
        F = F.ravel()
        theta = float(np.arctan2(F[1], F[0]))
        if quadratic:
            HY, HZ = (h[:2, :2] for h in fast(brg.hessian_function)(y, z, 0.0, 0.0, speed))
            k = -0.5 * np.array([HY, HZ])  # F_i = -k_ijk dx_j dx_k in (Y, Z)
        else:
            k = np.zeros((2, 2, 2))
        zbar = np.array([np.cos(theta), np.sin(theta)])
        k_zzz = float(np.einsum("i,j,k,ijk->", zbar, zbar, zbar, k))
        return cls(float(speed), np.array([y, z], dtype=float), F, -J[:, :2], -J[:, 2:], theta,
                   k_zzz, k)

    @classmethod
    def of_state(cls, state: Any, speed: float) -> JournalParameters:
        """From a :class:`rotorcas.equilibrium.BearingState` of a static solution."""
        q = state.quadratic
        return cls(float(speed), np.array([state.y, state.z]), np.asarray(state.force),
                   np.asarray(state.K), np.asarray(state.C), float(state.theta),
                   float(q.k_z_zz), np.asarray(q.tensor()))
