"""``[static]``: the static equilibrium (``rc.static``); the result presents itself
(:class:`rotorcas.equilibrium.solution.StaticPresenter`)."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

from ..equilibrium import METHODS, StaticSolution, static
from ._base import SPEED, Analysis, Context, Options, option

__all__ = ["ANALYSIS", "StaticOptions"]


@dataclass(frozen=True)
class StaticOptions(Options):
    """Options of ``[static]`` / ``rotorcas static``."""

    speed: float = option(help="spin speed (> 0 with oil-film bearings)", unit="rad/s", ge=0,
                          **SPEED)
    method: str = option("newton", help="algorithm 2.4a or eq. 5 with Ipopt", choices=METHODS)
    tol: float = option(1e-10, help="out-of-balance force relative to the largest load",
                        ge=1e-15,
                        lt=1)
    max_iter: int = option(100, help="iteration limit", ge=1, le=1_000_000)


def run(ctx: Context, opts: StaticOptions) -> StaticSolution:
    return static(ctx.rotor, **opts.kwargs())


def echo(eq: StaticSolution, summary: dict[str, Any]) -> list[str]:
    lines = [f"static @ {eq.speed:g} rad/s ({eq.method}, {eq.iterations} iterations)"]
    for b in eq.bearings:
        lines.append(f"  journal x={b.x:g} m: y={1e6 * b.y:8.3f} um z={1e6 * b.z:8.3f} um  "
                     f"eps0={b.eccentricity:.4f}  theta={np.degrees(b.theta):7.2f} deg  "
                     f"F_J0={b.F_J0:9.2f} N  k_zbar,zbarzbar={b.quadratic.k_z_zz:.3e} N/m^2")
    return lines


ANALYSIS = Analysis("static", StaticOptions, static, run,
                    help="static equilibrium: journal positions, film forces, coefficients",
                    echo=echo)
