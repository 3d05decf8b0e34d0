//! Running the `exo` binary as a user does, from the workspace root, without colours.

#![allow(dead_code)]

use serde_json::Value;
use std::process::{Command, Output};

pub fn exo(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_exo"))
        .args(args)
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .env("NO_COLOR", "1")
        .output()
        .expect("the exo binary runs")
}

/// Standard output as JSON (the test fails with the output if it is not).
pub fn json(output: &Output) -> Value {
    serde_json::from_slice(&output.stdout)
        .unwrap_or_else(|e| panic!("not JSON ({e}): {}", String::from_utf8_lossy(&output.stdout)))
}

/// [`exo`] from another working directory.
pub fn exo_in(folder: &std::path::Path, args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_exo"))
        .args(args)
        .current_dir(folder)
        .env("NO_COLOR", "1")
        .output()
        .expect("the exo binary runs")
}

/// A scratch folder, removed when the test ends.
pub struct Scratch(pub std::path::PathBuf);

impl Scratch {
    pub fn new(name: &str) -> Scratch {
        let folder = std::env::temp_dir().join(format!("exo-{name}-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&folder);
        std::fs::create_dir_all(&folder).expect("a scratch folder");
        Scratch(folder)
    }
}

impl Drop for Scratch {
    fn drop(&mut self) {
        let _ = std::fs::remove_dir_all(&self.0);
    }
}

/// The words of `text` that spell a non-finite number (`NaN`, `inf`, …), leaving out what is
/// quoted in `backticks` (the user's own input, which may well read `nan`) and the lines of
/// an input file shown under an error (after the excerpt's `│`).
pub fn non_finite_words(text: &str) -> Vec<String> {
    let own: String =
        text.lines().filter(|line| !line.contains('│')).collect::<Vec<_>>().join("\n");
    let unquoted: String = own.split('`').step_by(2).collect::<Vec<_>>().join(" ");
    unquoted
        .split(|c: char| !(c.is_alphanumeric() || c == '.' || c == '-'))
        .map(|word| word.trim_start_matches('-'))
        .filter(|word| matches!(*word, "NaN" | "nan" | "inf" | "infinity" | "Infinity"))
        .map(str::to_string)
        .collect()
}
