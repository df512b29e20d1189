"""Cost and accuracy of the finite-length film on every bore, against the issue-25 goals.

Part 1, as before: microseconds per call of ``jacobian_function`` (force and its 2x4
Jacobian) for the short bearing, for FiniteBearing with Guembel and Swift-Stieber (Reynolds)
cavitation at their default grids and a few others, and for the B-spline table of the
default Guembel film (TabulatedBearing, 60 x 72), called from Python with floats (CasADi's
call overhead included) and inside a mapped evaluation of 200 points (what a CasADi-built
integrator pays), with the ratio to the short bearing (cylindrical, L/D = 1).

Part 2 (issue 25, item 5): for every bore (cylindrical, pocket, three-lobe, three-lobe-
offset, elliptical, offset-halves, axial-groove fed at 0.1 MPa), L/D = 0.5, and every model
(the "gumbel" default, the previous "gumbel" default, plain 72 x 16, the "reynolds"
default, 144 x 8 with the step faces' pressures as unknowns, extrapolated along x with
144 x 4, its cells graded towards the steps and grooves, the same on uniform cells (the
default before), and on 216 x 8, the edge film, 72 x 8 with 72 x 4, the former default,
48 x 8 (54 x 8 grooved) with the step faces, the same grid cells only, and, cylindrical
bore only, the table of the gumbel
default), at eps =
0.3, 0.6, 0.9: force + Jacobian time per call (the minimum over repeats: the machine is
shared) and the error of the load (magnitude, %) and of the attitude (deg), at the journal
direction -50 deg and the worst of the directions all round the bore (-180 to 165 deg by
15), against the converged
film, and the thousands of instructions of the compiled force + Jacobian (the deterministic
part of the cost, where the time of a shared machine is not):

- Guembel: the plain scheme on 4x and 16x the default grid's cells (twice and four times
  each way, 240 x 24 and 480 x 48; 288 x 24 and 576 x 48 for the grooved bore),
  Richardson-extrapolated, ``(4 F_16x - F_4x) / 3``;
- Swift-Stieber: the same film on 432 x 24, extrapolated along x with 432 x 12 (regular
  order 2 there), and no Richardson step around the bore, where the error is second order
  but irregular (the film's ends fall anywhere among the cells); its difference from the
  same film on 216 x 24 is printed as a check (about three times the reference's own error
  where the order is 2).

The goals side by side: every bore's default within 1 ms for force + Jacobian and within
0.2 % in load and 0.1 deg in attitude; the table within 50 us.  The references take about
ten minutes; they are cached in ``benchmarks/bench_finite_references.json`` (forces, N,
keyed by bore, model, eps and direction) and recomputed with ``--refresh`` (or when the file
is missing or was made for other directions; the Swift-Stieber ones alone when the file
lacks them).  Threads are pinned to one
(threadpoolctl); the timings are the best of 5 repeats (part 1) and of 20 (part 2).

Measured (2-core machine shared with other jobs, issue 25), the worst all round the bore:
the former "gumbel" default (plain 72 x 16) 0.2-0.6 % and 0.03-0.13 deg at -50 deg, worst
0.6-11 % and up to 9 deg (the pocket, with the journal towards it), 250-370 us; the default
now, the extrapolated 120 x 12 with edge nodes (144 x 12 grooved), within 0.08 % and 0.014
deg on every bore but the pocket (0.21 % and 0.11 deg there, the journal towards it),
450-540 us (240 thousand instructions against 156 for the plain 72 x 16); the table 21-23 us
and within 0.003 %.  The "reynolds" films against 432 x 24 (whose difference from 216 x 24
is 0.01-0.04 % on the smooth bores and 0.16-0.19 % next to steps and grooves): the default,
144 x 8 extrapolated along x, 0.04 % / 0.006 deg (cylindrical), 0.12-0.13 % / 0.037 deg
(lobed, elliptical), with graded cells 0.17-0.18 % / 0.06 deg (offset halves, offset lobes)
and, on 180 cells, 0.17 % / 0.03 deg (grooves; 0.21 % on 144), the goal met, and 0.21 % /
0.16 deg (pocket, the journal towards it at eps 0.3), at 670-880 us (the grooved bore's
710-870 us timed again alone: a busy spell read 1.9 ms in one run); on uniform cells (the
default before) the
same on the smooth bores, 0.13 % (offset lobes), 0.44-0.46 % (offset halves, grooves) and
1.06 % / 0.37 deg (pocket, at its dam at eps 0.9), at the same cost; 216 x 8 on uniform
cells 0.014-0.07 % on the smooth bores and 0.18-0.20 % next to steps and grooves at
0.95-1.5 ms; the edge film 72 x 8 0.04 %, 0.77-0.80 % and 1.7-3.6 % at 270-380 us; the
former default 48 x 8 (54 x 8 grooved) with the step faces 0.33 %, 2.3-2.4 % and 3.0-7.4 %
at 150-220 us; the cells-only 48 x 8 the same on the smooth bores and 6.4-9.2 % next to
steps.  Before the full circle (-90 to 90 deg only) the pocket's side was not seen: the
uniform default's worst there read 0.41 % instead of 1.06 %.

Run: ``PYTHONPATH=. python benchmarks/bench_finite.py [--refresh]``
"""

from __future__ import annotations

import json
import sys
from pathlib import Path

import numpy as np
from _timing import per_call_us
from threadpoolctl import threadpool_limits

import rotorcas as rc
from rotorcas.bearings.journal_bearing import KINDS

KW = dict(length=0.020, diameter=0.020, clearance=30e-6, viscosity=0.03)
# the film that meets the goals: 120 x 12 with 60 x 6 extrapolated, the steps' and grooves'
# face pressures as quadrature nodes (144 x 12 for the grooved bore)
ACCURATE = dict(grid=(120, 12), extrapolation="richardson", quadrature="edges")
STATE = (10e-6, -15e-6, 1e-3, -2e-3, 500.0)
N_MAP = 200


def costs() -> None:
    cols = [np.full(N_MAP, v) for v in STATE]
    cases = [("short", rc.ShortBearing("cylindrical", **KW))]
    for grid in [None, (48, 8), (96, 16)]:
        cases.append((f"gumbel {grid or 'default (120, 12) richardson edges'}",
                      rc.FiniteBearing("cylindrical", grid=grid, **KW)))
    cases.append(("gumbel (72, 16), the former default",
                  rc.FiniteBearing("cylindrical", grid=(72, 16), **KW)))
    edge = dict(quadrature="edges", extrapolation="richardson")
    for grid, extra in [(None, {}), ((72, 8), edge), ((48, 8), {"quadrature": "edges"}),
                        ((48, 8), {}), ((72, 16), {})]:
        name = {None: "default (144, 8) x-richardson edges",
                (72, 8): "edge film (72, 8) x-richardson",
                (48, 8): "(48, 8) edges, the former default" if extra
                else "(48, 8) cells only"}.get(grid, str(grid))
        cases.append((f"reynolds {name}", rc.FiniteBearing("cylindrical", grid=grid,
                                                           cavitation="reynolds", **extra,
                                                           **KW)))
    for base in (cases[1][1], cases[4][1]):  # the gumbel default, the former default
        table = rc.bearings.TabulatedBearing(base)
        cases.append((f"tabulated {base.grid} (err {table.interpolation_error():.1e})", table))
    rows = []
    for name, brg in cases:
        fj = brg.jacobian_function
        fjm = fj.map(N_MAP)
        rows.append((name, per_call_us(lambda fj=fj: fj(*STATE)),
                     per_call_us(lambda fjm=fjm: fjm(*cols), number=3) / N_MAP))
    base = rows[0]
    print(f"{'model (cylindrical, L/D = 1)':44s} {'F+J call':>10s} {'ratio':>7s} "
          f"{'F+J mapped':>11s} {'ratio':>7s}   (us per evaluation)")
    for name, call, mapped in rows:
        print(f"{name:44s} {call:10.1f} {call / base[1]:7.1f} {mapped:11.1f} "
              f"{mapped / base[2]:7.1f}")


C = 30e-6
LD = 0.5
EPS = (0.3, 0.6, 0.9)
PSI = -50.0
# all round the bore: the pocket's side (120-165 deg) holds its worst errors
DIRS = tuple(sorted({float(d) for d in range(-180, 180, 15)} | {PSI}))
CACHE = Path(__file__).with_name("bench_finite_references.json")
GOAL_US, GOAL_LOAD, GOAL_DEG, GOAL_TABLE_US = 1000.0, 0.2, 0.1, 50.0


def bearing(kind, **kw):
    extra = {"supply_pressure": 1e5} if kind == "axial-groove" else {}
    return rc.FiniteBearing(kind, length=0.020 * LD, diameter=0.020, clearance=C,
                            viscosity=0.03, **extra, **kw)


def accurate(kind):
    return bearing(kind, **{**ACCURATE, "grid": (144, 12) if kind == "axial-groove"
                            else (120, 12)})


def _state(eps, deg):
    p = np.radians(deg)
    return eps * C * np.cos(p), eps * C * np.sin(p), 0.0, 0.0, 500.0


def _forces(brg, states):
    f = brg.function
    return [f(*s).full().ravel().tolist() for s in states]


def _states():
    return [(e, d) for e in EPS for d in DIRS]


# the Swift-Stieber reference: the edge film on 432 x 24 (9x the default's cells around and
# 3x along x), extrapolated along x with 432 x 12 (regular order 2 there); around the bore
# its error is second order but irregular, so no Richardson step: the same film on 216 x 24
# is printed as a check (where the order is 2 the reference's own error is about a third of
# that difference).  The former reference, 216 x 24, was 0.15-0.19 % off next to the steps
# and grooves, in the direction of the coarser films' errors, which it understated.
SS_REF, SS_CHECK = (432, 24), (216, 24)


def _swift_references(kind, states) -> dict:
    ss = dict(cavitation="reynolds", quadrature="edges", extrapolation="richardson",
              lcp_iterations=150)  # force() raises if 150 do not settle the active set
    return {"reynolds_ref": _forces_checked(bearing(kind, grid=SS_REF, **ss), states),
            "reynolds_check": _forces_checked(bearing(kind, grid=SS_CHECK, **ss), states)}


def _forces_checked(brg, states):
    """As :func:`_forces`, through ``force`` (which checks the active set settled)."""
    return [brg.force(*s).tolist() for s in states]


def references(refresh: bool) -> dict:
    """``{kind: {"gumbel": [...], "reynolds_ref": [...], "reynolds_check": [...]}}``, the
    forces at ``_states()`` (cached; the Swift-Stieber ones computed on their own when the
    cache lacks them)."""
    states = [_state(e, d) for e, d in _states()]
    if CACHE.exists() and not refresh:
        data = json.loads(CACHE.read_text())
        if data.get("states") == [list(s) for s in _states()] and data.get("ld") == LD:
            out = data["forces"]
            if (data.get("reynolds_grids") != [list(SS_REF), list(SS_CHECK)]
                    or any("reynolds_ref" not in out[k] for k in KINDS)):
                for kind in KINDS:
                    out[kind].pop("reynolds", None)
                    out[kind].pop("reynolds_4x", None)
                    out[kind].update(_swift_references(kind, states))
                    print(f"  Swift-Stieber references: {kind} done", file=sys.stderr,
                          flush=True)
                CACHE.write_text(json.dumps({"ld": LD, "states": [list(s) for s in _states()],
                                             "reynolds_grids": [list(SS_REF), list(SS_CHECK)],
                                             "forces": out}, indent=1) + "\n")
            return out
    out = {}
    for kind in KINDS:
        n, m = accurate(kind).grid
        g4 = _forces(bearing(kind, grid=(2 * n, 2 * m), quadrature="edges"), states)
        g16 = _forces(bearing(kind, grid=(4 * n, 4 * m), quadrature="edges"), states)
        out[kind] = {"gumbel": ((4 * np.array(g16) - np.array(g4)) / 3).tolist(),
                     **_swift_references(kind, states)}
        print(f"  references: {kind} done", file=sys.stderr, flush=True)
    CACHE.write_text(json.dumps({"ld": LD, "states": [list(s) for s in _states()],
                                 "reynolds_grids": [list(SS_REF), list(SS_CHECK)],
                                 "forces": out}, indent=1) + "\n")
    return out


def best_us(fn, rounds: int = 4) -> float:
    """Microseconds per call, the best of ``rounds`` x 5 repeats (a shared machine)."""
    return min(per_call_us(fn) for _ in range(rounds))


def _load_att(F, Fr):
    F, Fr = np.asarray(F).ravel(), np.asarray(Fr).ravel()
    load = abs(np.linalg.norm(F) - np.linalg.norm(Fr)) / np.linalg.norm(Fr)
    att = abs(np.degrees(np.arctan2(F[0] * Fr[1] - F[1] * Fr[0], F @ Fr)))
    return 100.0 * load, att


def accuracy(refresh: bool) -> None:
    refs = references(refresh)
    print(f"\nevery bore, L/D = {LD}: force + Jacobian per call and the error against the "
          f"converged film\n(load %, attitude deg; at -50 deg and the worst all round; "
          f"goals: <= {GOAL_US:.0f} us, <= {GOAL_LOAD} %, <= {GOAL_DEG} deg; table <= "
          f"{GOAL_TABLE_US:.0f} us)")
    print(f"{'bore':18s} {'model':42s} {'F+J us':>7s} {'kinstr':>6s} "
          + " ".join(f"{'eps ' + str(e) + ' -50/worst':>27s}" for e in EPS) + "  goal")
    states = _states()
    for kind in KINDS:
        coarse = (54 if kind == "axial-groove" else 48, 8)
        models = [("gumbel default", bearing(kind), "gumbel"),
                  ("gumbel former default", bearing(kind, grid=(72, 16)), "gumbel"),
                  ("reynolds default", bearing(kind, cavitation="reynolds"), "reynolds_ref"),
                  ("reynolds uniform", bearing(kind, grid=(144, 8), cavitation="reynolds",
                                               quadrature="edges", extrapolation="richardson"),
                   "reynolds_ref"),
                  ("reynolds", bearing(kind, grid=(216, 8), cavitation="reynolds",
                                       quadrature="edges", extrapolation="richardson"),
                   "reynolds_ref"),
                  ("reynolds edge film", bearing(kind, grid=(72, 8), cavitation="reynolds",
                                                 quadrature="edges",
                                                 extrapolation="richardson"), "reynolds_ref"),
                  ("reynolds former default", bearing(kind, cavitation="reynolds",
                                                      quadrature="edges", grid=coarse),
                   "reynolds_ref"),
                  ("reynolds cells only", bearing(kind, cavitation="reynolds", grid=coarse),
                   "reynolds_ref")]
        if kind == "cylindrical":
            models.append(("tabulated default",
                           rc.bearings.TabulatedBearing(models[0][1]), "gumbel"))
        for name, brg, ref in models:
            if hasattr(brg, "grid"):
                name = f"{name} {brg.grid}"
            if getattr(brg, "cavitation", "") == "reynolds" and brg.extrapolation != "none":
                name += " x"
            if getattr(brg, "grading", 0.0):
                name += f" graded {brg.grading:g}"
            fj = brg.jacobian_function
            s0 = _state(0.6, PSI)
            us = best_us(lambda fj=fj, s0=s0: fj(*s0))
            cells, worst = [], np.zeros(2)
            for e in EPS:
                errs = {d: _load_att(fj(*_state(e, d))[0].full(),
                                     refs[kind][ref][states.index((e, d))]) for d in DIRS}
                w = np.max(list(errs.values()), axis=0)
                worst = np.maximum(worst, w)
                cells.append(f"{errs[PSI][0]:6.3f}/{errs[PSI][1]:5.3f} {w[0]:6.3f}/{w[1]:5.3f}")
            limit = GOAL_TABLE_US if name.startswith("tabulated") else GOAL_US
            ok = us <= limit and worst[0] <= GOAL_LOAD and worst[1] <= GOAL_DEG
            plain_sx = isinstance(brg, rc.FiniteBearing) and brg.cavitation == "gumbel"
            kinstr = f"{fj.n_instructions() / 1e3:6.0f}" if plain_sx else "     -"
            print(f"{kind:18s} {name:42s} {us:7.0f} {kinstr} "
                  + " ".join(f"{c:>27s}" for c in cells)
                  + ("  met" if ok else "  not met"), flush=True)
        # the Swift-Stieber reference against the film on half its cells each way
        diff = np.max([_load_att(a, b) for a, b in zip(refs[kind]["reynolds_check"],
                                                       refs[kind]["reynolds_ref"], strict=True)],
                      axis=0)
        print(f"{'':18s} (reynolds reference {SS_REF} against {SS_CHECK}: up to "
              f"{diff[0]:.3f} % and {diff[1]:.3f} deg)")


if __name__ == "__main__":
    with threadpool_limits(limits=1):
        costs()
        accuracy("--refresh" in sys.argv[1:])
