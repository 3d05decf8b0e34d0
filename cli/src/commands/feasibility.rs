//! `exo feasibility MODEL.yaml [--scenario FILE] [--params …] [--out DIR] [--json]
//! [--max-instants N]`: can
//! a programme motion be done without the foot lifting off, slipping or tipping, and with which
//! torques? Paper A's conditions (8) along the motion, the friction coefficient and half foot
//! length it needs, a table of the paper's claims next to the project's numbers, and CSV and
//! SVG files of the paper's Figs. 2–3 in the output folder. The motion's size is checked
//! against `--max-instants` before it is computed.

use crate::backend::{Backend, open};
use crate::failure::{Failure, Problem};
use crate::flags::Assignments;
use crate::plot::{Panel, Reference, Series, line_chart, panels};
use crate::point_forces;
use crate::report::Findings;
use exo_interface::{ContactLimits, ModelInfo};
use exo_model_spec::scenario::{Claim, Scenario};
use exo_runtime::closure::ClosureError;
use exo_runtime::feasibility::{ContactSample, Feasibility, FeasibilityError, assess};
use exo_runtime::inverse_dynamics::{InverseDynamicsError, Trajectory, along_motion};
use exo_runtime::sizing::{ActuatorSizing, SizingError, size_actuators};
use serde_json::{Map, Value, json};
use std::fmt::Write;
use std::path::{Path, PathBuf};

/// `exo feasibility`'s arguments.
#[derive(clap::Args)]
pub struct Args {
    /// The model file (YAML).
    model: PathBuf,
    /// The scenario (phase, contact, motion); paper A's Figs. 2–3 by default for its model.
    #[arg(long)]
    scenario: Option<PathBuf>,
    /// Where to write motion.csv and the figures (default `out/feasibility/<model>`).
    #[arg(long)]
    out: Option<PathBuf>,
    /// Given parameters' values instead of the file's, e.g. `--params m=45,l=0.42`.
    #[arg(long, value_name = "NAME=VALUE,...", value_parser = Assignments::parse)]
    params: Option<Assignments>,
    #[command(flatten)]
    backend: Backend,
    /// Refuse a scenario of more instants than this (default 1e6).
    #[arg(long, value_name = "N", default_value_t = crate::limits::MOTION_INSTANTS, allow_hyphen_values = true)]
    max_instants: u64,
}

pub fn run(args: &Args) -> Result<Findings, Failure> {
    let model = crate::limits::load_model(&args.model)?;
    analyse(
        &model,
        args.scenario.as_deref(),
        args.params.as_ref(),
        args.out.as_deref(),
        (args.backend, args.max_instants),
    )
}

/// Runs the scenario on the model, if it has at most `max_instants` instants, and writes the
/// CSV and figures into `out`.
/// A result that is not finite at `t`, blamed on the scenario's law that gives the largest
/// value there (a position, rate or acceleration: the one most likely to overflow), at its
/// line in the scenario file.
fn blame_law(
    scenario: &Scenario,
    info: &ModelInfo,
    t: f64,
    error: impl std::fmt::Display,
) -> Problem {
    let n = scenario.motion.laws.len();
    let (mut q, mut qd, mut qdd) = (vec![0.0; n], vec![0.0; n], vec![0.0; n]);
    scenario.motion.at_into(t, &mut q, &mut qd, &mut qdd);
    let largest = scenario
        .listed
        .iter()
        .flat_map(|coordinate| {
            let k = coordinate.index();
            [("", q[k]), ("'", qd[k]), ("''", qdd[k])].map(|(mark, value)| (k, mark, value))
        })
        .fold(None, |largest: Option<(usize, &str, f64)>, candidate| match largest {
            // The first of equals: the law the file lists first.
            Some(largest) if largest.2.abs() >= candidate.2.abs() => Some(largest),
            _ => Some(candidate),
        });
    let Some((k, mark, value)) = largest else { return Problem::request(error) };
    let name = &info.coordinates[k].name;
    let gives = if value.is_finite() {
        format!("{name}{mark} = {}", exo_interface::number::quoted(value))
    } else {
        format!("{name}{mark} beyond the range of numbers")
    };
    Problem::non_finite(error.to_string())
        .in_file(scenario.input.file(), Some(scenario.law_place(name)))
        .with_hint(format!(
            "the law of `{name}` gives {gives} at t = {t} s, the largest value of the motion there: too large for the model, or a singular pose"
        ))
}

/// A scenario run on a model: the motion with its loads, the contact's samples and their
/// assessment against the friction coefficient and half-length checked.
pub struct Run {
    pub trajectory: Trajectory,
    pub samples: Vec<ContactSample>,
    pub report: Feasibility,
    pub friction: Option<f64>,
    pub half_length: Option<f64>,
    /// Every actuator's peaks, RMS torque, work and motor side along the motion.
    pub actuators: Vec<ActuatorSizing>,
}

/// Runs `scenario` on `dynamics` if it has at most `max_instants` instants.
pub fn run_scenario(
    dynamics: &dyn exo_interface::Model,
    scenario: &Scenario,
    max_instants: u64,
) -> Result<Run, Failure> {
    let info = dynamics.info();
    let contact = dynamics.contact_limits(scenario.contact).map_err(Problem::request)?;
    let ContactLimits { friction, half_length } = scenario.checked_limits(contact);
    crate::limits::within(
        scenario.instants(),
        max_instants,
        "scenario",
        "instants",
        "--max-instants",
    )?;
    let trajectory = along_motion(
        dynamics,
        scenario.phase,
        &scenario.motion,
        scenario.duration_s,
        scenario.steps(),
    )
    .map_err(|error| match error {
        InverseDynamicsError::NotFinite { t: Some(t) } => blame_law(scenario, info, t, error),
        InverseDynamicsError::Closure(
            ClosureError::DoesNotClose { .. } | ClosureError::Singular { .. },
        ) => {
            // The laws, not the model, put the linkage there: the place is the scenario's.
            let place = scenario.input.line_column("coordinates");
            Problem::input(scenario.input.file(), Some(place), error.to_string()).with_hint(
                "the prescribed coordinates reach a pose where the loops cannot close (or a dead point of the linkage): change the laws' targets, or prescribe other coordinates (`exo check` names a choice)",
            )
        }
        error => Problem::request(error),
    })?;
    let samples: Vec<ContactSample> = (0..trajectory.len())
        .map(|k| {
            ContactSample::of(scenario.reactions, trajectory.times[k], trajectory.reactions(k))
        })
        .collect::<Result<_, _>>()
        .map_err(|error| match error {
            FeasibilityError::NotFinite { t } => blame_law(scenario, info, t, error),
            error => Problem::request(error),
        })?;
    let report = assess(&samples, friction, half_length).map_err(Problem::request)?;
    let along = (0..trajectory.len())
        .map(|k| (trajectory.times[k], [trajectory.q(k), trajectory.qd(k)], trajectory.torques(k)));
    let actuators = size_actuators(dynamics, along).map_err(|error| match error {
        SizingError::NotFinite { t } => blame_law(scenario, info, t, error),
        error => Problem::request(error),
    })?;
    Ok(Run { trajectory, samples, report, friction, half_length, actuators })
}

/// What a study of a scenario starts from: the model opened by the backend with the given
/// parameters' values of `--params` set, its scenario, and the scenario run on it.
pub struct Prepared {
    pub dynamics: Box<dyn exo_interface::Model>,
    pub scenario: Scenario,
    pub run: Run,
}

/// Opens `model`, sets `params`, reads `scenario_file` (paper A's by default) and runs it,
/// if it has at most `max_instants` instants.
pub fn prepare(
    model: &exo_model_spec::Model,
    scenario_file: Option<&Path>,
    params: Option<&Assignments>,
    (backend, max_instants): (Backend, u64),
) -> Result<Prepared, Failure> {
    let mut dynamics = open(model, backend)?;
    if let Some(params) = params {
        super::set_params(dynamics.as_mut(), params)?;
    }
    let scenario = super::scenario(dynamics.info(), scenario_file)?;
    let run = run_scenario(dynamics.as_ref(), &scenario, max_instants)?;
    Ok(Prepared { dynamics, scenario, run })
}

pub fn analyse(
    model: &exo_model_spec::Model,
    scenario_file: Option<&Path>,
    params: Option<&Assignments>,
    out: Option<&Path>,
    limits: (Backend, u64),
) -> Result<Findings, Failure> {
    let Prepared { dynamics, scenario, run } = prepare(model, scenario_file, params, limits)?;
    let (info, scenario) = (dynamics.info(), &scenario);
    let Run { trajectory, samples, report, friction, half_length, actuators: sizing } = run;
    let coordinates = info.coordinate_names();
    let folder = super::output_folder(out, "feasibility", &model.name);
    let actuators: Vec<&str> = info.actuators.iter().map(|name| &**name).collect();
    let pins = point_forces::pin_forces(info, scenario.phase, &trajectory);
    let elements =
        point_forces::element_forces(dynamics.as_ref(), &trajectory, &scenario.max_force)
            .map_err(Problem::request)?;
    let mut plots = crate::sizing::plots(info, &sizing);
    let times = &trajectory.times;
    plots.extend(point_forces::plot("loop_forces.svg", "The loops' pin forces", &pins, times));
    plots.extend(point_forces::plot(
        "element_forces.svg",
        "The force elements' forces on their first bodies",
        &elements,
        times,
    ));
    let forces: Vec<&point_forces::ForceSeries<'_>> = pins.iter().chain(&elements).collect();
    let outputs =
        Outputs { info, coordinates: &coordinates, actuators: &actuators, forces: &forces, plots };
    let files = write_outputs(&folder, outputs, scenario, &trajectory, &samples)?;
    let worst_residual = trajectory.worst_residual();
    let summary = Summary {
        report,
        friction,
        half_length,
        trajectory: &trajectory,
        actuators: &actuators,
        sizing: &sizing,
        pins: &pins,
        elements: &elements,
        files,
        worst_residual,
        backend: dynamics.backend().name(),
    };
    Ok(Findings { text: summary.to_text(info, scenario), json: summary.to_json(info, scenario) })
}

struct Summary<'a> {
    report: Feasibility,
    friction: Option<f64>,
    half_length: Option<f64>,
    trajectory: &'a Trajectory,
    actuators: &'a [&'a str],
    sizing: &'a [ActuatorSizing],
    pins: &'a [point_forces::ForceSeries<'a>],
    elements: &'a [point_forces::ForceSeries<'a>],
    files: Vec<String>,
    worst_residual: f64,
    backend: &'static str,
}

impl<'a> Summary<'a> {
    fn torques_at_start(&self) -> Vec<(&'a str, f64)> {
        self.actuators.iter().copied().zip(self.trajectory.torques(0).iter().copied()).collect()
    }

    /// The first condition that fails, of the contact's, the motors' and the force elements'
    /// limits, with when.
    fn first_violation(&self, info: &ModelInfo) -> Option<(f64, String)> {
        let contact = self.report.first_violation.as_ref().map(|v| (v.t, v.condition.to_string()));
        let motor = crate::sizing::first_exceeded(info, self.sizing).map(|(actuator, exceeded)| {
            (exceeded.t, crate::sizing::condition(actuator, &exceeded))
        });
        let force = point_forces::first_exceeded(self.elements);
        contact.into_iter().chain(motor).chain(force).min_by(|a, b| a.0.total_cmp(&b.0))
    }

    /// Every condition was checked and none failed, the motors' and the force elements'
    /// limits among them.
    fn feasible(&self, info: &ModelInfo) -> bool {
        self.report.feasible()
            && crate::sizing::first_exceeded(info, self.sizing).is_none()
            && point_forces::first_exceeded(self.elements).is_none()
    }

    fn to_json(&self, info: &ModelInfo, scenario: &Scenario) -> Value {
        let r = &self.report;
        let torques: Map<String, Value> =
            self.torques_at_start().into_iter().map(|(k, v)| (k.to_string(), json!(v))).collect();
        let claims: Map<String, Value> = scenario
            .claims
            .iter()
            .map(|(k, c)| {
                (k.clone(), json!({"value": c.value, "at_least": c.at_least, "text": c.text}))
            })
            .collect();
        json!({
            "min_normal_force_n": r.min_normal_force.value,
            "min_normal_force_at_s": r.min_normal_force.t,
            "required_friction_coefficient": r.required_friction.value,
            "required_friction_coefficient_at_s": r.required_friction.t,
            "required_half_foot_length_m": r.required_half_length.map(|a| a.value),
            "required_half_foot_length_at_s": r.required_half_length.map(|a| a.t),
            "torques_at_start_nm": torques,
            "friction_coefficient_checked": self.friction,
            "half_foot_length_checked_m": self.half_length,
            "first_violation": self.first_violation(info).map(|(t, condition)| json!({"t_s": t, "condition": condition})),
            "feasible": self.feasible(info),
            "actuators": crate::sizing::json(info, self.sizing),
            "loops": point_forces::json(self.pins, false),
            "forces": point_forces::json(self.elements, true),
            "unchecked_conditions": r.unchecked,
            "paper_claims": claims,
            "worst_residual": self.worst_residual,
            "backend": self.backend,
            "files": self.files,
        })
    }

    fn to_text(&self, info: &ModelInfo, scenario: &Scenario) -> String {
        let r = &self.report;
        let mut out = String::new();
        let phase = info.phase_info(scenario.phase).map_or("?", |p| &*p.name);
        let contact = info.contact_info(scenario.contact).map_or("?", |c| &*c.name);
        let _ = writeln!(
            out,
            "model {}, phase {phase}, contact {contact}: {} s at {} s steps",
            info.name, scenario.duration_s, scenario.step_s
        );
        let _ = writeln!(out, "\n| quantity | paper | this project | at t |");
        let _ = writeln!(out, "| --- | --- | --- | ---: |");
        let claim = |key: &str| {
            scenario
                .claims
                .get(key)
                .and_then(|c| c.text.clone().or_else(|| c.at_least.map(|v| format!(">= {v}"))))
                .unwrap_or_else(|| "-".into())
        };
        let _ = writeln!(
            out,
            "| min N | {} | {:.2} N | {:.3} s |",
            claim("min_normal_force_n"),
            r.min_normal_force.value,
            r.min_normal_force.t
        );
        let _ = writeln!(
            out,
            "| required f = max abs(F)/N | {} | {:.5} | {:.3} s |",
            claim("required_friction_coefficient"),
            r.required_friction.value,
            r.required_friction.t
        );
        if let Some(a) = r.required_half_length {
            let _ = writeln!(
                out,
                "| required a = max abs(M)/N | {} | {:.2} cm | {:.3} s |",
                claim("required_half_foot_length_m"),
                a.value * 100.0,
                a.t
            );
        }
        for (name, value) in self.torques_at_start() {
            let _ = writeln!(out, "| {name} at t = 0 | - | {value:.3} N·m | 0 s |");
        }
        let checked = format!(
            "f = {}, a = {}",
            self.friction.map_or("-".into(), |f| format!("{f}")),
            self.half_length.map_or("-".into(), |a| format!("{a} m"))
        );
        out.push_str(&crate::sizing::text(info, self.sizing));
        out.push_str(&point_forces::text(
            "loops (the pin's force on the second body, world axes; its size)",
            self.pins,
        ));
        out.push_str(&point_forces::text(
            "force elements (the force on the first body, world axes; its size)",
            self.elements,
        ));
        let with_motors = if info.drives.is_empty() { "" } else { ", within the motors' limits" };
        match self.first_violation(info) {
            None if r.unchecked.is_empty() => {
                let _ = writeln!(
                    out,
                    "\nwith {checked}: feasible (no lift-off, slipping or tipping{with_motors})"
                );
            }
            None => {
                let _ = writeln!(
                    out,
                    "\nwith {checked}: no lift-off, and no checked condition fails; not checked: {} (give `friction` or `half_length` in the scenario or the model's contact)",
                    r.unchecked.join(", ")
                );
            }
            Some((t, condition)) => {
                let _ = writeln!(
                    out,
                    "\nwith {checked}: not feasible: {condition} fails first at t = {t:.3} s"
                );
            }
        }
        if self.worst_residual > 1e-6 {
            let _ = writeln!(
                out,
                "warning: the motion is produced only approximately (residual up to {:.3e})",
                self.worst_residual
            );
        }
        let _ = writeln!(out, "\nwrote {}", self.files.join(", "));
        out
    }
}

/// What the figures are drawn from besides the motion: the names of the coordinates and
/// actuators, and the actuators' torque–speed plots, already drawn.
struct Outputs<'a> {
    info: &'a ModelInfo,
    coordinates: &'a [&'a str],
    actuators: &'a [&'a str],
    /// The loops' pin forces and the force elements', for the CSV.
    forces: &'a [&'a point_forces::ForceSeries<'a>],
    plots: Vec<(String, String)>,
}

/// `motion.csv` and the SVG figures; returns the files written.
fn write_outputs(
    folder: &Path,
    Outputs { info, coordinates, actuators, forces, plots }: Outputs<'_>,
    scenario: &Scenario,
    trajectory: &Trajectory,
    samples: &[ContactSample],
) -> Result<Vec<String>, crate::failure::Problem> {
    // The coordinates the scenario prescribes and those the loops solve, in model order;
    // angles in degrees, lengths in metres.
    let closed = scenario.motion.closed_by_loops();
    let moving: Vec<usize> = (0..coordinates.len())
        .filter(|&i| scenario.listed.iter().chain(&closed).any(|id| id.index() == i))
        .collect();
    let angle = |i: usize| info.coordinates[i].angle;
    let shown = |i: usize, q: f64| if angle(i) { q.to_degrees() } else { q };
    // A point contact has no moment: its CSV has no M columns and its Fig. 3 no M/N panel.
    let has_moment = samples.iter().any(|s| s.moment.is_some());
    let moment = |sample: &ContactSample| sample.moment.unwrap_or(f64::NAN);
    let mut csv = String::from("t_s");
    for &i in &moving {
        let _ = write!(csv, ",{}_{}", coordinates[i], if angle(i) { "deg" } else { "m" });
    }
    csv.push_str(if has_moment { ",N,F,M,F_over_N,M_over_N" } else { ",N,F,F_over_N" });
    for a in actuators {
        let _ = write!(csv, ",{a}_nm");
    }
    for [x, y] in forces.iter().map(|f| &f.columns) {
        let _ = write!(csv, ",{x},{y}");
    }
    csv.push('\n');
    for (k, sample) in samples.iter().enumerate() {
        let mut row = vec![trajectory.times[k]];
        row.extend(moving.iter().map(|&i| shown(i, trajectory.q(k)[i])));
        row.extend([sample.normal, sample.tangential]);
        if has_moment {
            row.push(moment(sample));
        }
        row.push(sample.tangential / sample.normal);
        if has_moment {
            row.push(moment(sample) / sample.normal);
        }
        row.extend(trajectory.torques(k));
        row.extend(forces.iter().flat_map(|f| f.at(k)));
        let cells: Vec<String> = row.into_iter().map(csv_cell).collect();
        csv.push_str(&cells.join(","));
        csv.push('\n');
    }
    // Plots thin the 1 ms samples to about 2,000 points; the CSV has them all.
    let stride = (trajectory.len() / 2000).max(1);
    let points = |f: &dyn Fn(usize) -> f64| -> Vec<(f64, f64)> {
        (0..trajectory.len()).step_by(stride).map(|k| (trajectory.times[k], f(k))).collect()
    };
    let angles: Vec<Series<'_>> = moving
        .iter()
        .filter(|&&i| angle(i))
        .map(|&i| Series {
            name: coordinates[i],
            points: points(&|k| trajectory.q(k)[i].to_degrees()),
        })
        .collect();
    let normal = vec![Series { name: "N", points: points(&|k| samples[k].normal) }];
    // F/N and M/N in a panel each, with the paper's claims: on one axis, paper A's F/N (about
    // 0.005) would be flattened by its M/N (about 0.2 m).
    let friction_claim = claim_line(scenario, "required_friction_coefficient", "f");
    let length_claim = claim_line(scenario, "required_half_foot_length_m", "a");
    let mut ratios = vec![Panel {
        y_label: "F/N",
        series: vec![Series {
            name: "F/N",
            points: points(&|k| samples[k].tangential / samples[k].normal),
        }],
        references: friction_claim.iter().map(reference_line).collect(),
    }];
    if has_moment {
        ratios.push(Panel {
            y_label: "M/N, m",
            series: vec![Series {
                name: "M/N",
                points: points(&|k| moment(&samples[k]) / samples[k].normal),
            }],
            references: length_claim.iter().map(reference_line).collect(),
        });
    }
    let files = [
        ("motion.csv".to_string(), csv),
        (
            "fig2_angles.svg".into(),
            line_chart("Fig. 2: link angles", "t, s", "angle, degrees", &angles),
        ),
        (
            "fig2_normal_force.svg".into(),
            line_chart("Fig. 2: normal force on the foot", "t, s", "N, newtons", &normal),
        ),
        (
            "fig3_ratios.svg".into(),
            panels("Fig. 3: friction force and moment over the normal force", "t, s", &ratios),
        ),
    ];
    crate::files::write_files(folder, files.into_iter().chain(plots))
}

/// A number for the CSV, or an empty cell where it is not finite (a ratio at N = 0), so that
/// no reader meets NaN or inf.
fn csv_cell(value: f64) -> String {
    if value.is_finite() { value.to_string() } else { String::new() }
}

/// The paper's claim on a quantity, if the scenario states one, as a reference line: its
/// label (the claim's text, else the symbol and its number) and its value.
fn claim_line(scenario: &Scenario, key: &str, symbol: &str) -> Option<(String, f64)> {
    let Claim { value, at_least, text } = scenario.claims.get(key)?;
    let (relation, number) = match (value, at_least) {
        (Some(value), _) => ("=", *value),
        (None, Some(bound)) => ("≥", *bound),
        (None, None) => return None,
    };
    let words = text.clone().unwrap_or_else(|| format!("{symbol} {relation} {number}"));
    Some((format!("paper: {words}"), number))
}

fn reference_line((label, value): &(String, f64)) -> Reference<'_> {
    Reference { label, value: *value }
}
