"""Shared fixtures of the package's tests: the repository's model files, and the `exo` binary
whose `--json` output the package's numbers are checked against."""

import json
import os
import pathlib
import subprocess

import numpy as np
import pytest

REPOSITORY = pathlib.Path(__file__).resolve().parents[2]
MODELS = sorted((REPOSITORY / "model-spec" / "models").glob("*.yaml"))
PAPER_A = REPOSITORY / "model-spec" / "models" / "garcia2023_exoskeleton.yaml"
PAPER_B = REPOSITORY / "model-spec" / "models" / "lavrovsky2014_biped.yaml"


def exo_binary():
    """`EXO` if set, else the workspace's debug or release build of `exo`."""
    if "EXO" in os.environ:
        return pathlib.Path(os.environ["EXO"])
    for profile in ("debug", "release"):
        candidate = REPOSITORY / "target" / profile / "exo"
        if candidate.exists():
            return candidate
    raise RuntimeError("no exo binary: run `cargo build` first, or set EXO to its path")


def exo_run(*words):
    """`exo <words> --json`: its exit code and the JSON it prints, parsed."""
    run = subprocess.run(
        [str(exo_binary()), *map(str, words), "--json"],
        capture_output=True,
        text=True,
        check=False,
    )
    return run.returncode, json.loads(run.stdout)


def exo_json(*words):
    """What `exo <words> --json` prints, parsed; its exit code must be 0."""
    code, printed = exo_run(*words)
    assert code == 0, printed
    return printed


def assignments(names, values):
    """NAME=VALUE,… as the command line reads a state, every value exactly (repr)."""
    return ",".join(f"{name}={float(value)!r}" for name, value in zip(names, values))


def state_near_pose(model, seed):
    """A state near the model's reference pose: the pose `exo check` reports, moved by up to
    0.2 in every coordinate, with rates and accelerations of order 1."""
    rng = np.random.default_rng(seed)
    details = exo_json("check", model.path)["coordinate_details"]
    pose = np.array([c["pose_value"] for c in details])
    n = len(pose)
    return (
        pose + rng.uniform(-0.2, 0.2, n),
        rng.uniform(-1.0, 1.0, n),
        rng.uniform(-1.0, 1.0, n),
    )


@pytest.fixture(params=MODELS, ids=[path.stem for path in MODELS])
def model_file(request):
    return request.param
