"""Design studies: a feasibility scenario over a grid of given parameters and scenario numbers,
in process or on any ``concurrent.futures.Executor`` (a process pool, a Dask ``Client``, Ray's
or MPI's executor), which is how a study runs past one machine."""

from __future__ import annotations

import os
from collections.abc import Mapping
from concurrent.futures import Executor
from typing import Any, cast

import numpy as np
import numpy.typing as npt

from . import _native
from ._native import argument_error


def sweep(
    model: _native.Model,
    scenario: str | os.PathLike[str] | None = None,
    grid: Mapping[str, npt.ArrayLike] | None = None,
    executor: Executor | Any | None = None,
    *,
    chunks: int | None = None,
    as_frame: bool = False,
) -> dict[str, np.ndarray] | Any:
    """The scenario's feasibility at every point of ``grid``.

    ``grid`` maps names to values: given parameters of ``model`` (``"m": [40, 45, 50]``) and
    the scenario's numbers ``"rate"`` (every approach law's lambda, 1/s) and ``"deviation"``
    (its initial deviation from the target, scaled; 1 is the scenario's own). Every
    combination is a row, the first name varying slowest. The result is a table: the grid's
    columns, then

    - ``required_friction_coefficient``: max |F|/N along the motion;
    - ``required_half_foot_length_m``: max |M|/N (contacts with a moment reaction only);
    - ``min_normal_force_n``: the least normal force;
    - ``feasible``: no condition fails against the scenario's (else the contact's) friction
      coefficient and half-length, and both were given;
    - ``lifts_off``: the normal force reaches zero. No friction coefficient or foot length
      makes such a motion feasible, so its required ratios are ``inf``, and its least normal
      force is the first one at or below zero.

    It is a dict of numpy arrays, or a pandas DataFrame with ``as_frame=True``.

    With ``executor``, rows are sent in ``chunks`` pieces (default: four per worker the
    executor reports, else 16) with ``executor.submit``; the table is the same as in process.
    The model travels as its file, backend and parameter values (it is pickled so), so the
    workers must see the model file and the scenario at the same absolute paths.
    """
    if not isinstance(model, _native.Model):
        raise argument_error("model", f"a Model from exo_dynamics.load, not {type(model).__name__}")
    if not grid:
        raise argument_error("grid", "give at least one name with its values")
    names = list(grid)
    axes = []
    for name in names:
        values = np.asarray(grid[name], dtype=float).ravel()
        if values.size == 0:
            raise argument_error("grid", f"`{name}` has no values")
        axes.append(values)
    mesh = np.meshgrid(*axes, indexing="ij")
    rows = np.ascontiguousarray(np.stack([axis.ravel() for axis in mesh], axis=1))
    path = None if scenario is None else os.path.abspath(os.fspath(scenario))
    if executor is None:
        parts = [_grid_chunk(model, path, names, rows)]
    else:
        pieces = np.array_split(rows, min(len(rows), chunks or _default_chunks(executor)))
        futures = [executor.submit(_grid_chunk, model, path, names, piece) for piece in pieces]
        parts = [future.result() for future in futures]
    table = {name: rows[:, k].copy() for k, name in enumerate(names)}
    table.update({key: np.concatenate([part[key] for part in parts]) for key in parts[0]})
    if as_frame:
        import pandas  # type: ignore[import-untyped]  # optional, and without stubs

        return pandas.DataFrame(table)
    return table


def _grid_chunk(
    model: _native.Model, scenario: str | None, names: list[str], rows: np.ndarray
) -> dict[str, np.ndarray]:
    """One chunk of a sweep's rows, run where the executor runs it."""
    return cast(dict[str, np.ndarray], _native.feasibility_grid(model, scenario, names, rows))


def _default_chunks(executor: Any) -> int:
    """Four chunks per worker, so that a slow chunk does not hold the others back."""
    workers = getattr(executor, "_max_workers", None)
    info = getattr(executor, "scheduler_info", None)
    if workers is None and callable(info):
        workers = len(info().get("workers", {})) or None
    return 4 * workers if workers else 16
