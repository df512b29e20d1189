"""Paper fig. 8: the orbit of the journal centre and the FFT of its Y motion (1 mm
misalignment, 500 rad/s), from the paper's scheme: a 2 s Newmark transient (40 000 steps of
5e-5 s) with the quadratic model of eq. 29-31, as in the paper; the full film model's
periodic orbit is drawn beside it.

``HARMONICS_QUADRATIC`` and ``HARMONICS_FILM`` hold 1X..3X (zero-to-peak, m) at the
journal: the 2X and 3X that betray the misalignment.

Run ``python examples/fig8_orbit_spectrum.py`` to write ``examples/output/fig8a_orbit.png``
and ``fig8b_spectrum.png``.
"""

from __future__ import annotations

from pathlib import Path

from _paper import BEARING_X, SPEED, output, paper_problem

import rotorcas as rc
from rotorcas.plot import orbit_figure, spectrum_figure

rotor = paper_problem().rotor
equilibrium = rc.static(rotor, SPEED)
sim = rc.simulate(rotor, SPEED, t_end=2.0, dt=5e-5, method="newmark", nonlinearity="quadratic",
                  equilibrium=equilibrium)
orbit = rc.periodic_orbit(rotor, SPEED, nonlinearity="film", equilibrium=equilibrium)
HARMONICS_QUADRATIC = sim.harmonics(BEARING_X, 3).amplitude
HARMONICS_FILM = orbit.harmonics(BEARING_X, 3).amplitude


def main(out: Path | None = None) -> tuple[Path, Path]:
    out = output(out)
    fa = out / "fig8a_orbit.png"
    orbit_figure({"transient: newmark, quadratic film model (eq. 29-31), last revolution":
                  sim.orbit(BEARING_X, revolutions=1),
                  "periodic orbit: fourier, full film forces": orbit.orbit(BEARING_X)},
                 f"journal orbit at x = {BEARING_X:g} m, 1 mm misalignment",
                 speed=SPEED).savefig(fa, dpi=120)
    t, d = sim.resampled(BEARING_X, revolutions=10)
    fb = out / "fig8b_spectrum.png"
    spectrum_figure(t, d[:, 0], SPEED, "FFT of the journal's Y motion\n"
                    "transient (newmark, quadratic film model), last 10 revolutions"
                    ).savefig(fb, dpi=120)
    for name, h in (("quadratic", HARMONICS_QUADRATIC), ("film", HARMONICS_FILM)):
        print(f"{name:>9}: Y 1X..3X = " + ", ".join(f"{1e6 * a:.4g}" for a in h[:, 0]) + " um")
    return fa, fb


if __name__ == "__main__":
    main()
