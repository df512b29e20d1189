"""No public function hides a module of the same name (issue 10).

``import rotorcas.X as m`` must give the module X whenever rotorcas/X.py or rotorcas/X/ exists;
the functions rc.static, rc.modal, rc.sweep and rc.identify live in modules named otherwise
(equilibrium, eigen, sweeps, identification).
"""

import ast
import importlib
import inspect
import pkgutil
import re
import types
from pathlib import Path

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


# -- tests reach the package through public names (issue 23) ---------------------------------
PACKAGE = Path(rotorcas.__file__).resolve().parent
TESTS = Path(__file__).resolve().parent
#: (test file relative to tests/, what it reaches) pairs that may stay private, with why
ALLOWED: dict[tuple[str, str], str] = {
    # the packaging test checks the very attribute pyproject.toml's dynamic version names
    # (setuptools reads it from there; _version.py is the usual private home of a version,
    # its public face rc.__version__ is compared with it)
    ("test_packaging.py", "'rotorcas._version.__version__'"): "pyproject's version attr",
    ("test_packaging.py", "from rotorcas._version import __version__"): "the same, read",
}


def _private(name: str) -> bool:
    """A leading-underscore name that is not a dunder (nor the throwaway ``_``)."""
    return len(name) > 1 and name.startswith("_") and not (name.startswith("__")
                                                            and name.endswith("__"))


def _package_private_names() -> set[str]:
    """Every private name the package defines or spells: its module and package names, the
    functions, classes, variables and attributes it assigns, and the strings it uses (an
    attribute set by name, such as a registry's)."""
    names = {p.stem for p in PACKAGE.rglob("*.py")} | {p.name for p in PACKAGE.rglob("*")
                                                         if p.is_dir()}
    for path in PACKAGE.rglob("*.py"):
        for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"))):
            if isinstance(node, ast.FunctionDef | ast.AsyncFunctionDef | ast.ClassDef):
                names.add(node.name)
            elif isinstance(node, ast.Name) and isinstance(node.ctx, ast.Store):
                names.add(node.id)
            elif isinstance(node, ast.Attribute) and isinstance(node.ctx, ast.Store):
                names.add(node.attr)
            elif isinstance(node, ast.arg):
                names.add(node.arg)
            elif isinstance(node, ast.Constant) and isinstance(node.value, str):
                names.add(node.value)
    return {n for n in names if n.isidentifier() and _private(n)}


def private_uses(source: str, private: set[str]) -> list[tuple[int, str]]:
    """(line, what) for each private package name the test source reaches: an import of a
    private module or name of rotorcas, a dotted path through one (``"rotorcas._x"``), an
    attribute ``obj._x``, a name given as a string to getattr/setattr/hasattr/delattr or
    monkeypatch.setattr/delattr, or a subscript ``obj.__dict__["_x"]``, where ``_x`` is a
    private name of the package (``private``)."""
    found = []

    def ours(dotted: str) -> bool:
        return dotted.split(".")[0] == "rotorcas"

    for node in ast.walk(ast.parse(source)):
        if isinstance(node, ast.Import):
            found += [(node.lineno, f"import {a.name}") for a in node.names
                      if ours(a.name) and any(map(_private, a.name.split(".")))]
        elif isinstance(node, ast.ImportFrom) and node.level == 0 and ours(node.module or ""):
            module = node.module or ""
            found += [(node.lineno, f"from {module} import {a.name}") for a in node.names
                      if any(map(_private, [*module.split("."), a.name]))]
        elif isinstance(node, ast.Attribute) and node.attr in private:
            found.append((node.lineno, f".{node.attr}"))
        elif isinstance(node, ast.Call):
            func = node.func
            name = func.id if isinstance(func, ast.Name) else (
                func.attr if isinstance(func, ast.Attribute) else "")
            if name in ("getattr", "setattr", "hasattr", "delattr") and len(node.args) > 1:
                arg = node.args[1]
                if isinstance(arg, ast.Constant) and arg.value in private:
                    found.append((node.lineno, f"{name}(..., {arg.value!r})"))
        elif isinstance(node, ast.Subscript):
            key = node.slice
            if isinstance(key, ast.Constant) and key.value in private:
                found.append((node.lineno, f"[{key.value!r}]"))
        if isinstance(node, ast.Constant) and isinstance(node.value, str) and ours(node.value) \
                and re.fullmatch(r"rotorcas(\.\w+)+", node.value) \
                and any(map(_private, node.value.split("."))):
            found.append((node.lineno, repr(node.value)))
    return found


def test_the_checker_finds_each_kind_of_private_use():
    private = _package_private_names()
    assert {"_newton", "_sorted", "_validate", "_TOL", "_sweep_workers"} <= private
    flagged = {
        "from rotorcas.eigen.roots import _sorted": "from rotorcas.eigen.roots import _sorted",
        "from rotorcas import _validate": "from rotorcas import _validate",
        "from rotorcas._validate import finite": "from rotorcas._validate import finite",
        "import rotorcas._sweep_workers as w": "import rotorcas._sweep_workers",
        "u = brg._newton(u0, w, 1.0)": "._newton",
        "monkeypatch.setattr(fm, '_TOL', 1.0)": "setattr(..., '_TOL')",
        "getattr(rt, '_sorted')(roots)": "getattr(..., '_sorted')",
        "f = vars(rt)['_sorted']": "['_sorted']",
        "m = importlib.import_module('rotorcas._validate')": "'rotorcas._validate'",
    }
    for source, what in flagged.items():
        assert private_uses(source, private) == [(1, what)], source
    # dunders, the tests' own helpers, other packages' private names: not the package's
    clean = ("os._exit(1)\nfig._suptitle\nx = _rel(a, b)\ncls.__dict__['__doc__']\n"
             "from rotorcas.eigen.roots import solve_all\nmonkeypatch.setattr(m, 'GRACE', 0)")
    assert private_uses(clean, private) == []


def test_tests_reach_the_package_through_public_names():
    """No test imports or calls a private name of the package (leading underscore): a test
    checks behaviour through a public or documented module-level seam, which a refactoring
    of the internals keeps (issue 23)."""
    private = _package_private_names()
    found, allowed = [], set()
    for path in sorted(TESTS.rglob("*.py")):
        rel = path.relative_to(TESTS).as_posix()
        for line, what in private_uses(path.read_text(encoding="utf-8"), private):
            if (rel, what) in ALLOWED:
                allowed.add((rel, what))
            else:
                found.append(f"{rel}:{line}: {what}")
    assert found == []
    assert allowed == set(ALLOWED)  # no stale exception
