"""Collocation against the Fourier solve on the benchmark machine: time and accuracy.

For every speed of the grid that ``bench_robustness.py`` uses (10 speeds from 0.2x to 2.5x
the first critical of problems/industrial_train.toml, 408 reduced coordinates, six films),
both methods run with their defaults (Floquet multipliers included) and are timed as the
best of ``--repeat`` calls, wall and CPU time; their orbits are compared with a reference
(the Fourier solve with ``harmonic_tol=1e-11``) sampled at 64 times of the period, as the
largest difference of any coordinate relative to the largest displacement, and their
leading Floquet moduli with each other.  The goal of issue 22: collocation at most 2x the
Fourier time at the same accuracy (both well inside the default tolerances).

    python benchmarks/bench_collocation.py [--repeat 3] [--speeds 10]
"""

from __future__ import annotations

import argparse
import time
from pathlib import Path

import numpy as np
from bench_robustness import first_critical  # the same grid as the robustness bench
from threadpoolctl import threadpool_limits

import rotorcas as rc

PROBLEM = Path(__file__).resolve().parents[1] / "problems" / "industrial_train.toml"


def orbit_error(orb: rc.PeriodicOrbit, ref: rc.PeriodicOrbit) -> float:
    t = np.linspace(0.0, ref.period, 64, endpoint=False)
    q = ref.q(t)
    return float(np.abs(orb.q(t) - q).max() / np.abs(q).max())


def timed(fn, repeat: int) -> tuple[object, float, float]:
    """(result, best wall s, best CPU s)."""
    out, wall, cpu = None, np.inf, np.inf
    for _ in range(repeat):
        w0, c0 = time.perf_counter(), time.process_time()
        out = fn()
        wall, cpu = min(wall, time.perf_counter() - w0), min(cpu, time.process_time() - c0)
    return out, wall, cpu


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeat", type=int, default=3)
    ap.add_argument("--speeds", type=int, default=10)
    args = ap.parse_args()
    rotor = rc.load_problem(PROBLEM).rotor
    grid = first_critical(rotor)[0] * np.linspace(0.2, 2.5, args.speeds)
    # compile the film kernels of both meshes once (a per-process cost, not a per-speed one)
    for method in ("fourier", "collocation"):
        rc.periodic_orbit(rotor, speed=float(grid[0]), method=method)
    print(f"{PROBLEM.name}: {len(grid)} speeds, best of {args.repeat}, BLAS on 1 thread")
    print(f"{'speed':>8} {'fourier s':>10} {'colloc s':>9} {'ratio':>6} {'cpu ratio':>9} "
          f"{'err fourier':>11} {'err colloc':>10} {'d|mu|':>8}")
    tot = np.zeros(4)
    worst = np.zeros(2)
    for w in map(float, grid):
        ref = rc.periodic_orbit(rotor, speed=w, harmonic_tol=1e-11, floquet=False)
        f, fw, fc = timed(lambda w=w: rc.periodic_orbit(rotor, speed=w), args.repeat)
        c, cw, cc = timed(lambda w=w: rc.periodic_orbit(rotor, speed=w, method="collocation"),
                          args.repeat)
        ef, ec = orbit_error(f, ref), orbit_error(c, ref)
        dmu = abs(abs(f.floquet_multipliers[0]) - abs(c.floquet_multipliers[0]))
        worst = np.maximum(worst, [ef, ec])
        tot += [fw, cw, fc, cc]
        print(f"{w:8.1f} {fw:10.3f} {cw:9.3f} {cw / fw:6.2f} {cc / fc:9.2f} {ef:11.1e} "
              f"{ec:10.1e} {dmu:8.1e}", flush=True)
    print(f"{'total':>8} {tot[0]:10.3f} {tot[1]:9.3f} {tot[1] / tot[0]:6.2f} "
          f"{tot[3] / tot[2]:9.2f} {worst[0]:11.1e} {worst[1]:10.1e}")
    print("goal: collocation/Fourier time ratio <= 2 over the grid, both orbits within 1e-7 "
          "of the reference")


if __name__ == "__main__":
    with threadpool_limits(1):
        main()
