"""Newmark with a banded factorisation reused across steps against the compiled dense steps.

Both take the same average-acceleration steps with the same Newton loop on the journal
unknowns; only the linear algebra of the rotor differs (banded LU and sparse products
against dense precomputed operators), so the trajectories agree to round-off (1e-9 relative
asked, on the paper's example and on the 408-coordinate benchmark machine).
"""

from pathlib import Path

import numpy as np
import pytest

import rotorcas as rc
import rotorcas.dynamics.transient as transient
from rotorcas.dynamics import dynamic_system, integrate
from rotorcas.dynamics.newmark import use_banded

PROBLEMS = Path(__file__).resolve().parents[2] / "problems"


@pytest.mark.parametrize("name, speed, nonlinearity", [
    ("sarkar2010", 500.0, "film"), ("sarkar2010", 500.0, "quadratic"),
    ("industrial_train", 400.0, "film")])
def test_banded_newmark_matches_the_compiled_steps(monkeypatch, name, speed, nonlinearity):
    rotor = rc.load_problem(PROBLEMS / f"{name}.toml").rotor
    system = dynamic_system(rotor, speed, nonlinearity)
    sims = {}
    for banded in (False, True):
        monkeypatch.setattr(transient, "use_banded", lambda s, b=banded: b)
        sims[banded] = integrate(system, 400 * 5e-5, 5e-5, chunk=150)
    a, b = sims[False], sims[True]
    assert (a.stats["newmark"], b.stats["newmark"]) == ("compiled", "banded")
    for x, y in ((a.q, b.q), (a.qdot, b.qdot)):
        np.testing.assert_allclose(y, x, rtol=0, atol=1e-9 * np.abs(x).max())
    np.testing.assert_array_equal(a.newton_iterations, b.newton_iterations)
    assert np.abs(a.q).max() > 0


def test_the_train_takes_the_banded_route_and_the_paper_the_compiled_one():
    train = dynamic_system(rc.load_problem(PROBLEMS / "industrial_train.toml").rotor, 400.0,
                           "linear")
    paper = dynamic_system(rc.load_problem(PROBLEMS / "sarkar2010.toml").rotor, 500.0,
                           "linear")
    assert use_banded(train) and not use_banded(paper)


def test_banded_newmark_stops_when_the_progress_callback_says_so():
    rotor = rc.load_problem(PROBLEMS / "industrial_train.toml").rotor
    sim = rc.simulate(rotor, 400.0, t_end=300 * 5e-5, dt=5e-5, nonlinearity="linear",
                      chunk=100, progress=lambda done, total: done < 200)
    assert sim.stats["newmark"] == "banded" and not sim.completed
    assert sim.t.size == 201


def test_banded_newmark_keeps_the_chunks_before_a_ctrl_c(monkeypatch):
    """A Ctrl-C during the journals' compiled Newton call (called through buffers, so the
    interrupt is raised in Python when the call returns) stops the banded route as an
    interrupt, keeping the chunks done, as the compiled route does."""
    from rotorcas.compiled import FastFunction

    rotor = rc.load_problem(PROBLEMS / "industrial_train.toml").rotor
    kw = {"t_end": 300 * 5e-5, "dt": 5e-5, "nonlinearity": "film", "chunk": 100}
    full = rc.simulate(rotor, 400.0, **kw)
    original, calls = FastFunction.__call__, {"n": 0}

    def call(self, *args):
        if self.function.name() == "journal_newton":
            calls["n"] += 1
            if calls["n"] > 150:  # in the second chunk
                raise KeyboardInterrupt
        return original(self, *args)

    monkeypatch.setattr(FastFunction, "__call__", call)
    part = rc.simulate(rotor, 400.0, **kw)
    assert full.stats["newmark"] == "banded" and full.completed and not part.completed
    assert part.t.size == 101
    np.testing.assert_allclose(part.q, full.q[:101], rtol=0, atol=1e-15)
