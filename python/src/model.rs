//! `exo_dynamics.Model`: a model file opened behind the interface, its names as the file
//! spells them, and its functions over arrays of states. Every function takes q (and q̇, q̈)
//! of shape (..., n) and returns its result with the same leading axes: M of shape
//! (..., n, n), h of shape (..., n), an energy of shape (...).

use crate::batch;
use crate::errors;
use crate::phase::PyPhase;
use crate::states::{Input, States};
use exo_cli::BackendChoice;
use exo_interface::{Function, Model, ModelInfo, ParameterId};
use numpy::ndarray::{ArrayD, IxDyn};
use numpy::{IntoPyArray, PyArrayDyn, PyArrayMethods, PyUntypedArrayMethods};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PySlice, PyTuple};

/// The compiled code this package carries: the models of `model-spec/models` at build time.
pub fn compiled_model_names() -> Vec<&'static str> {
    exo_generated::MODELS.iter().map(|model| model.name).collect()
}

/// A model file's equations, compiled or interpreted.
#[pyclass(frozen, module = "exo_dynamics._native", name = "Model")]
pub struct PyModel {
    pub model: Box<dyn Model>,
    /// The file it was loaded from, and the backend asked for: what a copy in another process
    /// (pickling, for an executor) opens again.
    path: String,
    choice: String,
    note: String,
}

/// `load(path, backend="auto")`: the model file at `path`, opened as `exo` opens it.
#[pyfunction]
#[pyo3(signature = (path, backend = "auto"))]
pub fn load(py: Python<'_>, path: std::path::PathBuf, backend: &str) -> PyResult<PyModel> {
    let choice = match backend {
        "auto" => BackendChoice::Auto,
        "compiled" => BackendChoice::Compiled,
        "interpreted" => BackendChoice::Interpreted,
        other => {
            return Err(errors::argument(
                "backend",
                format!("`{other}`: give \"auto\", \"compiled\" or \"interpreted\""),
            ));
        }
    };
    // Interpreting a large model derives its equations first: seconds, without the GIL.
    let opened =
        crate::threads::detached(py, || exo_cli::open_model(exo_generated::MODELS, &path, choice));
    let (model, note) = opened.map_err(|failure| errors::from_failure(py, &failure))?;
    Ok(PyModel { model, path: path.display().to_string(), choice: backend.to_string(), note })
}

impl PyModel {
    pub fn info(&self) -> &ModelInfo {
        self.model.info()
    }

    /// `function` over the states of `arguments` (q, then q̇, then q̈ as the function reads
    /// them), `trailing` the shape of one state's result.
    fn evaluate<'py>(
        &self,
        py: Python<'py>,
        function: Function,
        arguments: &[(&str, &Input<'py>)],
        (trailing, out): (&[usize], Option<Array<'py>>),
        what: &str,
    ) -> PyResult<Array<'py>> {
        let size = trailing.iter().product();
        let parts = ([(trailing, 0..size)], out.map(|out| [out]));
        let [whole] = self.evaluate_parts(py, function, arguments, size, parts, what)?;
        Ok(whole)
    }

    /// `function` over the states of `arguments`, `size` values per state, as one array per
    /// part: the values of its range of each state's result, of its trailing shape. Without
    /// `out` the parts are views of one array of the whole results (M and h of one state side
    /// by side, as the call writes them: nothing is copied apart); with `out`, numpy's `out=`,
    /// they are written into the caller's arrays, for repeated calls without allocation.
    fn evaluate_parts<'py, const K: usize>(
        &self,
        py: Python<'py>,
        function: Function,
        arguments: &[(&str, &Input<'py>)],
        size: usize,
        (parts, out): Outputs<'_, 'py, K>,
        what: &str,
    ) -> PyResult<[Array<'py>; K]> {
        let (states, count) = self.read(arguments)?;
        let leading = states.first().ok_or_else(|| errors::argument("q", "missing"))?;
        let shapes = parts.each_ref().map(|(trailing, _)| leading.shape(trailing));
        let slices = [0, 1, 2].map(|k| states.get(k).map_or(&[][..], |s| &s.values[..]));
        let model = self.model.as_ref();
        let arrays = match out {
            Some(arrays) => {
                for (array, shape) in arrays.iter().zip(&shapes) {
                    if !array.is_c_contiguous() {
                        let message = "not C-contiguous: give a C-contiguous float64 array";
                        return Err(errors::argument("out", message));
                    }
                    if array.shape() != &shape[..] {
                        let given = array.shape();
                        let message = format!("shape {given:?}; the result has shape {shape:?}");
                        return Err(errors::argument("out", message));
                    }
                }
                arrays
            }
            // Many states of several outputs: one array of the whole results, which the parts
            // view (copying M and h apart would cost as much as computing them).
            None if K > 1 && count > batch::CHUNK => {
                let whole = PyArrayDyn::<f64>::zeros(py, IxDyn(&leading.shape(&[size])), false);
                {
                    let mut writer = whole.readwrite();
                    let out = writer.as_slice_mut().map_err(errors::model)?;
                    let part = vec![batch::Part { range: 0..size, out }];
                    let counts = (count, size);
                    py.detach(|| batch::evaluate(model, function, slices, counts, part, what))?;
                }
                let every = pyo3::types::PyEllipsis::get(py);
                let mut views = Vec::with_capacity(K);
                for ((_, range), shape) in parts.iter().zip(&shapes) {
                    let (start, end) = (range.start as isize, range.end as isize);
                    let columns = whole.get_item((every, PySlice::new(py, start, end, 1)))?;
                    let view = columns.call_method1("reshape", (PyTuple::new(py, shape)?,))?;
                    views.push(view.extract()?);
                }
                return views.try_into().map_err(|_| errors::model("a part of the result"));
            }
            // Few states, or one output: arrays of their own shapes, written in place.
            None => {
                shapes.each_ref().map(|shape| PyArrayDyn::<f64>::zeros(py, IxDyn(shape), false))
            }
        };
        let mut writers = Vec::with_capacity(K);
        for array in &arrays {
            writers.push(array.try_readwrite().map_err(|e| errors::argument("out", e))?);
        }
        let mut outs = Vec::with_capacity(K);
        for (writer, (_, range)) in writers.iter_mut().zip(&parts) {
            // Every array here is C-contiguous: checked above, or made so.
            let out = writer.as_slice_mut().map_err(errors::model)?;
            outs.push(batch::Part { range: range.clone(), out });
        }
        py.detach(|| batch::evaluate(model, function, slices, (count, size), outs, what))?;
        drop(writers);
        Ok(arrays)
    }

    /// The arguments' states, checked against the model and against q's leading shape.
    pub fn read(&self, arguments: &[(&str, &Input<'_>)]) -> PyResult<(Vec<States>, usize)> {
        let mut states: Vec<States> = Vec::with_capacity(arguments.len());
        for (name, array) in arguments {
            let read = States::read(name, array, self.info())?;
            states.push(match states.first() {
                Some(first) => read.matching(name, first)?,
                None => read,
            });
        }
        let count = states.first().map_or(0, |s| s.count);
        Ok((states, count))
    }

    fn n(&self) -> usize {
        self.info().coordinates.len()
    }
}

/// A result array.
type Array<'py> = Bound<'py, PyArrayDyn<f64>>;

/// The outputs of one call: each part's trailing shape and range of a state's values, and the
/// caller's arrays to write them into, if given.
type Outputs<'a, 'py, const K: usize> =
    ([(&'a [usize], std::ops::Range<usize>); K], Option<[Array<'py>; K]>);

/// `values` as an array of `shape`.
pub fn array(py: Python<'_>, shape: Vec<usize>, values: Vec<f64>) -> PyResult<Array<'_>> {
    let array = ArrayD::from_shape_vec(IxDyn(&shape), values)
        .map_err(|error| errors::model(format!("an output of shape {shape:?}: {error}")))?;
    Ok(array.into_pyarray(py))
}

#[pymethods]
impl PyModel {
    /// The model's name in its file.
    #[getter]
    fn name(&self) -> &str {
        &self.info().name
    }

    /// The file it was loaded from.
    #[getter]
    fn path(&self) -> &str {
        &self.path
    }

    /// "compiled" or "interpreted": which code evaluates it.
    #[getter]
    fn backend(&self) -> &'static str {
        self.model.backend().name()
    }

    /// Why that code: the note `exo` prints on standard error.
    #[getter]
    fn note(&self) -> &str {
        &self.note
    }

    /// The generalized coordinates, in the order of every array's last axis.
    #[getter]
    fn coordinates(&self) -> Vec<String> {
        self.info().coordinates.iter().map(|c| c.name.to_string()).collect()
    }

    /// Every parameter, given and derived, by name: its value now.
    #[getter]
    fn parameters<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let dict = PyDict::new(py);
        for (info, value) in self.info().parameters.iter().zip(self.model.parameter_values()) {
            dict.set_item(&*info.name, value)?;
        }
        Ok(dict)
    }

    /// The given parameters whose value differs from the file's, by name: what `with_params`
    /// changed (the commands pass them on as `--params`).
    #[getter]
    fn changed_parameters<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let dict = PyDict::new(py);
        for (info, &value) in self.info().parameters.iter().zip(self.model.parameter_values()) {
            if let exo_interface::ParameterSource::Given { file_value, .. } = info.source
                && value != file_value
            {
                dict.set_item(&*info.name, value)?;
            }
        }
        Ok(dict)
    }

    /// The parameters the file gives (those `with_params` may change), in the order of the
    /// columns of the parameter derivatives.
    #[getter]
    fn given_parameters(&self) -> Vec<String> {
        self.info().given_parameter_names().into_iter().map(String::from).collect()
    }

    /// The phases (sets of contacts and loops held), by name, as `phase` takes them.
    #[getter]
    fn phases(&self) -> Vec<String> {
        self.info().phases.iter().map(|p| p.name.to_string()).collect()
    }

    /// The contacts, by name.
    #[getter]
    fn contacts(&self) -> Vec<String> {
        self.info().contacts.iter().map(|c| c.name.to_string()).collect()
    }

    /// The actuators, in the order of the input map's columns and of a phase's torques.
    #[getter]
    fn actuators(&self) -> Vec<String> {
        self.info().actuators.iter().map(|a| a.to_string()).collect()
    }

    /// The springs, by name.
    #[getter]
    fn springs(&self) -> Vec<String> {
        self.info().springs.iter().map(|s| s.to_string()).collect()
    }

    /// The named points, in the order of `point_positions`.
    #[getter]
    fn points(&self) -> Vec<String> {
        self.info().points.iter().map(|p| p.to_string()).collect()
    }

    /// A copy with given parameters changed: `model.with_params(m=45.0, l=0.42)`.
    #[pyo3(signature = (**values))]
    fn with_params(&self, values: Option<&Bound<'_, PyDict>>) -> PyResult<PyModel> {
        let mut changes: Vec<(ParameterId, f64)> = Vec::new();
        let given = self.info().given_parameter_names();
        for (name, value) in values.into_iter().flat_map(|v| v.iter()) {
            let name: String = name.extract()?;
            let value: f64 = value
                .extract()
                .map_err(|_| errors::argument(&name, "a parameter's value must be a number"))?;
            if !given.contains(&name.as_str()) {
                let known = self.info().parameter(&name).is_ok();
                let why = match known {
                    true => "a derived parameter: it follows from the given ones".to_string(),
                    false => exo_interface::names::unknown_name(&name, "given parameter", &given),
                };
                return Err(errors::argument(&name, why));
            }
            let id = self.info().parameter(&name).map_err(|e| errors::argument(&name, e))?;
            if !value.is_finite() {
                return Err(errors::argument(&name, format!("{value}: must be finite")));
            }
            changes.push((id, value));
        }
        let mut model = self.model.clone_box();
        model.set_parameters(&changes).map_err(|e| errors::argument("with_params", e))?;
        Ok(PyModel {
            model,
            path: self.path.clone(),
            choice: self.choice.clone(),
            note: self.note.clone(),
        })
    }

    /// Pickled as its file, backend and given parameters' values, so that an executor's
    /// worker opens the same model.
    fn __reduce__<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyTuple>> {
        let restore = py.import("exo_dynamics")?.getattr("_restore")?;
        let given = PyDict::new(py);
        for (info, value) in self.info().parameters.iter().zip(self.model.parameter_values()) {
            if info.given_place().is_some() {
                given.set_item(&*info.name, value)?;
            }
        }
        // Absolute, so that a worker started elsewhere opens the same file.
        let path = std::path::absolute(&self.path).map_err(|e| errors::argument("path", e))?;
        let arguments = (path.display().to_string(), self.choice.clone(), given);
        PyTuple::new(py, [restore.into_any(), arguments.into_pyobject(py)?.into_any()])
    }

    fn __repr__(&self) -> String {
        format!(
            "<exo_dynamics.Model `{}` from {} ({}, {} coordinates)>",
            self.info().name,
            self.path,
            self.backend(),
            self.n()
        )
    }

    /// M(q), shape (..., n, n); into `out` if given.
    #[pyo3(signature = (q, *, out = None))]
    fn mass_matrix<'py>(
        &self,
        py: Python<'py>,
        q: Input<'py>,
        out: Option<Array<'py>>,
    ) -> PyResult<Array<'py>> {
        let n = self.n();
        self.evaluate(py, Function::MassMatrix, &[("q", &q)], (&[n, n], out), "the mass matrix")
    }

    /// h(q, q̇) = h_v + h_g, shape (..., n): M·q̈ + h = Bu + Jᵀλ + springs; into `out` if given.
    #[pyo3(signature = (q, qd, *, out = None))]
    fn bias<'py>(
        &self,
        py: Python<'py>,
        q: Input<'py>,
        qd: Input<'py>,
        out: Option<Array<'py>>,
    ) -> PyResult<Array<'py>> {
        let n = self.n();
        self.evaluate(py, Function::Bias, &[("q", &q), ("qd", &qd)], (&[n], out), "the bias")
    }

    /// h_v(q, q̇), the velocity part of h, shape (..., n); into `out` if given.
    #[pyo3(signature = (q, qd, *, out = None))]
    fn velocity_bias<'py>(
        &self,
        py: Python<'py>,
        q: Input<'py>,
        qd: Input<'py>,
        out: Option<Array<'py>>,
    ) -> PyResult<Array<'py>> {
        let (n, what) = (self.n(), "the velocity bias");
        self.evaluate(py, Function::VelocityBias, &[("q", &q), ("qd", &qd)], (&[n], out), what)
    }

    /// h_g(q), the gravity part of h, shape (..., n); into `out` if given.
    #[pyo3(signature = (q, *, out = None))]
    fn gravity_bias<'py>(
        &self,
        py: Python<'py>,
        q: Input<'py>,
        out: Option<Array<'py>>,
    ) -> PyResult<Array<'py>> {
        let (n, what) = (self.n(), "the gravity bias");
        self.evaluate(py, Function::GravityBias, &[("q", &q)], (&[n], out), what)
    }

    /// (M, h) from one call that shares the state's sines and products; into `out`, a pair
    /// (M, h), if given.
    #[pyo3(signature = (q, qd, *, out = None))]
    fn mass_matrix_and_bias<'py>(
        &self,
        py: Python<'py>,
        q: Input<'py>,
        qd: Input<'py>,
        out: Option<(Array<'py>, Array<'py>)>,
    ) -> PyResult<(Array<'py>, Array<'py>)> {
        let n = self.n();
        let arguments = [("q", &q), ("qd", &qd)];
        let parts = [(&[n, n][..], 0..n * n), (&[n][..], n * n..n * n + n)];
        let out = out.map(|(mass, bias)| [mass, bias]);
        let what = "the mass matrix or the bias";
        let function = Function::MassMatrixAndBias;
        let [mass, bias] =
            self.evaluate_parts(py, function, &arguments, n * n + n, (parts, out), what)?;
        Ok((mass, bias))
    }

    /// B(q), shape (..., n, actuators): the generalized forces per unit of each actuator;
    /// into `out` if given.
    #[pyo3(signature = (q, *, out = None))]
    fn input_map<'py>(
        &self,
        py: Python<'py>,
        q: Input<'py>,
        out: Option<Array<'py>>,
    ) -> PyResult<Array<'py>> {
        let shape = [self.n(), self.info().actuators.len()];
        self.evaluate(py, Function::InputMap, &[("q", &q)], (&shape, out), "the input map")
    }

    /// τ = M(q)·q̈ + h(q, q̇), shape (..., n): the generalized forces the motion needs; into
    /// `out` if given.
    #[pyo3(signature = (q, qd, qdd, *, out = None))]
    fn inverse_dynamics<'py>(
        &self,
        py: Python<'py>,
        q: Input<'py>,
        qd: Input<'py>,
        qdd: Input<'py>,
        out: Option<Array<'py>>,
    ) -> PyResult<Array<'py>> {
        let (n, what) = (self.n(), "the inverse dynamics");
        let arguments = [("q", &q), ("qd", &qd), ("qdd", &qdd)];
        self.evaluate(py, Function::InverseDynamics, &arguments, (&[n], out), what)
    }

    /// The exact derivatives of τ = M·q̈ + h: {"tau", "d_dq", "d_dqd", "d_dqdd" (= M), each
    /// (..., n, n) but tau (..., n), and "d_dp" (..., n, given parameters)}.
    fn inverse_dynamics_derivatives<'py>(
        &self,
        py: Python<'py>,
        q: Input<'py>,
        qd: Input<'py>,
        qdd: Input<'py>,
    ) -> PyResult<Bound<'py, PyDict>> {
        let (n, given) = (self.n(), self.info().given_parameters());
        let arguments = [("q", &q), ("qd", &qd), ("qdd", &qdd)];
        let dict = PyDict::new(py);
        let tau = self.evaluate(py, Function::InverseDynamics, &arguments, (&[n], None), "τ")?;
        dict.set_item("tau", tau)?;
        let function = Function::InverseDynamicsStateDerivatives;
        let parts = [(&[n, n][..], 0..n * n), (&[n, n][..], n * n..2 * n * n)];
        let [by_q, by_qd] = self.evaluate_parts(
            py,
            function,
            &arguments,
            2 * n * n,
            (parts, None),
            "∂τ/∂q or ∂τ/∂q̇",
        )?;
        dict.set_item("d_dq", by_q)?;
        dict.set_item("d_dqd", by_qd)?;
        let mass =
            self.evaluate(py, Function::MassMatrix, &arguments[..1], (&[n, n], None), "M")?;
        dict.set_item("d_dqdd", mass)?;
        let function = Function::InverseDynamicsParameterDerivatives;
        let by_parameter = self.evaluate(py, function, &arguments, (&[n, given], None), "∂τ/∂p")?;
        dict.set_item("d_dp", by_parameter)?;
        Ok(dict)
    }

    /// The kinetic energy T(q, q̇), shape (...); into `out` if given.
    #[pyo3(signature = (q, qd, *, out = None))]
    fn kinetic_energy<'py>(
        &self,
        py: Python<'py>,
        q: Input<'py>,
        qd: Input<'py>,
        out: Option<Array<'py>>,
    ) -> PyResult<Array<'py>> {
        let what = "the kinetic energy";
        self.evaluate(py, Function::KineticEnergy, &[("q", &q), ("qd", &qd)], (&[], out), what)
    }

    /// The potential energy V(q) (gravity and springs), shape (...); into `out` if given.
    #[pyo3(signature = (q, *, out = None))]
    fn potential_energy<'py>(
        &self,
        py: Python<'py>,
        q: Input<'py>,
        out: Option<Array<'py>>,
    ) -> PyResult<Array<'py>> {
        let what = "the potential energy";
        self.evaluate(py, Function::PotentialEnergy, &[("q", &q)], (&[], out), what)
    }

    /// Every named point's world [x, y], by name, each of shape (..., 2).
    fn point_positions<'py>(&self, py: Python<'py>, q: Input<'py>) -> PyResult<Bound<'py, PyDict>> {
        let points = self.info().points.len();
        let what = "the point positions";
        let trailing = [points, 2];
        let function = Function::PointPositions;
        let all = self.evaluate(py, function, &[("q", &q)], (&trailing, None), what)?;
        let dict = PyDict::new(py);
        let every = pyo3::types::PySlice::full(py);
        for (k, name) in self.info().points.iter().enumerate() {
            // all[..., k, :], a view of the one array.
            let index = (pyo3::types::PyEllipsis::get(py), k, every.clone());
            dict.set_item(&**name, all.get_item(index)?)?;
        }
        Ok(dict)
    }

    /// The phase `name`: its reactions and its inverse dynamics.
    fn phase(slf: &Bound<'_, PyModel>, name: &str) -> PyResult<PyPhase> {
        PyPhase::new(slf, name)
    }
}
