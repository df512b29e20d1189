"""Robustness (issue 22, "an answer wherever the physics has one"): where a fine transient
settles, does each analysis give an answer, and the right one?

Problems: every ``problems/*.toml`` with oil-film bearings and an unbalance (the others are
listed as skipped), cheapest first, each as shipped ("base") and in variants: every
unbalance's ``me`` scaled by 0.3, 3 and 10 (the unbalance records rebuilt through
``Rotor.unbalance``), and the misalignment of every coupling set to zero ("aligned"; only
for a problem that has some).

Speeds: ``--speeds`` values (10; 3 with ``--quick``) evenly spaced from 0.2x to 2.5x the
first critical speed, taken as the lowest peak of the linear unbalance response
(``rc.unbalance_response``, probes at every bearing and disk, 60 speeds log-spaced from
30 rad/s to 3000 rad/s) whose API 684 amplification factor is at least 2.5 (the lowest peak
if none is); computed on the base problem and shared by its variants, so that their grids
are the same.

Ground truth, per point: the film Newmark transient (``rotorcas.dynamics.integrate``, what
``rc.simulate(rotor, speed, t_end, dt, method="newmark", nonlinearity="film",
newton_iterations=12)`` runs, on one system built per point) with 200 steps per revolution
from the static equilibrium, in pieces of 20 revolutions (whole revolutions, so the unbalance
phase carries over), each restarted from the last state (x0=(q, v)), until the 1X amplitude
at every journal changes by less than 1e-4 of that station's largest 1X between the last 10
revolutions and the 10 before.  A piece whose Newton loop fails is run again with 400 steps
per revolution (once).  A point that reaches the cap (300 revolutions, or the wall-time
budget ``--truth-budget``) first is "not settled"; a transient that raises is "failed";
neither counts in "fail@settled".

A settled response has period k (P1: synchronous) when the journals' displacement repeats
after k revolutions (k <= 6) to 1 % of its swing (0.1 % for k > 1), else "P?"
(quasi-periodic; a 1/k subharmonic with 10 not a multiple of k does not settle by the 1X
test either).  Once the 1X has settled, a response that does not repeat yet runs on until
it does or the cap is reached: on the paper's example at 2.5x critical a subsynchronous
(0.3X, 0.6X) transient outlives the 1X settling by some 60 revolutions, at 2e-3 of 1X.
With 200 steps per revolution the transient's own 1X error is second order in the step:
measured 1.2e-3 at 1.35x critical on the paper's example (3e-4 with 400 steps, while the
Fourier orbit stays put), next to a lightly damped mode; elsewhere about 1e-5.

Methods, each call as a user makes it (total times include the first call's compilation):

- ``fourier``: ``rc.periodic_orbit(rotor, speed=w, nonlinearity="film")`` (Floquet included);
- ``collocation``: the same with ``method="collocation"``;
- ``newmark``: ``rc.simulate(rotor, w, t_end=20 T, dt=T/100, method="newmark")``, every
  other option default (quadratic model, 4 Newton iterations): raises or not (the steps per
  revolution: ``--newmark-steps-per-rev``);
- ``continuation``: ``rc.continuation(rotor, speeds=(lo, hi), nonlinearity="film")`` per
  problem/variant; it fails when it raises or its branch does not cover the range (coverage:
  the part of [lo, hi] between the branch's lowest and highest speed);
- ``sweep``: ``rc.sweep(rotor, speeds=grid, analysis="periodic", executor="serial")`` per
  problem/variant (it stops at its first failing speed).

Every analysis call is interrupted after ``--call-timeout`` s (300) and then counts as
failed (CallTimeout): on main at 44efa6c one Fourier solve of the industrial train with 10x
its unbalance, at 1.22x critical, was still in its unbalance homotopy (dense bordered solves
at a growing harmonic count) after 20 minutes.  The ground truth is bounded by its own cap.

Counts: "fail@settled" = raised (or, for a branch, stopped) where the transient settled (for
continuation and sweep: at the grid speed nearest where they stopped); "fail elsewhere" =
raised at a point whose transient did not settle or failed; "off" = converged but with a 1X
amplitude more than ``--off-tol`` (1 %) from a synchronous settled transient's.  The 1X
difference at a point is max over the bearings of max_(Y,Z) |a - a_truth| / max(a_truth Y,
a_truth Z).  Newmark's default runs a different model (quadratic) for 20 revolutions: only
its success counts.

Then the robust path's cost on the paper's example: the median of 20 warm runs of
``rc.periodic_orbit(rc.load_problem("problems/sarkar2010.toml").rotor, speed=500.0)``,
wall and CPU time, against ``--baseline-ms`` and ``--baseline-cpu-ms`` (defaults: the values
measured on main, see BASELINE_MS; on a busy shared machine compare the CPU times).

Run (BLAS on one thread; ``PYTHONPATH=/work/main`` measures another checkout, with the
problem files shipped there):
    python benchmarks/bench_robustness.py --quick
    python benchmarks/bench_robustness.py [--problems sarkar2010,jeffcott] [--speeds 10]
        [--methods fourier,collocation,newmark,continuation,sweep] [--no-variants]
        [--truth-budget 120] [--json out.json] [--baseline-ms 6.6] [--baseline-cpu-ms 6.9]
"""

from __future__ import annotations

import argparse
import contextlib
import json
import logging
import re
import signal
import subprocess
import sys
import time
from pathlib import Path
from typing import Any

import numpy as np
from _timing import median_time
from threadpoolctl import threadpool_limits

import rotorcas as rc
from rotorcas.dynamics import dynamic_system, integrate
from rotorcas.post import harmonics_from_samples

# the problems shipped with the rotorcas being measured (PYTHONPATH=/work/main: main's)
_SHIPPED = Path(rc.__file__).resolve().parents[1] / "problems"
PROBLEMS = _SHIPPED if _SHIPPED.is_dir() else Path(__file__).resolve().parents[1] / "problems"
PAPER = PROBLEMS / "sarkar2010.toml"
QUICK_PROBLEMS = ("sarkar2010", "jeffcott")
METHODS = ("fourier", "collocation", "newmark", "continuation", "sweep")
POINT_METHODS = ("fourier", "collocation", "newmark")
UNBALANCE_SCALES = (0.3, 3.0, 10.0)
#: the paper example's periodic_orbit(speed=500), median of 20 warm runs, on main: wall time
#: 6.2-6.8 ms in five runs at 13:27 on 2026-12-18 (its working tree then: 4eca9df with
#: uncommitted work on rotorcas/periodic; load ~2.7 on the shared 2-core machine; the README's
#: quiet-machine figure is 4.4-4.7 ms); CPU time 6.6-7.1 ms in four runs of main at 44efa6c at
#: 14:06 (load ~5, when the wall time was 20-24 ms: compare CPU times on a busy machine)
BASELINE_MS = 6.6
BASELINE_CPU_MS = 6.9
STEPS_PER_REV = 200
PIECE_REVS = 20  # revolutions per transient piece: two 10-revolution windows
WINDOW_REVS = 10
SETTLE_TOL = 1e-4
PERIOD_TOL = 1e-2  # synchronous: repeats after one revolution to 1 % of the swing
# longer periods to 0.1 %: a decaying component near 1/k X also nearly repeats after k
# revolutions, and must not pass for a 1/k subharmonic before it passes for synchronous
SUBHARMONIC_TOL = 1e-3
MAX_PERIOD = 6
AF_CRITICAL = 2.5  # API 684: below this amplification factor a resonance is critically damped


def _say(*args: Any) -> None:
    print(*args, flush=True)


def error_text(exc: BaseException) -> str:
    return f"{type(exc).__name__}: {str(exc)[:80]}"


class CallTimeout(BaseException):
    """A call ran past ``--call-timeout``.  Not an Exception, so that a library's own
    ``except Exception`` (around evidence for an error message, say) cannot swallow it."""


#: seconds one analysis call may take before it is interrupted (0: no limit); set in main
CALL_TIMEOUT = [0.0]


@contextlib.contextmanager
def time_limit() -> Any:
    """Interrupt the block after CALL_TIMEOUT s (SIGALRM; it fires between Python bytecodes,
    so a long compiled or LAPACK call finishes first)."""
    limit = CALL_TIMEOUT[0]
    if limit <= 0:
        yield
        return

    def stop(signum: int, frame: Any) -> None:
        raise CallTimeout(f"no answer within {limit:g} s (interrupted)")

    old = signal.signal(signal.SIGALRM, stop)
    signal.setitimer(signal.ITIMER_REAL, limit)
    try:
        yield
    finally:
        signal.setitimer(signal.ITIMER_REAL, 0.0)
        signal.signal(signal.SIGALRM, old)


def where_rotorcas() -> str:
    """Where the measured rotorcas lives, its commit, and whether its tree has uncommitted
    changes (then the commit alone does not say what was measured)."""
    path = Path(rc.__file__).resolve().parents[1]

    def git(*cmd: str) -> str:
        try:
            return subprocess.run(["git", "-C", str(path), *cmd], capture_output=True,
                                  text=True, timeout=10).stdout.strip()
        except (OSError, subprocess.SubprocessError):
            return ""

    head = git("rev-parse", "--short", "HEAD") or "?"
    dirty = git("status", "--porcelain", "--", "rotorcas", "problems")
    return f"{path} (git {head}{', with uncommitted changes' if dirty else ''})"


# -- problems and variants -----------------------------------------------------------------
def select_problems(names: list[str] | None) -> tuple[list[Path], list[str]]:
    """The problem files to run (cheapest first) and a note per skipped file."""
    paths = sorted(PROBLEMS.glob("*.toml"))
    if names:
        wanted = {Path(n).stem for n in names}
        unknown = wanted - {p.stem for p in paths}
        if unknown:
            raise SystemExit(f"unknown problems: {', '.join(sorted(unknown))}; shipped: "
                             f"{', '.join(p.stem for p in paths)}")
        paths = [p for p in paths if p.stem in wanted]
    keep, skipped = [], []
    for p in paths:
        try:
            rotor = rc.load_problem(p).rotor
        except Exception as exc:
            skipped.append(f"{p.stem}: does not load ({error_text(exc)})")
            continue
        if not rotor.bearings:
            skipped.append(f"{p.stem}: no oil-film bearings")
        elif not rotor.unbalances:
            skipped.append(f"{p.stem}: no unbalance (nothing drives an orbit)")
        else:
            finite = any(isinstance(b.model, rc.FiniteBearing) for b in rotor.bearings)
            keep.append((finite, rotor.model.T.shape[1], p))
    return [p for *_, p in sorted(keep)], skipped


def variants(path: Path, with_variants: bool) -> tuple[list[tuple[str, rc.Rotor]], list[str]]:
    """(name, rotor) of the base problem and its variants, each from a fresh load."""
    out = [("base", rc.load_problem(path).rotor)]
    notes: list[str] = []
    if not with_variants:
        return out, notes
    for k in UNBALANCE_SCALES:
        rotor = rc.load_problem(path).rotor
        old = rotor.unbalances
        rotor.unbalances = ()
        for u in old:
            rotor.unbalance(u.x, me=k * u.me, phase=u.phase)
        out.append((f"me x{k:g}", rotor))
    rotor = rc.load_problem(path).rotor
    if any(np.any(m.offsets != 0) for m in rotor.misalignments):
        for c in rotor.couplings:
            rotor.misalign(c.x, parallel=(0.0, 0.0), angular=(0.0, 0.0))
        out.append(("aligned", rotor))
    else:
        notes.append("no misalignment to remove: no 'aligned' variant")
    return out, notes


def first_critical(rotor: rc.Rotor) -> tuple[float, str]:
    """The first critical speed (rad/s) from the linear unbalance response, and how."""
    last: Exception | None = None
    for lo in (30.0, 100.0):
        try:
            resp = rc.unbalance_response(rotor, np.geomspace(lo, 3000.0, 60))
            break
        except Exception as exc:  # the films cannot carry the load at the lowest speeds
            last = exc
    else:
        raise RuntimeError(f"no unbalance response: {error_text(last)}") from last
    peaks = sorted(resp.critical_speeds, key=lambda c: c.speed)
    if not peaks:
        raise RuntimeError("the unbalance response has no peak in 30-3000 rad/s")
    strong = [c for c in peaks if c.af is not None and c.af >= AF_CRITICAL]
    c = strong[0] if strong else peaks[0]
    af = "unknown" if c.af is None else f"{c.af:.1f}"
    kind = "" if strong else f"; no peak with AF >= {AF_CRITICAL:g}, the lowest taken"
    return float(c.speed), f"linear unbalance-response peak at {c.probe}, AF {af}{kind}"


# -- ground truth ---------------------------------------------------------------------------
def _window_change(sim: Any, stations: list[float], speed: float, n: int) -> tuple[float, Any]:
    """Largest relative change of the journals' 1X between the last two 10-revolution
    windows of a piece, and the last window's 1X (stations x (Y, Z))."""
    k = sim.t.size - WINDOW_REVS * n
    change, a1 = 0.0, []
    for x in stations:
        a = sim.harmonics(x, 3, WINDOW_REVS).amplitude[0]
        b = harmonics_from_samples(sim.t[:k], sim.displacement(x)[:k], sim.velocity(x)[:k],
                                   speed, 3, WINDOW_REVS).amplitude[0]
        change = max(change, float(np.max(np.abs(a - b)) / max(a.max(), 1e-300)))
        a1.append(a)
    return change, np.array(a1)


def _period(sim: Any, stations: list[float], n: int) -> tuple[str, float]:
    """("P1".."P6" when the journals' displacement repeats after that many revolutions, else
    "P?"; the one-revolution mismatch relative to the swing)."""
    d = np.hstack([sim.displacement(x) for x in stations])
    w = WINDOW_REVS * n
    last = d[-w:]
    swing = max(float(np.max(np.abs(last - last.mean(axis=0)))), 1e-300)
    mismatch = [float(np.max(np.abs(last - d[-w - k * n : -k * n]))) / swing
                for k in range(1, MAX_PERIOD + 1) if d.shape[0] >= w + k * n]
    for k, m in enumerate(mismatch, start=1):
        if m <= (PERIOD_TOL if k == 1 else SUBHARMONIC_TOL):
            return f"P{k}", mismatch[0]
    return "P?", mismatch[0]


def ground_truth(rotor: rc.Rotor, speed: float, args: argparse.Namespace) -> dict[str, Any]:
    """The settled film transient at ``speed`` (see the module docstring).  A piece whose
    Newton loop fails is run again once with twice the steps per revolution; once the 1X
    has settled, a response that does not repeat yet (a slow non-synchronous transient
    still decaying) runs on until it does or the cap is reached."""
    stations = [b.x for b in rotor.bearings]
    n = args.steps_per_rev
    rec: dict[str, Any] = {"status": "not settled", "revolutions": 0, "change": None,
                           "a1": None, "period": None, "mismatch": None, "error": None,
                           "steps_per_rev": n}
    t0 = time.perf_counter()
    try:
        system = dynamic_system(rotor, speed, "film")
        x0: Any = "equilibrium"
        while rec["revolutions"] < args.max_revolutions:
            dt = 2 * np.pi / speed / n
            try:
                sim = integrate(system, PIECE_REVS * n * dt, dt, "newmark", x0=x0,
                                newton_iterations=12, revolutions=WINDOW_REVS)
            except rc.ConvergenceError:
                if n > args.steps_per_rev:
                    raise
                n *= 2
                rec["steps_per_rev"] = n
                continue
            rec["revolutions"] += PIECE_REVS
            x0 = np.concatenate([sim.q[-1], sim.qdot[-1]])
            if rec["status"] != "settled":
                change, a1 = _window_change(sim, stations, speed, n)
                rec.update(change=change, a1=a1.tolist())
                if change < SETTLE_TOL:
                    rec["status"] = "settled"
            if rec["status"] == "settled":
                rec["period"], rec["mismatch"] = _period(sim, stations, n)
                if rec["period"] != "P?":
                    break
            if time.perf_counter() - t0 > args.truth_budget:
                break
    except Exception as exc:
        rec.update(status="failed", error=error_text(exc))
    rec["time"] = time.perf_counter() - t0
    return rec


def diff_1x(a: Any, truth: dict[str, Any]) -> float | None:
    """Largest relative 1X difference from a synchronous settled transient (None if none)."""
    if truth["status"] != "settled" or truth["period"] != "P1" or a is None:
        return None
    a, at = np.asarray(a), np.asarray(truth["a1"])
    scale = np.maximum(at.max(axis=1, keepdims=True), 1e-300)
    return float(np.max(np.abs(a - at) / scale))


# -- the methods ------------------------------------------------------------------------------
def run_point_method(method: str, rotor: rc.Rotor, speed: float, newmark_steps: int = 100
                     ) -> dict[str, Any]:
    stations = [b.x for b in rotor.bearings]
    rec: dict[str, Any] = {"ok": False, "error": None, "a1": None}
    t0 = time.perf_counter()
    try:
        with time_limit():
            if method == "newmark":
                T = 2 * np.pi / speed
                rc.simulate(rotor, speed, t_end=20 * T, dt=T / newmark_steps,
                            method="newmark")
            else:
                orb = rc.periodic_orbit(rotor, speed=speed, nonlinearity="film",
                                        method=method)
                rec["a1"] = [orb.harmonics(x, n=3).amplitude[0].tolist() for x in stations]
                rec["stable"] = orb.stable
        rec["ok"] = True
    except (Exception, CallTimeout) as exc:
        rec["error"] = error_text(exc)
    rec["time"] = time.perf_counter() - t0
    return rec


def _nearest(grid: np.ndarray, speed: float) -> int:
    return int(np.argmin(np.abs(grid - speed)))


def run_continuation(rotor: rc.Rotor, grid: np.ndarray) -> dict[str, Any]:
    lo, hi = float(grid[0]), float(grid[-1])
    rec: dict[str, Any] = {"ok": False, "error": None, "coverage": 0.0, "stop_speed": lo}
    t0 = time.perf_counter()
    try:
        with time_limit():
            br = rc.continuation(rotor, speeds=(lo, hi), nonlinearity="film")
        s = br.speeds
        cover = (min(hi, float(s.max())) - max(lo, float(s.min()))) / (hi - lo)
        rec.update(coverage=max(cover, 0.0), points=int(s.size), completed=br.completed,
                   message=br.message[:80], stop_speed=br.last_speed,
                   bifurcations=[(b.kind, float(b.speed)) for b in br.bifurcations])
        rec["ok"] = bool(br.completed and cover >= 1 - 1e-9)
    except (Exception, CallTimeout) as exc:
        rec["error"] = error_text(exc)
    rec["time"] = time.perf_counter() - t0
    return rec


def run_sweep(rotor: rc.Rotor, grid: np.ndarray) -> dict[str, Any]:
    rec: dict[str, Any] = {"ok": False, "error": None, "a1": None, "stop_speed": None}
    t0 = time.perf_counter()
    try:
        with time_limit():
            tab = rc.sweep(rotor, speeds=list(grid), analysis="periodic", executor="serial")
        c = tab.columns
        stations = [b.x for b in rotor.bearings]
        a1 = np.zeros((grid.size, len(stations), 2))
        for i, w in enumerate(grid):
            for j, x in enumerate(stations):
                row = np.flatnonzero((np.abs(c["speed_rad_s"] - w) <= 1e-9 * w)
                                     & (np.abs(c["x_m"] - x) <= 1e-9) & (c["harmonic"] == 1))
                a1[i, j] = c["amplitude_y_m"][row[0]], c["amplitude_z_m"][row[0]]
        rec.update(ok=True, a1=a1.tolist())
    except (Exception, CallTimeout) as exc:
        rec["error"] = error_text(exc)
        m = re.search(r"speed=([0-9.eE+-]+) rad/s", str(exc))
        rec["stop_speed"] = float(m.group(1)) if m else None
    rec["time"] = time.perf_counter() - t0
    return rec


# -- tables -----------------------------------------------------------------------------------
def _settled(truth: dict[str, Any]) -> bool:
    return truth["status"] == "settled"


def tally(points: list[dict[str, Any]], branches: list[dict[str, Any]], method: str,
          off_tol: float) -> dict[str, Any]:
    """attempts, failures where the transient settled / elsewhere, off answers, largest 1X
    difference and total time of one method over points (and per-variant branch records)."""
    t = {"attempts": 0, "fail_settled": 0, "fail_elsewhere": 0, "off": 0, "max_diff": None,
         "time": 0.0, "coverage": []}
    diffs: list[float] = []
    if method in POINT_METHODS:
        for p in points:
            r = p["methods"].get(method)
            if r is None:
                continue
            t["attempts"] += 1
            t["time"] += r["time"]
            if not r["ok"]:
                t["fail_settled" if _settled(p["truth"]) else "fail_elsewhere"] += 1
            elif method != "newmark" and (d := diff_1x(r["a1"], p["truth"])) is not None:
                diffs.append(d)
                t["off"] += d > off_tol
    else:
        for b in branches:
            r = b.get(method)
            if r is None:
                continue
            t["attempts"] += 1
            t["time"] += r["time"]
            truths = b["truths"]
            if method == "continuation":
                t["coverage"].append(r["coverage"])
            if not r["ok"]:
                stop = r.get("stop_speed")
                if stop is None:  # no speed named: attribute to the whole grid
                    settled = all(_settled(tr) for tr in truths)
                else:
                    settled = _settled(truths[_nearest(np.asarray(b["grid"]), stop)])
                t["fail_settled" if settled else "fail_elsewhere"] += 1
            elif method == "sweep":
                for a, tr in zip(r["a1"], truths, strict=True):
                    if (d := diff_1x(a, tr)) is not None:
                        diffs.append(d)
                        t["off"] += d > off_tol
    t["max_diff"] = max(diffs) if diffs else None
    return t


def print_table(title: str, rows: list[tuple[str, dict[str, Any]]]) -> None:
    _say(f"  {title}")
    _say(f"    {'method':<13}{'attempts':>9}{'fail@settled':>13}{'fail else':>10}{'off':>5}"
         f"{'max 1X diff':>12}{'time s':>9}  notes")
    for name, t in rows:
        if not t["attempts"]:
            continue
        md = "-" if t["max_diff"] is None else f"{t['max_diff']:.1e}"
        off = "-" if name == "newmark" or name == "continuation" else str(t["off"])
        note = ""
        if t["coverage"]:
            note = "coverage " + ", ".join(f"{100 * c:.0f}%" for c in t["coverage"])
            if len(t["coverage"]) > 6:
                note = (f"coverage min {100 * min(t['coverage']):.0f}%, "
                        f"mean {100 * np.mean(t['coverage']):.0f}%")
        _say(f"    {name:<13}{t['attempts']:>9}{t['fail_settled']:>13}{t['fail_elsewhere']:>10}"
             f"{off:>5}{md:>12}{t['time']:>9.2f}  {note}")


def print_matrix(out: dict[str, Any], methods: list[str], off_tol: float) -> None:
    """One line per problem/variant: failures at settled points / elsewhere per method
    (with the off answers after a +, and the continuation's coverage)."""
    _say("  failures per problem/variant: at settled points/elsewhere (+off answers)")
    _say(f"    {'problem / variant':<30}" + "".join(f"{m:>15}" for m in methods)
         + f"{'settled':>9}")
    for b in out["branches"]:
        pts = [p for p in out["points"]
               if p["problem"] == b["problem"] and p["variant"] == b["variant"]]
        cells = []
        for m in methods:
            t = tally(pts, [b], m, off_tol)
            c = f"{t['fail_settled']}/{t['fail_elsewhere']}"
            if m not in ("newmark", "continuation") and t["off"]:
                c += f"+{t['off']}"
            if t["coverage"]:
                c += f" {100 * t['coverage'][0]:.0f}%"
            cells.append(f"{c:>15}")
        n_set = sum(_settled(p["truth"]) for p in pts)
        _say(f"    {b['problem'] + ' / ' + b['variant']:<30}" + "".join(cells)
             + f"{n_set:>5}/{len(pts)}")


def truth_counts(points: list[dict[str, Any]]) -> str:
    st = [p["truth"] for p in points]
    per: dict[str, int] = {}
    for tr in st:
        if _settled(tr):
            per[tr["period"]] = per.get(tr["period"], 0) + 1
    settled = ", ".join(f"{k} {v}" for k, v in sorted(per.items()))
    ns = sum(tr["status"] == "not settled" for tr in st)
    fl = sum(tr["status"] == "failed" for tr in st)
    tt = sum(tr["time"] for tr in st)
    return (f"{len(st)} points: settled {sum(per.values())} ({settled or '-'}), not settled "
            f"{ns}, transient failed {fl}; {tt:.0f} s")


def _cell(r: dict[str, Any] | None, truth: dict[str, Any]) -> str:
    if r is None:
        return "-"
    if not r["ok"]:
        return "FAIL " + r["error"].split(":")[0].replace("Error", "")[:12]
    d = diff_1x(r.get("a1"), truth)
    return "ok" if d is None else f"ok {d:.0e}"


def point_line(p: dict[str, Any], methods: list[str]) -> str:
    tr = p["truth"]
    state = {"settled": f"settled {tr['period']}", "not settled": "NOT settled",
             "failed": "transient FAILED"}[tr["status"]]
    cells = "".join(f"{_cell(p['methods'].get(m), tr):>18}" for m in methods
                    if m in POINT_METHODS)
    line = (f"    {p['speed']:>8.1f} {p['ratio']:>5.2f} {state:<17}{tr['revolutions']:>5} "
            f"{tr['time']:>6.1f}{cells}")
    if tr["error"]:
        line += f"   [{tr['error']}]"
    return line


# -- the run --------------------------------------------------------------------------------
def paper_cost(baseline_ms: float, baseline_cpu_ms: float) -> dict[str, float]:
    rotor = rc.load_problem(PAPER).rotor

    def orbit() -> Any:
        return rc.periodic_orbit(rotor, speed=500.0)

    wall, wall_best = median_time(orbit, repeat=20, warmup=1)
    cpu, cpu_best = median_time(orbit, repeat=20, warmup=0, clock=time.process_time)
    r = {"median_ms": 1e3 * wall, "best_ms": 1e3 * wall_best, "baseline_ms": baseline_ms,
         "median_cpu_ms": 1e3 * cpu, "best_cpu_ms": 1e3 * cpu_best,
         "baseline_cpu_ms": baseline_cpu_ms}
    _say(paper_line(r))
    return r


def paper_line(r: dict[str, float]) -> str:
    return (f"paper example, rc.periodic_orbit(rotor, speed=500.0), median of 20 warm runs: "
            f"wall {r['median_ms']:.2f} ms (best {r['best_ms']:.2f}; reference "
            f"{r['baseline_ms']:.2f}, x{r['median_ms'] / r['baseline_ms']:.2f}), CPU "
            f"{r['median_cpu_ms']:.2f} ms (best {r['best_cpu_ms']:.2f}; reference "
            f"{r['baseline_cpu_ms']:.2f}, x{r['median_cpu_ms'] / r['baseline_cpu_ms']:.2f})")


def run_problem(path: Path, args: argparse.Namespace, methods: list[str],
                out: dict[str, Any]) -> None:
    try:
        crit, how = first_critical(rc.load_problem(path).rotor)
    except Exception as exc:
        _say(f"\n{path.stem}: no first critical speed ({error_text(exc)}); skipped")
        out["skipped"].append(f"{path.stem}: no first critical speed ({error_text(exc)})")
        return
    grid = crit * np.linspace(0.2, 2.5, args.speeds)
    cases, notes = variants(path, not args.no_variants)
    out["problems"][path.stem] = {"first_critical": crit, "how": how, "grid": grid.tolist(),
                                  "variants": [name for name, _ in cases], "notes": notes}
    _say(f"\n{path.stem}: first critical speed {crit:.1f} rad/s ({how}); grid "
         f"{grid[0]:.1f}-{grid[-1]:.1f} rad/s, {grid.size} speeds" +
         "".join(f"; {n}" for n in notes))
    if args.variants:
        cases = [(n, r) for n, r in cases if n in args.variants.split(",")]
    for name, rotor in cases:
        _say(f"  {path.stem} / {name}")
        _say(f"    {'speed':>8} {'xcrit':>5} {'transient':<17}{'revs':>5} {'s':>6}"
             + "".join(f"{m:>18}" for m in methods if m in POINT_METHODS))
        points = []
        for w in grid:
            p: dict[str, Any] = {"problem": path.stem, "variant": name, "speed": float(w),
                                 "ratio": float(w / crit)}
            p["truth"] = ground_truth(rotor, float(w), args)
            p["methods"] = {m: run_point_method(m, rotor, float(w), args.newmark_steps_per_rev)
                            for m in methods if m in POINT_METHODS}
            points.append(p)
            _say(point_line(p, methods))
        branch: dict[str, Any] = {"problem": path.stem, "variant": name,
                                  "grid": grid.tolist(), "truths": [p["truth"] for p in points]}
        if "continuation" in methods:
            branch["continuation"] = run_continuation(rotor, grid)
            r = branch["continuation"]
            _say(f"    continuation {grid[0]:.1f}-{grid[-1]:.1f}: "
                 + ("ok" if r["ok"] else "FAIL") + f", coverage {100 * r['coverage']:.0f}%"
                 + (f", {r['error']}" if r["error"] else f", {r.get('points')} points")
                 + (f" ({r['message']})" if r.get("message") else "")
                 + f", {r['time']:.2f} s")
        if "sweep" in methods:
            branch["sweep"] = run_sweep(rotor, grid)
            r = branch["sweep"]
            _say("    sweep: " + ("ok" if r["ok"] else f"FAIL {r['error']}")
                 + f", {r['time']:.2f} s")
        _say(f"    transient: {truth_counts(points)}")
        print_table(f"{path.stem} / {name}",
                    [(m, tally(points, [branch], m, args.off_tol)) for m in methods])
        out["points"] += points
        out["branches"].append(branch)
    if args.json:
        write_json(args.json, out)


def write_json(path: str, out: dict[str, Any]) -> None:
    def default(o: Any) -> Any:
        if isinstance(o, np.generic):
            return o.item()
        if isinstance(o, np.ndarray):
            return o.tolist()
        return str(o)

    Path(path).write_text(json.dumps(out, indent=1, default=default))


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--quick", action="store_true",
                    help=f"3 speeds, {' and '.join(QUICK_PROBLEMS)}, no variants")
    ap.add_argument("--problems", help="comma-separated problem names (file stems)")
    ap.add_argument("--methods", default=",".join(METHODS),
                    help=f"comma-separated subset of {','.join(METHODS)}")
    ap.add_argument("--speeds", type=int, help="speeds per grid (default 10, --quick 3)")
    ap.add_argument("--no-variants", action="store_true", help="base problems only")
    ap.add_argument("--variants", help="comma-separated variants to run (base, me x0.3, "
                    "me x3, me x10, aligned; default all)")
    ap.add_argument("--max-revolutions", type=int, default=300,
                    help="cap of the ground-truth transient, revolutions")
    ap.add_argument("--truth-budget", type=float,
                    help="wall-time cap of one ground-truth transient, s (default 120, "
                         "--quick 30)")
    ap.add_argument("--call-timeout", type=float, default=300.0,
                    help="interrupt an analysis call after this many s and count it failed "
                         "(0: no limit)")
    ap.add_argument("--steps-per-rev", type=int, default=STEPS_PER_REV,
                    help="ground-truth Newmark steps per revolution (at least 200)")
    ap.add_argument("--newmark-steps-per-rev", type=int, default=100,
                    help="steps per revolution of the default Newmark run")
    ap.add_argument("--off-tol", type=float, default=1e-2,
                    help="a converged 1X further than this from the transient counts as off")
    ap.add_argument("--baseline-ms", type=float, default=BASELINE_MS,
                    help="reference wall time of the paper example's periodic orbit, ms")
    ap.add_argument("--baseline-cpu-ms", type=float, default=BASELINE_CPU_MS,
                    help="reference CPU time of the same, ms")
    ap.add_argument("--json", help="write the per-point records to this file")
    args = ap.parse_args()
    methods = [m.strip() for m in args.methods.split(",") if m.strip()]
    bad = [m for m in methods if m not in METHODS]
    if bad:
        ap.error(f"unknown methods {bad}; choose from {','.join(METHODS)}")
    if args.steps_per_rev < STEPS_PER_REV:
        ap.error(f"--steps-per-rev must be at least {STEPS_PER_REV} (the ground truth is fine)")
    names = args.problems.split(",") if args.problems else None
    if args.quick:
        names = names or list(QUICK_PROBLEMS)
        args.no_variants = True
    args.speeds = args.speeds or (3 if args.quick else 10)
    args.truth_budget = args.truth_budget or (30.0 if args.quick else 120.0)
    logging.getLogger("rotorcas").setLevel(logging.ERROR)  # the records hold the messages
    CALL_TIMEOUT[0] = args.call_timeout

    t_start = time.perf_counter()
    with threadpool_limits(limits=1):
        _say(f"rotorcas {rc.__version__} from {where_rotorcas()}; python {sys.version.split()[0]}")
        paths, skipped = select_problems(names)
        for s in skipped:
            _say(f"skipped {s}")
        out: dict[str, Any] = {"options": vars(args), "methods": methods,
                               "rotorcas": where_rotorcas(), "skipped": skipped,
                               "problems": {}, "points": [], "branches": []}
        out["paper"] = paper_cost(args.baseline_ms, args.baseline_cpu_ms)
        for path in paths:
            run_problem(path, args, methods, out)
        _say("\nsummary over every problem and variant")
        _say(f"  transient: {truth_counts(out['points'])}")
        print_table("all", [(m, tally(out["points"], out["branches"], m, args.off_tol))
                            for m in methods])
        print_matrix(out, methods, args.off_tol)
        _say("  " + paper_line(out["paper"]))
        out["wall_s"] = time.perf_counter() - t_start
        _say(f"  wall time {out['wall_s']:.0f} s")
        if args.json:
            write_json(args.json, out)


if __name__ == "__main__":
    main()
