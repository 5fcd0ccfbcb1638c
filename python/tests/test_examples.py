"""The Python examples run to the end (they are what `make demo` shows)."""

import pathlib
import runpy
import sys

import pytest

EXAMPLES = sorted((pathlib.Path(__file__).parent.parent / "examples").glob("*.py"))
# The examples that draw, shortened (they read known options only): this test checks that they
# run and draw, not that they converge (python/tests/test_optim_fit.py does, on the same scenes).
# `--out` is a directory for the optimisation examples, the PNG itself for the sweep.
QUICK = {
    "fit_material.py": ["--steps", "4", "--iterations", "2"],
    "throw_cube.py": ["--steps", "4", "--iterations", "2"],
    "sweep_friction_stiffness.py": ["--grid", "2", "--steps", "3"],
}
OUT_IS_FILE = {"sweep_friction_stiffness.py"}


@pytest.mark.parametrize("path", EXAMPLES, ids=[p.name for p in EXAMPLES])
def test_example_runs(path, capsys, monkeypatch, tmp_path):
    if path.name in QUICK:
        out = tmp_path / path.name.replace(".py", ".png") if path.name in OUT_IS_FILE else tmp_path
        monkeypatch.setattr(sys, "argv", [str(path), *QUICK[path.name], "--out", str(out)])
    runpy.run_path(str(path), run_name="__main__")
    assert capsys.readouterr().out
    if path.name in QUICK:
        assert (tmp_path / path.name.replace(".py", ".png")).stat().st_size > 0
