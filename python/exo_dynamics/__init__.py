"""Planar exoskeleton and biped dynamics from YAML model files.

``load(path)`` opens a model file as the ``exo`` command does: the code compiled into this
package when a built model has the file's structure (a file that differs only in its numbers
runs it with the file's values), else the equations derived from the file and interpreted.
Every function of a model takes states of shape ``(..., n)`` and returns its result with the
same leading axes, computed in Rust across cores with the GIL released. The commands
(``feasibility``, ``walk``, ``step``, ``tune``, ``gait``, ``sensitivity``, ``check``) return the
dict their ``--json`` prints, with the series as numpy arrays; ``sweep`` runs a feasibility
scenario over a grid of parameters and scenario numbers, in process or on any
``concurrent.futures.Executor``.
"""

import os

from . import _native
from ._commands import check, cli, feasibility, gait, sensitivity, step, tune, walk
from ._native import ArgumentError, ExoError, Model, ModelFileError, Phase
from ._sweep import sweep

#: The models compiled into this package (those of ``model-spec/models`` when it was built).
compiled_models = tuple(_native.compiled_models)

__all__ = [
    "ArgumentError",
    "ExoError",
    "Model",
    "ModelFileError",
    "Phase",
    "check",
    "cli",
    "compiled_models",
    "feasibility",
    "gait",
    "load",
    "sensitivity",
    "step",
    "sweep",
    "tune",
    "walk",
]


def load(path: str | os.PathLike[str], backend: str = "auto") -> Model:
    """The model file at ``path``.

    ``backend`` is ``"auto"`` (compiled code when this package carries the file's structure,
    else interpreted), ``"compiled"`` (an error if it carries none) or ``"interpreted"``.
    A file with mistakes raises :class:`ModelFileError` listing every one with its line.
    """
    return _native.load(path, backend)


def _restore(path: str, backend: str, given: dict[str, float]) -> Model:
    """The inverse of pickling a :class:`Model`: its file, backend and given parameters."""
    return _native.load(path, backend).with_params(**given)
