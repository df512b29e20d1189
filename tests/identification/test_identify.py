"""rc.identify: exact recovery, calibrated error bars, identifiability, failures, results."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest

import rotorcas as rc
from rotorcas.identification import read_measurements, run_identify

PROBLEMS = Path(__file__).resolve().parents[2] / "problems"
BEARING_X, DISK_X = 0.2205, 0.4745
LINE_TRUTH = np.array([2e-4, -1e-4, 5e-4, -5e-4, 1e-4, 5e-5, -1e-3, 1e-3,
                       8e-5 * np.cos(0.7), 8e-5 * np.sin(0.7)])  # as the line_rotor fixture

SPEEDS = [400.0, 500.0, 600.0]
PAPER_TRUTH = np.array([1e-3, 0.0, 1.25e-4, 0.0])  # parallel_y, angular_z, unbalance c, s
Y_PLANE = ("parallel_y", "angular_z")


def test_noise_free_recovery_two_couplings(line_rotor):
    """Eight offsets (parallel and angular, both planes, two couplings) and an unbalance
    recovered to 1e-6 relative from exact data, starting from zero."""
    probes = [(x, a) for x in (0.08, 0.28, 0.4, 0.64, 0.84) for a in (0.0, 0.5 * np.pi)]
    data = rc.synthetic_measurements(line_rotor, [300.0, 400.0, 500.0], probes,
                                     harmonics_used=16)
    fit = rc.identify(line_rotor, data, harmonics=16)
    assert fit.identifiability.identifiable
    assert len(repr(fit)) < 600 and "(4 more)" in repr(fit)
    assert fit.names[:4] == ("parallel_y@0.04", "parallel_z@0.04", "angular_y@0.04",
                             "angular_z@0.04")
    np.testing.assert_allclose(fit.estimates, LINE_TRUTH, rtol=1e-6)
    (unb,) = fit.unbalance
    np.testing.assert_allclose([unb["me_kg_m"], unb["phase_rad"]], [8e-5, 0.7], rtol=1e-6)
    assert fit.constraint_violation < 1e-9
    assert np.abs(fit.residuals).max() < 1e-3


def test_noisy_estimate_within_three_standard_errors(paper_rotor):
    """The paper's example, 2 probes at 3 speeds, 2 % noise: each estimate within 3
    standard errors, and chi2 consistent with its degrees of freedom."""
    data = rc.synthetic_measurements(paper_rotor, SPEEDS, [(BEARING_X, 0.0), (DISK_X, 0.0)],
                                     noise=0.02, seed=11)
    fit = rc.identify(paper_rotor, data, offsets=Y_PLANE)
    assert fit.identifiability.identifiable
    assert np.all(np.abs(fit.estimates - PAPER_TRUTH) <= 3 * fit.standard_errors)
    # chi2 with dof degrees of freedom: mean dof, sd sqrt(2 dof)
    assert abs(fit.chi2 - fit.dof) < 4 * np.sqrt(2 * fit.dof)
    assert np.all(np.abs(np.diag(fit.correlation) - 1) < 1e-12)


def test_standard_errors_are_calibrated(paper_rotor):
    """Monte Carlo over 30 noise draws: the 1-sigma intervals cover the truth 50-85 % of
    the time (68 % expected).  Two speeds and a start at the truth keep it cheap."""
    probes = [(BEARING_X, 0.0), (DISK_X, 0.0)]
    hits = []
    for seed in range(30):
        data = rc.synthetic_measurements(paper_rotor, [450.0, 550.0], probes, noise=0.02,
                                         seed=seed)
        fit = rc.identify(paper_rotor, data, offsets=Y_PLANE, start=PAPER_TRUTH)
        hits.append(np.abs(fit.estimates - PAPER_TRUTH) <= fit.standard_errors)
    coverage = float(np.mean(hits))
    assert 0.5 <= coverage <= 0.85, coverage


def test_layout_that_cannot_separate_is_reported(paper_rotor):
    """Probes at the bearing only see the journal force mu_b b of the offsets: parallel
    and angular offsets of each plane cannot be separated; that is reported and the
    inseparable unknowns get no number."""
    data = rc.synthetic_measurements(paper_rotor, SPEEDS, [(BEARING_X, 0.0),
                                                           (BEARING_X, 0.5 * np.pi)])
    fit = rc.identify(paper_rotor, data)
    ident = fit.identifiability
    assert not ident.identifiable
    assert ident.rank == 4 and len(ident.combinations) == 2
    assert set(ident.not_identifiable) == {"parallel_y@0.03", "parallel_z@0.03",
                                           "angular_y@0.03", "angular_z@0.03"}
    bad = [fit.names.index(n) for n in ident.not_identifiable]
    assert np.all(np.isnan(fit.estimates[bad])) and np.all(np.isnan(fit.standard_errors[bad]))
    # the unbalance is still determined, and exactly
    np.testing.assert_allclose(fit.unbalance[0]["me_kg_m"], 1.25e-4, rtol=1e-6)
    # each null direction pairs the parallel offset with the angular one of its plane
    joined = " ".join(ident.combinations)
    assert "parallel_y@0.03" in joined and "angular_z@0.03" in joined
    assert fit.summary()["identifiable"] is False


def test_simultaneous_ipopt_agrees_with_nested(paper_rotor):
    data = rc.synthetic_measurements(paper_rotor, [500.0], [(BEARING_X, 0.0), (DISK_X, 0.0)],
                                     noise=0.02, seed=5)
    nested = rc.identify(paper_rotor, data, offsets=Y_PLANE)
    sim = rc.identify(paper_rotor, data, offsets=Y_PLANE, approach="simultaneous")
    assert sim.status.startswith("ipopt: ")
    # the same minimum, to a small fraction of the error bars
    assert np.all(np.abs(sim.estimates - nested.estimates) <= 1e-6 * nested.standard_errors)
    # the old name of the default still works, and says so
    with pytest.warns(DeprecationWarning, match="nested"):
        old = rc.identify(paper_rotor, data, offsets=Y_PLANE, approach="reduced")
    np.testing.assert_array_equal(old.estimates, nested.estimates)


def test_viscosity_factor_recovered(paper_rotor):
    from rotorcas.identification.unknowns import apply, build_unknowns

    unk = build_unknowns(paper_rotor, ("unbalance", "viscosity"), None, None, None)
    truth = np.array([1e-4, -5e-5, 1.3])
    rotor = apply(paper_rotor, unk, truth)
    data = rc.synthetic_measurements(rotor, SPEEDS, [(BEARING_X, 0.0), (BEARING_X, 1.5)],
                                     harmonics_used=12)
    fit = rc.identify(paper_rotor, data, unknowns=("unbalance", "viscosity"), harmonics=12)
    np.testing.assert_allclose(fit.estimates, truth, rtol=1e-6)


def test_starts_and_failures(paper_rotor):
    data = rc.synthetic_measurements(paper_rotor, [500.0], [(BEARING_X, 0.0), (DISK_X, 0.0)],
                                     noise=0.02, seed=1)
    fit = rc.identify(paper_rotor, data, offsets=Y_PLANE, starts=3, seed=2)
    assert len(fit.runs) == 3
    assert fit.chi2 <= min(r["objective"] for r in fit.runs if r["objective"] is not None)
    # a bound that excludes the truth (1 mm) holds the estimate on it
    held = rc.identify(paper_rotor, data, offsets=Y_PLANE, bounds={"parallel_y": (0, 5e-4)})
    assert held.value("parallel_y@0.03") == 5e-4
    assert held.at_bounds == ("parallel_y@0.03",) and not fit.at_bounds
    with pytest.raises(rc.ConvergenceError) as err:
        rc.identify(paper_rotor, data, offsets=Y_PLANE, max_iter=1)
    assert "max_iter" in str(err.value.status)
    with pytest.raises(rc.ConvergenceError) as err:
        rc.identify(paper_rotor, data, offsets=Y_PLANE, approach="simultaneous",
                    ipopt={"max_iter": 1})
    assert "Maximum_Iterations_Exceeded" in str(err.value.status)


@pytest.mark.parametrize(("kwargs", "match"), [
    ({"unknowns": ("wear",)}, "wear"),
    ({"couplings": [0.5]}, "no coupling at x=0.5"),
    ({"stations": [0.3]}, "station x=0.3"),
    ({"bounds": {"tilt": (0, 1)}}, "tilt"),
    ({"bounds": {"parallel": (1, 0)}}, "lower < upper"),
    ({"offsets": ("axial",)}, "axial"),
    ({"start": {"parallel_y@0.03": 1.0}}, "outside its bounds"),
    ({"approach": "shooting"}, "shooting"),
    ({"misfit_p": 1.0}, r"misfit_p=1\.0 must be in \(0, 1\)"),
    ({"harmonics": 0}, "harmonics=0 must be an integer >= 1"),
])
def test_bad_input(paper_rotor, kwargs, match):
    data = rc.Measurements.from_rows([(500.0, BEARING_X, 0.0, "static", 0, 1e-5, 0.0, 1e-7)])
    with pytest.raises(rc.ModelError, match=match):
        rc.identify(paper_rotor, data, **kwargs)


def test_measurements_csv_round_trip_and_errors(paper_rotor, tmp_path):
    data = rc.synthetic_measurements(paper_rotor, [500.0], [(BEARING_X, 0.25)], noise=0.01,
                                     seed=3)
    path = data.to_csv(tmp_path / "m.csv")
    back = read_measurements(path)
    assert back.quantity == data.quantity
    for name in ("speed", "x", "angle", "value", "phase", "sigma"):
        np.testing.assert_allclose(getattr(back, name), getattr(data, name), rtol=1e-9)
    assert rc.identify.read_measurements is read_measurements
    # short column names are accepted
    text = path.read_text().splitlines()
    text[0] = "speed,x,angle,quantity,harmonic,value,phase,sigma"
    (tmp_path / "short.csv").write_text("\n".join(text))
    assert len(read_measurements(tmp_path / "short.csv")) == len(data)
    (tmp_path / "bad.csv").write_text("speed,x,angle,quantity,harmonic,value,phase\n")
    with pytest.raises(rc.ModelError, match="sigma"):
        read_measurements(tmp_path / "bad.csv")
    (tmp_path / "bad2.csv").write_text(text[0] + "\n500,0.2205,0,orbit,1,1e-6,0,1e-8\n")
    with pytest.raises(rc.ModelError, match="orbit"):
        read_measurements(tmp_path / "bad2.csv")
    with pytest.raises(rc.ModelError, match="sigma"):
        rc.Measurements.from_rows([(500.0, 0.2, 0.0, "static", 0, 1e-5, 0.0, 0.0)])


def test_result_contract_and_run_identify(paper_rotor, tmp_path):
    data = rc.synthetic_measurements(paper_rotor, [450.0, 550.0],
                                     [(BEARING_X, 0.0), (DISK_X, 0.0)], noise=0.02, seed=4)
    csv_path = data.to_csv(tmp_path / "measurements.csv")
    fit = run_identify(PROBLEMS / "sarkar2010.toml", csv_path, tmp_path / "out",
                       offsets=list(Y_PLANE), bounds={"parallel": [-2e-3, 2e-3]})
    assert repr(fit).startswith("Identification(4 unknowns, rank 4")
    assert len(repr(fit)) < 600
    summary = json.loads(json.dumps(fit.summary()))
    assert summary["unknowns"][0]["name"] == "parallel_y@0.03"
    assert summary["fisher_rank"] == 4 and summary["measurements"] == len(data)
    files = sorted(p.name for p in (tmp_path / "out").iterdir())
    assert files == ["identification.csv", "identification_residuals.csv",
                     "identification_spectra.png", "identification_static.png",
                     "identification_summary.json"]
    rows = (tmp_path / "out" / "identification.csv").read_text().splitlines()
    assert rows[0].startswith("name,unit,estimate,standard_error,corr_parallel_y@0.03")
    est = float(rows[1].split(",")[2])
    np.testing.assert_allclose(est, fit.estimates[0], rtol=1e-9)
    res = (tmp_path / "out" / "identification_residuals.csv").read_text().splitlines()
    assert len(res) == len(data) + 1 and "fitted_value_m" in res[0]
    # written like every other CSV: LF line ends (the csv module's default was CRLF) and
    # atomically, so an interrupt mid-write leaves nothing under the final name
    assert b"\r" not in (tmp_path / "out" / "identification_residuals.csv").read_bytes()
    assert b"\r" not in (tmp_path / "out" / "identification.csv").read_bytes()

    class Interrupted(Exception):
        pass

    def boom(*a, **k):
        raise Interrupted

    import rotorcas.results as results_mod
    target = tmp_path / "interrupted" / "identification.csv"
    orig = results_mod.csv_cell
    results_mod.csv_cell = boom
    try:
        with pytest.raises(Interrupted):
            fit.to_csv(target)
    finally:
        results_mod.csv_cell = orig
    assert not target.exists() and list(target.parent.iterdir()) == []
    figs = fit.plot()
    assert set(figs) == {"spectra", "static"}
    with pytest.raises(rc.ModelError, match="unknown_option"):
        run_identify(paper_rotor, csv_path, None, unknown_option=1)
    try:
        import pandas  # noqa: F401
    except ImportError:
        with pytest.raises(ImportError, match="pandas"):
            fit.to_dataframe()
    else:
        assert list(fit.to_dataframe()["name"]) == list(fit.names)


def test_gauss_newton_finish_goes_past_the_cost_round_off():
    """Near the minimum the cost's round-off hides the decrease of a 1e-5-standard-error
    step; the polish must still finish by Gauss-Newton steps (a residual problem whose GN
    iteration converges linearly), not stop at the first step below step_tol."""
    from rotorcas.identification.nested import gauss_newton_finish, gauss_newton_step

    def residual(th):
        r = np.array([th[0] - 1.0 + 0.3 * th[1] ** 2, th[1] - 2.0, 0.4 * th[0] * th[1] - 0.5])
        J = np.array([[1.0, 0.6 * th[1]], [0.0, 1.0], [0.4 * th[1], 0.4 * th[0]]])
        return r, J

    def evaluate(th, st):
        r, J = residual(th)
        return st, r, J

    lo, hi, scale = np.full(2, -10.0), np.full(2, 10.0), np.ones(2)
    th = np.array([-0.2, 2.0])
    for _ in range(60):  # the minimum, to round-off
        r, J = residual(th)
        th = th + gauss_newton_step(J, r, th, lo, hi)[0]
    start = th + np.array([3e-5, -2e-5])
    r, J = residual(start)
    assert gauss_newton_step(J, r, start, lo, hi)[1] > 1e-5
    th_f, _, r_f, J_f, steps, status = gauss_newton_finish(evaluate, start, [], r, J, lo, hi,
                                                           scale, 1e-6)
    assert status == "converged" and steps >= 2
    assert gauss_newton_step(J_f, r_f, th_f, lo, hi)[1] <= 1e-8
    np.testing.assert_allclose(th_f, th, rtol=0, atol=1e-8)  # standard errors are O(1) here
