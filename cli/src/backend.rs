//! Which code evaluates a model file. Compiled code is matched by the model's structure
//! (`exo_codegen::fingerprint`): a file that differs from a built one only in its numbers runs
//! the compiled module with the file's parameter values; any other valid file is derived
//! in-process and interpreted. A one-line note on standard error says which ran and, when
//! it was the interpreter, how to get compiled speed.

use crate::failure::{Failure, Problem};
use exo_codegen::interpret::InterpretError;
use exo_codegen::open::{self, Interpretation, OpenError};
use exo_interface::Model;
use exo_interface::registry::CompiledModel;
use std::path::Path;
use std::sync::OnceLock;

/// The compiled models the binary carries, set once by [`crate::main`].
static COMPILED: OnceLock<&'static [CompiledModel]> = OnceLock::new();

/// Makes `models` the compiled code that [`open`] matches model files against. The binary
/// calls it once, first; a later call changes nothing.
pub fn set_compiled(models: &'static [CompiledModel]) {
    let _ = COMPILED.set(models);
}

/// `--backend`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, clap::ValueEnum)]
pub enum Choice {
    /// Compiled code when a built module has the file's structure, else the interpreter.
    #[default]
    Auto,
    /// Only compiled code (an error if none has the file's structure).
    Compiled,
    /// Always the interpreter.
    Interpreted,
}

impl From<Choice> for open::Choice {
    fn from(choice: Choice) -> open::Choice {
        match choice {
            Choice::Auto => open::Choice::Auto,
            Choice::Compiled => open::Choice::Compiled,
            Choice::Interpreted => open::Choice::Interpreted,
        }
    }
}

/// Which backend, and how large a derivation the interpreter may take on: the flags every
/// command that evaluates a model has.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::Args)]
pub struct Backend {
    /// Which code evaluates the model: `auto` (compiled when a built module has the file's
    /// structure, else interpreted), `compiled` or `interpreted`.
    #[arg(long = "backend", value_name = "BACKEND", value_enum, default_value = "auto")]
    pub choice: Choice,
    /// Refuse to interpret a model whose derivation is predicted to exceed this many terms of
    /// its kinetic energy (`exo_codegen::mechanics::size`; default 2e6, about a 35-link chain in
    /// joint angles or a 180-link one in absolute angles).
    #[arg(long, value_name = "N", default_value_t = MAX_TERMS, allow_hyphen_values = true)]
    pub max_terms: u64,
}

/// The default of `--max-terms`: about a minute of derivation in a debug build.
pub const MAX_TERMS: u64 = 2_000_000;

impl Default for Backend {
    fn default() -> Backend {
        Backend { choice: Choice::Auto, max_terms: MAX_TERMS }
    }
}

/// Whether [`open`] prints its note: the command line does, a library call
/// ([`crate::run_json`]) leaves it to its caller.
static NOTES: std::sync::atomic::AtomicBool = std::sync::atomic::AtomicBool::new(false);

/// Makes [`open`] print which backend runs a model, as the command line does.
pub fn print_notes() {
    NOTES.store(true, std::sync::atomic::Ordering::Relaxed);
}

/// The model of `file` behind the interface, by `backend`; on the command line a note on
/// standard error says which backend runs it.
pub fn open(file: &exo_model_spec::Model, backend: Backend) -> Result<Box<dyn Model>, Failure> {
    let (model, note) = choose(file, backend)?;
    if NOTES.load(std::sync::atomic::Ordering::Relaxed) {
        eprintln!("exo: {note}");
    }
    Ok(model)
}

/// The model and the note, without printing it.
pub fn choose(
    file: &exo_model_spec::Model,
    backend: Backend,
) -> Result<(Box<dyn Model>, String), Failure> {
    let name = &file.name;
    let mut spinner = None;
    let mut progress = |terms: Option<f64>| match terms {
        Some(terms) => {
            let what = format!("deriving `{name}` (about {terms:.1e} terms)");
            spinner = Some(crate::report::spinner(&what));
        }
        None => {
            if let Some(spinner) = spinner.take() {
                spinner.finish_and_clear();
            }
        }
    };
    let opened = open::open(
        file,
        backend.choice.into(),
        backend.max_terms,
        COMPILED.get().copied().unwrap_or_default(),
        &mut progress,
    )
    .map_err(|error| failure(file, error))?;
    let note = match opened.interpreted {
        None => format!(
            "model `{name}`: compiled code (the build's structure), with the parameter values of {}",
            file.source.path
        ),
        Some(why) => format!(
            "model `{name}`: interpreted ({}{})",
            why.describe(name),
            match why {
                Interpretation::AsAsked => String::new(),
                _ => format!("; {}", how_to_compile(&file.source.path)),
            }
        ),
    };
    Ok((opened.model, note))
}

/// What the user is told when `file` cannot be opened.
pub fn failure(file: &exo_model_spec::Model, error: OpenError) -> Failure {
    match error {
        OpenError::NoCompiledCode { why, .. } => Problem::flag(
            "--backend",
            format!(
                "compiled: {error}{}",
                match why {
                    Interpretation::AsAsked => String::new(),
                    _ => format!("; {}", how_to_compile(&file.source.path)),
                }
            ),
        )
        .into(),
        OpenError::TooLarge { .. } => Problem::limit(error.to_string())
            .with_hint(
                "joint angles (`measured_from: parent_axis`) make a chain's equations grow as n⁵; absolute angles grow as n³. Raise the limit with --max-terms N",
            )
            .into(),
        OpenError::Interpret(InterpretError::Derivation(diagnostic)) => {
            Failure::in_model(file, vec![diagnostic])
        }
        OpenError::Interpret(InterpretError::Emit(error)) => {
            Problem::request(format!("{}: {error}", file.source.path)).into()
        }
        OpenError::Parameters(error) => Problem::request(error).into(),
    }
}

/// The command that gives compiled speed for a file at `path`.
fn how_to_compile(path: &str) -> String {
    // The workspace's model folder, next to this crate's.
    let workspace = Path::new(env!("CARGO_MANIFEST_DIR")).parent().unwrap_or(Path::new("."));
    let models = workspace.join("model-spec/models");
    let inside = Path::new(path)
        .canonicalize()
        .ok()
        .and_then(|file| file.parent().map(Path::to_path_buf))
        .zip(models.canonicalize().ok())
        .is_some_and(|(folder, models)| folder == models);
    if inside {
        "`cargo build --release` compiles it".to_string()
    } else {
        format!(
            "for compiled speed copy it into {} and run `cargo build --release`, or build it into your own crate (README, \"Use it in your own crate\")",
            models.display()
        )
    }
}
