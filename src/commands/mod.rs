//! One module per `exo` command, and what several of them share: where they write by
//! default, and how they read an input file a flag names.

use crate::failure::Problem;
use std::path::{Path, PathBuf};

pub mod check;
pub mod derive;
pub mod draw;
pub mod eval;
pub mod feasibility;
pub mod reproduce;
pub mod step;
pub mod sweep;
pub mod tune;
pub mod walk;

/// `out` if given, else `out/<command>/<model>`.
pub fn output_folder(out: Option<&Path>, command: &str, model: &str) -> PathBuf {
    out.map(Path::to_path_buf).unwrap_or_else(|| PathBuf::from("out").join(command).join(model))
}

/// The file `flag` names, read and parsed, or the built-in (name, text) when none is given.
pub fn read_input<T>(
    file: Option<&Path>,
    flag: &str,
    builtin: (&str, &str),
    parse: impl Fn(&str, &str) -> Result<T, Problem>,
) -> Result<T, Problem> {
    match file {
        Some(file) => {
            let text = std::fs::read_to_string(file).map_err(|e| {
                Problem::io(format!("cannot read {}: {e}", file.display())).for_flag(flag)
            })?;
            parse(&text, &file.display().to_string())
        }
        None => parse(builtin.1, builtin.0),
    }
}
