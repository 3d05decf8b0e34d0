//! `exo sweep MODEL.yaml [--scenario FILE] [--rates FROM:TO:COUNT] [--deviations FROM:TO:COUNT]
//! [--out DIR] [--json] [--max-instants N]`: the friction coefficient and half foot length a programme motion
//! needs, over a grid of approach rates λ and scalings of the initial deviation (1 is the
//! scenario's own start). Scenarios run in parallel (`exo_runtime::sweep`) with a progress bar; the grid is
//! written as CSV and drawn as SVG.

use crate::backend::{Backend, open};
use crate::failure::{Failure, Problem};
use crate::flags::Grid;
use crate::plot::{Series, line_chart};
use crate::report::Findings;
use exo_runtime::feasibility::FeasibilityError;
use exo_runtime::inverse_dynamics::InverseDynamicsError;
use exo_runtime::sweep::{Study, SweepError, sweep};
use serde_json::json;
use std::fmt::Write;
use std::path::{Path, PathBuf};

/// One grid point's result; `half_length` is `None` for a contact with no moment reaction.
struct Point {
    rate: f64,
    deviation: f64,
    friction: f64,
    half_length: Option<f64>,
    min_normal: f64,
}

/// `exo sweep`'s arguments.
#[derive(clap::Args)]
pub struct Args {
    /// The model file (YAML).
    model: PathBuf,
    /// The scenario; paper A's by default for its model.
    #[arg(long)]
    scenario: Option<PathBuf>,
    /// Approach rates λ, FROM:TO:COUNT (1/s).
    #[arg(long, default_value = "0.1:2:100", value_parser = Grid::parse, allow_hyphen_values = true)]
    rates: Grid,
    /// Scalings of the initial deviation from the target, FROM:TO:COUNT.
    #[arg(long, default_value = "0.1:2:100", value_parser = Grid::parse, allow_hyphen_values = true)]
    deviations: Grid,
    /// Where to write (default `out/sweep/<model>`).
    #[arg(long)]
    out: Option<PathBuf>,
    #[command(flatten)]
    backend: Backend,
    /// Refuse a sweep of more instants than this, over all its motions (default 1e9).
    #[arg(long, value_name = "N", default_value_t = crate::limits::SWEEP_INSTANTS, allow_hyphen_values = true)]
    max_instants: u64,
}

pub fn run(args: &Args) -> Result<Findings, Failure> {
    let model = crate::limits::load_model(&args.model)?;
    let dynamics = open(&model, args.backend)?;
    let scenario = &super::scenario(dynamics.info(), args.scenario.as_deref())?;
    let (rates, deviations) = (args.rates.values(), args.deviations.values());
    let instants = rates.len() as f64 * deviations.len() as f64 * scenario.instants();
    crate::limits::within(instants, args.max_instants, "sweep", "instants", "--max-instants")?;
    let cases: Vec<(f64, f64)> =
        rates.iter().flat_map(|&r| deviations.iter().map(move |&s| (r, s))).collect();
    let bar = crate::report::progress(cases.len(), "scenarios");
    let study = Study {
        phase: scenario.phase,
        duration: scenario.duration_s,
        steps: scenario.steps(),
        contact: scenario.reactions,
        // The command reports what the motions need, not whether they meet given limits.
        friction: None,
        half_length: None,
    };
    let motion_of = |index: usize| {
        let (rate, deviation) = cases[index];
        scenario.varied_motion(Some(rate), deviation)
    };
    let results = sweep(dynamics.as_ref(), &study, cases.len(), &motion_of, &|| bar.inc(1))
        .map_err(|error| blame(error, &cases))?;
    let points: Vec<Point> = cases
        .iter()
        .zip(results)
        .map(|(&(rate, deviation), report)| Point {
            rate,
            deviation,
            friction: report.required_friction.value,
            half_length: report.required_half_length.map(|a| a.value),
            min_normal: report.min_normal_force.value,
        })
        .collect();
    bar.finish_and_clear();
    let folder = super::output_folder(args.out.as_deref(), "sweep", &model.name);
    let files = write(&folder, &points, &deviations)?;
    let worst = |f: fn(&Point) -> Option<f64>| points.iter().filter_map(f).reduce(f64::max);
    let half_length = match worst(|p| p.half_length) {
        Some(a) => format!("required a up to {:.2} cm", a * 100.0),
        None => "no half foot length (the contact has no moment reaction)".into(),
    };
    let text = format!(
        "{} scenarios ({} rates x {} deviation scales): required f up to {:.5}, {half_length}\nwrote {}\n",
        points.len(),
        rates.len(),
        deviations.len(),
        worst(|p| Some(p.friction)).unwrap_or(0.0),
        files.join(", ")
    );
    let grid: Vec<_> = points.iter().map(|p| json!({"rate": p.rate, "deviation": p.deviation, "required_friction_coefficient": p.friction, "required_half_foot_length_m": p.half_length, "min_normal_force_n": p.min_normal})).collect();
    Ok(Findings { text, json: json!({"scenarios": points.len(), "grid": grid, "files": files}) })
}

/// A motion of the grid that fails is named by its grid point; one whose loads are not
/// finite is blamed on the grid's flag with the larger value there (the one more likely to
/// overflow); other failures are the model's.
fn blame(error: SweepError, cases: &[(f64, f64)]) -> Problem {
    let SweepError::Motion { index, source } = &error else {
        return Problem::request(error);
    };
    let Some(&(rate, deviation)) = cases.get(*index) else {
        return Problem::request(error);
    };
    let number = exo_interface::number::quoted;
    let message = format!(
        "at the grid point λ = {} 1/s, deviation scale {}: {source}",
        number(rate),
        number(deviation)
    );
    let not_finite = matches!(
        **source,
        SweepError::InverseDynamics(InverseDynamicsError::NotFinite { .. })
            | SweepError::Feasibility(FeasibilityError::NotFinite { .. })
    );
    if !not_finite {
        return Problem::request(message);
    }
    let flag = if rate.abs() >= deviation.abs() { "--rates" } else { "--deviations" };
    Problem::non_finite(message)
        .with_hint(format!("{flag} reaches a value too large for the scenario's motion"))
        .for_flag(flag)
}

fn write(
    folder: &Path,
    points: &[Point],
    deviations: &[f64],
) -> Result<Vec<String>, crate::failure::Problem> {
    let mut csv = String::from(
        "rate_per_s,deviation_scale,required_friction,required_half_length_m,min_normal_force_n\n",
    );
    for p in points {
        let _ = writeln!(
            csv,
            "{},{},{},{},{}",
            p.rate,
            p.deviation,
            p.friction,
            p.half_length.map(|a| a.to_string()).unwrap_or_default(),
            p.min_normal
        );
    }
    // A line per deviation scale (at most six, evenly picked), against the rate.
    let picks: Vec<f64> = if deviations.len() <= 6 {
        deviations.to_vec()
    } else {
        (0..6).map(|k| deviations[k * (deviations.len() - 1) / 5]).collect()
    };
    let labels: Vec<String> = picks.iter().map(|s| format!("deviation × {s:.2}")).collect();
    let series = |value: fn(&Point) -> Option<f64>| -> Vec<Series<'_>> {
        picks
            .iter()
            .zip(&labels)
            .map(|(s, label)| Series {
                name: label,
                points: points
                    .iter()
                    .filter(|p| p.deviation == *s)
                    .filter_map(|p| Some((p.rate, value(p)?)))
                    .collect(),
            })
            .collect()
    };
    let mut files = vec![
        ("sweep.csv", csv),
        (
            "required_friction.svg",
            line_chart(
                "Required friction coefficient max |F|/N",
                "approach rate λ, 1/s",
                "f",
                &series(|p| Some(p.friction)),
            ),
        ),
    ];
    if points.iter().any(|p| p.half_length.is_some()) {
        files.push((
            "required_half_length.svg",
            line_chart(
                "Required half foot length max |M|/N",
                "approach rate λ, 1/s",
                "a, m",
                &series(|p| p.half_length),
            ),
        ));
    }
    crate::files::write_files(folder, files)
}
