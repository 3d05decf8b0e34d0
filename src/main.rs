//! `exo`: the command-line tool of the exoskeleton dynamics toolkit.
//!
//! Every command reads a model file (see `model-spec/README.md`) and prints a report for a
//! person, or with `--json` one JSON object for scripts; the commands are the crate
//! `exo-cli`. This binary links them with the code generated from `model-spec/models`
//! (`exo-generated`). The two are separate crates so that an edit of a model file rebuilds
//! the generated code and relinks, without recompiling the commands.

use std::process::ExitCode;

fn main() -> ExitCode {
    exo_cli::main(exo_generated::MODELS)
}
