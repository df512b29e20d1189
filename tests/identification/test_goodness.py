"""Goodness of fit of rc.identify: the chi-square of the normalised residuals, its degrees
of freedom and p-value, the misfit flag and warning, and what the standard errors say.

References: the chi-square distribution (its quantiles for consistent data, its survival
function in closed form for an even number of degrees of freedom) and data made with
another rotor than the one fitted, which no choice of the unknowns can explain."""

from __future__ import annotations

import dataclasses
import logging
import math

import numpy as np
import pytest
from scipy.stats import chi2 as chi2_dist

import rotorcas as rc
from rotorcas.analyses.identify import echo

BEARING_X, DISK_X = 0.2205, 0.4745
SPEEDS = [400.0, 500.0, 600.0]
PROBES = [(BEARING_X, 0.0), (DISK_X, 0.0)]
Y_PLANE = ("parallel_y", "angular_z")
LOGGER = "rotorcas.identification.solve"


def _sf_even(x: float, dof: int) -> float:
    """chi2 survival function for even dof = 2k: exp(-x/2) sum_{i<k} (x/2)^i / i!."""
    k, h = dof // 2, x / 2
    return math.exp(-h) * sum(h**i / math.factorial(i) for i in range(k))


def _misfits(caplog) -> list[logging.LogRecord]:
    return [r for r in caplog.records if r.name == LOGGER and r.levelno == logging.WARNING]


@pytest.fixture(scope="module")
def consistent(paper_rotor):
    """The paper's rotor measured and fitted: 2 probes x 3 speeds x (static + 3 harmonics),
    2 % Gaussian noise of known sigma: 42 residuals, 4 unknowns, 38 dof."""
    data = rc.synthetic_measurements(paper_rotor, SPEEDS, PROBES, noise=0.02, seed=11)
    return rc.identify(paper_rotor, data, offsets=Y_PLANE)


def test_consistent_data_chi2_within_its_distribution(consistent, caplog):
    fit = consistent
    assert fit.dof == 42 - 4 and fit.dof >= 20
    # a fixed seed: chi2 must lie between the 0.1 % and 99.9 % quantiles of chi2(dof)
    lo, hi = chi2_dist.ppf([1e-3, 1 - 1e-3], fit.dof)
    assert lo < fit.chi2 < hi, (fit.chi2, lo, hi)
    assert lo / fit.dof < fit.reduced_chi2 < hi / fit.dof
    assert fit.fit_ok is True and fit.p_value >= 1e-3
    s = fit.summary()
    assert s["fit_ok"] is True and s["misfit_p"] == 1e-3 and "consistent" in s["goodness_of_fit"]
    assert "assume the model is right" in s["standard_errors_note"]
    assert "understate" not in s["standard_errors_note"]
    # no misfit: the inflated errors are the model-right ones (the factor never shrinks them)
    np.testing.assert_array_equal(fit.inflated_standard_errors, fit.standard_errors)
    assert "MISFIT" not in repr(fit)


def test_p_value_is_the_chi2_survival_function(consistent):
    fit = consistent
    np.testing.assert_allclose(fit.p_value, _sf_even(fit.chi2, fit.dof), rtol=1e-10)


def test_noise_free_self_consistent_data_have_zero_chi2(paper_rotor, caplog):
    """Exact data (sigma a 1e-3 relative weight): only the forward model's round-off is
    left, 1e-7 sigma per residual, so chi2 ~ 1e-13; a real error of the model would give
    chi2 of the order of the data's 1e6 (sigma = 1e-3 of the values)."""
    data = rc.synthetic_measurements(paper_rotor, SPEEDS, PROBES)
    fit = rc.identify(paper_rotor, data, offsets=Y_PLANE)
    assert fit.chi2 < 1e-8
    assert fit.p_value == pytest.approx(1.0, abs=1e-12) and fit.fit_ok is True
    assert not _misfits(caplog)


def _other_clearance(rotor: rc.Rotor) -> rc.Rotor:
    from rotorcas.model.rotor import BearingSpec

    (spec,) = rotor.bearings
    new = dataclasses.replace(rotor)
    new.bearing_specs = (BearingSpec(spec.x, dataclasses.replace(spec.model,
                                                                 clearance=40e-6)),)
    return new


def _other_unbalance_station(rotor: rc.Rotor) -> rc.Rotor:
    new = dataclasses.replace(rotor)
    new.unbalances = ()
    new.unbalance(0.3475, 1.25e-4, phase=0.0)
    return new


@pytest.mark.parametrize("other", [_other_clearance, _other_unbalance_station],
                         ids=["clearance 40 um", "unbalance at 0.3475 m"])
def test_another_rotors_data_are_flagged_as_a_misfit(paper_rotor, caplog, other):
    """Measured on a rotor with a 40 um clearance (or its unbalance on the shaft, not the
    disk) and fitted with the paper's: the iteration converges and every unknown is
    identifiable, yet chi2 is ~40-160 times its dof; that is a warning and a flag."""
    data = rc.synthetic_measurements(other(paper_rotor), SPEEDS, PROBES, noise=0.02, seed=11)
    with caplog.at_level(logging.WARNING, logger=LOGGER):
        fit = rc.identify(paper_rotor, data, offsets=Y_PLANE)
    assert fit.status == "gauss-newton: converged" and fit.identifiability.identifiable
    assert fit.dof == 38
    # far beyond the 99.9 % quantile (70.7): p underflows towards 0
    assert fit.chi2 > 10 * chi2_dist.ppf(1 - 1e-3, fit.dof)
    assert fit.p_value < 1e-100 and fit.fit_ok is False
    (warning,) = _misfits(caplog)
    assert "MISFIT" in warning.getMessage() and "38 degrees of freedom" in warning.getMessage()
    s = fit.summary()
    assert s["fit_ok"] is False and "MISFIT" in s["goodness_of_fit"]
    assert "assume the model is right" in s["standard_errors_note"]
    assert "understate" in s["standard_errors_note"]
    factor = math.sqrt(fit.chi2 / fit.dof)
    np.testing.assert_allclose(fit.inflated_standard_errors, factor * fit.standard_errors,
                               rtol=1e-12)
    np.testing.assert_allclose([u["standard_error_misfit_inflated"] for u in s["unknowns"]],
                               factor * fit.standard_errors, rtol=1e-12)
    assert "MISFIT" in repr(fit)
    lines = echo(fit, s)
    assert "MISFIT" in lines[1] and "understate" in lines[2]
    assert all("misfit-inflated +-" in line for line in lines[3:])


def test_the_threshold_is_an_option(paper_rotor, caplog):
    """chi2 ~ 1500 on 38 dof has p ~ 1e-290: flagged at the default 1e-3, accepted when
    the caller sets the threshold below it."""
    data = rc.synthetic_measurements(_other_clearance(paper_rotor), SPEEDS, PROBES,
                                     noise=0.02, seed=11)
    with caplog.at_level(logging.WARNING, logger=LOGGER):
        fit = rc.identify(paper_rotor, data, offsets=Y_PLANE, misfit_p=1e-300)
    assert fit.p_value > 1e-300 and fit.fit_ok is True and fit.misfit_p == 1e-300
    assert not _misfits(caplog)


def test_no_degree_of_freedom_cannot_be_judged(paper_rotor):
    """One 1X reading (two residuals), two unbalance components: dof = 0, no p-value,
    no verdict."""
    data = rc.synthetic_measurements(paper_rotor, [500.0], [(DISK_X, 0.0)], harmonics=(1,),
                                     static=False)
    fit = rc.identify(paper_rotor, data, unknowns=("unbalance",))
    assert fit.dof == 0 and np.isnan(fit.p_value) and fit.fit_ok is None
    assert fit.summary()["p_value"] is None and "cannot be judged" in fit.goodness
    np.testing.assert_array_equal(fit.inflated_standard_errors, fit.standard_errors)
