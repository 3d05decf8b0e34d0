//! `exo_dynamics._native`: the toolkit's runtime behind a Python module. A model file is
//! opened as the `exo` command opens it (the compiled code of `exo-generated` when a built
//! module has its structure, else the interpreter), its functions are evaluated over numpy
//! arrays of states in Rust with the GIL released, and the commands run as library calls
//! that return their `--json` object. The Python package `exo_dynamics` (`python/exo_dynamics`)
//! wraps this module with the commands' keyword arguments, the design studies on executors and
//! the type stubs.

mod batch;
mod commands;
mod errors;
mod grid;
mod model;
mod phase;
mod states;
mod threads;

use pyo3::prelude::*;

#[pymodule]
fn _native(module: &Bound<'_, PyModule>) -> PyResult<()> {
    let py = module.py();
    module.add("ExoError", py.get_type::<errors::ExoError>())?;
    module.add("ModelFileError", py.get_type::<errors::ModelFileError>())?;
    module.add("ArgumentError", py.get_type::<errors::ArgumentError>())?;
    module.add_class::<model::PyModel>()?;
    module.add_class::<phase::PyPhase>()?;
    module.add_function(wrap_pyfunction!(model::load, module)?)?;
    module.add_function(wrap_pyfunction!(errors::argument_error, module)?)?;
    module.add_function(wrap_pyfunction!(commands::run_command, module)?)?;
    module.add_function(wrap_pyfunction!(grid::feasibility_grid, module)?)?;
    module.add("compiled_models", model::compiled_model_names())?;
    Ok(())
}
