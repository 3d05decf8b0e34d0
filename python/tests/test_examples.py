"""The examples in `examples/python/` run against the package as it is, and draw their PNGs."""

import os
import subprocess
import sys

import pytest

from conftest import REPOSITORY

EXAMPLES = sorted((REPOSITORY / "examples" / "python").glob("*.py"))


@pytest.mark.parametrize("script", EXAMPLES, ids=[path.stem for path in EXAMPLES])
def test_an_example_runs_and_draws_its_figure(script, tmp_path):
    pytest.importorskip("matplotlib")
    environment = {**os.environ, "MPLBACKEND": "Agg"}
    run = subprocess.run(
        [sys.executable, str(script), str(tmp_path)],
        capture_output=True,
        text=True,
        env=environment,
        check=False,
    )
    assert run.returncode == 0, run.stderr
    figure = tmp_path / f"{script.stem}.png"
    assert figure.stat().st_size > 10_000, run.stdout
    assert f"wrote {figure}" in run.stdout


def test_the_examples_are_found():
    # An empty glob would run no example at all and pass.
    assert {path.name for path in EXAMPLES} == {"paper_a_fig3.py", "design_study.py"}
