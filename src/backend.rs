//! Which code evaluates a model file. Compiled code is matched by the model's structure
//! (`codegen::fingerprint`): a file that differs from a built one only in its numbers runs
//! the compiled module with the file's parameter values; any other valid file is derived
//! in-process and interpreted. A one-line note on standard error says which ran and, when
//! it was the interpreter, how to get compiled speed.

use codegen::interpret::{InterpretError, Interpreted};
use model_spec::model::ParameterDefinition;
use runtime::model::Model;
use std::path::Path;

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

/// Why a model file could not be opened.
pub enum OpenError {
    /// The derivation refused an expression of the file: reported with its place.
    Model(model_spec::LoadError),
    Usage(String),
}

/// The model of `file` behind the runtime's interface, by `choice`; the note goes to
/// standard error.
pub fn open(file: &model_spec::Model, choice: Choice) -> Result<Box<dyn Model>, OpenError> {
    let (model, note) = choose(file, choice)?;
    eprintln!("exo: {note}");
    Ok(model)
}

/// The model and the note, without printing it.
pub fn choose(
    file: &model_spec::Model,
    choice: Choice,
) -> Result<(Box<dyn Model>, String), OpenError> {
    let structure = codegen::fingerprint::fingerprint(file);
    let name = &file.name;
    if choice != Choice::Interpreted
        && let Some(mut compiled) = generated::compiled(&structure)
    {
        let changes: Vec<_> = file
            .parameters
            .iter()
            .zip(0..)
            .filter_map(|(parameter, index)| match parameter.definition {
                ParameterDefinition::Value(value) => {
                    Some((runtime::model::ParameterId::new(index), value))
                }
                ParameterDefinition::Derived(_) => None,
            })
            .collect();
        compiled.set_parameters(&changes).map_err(|e| OpenError::Usage(e.to_string()))?;
        let note = format!(
            "model `{name}`: compiled code (the build's structure), with the parameter values of {}",
            file.source.path
        );
        return Ok((compiled, note));
    }
    let why = match choice {
        Choice::Interpreted => "as asked by --backend interpreted".to_string(),
        _ => {
            let built = generated::all_models();
            match built.iter().find(|model| &model.info().name == name) {
                Some(_) => format!(
                    "its structure differs from the built `{name}`; {}",
                    how_to_compile(&file.source.path)
                ),
                None => format!(
                    "no compiled module has its structure; {}",
                    how_to_compile(&file.source.path)
                ),
            }
        }
    };
    if choice == Choice::Compiled {
        return Err(OpenError::Usage(format!(
            "--backend compiled: model `{name}` has no compiled code: {why}"
        )));
    }
    let interpreted = Interpreted::new(file).map_err(|error| match error {
        InterpretError::Derivation(diagnostic) => OpenError::Model(model_spec::LoadError {
            file: file.source.path.clone(),
            source: file.source.text.clone(),
            diagnostics: vec![diagnostic],
        }),
        InterpretError::Emit(error) => OpenError::Usage(format!("{}: {error}", file.source.path)),
    })?;
    Ok((Box::new(interpreted), format!("model `{name}`: interpreted ({why})")))
}

/// The command that gives compiled speed for a file at `path`.
fn how_to_compile(path: &str) -> String {
    let models = Path::new(env!("CARGO_MANIFEST_DIR")).join("model-spec/models");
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
