"""Paper fig. 9: the evolution of the solution from its initial condition.

The transient of the paper's example starts at rest at the static equilibrium and settles
onto the periodic orbit in about 1.5 s (30 000 Newmark steps): ``SETTLED_AFTER`` is the
first time after which the journal's 1X amplitude over a revolution stays within 0.5 % of
the periodic orbit's, found without any transient by rc.periodic_orbit.

Run ``python examples/fig9_evolution.py`` to write ``examples/output/fig9_evolution.png``.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
from _paper import BEARING_X, SPEED, output, paper_problem

import rotorcas as rc
from rotorcas.plot import evolution_figure

rotor = paper_problem().rotor
equilibrium = rc.static(rotor, SPEED)
sim = rc.simulate(rotor, SPEED, t_end=2.0, dt=5e-5, nonlinearity="quadratic",
                  equilibrium=equilibrium)
target = rc.periodic_orbit(rotor, SPEED, nonlinearity="quadratic", equilibrium=equilibrium,
                           floquet=False).harmonics(BEARING_X, 1).amplitude[0, 0]


def _settled_after() -> float:
    T = 2 * np.pi / SPEED
    y = sim.displacement(BEARING_X)[:, 0]
    per = round(T / (sim.t[1] - sim.t[0]))
    starts = np.arange(0, y.size - per, per)
    amp = np.array([0.5 * (y[s : s + per].max() - y[s : s + per].min()) for s in starts])
    ok = np.abs(amp / target - 1) < 5e-3
    bad = np.flatnonzero(~ok)
    return float(sim.t[starts[bad[-1] + 1]]) if bad.size and bad[-1] + 1 < starts.size else 0.0


SETTLED_AFTER = _settled_after()


def main(out: Path | None = None) -> Path:
    path = output(out) / "fig9_evolution.png"
    evolution_figure(sim.t, sim.displacement(BEARING_X)[:, 0],
                     "journal Y motion from rest at the static equilibrium: newmark, "
                     "quadratic film model", speed=SPEED).savefig(path, dpi=120)
    print(f"settled (1X within 0.5 %) after {SETTLED_AFTER:.2f} s -> {path}")
    return path


if __name__ == "__main__":
    main()
