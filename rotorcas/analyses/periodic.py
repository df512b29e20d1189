"""``[periodic]``: the periodic orbit (``rc.periodic_orbit``) and its presentation."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any, ClassVar

import numpy as np

from ..dynamics import NONLINEARITIES
from ..periodic.steady import METHODS, PeriodicOrbit, periodic_orbit
from ..post import harmonic_rows, stations
from ..results import Presenter, register_presenter
from ._base import SPEED, Analysis, Context, Options, option
from ._common import harmonic_lines

__all__ = ["ANALYSIS", "OrbitPresenter", "PeriodicOptions"]


@dataclass(frozen=True)
class PeriodicOptions(Options):
    """Options of ``[periodic]`` / ``rotorcas periodic``."""

    speed: float = option(help="spin speed", unit="rad/s", gt=0, **SPEED)
    nonlinearity: str = option("film", help="bearing model", choices=NONLINEARITIES)
    method: str = option("fourier", help="trigonometric or piecewise-polynomial collocation",
                         choices=METHODS)
    period_multiple: int = option(1, help="period in revolutions (k > 1: a 1/k subharmonic)",
                                  ge=1, le=100)
    harmonics: int | None = option(None, help="fourier: fixed number of harmonics H "
                                   "(default: grown until harmonic_tol)", ge=1, le=1000)
    harmonic_tol: float = option(1e-7, help="fourier: relative truncation of the series", ge=1e-15,
                                 lt=1)
    intervals: int = option(40, help="collocation: mesh intervals", ge=2, le=100_000)
    degree: int = option(4, help="collocation: polynomial degree", ge=1, le=12)
    points: str = option("radau", help="collocation points", choices=("radau", "legendre"))
    solver: str = option("newton", help="fourier: damped Newton or Ipopt",
                         choices=("newton", "ipopt"))
    floquet: bool = option(True, help="compute the Floquet multipliers")
    tol: float = option(1e-10, help="Newton tolerance relative to the amplitude", ge=1e-15,
                        lt=1)


def run(ctx: Context, opts: PeriodicOptions) -> PeriodicOrbit:
    return periodic_orbit(ctx.rotor, equilibrium=ctx.equilibrium(opts.speed), **opts.kwargs())


def _stations(orb: PeriodicOrbit) -> list[float]:
    return stations(orb.system.model) if orb.system.model is not None else []


def _max_mu(orb: PeriodicOrbit) -> float | None:
    mu = orb.floquet_multipliers
    return float(np.abs(mu).max()) if mu.size else None


class OrbitPresenter(Presenter):
    """Harmonics and stability; one period at every station as the table."""

    name = "periodic"
    headline = ("harmonics_used",)
    units: ClassVar[dict[str, str]] = {"speed": "rad/s", "period": "s"}

    def summary(self, orb: PeriodicOrbit) -> dict[str, Any]:
        return {"speed_rad_s": orb.speed, "method": orb.method,
                "nonlinearity": orb.system.nonlinearity,
                "harmonics_used": orb.harmonics_used, "stable": orb.stable,
                "stability_loss": orb.stability_loss,
                "max_floquet_multiplier_modulus": _max_mu(orb),
                "harmonics": harmonic_rows(orb, _stations(orb))}

    def table(self, orb: PeriodicOrbit, x: float | None = None) -> dict[str, np.ndarray]:
        # every station (journals and disks), named as simulate.csv names them: the table
        # used to hold only the first journal's orbit, as "y_m", "z_m", with no station
        xs = _stations(orb) if x is None else [x]
        out: dict[str, np.ndarray] = {}
        for xi in xs:
            o = orb.orbit(xi)
            if not out:
                out["t_s"] = orb.period * np.arange(o.shape[0]) / o.shape[0]
            out[f"y_{xi:g}_m"] = o[:, 0]
            out[f"z_{xi:g}_m"] = o[:, 1]
        return out

    def csv_name(self, result: Any) -> str:
        return "periodic_orbit.csv"

    def arrays(self, orb: PeriodicOrbit) -> dict[str, np.ndarray]:
        return {"coefficients": orb.coefficients, "multipliers": orb.floquet_multipliers}

    def figures(self, orb: PeriodicOrbit, x: float | None = None, transient: Any = None,
                **kw: Any) -> dict[str, Any]:
        """``transient``: a Simulation at the same speed, drawn over the orbit."""
        from ..plot import orbit_figure, spectrum_figure

        xs = _stations(orb)
        if x is None and not xs:
            return {}
        x0 = xs[0] if x is None else x
        curves = {"periodic orbit": orb.orbit(x0)}
        if transient is not None and abs(transient.speed - orb.speed) < 1e-12:
            curves["transient (last revolution)"] = transient.orbit(x0, revolutions=1)
        return {
            "orbit": orbit_figure(curves, f"orbit at x = {x0:g} m"),
            "spectrum": spectrum_figure(orb.period * np.arange(256) / 256,
                                        orb.orbit(x0, 256)[:, 0], orb.speed,
                                        f"Y spectrum at x = {x0:g} m (periodic)"),
        }


register_presenter(PeriodicOrbit, OrbitPresenter())


def echo(orb: PeriodicOrbit, s: dict[str, Any]) -> list[str]:
    wall = s.get("wall_time_s")
    took = f", {1e3 * wall:.1f} ms" if wall is not None else ""
    mu = s["max_floquet_multiplier_modulus"]
    return [f"periodic @ {orb.speed:g} rad/s ({orb.method}, H={orb.harmonics_used}{took}): "
            f"stable={orb.stable}, max|mu|=" + (f"{mu:.4f}" if mu is not None else "n/a"),
            *harmonic_lines(s["harmonics"])]


ANALYSIS = Analysis("periodic", PeriodicOptions, periodic_orbit, run,
                    help="periodic orbit without a transient, with Floquet stability",
                    echo=echo,
                    figure_kw=lambda ctx: {"transient": ctx.results.get("simulate")})
