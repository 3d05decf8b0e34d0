//! `exo_dynamics.Phase`: one phase of a model (the contacts and loops it holds) and its
//! inverse dynamics: the actuator torques and constraint reactions a motion needs, by name,
//! closed form where the phase has one, else least squares on its mixed system.

use crate::errors;
use crate::model::{PyModel, array};
use crate::states::Input;
use exo_interface::{Model, PhaseId, Text};
use exo_runtime::derivatives::load_derivatives;
use exo_runtime::inverse_dynamics::PhaseSolver;
use pyo3::prelude::*;
use pyo3::types::PyDict;
use rayon::prelude::*;
use std::ops::Range;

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
        let (actuators, loads) =
            (info.actuators.len(), info.actuators.len() + reaction_names.len());
        let model = owner.model.as_ref();
        let phase = self.phase;
        let parts = [0, 1, 2].map(|a| states[a].values.as_slice());
        let solved = py.detach(|| solved_states(model, phase, parts, count));
        let [torques, reactions, residuals] = solved.map_err(errors::model)?;
        let shape = states[0].shape(&[]);
        let column = |row: usize| {
            let values = match row.checked_sub(actuators) {
                None => gather(&torques, actuators, row..row + 1),
                Some(r) => gather(&reactions, loads - actuators, r..r + 1),
            };
            array(py, shape.clone(), values)
        };
        let dict = by_load(py, &info.actuators, reaction_names, |row| Ok(column(row)?.into_any()))?;
        dict.set_item("residual", array(py, shape.clone(), residuals)?)?;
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
        let of_load = |row: usize| -> PyResult<Bound<'py, PyAny>> {
            let entry = PyDict::new(py);
            for (key, from, to) in
                [("dq", 0, n), ("dqd", n, 2 * n), ("dqdd", 2 * n, 3 * n), ("dp", 3 * n, columns)]
            {
                let values = gather(&out, width, row * columns + from..row * columns + to);
                entry.set_item(key, array(py, states[0].shape(&[to - from]), values)?)?;
            }
            Ok(entry.into_any())
        };
        by_load(py, &info.actuators, reaction_names, of_load)
    }

    fn __repr__(&self, py: Python<'_>) -> PyResult<String> {
        Ok(format!("<exo_dynamics.Phase `{}`>", self.name(py)?))
    }
}

/// {"torques": {actuator: entry(k)}, "reactions": {reaction: entry(actuators + r)}}: a phase's
/// loads by name, from rows laid out as every result here is, the torques first.
fn by_load<'py>(
    py: Python<'py>,
    actuators: &[Text],
    reactions: &[Text],
    mut entry: impl FnMut(usize) -> PyResult<Bound<'py, PyAny>>,
) -> PyResult<Bound<'py, PyDict>> {
    let (torques, reactions_dict) = (PyDict::new(py), PyDict::new(py));
    for (k, name) in actuators.iter().enumerate() {
        torques.set_item(&**name, entry(k)?)?;
    }
    for (k, name) in reactions.iter().enumerate() {
        reactions_dict.set_item(&**name, entry(actuators.len() + k)?)?;
    }
    let dict = PyDict::new(py);
    dict.set_item("torques", torques)?;
    dict.set_item("reactions", reactions_dict)?;
    Ok(dict)
}

/// The values `range` of every state's `width` in `values`, state after state.
fn gather(values: &[f64], width: usize, range: Range<usize>) -> Vec<f64> {
    let mut part = Vec::with_capacity(values.len() / width.max(1) * range.len());
    for state in values.chunks_exact(width.max(1)) {
        part.extend_from_slice(&state[range.clone()]);
    }
    part
}

/// The torques, reactions and residuals of a phase at `count` states (`states` as a batched
/// call reads them), each state after state, in parallel chunks of [`CHUNK`] states, each
/// chunk one batched solve (`PhaseSolver::loads_of_states`). An error names its state, the
/// first in order among the chunks that failed.
fn solved_states(
    model: &dyn Model,
    phase: PhaseId,
    states: [&[f64]; 3],
    count: usize,
) -> Result<[Vec<f64>; 3], String> {
    let info = model.info();
    let n = info.coordinates.len();
    let actuators = info.actuators.len();
    let reaction_count = info.phase_info(phase).map_err(|e| e.to_string())?.reactions.len();
    let solve_chunk = |chunk: usize| -> Result<[Vec<f64>; 3], String> {
        let mut solver = PhaseSolver::new(model, phase).map_err(|e| e.to_string())?;
        let span = chunk * CHUNK..count.min((chunk + 1) * CHUNK);
        let widths = [actuators, reaction_count, 1];
        let [mut torques, mut reactions, mut residuals] =
            widths.map(|width| vec![0.0; width * span.len()]);
        let part = states.map(|values| &values[span.start * n..span.end * n]);
        solver.loads_of_states(None, part, &mut reactions, &mut torques, &mut residuals).map_err(
            |unsolved| format!("state {}: {}", span.start + unsolved.state, unsolved.error),
        )?;
        Ok([torques, reactions, residuals])
    };
    let chunks = count.div_ceil(CHUNK);
    let parts: Vec<Result<[Vec<f64>; 3], String>> = if chunks <= 1 {
        // One chunk runs on the calling thread: a single state pays no hand-over.
        vec![solve_chunk(0)]
    } else {
        crate::threads::in_pool(|| (0..chunks).into_par_iter().map(solve_chunk).collect())
    };
    let mut solved: [Vec<f64>; 3] = Default::default();
    for part in parts {
        for (all, values) in solved.iter_mut().zip(part?) {
            all.extend(values);
        }
    }
    Ok(solved)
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
