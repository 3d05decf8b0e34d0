//! `exo_dynamics.Phase`: one phase of a model (the contacts and loops it holds) and its
//! inverse dynamics: the actuator torques and constraint reactions a motion needs, by name,
//! closed form where the phase has one, else least squares on its mixed system.

use crate::errors;
use crate::model::{PyModel, array};
use crate::states::Input;
use exo_interface::PhaseId;
use exo_runtime::derivatives::load_derivatives;
use exo_runtime::inverse_dynamics::PhaseSolver;
use pyo3::prelude::*;
use pyo3::types::PyDict;
use rayon::prelude::*;

/// A phase of a model, from `Model.phase(name)`.
#[pyclass(frozen, module = "exo_dynamics._native", name = "Phase")]
pub struct PyPhase {
    model: Py<PyModel>,
    phase: PhaseId,
}

/// States per parallel chunk of a solve, each chunk with one solver's buffers.
const CHUNK: usize = 256;

impl PyPhase {
    pub fn new(model: &Bound<'_, PyModel>, name: &str) -> PyResult<PyPhase> {
        let phase = model.get().info().phase(name).map_err(|e| errors::argument("name", e))?;
        Ok(PyPhase { model: model.clone().unbind(), phase })
    }
}

#[pymethods]
impl PyPhase {
    /// The phase's name in the model file.
    #[getter]
    fn name(&self, py: Python<'_>) -> PyResult<String> {
        let info = self.model.bind(py).get().info();
        Ok(info.phase_info(self.phase).map_err(errors::model)?.name.to_string())
    }

    /// The phase's reactions (constraint forces and moments), in the order of its system.
    #[getter]
    fn reactions(&self, py: Python<'_>) -> PyResult<Vec<String>> {
        let info = self.model.bind(py).get().info();
        let phase = info.phase_info(self.phase).map_err(errors::model)?;
        Ok(phase.reactions.iter().map(|r| r.to_string()).collect())
    }

    /// Whether the phase's torques and reactions have a closed form (exact, residual 0).
    #[getter]
    fn closed_form(&self, py: Python<'_>) -> PyResult<bool> {
        let info = self.model.bind(py).get().info();
        Ok(info.phase_info(self.phase).map_err(errors::model)?.closed_form.is_some())
    }

    /// The torques and reactions the motion (q, q̇, q̈) needs in this phase: {"torques": {actuator:
    /// (...)}, "reactions": {reaction: (...)}, "residual": (...)}, the residual 0 in closed
    /// form, else |A·x − b| of the least-squares solve.
    fn solve<'py>(
        &self,
        py: Python<'py>,
        q: Input<'py>,
        qd: Input<'py>,
        qdd: Input<'py>,
    ) -> PyResult<Bound<'py, PyDict>> {
        let owner = self.model.bind(py).get();
        let (states, count) = owner.read(&[("q", &q), ("qd", &qd), ("qdd", &qdd)])?;
        let info = owner.info();
        let reaction_names = &info.phase_info(self.phase).map_err(errors::model)?.reactions;
        let (reactions, actuators) = (reaction_names.len(), info.actuators.len());
        let per_state = reactions + actuators + 1;
        let model = owner.model.as_ref();
        let phase = self.phase;
        let solved = py.detach(|| {
            for_states(
                count,
                per_state,
                || PhaseSolver::new(model, phase).map_err(|e| e.to_string()),
                |solver, k, out| {
                    let [q, qd, qdd] = [0, 1, 2].map(|a| states[a].state(k));
                    let (reaction_out, rest) = out.split_at_mut(reactions);
                    let (torque_out, residual) = rest.split_at_mut(actuators);
                    residual[0] = solver
                        .loads_into(None, [q, qd, qdd], reaction_out, torque_out)
                        .map_err(|e| e.to_string())?;
                    Ok(())
                },
            )
        });
        let out = solved.map_err(errors::model)?;
        let column =
            |k: usize| -> Vec<f64> { out.iter().skip(k).step_by(per_state).copied().collect() };
        let shape = states[0].shape(&[]);
        let dict = PyDict::new(py);
        let torques = PyDict::new(py);
        for (k, name) in info.actuators.iter().enumerate() {
            torques.set_item(&**name, array(py, shape.clone(), column(reactions + k))?)?;
        }
        let reactions_dict = PyDict::new(py);
        for (k, name) in reaction_names.iter().enumerate() {
            reactions_dict.set_item(&**name, array(py, shape.clone(), column(k))?)?;
        }
        dict.set_item("torques", torques)?;
        dict.set_item("reactions", reactions_dict)?;
        dict.set_item("residual", array(py, shape, column(reactions + actuators))?)?;
        Ok(dict)
    }

    /// The exact derivatives of the torques and reactions `solve` gives: {"torques": {actuator:
    /// {"dq", "dqd", "dqdd": (..., n), "dp": (..., given parameters)}}, "reactions": {…}}.
    fn derivatives<'py>(
        &self,
        py: Python<'py>,
        q: Input<'py>,
        qd: Input<'py>,
        qdd: Input<'py>,
    ) -> PyResult<Bound<'py, PyDict>> {
        let owner = self.model.bind(py).get();
        let (states, count) = owner.read(&[("q", &q), ("qd", &qd), ("qdd", &qdd)])?;
        let info = owner.info();
        let (n, given) = (info.coordinates.len(), info.given_parameters());
        let reaction_names = &info.phase_info(self.phase).map_err(errors::model)?.reactions;
        let loads = info.actuators.len() + reaction_names.len();
        let columns = 3 * n + given;
        let model = owner.model.as_ref();
        let phase = self.phase;
        let derived = py.detach(|| {
            for_states(
                count,
                loads * columns,
                || Ok(()),
                |(), k, out| {
                    let [q, qd, qdd] = [0, 1, 2].map(|a| states[a].state(k));
                    let derivatives =
                        load_derivatives(model, phase, [q, qd, qdd]).map_err(|e| e.to_string())?;
                    let (torques, reactions) = out.split_at_mut(derivatives.torques.len());
                    torques.copy_from_slice(&derivatives.torques);
                    reactions.copy_from_slice(&derivatives.reactions);
                    Ok(())
                },
            )
        });
        let out = derived.map_err(errors::model)?;
        let width = loads * columns;
        let block = |row: usize, from: usize, to: usize| -> Vec<f64> {
            out.chunks_exact(width.max(1))
                .flat_map(|state| &state[row * columns + from..row * columns + to])
                .copied()
                .collect()
        };
        let of_load = |row: usize| -> PyResult<Bound<'py, PyDict>> {
            let entry = PyDict::new(py);
            for (key, from, to) in
                [("dq", 0, n), ("dqd", n, 2 * n), ("dqdd", 2 * n, 3 * n), ("dp", 3 * n, columns)]
            {
                entry.set_item(
                    key,
                    array(py, states[0].shape(&[to - from]), block(row, from, to))?,
                )?;
            }
            Ok(entry)
        };
        let (torques, reactions) = (PyDict::new(py), PyDict::new(py));
        for (k, name) in info.actuators.iter().enumerate() {
            torques.set_item(&**name, of_load(k)?)?;
        }
        for (k, name) in reaction_names.iter().enumerate() {
            reactions.set_item(&**name, of_load(info.actuators.len() + k)?)?;
        }
        let dict = PyDict::new(py);
        dict.set_item("torques", torques)?;
        dict.set_item("reactions", reactions)?;
        Ok(dict)
    }

    fn __repr__(&self, py: Python<'_>) -> PyResult<String> {
        Ok(format!("<exo_dynamics.Phase `{}`>", self.name(py)?))
    }
}

/// `each` at every one of `count` states, `width` outputs per state, state after state, in
/// parallel chunks that each start with `init` (a solver's buffers, reused along the chunk).
/// An error names its state; a result that is not finite is one.
fn for_states<S>(
    count: usize,
    width: usize,
    init: impl Fn() -> Result<S, String> + Sync,
    each: impl Fn(&mut S, usize, &mut [f64]) -> Result<(), String> + Sync,
) -> Result<Vec<f64>, String> {
    let mut out = vec![0.0; count * width];
    if width == 0 {
        return Ok(out);
    }
    let chunk_of = |(chunk, out): (usize, &mut [f64])| -> Result<(), String> {
        let mut scratch = init()?;
        for (k, state_out) in out.chunks_exact_mut(width).enumerate() {
            let state = chunk * CHUNK + k;
            each(&mut scratch, state, state_out).map_err(|e| format!("state {state}: {e}"))?;
            if state_out.iter().any(|v| !v.is_finite()) {
                return Err(format!(
                    "state {state}: a result is not finite (a singular pose, or values too large)"
                ));
            }
        }
        Ok(())
    };
    if count <= CHUNK {
        // One chunk runs on the calling thread: a single state pays no hand-over.
        chunk_of((0, &mut out))?;
    } else {
        let chunks = out.par_chunks_mut(CHUNK * width).enumerate();
        crate::threads::in_pool(|| chunks.try_for_each(chunk_of))?;
    }
    Ok(out)
}
