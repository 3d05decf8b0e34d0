//! Generates one module per model file: every `*.yaml` in `model-spec/models/` (sorted by
//! file name) is loaded, derived and emitted to `$OUT_DIR/<model name>.rs`, and
//! `$OUT_DIR/models.rs` includes them all. An invalid model fails the build with the
//! messages `exo check` prints. With `EXO_GENERATED_DIR` set, the generated files are also
//! copied there, to be read.

use std::fs;
use std::path::{Path, PathBuf};
use std::process::exit;

use codegen::emit::{emit_model, models_index};
use codegen::mechanics::{Derivation, derive};
use model_spec::chain::{AngleStyle, chain_model};
use model_spec::{LoadError, Model, load_file, load_str};

/// The models folder, relative to the workspace root.
const MODELS: &str = "model-spec/models";

fn main() {
    let manifest = PathBuf::from(env("CARGO_MANIFEST_DIR"));
    let out_dir = PathBuf::from(env("OUT_DIR"));
    let copy_to = std::env::var_os("EXO_GENERATED_DIR").map(PathBuf::from);
    println!("cargo:rerun-if-env-changed=EXO_GENERATED_DIR");
    // Work from the workspace root, so that file names in messages and in the generated
    // files' first lines read as they do for `exo check model-spec/models/…`.
    let root = manifest.parent().map(Path::to_path_buf).unwrap_or_else(|| manifest.clone());
    if let Err(error) = std::env::set_current_dir(&root) {
        fail(&format!("cannot enter the workspace root {}: {error}", root.display()));
    }
    println!("cargo:rerun-if-changed={}", root.join(MODELS).display());

    let mut models: Vec<(Model, Derivation)> = Vec::new();
    for path in model_files() {
        println!("cargo:rerun-if-changed={}", root.join(&path).display());
        let model = load_file(&path).unwrap_or_else(|error| fail(&error.to_string()));
        let derivation = derive(&model).unwrap_or_else(|diagnostic| {
            let error = LoadError {
                file: model.source.path.clone(),
                source: model.source.text.clone(),
                diagnostics: vec![diagnostic],
            };
            fail(&error.to_string())
        });
        let source = emit_model(&model, &derivation, &model.source.path, &model.source.text)
            .unwrap_or_else(|error| fail(&format!("{}: {error}", model.source.path)));
        write(&out_dir, copy_to.as_deref(), &format!("{}.rs", model.name), &source);
        models.push((model, derivation));
    }
    let index = models_index(&models.iter().map(|(m, d)| (m, d)).collect::<Vec<_>>())
        .unwrap_or_else(|error| fail(&error.to_string()));
    write(&out_dir, copy_to.as_deref(), "models.rs", &index);
    if std::env::var_os("CARGO_FEATURE_CHAINS").is_some() {
        write_chains(&out_dir);
    }
}

/// The n-link chains of the benchmarks (feature `chains`), in both angle styles.
fn write_chains(out_dir: &Path) {
    let mut index = String::from(
        "/// The benchmark chains, generated like the model files.\npub mod chains {\n",
    );
    for (links, style) in CHAINS {
        let text = chain_model(links, style);
        let file = format!("chain{links}_{}.yaml", style.name());
        let model = load_str(&text, &file).unwrap_or_else(|error| fail(&error.to_string()));
        let derivation = derive(&model).unwrap_or_else(|d| fail(&d.message));
        let source = emit_model(&model, &derivation, &file, &text)
            .unwrap_or_else(|error| fail(&format!("{file}: {error}")));
        write(out_dir, None, &format!("{}.rs", model.name), &source);
        index += &format!(
            "    pub mod {0} {{ include!(concat!(env!(\"OUT_DIR\"), \"/{0}.rs\")); }}\n",
            model.name
        );
    }
    index += "}\n";
    write(out_dir, None, "chains.rs", &index);
}

const CHAINS: [(usize, AngleStyle); 12] = [
    (2, AngleStyle::Absolute),
    (4, AngleStyle::Absolute),
    (8, AngleStyle::Absolute),
    (12, AngleStyle::Absolute),
    (16, AngleStyle::Absolute),
    (20, AngleStyle::Absolute),
    (2, AngleStyle::Relative),
    (4, AngleStyle::Relative),
    (8, AngleStyle::Relative),
    (12, AngleStyle::Relative),
    (16, AngleStyle::Relative),
    (20, AngleStyle::Relative),
];

/// The model files, sorted by name, as paths relative to the workspace root.
fn model_files() -> Vec<PathBuf> {
    let entries = fs::read_dir(MODELS)
        .unwrap_or_else(|error| fail(&format!("cannot read {MODELS}: {error}")));
    let mut files: Vec<PathBuf> = entries
        .filter_map(|entry| entry.ok().map(|entry| entry.path()))
        .filter(|path| path.extension().is_some_and(|extension| extension == "yaml"))
        .collect();
    files.sort();
    files
}

fn write(out_dir: &Path, copy_to: Option<&Path>, name: &str, text: &str) {
    let mut targets = vec![out_dir.to_path_buf()];
    targets.extend(copy_to.map(Path::to_path_buf));
    for folder in targets {
        let path = folder.join(name);
        let written = fs::create_dir_all(&folder).and_then(|()| fs::write(&path, text));
        if let Err(error) = written {
            fail(&format!("cannot write {}: {error}", path.display()));
        }
    }
}

fn env(name: &str) -> String {
    std::env::var(name).unwrap_or_else(|_| fail(&format!("cargo did not set {name}")))
}

/// Reports `message` (each line as a cargo warning, so it shows even in a quiet build) and
/// stops the build.
fn fail(message: &str) -> ! {
    for line in message.lines() {
        println!("cargo:warning={line}");
    }
    eprintln!("{message}");
    exit(1)
}
