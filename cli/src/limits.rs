//! How much work a command may take on, decided before it starts: a scenario of a billion
//! instants or a sweep of a million motions is refused with its size and the flag that raises
//! the limit, instead of aborting on an allocation or running for hours. The defaults are ten
//! to fifty times the papers' own runs.

/// Instants of one stored motion (`exo feasibility`): each keeps its state, torques and
/// reactions and a CSV row, about 0.5 kB, so the default is about 0.5 GB. Paper A's scenario
/// has 20,001.
pub const MOTION_INSTANTS: u64 = 1_000_000;

/// Instants over all the motions of a sweep, each evaluated and dropped (`exo sweep`): about
/// 40 ns each compiled, so the default is under a minute on 2 cores. The default sweep has
/// 2 × 10⁸ (10,000 motions of 20,001 instants).
pub const SWEEP_INSTANTS: u64 = 1_000_000_000;

/// Rows of a tables file (`exo tune`), each tuned by about 60 simulated steps: paper B has
/// 31, and a thousand take about ten minutes on 2 cores.
pub const TABLE_ROWS: u64 = 1_000;

/// Cases of a cases file (`exo step`), each run under every reading and tuned: paper B has
/// six, and a hundred take about ten minutes on 2 cores.
pub const CASES: u64 = 100;

/// Steps of one walk (`exo gait`), each a full step of about 1.5 ms with its touchdown:
/// 10,000 take about 15 s.
pub const WALKED_STEPS: u64 = 10_000;

/// Bytes of one input file (a model, scenario, tables or cases file): the model format's own
/// limit, 16 MiB, far past any file written by hand.
pub const INPUT_BYTES: u64 = exo_model_spec::load::MAX_FILE_BYTES;

use crate::failure::{Code, Failure, Problem};
use exo_model_spec::load::ReadError;
use std::path::Path;
use std::sync::OnceLock;

/// The input size limit of this run (`--max-input-bytes`), set once by `main`.
static INPUT_LIMIT: OnceLock<u64> = OnceLock::new();

/// Sets the input size limit for the rest of the run (the first call counts).
pub fn set_input_limit(bytes: u64) {
    let _ = INPUT_LIMIT.set(bytes);
}

/// The input size limit of this run, bytes.
pub fn input_limit() -> u64 {
    *INPUT_LIMIT.get().unwrap_or(&INPUT_BYTES)
}

/// The model file at `path`, read within the input size limit and loaded: a file that
/// cannot be read is an `io` error, one past the limit a `limit` error, as for every other
/// input file; what is wrong inside it, the model format's errors.
pub fn load_model(path: &Path) -> Result<exo_model_spec::Model, Failure> {
    let text = read_text(path).map_err(|problem| match problem.code {
        Code::Io => problem.with_hint("check the path; model files live in model-spec/models/"),
        _ => problem,
    })?;
    Ok(exo_model_spec::load_str(&text, &path.display().to_string())?)
}

/// The text of the input file at `path`, read no further than the input size limit; the
/// error names the file.
pub fn read_text(path: &Path) -> Result<String, Problem> {
    let mut problem = match exo_model_spec::load::read_text(path, input_limit()) {
        Ok(text) => return Ok(text),
        Err(ReadError::Io(e)) => Problem::io(format!("cannot be read: {e}")),
        Err(ReadError::TooLarge { limit }) => {
            Problem::limit(format!("larger than the input size limit of {limit} bytes"))
                .with_hint("is it the file you meant? raise the limit with --max-input-bytes N")
        }
    };
    problem.place.file = Some(path.display().to_string());
    Err(problem)
}

/// `Ok` when `count` (of `what`, counted in `unit`) is within `limit`; else the error says
/// both numbers and the flag to raise it. `count` is a float so that a product of sizes
/// cannot overflow first.
pub fn within(count: f64, limit: u64, what: &str, unit: &str, flag: &str) -> Result<(), Problem> {
    if count.is_finite() && count <= limit as f64 {
        return Ok(());
    }
    let size = if count.is_finite() { format!("{count:.3e}") } else { "unbounded".into() };
    Err(Problem::limit(format!(
        "{what}: {size} {unit}, more than the limit of {limit:.0e}",
        limit = limit as f64
    ))
    .with_hint(format!(
        "lower the work (a shorter duration, a larger step, fewer grid points, rows or cases) \
         or raise the limit with {flag} N"
    )))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_count_past_the_limit_names_both_and_the_flag() {
        assert!(
            within(20_001.0, MOTION_INSTANTS, "scenario", "instants", "--max-instants").is_ok()
        );
        let error = within(1e9 + 1.0, MOTION_INSTANTS, "scenario", "instants", "--max-instants")
            .unwrap_err();
        assert_eq!(error.code, crate::failure::Code::Limit);
        assert!(error.message.contains("1.000e9 instants"), "{error}");
        assert!(error.message.contains("limit of 1e6"), "{error}");
        assert!(error.place.hint.is_some_and(|hint| hint.contains("--max-instants N")));
        assert!(
            within(f64::INFINITY, SWEEP_INSTANTS, "sweep", "instants", "--max-instants").is_err()
        );
    }
}
