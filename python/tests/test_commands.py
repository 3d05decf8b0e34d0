"""The commands called from Python return what `exo <command> --json` prints: the same keys
and numbers, the lists of numbers as arrays, the CSV files read into `series`."""

import numpy as np

import exo_dynamics as exo
from conftest import PAPER_A, PAPER_B, REPOSITORY, exo_json


def assert_same(package, cli, path="result"):
    """Every key and value of the CLI's JSON in the package's result (arrays for lists of
    numbers), the folders of written files aside."""
    if isinstance(cli, dict):
        assert isinstance(package, dict), path
        assert set(cli) <= set(package), f"{path}: missing {set(cli) - set(package)}"
        for key, value in cli.items():
            if key not in ("files", "written", "report"):
                assert_same(package[key], value, f"{path}.{key}")
    elif isinstance(cli, list) and cli and all(isinstance(v, (int, float)) for v in cli):
        np.testing.assert_array_equal(package, np.asarray(cli, dtype=float), err_msg=path)
    elif isinstance(cli, list):
        if all(isinstance(row, list) for row in cli) and cli:
            np.testing.assert_array_equal(package, np.asarray(cli, dtype=float), err_msg=path)
        else:
            assert len(package) == len(cli), path
            for k, (mine, theirs) in enumerate(zip(package, cli)):
                assert_same(mine, theirs, f"{path}[{k}]")
    else:
        assert package == cli, path


def test_feasibility_matches_the_command(tmp_path):
    result = exo.feasibility(PAPER_A, out=tmp_path / "package")
    cli = exo_json("feasibility", PAPER_A, "--out", tmp_path / "cli")
    assert_same(result, cli)
    # Paper A's Fig. 3: the normal force stays positive along the motion; the series is the
    # CSV the command wrote, and its least value is the report's minimum.
    motion = result["series"]["motion"]
    assert motion["t_s"][0] == 0.0 and motion["t_s"][-1] == 20.0
    assert np.min(motion["N"]) == result["min_normal_force_n"]


def test_feasibility_passes_with_params_on_as_the_command_s_params(tmp_path):
    model = exo.load(PAPER_A).with_params(m=50.0)
    result = exo.feasibility(model, out=tmp_path / "package")
    cli = exo_json("feasibility", PAPER_A, "--params", "m=50.0", "--out", tmp_path / "cli")
    assert_same(result, cli)


def test_walk_matches_the_command(tmp_path):
    result = exo.walk(PAPER_B, T=0.7, beta0=-0.177, out=tmp_path / "package")
    cli = exo_json("walk", PAPER_B, "--T", "0.7", "--beta0", "-0.177", "--out", tmp_path / "cli")
    assert_same(result, cli)
    assert isinstance(result["series"]["motion"]["t_s"], np.ndarray)


def test_gait_matches_the_command(tmp_path):
    result = exo.gait(PAPER_B, steps=2, tuned=True, touchdown_s=0.005, out=tmp_path / "p")
    cli = exo_json(
        "gait", PAPER_B, "--steps", "2", "--tuned", "--touchdown-s", "0.005", "--out", tmp_path / "c"
    )
    assert_same(result, cli)
    assert [s["step"] for s in result["steps"]] == [s["step"] for s in cli["steps"]]


def test_cli_runs_any_command_line():
    result = exo.cli("eval", PAPER_A, "--q", "phi1=0.3")
    assert np.asarray(result["mass_matrix"]).shape == (6, 6)
    assert result["coordinates"] == ["x_o", "y_o", "phi0", "phi1", "phi2", "phi3"]


def first_entries(path, key, count, folder):
    """A copy of an input file with only the first `count` entries of its list `key`."""
    lines = path.read_text().splitlines()
    start = lines.index(f"{key}:") + 1
    kept = lines[:start] + [line for line in lines[start:] if line.startswith("  - ")][:count]
    copy = folder / path.name
    copy.write_text("\n".join(kept) + "\n")
    return copy


def test_tune_matches_the_command(tmp_path):
    tables = REPOSITORY / "model-spec" / "scenarios" / "lavrovsky2014_tables.yaml"
    two_rows = first_entries(tables, "rows", 2, tmp_path)
    result = exo.tune(PAPER_B, tables=two_rows, out=tmp_path / "package")
    cli = exo_json("tune", PAPER_B, "--tables", two_rows, "--out", tmp_path / "cli")
    assert_same(result, cli)
    assert len(result["rows"]) == 2


def test_step_matches_the_command(tmp_path):
    cases = REPOSITORY / "model-spec" / "scenarios" / "lavrovsky2014_full_step.yaml"
    one_case = first_entries(cases, "cases", 1, tmp_path)
    result = exo.step(PAPER_B, cases=one_case, out=tmp_path / "package")
    cli = exo_json("step", PAPER_B, "--cases", one_case, "--out", tmp_path / "cli")
    assert_same(result, cli)
