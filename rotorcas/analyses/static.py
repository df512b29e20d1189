"""``[static]``: the static equilibrium (``rc.static``) and how its result is presented."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any, ClassVar

import numpy as np

from ..equilibrium import METHODS, StaticSolution, static
from ..model.assembly import DOF_NAMES
from ..results import Presenter, register_presenter
from ._base import SPEED, Analysis, Context, Options, option

__all__ = ["ANALYSIS", "StaticOptions", "StaticPresenter"]

QUADRATIC = ("k_y_yy", "k_y_yz", "k_y_zz", "k_z_yy", "k_z_yz", "k_z_zz")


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


class StaticPresenter(Presenter):
    """Journal states, multipliers and reactions; the nodal displacements as the table."""

    name = "static"
    units: ClassVar[dict[str, str]] = {"speed": "rad/s", "residual": "N"}

    def summary(self, result: StaticSolution) -> dict[str, Any]:
        r = result
        return {
            "speed_rad_s": r.speed, "method": r.method, "iterations": r.iterations,
            "residual_N": r.residual,
            "bearings": [{
                "x_m": b.x, "y_m": b.y, "z_m": b.z, "eccentricity": b.eccentricity,
                "theta_deg": float(np.degrees(b.theta)), "F_J0_N": b.F_J0,
                "gamma0_deg": float(np.degrees(b.gamma0)),
                "attitude_deg": float(np.degrees(b.attitude)),
                "K_N_per_m": b.K.tolist(), "C_N_s_per_m": b.C.tolist(),
                "quadratic_N_per_m2": {k: float(getattr(b.quadratic, k)) for k in QUADRATIC},
            } for b in r.bearings],
            "coupling_multipliers": [
                {DOF_NAMES[k]: float(r.multipliers[4 * c + k]) for k in range(4)}
                for c in range(r.multipliers.size // 4)],
            "reactions": [{"x_m": s.x, "kind": s.kind, "force_N": s.force.tolist(),
                           "moment_N_m": s.moment.tolist()} for s in r.reactions],
        }

    def table(self, result: StaticSolution) -> dict[str, np.ndarray]:
        D = result.displacements.reshape(-1, 4)
        return {"x_m": result.model.x, "y_m": D[:, 0], "z_m": D[:, 1], "rot_y_rad": D[:, 2],
                "rot_z_rad": D[:, 3]}

    def csv_name(self, result: Any) -> str:
        return "static_nodes.csv"

    def arrays(self, result: StaticSolution) -> dict[str, np.ndarray]:
        return {"x": result.model.x, "D": result.displacements}  # D_0, the paper's name

    def figures(self, result: StaticSolution, **kw: Any) -> dict[str, Any]:
        """The deflected shaft line and the journal centres (static.png)."""
        from ..plot import static_figure

        return {"static": static_figure(result)}


register_presenter(StaticSolution, StaticPresenter())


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
