"""The paper's example orbit and spectrum from the periodic solver next to the transient's.

The transient (Newmark, 40 000 steps, full film model) and the Fourier periodic orbit
(no transient at all) of the same equation of motion; ``AGREEMENT`` is the largest relative
difference of 1X..3X at the journal, ``SPEEDUP`` the wall-time ratio.

Run ``python examples/periodic_vs_transient.py`` to write
``examples/output/periodic_vs_transient_orbit.png`` and ``..._spectrum.png``.
"""

from __future__ import annotations

import time
from pathlib import Path

import numpy as np
from _paper import BEARING_X, SPEED, output, paper_problem

import rotorcas as rc
from rotorcas.dynamics import dynamic_system, integrate
from rotorcas.plot import orbit_figure, spectrum_figure

rotor = paper_problem().rotor
system = dynamic_system(rotor, SPEED, "film")
t0 = time.perf_counter()
sim = integrate(system, 2.0, 5e-5)
T_TRANSIENT = time.perf_counter() - t0
t0 = time.perf_counter()
orbit = rc.periodic_orbit(system, floquet=False)
T_PERIODIC = time.perf_counter() - t0
AGREEMENT = float(np.max(np.abs(sim.harmonics(BEARING_X, 3).amplitude
                                / orbit.harmonics(BEARING_X, 3).amplitude - 1)))
SPEEDUP = T_TRANSIENT / T_PERIODIC


def main(out: Path | None = None) -> tuple[Path, Path]:
    out = output(out)
    fa = out / "periodic_vs_transient_orbit.png"
    orbit_figure({"transient: newmark, full film forces, last revolution":
                  sim.orbit(BEARING_X, revolutions=1),
                  "periodic orbit: fourier, full film forces": orbit.orbit(BEARING_X)},
                 f"journal orbit at x = {BEARING_X:g} m", speed=SPEED).savefig(fa, dpi=120)
    fb = out / "periodic_vs_transient_spectrum.png"
    spectrum_figure(orbit.period * np.arange(256) / 256, orbit.orbit(BEARING_X)[:, 0], SPEED,
                    "Y spectrum of the periodic orbit (fourier, full film forces)"
                    ).savefig(fb, dpi=120)
    print(f"transient {T_TRANSIENT:.3f} s, periodic {1e3 * T_PERIODIC:.2f} ms "
          f"(x{SPEEDUP:.0f}); 1X..3X agree to {AGREEMENT:.2e}")
    return fa, fb


if __name__ == "__main__":
    main()
