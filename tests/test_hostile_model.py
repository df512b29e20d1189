"""Nonsense refused with the station and the fix; incomplete continuations reported; plain
numbers in messages (issue 16 items 4-6)."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest

import rotorcas as rc
from rotorcas.cli import main

PROBLEMS = Path(__file__).resolve().parents[1] / "problems"


def line() -> rc.Rotor:
    rotor = rc.Rotor()
    rotor.shaft(np.linspace(0.0, 0.6, 7), diameter=0.02)
    return rotor


BRG = rc.ShortBearing("cylindrical", length=0.01, diameter=0.02, clearance=30e-6,
                      viscosity=0.03)


@pytest.mark.parametrize("calls, match", [
    ([lambda r: r.support(0.0, "pinned"), lambda r: r.bearing(0.0, BRG)],
     r"bearing at x=0 m: a rigid support and an oil-film bearing at the same station.*remove"),
    ([lambda r: r.bearing(0.3, BRG), lambda r: r.support(0.3, "clamped")],
     r"support at x=0.3 m: a rigid support and an oil-film bearing"),
    ([lambda r: r.support(0.0, "pinned"), lambda r: r.support(0.0, "clamped")],
     r"support at x=0 m: there is already a support at this station; give one support"),
    ([lambda r: r.spring(0.2, kyy=1e7), lambda r: r.spring(0.2, kzz=1e7)],
     r"spring at x=0.2 m: there is already a spring.*combine the coefficients"),
    ([lambda r: r.support(0.6, "clamped"), lambda r: r.spring(0.6, k_rot=1e3)],
     r"spring at x=0.6 m: the clamped support there fixes the translations and rotations"),
    ([lambda r: r.spring(0.6, kyy=1e7), lambda r: r.support(0.6, "pinned")],
     r"spring at x=0.6 m: the pinned support there fixes the translations.*k_rot, c_rot only"),
    ([lambda r: r.disk(0.3, 1.0, 0.0, 0.0), lambda r: r.disk(0.3, 2.0, 0.0, 0.0)],
     r"disk at x=0.3 m: there is already a disk.*combine them"),
    ([lambda r: r.point_mass(0.3, 1.0), lambda r: r.point_mass(0.3, 2.0)],
     r"point_mass at x=0.3 m: there is already"),
    ([lambda r: r.bearing(0.3, BRG), lambda r: r.bearing(0.3, BRG)],
     r"bearing at x=0.3 m: there is already a bearing"),
    ([lambda r: r.shaft([0.5, 0.8], diameter=0.03)],
     r"shaft 0.5-0.8 m overlaps the shaft 0-0.6 m given before"),
    ([lambda r: r.shaft(np.linspace(0.0, 0.6, 7), diameter=0.02)],
     r"shaft 0-0.6 m overlaps"),
])
def test_conflicting_components_are_refused(calls, match):
    rotor = line()
    for call in calls[:-1]:
        call(rotor)
    with pytest.raises(rc.ModelError, match=match):
        calls[-1](rotor)


def test_compatible_neighbours_are_accepted():
    rotor = line()
    rotor.support(0.0, "pinned")
    rotor.spring(0.0, k_rot=1e3, c_rot=1.0)  # a rotational spring at a pinned support
    rotor.shaft([0.6, 0.9], diameter=0.021)  # a step in diameter at a shared station
    rotor.bearing(0.9, BRG)
    rotor.spring(0.9, kyy=1e6, kzz=1e6)  # a spring in parallel with the film
    rotor.disk(0.3, 1.0, 0.0, 0.0)
    rotor.point_mass(0.3, 0.5)
    rotor.unbalance(0.3, 1e-4)
    rotor.unbalance(0.3, 1e-4, 1.0)  # two unbalances at one station superpose
    assert rotor.model.n_nodes == 8


@pytest.mark.parametrize("call, field", [
    (lambda r: r.shaft([0.6, 0.9], diameter=1e308), "shaft diameter"),
    (lambda r: r.shaft([0.6, 0.9], diameter=1e-300), "shaft diameter"),
    (lambda r: r.shaft([0.6, 1e308], diameter=0.02), "shaft station"),
    (lambda r: r.shaft([0.6, 0.6 + 1e-12], diameter=0.02), "shorter than"),
    (lambda r: r.coupling(0.6, k_shear=1e308, k_rot=1e6), "coupling k_shear"),
    (lambda r: r.coupling(0.6, k_shear=1e9, k_rot=1e-300), "coupling k_rot"),
    (lambda r: r.disk(0.3, mass=1e308, Ip=0.0, Id=0.0), "disk mass"),
    (lambda r: r.disk(0.3, mass=1.0, Ip=1e-300, Id=0.0), "disk Ip"),
    (lambda r: r.point_mass(0.3, mass=1e-300), "point_mass mass"),
    (lambda r: r.spring(0.3, kyy=1e308), "spring kyy"),
    (lambda r: r.spring(0.3, kyz=-1e-300), "spring kyz"),
    (lambda r: r.spring(0.3, czz=1e300), "spring czz"),
    (lambda r: r.unbalance(0.3, me=1e308), "unbalance me"),
    (lambda r: r.damping(alpha=1e308), "damping alpha"),
    (lambda r: r.damping(beta=10.0), "damping beta"),
    (lambda r: r.bearing(0.3, rc.ShortBearing("cylindrical", length=0.01, diameter=0.02,
                                              clearance=1e-10, viscosity=0.03)),
     "bearing clearance"),
    (lambda r: r.bearing(0.3, rc.ShortBearing("cylindrical", length=0.01, diameter=0.02,
                                              clearance=30e-6, viscosity=1e308)),
     "bearing viscosity"),
    (lambda r: setattr(r, "gravity", 1e308), "Rotor.gravity"),
    (lambda r: setattr(r, "material", rc.Material(E=1e-300, rho=7800.0)), "E"),
    (lambda r: setattr(r, "material", rc.Material(E=2e11, rho=1e308)), "rho"),
])
def test_extreme_magnitudes_refused_with_their_range(call, field):
    with pytest.raises(rc.ModelError,
                       match=r"physical range (\|[^|]+\| in )?\[|shorter than") as info:
        call(line())
    assert field in str(info.value)


def test_extreme_misalignment_refused():
    rotor = line()
    rotor.coupling(0.6, k_shear=1e9, k_rot=1e6)
    rotor.shaft([0.64, 0.9], diameter=0.02)
    with pytest.raises(rc.ModelError, match=r"misalign parallel=1e\+308 m .*\|misalign "
                                            r"parallel\| in \[0, 1\] m"):
        rotor.misalign(0.6, parallel=(1e308, 0.0))
    with pytest.raises(rc.ModelError, match="misalign angular"):
        rotor.misalign(0.6, angular=(0.0, 2.0))


def test_legitimate_extremes_are_accepted():
    rotor = line()
    rotor.coupling(0.6, k_shear=1e12, k_rot=1e10)  # a stiff coupling
    rotor.shaft([0.64, 0.9], diameter=0.02)
    soft = rc.Rotor(material=rc.Material(E=2e11, rho=1e-6))  # a massless shaft
    soft.shaft([0.0, 0.3], diameter=0.01)
    soft.spring(0.0, kyy=1e-6, kzz=1e-6)
    assert rotor.model.n_nodes == 7 + 3 + 2 and soft.model.n_nodes == 2


def test_numpy_values_are_written_plainly():
    with pytest.raises(rc.ModelError) as info:
        line().disk(np.float64(0.3), mass=np.float64(-1.0), Ip=0.0, Id=0.0)
    assert "np.float64" not in str(info.value) and "-1.0" in str(info.value)
    with pytest.raises(rc.ModelError) as info:
        line().shaft(np.array([0.0]), diameter=0.02)
    assert "np.float64" not in str(info.value) and "[0.0]" in str(info.value)


def write(tmp_path: Path, base: str, extra: str = "", old: str = "", new: str = "") -> Path:
    text = (PROBLEMS / base).read_text()
    if old:
        assert old in text
        text = text.replace(old, new, 1)
    p = tmp_path / base
    p.write_text(text + extra)
    return p


@pytest.mark.parametrize("base, extra, match", [
    ("jeffcott.toml", '\n[[support]]\nx = 0.5\nkind = "pinned"\n',
     r"\[\[bearing\]\] #2: bearing at x=0.5 m: a rigid support and an oil-film bearing"),
    ("sarkar2010.toml", '\n[[support]]\nx = 0.0\nkind = "pinned"\n',
     r"\[\[support\]\] #3: support at x=0 m: there is already a support"),
    ("sarkar2010.toml", "\n[[shaft]]\nstations = [0.07, 0.2205]\ndiameter = 0.02\n",
     r"\[\[shaft\]\] #3: shaft 0.07-0.2205 m overlaps"),
    ("sarkar2010.toml", "\n[[misalignment]]\nx = 0.03\nparallel = [0.0, 0.0]\n",
     r"\[\[misalignment\]\] #2 key 'x': the coupling at x=0.03 m is misaligned twice"),
    ("jeffcott.toml", "\n[[spring]]\nx = 0.25\nkyy = 1e308\n",
     r"\[\[spring\]\] #1: spring kyy=1e\+308 N/m is outside the physical range"),
])
def test_problem_file_nonsense_exits_2_naming_the_table(tmp_path, capsys, base, extra, match):
    p = write(tmp_path, base, extra)
    for cmd in (["check", str(p)], ["static", str(p), "--out", str(tmp_path / "o"), "--quiet"]):
        assert main(cmd) == 2
        err = capsys.readouterr().err
        assert str(p) in err and "Traceback" not in err
        assert __import__("re").search(match, err), err


@pytest.mark.parametrize("key, value, match", [
    ("clearance", "1e-300", r"\[\[bearing\]\] #1 key 'clearance': bearing clearance=1e-300 m "
                            r"is outside the physical range \[1e-07, 0.1\] m"),
    ("diameter", "1e308", r"\[\[bearing\]\] #1 key 'diameter'"),
])
def test_bearing_magnitudes_name_the_key(tmp_path, capsys, key, value, match):
    old = {"clearance": "clearance = 50e-6", "diameter": "diameter = 0.03\nclearance"}[key]
    new = {"clearance": f"clearance = {value}", "diameter": f"diameter = {value}\nclearance"}[key]
    p = write(tmp_path, "jeffcott.toml", old=old, new=new)
    assert main(["check", str(p)]) == 2
    assert __import__("re").search(match, capsys.readouterr().err)


@pytest.mark.parametrize("table, key, value", [
    ("static", "speed", 1e308), ("simulate", "dt", 1e-300), ("modal", "speed", 2e6),
    ("static", "speed", 1e-300), ("periodic", "speed", 1e-300), ("static", "tol", 1e-300),
    ("simulate", "rtol", 1e-300), ("periodic", "harmonic_tol", 1e-300),
    ("continuation", "max_points", 2**62), ("campbell", "points", 10**7),
])
def test_absurd_analysis_settings_exit_2_at_check(tmp_path, capsys, table, key, value):
    import tomlkit

    doc = tomlkit.parse((PROBLEMS / "sarkar2010.toml").read_text())
    doc.setdefault(table, {"speeds": [100.0, 200.0]})[key] = value
    p = tmp_path / "p.toml"
    p.write_text(tomlkit.dumps(doc))
    assert main(["check", str(p)]) == 2
    err = capsys.readouterr().err
    assert f"[{table}] key '{key}': " in err and "Traceback" not in err, err
    assert any(t in err for t in ("and <= ", "more than the 1e+07", "must be 0 or at least",
                                  "must be >= 1e-15"))


# -- continuation that stops short ---------------------------------------------------------
def test_an_incomplete_continuation_exits_3_saying_how_far_it_got(tmp_path, capsys):
    p = PROBLEMS / "jeffcott.toml"
    out = tmp_path / "o"
    assert main(["continuation", str(p), "--out", str(out), "--max-points", "5"]) == 3
    cap = capsys.readouterr()
    assert "no bifurcation" not in cap.out and "INCOMPLETE" in cap.out
    assert "is incomplete: it stopped at" in cap.err and "after 5 points" in cap.err
    assert "max_points" in cap.err and "allow_partial = true" in cap.err
    s = json.loads((out / "summary.json").read_text())
    sec = s["continuation"]
    assert sec["completed"] is False and sec["points"] == 5 and "stopped at" in sec["incomplete"]
    assert 600.0 < sec["last_speed_rad_s"] < 1000.0
    assert s["run"]["state"] == "failed" and s["run"]["completed"] == []
    assert (out / "continuation.csv").exists()  # what it computed is kept
    # accepted when the user says a partial branch is fine
    assert main(["continuation", str(p), "--out", str(out), "--max-points", "5",
                 "--allow-partial", "--quiet"]) == 0
    s = json.loads((out / "summary.json").read_text())
    assert s["run"]["state"] == "complete" and s["continuation"]["points"] == 5


@pytest.mark.parametrize("flags, key", [
    (["--step", "0"], "step"), (["--step", "-5"], "step"), (["--step", "1e-3"], "step"),
])
def test_a_continuation_step_that_cannot_reach_the_end_exits_2(tmp_path, capsys, flags, key):
    assert main(["continuation", str(PROBLEMS / "jeffcott.toml"), "--out", str(tmp_path / "o"),
                 *flags, "--quiet"]) == 2
    err = capsys.readouterr().err
    assert f"[continuation] (with the command-line flags) key '{key}'" in err, err
    assert not (tmp_path / "o").exists()  # refused before anything ran


def test_a_tiny_step_passes_check_when_partial_is_allowed(tmp_path):
    p = write(tmp_path, "jeffcott.toml", old='[continuation]\n',
              new="[continuation]\nstep = 1e-3\nallow_partial = true\n")
    assert main(["check", str(p)]) == 0
    q = write(tmp_path, "jeffcott.toml", old='[continuation]\n',
              new="[continuation]\nstep = 1e-3\n")
    assert main(["check", str(q)]) == 2


def test_messages_write_numpy_values_plainly():
    from rotorcas.analyses.continuation import ContinuationOptions
    from rotorcas.analyses.simulate import SimulateOptions

    f = np.float64
    rotor = line()
    calls = [
        lambda: rotor.shaft(np.array([0.6, 0.5]), diameter=f(0.02)),
        lambda: rotor.shaft(np.array([0.6, 0.9]), diameter=f(1e308)),
        lambda: rotor.spring(f(0.3), kyy=f(np.nan)),
        lambda: rotor.coupling(f(0.6), k_shear=np.array([1e9, -1.0]), k_rot=f(1e6)),
        lambda: rc.Material(E=f(2e11), rho=f(7800.0), nu=f(0.7)),
        lambda: SimulateOptions(speed=f(500.0), t_end=f(1.0), dt=f(-1.0)),
        lambda: SimulateOptions(speed=f(500.0), t_end=f(1.0), dt=f(1e-3),
                                newton_iterations=f(1.5)),
        lambda: ContinuationOptions(speeds=np.array([5.0, 5.0])),
        lambda: rc.sweep(rotor, [f(-1.0)]),
    ]
    coupled = line()
    coupled.coupling(0.6, k_shear=1e9, k_rot=1e6)
    coupled.shaft([0.64, 0.9], diameter=0.02)
    calls += [lambda: rc.sweep(coupled, [500.0], [f(1e308)]),
              lambda: rc.sweep(coupled, [500.0], [np.array([0.0, 0.0, 0.0, 3.0])])]
    for call in calls:
        with pytest.raises(rc.ModelError) as info:
            call()
        assert "np." not in str(info.value) and "array(" not in str(info.value), info.value


def test_completeness_is_the_branch_flag():
    """The command's incompleteness check uses the Branch's own verdict (complete,
    last_speed), set where the continuation stops, rather than re-deriving it."""
    from types import SimpleNamespace

    from rotorcas.analyses.continuation import ContinuationOptions, incomplete

    opts = ContinuationOptions(speeds=(600.0, 1000.0), max_points=5)

    def br(complete, *w):
        return SimpleNamespace(speeds=np.array(w), complete=complete,
                               last_speed=w[-1] if w else float("nan"), message="")

    assert incomplete(br(True, 600.0, 1000.0), opts) is None
    # a fold can bring the branch back: the flag, not the largest speed, decides
    msg = incomplete(br(False, 600.0, 1000.0, 900.0), opts)
    assert msg is not None and "stopped at 900 rad/s after 3 points" in msg
    assert incomplete(br(False), opts) is not None
    partial = ContinuationOptions(speeds=(600.0, 1000.0), max_points=5, allow_partial=True)
    assert incomplete(br(False, 600.0, 700.0), partial) is None


def test_a_layer_on_the_same_stations_adds_its_section():
    """A sleeve (or ROSS's stacked elements) on exactly the stations of a shaft is accepted:
    its element matrices add to the shaft's, as one annular section of both would give."""
    solid = line()
    layered = line()
    layered.shaft(np.linspace(0.0, 0.6, 7), diameter=0.03, inner_diameter=0.02)
    for r in (solid, layered):
        r.support(0.0, "pinned")
        r.support(0.6, "pinned")
    ms, ml = solid.model, layered.model
    sleeve = rc.Rotor()
    sleeve.shaft(np.linspace(0.0, 0.6, 7), diameter=0.03, inner_diameter=0.02)
    np.testing.assert_allclose(ml.K.toarray(), ms.K.toarray() + sleeve.model.K.toarray(),
                               rtol=1e-12, atol=1e-6)
    np.testing.assert_allclose(ml.M.toarray(), ms.M.toarray() + sleeve.model.M.toarray(),
                               rtol=1e-12, atol=1e-12)
    with pytest.raises(rc.ModelError, match=r"overlaps the shaft 0-0\.6 m given before "
                                            r"with other stations"):
        layered.shaft([0.1, 0.35], diameter=0.04)
