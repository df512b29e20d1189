"""An analysis's options and its public function state the same defaults (issue 22 found
continuation's harmonic_tol changed in one and not the other: the problem file then ran a
different branch from the Python call)."""

from __future__ import annotations

import dataclasses
import inspect

import pytest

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
