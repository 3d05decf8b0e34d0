//! `exo derive MODEL.yaml [--format text|latex|rust] [--max-terms N]`: the derived equations of a model —
//! energies, mass matrix, biases, input map, and per phase the Lagrange equations, constraints
//! and closed-form reactions — or the Rust module generated from them.

use crate::failure::Failure;
use crate::report::output;
use codegen::mechanics::derive;
use codegen::mechanics::print::{Format, listing};
use model_spec::load_file;
use std::path::Path;

/// What to print.
pub enum Output {
    Listing(Format),
    Rust,
}

pub fn run(path: &Path, what: Output, max_terms: u64) -> Result<(), Failure> {
    let model = load_file(path)?;
    let derivation = crate::limits::derivation(&model, max_terms, || derive(&model))?
        .map_err(|diagnostic| Failure::in_model(&model, vec![diagnostic]))?;
    match what {
        Output::Listing(format) => output(&listing(&derivation, format)),
        Output::Rust => {
            let source = codegen::emit::emit_model(
                &model,
                &derivation,
                &model.source.path,
                &model.source.text,
            )
            .map_err(|error| Failure::from(format!("{}: {error}", model.source.path)))?;
            output(&source);
        }
    }
    Ok(())
}
