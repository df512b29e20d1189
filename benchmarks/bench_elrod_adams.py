"""Cost of the mass-conserving (Elrod-Adams) film against Swift-Stieber's, side by side.

The rotor of ``examples/elrod_adams_film.py`` (a 20 kg disk between a one-groove film
bearing fed at 1 bar and a spring, 500 rad/s), on the Elrod-Adams default grid (54 x 8 for
the groove): for each cavitation model the static solve, a Newmark transient of 4 revolutions
at T/64 (``nonlinearity="film"``; for "elrod-adams" the film marched cell by cell with the
rotor, :mod:`rotorcas.dynamics.film_memory`), its time per step (after a first run that
builds the compiled functions), the mean Newton iterations, and the 1X amplitude at the
bearing; then the film alone (``ElrodAdamsFilm.step`` with its Jacobian, the unit of the
transient's cost) against the compiled Swift-Stieber force + Jacobian.

Measured (one thread, quiet machine): Swift-Stieber 3.3 ms a step, Elrod-Adams 6.8 ms
(2.0x); one film step with its Jacobian 0.91 ms against Swift-Stieber's compiled force +
Jacobian 0.17 ms (0.29 ms before its Jacobian came from the implicit function, 0.47 ms and
6.0 ms a step before its active-set iteration stopped once settled, issue 25); 1X at the
bearing 2.7947e-6 and 2.7964e-6 m.  Both films on 54 x 8 (the example pins the
Swift-Stieber film to the Elrod-Adams default grid; its own default is 144 x 8
extrapolated along x).

Run: ``OPENBLAS_NUM_THREADS=1 PYTHONPATH=. python benchmarks/bench_elrod_adams.py``
"""

from __future__ import annotations

import time
from pathlib import Path

import numpy as np
from _timing import per_call_us
from threadpoolctl import threadpool_limits

import rotorcas as rc
from rotorcas.compiled import fast

W = 500.0
T = 2 * np.pi / W


def rotor(cavitation: str) -> rc.Rotor:
    """The rotor of ``examples/elrod_adams_film.py``."""
    import importlib.util

    path = Path(__file__).resolve().parents[1] / "examples" / "elrod_adams_film.py"
    spec = importlib.util.spec_from_file_location("elrod_adams_film_example", path)
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)  # type: ignore[union-attr]
    return mod.rotor(cavitation)


def main() -> None:
    print(f"{'model':12s} {'static s':>9s} {'transient s':>12s} {'ms/step':>8s} "
          f"{'Newton':>7s} {'1X at bearing, m':>17s}")
    per_step = {}
    for cav in ("reynolds", "elrod-adams"):
        r = rotor(cav)
        t0 = time.perf_counter()
        rc.static(r, W)
        st = time.perf_counter() - t0
        kw = dict(speed=W, t_end=4 * T, dt=T / 64, nonlinearity="film", x0="linear")
        rc.simulate(r, **kw)  # builds the compiled functions
        t0 = time.perf_counter()
        sim = rc.simulate(r, **kw)
        el = time.perf_counter() - t0
        steps = sim.t.size - 1
        per_step[cav] = 1e3 * el / steps
        amp = np.hypot(*sim.harmonics(0.0, revolutions=2).amplitude[0])
        print(f"{cav:12s} {st:9.2f} {el:12.2f} {per_step[cav]:8.2f} "
              f"{sim.stats['newton_iterations_mean']:7.2f} {amp:17.4e}")
    print(f"elrod-adams / reynolds per Newmark step: "
          f"{per_step['elrod-adams'] / per_step['reynolds']:.1f}x")
    brg = rotor("elrod-adams").model.bearings[0][2]
    ss = rotor("reynolds").model.bearings[0][2]
    film = brg.elrod_adams
    y, z = 0.4 * 30e-6, -0.3 * 30e-6
    c = film.content(y, z, film.state(y, z, 0.0, 0.0, W))
    us_ea = per_call_us(lambda: film.step(y + 1e-7, z, W, T / 64, c, jacobian=True))
    fn = fast(ss.jacobian_function)
    us_ss = per_call_us(lambda: fn(y, z, 0.0, 0.0, W))
    print(f"one film step with its Jacobian (elrod-adams, {film.grid.n_theta} x "
          f"{film.grid.n_axial}): {us_ea:.0f} us; Swift-Stieber force + Jacobian "
          f"(compiled, {ss.grid[0]} x {ss.grid[1]}): {us_ss:.0f} us; ratio "
          f"{us_ea / us_ss:.1f}x")


if __name__ == "__main__":
    with threadpool_limits(1):
        main()
