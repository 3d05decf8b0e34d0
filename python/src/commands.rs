//! The `exo` commands as library calls: a command line's words in, its `--json` object out
//! (as JSON text, which the package reads into dicts and numpy arrays), its failure raised as
//! the package's exception. The commands run without the GIL.

use crate::errors;
use pyo3::prelude::*;

/// `run_command(["walk", "model.yaml", "--T", "0.7"])`: the JSON object `exo … --json` prints.
#[pyfunction]
pub fn run_command(py: Python<'_>, words: Vec<String>) -> PyResult<String> {
    let result = crate::threads::detached(py, || exo_cli::run_json(exo_generated::MODELS, words));
    match result {
        Ok(json) => Ok(json.to_string()),
        Err(failure) => Err(errors::from_failure(py, &failure)),
    }
}
