"""The collocation's interval maps by banded solves equal the two dense constructions, and the
collocation solve reaches the same orbit by every route.

:class:`BandedIntervals` solves the shifted dynamic stiffness S(s) = M + s D + s^2 K of the
second-order model; :class:`RadauMonodromy` forms the same matrices by dense solves with the
same S(s), so the two agree to the round-off of those solves (about eps cond S).  The
first-order :class:`IntervalOperators` goes through M^-1 and the inverses of 2n x 2n shifted
matrices: it agrees to about eps cond M.  The forcing terms (phi_g, CRg) exist only in the
first-order construction and the banded one.
"""

import numpy as np
import pytest

import rotorcas as rc
from rotorcas.dynamics import dynamic_system
from rotorcas.periodic import CollocationScheme
from rotorcas.periodic import collocation as col
from rotorcas.periodic.banded_intervals import BandedIntervals
from rotorcas.periodic.collocation import IntervalOperators
from rotorcas.periodic.monodromy import RadauMonodromy

EPS = np.finfo(float).eps


def _rel(a, b):
    return np.abs(a - b).max() / np.abs(b).max()


def _shift_condition(system, period, scheme):
    """Largest 2-norm condition number of S(s) over the scheme's shifts."""
    from rotorcas.periodic.scheme import butcher

    # the eigenvalues of the collocation matrix a (the banded maps' shifts), as LAPACK's
    # eigendecomposition gives them to the scheme
    lam = np.linalg.eig(butcher(scheme.degree, scheme.points)[1])[0]
    h = period / scheme.intervals
    return max(np.linalg.cond(system.M + s * system.D + s * s * system.K) for s in h * lam)


@pytest.mark.parametrize("points", ["radau", "legendre"])
def test_banded_maps_equal_the_first_order_ones(paper_film, points):
    system, period = paper_film, 2 * np.pi / paper_film.speed
    scheme = CollocationScheme(40, 4, points)
    banded = BandedIntervals(system, period, scheme)
    first = IntervalOperators(system, period, scheme)
    # the first-order matrices carry M^-1: their error is about eps cond(M) (8e6 here)
    tol = 100 * EPS * np.linalg.cond(system.M)
    for name in ("Phi_x", "Phi_F", "CP", "CQ", "phi_g", "CRg"):
        assert _rel(getattr(banded, name), getattr(first, name)) < tol, name
    # and the products that the matrix-free solve uses are those of the matrices
    x = np.random.default_rng(1).standard_normal((3, 2 * system.n))
    stages, end = banded.linear(x)
    np.testing.assert_allclose(stages, x @ first.CP.T, rtol=0, atol=tol * np.abs(stages).max())
    np.testing.assert_allclose(end, x @ first.Phi_x.T, rtol=0, atol=tol * np.abs(end).max())


def test_banded_maps_equal_the_dense_second_order_ones(train_rotor):
    # the benchmark machine: 408 coordinates on a band of half-width 7
    system = dynamic_system(train_rotor, 300.0, "film")
    period, scheme = 2 * np.pi / 300.0, CollocationScheme(40, 4, "radau")
    banded = BandedIntervals(system, period, scheme)
    dense = RadauMonodromy(system, period, scheme)
    tol = 100 * EPS * _shift_condition(system, period, scheme)
    for name in ("Phi_x", "Phi_F", "CP", "CQ"):
        assert _rel(getattr(banded, name), getattr(dense, name)) < tol, name


def test_banded_maps_need_journals_that_are_coordinates(paper_film, monkeypatch):
    monkeypatch.setattr(type(paper_film), "journal_columns", property(lambda self: None))
    with pytest.raises(ValueError, match="journals that are coordinates"):
        BandedIntervals(paper_film, 0.01, CollocationScheme())


def test_every_collocation_route_reaches_the_same_orbit(paper_rotor, monkeypatch):
    # joint Newton from the Fourier orbit (the default), the nested scheme (interval
    # equations solved at every step), and the banded maps with the matrix-free cyclic step:
    # each converges to tol 1e-10 of the orbit, so they agree to that times the conditioning
    # of the cyclic system (1 / min |1 - mu|, about 20 here)
    journal = 0.2205
    joint = rc.periodic_orbit(paper_rotor, speed=645.0, method="collocation", floquet=False)
    assert joint.info["start"] == "fourier orbit"
    monkeypatch.setattr(col, "JOINT_ITERATIONS", 0)
    nested = rc.periodic_orbit(paper_rotor, speed=645.0, method="collocation", floquet=False)
    monkeypatch.setattr(col, "MATRIX_FREE_ABOVE", 0)
    banded = rc.periodic_orbit(paper_rotor, speed=645.0, method="collocation", floquet=False)
    a = joint.harmonics(journal, n=3).amplitude
    for other in (nested, banded):
        np.testing.assert_allclose(other.harmonics(journal, n=3).amplitude, a, rtol=0,
                                   atol=1e-8 * a.max())


def test_the_joint_newton_takes_one_film_evaluation_per_iteration(paper_rotor, monkeypatch):
    # from the Fourier orbit the collocation differs by its discretisation error only: one
    # Newton step, so two film evaluations, the check of the converged iterate with the
    # forces alone (the nested scheme needs at least four with their Jacobians)
    calls = []
    for name in ("forces", "forces_only"):
        real = getattr(col.ForcedIntervals, name)

        def spy(self, Y, real=real, name=name):
            calls.append(name)
            return real(self, Y)

        monkeypatch.setattr(col.ForcedIntervals, name, spy)
    orb = rc.periodic_orbit(paper_rotor, speed=500.0, method="collocation", floquet=False)
    assert orb.info["iterations"] == 2
    assert calls == ["forces", "forces_only"]
