"""No public function hides a module of the same name (issue 10).

``import rotorcas.X as m`` must give the module X whenever rotorcas/X.py or rotorcas/X/ exists;
the functions rc.static, rc.modal, rc.sweep and rc.identify live in modules named otherwise
(equilibrium, eigen, sweeps, identification).
"""

import importlib
import inspect
import pkgutil
import types

import rotorcas


def test_every_submodule_is_reachable_by_its_dotted_name():
    hidden = []
    for info in pkgutil.walk_packages(rotorcas.__path__, "rotorcas."):
        mod = importlib.import_module(info.name)
        parent, _, leaf = info.name.rpartition(".")
        if getattr(importlib.import_module(parent), leaf) is not mod:
            hidden.append(info.name)
    assert hidden == []


def test_the_renamed_modules_hold_what_the_functions_return():
    import rotorcas.equilibrium as eq
    import rotorcas.identification as ident
    import rotorcas.sweeps as sw

    assert isinstance(eq, types.ModuleType) and eq.StaticSolution is rotorcas.StaticSolution
    assert sw.SweepTable is rotorcas.SweepTable
    assert ident.Identification is rotorcas.Identification
    for name in ("static", "modal", "sweep", "identify"):
        assert callable(getattr(rotorcas, name)) and not isinstance(getattr(rotorcas, name),
                                                                     types.ModuleType)


FACES = ("dynamics", "eigen", "equilibrium", "model", "response")


def test_a_package_face_hands_names_on_and_defines_none():
    # issue 23: an entry point lives in a named module, the package's __init__ only
    # documents the subpackage and re-exports (what periodic/ does)
    for name in FACES:
        pkg = importlib.import_module(f"rotorcas.{name}")
        assert pkg.__doc__ and pkg.__all__, name
        for public in pkg.__all__:
            obj = getattr(pkg, public)
            if inspect.isfunction(obj) or inspect.isclass(obj):
                assert obj.__module__.startswith(f"{pkg.__name__}."), (name, public)
    import rotorcas.dynamics as dyn
    import rotorcas.eigen as eigen
    import rotorcas.response as resp

    assert dyn.simulate is rotorcas.simulate and dyn.integrate.__module__.endswith("transient")
    assert eigen.modal is rotorcas.modal and eigen.critical_speed_map is rotorcas.critical_speed_map
    assert resp.unbalance_response is rotorcas.unbalance_response
