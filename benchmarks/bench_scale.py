"""Real-machine scale (issue 11): how each analysis grows with the finite element mesh.

The benchmark machine ``problems/industrial_train.toml`` (six oil-film bearings, four disks,
two misaligned couplings) is remeshed at three densities (about 100, 200 and 400 DOFs: the
bearings, disks and couplings stay where they are, only the shaft elements are split).  For
each mesh the script prints the wall time of, as a user calls them:

- static equilibrium, cold (no warm start) and warm (from the solution at 1 % lower speed);
- modal analysis (12 modes) and a Campbell diagram over 26 speeds;
- the periodic orbit (full film model) with and without Floquet multipliers;
- 100 continuation points with Floquet multipliers;
- a 40 000-step Newmark transient with the full film model, estimated from two shorter runs
  (setup + 40 000 x the per-step cost; the output says so);
- the growth ratios from the coarsest to the finest mesh, and the peak memory (tracemalloc,
  numpy and Python allocations) of the periodic orbit with Floquet and of a Newmark run.

Then, on the paper's example, simulate(t_end=2, dt=5e-5, newmark, film) / periodic_orbit
(speed=500) and the cold static solve.  BLAS threads are pinned to 1 (threadpoolctl).

Timings are wall time (best of 3 where cheap; the periodic orbits best of 3 per mesh and
of 4 more rounds across the three meshes, so that a slow phase of a shared machine cannot fall
on one mesh alone; on the paper example best of 3 alternating rounds of 10 periodic orbits and
one transient); ``--clock cpu`` measures the process's CPU
time instead (BLAS is pinned to one thread, so on a quiet machine the two agree; on a busy
shared machine CPU time is the steadier figure).

Run: python benchmarks/bench_scale.py [--quick] [--clock wall|cpu] [--paper-only]
"""

from __future__ import annotations

import argparse
import copy
import itertools
import time
import tracemalloc
from pathlib import Path

import numpy as np
from threadpoolctl import threadpool_limits

import rotorcas as rc
from rotorcas.model.rotor import ShaftSpec

ROOT = Path(__file__).resolve().parents[1]
TRAIN = ROOT / "problems" / "industrial_train.toml"
PAPER = ROOT / "problems" / "sarkar2010.toml"
SPEED = 400.0
#: target element lengths giving about 100, 200 and 400 DOFs
ELEMENT_LENGTHS = (0.30, 0.065, 0.030)


def remesh(rotor: rc.Rotor, h: float) -> rc.Rotor:
    """A copy of ``rotor`` with every shaft split into elements of at most ``h`` metres,
    keeping a node at each bearing, disk, unbalance, support and shaft end."""
    keys = [b.x for b in rotor.bearings] + [d.x for d in rotor.disks]
    keys += [u.x for u in rotor.unbalances] + [s.x for s in rotor.supports]
    shafts = []
    for s in rotor.shafts:
        a, b = s.stations[0], s.stations[-1]
        pts = sorted({a, b, *[k for k in keys if a < k < b]})
        out = [pts[0]]
        for p, q in itertools.pairwise(pts):
            n = max(1, int(np.ceil((q - p) / h - 1e-9)))
            out += list(np.linspace(p, q, n + 1)[1:])
        out[-1] = b
        shafts.append(ShaftSpec(tuple(float(v) for v in out), s.diameter, s.inner_diameter,
                                s.material))
    new = copy.deepcopy(rotor)
    new.shafts = shafts  # assignment drops the cached model
    return new


CLOCK = {"wall": time.perf_counter, "cpu": time.process_time}
clock = time.perf_counter


def best(fn, repeat=3):
    out, t_best = None, float("inf")
    for _ in range(repeat):
        t0 = clock()
        out = fn()
        t_best = min(t_best, clock() - t0)
    return out, t_best


def peak_mb(fn) -> float:
    tracemalloc.start()
    fn()
    _, peak = tracemalloc.get_traced_memory()
    tracemalloc.stop()
    return peak / 2**20


def measure(rotor: rc.Rotor, quick: bool) -> dict[str, float]:
    r: dict[str, float] = {"dofs": rotor.model.T.shape[1]}
    eq = rc.static(rotor, speed=SPEED)  # compiles the film kernels once
    r["static cold"] = best(lambda: rc.static(rotor, speed=SPEED))[1]
    ws = rc.static(rotor, speed=0.99 * SPEED)
    r["static warm"] = best(lambda: rc.static(rotor, speed=SPEED, warm_start=ws))[1]
    r["modal"] = best(lambda: rc.modal(rotor, speed=SPEED, equilibrium=eq, n_modes=12))[1]
    r["campbell 26"] = best(lambda: rc.campbell(rotor, np.linspace(100.0, 1000.0, 26)), 1)[1]
    rc.periodic_orbit(rotor, speed=SPEED)  # compile
    r["periodic"] = best(lambda: rc.periodic_orbit(rotor, speed=SPEED, floquet=False))[1]
    r["periodic+floquet"] = best(lambda: rc.periodic_orbit(rotor, speed=SPEED))[1]
    pts = 20 if quick else 100
    br, tc = best(lambda: rc.continuation(rotor, speeds=(SPEED, 2 * SPEED), step=1.0,
                                          max_points=pts), 1)
    r["continuation 100"] = tc * 100 / br.speeds.size
    r["continuation points"] = br.speeds.size
    dt = 5e-5
    n1, n2 = (500, 1500) if quick else (1000, 4000)
    sims = [best(lambda n=n: rc.simulate(rotor, SPEED, t_end=n * dt, dt=dt, method="newmark",
                                         nonlinearity="film", equilibrium=eq), 1)[1]
            for n in (n1, n2)]
    per_step = (sims[1] - sims[0]) / (n2 - n1)
    r["newmark step"] = per_step
    r["newmark 40000"] = sims[0] + (40000 - n1) * per_step
    r["mem periodic+floquet"] = peak_mb(lambda: rc.periodic_orbit(rotor, speed=SPEED))
    r["mem newmark"] = peak_mb(lambda: rc.simulate(rotor, SPEED, t_end=n1 * dt, dt=dt,
                                                   method="newmark", nonlinearity="film",
                                                   equilibrium=eq))
    return r


ROWS = [("static cold", "ms"), ("static warm", "ms"), ("modal", "ms"), ("campbell 26", "ms"),
        ("periodic", "ms"), ("periodic+floquet", "ms"), ("continuation 100", "s"),
        ("newmark step", "us"), ("newmark 40000", "s"), ("mem periodic+floquet", "MB"),
        ("mem newmark", "MB")]
SCALE = {"ms": 1e3, "s": 1.0, "us": 1e6, "MB": 1.0}


def paper(quick: bool) -> None:
    rotor = rc.load_problem(PAPER).rotor
    rc.static(rotor, speed=500.0)
    cold = best(lambda: rc.static(rotor, speed=500.0), 10)[1]
    rc.periodic_orbit(rotor, speed=500.0)
    t_end = 0.5 if quick else 2.0
    # alternating rounds (10 orbits, then one transient), best of each: on a shared
    # machine both sides then meet the same slow and fast phases
    t_orb = t_sim = float("inf")
    for _ in range(3):
        t_orb = min(t_orb, best(lambda: rc.periodic_orbit(rotor, speed=500.0), 10)[1])
        t_sim = min(t_sim, best(lambda: rc.simulate(rotor, speed=500.0, t_end=t_end, dt=5e-5,
                                                    method="newmark", nonlinearity="film"),
                                1)[1])
    t_sim *= 2.0 / t_end
    print("\npaper example (problems/sarkar2010.toml), as a user calls them")
    print(f"  static, cold                              {cold * 1e3:9.2f} ms")
    print(f"  periodic_orbit(speed=500), with Floquet   {t_orb * 1e3:9.2f} ms")
    print(f"  simulate(t_end=2, dt=5e-5, newmark, film) {t_sim:9.3f} s"
          + ("  (from t_end=0.5, x4)" if quick else ""))
    print(f"  simulate / periodic_orbit                 {t_sim / t_orb:9.1f} x   (goal >= 200)")


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--quick", action="store_true", help="fewer points and steps (smoke run)")
    ap.add_argument("--clock", choices=tuple(CLOCK), default="wall")
    ap.add_argument("--paper-only", action="store_true",
                    help="only the paper example's periodic_orbit / simulate comparison")
    args = ap.parse_args()
    global clock
    clock = CLOCK[args.clock]
    print(f"clock: {args.clock} time; rotorcas from {Path(rc.__file__).parent}")
    if args.paper_only:
        paper(args.quick)
        return
    base = rc.load_problem(TRAIN).rotor
    rotors = [remesh(base, h) for h in ELEMENT_LENGTHS]
    results = [measure(r, args.quick) for r in rotors]
    # the rows whose growth is a goal, again in rounds across the meshes (best of all): a
    # slow phase of the shared machine then cannot fall on one mesh alone
    for _ in range(2 if args.quick else 4):
        for rotor, r in zip(rotors, results, strict=True):
            r["periodic"] = min(r["periodic"], best(
                lambda rotor=rotor: rc.periodic_orbit(rotor, speed=SPEED, floquet=False))[1])
            r["periodic+floquet"] = min(r["periodic+floquet"], best(
                lambda rotor=rotor: rc.periodic_orbit(rotor, speed=SPEED))[1])
    print("benchmark machine problems/industrial_train.toml at three meshes "
          "(speed 400 rad/s, film model)")
    print("Newmark: 40 000 steps of 5e-5 s estimated as setup + 40 000 x the per-step cost "
          "measured from two shorter runs")
    head = f"{'':24s}" + "".join(f"{int(r['dofs']):>6d} DOFs" for r in results)
    print(head + "   growth (last/first)")
    for key, unit in ROWS:
        vals = [r[key] * SCALE[unit] for r in results]
        print(f"  {key + ' (' + unit + ')':22s}" + "".join(f"{v:11.4g}" for v in vals)
              + f"   {vals[-1] / vals[0]:6.2f}x")
    dofs = results[-1]["dofs"] / results[0]["dofs"]
    print(f"  DOF ratio {dofs:.2f}: peak memory grows "
          f"{results[-1]['mem periodic+floquet'] / results[0]['mem periodic+floquet']:.2f}x "
          f"(periodic+Floquet) and {results[-1]['mem newmark'] / results[0]['mem newmark']:.2f}x"
          " (Newmark)")
    last = results[-1]
    print(f"  at {int(last['dofs'])} DOFs: 100 continuation points / one 40 000-step transient "
          f"= {last['continuation 100'] / last['newmark 40000']:.2f}   (goal < 1)")
    first = results[0]
    print(f"  periodic+Floquet growth {last['periodic+floquet'] / first['periodic+floquet']:.2f}x"
          f" (goal <= 1.5), Newmark step growth "
          f"{last['newmark step'] / first['newmark step']:.2f}x (goal <= 2), static cold at "
          f"{int(last['dofs'])} DOFs {last['static cold'] * 1e3:.1f} ms (goal <= 20)")
    paper(args.quick)


if __name__ == "__main__":
    with threadpool_limits(limits=1):
        main()
