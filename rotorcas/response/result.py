"""The unbalance-response result: probes, amplitude and phase, API 684 table, output."""

from __future__ import annotations

import json
import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from functools import cached_property
from pathlib import Path
from typing import Any

import numpy as np

from .._validate import finite
from ..errors import ModelError
from ..probes import Probe, as_probe
from ..results import Result
from ..units import from_rad_s, unit_label
from .api684 import ResponseMode, ResponsePeak, find_peaks, group_modes

__all__ = ["AMPLITUDE_KINDS", "DeflectedShape", "UnbalanceResponse", "parse_probes"]

AMPLITUDE_KINDS = ("0-pk", "pk-pk")


def parse_probes(probes: Any, model: Any, disks: Sequence[float] = ()) -> tuple[Probe, ...]:
    """Probes from (x, angle) / (x, angle, name) tuples, dicts {x, angle | angle_deg, name}
    or Probe objects; None: Y and Z probes at every disk and bearing station (at the
    unbalances when there are none)."""
    if probes is None:
        xs = sorted({float(model.x[n]) for n, _, _ in model.bearings}
                    | {float(x) for x in disks})
        if not xs:
            xs = sorted({float(model.x[n]) for n, _, _ in model.unbalances})
        return tuple(Probe(x, a, f"x={x:g}m {d}") for x in xs
                     for a, d in ((0.0, "Y"), (math.pi / 2, "Z")))
    if isinstance(probes, Probe | dict) or (isinstance(probes, tuple) and len(probes) in (2, 3)
                                            and not isinstance(probes[0], Sequence | dict)):
        probes = [probes]
    out = [as_probe(p, f"probes[{i}]") for i, p in enumerate(probes)]
    for p in out:
        model.node(p.x)  # a ModelError naming the nearest nodes
    if len({p.name for p in out}) != len(out):
        raise ModelError("probe names must be unique: " + ", ".join(p.name for p in out))
    return tuple(out)


def probe_values(Y: np.ndarray, Z: np.ndarray, angle: float | str
                 ) -> tuple[np.ndarray, np.ndarray | float]:
    """(complex 0-pk amplitude along the probe's direction, that direction in rad) from the
    complex Y, Z amplitudes.

    For an ellipse axis: with y + i z = f e^{iWt} + g e^{-iWt}, f = (Y + iZ)/2 and
    g = conj(Y - iZ)/2, the major axis points at (arg f + arg g)/2, its semi-axis |f| + |g|,
    the minor axis at 90 deg from it, semi-axis ||f| - |g||.
    """
    if isinstance(angle, str):
        f = (Y + 1j * Z) / 2
        g = np.conj(Y - 1j * Z) / 2
        th = 0.5 * (np.angle(f) + np.angle(g))
        if angle == "minor":
            th = th + np.pi / 2
        th = np.mod(th + np.pi / 2, np.pi) - np.pi / 2  # the axis direction in (-90, 90] deg
        return np.cos(th) * Y + np.sin(th) * Z, th
    return np.cos(angle) * Y + np.sin(angle) * Z, angle


@dataclass(frozen=True)
class DeflectedShape:
    """The 1X deflected shape at one speed: complex Y, Z amplitudes (0-pk) along the rotor
    with the orbit ellipses' semi-axes (major, signed minor: + forward, - backward)."""

    speed: float
    x: np.ndarray
    Y: np.ndarray
    Z: np.ndarray
    major: np.ndarray
    minor: np.ndarray


@dataclass(frozen=True)
class UnbalanceResponse(Result):
    """Synchronous (1X) unbalance response over speed.

    The displacement of every DOF is ``D(t) = Re(response * exp(i W t))`` around the static
    equilibrium, t = 0 where the unbalance phases are measured (an unbalance of phase phi
    points at phi from +Y towards +Z at t = 0).  A probe at angle a reads
    ``p(t) = A cos(W t - a - lag)``: ``amplitude`` is A (0-pk, or 2A for "pk-pk") and the
    **phase lag** (deg, in [0, 360)) is the angle the rotor turns from the moment the
    reference mark (phase 0) passes the probe to the moment the probe reads its peak, so it
    goes 0 -> 90 -> 180 deg through a lightly damped critical speed.

    Attributes
    ----------
    speeds : ndarray (n,)
        rad/s (the branch's points for a nonlinear response; not monotonic past a fold).
    response : ndarray (n, n_dofs) complex
        0-pk complex 1X amplitudes of every DOF, m or rad.
    probes : tuple of Probe
    amplitude_kind : {"0-pk", "pk-pk"}
    nonlinearity : str
    critical_speeds : tuple of ResponsePeak
        Peaks of every probe's amplitude with AF and separation margins (API 684),
        computed on first access: for a linear response the peak and the half-power speeds
        are refined on the exact response between the grid points (Brent), so the grid
        only has to resolve each peak; otherwise read off the (monotonic) grid.
    response_modes : tuple of ResponseMode
        The same peaks grouped by mode (one entry per mode, not one per probe), each with
        the probe peak that governs its API 684 row.
    operating_range : (float, float) or None
        rad/s.
    unbalance_responses : ndarray (n, n_unbalances, n_dofs) or None
        Each unbalance's own contribution (linear response only).
    stable : ndarray (n,) of bool or None
        Floquet stability of each orbit (nonlinear response), None when not computed.
    x : ndarray
        Node positions, m.
    refined_speeds : ndarray (m,) or None
        Speeds added around each response peak (a linear response with ``refine``), rad/s,
        kept apart from ``speeds``: ``speeds``, ``response``, the table and the CSV are the
        speeds asked for, exactly; the figures draw :meth:`curve`, both merged.
    refined_response : ndarray (m, n_dofs) complex or None
        The 1X response at ``refined_speeds``, as ``response``.
    """

    speeds: np.ndarray
    response: np.ndarray
    probes: tuple[Probe, ...]
    amplitude_kind: str
    nonlinearity: str
    operating_range: tuple[float, float] | None
    x: np.ndarray
    model: Any = field(repr=False)
    unbalance_responses: np.ndarray | None = field(default=None, repr=False)
    stable: np.ndarray | None = field(default=None, repr=False)
    info: dict[str, Any] = field(default_factory=dict, repr=False)
    _shape_at: Callable[[float], np.ndarray] | None = field(default=None, repr=False,
                                                            compare=False)
    refined_speeds: np.ndarray | None = field(default=None, repr=False)
    refined_response: np.ndarray | None = field(default=None, repr=False)

    def __repr__(self) -> str:
        s = self.speeds
        crit = ", ".join(f"{c.speed:.4g}" for c in self.critical_speeds[:4])
        return (f"UnbalanceResponse({self.nonlinearity}, {s.size} speeds {s.min():.4g}-"
                f"{s.max():.4g} rad/s, {len(self.probes)} probes, {self.amplitude_kind}, "
                f"peaks at [{crit}{', ...' if len(self.critical_speeds) > 4 else ''}] rad/s)")

    @cached_property
    def critical_speeds(self) -> tuple[ResponsePeak, ...]:
        """Response peaks per probe with AF and separation margins (see the class docs)."""
        peaks: list[ResponsePeak] = []
        s = self.speeds
        if s.size < 3 or (self._shape_at is None and not np.all(np.diff(s) > 0)):
            return ()
        order = np.argsort(s, kind="stable")
        for p in self.probes:
            ev = None
            if self._shape_at is not None:
                node = self.model.node(p.x)

                def ev(w: float, node: int = node, angle: Any = p.angle) -> float:
                    D = self._shape_at(w)  # type: ignore[misc]
                    return self._factor * float(np.abs(
                        probe_values(D[4 * node], D[4 * node + 1], angle)[0]))
            peaks += find_peaks(s[order], self.amplitude(p)[order], p.name, ev,
                                self.operating_range)
        return tuple(sorted(peaks, key=lambda c: (c.speed, c.probe)))

    @cached_property
    def response_modes(self) -> tuple[ResponseMode, ...]:
        """The response peaks grouped by mode (see
        :class:`~rotorcas.response.api684.ResponseMode`): the API 684 table's rows."""
        return group_modes(self.critical_speeds)

    # -- probes ---------------------------------------------------------------------------
    def probe(self, which: int | str | Probe) -> Probe:
        """A probe by index, name or itself."""
        if isinstance(which, Probe):
            return which
        if isinstance(which, str):
            for p in self.probes:
                if p.name == which:
                    return p
            raise ModelError(f"no probe named {which!r}; probes: "
                             + ", ".join(p.name for p in self.probes))
        return self.probes[int(which)]

    def station(self, x: float) -> tuple[np.ndarray, np.ndarray]:
        """Complex 0-pk Y and Z amplitudes at station ``x`` over speed."""
        node = self.model.node(x)
        return self.response[:, 4 * node], self.response[:, 4 * node + 1]

    def complex_amplitude(self, which: int | str | Probe) -> np.ndarray:
        """Complex 0-pk amplitude P along the probe (p(t) = Re(P e^{iWt}))."""
        p = self.probe(which)
        return probe_values(*self.station(p.x), p.angle)[0]

    @property
    def _factor(self) -> float:
        return 2.0 if self.amplitude_kind == "pk-pk" else 1.0

    def amplitude(self, which: int | str | Probe) -> np.ndarray:
        """Amplitude at the probe over speed, m, of ``amplitude_kind`` (0-pk or pk-pk)."""
        return self._factor * np.abs(self.complex_amplitude(which))

    def phase(self, which: int | str | Probe) -> np.ndarray:
        """Phase lag at the probe over speed, deg in [0, 360) (see the class docstring)."""
        p = self.probe(which)
        P, th = probe_values(*self.station(p.x), p.angle)
        return np.mod(np.degrees(-np.angle(P) - th), 360.0)

    def curve(self, which: int | str | Probe, refined: bool = True
              ) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        """``(speeds, amplitude, phase_lag_deg, asked)`` at the probe in increasing speed:
        the speeds asked for merged with ``refined_speeds`` (with ``refined``), as the
        figures draw them; ``asked`` is True at the speeds asked for (those of ``speeds``,
        whose values are :meth:`amplitude` and :meth:`phase` exactly)."""
        p = self.probe(which)
        s, amp, lag = self.speeds, self.amplitude(p), self.phase(p)
        asked = np.ones(s.size, dtype=bool)
        if refined and self.refined_speeds is not None and self.refined_speeds.size:
            R = self.refined_response
            node = self.model.node(p.x)
            P, th = probe_values(R[:, 4 * node], R[:, 4 * node + 1], p.angle)  # type: ignore
            s = np.concatenate([s, self.refined_speeds])
            amp = np.concatenate([amp, self._factor * np.abs(P)])
            lag = np.concatenate([lag, np.mod(np.degrees(-np.angle(P) - th), 360.0)])
            asked = np.concatenate([asked, np.zeros(self.refined_speeds.size, dtype=bool)])
        order = np.argsort(s, kind="stable")
        return s[order], amp[order], lag[order], asked[order]

    def deflected_shape(self, speed: float) -> DeflectedShape:
        """The 1X shape at ``speed`` (solved there for a linear response, otherwise the
        nearest computed point)."""
        speed = finite("speed", speed)
        if self._shape_at is not None:
            D = self._shape_at(speed)
        else:
            i = int(np.argmin(np.abs(self.speeds - speed)))
            speed, D = float(self.speeds[i]), self.response[i]
        Y, Z = D[0::4], D[1::4]
        f, g = np.abs(Y + 1j * Z) / 2, np.abs(np.conj(Y - 1j * Z)) / 2
        order = np.argsort(self.x, kind="stable")
        return DeflectedShape(speed, self.x[order], Y[order], Z[order], (f + g)[order],
                              (f - g)[order])

    # -- tables ---------------------------------------------------------------------------
    @property
    def amplitude_column(self) -> str:
        """The amplitude column's name: amplitude_0pk_m or amplitude_pkpk_m."""
        return "amplitude_" + self.amplitude_kind.replace("-", "") + "_m"

    def columns(self) -> dict[str, np.ndarray]:
        """The tidy table as columns: one row per speed and probe."""
        n = self.speeds.size
        cols: dict[str, list[Any]] = {k: [] for k in (
            "speed_rad_s", "speed_rpm", "probe", "x_m", "angle_deg", self.amplitude_column,
            "phase_lag_deg")}
        for p in self.probes:
            cols["speed_rad_s"].extend(self.speeds)
            cols["speed_rpm"].extend(from_rad_s(self.speeds, "rpm"))
            cols["probe"].extend([p.name] * n)
            cols["x_m"].extend([p.x] * n)
            cols["angle_deg"].extend([p.angle_deg] * n)
            cols[self.amplitude_column].extend(self.amplitude(p))
            cols["phase_lag_deg"].extend(self.phase(p))
        if self.stable is not None and not any(v is None for v in np.asarray(self.stable).flat):
            # the Floquet verdict of each orbit (nonlinear response), so that a row past a
            # stability loss is not taken for the machine's response
            cols["stable"] = list(np.asarray(self.stable, dtype=bool)) * len(self.probes)
        return {k: np.asarray(v) for k, v in cols.items()}

    def table(self) -> dict[str, np.ndarray]:
        """The result's table (the :class:`~rotorcas.results.Result` contract): the tidy
        :meth:`columns`."""
        return self.columns()

    def to_dataframe(self) -> Any:
        """The tidy table as a pandas DataFrame (pandas is optional)."""
        try:
            import pandas as pd
        except ImportError:
            raise ImportError("to_dataframe needs pandas: pip install pandas "
                              "(or use to_csv / columns())") from None
        return pd.DataFrame(self.columns())

    def to_csv(self, path: str | Path) -> Path:
        """Write the tidy table (10 significant digits, units in the column names)."""
        path = Path(path)
        cols = self.columns()
        names = list(cols)
        lines = [",".join(names)]
        for r in range(cols["speed_rad_s"].size):
            row = []
            for k in names:
                v = cols[k][r]
                if isinstance(v, bool | np.bool_):
                    row.append("true" if v else "false")  # as the other CSVs write booleans
                else:
                    row.append(str(v) if isinstance(v, str) else f"{float(v):.10g}")
            lines.append(",".join(row))
        path.parent.mkdir(parents=True, exist_ok=True)
        tmp = path.with_name(path.name + ".tmp")
        tmp.write_text("\n".join(lines) + "\n")
        tmp.replace(path)
        return path

    def api684_table(self) -> list[dict[str, Any]]:
        """One row per response peak: critical speed, AF, required and actual margin."""
        k = self.amplitude_kind.replace("-", "")
        rows = []
        for c in self.critical_speeds:
            rows.append({
                "probe": c.probe,
                "critical_speed_rad_s": c.speed,
                "critical_speed_rpm": from_rad_s(c.speed, "rpm"),
                f"peak_amplitude_{k}_m": c.amplitude,
                "amplification_factor": c.af,
                "half_power_speeds_rad_s": [c.n1, c.n2],
                "required_separation_margin_percent": c.required_sm,
                "actual_separation_margin_percent": c.actual_sm,
                "margin_ok": c.margin_ok,
            })
        return rows

    def api684_modes(self) -> list[dict[str, Any]]:
        """One row per mode (:attr:`response_modes`): ``"critical"``, its number in speed
        order (the 1st, 2nd ... critical speed; not a Campbell branch's mode number), the
        governing probe's critical speed, AF and margins, and every probe that shows it."""
        rows = []
        for m in self.response_modes:
            c = m.governing
            rows.append({
                "critical": m.number,
                "governing_probe": c.probe,
                "probes": list(m.probes),
                "critical_speed_rad_s": c.speed,
                "critical_speed_rpm": from_rad_s(c.speed, "rpm"),
                "amplification_factor": c.af,
                "required_separation_margin_percent": c.required_sm,
                "actual_separation_margin_percent": c.actual_sm,
                "margin_ok": c.margin_ok,
            })
        return rows

    def summary(self) -> dict[str, Any]:
        """JSON-serialisable summary with units in the key names and the API 684 table."""
        k = self.amplitude_kind.replace("-", "")
        out: dict[str, Any] = {
            "analysis": "unbalance_response",
            "nonlinearity": self.nonlinearity,
            "amplitude_kind": self.amplitude_kind,
            "phase_convention": "lag from the reference mark (unbalance phase 0), deg",
            "n_speeds": int(self.speeds.size),
            "n_refined_speeds": (0 if self.refined_speeds is None
                                 else int(self.refined_speeds.size)),
            "speed_range_rad_s": [float(self.speeds.min()), float(self.speeds.max())],
            "operating_range_rad_s": (list(self.operating_range) if self.operating_range
                                      else None),
            "probes": [{"name": p.name, "x_m": p.x, "angle_deg": p.angle_deg}
                       for p in self.probes],
            f"max_amplitude_{k}_m": {p.name: float(self.amplitude(p).max())
                                      for p in self.probes},
            "api684": self.api684_table(),
            "api684_modes": self.api684_modes(),
        }
        if self.stable is not None:  # None entries: not computed (no Floquet), unknown
            known = not any(v is None for v in np.asarray(self.stable).flat)
            out["all_stable"] = bool(np.all(self.stable)) if known else None
            if known and not out["all_stable"]:
                # an unstable orbit is not what the machine does there: say where, so the
                # Bode curve is not read as the response past the stability loss
                bad = self.speeds[~np.asarray(self.stable, dtype=bool)]
                out["unstable_speed_range_rad_s"] = [float(bad.min()), float(bad.max())]
        if "bifurcations" in self.info:
            out["bifurcations"] = [{"kind": str(k), "speed_rad_s": float(v)}
                                   for k, v in self.info["bifurcations"]]
        return _jsonable(out)

    # -- output ---------------------------------------------------------------------------
    def plot(self, **kw: Any) -> dict[str, Any]:
        """Figures: "bode", "polar", "deflected_shape", "api684" (see
        :mod:`rotorcas.response.figures`; ``frequency_units``, ``probes``, ``speed``, and
        ``rotor``: the deflected shape then draws its disks and springs too)."""
        from . import figures

        units = kw.pop("frequency_units", "rad/s")
        unit_label(units)
        probes = kw.pop("probes", None)
        speed = kw.pop("speed", None)
        rotor = kw.pop("rotor", None)
        if kw:
            raise ModelError(f"plot: unknown options {sorted(kw)}; use frequency_units, "
                             "probes, speed, rotor")
        if speed is None:
            speed = (self.critical_speeds[0].speed if self.critical_speeds
                     else float(self.speeds[np.argmax(np.abs(self.response).max(axis=1))]))
        return {
            "bode": figures.bode_figure(self, probes, units),
            "polar": figures.polar_figure(self, probes, units),
            "deflected_shape": figures.deflected_shape_figure(self, speed, units, rotor=rotor),
            "api684": figures.api684_figure(self, units),
        }

    def save(self, directory: str | Path, figures: bool = True, **plot_kw: Any) -> list[Path]:
        """Write response.json (summary), response.csv (tidy, the speeds asked for),
        response.npz (with ``refined_speeds_rad_s`` and ``refined_response`` when the peaks
        were refined) and the figures response_*.png into ``directory`` (``plot_kw`` go to
        :meth:`plot`); returns the paths."""
        d = Path(directory)
        d.mkdir(parents=True, exist_ok=True)
        paths = []
        p = d / "response.json"
        tmp = p.with_name(p.name + ".tmp")
        tmp.write_text(json.dumps(self.summary(), indent=2))
        tmp.replace(p)
        paths.append(p)
        paths.append(self.to_csv(d / "response.csv"))
        p = d / "response.npz"
        with open(d / "response.npz.tmp", "wb") as fh:
            extra: dict[str, Any] = ({} if self.refined_speeds is None else
                     {"refined_speeds_rad_s": self.refined_speeds,
                      "refined_response": self.refined_response})
            np.savez(fh, speeds_rad_s=self.speeds, response=self.response, x_m=self.x, **extra)
        (d / "response.npz.tmp").replace(p)
        paths.append(p)
        if figures:
            for name, fig in self.plot(**plot_kw).items():
                p = d / f"response_{name}.png"
                fig.savefig(p, dpi=110)
                paths.append(p)
        return paths


def _jsonable(obj: Any) -> Any:
    if isinstance(obj, dict):
        return {k: _jsonable(v) for k, v in obj.items()}
    if isinstance(obj, list | tuple):
        return [_jsonable(v) for v in obj]
    if isinstance(obj, np.bool_ | bool):
        return bool(obj)
    if isinstance(obj, float | np.floating):
        return float(obj) if math.isfinite(obj) else None
    if isinstance(obj, np.integer):
        return int(obj)
    return obj
