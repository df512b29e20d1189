"""Assembly of a :class:`~rotorcas.model.rotor.Rotor` into global matrices and constraints.

DOFs are numbered node by node, four per node in the order (y, z, rot_y, rot_z); nodes are
ordered by axial position.  Rigid supports and coupling ties are linear constraints
``Cmat D = b``: support rows fix a DOF, tie rows read D(CRH right node) - D(driven first node)
= offset.  Linear analyses eliminate them exactly with the basis ``T`` (``D = T q + d_p``);
the static solvers keep them as Lagrange multipliers (eq. 19b, ``P = Cmat^T``).
"""

from __future__ import annotations

import itertools
from dataclasses import dataclass
from functools import cached_property
from typing import Any, NamedTuple

import numpy as np
import scipy.sparse as sp

from ..errors import ModelError
from .components import CouplingSpec, MisalignmentSpec, ShaftLine, ShaftSpec, SupportSpec
from .elements import disk_matrices, section, shaft_element
from .material import Material
from .stations import STATION_TOL as _TOL
from .stations import nearest_node_message, shaft_stations

__all__ = ["DOF_NAMES", "BearingRecord", "CouplingRecord", "Model", "SupportRecord",
           "UnbalanceRecord", "assemble"]

DOF_NAMES = ("y", "z", "rot_y", "rot_z")


class BearingRecord(NamedTuple):
    """An oil-film bearing of the model: its node, station (m) and film model."""

    node: int
    x: float
    model: Any


class UnbalanceRecord(NamedTuple):
    """An unbalance: its node, me (kg m) and phase (rad)."""

    node: int
    me: float
    phase: float


class SupportRecord(NamedTuple):
    """A rigid support: its node, station (m) and kind ("clamped" or "pinned")."""

    node: int
    x: float
    kind: str


class CouplingRecord(NamedTuple):
    """A coupling: its station (m), the driving shaft's end node, the CRH right node (tied)
    and the driven shaft's first node."""

    x: float
    left: int
    right: int
    driven: int


@dataclass(frozen=True)
class Model:
    """An assembled rotor: global matrices, DOF map and constraints.

    Attributes
    ----------
    x : ndarray (n_nodes,)
        Axial position of every node, m.
    node_kind : tuple of str
        "shaft" or "coupling" (the CLH right, CRH left and CRH right nodes).
    M, K, C, G : scipy.sparse.csr_matrix
        Mass, stiffness (shafts, couplings, springs), damping (Rayleigh + dampers) and
        gyroscopic matrix per unit spin speed (rad/s), each n_dofs x n_dofs.
    K_structure : scipy.sparse.csr_matrix
        Shaft and coupling stiffness only (the beta term of Rayleigh damping).
    gravity_load : ndarray (n_dofs,)
        Consistent weight of every mass, along -Z, N.
    fixed : ndarray of int
        DOFs fixed by rigid supports.
    ties : ndarray (n_ties, 2) of int
        (slave, master) DOF pairs: the CRH right node's DOF and the driven shaft's.
    offsets : ndarray (n_ties,)
        Misalignment offsets b of the ties (m or rad).
    tie_coupling : ndarray (n_ties,) of int
        Index (in axial order) of the coupling each tie belongs to.
    bearings : tuple of BearingRecord
        Oil-film bearings (node, x, model) in axial order.
    unbalances : tuple of UnbalanceRecord
        Unbalances (node, me, phase).
    supports : tuple of SupportRecord
        Rigid supports (node, x, kind) in axial order.
    couplings : tuple of CouplingRecord
        Couplings (x, left node, right node, driven node) in axial order.
    """

    x: np.ndarray
    node_kind: tuple[str, ...]
    M: sp.csr_matrix
    K: sp.csr_matrix
    C: sp.csr_matrix
    G: sp.csr_matrix
    K_structure: sp.csr_matrix
    gravity_load: np.ndarray
    fixed: np.ndarray
    ties: np.ndarray
    offsets: np.ndarray
    tie_coupling: np.ndarray
    bearings: tuple[BearingRecord, ...]
    unbalances: tuple[UnbalanceRecord, ...]
    supports: tuple[SupportRecord, ...]
    couplings: tuple[CouplingRecord, ...]

    def __repr__(self) -> str:
        """A summary (the matrices and arrays are its attributes: ``model.M``, ...)."""
        return (f"Model({self.n_nodes} nodes, {self.n_dofs} DOFs, x = {self.x.min():g}-"
                f"{self.x.max():g} m, {len(self.bearings)} oil-film bearings, "
                f"{len(self.couplings)} couplings ({self.ties.shape[0]} tied DOFs), "
                f"{self.fixed.size} fixed DOFs, {len(self.unbalances)} unbalances)")

    # -- DOF map -----------------------------------------------------------------------------
    @property
    def n_nodes(self) -> int:
        """Number of nodes."""
        return int(self.x.size)

    @property
    def n_dofs(self) -> int:
        """Number of DOFs before constraints (4 per node)."""
        return 4 * self.n_nodes

    @property
    def dof_table(self) -> list[tuple[int, float, str]]:
        """(node index, x, DOF name) for every DOF, in global order."""
        return [(n, float(self.x[n]), name) for n in range(self.n_nodes) for name in DOF_NAMES]

    def node(self, x: float) -> int:
        """Index of the shaft node at station ``x`` (a driven shaft's first node, not the
        coupling node at the same station)."""
        shaft = np.array([k == "shaft" for k in self.node_kind])
        dist = np.where(shaft, np.abs(self.x - x), np.inf)
        i = int(np.argmin(dist))
        if dist[i] > _TOL:
            raise ModelError(
                f"station x={x:g} m: {nearest_node_message(self.x[shaft], float(x))}"
            )
        return i

    def dof(self, x: float, name: str = "y") -> int:
        """Global index of DOF ``name`` ("y", "z", "rot_y", "rot_z") at station ``x``."""
        if name not in DOF_NAMES:
            raise ModelError(f"DOF name {name!r} is not one of {DOF_NAMES}")
        return 4 * self.node(x) + DOF_NAMES.index(name)

    def translation_dofs(self, node: int) -> np.ndarray:
        """The (y, z) DOF indices of a node."""
        return np.array([4 * node, 4 * node + 1])

    # -- constraints -------------------------------------------------------------------------
    @cached_property
    def constraint_matrix(self) -> sp.csr_matrix:
        """``Cmat`` (rows: fixed DOFs, then ties) with ``Cmat D = constraint_rhs``."""
        nf, nt = self.fixed.size, self.ties.shape[0]
        rows = np.concatenate([np.arange(nf), nf + np.arange(nt), nf + np.arange(nt)])
        cols = np.concatenate([self.fixed, self.ties[:, 0], self.ties[:, 1]])
        vals = np.concatenate([np.ones(nf), np.ones(nt), -np.ones(nt)])
        return sp.csr_matrix((vals, (rows, cols)), shape=(nf + nt, self.n_dofs))

    def tie_forces(self, lam_ties: np.ndarray) -> np.ndarray:
        """``P_ties lam_ties`` with P_ties the tie rows of :attr:`constraint_matrix`
        transposed (+1 at each tie's slave DOF, -1 at its master), without slicing it."""
        return (np.bincount(self.ties[:, 0], lam_ties, self.n_dofs)
                - np.bincount(self.ties[:, 1], lam_ties, self.n_dofs))

    @property
    def constraint_rhs(self) -> np.ndarray:
        """Right-hand side of the constraints: zeros for supports, offsets for ties."""
        return np.concatenate([np.zeros(self.fixed.size), self.offsets])

    @property
    def T(self) -> sp.csr_matrix:
        """Basis of the constraint null space: ``D = T q + d_p`` satisfies every constraint."""
        T, _ = self._elimination
        return T

    @property
    def d_p(self) -> np.ndarray:
        """Particular displacement carrying the misalignment offsets (``Cmat d_p = b``)."""
        _, d = self._elimination
        return d

    @cached_property
    def _elimination(self) -> tuple[sp.csr_matrix, np.ndarray]:
        n = self.n_dofs
        slave = np.zeros(n, dtype=bool)
        slave[self.ties[:, 0]] = True
        fixed = np.zeros(n, dtype=bool)
        fixed[self.fixed] = True
        if np.any(slave & fixed):
            raise ModelError("a coupling's right node cannot also be a rigid support")
        free = np.flatnonzero(~slave & ~fixed)
        col = -np.ones(n, dtype=int)
        col[free] = np.arange(free.size)
        rows, cols = list(free), list(range(free.size))
        d_p = np.zeros(n)
        for (s, m), b in zip(self.ties, self.offsets, strict=True):
            d_p[s] = b
            if col[m] >= 0:
                rows.append(s)
                cols.append(col[m])
        T = sp.csr_matrix((np.ones(len(rows)), (rows, cols)), shape=(n, free.size))
        return T, d_p

    def reduce(self, A: sp.spmatrix | np.ndarray) -> np.ndarray:
        """``T^T A T`` as a dense array (the constrained operator)."""
        T = self.T
        return np.asarray((T.T @ sp.csr_matrix(A) @ T).todense())

    def expand(self, q: np.ndarray, with_offsets: bool = True) -> np.ndarray:
        """Full DOF vector(s) from reduced coordinates (last axis of ``q``)."""
        D = (self.T @ np.asarray(q).T).T
        return D + self.d_p if with_offsets else D

    def with_offsets(self, offsets: np.ndarray) -> Model:
        """A copy with other tie offsets (same matrices)."""
        from dataclasses import replace

        return replace(self, offsets=np.asarray(offsets, dtype=float).reshape(self.offsets.shape))


class _Nodes(NamedTuple):
    """The model's nodes in axial order: the shaft stations and three per coupling."""

    x: np.ndarray
    kind: tuple[str, ...]
    stations: np.ndarray
    #: node index of each station (first) and of each coupling's three nodes (then)
    position: dict[int, int]

    def at(self, xs: float, what: str) -> int:
        """The node of the shaft station ``xs``; a ModelError naming ``what`` if none."""
        i = int(np.argmin(np.abs(self.stations - xs)))
        if abs(self.stations[i] - xs) > _TOL:
            raise ModelError(f"{what} at x={xs:g} m: {nearest_node_message(self.stations, xs)}")
        return self.position[i]

    def coupling(self, ci: int) -> tuple[int, int, int]:
        """The CLH right, CRH left and CRH right nodes of coupling ``ci`` (axial order)."""
        first = self.stations.size + 3 * ci
        return self.position[first], self.position[first + 1], self.position[first + 2]


def _nodes(stations: np.ndarray, couplings: list[CouplingSpec]) -> _Nodes:
    """Shaft stations, plus three nodes per coupling (CLH right, CRH left, CRH right)."""
    keys: list[tuple[float, int, int]] = [(float(s), 1, 0) for s in stations]
    kinds = ["shaft"] * stations.size
    for c in couplings:
        xm = c.x + c.length / 2
        keys += [(xm, 0, 0), (xm, 0, 1), (c.x_end, 0, 2)]
        kinds += ["coupling"] * 3
    order = sorted(range(len(keys)), key=lambda i: keys[i])
    return _Nodes(x=np.array([keys[i][0] for i in order]),
                  kind=tuple(kinds[i] for i in order), stations=stations,
                  position={old: new for new, old in enumerate(order)})


class _Assembler:
    def __init__(self, x: np.ndarray, material: Material, beam: str) -> None:
        self.x, self.material, self.beam_theory = x, material, beam
        self.n = 4 * x.size
        self.parts: dict[str, list[tuple[np.ndarray, np.ndarray]]] = {
            k: [] for k in ("M", "K", "C", "G", "Ks")
        }

    def add(self, which: str, dofs: np.ndarray, mat: np.ndarray) -> None:
        self.parts[which].append((np.asarray(dofs), np.asarray(mat, dtype=float)))

    def beam(self, n1: int, n2: int, d: float, di: float, material: Material | None) -> None:
        """A shaft element between nodes n1 and n2 (the rotor's material unless given)."""
        m = material or self.material
        L = self.x[n2] - self.x[n1]
        Me, Ke, Ge = shaft_element(L, m.E, m.G, m.rho, section(d, di, m.nu), self.beam_theory)
        dofs = _node_dofs(n1, n2)
        self.add("M", dofs, Me)
        self.add("K", dofs, Ke)
        self.add("Ks", dofs, Ke)
        self.add("G", dofs, Ge)

    def matrix(self, which: str) -> sp.csr_matrix:
        rows, cols, vals = [], [], []
        for dofs, mat in self.parts[which]:
            r, c = np.meshgrid(dofs, dofs, indexing="ij")
            rows.append(r.ravel())
            cols.append(c.ravel())
            vals.append(mat.ravel())
        if not rows:
            return sp.csr_matrix((self.n, self.n))
        return sp.csr_matrix(
            (np.concatenate(vals), (np.concatenate(rows), np.concatenate(cols))),
            shape=(self.n, self.n),
        )


def _node_dofs(*nodes: int) -> np.ndarray:
    return np.concatenate([4 * n + np.arange(4) for n in nodes])


def assemble(rotor: ShaftLine) -> Model:
    """Build the global matrices and constraints of ``rotor``."""
    stations = shaft_stations(rotor.shafts)
    if stations.size == 0:
        raise ModelError("the rotor has no shaft; add one with rotor.shaft(stations, diameter)")
    couplings = sorted(rotor.couplings, key=lambda c: c.x)
    nodes = _nodes(stations, couplings)
    asm = _Assembler(nodes.x, rotor.material, rotor.beam)
    _add_shafts(asm, nodes, rotor.shafts, couplings)
    ties, tie_coupling, coupling_records = _add_couplings(asm, nodes, couplings)
    _add_masses_and_springs(asm, nodes, rotor)
    fixed, supports = _supports(nodes, rotor.supports)
    offsets = _offsets(couplings, rotor.misalignments, len(ties))

    M = asm.matrix("M")
    K = asm.matrix("K")
    Ks = asm.matrix("Ks")
    alpha, beta = rotor.rayleigh
    C = asm.matrix("C") + alpha * M + beta * Ks
    ez = np.zeros(M.shape[0])
    ez[1::4] = 1.0
    bearings = tuple(
        BearingRecord(nodes.at(b.x, "bearing"), float(b.x), b.model) for b in rotor.bearings
    )
    unb = tuple(
        UnbalanceRecord(nodes.at(u.x, "unbalance"), float(u.me), float(u.phase))
        for u in rotor.unbalances
    )
    return Model(
        x=nodes.x,
        node_kind=nodes.kind,
        M=M,
        K=K,
        C=sp.csr_matrix(C),
        G=asm.matrix("G"),
        K_structure=Ks,
        gravity_load=-rotor.gravity * (M @ ez),
        fixed=fixed,
        ties=np.array(ties, dtype=int).reshape(-1, 2),
        offsets=offsets,
        tie_coupling=np.array(tie_coupling, dtype=int),
        bearings=bearings,
        unbalances=unb,
        supports=supports,
        couplings=tuple(coupling_records),
    )


def _add_shafts(asm: _Assembler, nodes: _Nodes, shafts: tuple[ShaftSpec, ...],
                couplings: list[CouplingSpec]) -> None:
    """Every shaft's elements; none may reach into a coupling."""
    x = nodes.x
    for s in shafts:
        ids = [nodes.at(xs, "shaft station") for xs in s.stations]
        for a, b in itertools.pairwise(ids):
            for c in couplings:
                if x[a] < c.x_end - _TOL and x[b] > c.x + _TOL:
                    raise ModelError(
                        f"shaft element {x[a]:g}-{x[b]:g} m overlaps the coupling at "
                        f"{c.x:g}-{c.x_end:g} m; end the driving shaft at the coupling's station "
                        "and start the driven shaft at its end"
                    )
            asm.beam(a, b, s.diameter, s.inner_diameter, s.material)


def _add_couplings(asm: _Assembler, nodes: _Nodes, couplings: list[CouplingSpec]
                   ) -> tuple[list[tuple[int, int]], list[int], list[CouplingRecord]]:
    """Each coupling's two hub halves and flexible part (eq. 1-2: its CRH right node tied
    to the driven shaft's first node): (tie DOF pairs, coupling of each tie, records)."""
    ties, tie_coupling, records = [], [], []
    for ci, c in enumerate(couplings):
        left = nodes.at(c.x, f"coupling at x={c.x:g}: its driving shaft end")
        driven = nodes.at(c.x_end, f"coupling at x={c.x:g}: its driven shaft start")
        b_, c_, d_ = nodes.coupling(ci)
        asm.beam(left, b_, c.diameter, c.inner_diameter, c.material)
        asm.beam(c_, d_, c.diameter, c.inner_diameter, c.material)
        kcf = np.diag([c.k_shear[0], c.k_shear[1], c.k_rot[0], c.k_rot[1]])
        Kcf = np.block([[kcf, -kcf], [-kcf, kcf]])
        asm.add("K", _node_dofs(b_, c_), Kcf)
        asm.add("Ks", _node_dofs(b_, c_), Kcf)
        for k in range(4):
            ties.append((4 * d_ + k, 4 * driven + k))
            tie_coupling.append(ci)
        records.append(CouplingRecord(c.x, left, d_, driven))
    return ties, tie_coupling, records


def _add_masses_and_springs(asm: _Assembler, nodes: _Nodes, rotor: ShaftLine) -> None:
    """Disks, point masses and the springs to ground, each at its node."""
    for dk in rotor.disks:
        Md, Gd = disk_matrices(dk.mass, dk.Ip, dk.Id)
        dofs = _node_dofs(nodes.at(dk.x, "disk"))
        asm.add("M", dofs, Md)
        asm.add("G", dofs, Gd)
    for pm in rotor.point_masses:
        asm.add("M", _node_dofs(nodes.at(pm.x, "point_mass")), np.diag([pm.mass] * 2 + [0.0] * 2))
    for spr in rotor.springs:
        dofs = _node_dofs(nodes.at(spr.x, "spring"))
        asm.add("K", dofs, _blk(spr.K, spr.k_rot))
        asm.add("C", dofs, _blk(spr.C, spr.c_rot))


def _supports(nodes: _Nodes, supports: tuple[SupportSpec, ...]
              ) -> tuple[np.ndarray, tuple[SupportRecord, ...]]:
    """The DOFs the rigid supports fix, and their records in axial order."""
    fixed = []
    records = []
    for sup in sorted(supports, key=lambda s: s.x):
        n = nodes.at(sup.x, "support")
        fixed += list(4 * n + np.arange(4 if sup.kind == "clamped" else 2))
        records.append(SupportRecord(n, sup.x, sup.kind))
    return np.unique(np.array(fixed, dtype=int)), tuple(records)


def _offsets(couplings: list[CouplingSpec], misalignments: tuple[MisalignmentSpec, ...],
             n_ties: int) -> np.ndarray:
    """The misalignment offset b of every tie (four per coupling, zero where aligned)."""
    offsets = np.zeros(n_ties)
    for mis in misalignments:
        at = next((i for i, c in enumerate(couplings) if abs(c.x - mis.x) < _TOL), None)
        if at is None:
            raise ModelError(f"misalignment at x={mis.x:g} m: there is no coupling there")
        offsets[4 * at : 4 * at + 4] = mis.offsets
    return offsets


def _blk(trans: np.ndarray, rot: float) -> np.ndarray:
    out = np.zeros((4, 4))
    out[:2, :2] = trans
    out[2, 2] = out[3, 3] = rot
    return out
