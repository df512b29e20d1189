"""``[modal]``: damped modes at one speed (``rc.modal``) and how they are presented."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any, ClassVar

import numpy as np

from ..eigen.modes import Modes, modal
from ..results import Presenter, register_presenter
from ._base import SPEED, Analysis, Context, Options, option

__all__ = ["ANALYSIS", "ModalOptions", "ModesPresenter"]


@dataclass(frozen=True)
class ModalOptions(Options):
    """Options of ``[modal]`` / ``rotorcas modal``."""

    speed: float = option(help="spin speed (films linearised at its equilibrium)", unit="rad/s",
                          ge=0, **SPEED)
    n_modes: int | None = option(None, help="keep the lowest n oscillatory modes", ge=1,
                                 le=100_000)


def run(ctx: Context, opts: ModalOptions) -> Modes:
    return modal(ctx.rotor, opts.speed, equilibrium=ctx.equilibrium(opts.speed),
                 n_modes=opts.n_modes)


class ModesPresenter(Presenter):
    """Frequencies, damping ratios and whirl; the first four mode shapes drawn."""

    name = "modal"
    units: ClassVar[dict[str, str]] = {"speed": "rad/s"}

    def summary(self, m: Modes) -> dict[str, Any]:
        return {"speed_rad_s": m.speed, "stable": m.stable, "stability_from": verdict_basis(m),
                "modes": [
            {"frequency_rad_s": float(f), "damping_ratio": float(z), "whirl": w}
            for f, z, w in zip(m.frequencies, m.damping_ratios, m.whirl, strict=True)]}

    def table(self, m: Modes) -> dict[str, np.ndarray]:
        return {"frequency_rad_s": m.frequencies, "damping_ratio": m.damping_ratios,
                "whirl_ratio": m.whirl_ratio}

    def figures(self, m: Modes, modes: int = 4, **kw: Any) -> dict[str, Any]:
        """``rotor=``: draw its bearings, disks and supports on the shapes (the run does)."""
        from ..plot import mode_shape_figure

        if not m.frequencies.size:
            return {}
        return {"mode_shapes": mode_shape_figure(m, list(range(min(modes, m.frequencies.size))),
                                                 **kw)}


register_presenter(Modes, ModesPresenter())


def verdict_basis(m: Modes) -> str:
    """What ``m.stable`` was judged from, in words for the summary."""
    if m.all_eigenvalues is not None:
        return "every eigenvalue"
    if m.stable is False:
        return "a growing root among the lowest"
    if m.stable:
        return "the lowest roots, and a proof that the others cannot grow"
    return "unknown: only the lowest roots were computed and the proof for the others failed"


def echo(m: Modes, summary: dict[str, Any]) -> list[str]:
    verdict = {True: "stable", False: "UNSTABLE", None: "stability unknown"}[m.stable]
    return [f"modal @ {m.speed:g} rad/s: " + ", ".join(
        f"{f:.1f}{w[0].upper()}" for f, w in zip(m.frequencies[:6], m.whirl[:6], strict=False))
        + f" rad/s; {verdict}"]


ANALYSIS = Analysis("modal", ModalOptions, modal, run,
                    help="damped natural frequencies, damping ratios, whirl, mode shapes",
                    echo=echo, figure_kw=lambda ctx: {"rotor": ctx.rotor})
