"""Packaging: one version, SPDX licence, py.typed in the wheel, ``python -m rotorcas``."""

from __future__ import annotations

import email
import re
import subprocess
import sys
import zipfile
from pathlib import Path

import pytest

import rotorcas as rc

ROOT = Path(__file__).resolve().parents[1]

if sys.version_info >= (3, 11):
    import tomllib
else:  # pragma: no cover
    import tomli as tomllib


def _pyproject() -> dict:
    return tomllib.loads((ROOT / "pyproject.toml").read_text())


def test_version_is_written_once():
    project = _pyproject()["project"]
    assert "version" not in project and "version" in project["dynamic"]
    attr = _pyproject()["tool"]["setuptools"]["dynamic"]["version"]["attr"]
    assert attr == "rotorcas._version.__version__"
    from rotorcas._version import __version__

    assert rc.__version__ == __version__
    assert re.fullmatch(r"\d+\.\d+\.\d+([.-]?\w+)?", __version__)
    # no other file of the package spells the version out
    spelled = [p for p in (ROOT / "rotorcas").rglob("*.py")
               if p.name != "_version.py" and f'"{__version__}"' in p.read_text()]
    assert spelled == []


def test_spdx_licence_and_licence_file():
    project = _pyproject()["project"]
    assert project["license"] == "MIT"
    assert project["license-files"] == ["LICENSE"]
    assert (ROOT / "LICENSE").read_text().startswith("MIT License")
    assert not any(c.startswith("License ::") for c in project["classifiers"])
    # PEP 639 (license as an SPDX string) needs setuptools >= 77 to build
    req = _pyproject()["build-system"]["requires"]
    assert any(re.fullmatch(r"setuptools>=(\d+).*", r) and int(r.split(">=")[1].split(".")[0])
               >= 77 for r in req)


def test_extras_are_declared():
    extras = _pyproject()["project"]["optional-dependencies"]
    assert extras["ross"] == ["ross-rotordynamics==2.3.0", "plotly<6"]
    names = {re.split(r"[<>=\[ ]", r)[0] for r in extras["docs"]}
    assert {"sphinx", "numpydoc", "pydata-sphinx-theme", "sphinx-gallery"} <= names


def test_py_typed_marker_is_in_the_package():
    assert (ROOT / "rotorcas" / "py.typed").is_file()
    assert "py.typed" in _pyproject()["tool"]["setuptools"]["package-data"]["rotorcas"]


def test_python_dash_m_runs_the_command(tmp_path):
    problem = ROOT / "problems" / "jeffcott.toml"
    out = subprocess.run([sys.executable, "-m", "rotorcas", "check", str(problem)],
                         capture_output=True, text=True, cwd=tmp_path, timeout=300)
    assert out.returncode == 0, out.stderr
    assert "valid" in out.stdout
    bad = subprocess.run([sys.executable, "-m", "rotorcas", "check", str(tmp_path / "no.toml")],
                         capture_output=True, text=True, cwd=tmp_path, timeout=300)
    assert bad.returncode == 2  # the command's exit status for bad input


@pytest.mark.slow
def test_wheel_builds_without_deprecation_warnings(tmp_path):
    """Build the wheel as pip install does (isolated build, verbose) and inspect it."""
    out = subprocess.run(
        [sys.executable, "-m", "pip", "wheel", "--no-deps", "-v", "-w", str(tmp_path), str(ROOT)],
        capture_output=True, text=True, timeout=600)
    if out.returncode != 0 and "No matching distribution" in out.stdout + out.stderr:
        pytest.skip("no setuptools >= 77 reachable for the isolated build")
    assert out.returncode == 0, out.stdout[-3000:] + out.stderr[-3000:]
    log = out.stdout + out.stderr
    assert not re.search(r"deprecat", log, re.IGNORECASE), [
        line for line in log.splitlines() if re.search("deprecat", line, re.IGNORECASE)]
    (wheel,) = tmp_path.glob("rotorcas-*.whl")
    with zipfile.ZipFile(wheel) as z:
        names = z.namelist()
        info = next(n for n in names if n.endswith(".dist-info/METADATA"))
        meta = email.message_from_bytes(z.read(info))
    assert "rotorcas/py.typed" in names
    assert "rotorcas/__main__.py" in names
    assert any(n.endswith(".dist-info/licenses/LICENSE") for n in names)
    assert meta["Version"] == rc.__version__
    assert meta["License-Expression"] == "MIT"


def _docs_hooks():
    import importlib.util

    spec = importlib.util.spec_from_file_location("_docs_hooks", ROOT / "docs" / "_hooks.py")
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


def test_problem_file_reference_lists_every_table_and_key(tmp_path):
    from rotorcas import problem

    out = tmp_path / "tables.rst"
    _docs_hooks().write_problem_reference(out)
    text = out.read_text()
    for group, fmt in [("SINGLE", "[{}]"), ("COMPONENTS", "[[{}]]"), ("ANALYSES", "[{}]")]:
        for name, keys in getattr(problem, group).items():
            block = text.split(f"``{fmt.format(name)}``", 1)[1].split("\n\n``", 1)[0]
            for key in keys:
                assert f"``{key}``" in block, (name, key)


def test_problem_file_reference_gives_each_rotor_key_its_unit_and_help(tmp_path):
    """The notes come from the declared fields (component records, film models) and the page
    is valid reStructuredText (no stray |...| substitutions from a note's text)."""
    from rotorcas import problem

    out = tmp_path / "tables.rst"
    _docs_hooks().write_problem_reference(out)
    text = out.read_text()
    for group, fmt in [("SINGLE", "[{}]"), ("COMPONENTS", "[[{}]]")]:
        for name, keys in getattr(problem, group).items():
            block = text.split(f"``{fmt.format(name)}``", 1)[1].split("\n\n``", 1)[0]
            for key in keys:
                unit, note = problem.NOTES[name][key]
                row = block.split(f"* - ``{key}``", 1)[1].split("* - ", 1)[0]
                cells = [c.split("\n\n")[0].strip() for c in row.split("\n     - ")[1:]]
                kind, required = keys[key]
                # key | kind | unit | use | meaning, each from the declaration
                assert cells[:3] == [kind, unit, "required" if required else "optional"], \
                    (name, key, cells)
                assert note and cells[3] == note, (name, key)
    row = text.split("``[[shaft]]``", 1)[1].split("* - ``diameter``", 1)[1].split("* - ", 1)[0]
    assert [c.strip() for c in row.split("\n     - ")[1:]] == [
        "number", "m", "required", "outer diameter; range [1e-06, 100] m"]
    docutils = pytest.importorskip("docutils.core")
    docutils.publish_doctree(text, settings_overrides={"halt_level": 2, "report_level": 2})


def test_gallery_examples_have_a_docstring():
    """sphinx-gallery runs every examples/*.py not starting with '_' and needs its docstring."""
    import ast

    for path in sorted((ROOT / "examples").glob("[!_]*.py")):
        doc = ast.get_docstring(ast.parse(path.read_text()))
        assert doc and doc.strip().split("\n\n")[0], path.name


def test_escape_bars_leaves_code_alone():
    lines = ["-Re(lambda) / |lambda|, |Y|^2", ">>> a | b", "| table |", "``x | y``",
             "1e-3 |lambda|) are left out, but not from ``all | eigenvalues``"]
    _docs_hooks().escape_bars(None, "", "", None, None, lines)
    assert lines == [r"-Re(lambda) / \|lambda\|, \|Y\|^2", ">>> a | b", "| table |",
                     "``x | y``",
                     r"1e-3 \|lambda\|) are left out, but not from ``all | eigenvalues``"]


def test_plot_is_an_attribute_loaded_on_first_use():
    """``rc.plot`` without ``import rotorcas.plot``; ``import rotorcas`` itself does not load
    matplotlib."""
    code = ("import sys, rotorcas as rc; before = 'matplotlib' in sys.modules; "
            "f = rc.plot.orbit_figure; print(before, 'matplotlib' in sys.modules, "
            "'plot' in dir(rc))")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         check=True).stdout.split()
    assert out == ["False", "True", "True"]
    with pytest.raises(AttributeError, match="no attribute 'plott'"):
        rc.plott  # noqa: B018
