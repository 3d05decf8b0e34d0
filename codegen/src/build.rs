//! The generator in a crate's own `build.rs`, in the manner of prost-build:
//!
//! ```no_run
//! // build.rs
//! fn main() -> Result<(), exo_codegen::BuildError> {
//!     exo_codegen::Build::new().model("models/my_exo.yaml").compile()
//! }
//! ```
//!
//! and in the crate, `pub mod my_exo { include!(concat!(env!("OUT_DIR"), "/my_exo.rs")); }`
//! (or one `include!` of an [`Build::index`] for all models). Each model file becomes a
//! module with the flat functions and `Model`, the model behind `exo_interface::Model`; the
//! crate depends on `runtime`. Every model file is loaded, derived and emitted; cargo reruns
//! the build when one changes (`rerun-if-changed`), and an invalid file fails the build with
//! the messages `exo check` prints, all of them at once.
//!
//! A model whose text and generator are those of the file already in the output folder is not
//! derived again, and a file whose content is unchanged is not written again: cargo reruns a
//! build script for a touched file, and rustc's incremental compilation then finds every
//! module as it was.

use std::fmt;
use std::fs;
use std::io;
use std::path::{Path, PathBuf};

use exo_model_spec::{FileError, LoadError, Model, load_file, load_str};
use thiserror::Error;

use crate::compile::{CompileError, rust_source};
use crate::emit::{EmitError, models_index};

/// What to generate and where.
#[derive(Debug, Clone, Default)]
pub struct Build {
    sources: Vec<Source>,
    index: Option<String>,
    out_dir: Option<PathBuf>,
    copy_to: Option<PathBuf>,
    quiet: bool,
}

#[derive(Debug, Clone)]
enum Source {
    File(PathBuf),
    /// Every `*.yaml` of a folder, sorted by name.
    Folder(PathBuf),
    /// A model given as text, with the name its messages use.
    Text {
        name: String,
        text: String,
    },
}

/// Why a build failed: the model files' errors (as `exo check` prints them) or a file that
/// could not be read or written. `Debug` shows the same text as `Display`, so that a
/// `build.rs` whose `main` returns the error shows the messages themselves.
#[derive(Error)]
pub enum BuildError {
    #[error("OUT_DIR is not set: run from a build script, or give out_dir")]
    NoOutDir,
    #[error("cannot {action} {}: {source}", path.display())]
    File { action: FileAction, path: PathBuf, source: io::Error },
    /// Every model that failed, each with all its errors.
    #[error("{}", ModelFailure::list(.0))]
    Models(Vec<ModelFailure>),
    /// The index of the models could not be written as Rust.
    #[error(transparent)]
    Index(EmitError),
}

impl fmt::Debug for BuildError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        fmt::Display::fmt(self, f)
    }
}

/// What a build did with a file or folder that failed.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum FileAction {
    Read,
    Write,
    /// Make it the current folder (a build script working from the workspace root).
    Enter,
}

impl fmt::Display for FileAction {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            FileAction::Read => "read",
            FileAction::Write => "write",
            FileAction::Enter => "enter",
        })
    }
}

/// One model the build could not generate.
#[derive(Debug, Error)]
pub enum ModelFailure {
    /// The file does not load, or its derivation refused it: the errors as `exo check`
    /// prints them.
    #[error("{0}")]
    Invalid(LoadError),
    /// The file could not be read (or is past the size limit).
    #[error("{0}")]
    Unreadable(FileError),
    /// The derivation has a construct the generated code cannot express.
    #[error("{file}: {error}")]
    Emit { file: String, error: Box<EmitError> },
}

impl From<FileError> for ModelFailure {
    fn from(error: FileError) -> ModelFailure {
        match error {
            FileError::Invalid(error) => ModelFailure::Invalid(error),
            unreadable => ModelFailure::Unreadable(unreadable),
        }
    }
}

impl ModelFailure {
    fn list(failures: &[ModelFailure]) -> String {
        failures.iter().map(ModelFailure::to_string).collect::<Vec<_>>().join("\n")
    }
}

impl Build {
    pub fn new() -> Build {
        Build::default()
    }

    /// A model file, relative to the crate (the folder cargo runs the build script in).
    pub fn model(mut self, path: impl AsRef<Path>) -> Build {
        self.sources.push(Source::File(path.as_ref().to_path_buf()));
        self
    }

    /// Every `*.yaml` file of `folder`, in file-name order; a file added to the folder is
    /// picked up by the next build.
    pub fn models_in(mut self, folder: impl AsRef<Path>) -> Build {
        self.sources.push(Source::Folder(folder.as_ref().to_path_buf()));
        self
    }

    /// A model given as text (`name` is what messages call it).
    pub fn model_text(mut self, name: impl Into<String>, text: impl Into<String>) -> Build {
        self.sources.push(Source::Text { name: name.into(), text: text.into() });
        self
    }

    /// Also write `file_name`: `pub mod <model> { include!(…); }` for every model and
    /// `all_models()`, each behind `exo_interface::Model`.
    pub fn index(mut self, file_name: impl Into<String>) -> Build {
        self.index = Some(file_name.into());
        self
    }

    /// Where to write (default: `OUT_DIR`); the index's `include!`s name the files there
    /// relative to `OUT_DIR`, so this must be `OUT_DIR` or a folder inside it.
    pub fn out_dir(mut self, folder: impl AsRef<Path>) -> Build {
        self.out_dir = Some(folder.as_ref().to_path_buf());
        self
    }

    /// Also copy every generated file into `folder`, to be read.
    pub fn copy_to(mut self, folder: impl AsRef<Path>) -> Build {
        self.copy_to = Some(folder.as_ref().to_path_buf());
        self
    }

    /// No `cargo:` lines on standard output (for use outside a build script).
    pub fn quiet(mut self) -> Build {
        self.quiet = true;
        self
    }

    /// Loads, derives and emits every model; writes `<model name>.rs` for each (and the
    /// index). Every model file with errors is reported, all errors of each.
    pub fn compile(self) -> Result<(), BuildError> {
        let out_dir = match &self.out_dir {
            Some(folder) => folder.clone(),
            None => std::env::var_os("OUT_DIR").map(PathBuf::from).ok_or(BuildError::NoOutDir)?,
        };
        let base =
            std::env::var_os("OUT_DIR").map(PathBuf::from).unwrap_or_else(|| out_dir.clone());
        let prefix = out_dir.strip_prefix(&base).map(Path::to_path_buf).unwrap_or_default();
        let mut failures = Vec::new();
        let mut models: Vec<Model> = Vec::new();
        let generator = generator_identity();
        for loaded in self.load()? {
            let model = match loaded {
                Ok(model) => model,
                Err(failure) => {
                    failures.push(failure);
                    continue;
                }
            };
            let file = format!("{}.rs", model.name);
            let key = made_from(&generator, &model);
            let key_path = out_dir.join(format!("{file}.made-from"));
            let current = fs::read_to_string(&key_path).is_ok_and(|stored| stored == key)
                && out_dir.join(&file).is_file();
            if current {
                // Still copied, for a copy folder named since the module was made.
                let path = out_dir.join(&file);
                let source = fs::read_to_string(&path).map_err(|source| BuildError::File {
                    action: FileAction::Read,
                    path,
                    source,
                })?;
                self.write(&out_dir, &file, &source)?;
            } else {
                match emit(&model) {
                    Ok(source) => {
                        self.write(&out_dir, &file, &source)?;
                        write_if_changed(&key_path, &key)?;
                    }
                    Err(failure) => {
                        failures.push(failure);
                        continue;
                    }
                }
            }
            models.push(model);
        }
        if !failures.is_empty() {
            return Err(BuildError::Models(failures));
        }
        if let Some(index) = &self.index {
            let text = models_index(&models.iter().collect::<Vec<_>>(), &prefix)
                .map_err(BuildError::Index)?;
            self.write(&out_dir, index, &text)?;
        }
        Ok(())
    }

    /// Every model, loaded or with its errors.
    fn load(&self) -> Result<Vec<Result<Model, ModelFailure>>, BuildError> {
        let mut loaded = Vec::new();
        for source in &self.sources {
            match source {
                Source::File(path) => {
                    self.rerun_if_changed(path);
                    loaded.push(load_file(path).map_err(ModelFailure::from));
                }
                Source::Folder(folder) => {
                    self.rerun_if_changed(folder);
                    let files = exo_model_spec::load::model_files(folder).map_err(|source| {
                        BuildError::File { action: FileAction::Read, path: folder.clone(), source }
                    })?;
                    for path in files {
                        self.rerun_if_changed(&path);
                        loaded.push(load_file(&path).map_err(ModelFailure::from));
                    }
                }
                Source::Text { name, text } => {
                    loaded.push(load_str(text, name).map_err(ModelFailure::Invalid));
                }
            }
        }
        Ok(loaded)
    }

    fn rerun_if_changed(&self, path: &Path) {
        if !self.quiet {
            println!("cargo:rerun-if-changed={}", path.display());
        }
    }

    fn write(&self, out_dir: &Path, name: &str, text: &str) -> Result<(), BuildError> {
        let mut folders = vec![out_dir.to_path_buf()];
        folders.extend(self.copy_to.clone());
        for folder in folders {
            fs::create_dir_all(&folder).map_err(|source| BuildError::File {
                action: FileAction::Write,
                path: folder.clone(),
                source,
            })?;
            write_if_changed(&folder.join(name), text)?;
        }
        Ok(())
    }
}

/// Writes `text` unless the file already holds it, so that its time stamp moves only when
/// its content does.
fn write_if_changed(path: &Path, text: &str) -> Result<(), BuildError> {
    if fs::read(path).is_ok_and(|held| held == text.as_bytes()) {
        return Ok(());
    }
    fs::write(path, text).map_err(|source| BuildError::File {
        action: FileAction::Write,
        path: path.to_path_buf(),
        source,
    })
}

/// The running generator: its executable's path, size and time stamp, which change whenever
/// the generator is rebuilt. (A build script is relinked whenever `exo-codegen` changes.)
fn generator_identity() -> String {
    let executable = std::env::current_exe().ok();
    let metadata = executable.as_ref().and_then(|path| fs::metadata(path).ok());
    let modified = metadata
        .as_ref()
        .and_then(|metadata| metadata.modified().ok())
        .and_then(|time| time.duration_since(std::time::UNIX_EPOCH).ok())
        .map(|since| since.as_nanos());
    format!(
        "generator {} {:?} {:?}",
        executable.map(|path| path.display().to_string()).unwrap_or_default(),
        metadata.map(|metadata| metadata.len()),
        modified
    )
}

/// What a generated module is made from: the generator and the model file's path and text.
fn made_from(generator: &str, model: &Model) -> String {
    let source = &model.source;
    format!(
        "{generator}\nsource {}\nsha256 {}\n",
        source.path,
        crate::fingerprint::source_digest(&source.text)
    )
}

/// The module's source, or why there is none.
fn emit(model: &Model) -> Result<String, ModelFailure> {
    rust_source(model).map_err(|error| match error {
        CompileError::Derivation(diagnostic) => ModelFailure::Invalid(LoadError {
            file: model.source.path.clone(),
            source: model.source.text.clone(),
            diagnostics: vec![diagnostic],
        }),
        CompileError::Emit(error) => {
            ModelFailure::Emit { file: model.source.path.clone(), error: Box::new(error) }
        }
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::test_models::PENDULUM;

    fn scratch(name: &str) -> PathBuf {
        let folder =
            std::env::temp_dir().join(format!("codegen-build-{name}-{}", std::process::id()));
        let _ = fs::remove_dir_all(&folder);
        folder
    }

    #[test]
    fn a_build_writes_each_module_and_the_index() {
        let folder = scratch("ok");
        Build::new()
            .model_text("pendulum.yaml", PENDULUM)
            .model_text("other.yaml", PENDULUM.replace("name: pendulum", "name: other"))
            .index("index.rs")
            .out_dir(&folder)
            .quiet()
            .compile()
            .expect("builds");
        let module = fs::read_to_string(folder.join("pendulum.rs")).expect("a module");
        assert!(module.starts_with("// Generated from pendulum.yaml (sha256 "));
        assert!(module.contains("impl ::exo_interface::compiled::Equations for Equations"));
        let index = fs::read_to_string(folder.join("index.rs")).expect("an index");
        assert!(index.contains("pub mod pendulum") && index.contains("pub mod other"), "{index}");
        let _ = fs::remove_dir_all(&folder);
    }

    #[test]
    fn an_unchanged_model_is_not_derived_again_and_a_changed_one_is() {
        let folder = scratch("cache");
        let build = |text: &str| {
            Build::new().model_text("pendulum.yaml", text).out_dir(&folder).quiet().compile()
        };
        build(PENDULUM).expect("builds");
        let module = folder.join("pendulum.rs");
        // A module the second build would not write: only a build that derives again
        // replaces it.
        fs::write(&module, "// left by the first build").expect("writes");
        build(PENDULUM).expect("builds again");
        assert_eq!(fs::read_to_string(&module).expect("reads"), "// left by the first build");
        build(&PENDULUM.replace("value: 2, unit: kg", "value: 3, unit: kg")).expect("builds");
        let regenerated = fs::read_to_string(&module).expect("reads");
        assert!(regenerated.starts_with("// Generated from pendulum.yaml"), "{regenerated}");
        let _ = fs::remove_dir_all(&folder);
    }

    #[test]
    fn every_bad_model_is_reported_with_its_place_and_nothing_is_indexed() {
        let folder = scratch("bad");
        let unknown_body = PENDULUM.replace("parent: ground", "parent: grund");
        let negative_mass = PENDULUM.replace("value: 2, unit: kg", "value: -2, unit: kg");
        let error = Build::new()
            .model_text("a.yaml", unknown_body)
            .model_text("b.yaml", negative_mass)
            .model_text("good.yaml", PENDULUM)
            .index("index.rs")
            .out_dir(&folder)
            .quiet()
            .compile()
            .expect_err("two files are invalid");
        let message = error.to_string();
        // The messages of `exo check`: file, line, column, code, and both files at once.
        assert!(message.contains("a.yaml:12:"), "{message}");
        assert!(message.contains("grund"), "{message}");
        assert!(
            message.contains("b.yaml:5:") && message.contains("error[non_positive]"),
            "{message}"
        );
        assert_eq!(format!("{error:?}"), message, "main returning the error shows the same text");
        assert!(!folder.join("index.rs").exists());
        let _ = fs::remove_dir_all(&folder);
    }
}
