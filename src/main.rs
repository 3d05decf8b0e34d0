//! `exo`: the command-line tool of the exoskeleton dynamics toolkit.
//!
//! Every command reads a model file (see `model-spec/README.md`) and prints a report for a
//! person, or with `--json` one JSON object for scripts. Errors in a model file are printed
//! with the line they are on; with `--json` they are an `errors` list, and the exit code is 1.

mod assignments;
mod commands;
mod report;

use clap::{Parser, Subcommand};
use std::path::PathBuf;
use std::process::ExitCode;

#[derive(Parser)]
#[command(name = "exo", version, about = "Planar exoskeleton and biped dynamics from model files")]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Validate a model file and summarise it: bodies, coordinates, degrees of freedom per
    /// phase, total mass and centre of mass at a pose; or list every error in it.
    Check {
        /// The model file (YAML).
        model: PathBuf,
        /// Print one JSON object instead of a report.
        #[arg(long)]
        json: bool,
        /// Parameter values to use instead of the file's, e.g. `--params m_load=50,c=-150`.
        #[arg(long, value_name = "NAME=VALUE,...")]
        params: Option<String>,
        /// The pose for the centre of mass, e.g. `--q phi1=pi/2,phi2=80*pi/180` (coordinates
        /// not given take the file's reference values).
        #[arg(long, value_name = "NAME=VALUE,...")]
        q: Option<String>,
    },
    /// Print the derived equations of a model.
    Derive {
        /// The model file (YAML).
        model: PathBuf,
        /// `text` (readable, what the snapshots pin) or `latex`.
        #[arg(long, value_enum, default_value = "text")]
        format: DeriveFormat,
    },
}

#[derive(Clone, Copy, clap::ValueEnum)]
enum DeriveFormat {
    Text,
    Latex,
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    let outcome = match cli.command {
        Command::Check { model, json, params, q } => {
            commands::check::run(&model, json, params.as_deref(), q.as_deref())
        }
        Command::Derive { model, format } => commands::derive::run(
            &model,
            match format {
                DeriveFormat::Text => codegen::mechanics::print::Format::Text,
                DeriveFormat::Latex => codegen::mechanics::print::Format::Latex,
            },
        ),
    };
    match outcome {
        Ok(()) => ExitCode::SUCCESS,
        Err(failure) => {
            failure.print();
            ExitCode::FAILURE
        }
    }
}
