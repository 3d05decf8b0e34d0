//! `exo derive MODEL.yaml [--format text|latex]`: the derived equations of a model — energies,
//! mass matrix, biases, input map, and per phase the Lagrange equations, constraints and
//! closed-form reactions.

use crate::report::Failure;
use codegen::mechanics::derive;
use codegen::mechanics::print::{Format, listing};
use model_spec::{LoadError, load_file};
use std::path::Path;

pub fn run(path: &Path, format: Format) -> Result<(), Failure> {
    let model = load_file(path).map_err(|error| Failure::Model { error, json: false })?;
    let derivation = derive(&model).map_err(|diagnostic| Failure::Model {
        error: LoadError {
            file: model.source.path.clone(),
            source: model.source.text.clone(),
            diagnostics: vec![diagnostic],
        },
        json: false,
    })?;
    print!("{}", listing(&derivation, format));
    Ok(())
}
