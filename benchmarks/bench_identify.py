"""Identification on the paper's example: the nested and the simultaneous approach side by
side, against the forward model they invert.

The data: 3 speeds x 2 probes (horizontal, at the oil-film bearing and at the disk),
harmonics 1X-3X (amplitude and phase) plus the static positions, 2 % noise.  The unknowns:
the Y-plane offsets at the coupling (parallel y, angular about Z) and the unbalance at the
disk (two components), started from zero.

1. One forward evaluation: rc.static + rc.periodic_orbit (no Floquet) at the 3 speeds.
2. rc.identify(approach="nested"): Levenberg-Marquardt on the unknowns with the states
   solved by Newton and exact sensitivities (the default).
3. rc.identify(approach="simultaneous"): Ipopt on unknowns and states together (exact
   Hessian), then the same Gauss-Newton polish.
Both approaches must give the same answer; the target is at most 2 s for the default.
Then the same with all four offsets on a 4-probe layout, and the noise-free recovery error.

Run: python benchmarks/bench_identify.py
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
from _timing import best_of
from threadpoolctl import threadpool_limits

import rotorcas as rc

PROBLEM = Path(__file__).resolve().parents[1] / "problems" / "sarkar2010.toml"
XB, XD = 0.2205, 0.4745
SPEEDS = (400.0, 500.0, 600.0)


def main() -> None:
    rotor = rc.load_problem(PROBLEM).rotor
    probes = ((XB, 0.0), (XD, 0.0))
    data = rc.synthetic_measurements(rotor, SPEEDS, probes, noise=0.02, seed=1)
    print(f"paper example: {len(SPEEDS)} speeds x {len(probes)} probes, 1X-3X + static, "
          f"{len(data)} measurements, 2 % noise")

    def forward():
        for w in SPEEDS:
            eq = rc.static(rotor, w)
            rc.periodic_orbit(rotor, w, nonlinearity="film", equilibrium=eq, floquet=False)

    _, t_fwd = best_of(forward)
    opts = {"offsets": ("parallel_y", "angular_z")}
    red, t_red = best_of(lambda: rc.identify(rotor, data, **opts))
    sim, t_sim = best_of(lambda: rc.identify(rotor, data, approach="simultaneous", **opts),
                         repeat=2)
    diff = np.max(np.abs(red.estimates - sim.estimates) / red.standard_errors)
    print(f"  forward model at 3 speeds        {1e3 * t_fwd:8.1f} ms")
    print(f"  identify, nested (default)       {1e3 * t_red:8.1f} ms  "
          f"({red.runs[0]['iterations']} iterations, {t_red / t_fwd:.1f} forward evaluations)"
          f"  target <= 2000 ms")
    print(f"  identify, simultaneous (Ipopt)   {1e3 * t_sim:8.1f} ms  "
          f"({sim.runs[0]['iterations']} iterations incl. polish, {sim.status})")
    print(f"  simultaneous / nested            {t_sim / t_red:8.2f}")
    print(f"  answers differ by                {diff:8.1e} standard errors")
    for n, v, e in zip(red.names, red.estimates, red.standard_errors, strict=True):
        print(f"    {n:>20} = {v: .5e} +- {e:.2e}")

    probes4 = ((XB, 0.0), (XB, 0.5 * np.pi), (XD, 0.0), (XD, 0.5 * np.pi))
    exact = rc.synthetic_measurements(rotor, SPEEDS, probes4)
    full, t_full = best_of(lambda: rc.identify(rotor, exact))
    truth = np.array([1e-3, 0.0, 0.0, 0.0, 1.25e-4, 0.0])
    err = np.abs(full.estimates - truth) / np.array([1e-3, 1e-3, 1e-3, 1e-3, 1.25e-4, 1.25e-4])
    print(f"all four offsets + unbalance, 4 probes, exact data: {1e3 * t_full:.1f} ms, rank "
          f"{full.identifiability.rank}/6, largest error {err.max():.1e} of the magnitudes")


if __name__ == "__main__":
    with threadpool_limits(limits=1):
        main()
