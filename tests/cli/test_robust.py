"""The command's edges: where it writes, how it writes, what it says when it cannot."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from rotorcas.cli import main
from rotorcas.results import atomic_write, atomic_write_text

PROBLEMS = Path(__file__).resolve().parents[2] / "problems"
JEFFCOTT = (PROBLEMS / "jeffcott.toml").read_text()


def named(tmp_path: Path, name: str) -> Path:
    p = tmp_path / "p.toml"
    text = JEFFCOTT
    assert 'name = "jeffcott"' in text
    p.write_text(text.replace('name = "jeffcott"', f'name = "{name}"', 1))
    return p


@pytest.mark.parametrize("name, folder", [("/srv/x", "x"), ("../../escaped", "escaped"),
                                          ("a b/c:d", "c_d"), ("..", "problem")])
def test_output_stays_in_the_output_folder(tmp_path, monkeypatch, name, folder):
    work = tmp_path / "work"
    work.mkdir()
    p = named(tmp_path, name)
    monkeypatch.chdir(work)
    assert main(["static", str(p), "--quiet"]) == 0
    assert (work / "out" / folder / "summary.json").exists()
    assert sorted(x.name for x in tmp_path.iterdir()) == ["p.toml", "work"]


def test_a_long_name_is_bad_input(tmp_path, monkeypatch, capsys):
    monkeypatch.chdir(tmp_path)
    assert main(["static", str(named(tmp_path, "n" * 300)), "--quiet"]) == 2
    err = capsys.readouterr().err
    assert "300 characters" in err and "--out" in err and "Traceback" not in err


def test_out_that_is_a_file_or_cannot_be_made(tmp_path, capsys):
    f = tmp_path / "file"
    f.write_text("x")
    assert main(["static", str(PROBLEMS / "jeffcott.toml"), "--out", str(f), "--quiet"]) == 2
    assert "is an existing file" in capsys.readouterr().err
    assert main(["static", str(PROBLEMS / "jeffcott.toml"), "--out", str(f / "sub"),
                 "--quiet"]) == 2
    err = capsys.readouterr().err
    assert "cannot create the output folder" in err and "Traceback" not in err
    assert main(["static", str(PROBLEMS / "jeffcott.toml"), "--out",
                 str(tmp_path / ("d" * 300)), "--quiet"]) == 2
    assert "Traceback" not in capsys.readouterr().err
    assert f.read_text() == "x"


def test_non_utf8_problem_file(tmp_path, capsys):
    p = tmp_path / "latin1.toml"
    p.write_bytes(JEFFCOTT.replace("jeffcott", "j\u00e9ffcott").encode("latin-1"))
    assert main(["check", str(p)]) == 2
    err = capsys.readouterr().err
    assert "latin1.toml: is not UTF-8" in err and "Traceback" not in err


def test_one_analysis_at_a_time_merges_into_summary(tmp_path):
    out = tmp_path / "o"
    assert main(["static", str(PROBLEMS / "jeffcott.toml"), "--out", str(out), "--quiet"]) == 0
    assert main(["modal", str(PROBLEMS / "jeffcott.toml"), "--out", str(out), "--quiet"]) == 0
    s = json.loads((out / "summary.json").read_text())
    assert list(s) == ["problem", "description", "run", "static", "modal"]
    assert s["static"]["speed_rad_s"] == 500.0 and s["modal"]["modes"]
    # a run replaces a section rather than duplicating it
    assert main(["static", str(PROBLEMS / "jeffcott.toml"), "--out", str(out), "--speed", "600",
                 "--quiet"]) == 0
    s = json.loads((out / "summary.json").read_text())
    assert list(s) == ["problem", "description", "run", "static", "modal"]
    assert s["static"]["speed_rad_s"] == 600.0


def test_ctrl_c_exits_130(tmp_path, capsys, monkeypatch):
    import rotorcas.analyses.modal as decl

    def interrupted(*args, **kwargs):
        raise KeyboardInterrupt

    monkeypatch.setattr(decl, "modal", interrupted)
    out = tmp_path / "o"
    assert main(["run", str(PROBLEMS / "jeffcott.toml"), "--out", str(out), "--quiet"]) == 130
    assert "interrupted" in capsys.readouterr().err
    # what finished before is in the summary
    assert "static" in json.loads((out / "summary.json").read_text())


def test_writes_are_atomic(tmp_path):
    path = atomic_write_text(tmp_path / "a.json", "old")

    def half(p):
        p.write_text("half")
        raise OSError("disk full")

    with pytest.raises(OSError, match="disk full"):
        atomic_write(path, half)
    assert path.read_text() == "old"
    assert [x.name for x in tmp_path.iterdir()] == ["a.json"]


def test_ctrl_c_in_a_transient_saves_it_and_stops_the_run(tmp_path, capsys, monkeypatch):
    import rotorcas.analyses.simulate as decl

    real = decl.simulate

    def pressed(*args, progress=None, **kwargs):
        def bar(done, total):
            if done >= 1000:
                raise KeyboardInterrupt  # as if Ctrl-C came during the integration
            return True

        return real(*args, progress=bar, **kwargs)

    monkeypatch.setattr(decl, "simulate", pressed)
    text = (PROBLEMS / "sarkar2010.toml").read_text()
    p = tmp_path / "p.toml"
    p.write_text(text)
    out = tmp_path / "o"
    assert main(["run", str(p), "--out", str(out), "--quiet"]) == 130
    s = json.loads((out / "summary.json").read_text())
    assert s["simulate"]["completed"] is False and s["simulate"]["steps"] == 1000
    assert "periodic" not in s and (out / "simulate.csv").exists()
    assert "interrupted" in capsys.readouterr().err
