"""The ``exo`` commands as functions: keyword arguments become the command's flags, the result
is the dict ``exo <command> --json`` prints, its lists of numbers as numpy arrays, and under
``series`` every CSV file the command wrote, by file stem and column (``result["series"]["motion"]
["t_s"]``). A flag's bad value raises :class:`ArgumentError` naming the keyword."""

from __future__ import annotations

import csv
import json
import os
import tempfile
from typing import Any, Literal

import numpy as np

from . import _native
from ._native import argument_error

Model = _native.Model
#: A file's path.
Path = str | os.PathLike[str]
#: Values by name, as ``--params`` and ``--q`` take them.
Numbers = dict[str, float]


def cli(*words: str | os.PathLike[str]) -> dict[str, Any]:
    """Any ``exo`` command line, e.g. ``cli("eval", "model.yaml", "--q", "phi1=0.3")``: the
    dict its ``--json`` prints, read as the other commands' results are."""
    result: dict[str, Any] = _series(json.loads(_native.run_command([str(w) for w in words])))
    return result


def check(
    model: Model | Path, *, params: Numbers | None = None, q: Numbers | None = None
) -> dict[str, Any]:
    """``exo check``: the model's bodies, coordinates, degrees of freedom per phase, mass and
    centre of mass at a pose (``q`` a dict of coordinate values)."""
    return _run("check", model, [], {"params": params, "q": q}, out=False)


def feasibility(
    model: Model | Path,
    scenario: Path | None = None,
    *,
    params: Numbers | None = None,
    out: Path | None = None,
    max_instants: int | None = None,
) -> dict[str, Any]:
    """``exo feasibility``: can the scenario's motion be done without lift-off, slipping or
    tipping, and with which torques; ``scenario`` a scenario file (paper A's by default for
    its model)."""
    flags = {"scenario": scenario, "params": params, "max_instants": max_instants}
    return _run("feasibility", model, [], flags, out=out)


def sensitivity(
    model: Model | Path,
    scenario: Path | None = None,
    *,
    params: Numbers | None = None,
    out: Path | None = None,
    max_instants: int | None = None,
) -> dict[str, Any]:
    """``exo sensitivity``: every feasibility figure's exact derivatives and elasticities with
    respect to the model's parameters and the scenario's numbers."""
    flags = {"scenario": scenario, "params": params, "max_instants": max_instants}
    return _run("sensitivity", model, [], flags, out=out)


def walk(
    model: Model | Path,
    *,
    h: float | None = None,
    L: float | None = None,
    T: float | None = None,
    c: float | None = None,
    beta0: float | None = None,
    load: float | None = None,
    out: Path | None = None,
) -> dict[str, Any]:
    """``exo walk``: paper B's single-support step (Table 1's first row by default): rho, the
    stance foot's feasibility, the torques, and the paper's figures."""
    flags = {"h": h, "L": L, "T": T, "c": c, "beta0": beta0, "load": load}
    return _run("walk", model, [], flags, out=out)


def step(
    model: Model | Path,
    *,
    cases: Path | None = None,
    out: Path | None = None,
    max_cases: int | None = None,
) -> dict[str, Any]:
    """``exo step``: paper B's full step (double support, then single) for its six settings."""
    return _run("step", model, [], {"cases": cases, "max_cases": max_cases}, out=out)


def tune(
    model: Model | Path,
    *,
    tables: Path | None = None,
    variants: bool = False,
    sensitivity: bool = False,
    out: Path | None = None,
    max_rows: int | None = None,
) -> dict[str, Any]:
    """``exo tune``: paper B's Tables 1 and 2, every row's neutral angle tuned."""
    flags = {
        "tables": tables,
        "variants": variants,
        "sensitivity": sensitivity,
        "max_rows": max_rows,
    }
    return _run("tune", model, [], flags, out=out)


def gait(
    model: Model | Path,
    *,
    steps: int | None = None,
    case: int | None = None,
    cases: Path | None = None,
    tuned: bool = False,
    friction: float | None = None,
    touchdown_s: float | None = None,
    periodic: bool = False,
    level_ground: bool = False,
    region: bool = False,
    region_torso: float | None = None,
    region_torso_rate: float | None = None,
    region_ankle: float | None = None,
    region_points: int | None = None,
    max_steps: int | None = None,
    out: Path | None = None,
) -> dict[str, Any]:
    """``exo gait``: paper B's biped walking on, step after step with the touchdown impacts;
    ``periodic`` its periodic gait and Floquet multipliers; ``region`` the steps walked from
    perturbed starts."""
    flags = {
        "steps": steps,
        "case": case,
        "cases": cases,
        "tuned": tuned,
        "friction": friction,
        "touchdown_s": touchdown_s,
        "periodic": periodic,
        "level_ground": level_ground,
        "region": region,
        "region_torso": region_torso,
        "region_torso_rate": region_torso_rate,
        "region_ankle": region_ankle,
        "region_points": region_points,
        "max_steps": max_steps,
    }
    return _run("gait", model, [], flags, out=out)


def _run(
    command: str,
    model: Model | Path,
    positional: list[Any],
    flags: dict[str, Any],
    *,
    out: Path | None | Literal[False],
) -> dict[str, Any]:
    """Runs ``command`` on ``model`` (a :class:`Model` or a path) with ``flags`` by keyword.

    ``out`` is the folder for the command's files: a new temporary folder when ``None`` (its
    path is in the result's ``files``; the package does not delete it), none for a command
    that writes nothing (``out=False``).
    """
    path, backend, changed = _model_file(model)
    words = [command, path, *map(str, positional)]
    if backend is not None:
        words += ["--backend", backend]
    if changed:
        if "params" not in flags:
            raise argument_error(
                "model",
                f"`{command}` runs the model file's parameters; "
                f"with_params changed {', '.join(sorted(changed))}",
            )
        flags = {**flags, "params": {**changed, **(flags["params"] or {})}}
    if out is None:
        out = tempfile.mkdtemp(prefix=f"exo_{command}_")
    if out is not False:
        flags = {**flags, "out": out}
    flag_of = {}
    for keyword, value in flags.items():
        if value is None or value is False:
            continue
        flag = "--" + keyword.replace("_", "-")
        flag_of[flag] = keyword
        if value is True:
            words.append(flag)
        else:
            words += [flag, _flag_value(keyword, value)]
    try:
        result: dict[str, Any] = _series(json.loads(_native.run_command(words)))
    except _native.ArgumentError as error:
        erring = error.argument
        written = None if erring is None else flag_of.get(erring)
        if written is not None:
            # The command's message names its flag; the caller wrote a keyword.
            message = (error.errors[0]["message"] if error.errors else None) or str(error)
            message = message.removeprefix(f"{erring}: ")
            error.argument = written
            error.args = (f"{written}: {message}",)
        raise
    csv_files = [f for f in result.get("files", []) if str(f).endswith(".csv")]
    if csv_files:
        result["series"] = {_stem(f): _read_csv(f) for f in csv_files}
    return result


def _stem(path: str) -> str:
    return os.path.splitext(os.path.basename(path))[0]


def _read_csv(path: str) -> dict[str, Any]:
    """A CSV file the command wrote, by column: numbers as arrays, text as lists."""
    with open(path, newline="") as file:
        rows = list(csv.reader(file))
    header, body = rows[0], rows[1:]
    columns: dict[str, Any] = {}
    for k, name in enumerate(header):
        cells = [row[k] for row in body]
        try:
            columns[name] = np.asarray([float(cell) for cell in cells])
        except ValueError:
            columns[name] = cells
    return columns


def _model_file(model: Model | Path) -> tuple[str, str | None, dict[str, float]]:
    """The file, backend and changed parameters of a :class:`Model`, or a path as given."""
    if isinstance(model, _native.Model):
        return model.path, model.backend, dict(model.changed_parameters)
    if isinstance(model, (str, os.PathLike)):
        return os.fspath(model), None, {}
    raise argument_error("model", f"a Model or a path, not {type(model).__name__}")


def _flag_value(keyword: str, value: Any) -> str:
    """A keyword's value as its flag reads it: a dict as NAME=VALUE,…; numbers exactly."""
    if isinstance(value, dict):
        return ",".join(f"{name}={_number(v)}" for name, v in value.items())
    if isinstance(value, os.PathLike):
        return str(os.fspath(value))
    if isinstance(value, (int, float, np.floating, np.integer)) and not isinstance(value, bool):
        return _number(value)
    if isinstance(value, str):
        return value
    raise argument_error(keyword, f"{value!r} is not a number, a path or a dict")


def _number(value: float | int | np.floating[Any] | np.integer[Any]) -> str:
    return repr(float(value)) if isinstance(value, (float, np.floating)) else str(value)


def _series(value: Any) -> Any:
    """JSON with its lists of numbers as numpy arrays (a list of equal rows as a 2-D one)."""
    if isinstance(value, dict):
        return {key: _series(entry) for key, entry in value.items()}
    if isinstance(value, list):
        if value and all(_is_number(entry) for entry in value):
            return np.asarray(value, dtype=float)
        if (
            value
            and all(isinstance(row, list) and row and all(map(_is_number, row)) for row in value)
            and len({len(row) for row in value}) == 1
        ):
            return np.asarray(value, dtype=float)
        return [_series(entry) for entry in value]
    return value


def _is_number(value: Any) -> bool:
    return isinstance(value, (int, float)) and not isinstance(value, bool)
