"""The paper's Newton scheme on inputs inside the accepted ranges that used to end in a
SuperLU traceback ("Factor is exactly singular"): the stiff start was stiff against the
rotor only, so a 30 um shaft, a 2.11e5 Pa modulus or a 1.2e7 kg disk pushed the journals far
outside their clearances before the first tangent."""

from __future__ import annotations

import re
import tempfile
from pathlib import Path

import numpy as np
import pytest

import rotorcas as rc
from rotorcas.equilibrium import newton as newton_mod
from rotorcas.equilibrium.common import journal_dofs
from rotorcas.equilibrium.newton import newton_equilibrium
from rotorcas.errors import ConvergenceError

PROBLEMS = Path(__file__).resolve().parents[2] / "problems"


def _edited(name: str, pattern: str, value: str, count: int = 1) -> rc.Rotor:
    """The problem with ``pattern`` replaced (the first ``count`` times; 0: every time)."""
    text = (PROBLEMS / name).read_text()
    new, found = re.subn(pattern, value, text, count=count, flags=re.M)
    assert found >= max(count, 1)
    with tempfile.TemporaryDirectory() as d:
        p = Path(d) / name
        p.write_text(new)
        return rc.load_problem(p).rotor


@pytest.mark.parametrize("pattern,value", [
    # (a 30 um shaft under its 30 mm journals is now refused when the rotor is built, by
    # the journal-diameter check, and the smallest accepted journal is 0.1 mm)
    (r"^(E = )2\.11e11$", r"\g<1>2.11e5"),
])
def test_full_newton_agrees_with_the_condensed_solve(pattern, value):
    # every diameter (shaft and bearings: a journal must match the shaft it sits on)
    rotor = _edited("jeffcott.toml", pattern, value, count=0)
    model = rotor.model
    eq = rc.static(rotor, speed=500.0)  # condensed onto the journals
    D, _, _, status, _ = newton_equilibrium(model, 500.0, model.gravity_load.copy())
    assert status == "converged"
    jd = journal_dofs(model)
    np.testing.assert_allclose(D[jd], eq.displacements[jd], rtol=1e-8, atol=1e-14)


def test_heavy_disk_is_a_film_overload_not_a_traceback():
    rotor = _edited("bearing_types.toml", r"^(mass = )10\.0$", r"\g<1>1.2e7")
    model = rotor.model
    with pytest.raises(ConvergenceError) as err:
        newton_equilibrium(model, 500.0, model.gravity_load.copy())
    assert err.value.status == "eps_max exceeded"


def test_a_singular_factor_is_a_convergence_error(monkeypatch):
    rotor = rc.load_problem(PROBLEMS / "jeffcott.toml").rotor
    model = rotor.model

    def singular(A):
        raise RuntimeError("Factor is exactly singular")

    monkeypatch.setattr(newton_mod.spla, "splu", singular)
    with pytest.raises(ConvergenceError) as err:
        newton_equilibrium(model, 500.0, model.gravity_load.copy())
    assert err.value.status == "singular matrix"
    msg = str(err.value)
    assert "stiff start" in msg and "method='ipopt'" in msg and "units" in msg


@pytest.mark.parametrize("diameter", ["25.0", "27.0"])
def test_ipopt_failure_on_a_huge_shaft_is_a_convergence_error(diameter):
    """A 25-30 m shaft (and journals) on jeffcott.toml: the eq.-5 sensitivity's CasADi
    "Evaluation failed"
    (25 m) or Ipopt's stalled search (27 m) is a ConvergenceError with the status."""
    rotor = _edited("jeffcott.toml", r"^(diameter = )0\.03$", rf"\g<1>{diameter}", count=0)
    with pytest.raises(ConvergenceError) as err:
        rc.static(rotor, speed=500.0, method="ipopt")
    assert err.value.solver == "ipopt" and err.value.status
    assert "method='newton'" in str(err.value)


def test_an_overloaded_film_is_the_same_error_for_the_bearing_and_the_rotor(tmp_path):
    """Issue 16: a film that cannot carry its load was a ModelError from brg.equilibrium but a
    ConvergenceError from rc.static; both now raise FilmOverloadError, which is both."""
    import re as _re

    from rotorcas.cli import main

    text = (PROBLEMS / "sarkar2010.toml").read_text()
    text = _re.sub(r"viscosity = [0-9.e-]+", "viscosity = 0.0001", text, count=1)
    path = tmp_path / "thin_oil.toml"
    path.write_text(text)
    rotor = rc.load_problem(path).rotor
    for method in ("newton", "ipopt"):
        with pytest.raises(rc.FilmOverloadError, match="cannot carry a load of") as info:
            rc.static(rotor, speed=500.0, method=method)
        assert isinstance(info.value, rc.ModelError) and isinstance(info.value, rc.ConvergenceError)
        assert info.value.status == "eps_max exceeded"
    brg = rotor.bearings[0].model
    with pytest.raises(rc.FilmOverloadError, match="the film cannot carry it"):
        brg.equilibrium(load=(0.0, -1e5), speed=500.0)
    assert main(["static", str(path), "--out", str(tmp_path / "out"), "--quiet"]) == 3
