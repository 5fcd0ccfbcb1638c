"""The Python examples run to the end (they are what `make demo` shows)."""

import pathlib
import runpy
import sys

import pytest

EXAMPLES = sorted((pathlib.Path(__file__).parent.parent / "examples").glob("*.py"))
# Shortened runs of the examples that take a minute in full (they read known options only).
QUICK = {"sweep_friction_stiffness.py": ["--grid", "2", "--steps", "3"]}


@pytest.mark.parametrize("path", EXAMPLES, ids=[p.name for p in EXAMPLES])
def test_example_runs(path, capsys, monkeypatch, tmp_path):
    if path.name in QUICK:
        monkeypatch.setattr(sys, "argv", [str(path), *QUICK[path.name], "--out", str(tmp_path / "out.png")])
    runpy.run_path(str(path), run_name="__main__")
    assert capsys.readouterr().out
