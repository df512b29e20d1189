"""The builder's sanity checks: physical ranges and components that cannot share a station.

The ranges are far wider than any machine (a legitimate value is never refused: couplings
up to 1e15 N/m, massless shafts of 1e-9 kg/m^3) but refuse a 1e308 or 1e-300 typo with its
accepted range instead of letting it fail inside a factorisation later.  A film model
declares and checks its own (:class:`rotorcas.bearings.JournalBearing`).
"""

from __future__ import annotations

import warnings
from collections.abc import Sequence
from typing import Any

import numpy as np

from .. import schema
from .._validate import bounded, finite, fmt
from ..errors import ModelError

__all__ = ["JOURNAL_REFUSE", "JOURNAL_TOLERANCE", "RANGES", "check_journal",
           "material", "no_film_at_support", "once", "spring_on_support", "station", "within"]

#: Physical ranges checked by the builder (lo, hi, unit): far wider than any machine, so a
#: legitimate value is never refused, but narrow enough that a 1e308 or 1e-300 typo is
#: refused here with its range instead of failing inside a factorisation later.
RANGES: dict[str, tuple[float, float, str]] = {
    "station": (0.0, 1e3, "m"),            # |x|
    "element": (1e-6, 1e3, "m"),           # shortest shaft element
    "diameter": (1e-6, 100.0, "m"),
    "E": (1e3, 1e18, "Pa"),                # up to a rigid-shaft idealisation
    "rho": (1e-9, 1e6, "kg/m^3"),
    "k_shear": (1e-12, 1e15, "N/m"),
    "k_rot": (1e-12, 1e14, "N m/rad"),
    "k": (1e-12, 1e15, "N/m"),             # spring stiffness (0 too)
    "c": (1e-12, 1e12, "N s/m"),           # spring damping (0 too)
    "c_rot": (1e-12, 1e12, "N m s/rad"),
    "mass": (1e-12, 1e8, "kg"),
    "inertia": (1e-15, 1e8, "kg m^2"),
    "me": (1e-15, 1e3, "kg m"),
    "phase": (0.0, 1e3, "rad"),
    "parallel": (0.0, 1.0, "m"),
    "angular": (0.0, 0.5, "rad"),
    "gravity": (1e-6, 1e4, "m/s^2"),
    "alpha": (1e-12, 1e6, "1/s"),
    "beta": (1e-15, 1.0, "s"),
}


def within(name: str, key: str, value: float, zero: bool = False,
           signed: bool = False) -> float:
    """Check ``value`` against ``RANGES[key]`` (see :func:`rotorcas._validate.bounded`)."""
    lo, hi, unit = RANGES[key]
    return bounded(name, value, lo, hi, unit, zero=zero, signed=signed)


def station(name: str, value: float) -> float:
    """A finite axial station within the range."""
    _, hi, unit = RANGES["station"]
    v = finite(name, value)
    if abs(v) > hi:
        raise ModelError(f"{name}={fmt(v)} {unit} is outside the physical range "
                         f"[-{hi:g}, {hi:g}] {unit}")
    return v


def material(name: str, value: Any) -> Any:
    """Check a material's magnitudes (its own class checks signs and Poisson's ratio)."""
    for key in ("E", "rho"):  # the ranges its fields declare
        schema.within(type(value), key, getattr(value, key), f"{name} {key}")
    return value


def once(x: float, what: str, existing: Sequence[Any], fix: str) -> None:
    """Refuse a second component of one kind at a station."""
    if any(abs(e.x - x) < 1e-9 for e in existing):
        article = "an" if what[0] in "aeiou" else "a"
        raise ModelError(f"{what} at x={x:g} m: there is already {article} {what} at this "
                         f"station; {fix}")


def no_film_at_support(others: Sequence[Any], x: float, what: str) -> None:
    """A bearing where a rigid support is (``others``: the supports), or the reverse."""
    # a rigid support pins the journal at the bearing centre: the film would carry a
    # vanishing load and its coefficients be meaningless (1e21 N/m^2 from a 1e-24 N load)
    if not any(abs(o.x - x) < 1e-9 for o in others):
        return
    raise ModelError(
        f"{what} at x={x:g} m: a rigid support and an oil-film bearing at the same station "
        "(the support holds the journal, so the film would carry no load); remove one of "
        "them (the oil-film bearing is itself the support there)")


def spring_on_support(spr: Any, sup: Any) -> None:
    """Refuse a spring whose coefficients act only on DOFs the support fixes."""
    trans = any(getattr(spr, k) != 0.0 for k in ("kyy", "kyz", "kzy", "kzz", "cyy", "cyz",
                                                  "czy", "czz"))
    rot = spr.k_rot != 0.0 or spr.c_rot != 0.0
    if trans or (rot and sup.kind == "clamped"):
        fixed = "translations and rotations" if sup.kind == "clamped" else "translations"
        raise ModelError(
            f"spring at x={spr.x:g} m: the {sup.kind} support there fixes the {fixed}, so "
            "the spring's coefficients on them do nothing; remove the spring or the "
            "support" + (" (a pinned support takes a rotational spring: k_rot, c_rot only)"
                         if sup.kind == "pinned" else ""))


#: A film model's journal diameter against the outer diameter of the shaft it sits on (the
#: film force scales with R, its coefficients with R L^3, so both must describe one journal).
#: Within JOURNAL_TOLERANCE (relative) they agree: room for a journal a little larger than the
#: nominal shaft (a thin sleeve, a ground journal).  Up to a ratio JOURNAL_REFUSE either way
#: the builder warns: a beam model often keeps a shaft uniform through a journal that is in
#: fact stepped, a legitimate approximation whose stiffness error the user should know of.
#: Beyond that ratio the two cannot be one journal (a unit slip, 50 m for 50 mm, or a radius
#: given for a diameter): refused, since it otherwise runs to a film force of mega-newtons
#: with no warning.  A thick sleeve belongs in the model as a shaft layer on the journal's
#: stations (its mass and stiffness count), and the bearing then matches that layer.
JOURNAL_TOLERANCE = 0.05
JOURNAL_REFUSE = 1.5


def _journal_diameter(model: Any) -> float | None:
    """The journal diameter a film model states (directly, by its radius, or through the
    model it wraps: a fitted bearing's ``bearing``, a table's ``base``); None if none."""
    for src in (model, getattr(model, "bearing", None), getattr(model, "base", None)):
        if src is None:
            continue
        for attr, factor in (("diameter", 1.0), ("radius", 2.0)):
            v = getattr(src, attr, None)
            if isinstance(v, int | float | np.floating) and not isinstance(v, bool):
                return factor * float(v)
    return None


def _outer_diameters(shafts: Sequence[Any], couplings: Sequence[Any], x: float) -> list[float]:
    """Outer diameter of the shaft line just left and just right of station ``x`` (of layers
    on one stretch, the largest); empty where no shaft or coupling reaches ``x``."""
    spans = [(s.stations[0], s.stations[-1], s.diameter) for s in shafts]
    spans += [(c.x, c.x_end, c.diameter) for c in couplings]
    out = []
    for left in (True, False):
        ds = [d for lo, hi, d in spans
              if (lo < x - 1e-9 <= hi if left else lo <= x + 1e-9 < hi)]
        if ds:
            out.append(max(ds))
    return out


def check_journal(x: float, model: Any, shafts: Sequence[Any], couplings: Sequence[Any]) -> None:
    """Refuse a film model whose journal diameter is not the shaft's at its station.

    Accepted when it is within :data:`JOURNAL_TOLERANCE` (relative) of the outer diameter on
    either side of ``x`` (a bearing at a shoulder sits on one of the two); a UserWarning up
    to a ratio :data:`JOURNAL_REFUSE`, a ModelError beyond.  Nothing is checked while no
    shaft reaches ``x`` yet, or for a model that states no diameter.
    """
    d_brg = _journal_diameter(model)
    ds = _outer_diameters(shafts, couplings, x)
    if d_brg is None or not ds:
        return
    if any(abs(d_brg - d) <= JOURNAL_TOLERANCE * d for d in ds):
        return
    shaft = " and ".join(f"{fmt(d)} m" for d in sorted(set(ds)))
    gap = min(max(d_brg / d, d / d_brg) for d in ds)
    what = (f"bearing at x={x:g} m: the film model's journal diameter={fmt(d_brg)} m differs "
            f"from the shaft's outer diameter {shaft} there by a factor {gap:.4g}")
    fix = ("give the bearing the shaft's diameter, or model the journal's section as the "
           "shaft there (a journal sleeve is a shaft layer on the journal's stations, and the "
           "bearing then matches the layer)")
    if gap > JOURNAL_REFUSE:
        raise ModelError(
            f"{what} (accepted: within {JOURNAL_TOLERANCE:.0%}, warned up to a factor "
            f"{JOURNAL_REFUSE:g}); check the units of both (m, not mm; a diameter, not a "
            f"radius), or {fix}")
    warnings.warn(f"{what} (more than {JOURNAL_TOLERANCE:.0%}): the film and the shaft "
                  f"describe different journals; {fix}", UserWarning, stacklevel=3)
