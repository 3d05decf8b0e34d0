//! The pipeline's direction inside `codegen`: the symbolic engine uses nothing of the
//! mechanics or the emitter, and the mechanics nothing of the emitter or the interpreter, so
//! that the three stages stay separable although they share a crate (the README's Layout
//! says why they do).

use std::path::Path;

/// Every `.rs` file under `codegen/src/<module>`, with its text.
fn sources(module: &str) -> Vec<(String, String)> {
    let mut files = Vec::new();
    let mut folders = vec![Path::new(env!("CARGO_MANIFEST_DIR")).join("src").join(module)];
    while let Some(folder) = folders.pop() {
        for entry in std::fs::read_dir(&folder).expect("a source folder") {
            let path = entry.expect("an entry").path();
            if path.is_dir() {
                folders.push(path);
            } else if path.extension().is_some_and(|e| e == "rs") {
                let text = std::fs::read_to_string(&path).expect("readable source");
                files.push((path.display().to_string(), text));
            }
        }
    }
    assert!(!files.is_empty(), "no sources in {module}");
    files
}

fn assert_uses_none_of(module: &str, later: &[&str]) {
    for (file, text) in sources(module) {
        for stage in later {
            let path = format!("crate::{stage}");
            assert!(!text.contains(&path), "{file} reaches forward into `{path}`");
        }
    }
}

#[test]
fn the_symbolic_engine_uses_neither_the_mechanics_nor_the_emitter() {
    assert_uses_none_of("symbolic", &["mechanics", "emit", "interpret", "fingerprint", "build"]);
}

#[test]
fn the_mechanics_use_neither_the_emitter_nor_the_interpreter() {
    assert_uses_none_of("mechanics", &["emit", "interpret", "build"]);
}
