//! `exo derive MODEL.yaml [--format text|latex|rust] [--max-terms N]`: the derived equations of a model —
//! energies, mass matrix, biases, input map, and per phase the Lagrange equations, constraints
//! and closed-form reactions — or the Rust module generated from them.

use crate::failure::{Failure, Problem};
use crate::report::Findings;
use exo_codegen::mechanics::derive;
use exo_codegen::mechanics::print::{Format, listing};
use serde_json::json;
use std::path::PathBuf;

/// `exo derive`'s arguments.
#[derive(clap::Args)]
pub struct Args {
    /// The model file (YAML).
    model: PathBuf,
    /// `text` (readable, what the snapshots pin), `latex`, or `rust` (the generated module).
    #[arg(long, value_enum, default_value = "text")]
    format: DeriveFormat,
    /// Refuse a derivation predicted to exceed this many terms of the kinetic energy
    /// (default 2e6; see `--max-terms` of the evaluating commands).
    #[arg(long, value_name = "N", default_value_t = crate::backend::MAX_TERMS, allow_hyphen_values = true)]
    max_terms: u64,
}

/// `--format`.
#[derive(Clone, Copy, clap::ValueEnum)]
enum DeriveFormat {
    Text,
    Latex,
    Rust,
}

/// What to print.
enum Output {
    Listing(Format),
    Rust,
}

/// Prints the equations; with `json`, one object holding them as `text`.
pub fn run(args: &Args) -> Result<Findings, Failure> {
    let (what, format_name) = match args.format {
        DeriveFormat::Text => (Output::Listing(Format::Text), "text"),
        DeriveFormat::Latex => (Output::Listing(Format::Latex), "latex"),
        DeriveFormat::Rust => (Output::Rust, "rust"),
    };
    let max_terms = args.max_terms;
    let model = crate::limits::load_model(&args.model)?;
    let in_model = |diagnostic| Failure::in_model(&model, vec![diagnostic]);
    // A listing prints the equations in the model's coordinates; the Rust module needs only
    // what it evaluates (for a joint-angle chain without phases, its absolute-angle form).
    let terms = match what {
        Output::Listing(_) => exo_codegen::mechanics::size::kinetic_energy_terms(&model),
        Output::Rust => exo_codegen::mechanics::size::evaluated_terms(&model),
    };
    if terms > max_terms as f64 {
        let too_large = exo_codegen::open::OpenError::TooLarge { terms, limit: max_terms };
        return Err(crate::backend::failure(&model, too_large));
    }
    let spinner = (terms > exo_codegen::open::LONG_DERIVATION_TERMS).then(|| {
        crate::report::spinner(&format!("deriving `{}` (about {terms:.1e} terms)", model.name))
    });
    let derivation = derive(&model).map_err(in_model);
    if let Some(spinner) = spinner {
        spinner.finish_and_clear();
    }
    let derivation = derivation?;
    let text = match what {
        Output::Listing(format) => listing(&derivation, format).map_err(in_model)?,
        Output::Rust => exo_codegen::emit::emit_model(
            &model,
            &derivation,
            &model.source.path,
            &model.source.text,
        )
        .map_err(|error| Problem::request(format!("{}: {error}", model.source.path)))?,
    };
    let json = json!({ "model": model.name, "format": format_name, "text": text });
    Ok(Findings { text, json })
}
