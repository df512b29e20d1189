"""Measured vibration data: probes, the CSV format and synthetic data from the forward model.

A proximity probe at station ``x`` (m) pointing at ``angle`` (rad, from +Y towards +Z)
reads ``cos(angle) y(x, t) + sin(angle) z(x, t)``.  Per speed and probe the data hold any of

- ``quantity = "static"``: the static displacement (the DC gap change) from the static
  equilibrium, m (the orbit's small 0X shift is not part of it);
- ``quantity = "harmonic"``: harmonic ``k`` (kX of the spin speed): zero-to-peak amplitude
  ``value`` (m) and ``phase`` (rad), the signal being ``value cos(k Omega t + phase)`` with
  t = 0 where the unbalance phase is measured (the keyphasor), as :class:`rotorcas.post.
  Harmonics`.

``sigma`` is the standard deviation (m): of the static value, and of each Cartesian part
of the complex amplitude ``value exp(i phase)`` (so the amplitude's standard deviation is
sigma and the phase's is sigma / value).

The CSV has one row per measurement and these columns (the unit suffix is optional on
reading): ``speed_rad_s, x_m, angle_rad, quantity, harmonic, value_m, phase_rad, sigma_m``.
"""

from __future__ import annotations

import csv
import dataclasses
from collections.abc import Iterable, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from .._validate import fmt, nonnegative
from ..errors import ModelError
from ..model.rotor import Rotor
from ..probes import Probe, as_probe

__all__ = ["COLUMNS", "Measurements", "read_measurements", "synthetic_measurements",
           "write_measurements"]

COLUMNS = ("speed_rad_s", "x_m", "angle_rad", "quantity", "harmonic", "value_m", "phase_rad",
           "sigma_m")
QUANTITIES = ("static", "harmonic")


def as_probes(probes: Iterable[Probe | Sequence[Any]]) -> tuple[Probe, ...]:
    """Probes from ``Probe`` objects or ``(x, angle)`` pairs (anything
    :func:`rotorcas.probes.as_probe` takes), each along a fixed direction."""
    out = []
    for p in probes:
        probe = as_probe(p)
        if isinstance(probe.angle, str):
            raise ModelError(f"probe {probe.name!r}: a measurement is taken along a fixed "
                             f"direction (angle in rad), not along the orbit's {probe.angle} "
                             "axis")
        out.append(probe)
    if not out:
        raise ModelError("probes must name at least one (x, angle) probe")
    return tuple(out)


@dataclass(frozen=True)
class Measurements:
    """Vibration measurements, one entry per row (see the module docstring for the meaning).

    Attributes
    ----------
    speed : ndarray (n,)
        Spin speed, rad/s.
    x : ndarray (n,)
        Probe station, m.
    angle : ndarray (n,)
        Probe direction, rad from +Y towards +Z.
    quantity : tuple of str
        "static" or "harmonic".
    harmonic : ndarray (n,) of int
        k of kX (0 for static rows).
    value : ndarray (n,)
        Static displacement or zero-to-peak amplitude, m.
    phase : ndarray (n,)
        Phase of the harmonic, rad (0 for static rows).
    sigma : ndarray (n,)
        Standard deviation, m (> 0).

    Examples
    --------
    >>> import rotorcas as rc
    >>> m = rc.Measurements.from_rows([(500.0, 0.2205, 0.0, "static", 0, 1.2e-5, 0.0, 1e-7)])
    >>> len(m), m.speeds.tolist()
    (1, [500.0])
    """

    speed: np.ndarray
    x: np.ndarray
    angle: np.ndarray
    quantity: tuple[str, ...]
    harmonic: np.ndarray
    value: np.ndarray
    phase: np.ndarray
    sigma: np.ndarray

    def __post_init__(self) -> None:
        n = len(self.quantity)
        for name in ("speed", "x", "angle", "value", "phase", "sigma"):
            arr = np.asarray(getattr(self, name), dtype=float).reshape(-1)
            if arr.size != n:
                raise ModelError(f"measurements: column {name!r} has {arr.size} entries, "
                                 f"quantity has {n}; every column needs one entry per row")
            if not np.all(np.isfinite(arr)):
                raise ModelError(f"measurements: column {name!r} holds NaN or inf")
            object.__setattr__(self, name, arr)
        h = np.asarray(self.harmonic).reshape(-1)
        if h.size != n or not np.all(np.asarray(h, dtype=float) == np.round(h)):
            raise ModelError("measurements: column 'harmonic' must hold one integer per row")
        object.__setattr__(self, "harmonic", h.astype(int))
        object.__setattr__(self, "quantity", tuple(str(q) for q in self.quantity))
        for i, q in enumerate(self.quantity):
            if q not in QUANTITIES:
                raise ModelError(f"measurements row {i}: quantity={q!r} is not one of "
                                 f"{QUANTITIES}")
            if q == "harmonic" and self.harmonic[i] < 1:
                raise ModelError(f"measurements row {i}: a harmonic row needs harmonic >= 1, "
                                 f"got {self.harmonic[i]}")
            if q == "harmonic" and self.value[i] < 0:
                raise ModelError(f"measurements row {i}: amplitude value={fmt(self.value[i])} "
                                 "must be >= 0 (a zero-to-peak amplitude)")
        if np.any(self.speed <= 0):
            raise ModelError("measurements: every speed must be > 0 rad/s")
        if np.any(self.sigma <= 0):
            i = int(np.argmin(self.sigma))
            raise ModelError(f"measurements row {i}: sigma={fmt(self.sigma[i])} must be > 0 m "
                             "(a standard deviation)")

    @classmethod
    def read(cls, path: str | Path) -> Measurements:
        """The measurements of a CSV file (:func:`read_measurements`; :meth:`to_csv` writes
        one): ``rc.Measurements.read("m.csv")``."""
        return read_measurements(path)

    @classmethod
    def from_rows(cls, rows: Iterable[Sequence[object]]) -> Measurements:
        """From rows (speed, x, angle, quantity, harmonic, value, phase, sigma)."""
        rows = [tuple(r) for r in rows]
        if any(len(r) != 8 for r in rows):
            raise ModelError("each measurement row needs 8 entries: " + ", ".join(COLUMNS))
        cols = list(zip(*rows, strict=True)) if rows else [()] * 8
        return cls(speed=np.array(cols[0], float), x=np.array(cols[1], float),
                   angle=np.array(cols[2], float), quantity=tuple(map(str, cols[3])),
                   harmonic=np.array(cols[4], dtype=float).astype(int),
                   value=np.array(cols[5], float), phase=np.array(cols[6], float),
                   sigma=np.array(cols[7], float))

    def __len__(self) -> int:
        return len(self.quantity)

    @property
    def speeds(self) -> np.ndarray:
        """The distinct speeds, ascending, rad/s."""
        return np.unique(self.speed)

    @property
    def probes(self) -> tuple[Probe, ...]:
        """The distinct probes, in order of first appearance."""
        seen: dict[tuple[float, float], Probe] = {}
        for x, a in zip(self.x, self.angle, strict=True):
            seen.setdefault((float(x), float(a)), Probe(x, a))
        return tuple(seen.values())

    @property
    def complex_value(self) -> np.ndarray:
        """value exp(i phase) (the static rows are real), m."""
        return self.value * np.exp(1j * self.phase)

    def subset(self, mask: np.ndarray) -> Measurements:
        """The rows where ``mask`` is true."""
        mask = np.asarray(mask, dtype=bool)
        return dataclasses.replace(
            self, speed=self.speed[mask], x=self.x[mask], angle=self.angle[mask],
            quantity=tuple(q for q, k in zip(self.quantity, mask, strict=True) if k),
            harmonic=self.harmonic[mask], value=self.value[mask], phase=self.phase[mask],
            sigma=self.sigma[mask])

    def to_csv(self, path: str | Path) -> Path:
        """Write the CSV (10 significant digits); returns the path."""
        return write_measurements(self, path)


def write_measurements(data: Measurements, path: str | Path) -> Path:
    """Write ``data`` as CSV with the columns of :data:`COLUMNS`; returns the path."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    with path.open("w", newline="") as fh:
        w = csv.writer(fh)
        w.writerow(COLUMNS)
        for i in range(len(data)):
            w.writerow([f"{data.speed[i]:.10g}", f"{data.x[i]:.10g}", f"{data.angle[i]:.10g}",
                        data.quantity[i], int(data.harmonic[i]), f"{data.value[i]:.10g}",
                        f"{data.phase[i]:.10g}", f"{data.sigma[i]:.10g}"])
    return path


def read_measurements(path: str | Path) -> Measurements:
    """Read a measurement CSV (columns as :data:`COLUMNS`; the unit suffixes are optional).

    Raises ModelError naming the file, the row and the column of a bad entry.
    """
    path = Path(path)
    if not path.is_file():
        raise ModelError(f"measurement file {str(path)!r} does not exist")
    with path.open(newline="") as fh:
        reader = csv.reader(fh)
        try:
            header = [h.strip() for h in next(reader)]
        except StopIteration:
            raise ModelError(f"measurement file {str(path)!r} is empty") from None
        short = [c.split("_")[0] for c in COLUMNS]
        index = []
        for full, base in zip(COLUMNS, short, strict=True):
            hits = [i for i, h in enumerate(header) if h in (full, base)]
            if not hits:
                raise ModelError(f"{path}: column {full!r} (or {base!r}) is missing; the "
                                 f"columns are {', '.join(COLUMNS)}")
            index.append(hits[0])
        rows = []
        for line, row in enumerate(reader, start=2):
            if not row or all(not c.strip() for c in row):
                continue
            try:
                vals = [row[i].strip() for i in index]
                rows.append((float(vals[0]), float(vals[1]), float(vals[2]), vals[3],
                             int(float(vals[4])), float(vals[5]), float(vals[6]),
                             float(vals[7])))
            except (ValueError, IndexError) as exc:
                raise ModelError(f"{path}, line {line}: cannot read {row!r} ({exc})") from None
    try:
        return Measurements.from_rows(rows)
    except ModelError as exc:
        raise ModelError(f"{path}: {exc}") from None


def synthetic_measurements(
    rotor: Rotor,
    speeds: Sequence[float],
    probes: Iterable[Probe | Sequence[Any]],
    harmonics: Sequence[int] = (1, 2, 3),
    static: bool = True,
    noise: float = 0.0,
    noise_floor: float = 0.0,
    seed: int | None = None,
    harmonics_used: int | None = None,
) -> Measurements:
    """Measurements predicted by the forward model (``rc.static`` + ``rc.periodic_orbit``
    with the full film force), optionally with Gaussian noise.

    Parameters
    ----------
    rotor : Rotor
        The rotor with the misalignment and unbalance to be measured.
    speeds : sequence of float
        Spin speeds, rad/s.
    probes : sequence of Probe or (x, angle)
        Probe stations (m, shaft nodes) and directions (rad from +Y towards +Z).
    harmonics : sequence of int
        The kX harmonics measured (amplitude and phase).
    static : bool
        Also measure the static displacement at every probe.
    noise : float
        Relative standard deviation: sigma = noise |value| + noise_floor for each entry (of
        the complex amplitude for harmonics).  With ``noise = noise_floor = 0`` the data are
        exact and sigma is set to 1e-3 |value| + 1e-12 m (a weight, no noise is added).
    noise_floor : float
        Absolute part of sigma, m.
    seed : int, optional
        Seed of the noise generator.
    harmonics_used : int, optional
        Fixed number of Fourier harmonics for the orbit (default: rc.periodic_orbit's
        adaptive choice).

    Returns
    -------
    Measurements

    Examples
    --------
    >>> import rotorcas as rc, pathlib
    >>> rotor = rc.load_problem(pathlib.Path(rc.__file__).parents[1] / "problems"
    ...                         / "sarkar2010.toml").rotor
    >>> data = rc.synthetic_measurements(rotor, [500.0], [(0.2205, 0.0)], harmonics=(1, 2))
    >>> data.quantity
    ('static', 'harmonic', 'harmonic')
    """
    from ..equilibrium import static as static_solve
    from ..periodic import periodic_orbit

    probes = as_probes(probes)
    noise = nonnegative("noise", noise)
    noise_floor = nonnegative("noise_floor", noise_floor)
    harmonics = tuple(int(k) for k in harmonics)
    if any(k < 1 for k in harmonics):
        raise ModelError(f"harmonics must be integers >= 1, got {harmonics}")
    if not harmonics and not static:
        raise ModelError("nothing to measure: give harmonics or static=True")
    model = rotor.model
    for p in probes:
        model.node(p.x)  # a ModelError names the nearest nodes
    rng = np.random.default_rng(seed)
    rows = []
    for w in speeds:
        w = float(w)
        eq = static_solve(rotor, speed=w)
        orb = None
        if harmonics:
            orb = periodic_orbit(rotor, speed=w, nonlinearity="film", equilibrium=eq,
                                 floquet=False, harmonics=harmonics_used)
        for p in probes:
            angle = float(p.angle)  # as_probes refused the orbit's axes
            ca_, sa = np.cos(angle), np.sin(angle)
            if static:
                n = model.node(p.x)
                v = ca_ * eq.displacements[4 * n] + sa * eq.displacements[4 * n + 1]
                sig = noise * abs(v) + noise_floor
                meas = v + sig * rng.standard_normal() if sig > 0 else v
                rows.append((w, p.x, angle, "static", 0, meas, 0.0,
                             sig if sig > 0 else 1e-3 * abs(v) + 1e-12))
            if orb is not None:
                h = orb.harmonics(p.x, n=max(harmonics))
                A = h.amplitude * np.exp(1j * h.phase)  # (n, 2): Y and Z complex amplitudes
                for k in harmonics:
                    a = ca_ * A[k - 1, 0] + sa * A[k - 1, 1]
                    sig = noise * abs(a) + noise_floor
                    if sig > 0:
                        a = a + sig * (rng.standard_normal() + 1j * rng.standard_normal())
                    rows.append((w, p.x, angle, "harmonic", k, abs(a), float(np.angle(a)),
                                 sig if sig > 0 else 1e-3 * abs(a) + 1e-12))
    return Measurements.from_rows(rows)
