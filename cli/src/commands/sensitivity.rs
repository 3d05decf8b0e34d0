//! `exo sensitivity MODEL.yaml [--scenario FILE] [--params …] [--out DIR] [--json]`: which
//! dimension or mass moves a feasibility study's figures, and by how much. For each headline
//! figure of `exo feasibility` (the smallest normal force, the friction coefficient and half
//! foot length the motion needs, the torques at the start) it gives the exact derivative with
//! respect to every given parameter of the model and every number of the scenario (each
//! coordinate's `from`, `to` and `rate`, or `held` value, keyed `phi1.from`), and the
//! elasticity, the relative change of the figure per relative change of the number.
//!
//! A figure that is a minimum or maximum over the motion is differentiated at the instant it
//! is attained (its value there is the figure for nearby numbers too, as long as no other
//! instant overtakes it); where two instants tie, the derivative holds on one side only, and
//! the report says so. The derivatives there come from the phase's exact load derivatives
//! (`exo_runtime::derivatives`) and the programme motion's derivatives with respect to its
//! numbers. A horizontal bar chart shows each figure's largest elasticities.

use crate::backend::Backend;
use crate::bars::{Bar, BarGroup, bar_chart};
use crate::failure::{Code, Failure, Problem};
use crate::flags::Assignments;
use crate::report::Findings;
use exo_interface::motion::Law;
use exo_interface::{Model, ModelInfo};
use exo_model_spec::scenario::Scenario;
use exo_runtime::derivatives::{LoadDerivatives, load_derivatives};
use serde_json::{Map, Value, json};
use std::fmt::Write;
use std::path::{Path, PathBuf};

use super::feasibility::{Prepared, Run, prepare};

/// `exo sensitivity`'s arguments.
#[derive(clap::Args)]
pub struct Args {
    /// The model file (YAML).
    model: PathBuf,
    /// The scenario (phase, contact, motion); paper A's Figs. 2–3 by default for its model.
    #[arg(long)]
    scenario: Option<PathBuf>,
    /// Given parameters' values instead of the file's, e.g. `--params m=45`.
    #[arg(long, value_name = "NAME=VALUE,...", value_parser = Assignments::parse)]
    params: Option<Assignments>,
    /// Where to write the chart (default `out/sensitivity/<model>`).
    #[arg(long)]
    out: Option<PathBuf>,
    #[command(flatten)]
    backend: Backend,
    /// Refuse a scenario of more instants than this (default 1e6).
    #[arg(long, value_name = "N", default_value_t = crate::limits::MOTION_INSTANTS, allow_hyphen_values = true)]
    max_instants: u64,
}

/// How many elasticities per figure the text and the chart show.
const SHOWN: usize = 5;

pub fn run(args: &Args) -> Result<Findings, Failure> {
    let model = crate::limits::load_model(&args.model)?;
    let study = analyse(
        &model,
        args.scenario.as_deref(),
        args.params.as_ref(),
        args.out.as_deref(),
        (args.backend, args.max_instants),
    )?;
    Ok(study.findings)
}

/// One figure and its derivatives.
pub struct Figure {
    /// The key `exo feasibility --json` prints it under (`torques_at_start_nm.M1` for a torque).
    pub name: String,
    pub value: f64,
    pub at_s: f64,
    /// Other instants where the same extreme value is attained: the derivative is one-sided.
    pub tied_at_s: Vec<f64>,
    /// (given parameter, its value, the derivative), in model order.
    pub by_parameter: Vec<(String, f64, f64)>,
    /// (scenario number, its value, the derivative), in the scenario's coordinate order.
    pub by_scenario: Vec<(String, f64, f64)>,
}

impl Figure {
    /// (name, elasticity) of every number, the largest in size first; a number whose
    /// elasticity is not defined (the figure is zero) is left out.
    pub fn elasticities(&self) -> Vec<(&str, f64)> {
        let mut all: Vec<(&str, f64)> = self
            .by_parameter
            .iter()
            .chain(&self.by_scenario)
            .filter_map(|(name, value, derivative)| {
                elasticity(*value, *derivative, self.value).map(|e| (name.as_str(), e))
            })
            .collect();
        all.sort_by(|a, b| b.1.abs().total_cmp(&a.1.abs()));
        all
    }
}

impl Figure {
    /// The given parameters' elasticities only, the largest in size first.
    pub fn parameter_elasticities(&self) -> Vec<(&str, f64)> {
        let parameters: Vec<&str> =
            self.by_parameter.iter().map(|(name, _, _)| name.as_str()).collect();
        self.elasticities().into_iter().filter(|(name, _)| parameters.contains(name)).collect()
    }
}

/// (x/f)·df/dx, where defined.
fn elasticity(value: f64, derivative: f64, figure: f64) -> Option<f64> {
    let elasticity = value / figure * derivative;
    (figure != 0.0 && elasticity.is_finite()).then_some(elasticity)
}

/// The figures of a study with their derivatives, and its report.
pub struct Study {
    pub figures: Vec<Figure>,
    pub findings: Findings,
}

/// The figures of `scenario_file` (or paper A's) on `model` with their derivatives, and the
/// chart written into `out`.
pub fn analyse(
    model: &exo_model_spec::Model,
    scenario_file: Option<&Path>,
    params: Option<&Assignments>,
    out: Option<&Path>,
    limits: (Backend, u64),
) -> Result<Study, Failure> {
    let Prepared { dynamics, scenario, run } = prepare(model, scenario_file, params, limits)?;
    let (info, scenario) = (dynamics.info(), &scenario);
    if !info.loops.is_empty() {
        return Err(Problem::new(
            Code::Request,
            format!("model `{}` has loops, and exo sensitivity does not yet carry derivatives through the coordinates the loops solve", info.name),
        )
        .with_hint("exo feasibility runs the scenario; differences of runs with --params give its sensitivities meanwhile")
        .into());
    }
    let figures = figures(dynamics.as_ref(), scenario, &run)?;
    let folder = super::output_folder(out, "sensitivity", &model.name);
    let groups: Vec<BarGroup<'_>> = figures
        .iter()
        .map(|figure| BarGroup {
            title: &figure.name,
            bars: figure
                .elasticities()
                .into_iter()
                .take(SHOWN)
                .map(|(label, value)| Bar { label, value })
                .collect(),
        })
        .collect();
    let chart = bar_chart(
        &format!("{}: largest elasticities of each figure", info.name),
        "elasticity (relative change of the figure per relative change of the number)",
        &groups,
    );
    let files = crate::files::write_files(&folder, [("elasticities.svg", chart)])?;
    let findings = Findings::with_files(
        to_text(info, &figures),
        to_json(&figures),
        dynamics.backend().name(),
        files,
    );
    Ok(Study { figures, findings })
}

/// The headline figures at the instants they are attained, differentiated.
fn figures(d: &dyn Model, scenario: &Scenario, run: &Run) -> Result<Vec<Figure>, Failure> {
    let info = d.info();
    let normal = scenario.reactions.normal.index();
    let tangential = scenario.reactions.tangential.index();
    let moment = scenario.reactions.moment.map(|m| m.index());
    let at = |t: f64| -> Result<LoadDerivatives, Failure> {
        let state = scenario.motion.at(t);
        load_derivatives(d, scenario.phase, [&state.q, &state.qd, &state.qdd])
            .map_err(|error| Problem::request(error).into())
    };
    let given: Vec<(String, f64)> = info
        .parameters
        .iter()
        .zip(d.parameter_values())
        .filter(|(p, _)| p.given_place().is_some())
        .map(|(p, value)| (p.name.to_string(), *value))
        .collect();
    let context = Context { info, scenario, given };
    let mut figures = Vec::new();
    let report = &run.report;
    let normals: Vec<f64> = run.samples.iter().map(|s| s.normal).collect();
    // N itself, and |X|/N for the friction force and the moment.
    let loads = at(report.min_normal_force.t)?;
    figures.push(figure(
        "min_normal_force_n",
        report.min_normal_force.t,
        loads.reaction(normal).to_vec(),
        loads.loads.reactions[normal],
        &context,
        ties(&normals, report.min_normal_force.t, run, false),
    ));
    let ratio = |t: f64, over: usize| -> Result<(f64, Vec<f64>), Failure> {
        let loads = at(t)?;
        let (x, big_n) = (loads.loads.reactions[over], loads.loads.reactions[normal]);
        let row: Vec<f64> = loads
            .reaction(over)
            .iter()
            .zip(loads.reaction(normal))
            .map(|(dx, dn)| x.signum() * dx / big_n - x.abs() / (big_n * big_n) * dn)
            .collect();
        Ok((x.abs() / big_n, row))
    };
    let friction_ratios: Vec<f64> =
        run.samples.iter().map(|s| (s.tangential / s.normal).abs()).collect();
    let (value, row) = ratio(report.required_friction.t, tangential)?;
    figures.push(figure(
        "required_friction_coefficient",
        report.required_friction.t,
        row,
        value,
        &context,
        ties(&friction_ratios, report.required_friction.t, run, true),
    ));
    if let (Some(required), Some(moment)) = (report.required_half_length, moment) {
        let lengths: Vec<f64> =
            run.samples.iter().map(|s| (s.moment.unwrap_or(f64::NAN) / s.normal).abs()).collect();
        let (value, row) = ratio(required.t, moment)?;
        figures.push(figure(
            "required_half_foot_length_m",
            required.t,
            row,
            value,
            &context,
            ties(&lengths, required.t, run, true),
        ));
    }
    let start = at(0.0)?;
    for (k, actuator) in info.actuators.iter().enumerate() {
        figures.push(figure(
            &format!("torques_at_start_nm.{actuator}"),
            0.0,
            start.torque(k).to_vec(),
            start.loads.torques[k],
            &context,
            Vec::new(),
        ));
    }
    Ok(figures)
}

/// The instants other than `at` where `values` reaches the same extreme (the largest if
/// `largest`, else the smallest), to the last few bits.
fn ties(values: &[f64], at: f64, run: &Run, largest: bool) -> Vec<f64> {
    let extreme = if largest {
        values.iter().copied().fold(f64::NEG_INFINITY, f64::max)
    } else {
        values.iter().copied().fold(f64::INFINITY, f64::min)
    };
    let tolerance = 1e-12 * extreme.abs().max(f64::MIN_POSITIVE);
    run.trajectory
        .times
        .iter()
        .zip(values)
        .filter(|(t, value)| **t != at && (*value - extreme).abs() <= tolerance)
        .map(|(t, _)| *t)
        .collect()
}

/// What every figure of one run is differentiated against: the model, the scenario and the
/// given parameters with their values.
struct Context<'a> {
    info: &'a ModelInfo,
    scenario: &'a Scenario,
    given: Vec<(String, f64)>,
}

/// A figure from its derivatives by the state and the given parameters (`row`: 3n + given
/// entries), at instant `t` of the scenario's motion.
fn figure(
    name: &str,
    t: f64,
    row: Vec<f64>,
    value: f64,
    context: &Context<'_>,
    tied_at_s: Vec<f64>,
) -> Figure {
    let Context { info, scenario, given } = context;
    let n = info.coordinates.len();
    let by_parameter = given
        .iter()
        .enumerate()
        .map(|(k, (parameter, value))| (parameter.clone(), *value, row[3 * n + k]))
        .collect();
    let mut by_scenario = Vec::new();
    for coordinate in &scenario.listed {
        let k = coordinate.index();
        let name = &info.coordinates[k].name;
        // How q, q̇ and q̈ of coordinate k at t move with each number of its law.
        let numbers: Vec<(&str, f64, [f64; 3])> = match &scenario.motion.laws[k] {
            Law::Held(value) => vec![("held", *value, [1.0, 0.0, 0.0])],
            Law::ExponentialApproach { start, target, rate } => {
                let (decay, span) = ((-rate * t).exp(), target - start);
                vec![
                    ("from", *start, [decay, -rate * decay, rate * rate * decay]),
                    ("to", *target, [1.0 - decay, rate * decay, -rate * rate * decay]),
                    (
                        "rate",
                        *rate,
                        [
                            span * t * decay,
                            span * decay * (1.0 - rate * t),
                            -span * decay * rate * (2.0 - rate * t),
                        ],
                    ),
                ]
            }
            // A scenario file writes only the two laws above for the coordinates it lists.
            Law::Custom(_) | Law::ClosedByLoops { .. } => Vec::new(),
        };
        for (number, value, [dq, dqd, dqdd]) in numbers {
            let derivative = row[k] * dq + row[n + k] * dqd + row[2 * n + k] * dqdd;
            by_scenario.push((format!("{name}.{number}"), value, derivative));
        }
    }
    Figure { name: name.to_string(), value, at_s: t, tied_at_s, by_parameter, by_scenario }
}

/// A table per figure: its value and instant, and its largest elasticities with the
/// derivatives behind them.
fn to_text(info: &ModelInfo, figures: &[Figure]) -> String {
    let mut out =
        format!("model {}: how the feasibility figures move with each number\n", info.name);
    for figure in figures {
        let _ = writeln!(out, "\n{} = {:.6} at t = {} s", figure.name, figure.value, figure.at_s);
        if !figure.tied_at_s.is_empty() {
            let _ = writeln!(
                out,
                "  also attained at t = {} s: the derivatives hold on one side only",
                figure.tied_at_s.iter().map(|t| t.to_string()).collect::<Vec<_>>().join(", ")
            );
        }
        let _ = writeln!(out, "  | number | value | derivative | elasticity |");
        let _ = writeln!(out, "  | --- | ---: | ---: | ---: |");
        let numbers: Vec<&(String, f64, f64)> =
            figure.by_parameter.iter().chain(&figure.by_scenario).collect();
        for (name, elasticity) in figure.elasticities().into_iter().take(SHOWN) {
            if let Some((_, value, derivative)) = numbers.iter().find(|(n, _, _)| n == name) {
                let _ = writeln!(
                    out,
                    "  | {name} | {value:.6} | {derivative:.6e} | {elasticity:+.4} |"
                );
            }
        }
    }
    out
}

/// `{figures: {figure: {value, at_s, tied_at_s, d_dparams, d_dscenario, elasticity}}}`, the
/// torques at the start under `torques_at_start_nm`, one entry per actuator.
fn to_json(figures: &[Figure]) -> Value {
    let mut all = Map::new();
    for figure in figures {
        let derivatives = |numbers: &[(String, f64, f64)]| -> Value {
            Value::Object(numbers.iter().map(|(name, _, d)| (name.clone(), json!(d))).collect())
        };
        let elasticities: Map<String, Value> = figure
            .by_parameter
            .iter()
            .chain(&figure.by_scenario)
            .map(|(name, value, d)| (name.clone(), json!(elasticity(*value, *d, figure.value))))
            .collect();
        let entry = json!({
            "value": figure.value,
            "at_s": figure.at_s,
            "tied_at_s": figure.tied_at_s,
            "d_dparams": derivatives(&figure.by_parameter),
            "d_dscenario": derivatives(&figure.by_scenario),
            "elasticity": elasticities,
        });
        match figure.name.split_once('.') {
            Some((group, member)) => {
                let group = all.entry(group.to_string()).or_insert_with(|| json!({}));
                if let Value::Object(members) = group {
                    members.insert(member.to_string(), entry);
                }
            }
            None => {
                all.insert(figure.name.clone(), entry);
            }
        }
    }
    json!({ "figures": all })
}
