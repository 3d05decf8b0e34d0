//! One module per `exo` command, and what several of them share: where they write by
//! default, how they read an input file a flag names, and how a study's progress is shown.

use crate::failure::{Failure, Problem};
use exo_model_spec::LoadError;
use exo_papers::progress::Progress;
use std::path::{Path, PathBuf};
use std::sync::{Mutex, MutexGuard, PoisonError};

pub mod check;
mod check_loops;
pub mod derive;
pub mod draw;
pub mod eval;
mod eval_impact;
pub mod feasibility;
pub mod gait;
pub mod reproduce;
pub mod sensitivity;
pub mod step;
pub mod sweep;
pub mod tune;
mod tune_sensitivity;
pub mod walk;

/// Sets the given parameters `params` names (a command's `--params`) on `dynamics`.
pub fn set_params(
    dynamics: &mut dyn exo_interface::Model,
    params: &crate::flags::Assignments,
) -> Result<(), Problem> {
    let info = dynamics.info().clone();
    let given = info.given_parameter_names();
    let mut changes = Vec::new();
    for (place, value) in params.resolve("--params", &given, "given parameter")? {
        let id =
            info.parameter(given[place]).map_err(|e| Problem::flag("--params", e.to_string()))?;
        changes.push((id, value));
    }
    dynamics.set_parameters(&changes).map_err(|e| Problem::flag("--params", e.to_string()))
}

/// `out` if given, else `out/<command>/<model>`.
pub fn output_folder(out: Option<&Path>, command: &str, model: &str) -> PathBuf {
    out.map(Path::to_path_buf).unwrap_or_else(|| PathBuf::from("out").join(command).join(model))
}

/// The file `flag` names, read (within the input size limit) and parsed, or the built-in
/// (name, text) when none is given.
pub fn read_input<T>(
    file: Option<&Path>,
    flag: &str,
    builtin: (&str, &str),
    parse: impl Fn(&str, &str) -> Result<T, LoadError>,
) -> Result<T, Failure> {
    match file {
        Some(file) => {
            let text = crate::limits::read_text(file).map_err(|mut problem| {
                problem.place.flag = Some(flag.to_string());
                problem
            })?;
            Ok(parse(&text, &file.display().to_string())?)
        }
        None => Ok(parse(builtin.1, builtin.0)?),
    }
}

/// A progress bar on standard error for each pass of a study's parallel jobs.
#[derive(Default)]
pub struct ProgressBars {
    /// The running pass's bar; behind a lock because jobs finish on any thread.
    bar: Mutex<Option<indicatif::ProgressBar>>,
}

impl ProgressBars {
    fn bar(&self) -> MutexGuard<'_, Option<indicatif::ProgressBar>> {
        // A job that panicked leaves the bar as usable as before.
        self.bar.lock().unwrap_or_else(PoisonError::into_inner)
    }
}

impl Progress for ProgressBars {
    fn begin(&self, jobs: usize, what: &str) {
        *self.bar() = Some(crate::report::progress(jobs, what));
    }

    fn advance(&self) {
        if let Some(bar) = &*self.bar() {
            bar.inc(1);
        }
    }

    fn end(&self) {
        if let Some(bar) = self.bar().take() {
            bar.finish_and_clear();
        }
    }
}

/// The scenario of `--scenario` (or paper A's, for paper A's model), checked against `info`.
pub fn scenario(
    info: &exo_interface::ModelInfo,
    file: Option<&Path>,
) -> Result<exo_model_spec::scenario::Scenario, Failure> {
    use exo_papers::paper_a;
    if file.is_none() && info.name != paper_a::MODEL_NAME {
        return Err(Problem::flag(
            "--scenario",
            format!("model `{}` has no default scenario: give one with --scenario FILE", info.name),
        )
        .with_hint("see model-spec/scenarios/ for examples")
        .into());
    }
    read_input(file, "--scenario", paper_a::SCENARIO, |text, file| {
        exo_model_spec::scenario::read(info, text, file)
    })
}
