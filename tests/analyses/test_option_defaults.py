"""An analysis's options and its public function state the same defaults (issue 22 found
continuation's harmonic_tol changed in one and not the other: the problem file then ran a
different branch from the Python call)."""

from __future__ import annotations

import dataclasses
import inspect

import pytest

import rotorcas as rc
from rotorcas.analyses import ANALYSES

_EMPTY = inspect.Parameter.empty
#: option values that the analysis hands on under another spelling (its kwargs())
ALIASES = {("sweep", "executor"): {"process": None}}


@pytest.mark.parametrize("name", list(ANALYSES))
def test_option_defaults_equal_the_functions(name):
    analysis = ANALYSES[name]
    if not callable(analysis.function) or inspect.ismodule(analysis.function):
        pytest.skip(f"{name}: no single public function")
    params = inspect.signature(analysis.function).parameters
    differ = {}
    for f in dataclasses.fields(analysis.options):
        p = params.get(f.name)
        if p is None or p.default is _EMPTY or f.default is dataclasses.MISSING:
            continue  # an option the function takes another way, or a required one
        value = ALIASES.get((name, f.name), {}).get(f.default, f.default)
        if isinstance(value, float | int | str | bool | type(None)) and value != p.default:
            differ[f.name] = (value, p.default)
    assert not differ, f"{name}: option default vs function default {differ}"


def test_integrate_states_the_same_defaults_as_simulate_and_its_options():
    # integrate is simulate without the system build: it repeats the integration options'
    # defaults, which the analysis test above does not see (integrate is no analysis)
    from rotorcas.analyses.simulate import SimulateOptions
    from rotorcas.dynamics import integrate, simulate

    options = {f.name: f.default for f in dataclasses.fields(SimulateOptions)
               if f.default is not dataclasses.MISSING}
    of_simulate = inspect.signature(simulate).parameters
    of_integrate = {name: p.default for name, p in inspect.signature(integrate).parameters.items()
                    if p.default is not _EMPTY}
    shared = set(options) & set(of_integrate)
    # the integration options, every one of which integrate takes
    assert shared == {"method", "x0", "rtol", "atol", "newton_iterations", "revolutions",
                      "steady_tol", "chunk", "max_steps"}
    differ = {k: (options[k], of_integrate[k]) for k in shared if options[k] != of_integrate[k]}
    assert not differ, f"integrate: option default vs function default {differ}"
    differ = {k: (of_simulate[k].default, v) for k, v in of_integrate.items()
              if of_simulate[k].default != v}
    assert not differ, f"simulate vs integrate defaults {differ}"


def test_identify_options_are_its_keyword_arguments(tmp_path):
    # run_identify's accepted options were a hand-written set beside the signature and the
    # [identify] options; now the signature is the one declaration
    from rotorcas.errors import ModelError
    from rotorcas.identification.run import run_identify
    from rotorcas.identification.solve import identify

    keywords = set(list(inspect.signature(identify).parameters)[2:])
    options = {f.name for f in dataclasses.fields(ANALYSES["identify"].options)}
    # the table's own keys (where the data are, what to do without them) are not identify's
    assert options - {"data", "skip_without_data"} <= keywords
    with pytest.raises(ModelError, match="not known") as err:
        run_identify(rc.Rotor(), tmp_path / "absent.csv", warp=1)
    for name in keywords:
        assert name in str(err.value)
