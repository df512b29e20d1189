"""The Rotor builder: describe a shaft line by axial position, one call per component.

The builder only records what it is told (in the order of the calls, so that a problem file
can mirror it, as the records of :mod:`rotorcas.model.components`);
:func:`rotorcas.model.assemble` turns the record into matrices.  Every call
validates its own arguments at once; whether a station has a node is checked as soon as the
shafts that could carry it exist, and again at assembly.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from .._validate import choice, fmt, nonnegative, positive, vector
from ..errors import ModelError
from ..schema import NUM, STR, param
from ..schema import within as _check
from .assembly import Model, assemble
from .checks import (
    RANGES,
    check_journal,
    no_film_at_support,
    once,
    spring_on_support,
)
from .checks import material as _material
from .checks import station as _station
from .components import (
    SUPPORTS,
    BearingSpec,
    CouplingSpec,
    DampingSpec,
    DiskSpec,
    MisalignmentSpec,
    PointMassSpec,
    ShaftSpec,
    SpringSpec,
    SupportSpec,
    UnbalanceSpec,
)
from .elements import BEAMS
from .material import STEEL, Material
from .stations import nearest_node_message, shaft_stations

__all__ = [
    "BearingSpec",
    "CouplingSpec",
    "DiskSpec",
    "MisalignmentSpec",
    "PointMassSpec",
    "Rotor",
    "ShaftSpec",
    "SpringSpec",
    "SupportSpec",
    "UnbalanceSpec",
]

def _pair(name: str, value: float | Sequence[float]) -> tuple[float, float]:
    arr = np.atleast_1d(np.asarray(value, dtype=float))
    if arr.size == 1:
        arr = np.repeat(arr, 2)
    vals = vector(name, arr, 2)
    key = name.split()[-1]
    for v in vals:
        _check(CouplingSpec, key, positive(name, v), name)
    return float(vals[0]), float(vals[1])


_MISSING = object()


@dataclass
class Rotor:
    """A shaft line described by axial position.

    Parameters
    ----------
    material : Material
        Default material of shafts and coupling halves.
    beam : {"timoshenko", "rayleigh", "euler"}
        Beam theory of every shaft element: Timoshenko (shear and rotary inertia), Rayleigh
        (rotary inertia, no shear) or Euler-Bernoulli (neither); all keep the gyroscopic
        coupling of the shaft's polar inertia.
    gravity : float
        Gravitational acceleration along -Z, m/s^2 (0 for a vertical rotor).

    Examples
    --------
    >>> import numpy as np, rotorcas as rc
    >>> rotor = rc.Rotor(material=rc.STEEL, beam="timoshenko")
    >>> rotor.shaft(np.linspace(0.0, 0.6, 7), diameter=0.02)
    >>> rotor.disk(0.3, mass=10.0, Ip=0.1, Id=0.05)
    >>> rotor.support(0.0, "pinned"); rotor.support(0.6, "pinned")
    >>> rotor.model.n_dofs
    28
    """

    material: Material = STEEL
    beam: str = param("timoshenko", kind=STR, help="beam theory of every shaft element: "
                                                  + ", ".join(BEAMS))
    gravity: float = param(9.81, kind=NUM, range=RANGES["gravity"], zero=True,
                           help="gravitational acceleration along -Z (0: a vertical rotor)")
    shafts: tuple[ShaftSpec, ...] = ()
    couplings: tuple[CouplingSpec, ...] = ()
    disks: tuple[DiskSpec, ...] = ()
    point_masses: tuple[PointMassSpec, ...] = ()
    supports: tuple[SupportSpec, ...] = ()
    springs: tuple[SpringSpec, ...] = ()
    bearing_specs: tuple[BearingSpec, ...] = ()
    unbalances: tuple[UnbalanceSpec, ...] = ()
    misalignments: tuple[MisalignmentSpec, ...] = ()
    rayleigh: tuple[float, float] = (0.0, 0.0)
    _model: Model | None = field(default=None, init=False, repr=False, compare=False)

    def __post_init__(self) -> None:
        self._validate_options()

    def _validate_options(self) -> None:
        if not isinstance(self.material, Material):
            raise ModelError(f"Rotor.material must be a rotorcas Material, got {self.material!r}")
        _material("Rotor.material", self.material)
        choice("Rotor.beam", self.beam, BEAMS)
        _check(Rotor, "gravity", self.gravity, "Rotor.gravity")

    def __setattr__(self, name: str, value: Any) -> None:
        # Any change of a field invalidates the assembled model (the component records are
        # tuples, so the builder methods are the way to add to them), and a changed option
        # is validated like the constructor's: a refused value leaves the rotor as it was.
        old = self.__dict__.get(name, _MISSING)
        object.__setattr__(self, name, value)
        if name == "_model":
            return
        object.__setattr__(self, "_model", None)
        if name in ("material", "beam", "gravity") and "gravity" in self.__dict__:
            try:
                self._validate_options()
            except ModelError:
                object.__setattr__(self, name, old)
                raise

    def _add(self, name: str, spec: Any) -> None:
        setattr(self, name, (*getattr(self, name), spec))

    # -- components -------------------------------------------------------------------------
    def shaft(
        self,
        stations: Sequence[float],
        diameter: float,
        inner_diameter: float = 0.0,
        material: Material | None = None,
    ) -> None:
        """Add shaft elements between consecutive ``stations`` (m, increasing)."""
        st = np.asarray(stations, dtype=float).reshape(-1)
        if st.size < 2:
            raise ModelError(f"shaft stations need at least 2 entries, got {fmt(st)}")
        if not np.all(np.isfinite(st)):
            raise ModelError(f"shaft stations must be finite, got {fmt(st)}")
        if np.any(np.diff(st) <= 0):
            raise ModelError(f"shaft stations must increase strictly, got {fmt(st)}")
        for v in st:
            _station("shaft station", v)
        short = float(np.min(np.diff(st)))
        if short < RANGES["element"][0]:
            raise ModelError(f"shaft stations {fmt(st)}: an element is {short:g} m long; "
                             f"elements shorter than {RANGES['element'][0]:g} m are refused "
                             "(merge the nearly coincident stations)")
        d = _check(ShaftSpec, "diameter", positive("shaft diameter", diameter),
                   "shaft diameter")
        di = _check(ShaftSpec, "inner_diameter",
                    nonnegative("shaft inner_diameter", inner_diameter), "shaft inner_diameter")
        if di >= d:
            raise ModelError(f"shaft inner_diameter={di!r} must be < diameter={d!r}")
        if material is not None:
            self._check_material("shaft material", material)
        lo, hi = float(st[0]), float(st[-1])
        for s in self.shafts:
            if not (lo < s.stations[-1] - 1e-9 and hi > s.stations[0] + 1e-9):
                continue
            if _same_elements(st, np.asarray(s.stations)) \
                    and (s.diameter, s.inner_diameter, s.material) == (d, di, material):
                raise ModelError(
                    f"shaft {lo:g}-{hi:g} m overlaps the shaft {s.stations[0]:g}-"
                    f"{s.stations[-1]:g} m given before with the same stations and section: "
                    "it is given twice (a layer on the same stations, such as a sleeve, "
                    "has another section)")
            if not _same_elements(st, np.asarray(s.stations)):
                raise ModelError(
                    f"shaft {lo:g}-{hi:g} m overlaps the shaft {s.stations[0]:g}-"
                    f"{s.stations[-1]:g} m given before with other stations: give each "
                    "stretch of shaft once (shafts of different diameters meet at a shared "
                    "end station), or a layer (a sleeve) on exactly the same stations")
        spec = ShaftSpec(tuple(map(float, st)), d, di, material)
        for b in self.bearing_specs:
            check_journal(b.x, b.model, (*self.shafts, spec), self.couplings)
        self._add("shafts", spec)

    def coupling(
        self,
        x: float,
        k_shear: float | Sequence[float],
        k_rot: float | Sequence[float],
        length: float = 0.04,
        diameter: float = 0.06,
        inner_diameter: float = 0.0,
        material: Material | None = None,
    ) -> None:
        """Add a coupling (CLH + CF + CRH) from ``x`` to ``x + length``.

        ``k_shear`` (N/m) and ``k_rot`` (N m/rad) are a value for both planes or a pair
        (Y, Z) / (about Y, about Z).  The driving shaft must end at ``x`` and the driven shaft
        start at ``x + length``.
        """
        x = _station("coupling x", x)
        ks = _pair("coupling k_shear", k_shear)
        kr = _pair("coupling k_rot", k_rot)
        length = _check(CouplingSpec, "length", positive("coupling length", length),
                        "coupling length")
        d = _check(CouplingSpec, "diameter", positive("coupling diameter", diameter),
                   "coupling diameter")
        di = _check(CouplingSpec, "inner_diameter",
                    nonnegative("coupling inner_diameter", inner_diameter),
                    "coupling inner_diameter")
        if di >= d:
            raise ModelError(f"coupling inner_diameter={di!r} must be < diameter={d!r}")
        if material is not None:
            self._check_material("coupling material", material)
        if any(abs(c.x - x) < 1e-9 for c in self.couplings):
            raise ModelError(f"coupling at x={x:g} m: there is already a coupling at this "
                             "station; give one coupling per station")
        spec = CouplingSpec(x, ks, kr, length, d, di, material)
        for b in self.bearing_specs:
            check_journal(b.x, b.model, self.shafts, (*self.couplings, spec))
        self._add("couplings", spec)

    def disk(self, x: float, mass: float, Ip: float, Id: float) -> None:
        """Add a rigid disk: mass (kg), polar Ip and diametral Id inertia (kg m^2)."""
        spec = DiskSpec(
            _station("disk x", x),
            _check(DiskSpec, "mass", nonnegative("disk mass", mass), "disk mass"),
            _check(DiskSpec, "Ip", nonnegative("disk Ip", Ip), "disk Ip"),
            _check(DiskSpec, "Id", nonnegative("disk Id", Id), "disk Id"),
        )
        self._check_station(spec.x, "disk")
        once(spec.x, "disk", self.disks, "combine them into one disk (masses and "
             "inertias add)")
        self._add("disks", spec)

    def point_mass(self, x: float, mass: float) -> None:
        """Add a concentrated translational mass (kg)."""
        spec = PointMassSpec(_station("point_mass x", x),
                             _check(PointMassSpec, "mass", positive("point_mass mass", mass),
                                    "point_mass mass"))
        self._check_station(spec.x, "point_mass")
        once(spec.x, "point_mass", self.point_masses, "combine them into one (the "
             "masses add)")
        self._add("point_masses", spec)

    def support(self, x: float, kind: str) -> None:
        """Add a rigid support: ``"clamped"`` (deep-groove ball bearing of the motor:
        translations and rotations fixed) or ``"pinned"`` (self-aligning: translations fixed)."""
        spec = SupportSpec(_station("support x", x), choice("support kind", kind, SUPPORTS))
        self._check_station(spec.x, "support")
        once(spec.x, "support", self.supports, "give one support per station "
             "('clamped' fixes the rotations too)")
        self._no_film_at_support(spec.x, "support")
        for spr in self.springs:
            if abs(spr.x - spec.x) < 1e-9:
                spring_on_support(spr, spec)
        self._add("supports", spec)

    def spring(self, x: float, **coefficients: float) -> None:
        """Add a linear spring-damper to ground.

        Keywords: kyy, kyz, kzy, kzz (N/m), cyy, cyz, czy, czz (N s/m), and the optional
        rotational spring k_rot (N m/rad) and damper c_rot (N m s/rad) about Y and Z.
        """
        allowed = [f.name for f in SpringSpec.__dataclass_fields__.values() if f.name != "x"]
        for key, value in coefficients.items():
            if key not in allowed:
                from .._validate import suggest

                raise ModelError(
                    f"spring got an unknown coefficient {key!r}{suggest(key, allowed)}; "
                    f"accepted: {', '.join(allowed)}"
                )
            _check(SpringSpec, key, value, f"spring {key}")
        spec = SpringSpec(_station("spring x", x),
                          **{k: float(v) for k, v in coefficients.items()})
        self._check_station(spec.x, "spring")
        once(spec.x, "spring", self.springs, "combine the coefficients into one "
             "spring (they add)")
        for sup in self.supports:
            if abs(sup.x - spec.x) < 1e-9:
                spring_on_support(spec, sup)
        self._add("springs", spec)

    def bearing(self, x: float, model: Any) -> None:
        """Place an oil-film bearing (e.g. :class:`rotorcas.ShortBearing`) at station ``x``.

        Raises
        ------
        ModelError
            The model has no ``force``, states magnitudes outside the physical ranges, sits
            on a rigid support or beside another bearing, or its journal diameter and the
            shaft's outer diameter at ``x`` (either side of a shoulder) differ by more than a
            factor 1.5 (a unit slip, or a radius for a diameter).  Between 5 % and that factor
            a UserWarning says so (a uniform beam through a stepped journal is a legitimate
            approximation).  Checked again when a shaft or coupling reaching ``x`` is added
            later, and at assembly (``rotorcas.model.checks.check_journal``).
        """
        if not callable(getattr(model, "force", None)):
            raise ModelError(
                f"bearing model must provide force(y, z, ydot, zdot, speed), got {model!r}"
            )
        spec = BearingSpec(_station("bearing x", x), model)
        self._check_station(spec.x, "bearing")
        if any(abs(b.x - spec.x) < 1e-9 for b in self.bearing_specs):
            raise ModelError(f"bearing at x={spec.x:g} m: there is already a bearing at this "
                             "station; give one bearing per station")
        self._no_film_at_support(spec.x, "bearing")
        check_journal(spec.x, model, self.shafts, self.couplings)
        self._add("bearing_specs", spec)

    def unbalance(self, x: float, me: float, phase: float = 0.0) -> None:
        """Add an unbalance ``me`` (kg m) at angle ``phase`` (rad, from +Y towards +Z)."""
        spec = UnbalanceSpec(
            _station("unbalance x", x),
            _check(UnbalanceSpec, "me", nonnegative("unbalance me", me), "unbalance me"),
            _check(UnbalanceSpec, "phase", phase, "unbalance phase"),
        )
        # several unbalances may share a station (correction planes, a superposition
        # study): their forces add, in every analysis
        self._check_station(spec.x, "unbalance")
        self._add("unbalances", spec)

    def misalign(
        self,
        x: float,
        parallel: Sequence[float] = (0.0, 0.0),
        angular: Sequence[float] = (0.0, 0.0),
    ) -> None:
        """Misalign the coupling at station ``x`` (eq. 1-2).

        ``parallel`` = (y, z) offsets in m and ``angular`` = (rot_y, rot_z) in rad, imposed as
        (DOF of the coupling's right node) = (same DOF of the driven shaft's first node) +
        offset.  A second call for the same coupling replaces the first.
        """
        x = _station("misalign x", x)
        par = tuple(map(float, vector("misalign parallel", parallel, 2)))
        ang = tuple(map(float, vector("misalign angular", angular, 2)))
        for v in par:
            _check(MisalignmentSpec, "parallel", v, "misalign parallel")
        for v in ang:
            _check(MisalignmentSpec, "angular", v, "misalign angular")
        if not any(abs(c.x - x) < 1e-9 for c in self.couplings):
            stations = ", ".join(f"{c.x:g}" for c in self.couplings)
            have = f"couplings start at: {stations} m" if stations else "the rotor has none yet"
            raise ModelError(
                f"misalign: there is no coupling at x={x:g} ({have}); misalignment is imposed "
                "at a coupling's station"
            )
        kept = tuple(m for m in self.misalignments if abs(m.x - x) >= 1e-9)
        self.misalignments = (*kept, MisalignmentSpec(x, par, ang))  # type: ignore[arg-type]

    def damping(self, alpha: float = 0.0, beta: float = 0.0) -> None:
        """Rayleigh damping of the rotor structure: C = alpha M + beta K_structure.

        K_structure holds the shaft and coupling elements (not supports or bearings).
        """
        self.rayleigh = (_check(DampingSpec, "alpha", alpha, "damping alpha"),
                         _check(DampingSpec, "beta", beta, "damping beta"))

    # -- queries ------------------------------------------------------------------------------
    @property
    def model(self) -> Model:
        """The assembled model (built on first use, rebuilt after any change)."""
        if self._model is None:
            # the builder checks each journal as it comes; this catches records set directly
            for b in self.bearing_specs:
                check_journal(b.x, b.model, self.shafts, self.couplings)

            self._model = assemble(self)
        return self._model

    @property
    def bearings(self) -> list[BearingSpec]:
        """The oil-film bearings in axial order, each with ``.x`` and ``.model``."""
        return sorted(self.bearing_specs, key=lambda b: b.x)

    def __str__(self) -> str:
        """What the rotor holds, one line per kind of component (``repr`` gives every field).

        >>> import rotorcas as rc
        >>> r = rc.Rotor()
        >>> r.shaft([0.0, 0.3, 0.6], diameter=0.02); r.disk(0.3, mass=10.0, Ip=0.1, Id=0.05)
        >>> r.support(0.0, "pinned"); r.support(0.6, "pinned"); r.unbalance(0.3, me=1e-4)
        >>> print(r)
        Rotor (timoshenko beams, steel, gravity 9.81 m/s^2)
          shafts: 1, x = 0-0.6 m, diameters 0.02 m
          disks: 1 at x = 0.3 m
          supports: 2 at x = 0, 0.6 m (pinned, pinned)
          unbalances: 1 at x = 0.3 m (me = 0.0001 kg m)
        """
        def at(items: Any) -> str:
            return ", ".join(f"{it.x:g}" for it in items)

        m = self.material
        mat = m.name or f"E = {m.E:g} Pa, rho = {m.rho:g} kg/m^3"
        lines = [f"Rotor ({self.beam} beams, {mat}, gravity {self.gravity:g} m/s^2)"]
        if self.shafts:
            xs = [x for s in self.shafts for x in s.stations]
            ds = sorted({s.diameter for s in self.shafts})
            lines.append(f"  shafts: {len(self.shafts)}, x = {min(xs):g}-{max(xs):g} m, "
                         f"diameters {', '.join(f'{d:g}' for d in ds)} m")
        parts = [("couplings", self.couplings, ""), ("disks", self.disks, ""),
                 ("point masses", self.point_masses, ""),
                 ("supports", self.supports,
                  ", ".join(s.kind for s in self.supports)),
                 ("springs", self.springs, ""),
                 ("bearings", self.bearings,
                  ", ".join(f"{type(b.model).__name__} {getattr(b.model, 'kind', '')}".strip()
                            for b in self.bearings)),
                 ("unbalances", self.unbalances,
                  ", ".join(f"me = {u.me:g} kg m" for u in self.unbalances)),
                 ("misalignments", self.misalignments,
                  "; ".join(f"parallel {1e6 * a.parallel[0]:g}, {1e6 * a.parallel[1]:g} um, "
                            f"angular {1e3 * a.angular[0]:g}, {1e3 * a.angular[1]:g} mrad"
                            for a in self.misalignments))]
        for name, items, detail in parts:
            if items:
                lines.append(f"  {name}: {len(items)} at x = {at(items)} m"
                             + (f" ({detail})" if detail else ""))
        if any(self.rayleigh):
            lines.append(f"  damping: alpha = {self.rayleigh[0]:g} 1/s, beta = "
                         f"{self.rayleigh[1]:g} s")
        return "\n".join(lines)

    def __getstate__(self) -> dict[str, Any]:
        state = dict(self.__dict__)
        state["_model"] = None  # rebuilt where it is needed (e.g. in a sweep's worker)
        return state

    def __setstate__(self, state: dict[str, Any]) -> None:
        self.__dict__.update(state)

    def _check_material(self, name: str, material: Any) -> None:
        if not isinstance(material, Material):
            raise ModelError(f"{name} must be a rotorcas Material, got {material!r}")
        _material(name, material)

    def _no_film_at_support(self, x: float, what: str) -> None:
        no_film_at_support(self.supports if what == "bearing" else self.bearing_specs, x, what)

    def _check_station(self, x: float, what: str) -> None:
        """Fail early when the shafts that would carry ``x`` already exist and have no node."""
        if not self.shafts:
            return
        nodes = shaft_stations(self.shafts)
        if nodes.size and nodes[0] - 1e-9 <= x <= nodes[-1] + 1e-9:
            if np.min(np.abs(nodes - x)) > 1e-9:
                raise ModelError(f"{what} at x={x:g} m: {nearest_node_message(nodes, x)}")


def _same_elements(a: np.ndarray, b: np.ndarray) -> bool:
    """Whether two shafts have the same stations where their spans overlap: then they are
    layers of one stretch (a sleeve, ROSS's stacked elements) whose element matrices add."""
    lo, hi = max(a[0], b[0]), min(a[-1], b[-1])
    ina = a[(a >= lo - 1e-9) & (a <= hi + 1e-9)]
    inb = b[(b >= lo - 1e-9) & (b <= hi + 1e-9)]
    return ina.size == inb.size and bool(np.allclose(ina, inb, rtol=0.0, atol=1e-9))

