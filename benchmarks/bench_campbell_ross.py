"""Campbell diagram over 26 speeds: rotorcas against ROSS 2.3's ``run_campbell``, same rotor.

The rotor of :mod:`ross_reference` (stepped, partly hollow Timoshenko shaft, two disks, two
anisotropic cross-coupled damped linear bearings) at 6, 24 and 48 elements, built in both
codes by the builders there.  Both compute the same number of tracked modes (6, ROSS's
default) at the same 26 speeds; the lowest frequencies at the top speed are printed side by
side as a check that the two solve the same problem.  Times are taken side by side in one
run (best of ``--repeat``, each on freshly built rotors; ``--clock cpu`` for CPU time),
BLAS pinned to one thread.

rotorcas does more at every speed: a stability verdict on every eigenvalue.  At 6 elements
(28 DOFs) from one dense decomposition of the 2n x 2n inverse first-order form; from 64 DOFs
(24 and 48 elements) from the lowest roots by Arnoldi and the proof that the others cannot
grow (rotorcas.eigen.certify), which holds here at every speed.  ROSS finds the lowest modes
by Arnoldi, with no verdict.

Skipped, with a message, when ROSS is not installed
(``pip install ross-rotordynamics==2.3.0 "plotly<6"``).

Run: python benchmarks/bench_campbell_ross.py [--repeat N] [--clock wall|cpu]
"""

from __future__ import annotations

import argparse
import importlib.util
import sys
import time
import warnings
from collections.abc import Callable
from pathlib import Path
from typing import Any

import numpy as np
from threadpoolctl import threadpool_limits

sys.path.insert(0, str(Path(__file__).resolve().parent))

ELEMENTS = (6, 24, 48)
SPEEDS = np.linspace(0.0, 1000.0, 26)
N_MODES = 6
CLOCK = {"wall": time.perf_counter, "cpu": time.process_time}


def best(make: Callable[[], Any], fn: Callable[[Any], Any], repeat: int,
         clock: Callable[[], float]) -> tuple[Any, float]:
    """Best time of ``fn(make())`` with a fresh object from ``make`` (untimed) every time:
    ROSS caches run_campbell per rotor object, rotorcas its reductions per model."""
    out, times = None, []
    for _ in range(repeat):
        obj = make()
        t0 = clock()
        out = fn(obj)
        times.append(clock() - t0)
    return out, min(times)


def _assembled(rotor: Any) -> Any:
    _ = rotor.model  # assembly, as ROSS's Rotor constructor does; untimed in both
    return rotor


def main() -> int:
    ap = argparse.ArgumentParser()
    ap.add_argument("--repeat", type=int, default=3)
    ap.add_argument("--clock", choices=tuple(CLOCK), default="wall")
    args = ap.parse_args()
    if importlib.util.find_spec("ross") is None:
        sys.stdout.write("skipped: ROSS is not installed "
                         "(pip install ross-rotordynamics==2.3.0 \"plotly<6\")\n")
        return 0
    import ross
    from ross_reference import ross_rotor, rotorcas_rotor, spec

    import rotorcas as rc

    clock = CLOCK[args.clock]
    sys.stdout.write(f"ROSS {ross.__version__} against rotorcas from "
                     f"{Path(rc.__file__).parent}; {SPEEDS.size} speeds 0-1000 rad/s, "
                     f"{N_MODES} modes, {args.clock} time, best of {args.repeat}\n")
    sys.stdout.write(f"{'elements':>8} {'DOFs rc':>8} {'ROSS (s)':>9} {'rotorcas (s)':>12} "
                     f"{'ratio':>7} {'verdicts':>8}   lowest 3 frequencies at 1000 rad/s "
                     "(ROSS | rotorcas)\n")
    ratios = []
    for n in ELEMENTS:
        s = spec(n)
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            camp_rs, t_rs = best(lambda s=s: ross_rotor(s),
                                 lambda r: r.run_campbell(SPEEDS, frequencies=N_MODES),
                                 args.repeat, clock)
        camp_rc, t_rc = best(lambda s=s: _assembled(rotorcas_rotor(s)),
                             lambda r: rc.campbell(r, SPEEDS, n_modes=N_MODES),
                             args.repeat, clock)
        r_rc = rotorcas_rotor(s)
        f_rs = np.sort(np.asarray(camp_rs.wd)[-1])[:3]
        f_rc = np.sort(camp_rc.frequencies[-1])[:3]
        ratios.append(t_rs / t_rc)
        # rotorcas's stability verdicts (on every eigenvalue) known at how many speeds
        known = f"{sum(v is not None for v in camp_rc.stable)}/{SPEEDS.size}"
        sys.stdout.write(f"{n:>8d} {r_rc.model.T.shape[1]:>8d} {t_rs:>9.3f} {t_rc:>12.3f} "
                         f"{t_rs / t_rc:>6.2f}x {known:>8}   "
                         + " ".join(f"{f:.2f}" for f in f_rs) + " | "
                         + " ".join(f"{f:.2f}" for f in f_rc) + "\n")
    sys.stdout.write(f"ROSS / rotorcas: {', '.join(f'{r:.2f}x' for r in ratios)} "
                     "(goal >= 5x at every mesh)\n")
    return 0


if __name__ == "__main__":
    with threadpool_limits(limits=1):
        raise SystemExit(main())
