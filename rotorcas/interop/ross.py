"""Rotors to and from ROSS, the Rotordynamic Open Source Software (``rotorcas[ross]``).

Both codes use SI units, the same Timoshenko element (interdependent interpolation, Cowper's
shear coefficient) and, once the axes are named alike, the same signs, so the conversion is
exact: ROSS's z axis (along the rotor) is rotorcas's X, ROSS's horizontal x is Y and its
vertical y is Z, and ROSS's lateral DOFs (x, y, alpha, beta) are rotorcas's
(y, z, rot_y, rot_z) one for one.  ROSS's axial and torsional DOFs (z, theta) are uncoupled
from the lateral ones in every element converted here and are dropped (or left free).

What has no counterpart raises :class:`~rotorcas.errors.ModelError` naming the element:
tapered shaft elements, axial load or torque, shafts without gyroscopic terms, Hutchinson's
shear coefficient, magnetic bearings, couplings and gears on the ROSS side; rigid supports and
rotational springs on the rotorcas side (ROSS has no rigid support).  A rotorcas oil-film bearing
goes to ROSS as a linear bearing with its stiffness and damping at the static equilibrium
of the requested speed, so ROSS's reports run on a rotorcas equilibrium.
"""

from __future__ import annotations

import itertools
import logging
from collections.abc import Callable
from pathlib import Path
from typing import Any

import numpy as np

from .._validate import nonnegative
from ..errors import ModelError
from ..model.material import Material
from ..model.rotor import Rotor

__all__ = ["from_ross", "read_ross", "to_ross"]

log = logging.getLogger(__name__)

# ROSS's 6-DOF node (x, y, z, alpha, beta, theta) -> rotorcas's (y, z, rot_y, rot_z)
LATERAL = (0, 1, 3, 4)
_LINEAR_BEARINGS = ("BearingElement", "SealElement", "BallBearingElement",
                    "RollerBearingElement", "BearingFluidFlow", "CylindricalBearing")
_BEAMS = {(True, True): "timoshenko", (False, True): "rayleigh", (False, False): "euler"}
_REL = 1e-12


def _ross() -> Any:
    try:
        import ross
    except ImportError as exc:  # pragma: no cover - depends on the environment
        raise ImportError(
            'the ROSS bridge needs ROSS: pip install "rotorcas[ross]" '
            "(ross-rotordynamics 2.3 with plotly < 6)") from exc
    return ross


def _name(el: Any) -> str:
    tag = getattr(el, "tag", None)
    return f"{type(el).__name__} {tag!r} at node {getattr(el, 'n', '?')}"


def _material(mat: Any, cache: dict[str, Material]) -> Material:
    key = f"{mat.name}|{mat.E}|{mat.rho}|{mat.Poisson}"
    if key not in cache:
        m = Material(E=float(mat.E), rho=float(mat.rho), nu=float(mat.Poisson), name=str(mat.name))
        if abs(m.G - float(mat.G_s)) > 1e-9 * m.G:
            raise ModelError(f"ROSS material {mat.name!r}: G_s={mat.G_s} differs from "
                             f"E / (2 (1 + Poisson)) = {m.G}; rotorcas derives G from E and nu")
        cache[key] = m
    return cache[key]


def _coefficients(brg: Any, speed: float | None) -> tuple[np.ndarray, np.ndarray]:
    freq = np.atleast_1d(np.asarray(brg.frequency if brg.frequency is not None else [0.0]))
    varies = any(np.ptp(np.atleast_1d(np.asarray(getattr(brg, a), dtype=float))) > 0
                 for a in ("kxx", "kyy", "kxy", "kyx", "cxx", "cyy", "cxy", "cyx"))
    if varies and speed is None:
        raise ModelError(f"ROSS {_name(brg)}: its coefficients depend on frequency "
                         f"({freq.min():g}-{freq.max():g} rad/s); pass speed= (rad/s) to "
                         "from_ross to take them at that speed, as ROSS's run_modal does")
    w = float(speed) if speed is not None else float(freq[0])
    masses = np.asarray(brg.M(w), dtype=float)[:2, :2]
    if np.any(masses != 0):
        raise ModelError(f"ROSS {_name(brg)}: mass coefficients {masses.tolist()} have no "
                         "rotorcas equivalent (a spring-damper has none)")
    return (np.asarray(brg.K(w), dtype=float)[:2, :2],
            np.asarray(brg.C(w), dtype=float)[:2, :2])


def from_ross(rs_rotor: Any, speed: float | None = None, gravity: float = 9.81) -> Rotor:
    """Convert a ROSS rotor into a rotorcas :class:`~rotorcas.Rotor`.

    Parameters
    ----------
    rs_rotor : ross.Rotor
        Shaft elements (uniform, one beam theory throughout), disks, point masses on shaft
        nodes, and linear bearings or seals (``BearingElement`` and its linear subclasses),
        which become :meth:`Rotor.spring` supports.
    speed : float, optional
        Spin speed, rad/s, at which frequency-dependent bearing coefficients are taken (ROSS
        interpolates them at the excitation frequency, which its ``run_modal`` sets to the
        speed).  Required only when some coefficient varies.
    gravity : float
        The rotorcas rotor's gravity (ROSS has no such setting), m/s^2.

    Returns
    -------
    Rotor
        With ``beam`` = "timoshenko" (shear and rotary inertia), "rayleigh" (rotary inertia
        only) or "euler" as the ROSS elements' flags say, and one shaft per ROSS element.

    Raises
    ------
    ModelError
        Naming the first ROSS element that has no rotorcas equivalent.

    Examples
    --------
    >>> import ross as rs, rotorcas as rc  # doctest: +SKIP
    >>> rotor = rc.from_ross(rs.rotor_example())  # doctest: +SKIP
    >>> rc.modal(rotor, speed=0.0).frequencies[:2]  # doctest: +SKIP
    array([91.79655318, 96.28899977])
    """
    ross = _ross()
    if speed is not None:
        speed = nonnegative("from_ross speed", speed)
    _refuse_unconvertible(ross, rs_rotor)
    pos = np.asarray(rs_rotor.nodes_pos, dtype=float)
    shafts = list(rs_rotor.shaft_elements)
    beam, alpha, beta = _beam_and_damping(rs_rotor, shafts)
    rotor = Rotor(beam=beam, gravity=gravity)
    _add_shafts(rotor, shafts, pos)
    if alpha or beta:
        rotor.damping(alpha=alpha, beta=beta)
    _add_masses(rotor, rs_rotor, pos)
    _add_springs(rotor, rs_rotor, pos, speed)
    return rotor


def _refuse_unconvertible(ross: Any, rs_rotor: Any) -> None:
    """ModelError naming the first ROSS element of a kind rotorcas has no equivalent of."""
    for el in rs_rotor.elements:
        kind = type(el).__name__
        if isinstance(el, ross.MagneticBearingElement):
            raise ModelError(f"ROSS {_name(el)}: a magnetic bearing (active control loop) has "
                             "no rotorcas equivalent; replace it by a BearingElement with its "
                             "equivalent stiffness and damping")
        if kind in ("CouplingElement", "GearElement", "GearElementTVMS"):
            raise ModelError(f"ROSS {_name(el)}: {kind} has no rotorcas equivalent (rotorcas "
                             "couplings are two beam halves and a flexible part, see "
                             "Rotor.coupling)")


def _beam_and_damping(rs_rotor: Any, shafts: list[Any]) -> tuple[str, float, float]:
    """The one beam theory and the one Rayleigh (alpha, beta) of the shaft elements."""
    if not shafts:
        raise ModelError("the ROSS rotor has no shaft elements")
    flags = {(bool(s.shear_effects), bool(s.rotary_inertia)) for s in shafts}
    if len(flags) > 1:
        raise ModelError(f"ROSS shaft elements mix beam theories {sorted(flags)} "
                         "(shear_effects, rotary_inertia); rotorcas uses one for the rotor")
    (flag,) = flags
    if flag not in _BEAMS:
        raise ModelError(f"ROSS {_name(shafts[0])}: shear_effects without rotary_inertia has "
                         "no rotorcas beam; rotorcas offers timoshenko, rayleigh and euler")
    damping = {(float(s.alpha), float(s.beta)) for s in shafts}
    if len(damping) > 1:
        raise ModelError(f"ROSS shaft elements have different Rayleigh damping {sorted(damping)}"
                         "; rotorcas has one (alpha, beta) for the rotor")
    (alpha, beta) = damping.pop()
    if alpha and (rs_rotor.disk_elements or rs_rotor.point_mass_elements):
        raise ModelError(f"ROSS shaft elements have alpha={alpha}: ROSS applies it to the "
                         "shaft's mass only, rotorcas's alpha to the whole mass matrix (disks "
                         "too); set alpha=0 or model the damping with beta")
    return _BEAMS[flag], alpha, beta


def _add_shafts(rotor: Rotor, shafts: list[Any], pos: np.ndarray) -> None:
    """One rotorcas shaft per ROSS shaft element (uniform, gyroscopic, Cowper, unloaded)."""
    materials: dict[str, Material] = {}
    for s in shafts:
        if s.odl != s.odr or s.idl != s.idr:
            raise ModelError(f"ROSS {_name(s)}: a tapered element (odl={s.odl}, odr={s.odr}, "
                             f"idl={s.idl}, idr={s.idr}) has no rotorcas equivalent; split it "
                             "into uniform elements")
        if not s.gyroscopic:
            raise ModelError(f"ROSS {_name(s)}: gyroscopic=False; rotorcas keeps the shaft's "
                             "gyroscopic terms in every element")
        if s.shear_effects and s.shear_method_calc != "cowper":
            raise ModelError(f"ROSS {_name(s)}: shear_method_calc={s.shear_method_calc!r}; "
                             "rotorcas uses Cowper's shear coefficient (shear_method_calc="
                             "'cowper', ROSS's default)")
        if s.axial_force or s.torque:
            raise ModelError(f"ROSS {_name(s)}: axial_force={s.axial_force}, torque={s.torque}:"
                             " rotorcas has no geometric stiffness from axial load or torque")
        x0, x1 = pos[s.n], pos[s.n + 1]
        rotor.shaft([x0, x1], diameter=float(s.odl), inner_diameter=float(s.idl),
                    material=_material(s.material, materials))


def _add_masses(rotor: Rotor, rs_rotor: Any, pos: np.ndarray) -> None:
    """The ROSS disks, and the point masses on shaft nodes."""
    n_shaft = len(pos)
    for d in rs_rotor.disk_elements:
        if type(d).__name__ != "DiskElement":
            raise ModelError(f"ROSS {_name(d)}: no rotorcas equivalent")
        rotor.disk(float(pos[d.n]), mass=float(d.m), Ip=float(d.Ip), Id=float(d.Id))
    for p in rs_rotor.point_mass_elements:
        if p.n >= n_shaft:
            raise ModelError(f"ROSS {_name(p)}: a point mass on a node off the shaft (a "
                             "support's mass) has no rotorcas equivalent")
        if abs(p.mx - p.my) > _REL * max(abs(p.mx), abs(p.my)):
            raise ModelError(f"ROSS {_name(p)}: mx={p.mx} differs from my={p.my}; a rotorcas "
                             "point mass is the same in Y and Z")
        rotor.point_mass(float(pos[p.n]), mass=float(p.mx))


def _add_springs(rotor: Rotor, rs_rotor: Any, pos: np.ndarray, speed: float | None) -> None:
    """Each linear ROSS bearing or seal as a rotorcas spring to ground (its K, C at
    ``speed`` when they depend on frequency)."""
    for b in rs_rotor.bearing_elements:
        if type(b).__name__ not in _LINEAR_BEARINGS:
            raise ModelError(f"ROSS {_name(b)}: {type(b).__name__} has no rotorcas equivalent;"
                             f" converted are the linear ones: {', '.join(_LINEAR_BEARINGS)}")
        if b.n_link is not None:
            raise ModelError(f"ROSS {_name(b)}: it links node {b.n} to node {b.n_link} (a "
                             "support with its own mass); rotorcas springs go to ground")
        K, C = _coefficients(b, speed)
        rotor.spring(float(pos[b.n]), kyy=K[0, 0], kyz=K[0, 1], kzy=K[1, 0], kzz=K[1, 1],
                     cyy=C[0, 0], cyz=C[0, 1], czy=C[1, 0], czz=C[1, 1])


def read_ross(path: str | Path, speed: float | None = None, gravity: float = 9.81) -> Rotor:
    """Read a rotor file written by ROSS's ``Rotor.save`` (.toml or .json) into a rotorcas Rotor.

    The file is loaded by ROSS's own ``Rotor.load`` and converted by :func:`from_ross` (see
    there for ``speed`` and ``gravity``).
    """
    path = Path(path)
    if not path.is_file():
        raise ModelError(f"read_ross: no such file {path}")
    return from_ross(_ross().Rotor.load(path), speed=speed, gravity=gravity)


def _chain(rotor: Rotor) -> list[tuple[str, float, float, Any]]:
    """The rotor's beam segments and coupling springs in axial order, checked contiguous."""
    parts: list[tuple[str, float, float, Any]] = []
    for s in rotor.shafts:
        for a, b in zip(s.stations[:-1], s.stations[1:], strict=True):
            parts.append(("beam", a, b, s))
    for c in rotor.couplings:
        xm = c.x + c.length / 2
        parts += [("beam", c.x, xm, c), ("spring", xm, xm, c), ("beam", xm, c.x_end, c)]
    parts.sort(key=lambda p: (p[1], p[2]))
    for prev, nxt in itertools.pairwise(parts):
        if abs(prev[2] - nxt[1]) > 1e-9:
            raise ModelError(f"to_ross: the shaft line is not one chain at x={prev[2]:g}-"
                             f"{nxt[1]:g} m (a gap or parallel elements); ROSS numbers "
                             "its nodes along one chain of elements")
    return parts


def to_ross(
    rotor: Rotor,
    speed: float,
    equilibrium: Any = None,
    support_stiffness: float | None = None,
    coupling_length: float = 1e-6,
) -> Any:
    """Convert a rotorcas rotor into a ROSS rotor, its oil films linearised at ``speed``.

    Parameters
    ----------
    rotor : Rotor
        Shafts, couplings, disks, point masses, springs and oil-film bearings.
    speed : float
        Spin speed, rad/s: each oil film becomes a ROSS ``BearingElement`` with the
        stiffness K and damping C of the rotorcas static equilibrium at this speed (with the
        misalignment, gravity and every film), tagged ``"film@<x>"``.
    equilibrium : StaticSolution, optional
        Use it instead of solving ``rc.static(rotor, speed)``.
    support_stiffness : float, optional
        ROSS has no rigid support: with a value (N/m), each pinned support becomes a bearing of
        that stiffness in Y and Z; without one a rigid support is a ModelError.  Clamped
        supports (rotations fixed) are always a ModelError.
    coupling_length : float
        A coupling's flexible part has no length in rotorcas; ROSS places nodes by element
        length, so it gets this length (m; it shifts the positions after it only).

    Returns
    -------
    ross.Rotor
        ROSS nodes in axial order; a coupling's CLH and CRH are shaft elements of the hub
        diameter and its flexible part a massless ``CouplingElement``; a point mass is a
        ``DiskElement`` without inertia (ROSS's ``PointMass`` sits on bearing nodes only).

    Examples
    --------
    >>> import rotorcas as rc  # doctest: +SKIP
    >>> rotor = rc.load_problem("problems/jeffcott.toml").rotor  # doctest: +SKIP
    >>> report = rc.to_ross(rotor, speed=400.0).run_modal(400.0)  # doctest: +SKIP
    """
    ross = _ross()
    speed = nonnegative("to_ross speed", speed)
    _check_for_ross(rotor, support_stiffness)
    parts = _chain(rotor)
    node_x = np.asarray([parts[0][1]] + [p[2] for p in parts])
    elements = _shaft_line(ross, rotor, parts, coupling_length)

    def node(x: float) -> int:
        # a station of the shaft, never the CLH/CRH node at the same place: the first match
        # in axial order is the driving side, the shaft nodes come from the beam parts
        i = int(np.argmin(np.abs(node_x - x)))
        if abs(node_x[i] - x) > 1e-9:
            raise ModelError(f"to_ross: no node at x={x:g} m")
        return i

    disks = [ross.DiskElement(n=node(dk.x), m=dk.mass, Id=dk.Id, Ip=dk.Ip,
                              tag=f"disk@{dk.x:g}") for dk in rotor.disks]
    # ROSS's PointMass belongs to a bearing's node; a disk with no inertia is the same
    # lateral mass anywhere on the shaft
    disks += [ross.DiskElement(n=node(p.x), m=p.mass, Id=0.0, Ip=0.0, tag=f"mass@{p.x:g}")
              for p in rotor.point_masses]
    bearings = _supports(ross, rotor, node, support_stiffness)
    bearings += _films(ross, rotor, node, speed, equilibrium)
    return ross.Rotor(elements, disk_elements=disks, bearing_elements=bearings)


def _check_for_ross(rotor: Rotor, support_stiffness: float | None) -> None:
    """ModelError naming the first part of ``rotor`` that ROSS cannot represent."""
    if any(s.kind == "clamped" for s in rotor.supports):
        x = next(s.x for s in rotor.supports if s.kind == "clamped")
        raise ModelError(f"to_ross: the clamped support at x={x:g} m fixes rotations, which a "
                         "ROSS bearing cannot; replace it by a pinned support or springs")
    if rotor.supports and support_stiffness is None:
        raise ModelError(f"to_ross: the pinned support at x={rotor.supports[0].x:g} m has no "
                         "ROSS equivalent (ROSS has no rigid support); pass support_stiffness="
                         "(N/m, e.g. 1e12) to model pinned supports as stiff bearings")
    for spr in rotor.springs:
        if spr.k_rot or spr.c_rot:
            raise ModelError(f"to_ross: the spring at x={spr.x:g} m has a rotational part "
                             f"(k_rot={spr.k_rot}, c_rot={spr.c_rot}) that ROSS bearings lack")
    alpha, _ = rotor.rayleigh
    if alpha and (rotor.disks or rotor.point_masses):
        raise ModelError(f"to_ross: Rayleigh alpha={alpha} multiplies the whole mass matrix in "
                         "rotorcas (disks too) but only the shaft's in ROSS; use beta only")


def _shaft_line(ross: Any, rotor: Rotor, parts: list[tuple[str, float, float, Any]],
                coupling_length: float) -> list[Any]:
    """The ROSS shaft and coupling elements of the chain ``parts`` (:func:`_chain`): a beam
    part is a ShaftElement, a coupling's flexible part a massless CouplingElement."""
    alpha, beta = rotor.rayleigh
    mats: dict[Material, Any] = {}

    def material(m: Material) -> Any:
        if m not in mats:
            mats[m] = ross.Material(name=m.name or f"rotorcas_{len(mats)}", rho=m.rho, E=m.E,
                                    Poisson=m.nu)
        return mats[m]

    elements: list[Any] = []
    for kind, a, b, spec in parts:
        if kind == "spring":
            c = spec
            elements.append(ross.CouplingElement(
                m_l=0.0, m_r=0.0, Ip_l=0.0, Ip_r=0.0, kt_x=c.k_shear[0], kt_y=c.k_shear[1],
                kr_x=c.k_rot[0], kr_y=c.k_rot[1], ct_x=beta * c.k_shear[0],
                ct_y=beta * c.k_shear[1], cr_x=beta * c.k_rot[0], cr_y=beta * c.k_rot[1],
                o_d=c.diameter, L=coupling_length, tag=f"coupling@{c.x:g}"))
            continue
        d, di = spec.diameter, spec.inner_diameter
        elements.append(ross.ShaftElement(
            L=b - a, idl=di, odl=d, material=material(spec.material or rotor.material),
            shear_effects=rotor.beam == "timoshenko", rotary_inertia=rotor.beam != "euler",
            gyroscopic=True, shear_method_calc="cowper", alpha=alpha, beta=beta))
    return elements


def _supports(ross: Any, rotor: Rotor, node: Callable[[float], int],
              support_stiffness: float | None) -> list[Any]:
    """The springs as ROSS bearings, and the pinned supports as bearings of
    ``support_stiffness``."""
    bearings = []
    for spr in rotor.springs:
        bearings.append(ross.BearingElement(
            n=node(spr.x), kxx=spr.kyy, kxy=spr.kyz, kyx=spr.kzy, kyy=spr.kzz,
            cxx=spr.cyy, cxy=spr.cyz, cyx=spr.czy, cyy=spr.czz, tag=f"spring@{spr.x:g}"))
    for sup in rotor.supports:
        k = float(support_stiffness)  # type: ignore[arg-type]
        bearings.append(ross.BearingElement(n=node(sup.x), kxx=k, kyy=k, cxx=0.0,
                                            tag=f"pinned@{sup.x:g}"))
    return bearings


def _films(ross: Any, rotor: Rotor, node: Callable[[float], int], speed: float,
           equilibrium: Any) -> list[Any]:
    """Each oil film as a ROSS bearing with its K and C at the static equilibrium of
    ``speed`` (``equilibrium``, or solved here)."""
    if not rotor.bearing_specs:
        return []
    if equilibrium is None:
        from ..equilibrium import static

        equilibrium = static(rotor, speed=speed)
    bearings = []
    for spec, brg in zip(rotor.bearings, equilibrium.bearings, strict=True):
        K, C = np.asarray(brg.K, dtype=float), np.asarray(brg.C, dtype=float)
        bearings.append(ross.BearingElement(
            n=node(spec.x), kxx=K[0, 0], kxy=K[0, 1], kyx=K[1, 0], kyy=K[1, 1],
            cxx=C[0, 0], cxy=C[0, 1], cyx=C[1, 0], cyy=C[1, 1], tag=f"film@{spec.x:g}"))
        log.info("film at x=%g m: K=%s N/m, C=%s N s/m at %g rad/s", spec.x, K.tolist(),
                 C.tolist(), speed)
    return bearings


def lateral_frequencies(rs_rotor: Any, speed: float, n: int | None = None) -> np.ndarray:
    """ROSS's damped natural frequencies (rad/s) of the lateral modes only, ascending.

    ROSS's 6-DOF model also has axial and torsional modes, which rotorcas does not model;
    this keeps the eigenvalues of ``rs_rotor.run_modal(speed, sparse=False)`` whose
    eigenvectors live in the lateral DOFs (x, y, alpha, beta), with Im > 0, and leaves out
    overdamped roots (Im < 1e-3 |lambda|, a real pair split by round-off or gyroscopic
    coupling) as :func:`rotorcas.modal` does, so that the two lists compare one to one.
    """
    nd = int(rs_rotor.number_dof)
    modal = rs_rotor.run_modal(speed, num_modes=2 * rs_rotor.ndof, sparse=False)
    vec = np.asarray(modal.evectors)[: rs_rotor.ndof]
    lat = np.zeros(rs_rotor.ndof, dtype=bool)
    for k in LATERAL:
        lat[k::nd] = True
    share = np.sum(np.abs(vec[lat]) ** 2, axis=0) / np.sum(np.abs(vec) ** 2, axis=0)
    ev = np.asarray(modal.evalues)
    keep = (share > 0.5) & (ev.imag > 0) & (ev.imag > 1e-3 * np.abs(ev))
    wd = np.sort(ev.imag[keep])
    return wd if n is None else wd[:n]


