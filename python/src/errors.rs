//! The exceptions the package raises, and how the toolkit's failures become them: a model file
//! that does not load is a `ModelFileError` carrying every error with its file, line, column,
//! code and hint; a bad argument is an `ArgumentError`, a `ValueError` naming the argument;
//! anything else the toolkit refuses is an `ExoError`.

use exo_cli::{Code, Failure};
use pyo3::exceptions::{PyException, PyValueError};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};

pyo3::create_exception!(
    exo_dynamics,
    ExoError,
    PyException,
    "A request the toolkit refuses: its `errors` list each problem with `code`, `message`, `file`, `line`, `column`, `hint`; the first one's are attributes too."
);
pyo3::create_exception!(
    exo_dynamics,
    ModelFileError,
    ExoError,
    "A model or input file with mistakes: every one with its line, column, code and hint."
);
pyo3::create_exception!(
    exo_dynamics,
    ArgumentError,
    PyValueError,
    "A bad argument: `argument` names it (a keyword of the call, or the flag of the command)."
);

/// A failure of the toolkit as the exception of its kind, with its JSON form's fields: every
/// exception the package raises has `errors`, `file`, `line`, `column`, `code`, `hint` and
/// `argument` (the flag or keyword at fault, else `None`).
pub fn from_failure(py: Python<'_>, failure: &Failure) -> PyErr {
    let error = match failure {
        Failure::Model(_) => ModelFileError::new_err(failure.to_text()),
        Failure::Problem(problem) if problem.code == Code::Flag => {
            ArgumentError::new_err(failure.to_text())
        }
        Failure::Problem(problem) if problem.code == Code::Input => {
            ModelFileError::new_err(failure.to_text())
        }
        Failure::Problem(_) => ExoError::new_err(failure.to_text()),
    };
    // The attributes are filled from the same JSON object `--json` prints; if one cannot be
    // set the exception still carries its message.
    let _ = annotate(py, &error, &failure.to_json());
    error
}

fn annotate(py: Python<'_>, error: &PyErr, json: &serde_json::Value) -> PyResult<()> {
    let value = error.value(py);
    let file = json.get("file").and_then(|f| f.as_str());
    let errors = PyList::empty(py);
    for entry in json.get("errors").and_then(|e| e.as_array()).into_iter().flatten() {
        let item = PyDict::new(py);
        for key in ["code", "message", "line", "column", "hint", "flag"] {
            item.set_item(key, scalar(py, entry.get(key))?)?;
        }
        item.set_item("file", file)?;
        errors.append(item)?;
    }
    value.setattr("file", file)?;
    let first = json.get("errors").and_then(|e| e.get(0));
    for key in ["code", "line", "column", "hint"] {
        value.setattr(key, scalar(py, first.and_then(|f| f.get(key)))?)?;
    }
    let flag = first.and_then(|f| f.get("flag")).and_then(|f| f.as_str());
    value.setattr("argument", flag)?;
    value.setattr("errors", errors)?;
    Ok(())
}

/// A JSON string, integer or null as Python's.
fn scalar<'py>(py: Python<'py>, value: Option<&serde_json::Value>) -> PyResult<Bound<'py, PyAny>> {
    Ok(match value {
        Some(serde_json::Value::String(text)) => text.into_pyobject(py)?.into_any(),
        Some(serde_json::Value::Number(number)) => match number.as_u64() {
            Some(whole) => whole.into_pyobject(py)?.into_any(),
            None => number.as_f64().into_pyobject(py)?.into_any(),
        },
        _ => py.None().into_bound(py),
    })
}

/// A bad value of the call's argument `argument`: code `argument`, no file.
pub fn argument(argument: &str, message: impl std::fmt::Display) -> PyErr {
    let message = format!("{argument}: {message}");
    single(ArgumentError::new_err(message.clone()), "argument", &message, Some(argument))
}

/// A model's refusal (a function it cannot evaluate there, a value that is not finite): code
/// `request`, as the commands report it.
pub fn model(error: impl std::fmt::Display) -> PyErr {
    let message = error.to_string();
    single(ExoError::new_err(message.clone()), "request", &message, None)
}

/// `error` with the attributes of one problem of `code`, outside any file.
fn single(error: PyErr, code: &str, message: &str, flag: Option<&str>) -> PyErr {
    let json = serde_json::json!({
        "file": null,
        "errors": [{"code": code, "message": message, "flag": flag}],
    });
    Python::attach(|py| {
        let _ = annotate(py, &error, &json);
    });
    error
}

/// `argument_error(argument, message)`: the `ArgumentError` the package's Python code raises
/// for its own keywords, with the attributes of every other.
#[pyfunction]
pub fn argument_error(py: Python<'_>, argument: &str, message: &str) -> Py<PyAny> {
    self::argument(argument, message).into_value(py).into_any()
}
