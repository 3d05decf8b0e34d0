//! The commands of `exo`, the command-line tool of the exoskeleton dynamics toolkit.
//!
//! The binary (the workspace's root package) calls [`main`] with the modules generated from
//! `model-spec/models`; this crate does not depend on them, so that an edit of a model file
//! rebuilds the generated code and relinks the binary without recompiling the commands.
//!
//! Every command reads a model file (see `model-spec/README.md`) and prints a report for a
//! person, or with `--json` one JSON object for scripts. Errors in a model file are printed
//! with the line they are on; with `--json` they are an `errors` list, and the exit code is 1.
//! A flag's value that cannot be used exits with 2, as a command line that does not parse.

mod animation;
mod backend;
mod bars;
mod commands;
mod failure;
mod files;
mod flags;
mod heat_map;
mod interrupt;
mod limits;
mod plot;
mod point_forces;
mod report;
mod sizing;
mod svg;

use clap::{Parser, Subcommand};
use commands::{
    check, derive, draw, eval, feasibility, gait, reproduce, sensitivity, step, sweep, tune, walk,
};
pub use failure::{Code, Failure, Problem};
use report::Findings;
use std::process::ExitCode;

#[derive(Parser)]
#[command(name = "exo", version, about = "Planar exoskeleton and biped dynamics from model files")]
struct Cli {
    #[command(subcommand)]
    command: Command,
    /// Print one JSON object instead of a report, errors included.
    #[arg(long, global = true)]
    json: bool,
    /// Refuse an input file (model, scenario, tables, cases) larger than this many bytes
    /// (default 16 MiB).
    #[arg(long, global = true, value_name = "N", default_value_t = limits::INPUT_BYTES, allow_hyphen_values = true)]
    max_input_bytes: u64,
}

#[derive(Subcommand)]
enum Command {
    /// Validate a model file and summarise it: bodies, coordinates, degrees of freedom per
    /// phase, total mass and centre of mass at a pose; or list every error in it.
    Check(check::Args),
    /// Draw a model at a pose as SVG: bodies, joints, centres of mass, points, contacts with
    /// their reactions, and the positive sense of each angle coordinate.
    Draw(draw::Args),
    /// Paper B's single-support step of a biped: ρ, the stance foot's feasibility, and the
    /// paper's Figs. 2–4 with a stick figure of the step (defaults: Table 1's first row).
    Walk(walk::Args),
    /// Paper B's full step, double support then single support, for the six settings its
    /// text reports: rho at the paper's beta0 and tuned, the torso's range, both feet's
    /// reactions and friction, the other readings' effect, Figs. 5 and 6, in parallel.
    Step(step::Args),
    /// Paper B's biped walking on: full step after full step with the touchdown impacts
    /// between, the legs swapped, until it falls, stubs, slips, lifts a foot or has walked
    /// --steps: each step's rho, torso range, reactions, friction and touchdown, a figure of
    /// them and the walk animated; --periodic: the periodic gait and its Floquet multipliers;
    /// --region: steps walked from perturbed starts.
    Gait(gait::Args),
    /// Paper B's Tables 1 and 2: every row's ankle-spring neutral angle tuned for the most
    /// accurate step, next to the paper's, in parallel.
    Tune(tune::Args),
    /// Print the derived equations of a model, or the Rust generated from them.
    Derive(derive::Args),
    /// Evaluate the generated equations at one state: M, h, B, energies, and with --phase
    /// the phase's reactions.
    Eval(eval::Args),
    /// The friction and foot length a motion needs, over a grid of approach rates and initial
    /// deviations, in parallel; CSV and SVG into the output folder.
    Sweep(sweep::Args),
    /// Reproduce the papers' headline results: tables and figures into a report.
    Reproduce(reproduce::Args),
    /// Check a programme motion against lift-off, slipping and tipping (paper A's conditions),
    /// with the friction and foot length it needs; writes CSV and SVG figures.
    Feasibility(feasibility::Args),
    /// How a feasibility study's figures move with every parameter and scenario number: exact
    /// derivatives and elasticities, and a bar chart of the largest.
    Sensitivity(sensitivity::Args),
}

/// The command line, parsed. A flag's value that its parser refuses is reported as every
/// other flag error is (code `flag`, the flag named, our message), in both modes; any other
/// malformed line as clap prints it, or as JSON when `--json` was among the words. Both exit
/// with clap's code 2.
fn parse_command_line() -> Result<Cli, ExitCode> {
    use clap::error::ErrorKind;
    let error = match Cli::try_parse() {
        Ok(cli) => return Ok(cli),
        Err(error) => error,
    };
    let informational = matches!(
        error.kind(),
        ErrorKind::DisplayHelp
            | ErrorKind::DisplayVersion
            | ErrorKind::DisplayHelpOnMissingArgumentOrSubcommand
    );
    // The line did not parse, so whether JSON was asked for is read from the words given.
    let json = std::env::args().any(|argument| argument == "--json");
    if informational || (!json && refused_value(&error).is_none()) {
        error.exit()
    }
    failure::Failure::from(command_line_problem(&error)).print(json);
    Err(ExitCode::from(2))
}

/// The flag a command line's error is about, as clap names it.
fn erring_flag(error: &clap::Error) -> Option<String> {
    use clap::error::{ContextKind, ContextValue};
    match error.get(ContextKind::InvalidArg) {
        Some(ContextValue::String(argument)) => {
            argument.split_whitespace().next().map(String::from)
        }
        _ => None,
    }
}

/// A flag's value that its parser refused, as our problem with our message.
fn refused_value(error: &clap::Error) -> Option<Problem> {
    match (error.kind(), std::error::Error::source(error), erring_flag(error)) {
        (clap::error::ErrorKind::ValueValidation, Some(cause), Some(flag)) => {
            Some(Problem::flag(&flag, cause.to_string()))
        }
        _ => None,
    }
}

/// A command line that does not parse, as a problem of code `flag`: a refused value with our
/// message, anything else with clap's first paragraph (without its "error: " and the usage).
fn command_line_problem(error: &clap::Error) -> Problem {
    if let Some(problem) = refused_value(error) {
        return problem;
    }
    let flag = erring_flag(error);
    let rendered = error.to_string();
    let paragraph: Vec<&str> =
        rendered.lines().take_while(|line| !line.trim().is_empty()).map(str::trim).collect();
    let message = paragraph.join(" ").trim_start_matches("error: ").to_string();
    let mut problem = Problem::flag(flag.as_deref().unwrap_or(""), message)
        .with_hint("see `exo <command> --help`");
    problem.place.flag = flag;
    problem
}

/// Runs the command line with `models` as the compiled code (`exo_generated::MODELS`): parses
/// the arguments, runs the command, prints its report or its errors, and returns the exit
/// code.
pub fn main(models: &'static [exo_interface::registry::CompiledModel]) -> ExitCode {
    interrupt::install();
    backend::set_compiled(models);
    backend::print_notes();
    let cli = match parse_command_line() {
        Ok(cli) => cli,
        Err(code) => return code,
    };
    limits::set_input_limit(cli.max_input_bytes);
    match cli.command.run() {
        Ok(findings) => {
            findings.print(cli.json);
            ExitCode::SUCCESS
        }
        Err(failure) => {
            failure.print(cli.json);
            ExitCode::from(failure.exit_code())
        }
    }
}

impl Command {
    fn run(&self) -> Result<Findings, Failure> {
        match self {
            Command::Check(args) => check::run(args),
            Command::Draw(args) => draw::run(args),
            Command::Walk(args) => walk::run(args),
            Command::Step(args) => step::run(args),
            Command::Gait(args) => gait::run(args),
            Command::Tune(args) => tune::run(args),
            Command::Derive(args) => derive::run(args),
            Command::Eval(args) => eval::run(args),
            Command::Sweep(args) => sweep::run(args),
            Command::Reproduce(args) => reproduce::run(args),
            Command::Feasibility(args) => feasibility::run(args),
            Command::Sensitivity(args) => sensitivity::run(args),
        }
    }
}

/// A command run as a library call, for bindings such as the Python package: `words` are a
/// command line without the program's name (`["walk", "biped.yaml", "--T", "0.7"]`), and the
/// result is the JSON object `--json` prints, or the failure that command line meets. Nothing
/// is printed (the JSON's `backend` says which code ran); `models` is the compiled code, as
/// for [`main`] (set by the first call of either).
pub fn run_json<I, T>(
    models: &'static [exo_interface::registry::CompiledModel],
    words: I,
) -> Result<serde_json::Value, Failure>
where
    I: IntoIterator<Item = T>,
    T: Into<std::ffi::OsString> + Clone,
{
    backend::set_compiled(models);
    let program = std::iter::once(std::ffi::OsString::from("exo"));
    let cli = Cli::try_parse_from(program.chain(words.into_iter().map(Into::into)))
        .map_err(|error| Failure::from(command_line_problem(&error)))?;
    limits::set_input_limit(cli.max_input_bytes);
    Ok(cli.command.run()?.json)
}

/// Which code evaluates a model opened by [`open_model`].
pub use backend::Choice as BackendChoice;

/// The model file at `path`, loaded and opened as the commands open it (`models` the compiled
/// code, else the interpreter; `choice` as `--backend`), with the note that says which code
/// runs it.
pub fn open_model(
    models: &'static [exo_interface::registry::CompiledModel],
    path: &std::path::Path,
    choice: BackendChoice,
) -> Result<(Box<dyn exo_interface::Model>, String), Failure> {
    backend::set_compiled(models);
    let file = limits::load_model(path)?;
    backend::choose(&file, backend::Backend { choice, ..backend::Backend::default() })
}

/// The scenario file at `path` (paper A's when `None`, for paper A's model) checked against
/// the model of `info`, as `exo feasibility --scenario` reads it.
pub fn read_scenario(
    info: &exo_interface::ModelInfo,
    path: Option<&std::path::Path>,
) -> Result<exo_model_spec::scenario::Scenario, Failure> {
    commands::scenario(info, path)
}
