"""Type stubs of ``exo_dynamics._native``, the Rust module behind ``exo_dynamics``.

States are array-likes whose last axis holds the model's n coordinates (``Model.coordinates``)
and whose leading axes ``...``, of any shape (none for one state), count the states; every
result keeps those leading axes. ``q``, ``qd`` and ``qdd`` of one call share them. A function
with an array result takes ``out=``, a C-contiguous float64 array of the result's shape to
write into (and return) instead of a new one.
"""

import os
from collections.abc import Sequence
from typing import Any, NotRequired, TypedDict, final

import numpy as np
import numpy.typing as npt

__all__ = [
    "ExoError",
    "ModelFileError",
    "ArgumentError",
    "Model",
    "Phase",
    "load",
    "argument_error",
    "run_command",
    "feasibility_grid",
    "compiled_models",
]

_Array = npt.NDArray[np.float64]
_Path = str | os.PathLike[str]

#: The models whose compiled code this module carries (those of ``model-spec/models`` at build).
compiled_models: list[str]

class _ErrorEntry(TypedDict):
    """One problem of a refused request, as the command's ``--json`` lists it."""

    code: str | None
    message: str | None
    file: str | None
    line: int | None
    column: int | None
    hint: str | None
    flag: str | None

class ExoError(Exception):
    """A request the toolkit refuses; the first entry of ``errors`` is also the attributes."""

    file: str | None
    """The file the problems are in, if any."""
    line: int | None
    """The first problem's line (1-based), if it has one."""
    column: int | None
    """The first problem's column (1-based), if it has one."""
    code: str | None
    """The first problem's code: a model file's (``"unknown_key"``, …) or ``"io"``, ``"input"``,
    ``"limit"``, ``"non_finite"``, ``"request"``."""
    hint: str | None
    """How to fix the first problem, if the toolkit knows."""
    argument: str | None
    """The command-line flag the first problem is about, if any."""
    errors: list[_ErrorEntry]
    """Every problem, in the order the toolkit found them."""

class ModelFileError(ExoError):
    """A model or input file with mistakes: ``errors`` holds every one with its line."""

class ArgumentError(ValueError):
    """A bad argument; ``argument`` names the keyword of the call (or the command's flag)."""

    argument: str | None
    """The keyword (or flag) whose value is wrong."""
    file: str | None
    """As :attr:`ExoError.file`."""
    line: int | None
    """As :attr:`ExoError.line`."""
    column: int | None
    """As :attr:`ExoError.column`."""
    code: str | None
    """``"argument"`` for a keyword of the call, ``"flag"`` for a command's flag."""
    hint: str | None
    """As :attr:`ExoError.hint`."""
    errors: list[_ErrorEntry]
    """As :attr:`ExoError.errors`."""

class _InverseDynamicsDerivatives(TypedDict):
    """``Model.inverse_dynamics_derivatives``'s result; p counts ``given_parameters``."""

    tau: _Array
    """τ, shape (..., n)."""
    d_dq: _Array
    """∂τ/∂q, shape (..., n, n)."""
    d_dqd: _Array
    """∂τ/∂q̇, shape (..., n, n)."""
    d_dqdd: _Array
    """∂τ/∂q̈ = M, shape (..., n, n)."""
    d_dp: _Array
    """∂τ/∂p, shape (..., n, p)."""

class _PhaseSolution(TypedDict):
    """``Phase.solve``'s result, every array of shape (...)."""

    torques: dict[str, _Array]
    """Each actuator's torque, by ``Model.actuators`` name, shape (...)."""
    reactions: dict[str, _Array]
    """Each reaction, by ``Phase.reactions`` name, shape (...)."""
    residual: _Array
    """|A·x − b| of the solve (0 in closed form), shape (...)."""

class _LoadDerivatives(TypedDict):
    """One torque's or reaction's exact derivatives; p counts ``given_parameters``."""

    dq: _Array
    """By q, shape (..., n)."""
    dqd: _Array
    """By q̇, shape (..., n)."""
    dqdd: _Array
    """By q̈, shape (..., n)."""
    dp: _Array
    """By the given parameters, shape (..., p)."""

class _PhaseDerivatives(TypedDict):
    """``Phase.derivatives``'s result: every load of ``Phase.solve`` by name."""

    torques: dict[str, _LoadDerivatives]
    """Each actuator's torque's derivatives, by name."""
    reactions: dict[str, _LoadDerivatives]
    """Each reaction's derivatives, by name."""

class _FeasibilityGrid(TypedDict):
    """``feasibility_grid``'s result, one entry per row of ``rows``, each of shape (rows,)."""

    required_friction_coefficient: _Array
    """max |F|/N along the motion, shape (rows,)."""
    min_normal_force_n: _Array
    """min N along the motion in newtons, shape (rows,)."""
    feasible: npt.NDArray[np.bool_]
    """No lift-off, slip or tipping against the contact's f and a, shape (rows,)."""
    lifts_off: npt.NDArray[np.bool_]
    """The normal force reaches zero; such a row's required ratios are inf, shape (rows,)."""
    required_half_foot_length_m: NotRequired[_Array]
    """max |M|/N in metres, shape (rows,); only for a contact with a moment reaction."""

@final
class Model:
    """A model file's equations, compiled or interpreted; from :func:`load`, not constructed."""

    @property
    def name(self) -> str:
        """The model's name in its file."""
    @property
    def path(self) -> str:
        """The file it was loaded from, as given to :func:`load`."""
    @property
    def backend(self) -> str:
        """``"compiled"`` or ``"interpreted"``: which code evaluates it."""
    @property
    def note(self) -> str:
        """Why that backend: the note ``exo`` prints on standard error."""
    @property
    def coordinates(self) -> list[str]:
        """The n generalized coordinates, in the order of every array's last axis."""
    @property
    def parameters(self) -> dict[str, float]:
        """Every parameter, given and derived, by name: its value now."""
    @property
    def changed_parameters(self) -> dict[str, float]:
        """The given parameters ``with_params`` changed from the file's values, by name."""
    @property
    def given_parameters(self) -> list[str]:
        """The p parameters the file gives, in the order of the ``d_dp``/``dp`` last axis."""
    @property
    def phases(self) -> list[str]:
        """The names of the model's phases, for :meth:`phase`."""
    @property
    def contacts(self) -> list[str]:
        """The names of the model's contacts."""
    @property
    def actuators(self) -> list[str]:
        """The actuators, in the order of :meth:`input_map`'s last axis."""
    @property
    def springs(self) -> list[str]:
        """The names of the model's springs."""
    @property
    def points(self) -> list[str]:
        """The named points, the keys of :meth:`point_positions`."""
    def with_params(self, **values: float) -> Model:
        """A copy with given parameters changed, e.g. ``with_params(m=45.0)``."""
    def __reduce__(self) -> tuple[Any, ...]:
        """Pickled as its absolute file path, backend and given parameters' values."""
    def mass_matrix(self, q: npt.ArrayLike, *, out: _Array | None = None) -> _Array:
        """M(q): q (..., n) -> (..., n, n)."""
    def bias(
        self, q: npt.ArrayLike, qd: npt.ArrayLike, *, out: _Array | None = None
    ) -> _Array:
        """h(q, q̇) = h_v + h_g: q, qd (..., n) -> (..., n)."""
    def velocity_bias(
        self, q: npt.ArrayLike, qd: npt.ArrayLike, *, out: _Array | None = None
    ) -> _Array:
        """h_v(q, q̇), the velocity part of h: q, qd (..., n) -> (..., n)."""
    def gravity_bias(self, q: npt.ArrayLike, *, out: _Array | None = None) -> _Array:
        """h_g(q), the gravity part of h: q (..., n) -> (..., n)."""
    def mass_matrix_and_bias(
        self,
        q: npt.ArrayLike,
        qd: npt.ArrayLike,
        *,
        out: tuple[_Array, _Array] | None = None,
    ) -> tuple[_Array, _Array]:
        """(M, h) from one call: q, qd (..., n) -> ((..., n, n), (..., n)); many states come back
        as two views of one array; ``out=(M, h)``: C-contiguous arrays to write into."""
    def input_map(self, q: npt.ArrayLike, *, out: _Array | None = None) -> _Array:
        """B(q), generalized force per unit actuator: q (..., n) -> (..., n, actuators)."""
    def inverse_dynamics(
        self,
        q: npt.ArrayLike,
        qd: npt.ArrayLike,
        qdd: npt.ArrayLike,
        *,
        out: _Array | None = None,
    ) -> _Array:
        """τ = M(q)·q̈ + h(q, q̇): q, qd, qdd (..., n) -> (..., n)."""
    def inverse_dynamics_derivatives(
        self, q: npt.ArrayLike, qd: npt.ArrayLike, qdd: npt.ArrayLike
    ) -> _InverseDynamicsDerivatives:
        """τ (..., n) and its exact derivatives d_dq, d_dqd, d_dqdd (..., n, n), d_dp (..., n, p)."""
    def kinetic_energy(
        self, q: npt.ArrayLike, qd: npt.ArrayLike, *, out: _Array | None = None
    ) -> _Array:
        """T(q, q̇): q, qd (..., n) -> (...) (a 0-d array for one state)."""
    def potential_energy(self, q: npt.ArrayLike, *, out: _Array | None = None) -> _Array:
        """V(q), gravity and springs: q (..., n) -> (...) (a 0-d array for one state)."""
    def point_positions(self, q: npt.ArrayLike) -> dict[str, _Array]:
        """Every named point's world [x, y] by name: q (..., n) -> each (..., 2)."""
    def phase(self, name: str) -> Phase:
        """The phase ``name`` (one of :attr:`phases`); a wrong name raises ArgumentError."""

@final
class Phase:
    """A phase of a model (its contacts and loops), from :meth:`Model.phase`."""

    @property
    def name(self) -> str:
        """The phase's name in the model file."""
    @property
    def reactions(self) -> list[str]:
        """The phase's reactions (constraint forces and moments), the keys of ``solve``'s."""
    @property
    def closed_form(self) -> bool:
        """Whether torques and reactions have a closed form (exact, residual 0)."""
    def solve(
        self, q: npt.ArrayLike, qd: npt.ArrayLike, qdd: npt.ArrayLike
    ) -> _PhaseSolution:
        """Torques and reactions the motion needs: q, qd, qdd (..., n) -> each (...)."""
    def derivatives(
        self, q: npt.ArrayLike, qd: npt.ArrayLike, qdd: npt.ArrayLike
    ) -> _PhaseDerivatives:
        """Exact derivatives of ``solve``'s loads: dq, dqd, dqdd (..., n), dp (..., p)."""

def load(path: _Path, backend: str = "auto") -> Model:
    """The model file at ``path``; backend ``"auto"``, ``"compiled"`` or ``"interpreted"``."""

def argument_error(argument: str, message: str) -> ArgumentError:
    """The ``ArgumentError`` for a bad value of the keyword ``argument``, every attribute set."""

def run_command(words: Sequence[str]) -> str:
    """An ``exo`` command line's words (no program name) -> the JSON text ``--json`` prints."""

def feasibility_grid(
    model: Model,
    scenario: _Path | None,
    names: Sequence[str],
    rows: npt.ArrayLike,
) -> _FeasibilityGrid:
    """The scenario at every row of ``rows`` (float64, shape (rows, len(names))) -> each (rows,)."""
