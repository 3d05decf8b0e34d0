//! The model files of a folder, as the build script takes them: every `*.yaml`, sorted by
//! file name.

use std::path::{Path, PathBuf};

/// The `*.yaml` files of `folder` (relative to this crate), sorted; none is an error.
pub fn model_files(folder: &str) -> Vec<PathBuf> {
    let folder = Path::new(env!("CARGO_MANIFEST_DIR")).join(folder);
    let files = exo_model_spec::load::model_files(&folder).expect("a models folder");
    assert!(!files.is_empty(), "no model files in {}", folder.display());
    files
}
