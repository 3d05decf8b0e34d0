//! `exo gait MODEL.yaml [--steps N] [--case K] [--cases FILE] [--tuned] [--friction F]
//! [--touchdown-s S] [--periodic [--level-ground]] [--region …] [--out DIR] [--json]
//! [--backend …]`: paper B's biped walking
//! on, full step after full step with the touchdown impacts between and the legs swapped
//! ([`exo_papers::paper_b::walking`]), for one of the cases file's settings: each step's ρ,
//! torso range, feet's smallest vertical reactions, needed friction, touchdown speed and
//! impact loss, a figure of them against the step number, the walk as an animated stick
//! figure, and where and why the walk stopped if it did; with `--periodic`, the periodic gait,
//! its Floquet multipliers and whether its step can be walked
//! ([`exo_papers::paper_b::periodic_gait`]); with `--region`, the steps walked from starts
//! perturbed in the torso and the ankle ([`exo_papers::paper_b::walk_region`]), mapped.

use crate::animation::{Frame, animated_walk};
use crate::backend::Backend;
use crate::failure::{Failure, Problem};
use crate::flags::positive;
use crate::heat_map::{Grid, heat_map};
use crate::plot::{Panel, Series, line_chart, panels};
use crate::report::Findings;
use exo_interface::{Model, ModelInfo};
use exo_papers::paper_b::cases::{CASES, Cases, Reading, SEARCH};
use exo_papers::paper_b::full_step::tune_full_step;
use exo_papers::paper_b::full_step::{FullStepSettings, desired_start};
use exo_papers::paper_b::one_step_study::Pose;
use exo_papers::paper_b::periodic_gait::StepStart;
use exo_papers::paper_b::periodic_gait::{
    PeriodicGait, PeriodicGaitError, START_NAMES, Unknowns, periodic_gait,
};
use exo_papers::paper_b::periodic_study::{Beta0, PeriodicRow, study_periodic_gaits};
use exo_papers::paper_b::step::StepSettings;
use exo_papers::paper_b::step::{Biped, BipedNames, WalkError};
use exo_papers::paper_b::walk_region::{Outcome, Region, walk_region};
use exo_papers::paper_b::walking::{
    Impulse, Walk, WalkFailure, WalkFailureReason, WalkSample, WalkSettings, WalkedStep, walk_from,
};
use serde_json::{Value, json};
use std::fmt::Write;
use std::path::{Path, PathBuf};

/// `exo gait`'s arguments.
#[derive(clap::Args)]
pub struct Args {
    /// The model file (YAML) of a biped laid out as paper B's, with a double-support phase.
    model: PathBuf,
    /// How many steps to walk.
    #[arg(long, value_name = "N", default_value_t = 10, allow_hyphen_values = true)]
    steps: i64,
    /// Which of the cases file's settings to walk, counting from 1.
    #[arg(long, value_name = "K", default_value_t = 1, allow_hyphen_values = true)]
    case: i64,
    /// The settings (default: the paper's, model-spec/scenarios/lavrovsky2014_full_step.yaml).
    #[arg(long)]
    cases: Option<PathBuf>,
    /// Walk with the ankle springs' β₀ tuned for the most accurate first step, instead of the
    /// case's own.
    #[arg(long)]
    tuned: bool,
    /// The floor's friction coefficient: a step whose loaded feet or touchdown impulses need
    /// more is a slip (without it, slipping is not checked).
    #[arg(long, value_parser = positive, allow_hyphen_values = true)]
    friction: Option<f64>,
    /// How long a touchdown lasts, s: the trailing foot's load before it pushes over that
    /// time, so a small pulling impulse of the rigid impact does not lift it (default 0, the
    /// rigid impact's rule: every normal impulse must push).
    #[arg(long = "touchdown-s", value_name = "S", default_value_t = 0.0, value_parser = crate::flags::finite, allow_hyphen_values = true)]
    touchdown_s: f64,
    /// Also find the periodic gait: the return map's fixed point by Newton's method, its
    /// Floquet multipliers, whether it is stable, and whether its step can be walked (or why
    /// none was found: JSON `periodic_error`).
    #[arg(long)]
    periodic: bool,
    /// With --periodic: the periodic gait on level ground, β₀ chosen with the start (from the
    /// case's, or the tuned one) so that the rear foot starts every step at the floor's level.
    #[arg(long, requires = "periodic")]
    level_ground: bool,
    /// Also walk from starts perturbed over a grid of the torso's angle and rate (and along
    /// the passive ankle's angle): around the periodic gait's start with --periodic, else the
    /// desired one; steps walked until failure, in parallel, and a map of them (region.svg).
    #[arg(long)]
    region: bool,
    /// The grid's half-width in the torso's angle, rad.
    #[arg(long, value_name = "RAD", default_value_t = 0.004, value_parser = positive, allow_hyphen_values = true)]
    region_torso: f64,
    /// The grid's half-width in the torso's rate, rad/s.
    #[arg(long, value_name = "RAD_S", default_value_t = 0.04, value_parser = positive, allow_hyphen_values = true)]
    region_torso_rate: f64,
    /// The line's half-width in the front ankle's (shin's) angle, rad.
    #[arg(long, value_name = "RAD", default_value_t = 0.004, value_parser = positive, allow_hyphen_values = true)]
    region_ankle: f64,
    /// Points along each of the grid's axes and the ankle's line (2 to 101).
    #[arg(long, value_name = "N", default_value_t = 21, allow_hyphen_values = true)]
    region_points: i64,
    /// Where to write the figure (default `out/gait/<model>`).
    #[arg(long)]
    out: Option<PathBuf>,
    #[command(flatten)]
    backend: Backend,
    /// Refuse more steps than this (default 10,000).
    #[arg(long, value_name = "N", default_value_t = crate::limits::WALKED_STEPS, allow_hyphen_values = true)]
    max_steps: u64,
}

pub fn run(args: &Args) -> Result<Findings, Failure> {
    if args.touchdown_s < 0.0 {
        return Err(Problem::flag(
            "--touchdown-s",
            format!("{} s: a touchdown's duration cannot be negative", args.touchdown_s),
        )
        .into());
    }
    if args.steps < 1 {
        return Err(
            Problem::flag("--steps", format!("{} steps: walk at least one", args.steps)).into()
        );
    }
    crate::limits::within(args.steps as f64, args.max_steps, "the walk", "steps", "--max-steps")?;
    let model = crate::limits::load_model(&args.model)?;
    let cases = super::read_input(args.cases.as_deref(), "--cases", CASES, Cases::parse)?;
    let count = cases.cases.len();
    let case =
        usize::try_from(args.case).ok().filter(|k| (1..=count).contains(k)).ok_or_else(|| {
            Problem::flag(
                "--case",
                format!("case {}: the cases file has cases 1 to {count}", args.case),
            )
        })?;
    let region_points = match usize::try_from(args.region_points) {
        Ok(points @ 2..=101) => points,
        _ => {
            return Err(Problem::flag(
                "--region-points",
                format!("{} points: give 2 to 101", args.region_points),
            )
            .into());
        }
    };
    let region = args.region.then_some(RegionRequest {
        torso: args.region_torso,
        torso_rate: args.region_torso_rate,
        ankle: args.region_ankle,
        points: region_points,
    });
    let folder = super::output_folder(args.out.as_deref(), "gait", &model.name);
    let request = Request {
        cases: &cases,
        case: case - 1,
        steps: args.steps as usize,
        tuned: args.tuned,
        friction: args.friction,
        touchdown_duration: args.touchdown_s,
        periodic: args.periodic,
        level_ground: args.level_ground,
        region,
    };
    analyse(&model, &request, &folder, args.backend)
}

/// What to walk.
pub struct Request<'a> {
    pub cases: &'a Cases,
    /// From 0.
    pub case: usize,
    pub steps: usize,
    pub tuned: bool,
    pub friction: Option<f64>,
    pub touchdown_duration: f64,
    pub periodic: bool,
    pub level_ground: bool,
    pub region: Option<RegionRequest>,
}

/// The perturbations of `--region`: half-widths and points per axis.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RegionRequest {
    pub torso: f64,
    pub torso_rate: f64,
    pub ankle: f64,
    pub points: usize,
}

impl RegionRequest {
    /// `points` values evenly from −`half_width` to `half_width`.
    fn axis(&self, half_width: f64) -> Vec<f64> {
        let last = (self.points - 1) as f64;
        (0..self.points).map(|k| half_width * (2.0 * k as f64 / last - 1.0)).collect()
    }
}

impl Request<'_> {
    /// What the periodic gait's search may change.
    fn unknowns(&self) -> Unknowns {
        if self.level_ground { Unknowns::LevelGround } else { Unknowns::Start }
    }
}

/// The walk a request asks for, its figure written into `folder`, and its report.
pub fn analyse(
    file: &exo_model_spec::Model,
    request: &Request<'_>,
    folder: &Path,
    backend: Backend,
) -> Result<Findings, Failure> {
    let mut model = crate::backend::open(file, backend)?;
    let cases = request.cases;
    cases.check_model(model.info())?;
    let case = &cases.cases[request.case];
    let place = cases.place(case);
    let in_case = |error: WalkError| {
        Problem::input(
            cases.input.file(),
            Some(place),
            format!("case {}: {error}", request.case + 1),
        )
    };
    let biped = Biped::new(model.as_ref(), &BipedNames::default()).map_err(Problem::request)?;
    let load = model.info().parameter(&cases.load_parameter).map_err(Problem::request)?;
    model.set_parameter(load, cases.load_kg).map_err(Problem::request)?;
    let mut settings = cases.settings(case, case.beta0_rad, &Reading::default());
    if request.tuned {
        let tuned = tune_full_step(model.as_mut(), &biped, &settings, &SEARCH).map_err(in_case)?;
        settings = cases.settings(case, tuned.neutral_angle, &Reading::default());
    }
    let walk_settings = WalkSettings {
        step: settings,
        steps: request.steps,
        friction: request.friction,
        touchdown_duration: request.touchdown_duration,
    };
    let mut states = Vec::new();
    let mut record = |s: WalkSample<'_>| states.push((s.step, s.t, s.origin, s.q.to_vec()));
    let walked = walk_from(model.as_mut(), &biped, &walk_settings, None, Some(&mut record))
        .map_err(in_case)?;
    // A setting with no periodic gait is a finding, reported beside the walk.
    let periodic = request
        .periodic
        .then(|| periodic_gait(model.as_mut(), &biped, &walk_settings, request.unknowns()));
    let region = match request.region {
        Some(asked) => {
            let (start, step) = match &periodic {
                Some(Ok(gait)) => {
                    (gait.fixed_point, with_neutral_angle(&settings, gait.neutral_angle))
                }
                _ => {
                    let [q, qd] =
                        desired_start(model.as_mut(), &biped, &settings).map_err(in_case)?;
                    let measured = biped.measured(model.as_ref()).map_err(in_case)?;
                    (
                        StepStart::of(model.as_ref(), &measured, [&q, &qd]).map_err(in_case)?,
                        settings,
                    )
                }
            };
            let axes =
                [asked.axis(asked.torso), asked.axis(asked.torso_rate), asked.axis(asked.ankle)];
            let region_settings = WalkSettings { step, ..walk_settings };
            let region = walk_region(
                model.as_ref(),
                &biped,
                &region_settings,
                &start,
                [&axes[0], &axes[1], &axes[2]],
                &super::ProgressBars::default(),
            )
            .map_err(in_case)?;
            Some(region)
        }
        None => None,
    };
    let report = Report {
        request,
        neutral_angle: settings.step.neutral_angle,
        period: settings.step.gait.period,
        walk: &walked,
        periodic: periodic.as_ref(),
        region: region.as_ref(),
        info: model.info(),
    };
    let frames = frames(model.as_ref(), &biped, &states).map_err(Problem::request)?;
    let title = format!("{}: case {} walking on", cases.model, request.case + 1);
    let mut figures = vec![("per_step.svg", report.figure())];
    figures.extend(animated_walk(&title, &frames).map(|svg| ("walk.svg", svg)));
    if let Some(region) = &region {
        figures.extend(region_figures(region, request.steps));
    }
    let files = crate::files::write_files(folder, figures)?;
    Ok(Findings::with_files(report.text(), report.json(), model.backend().name(), files))
}

/// The walk's states as the animation's frames: the biped's pose in each step's frame
/// ([`Pose::at`]) moved into the first step's.
fn frames(
    model: &dyn Model,
    biped: &Biped,
    states: &[(usize, f64, [f64; 2], Vec<f64>)],
) -> Result<Vec<Frame>, WalkError> {
    states
        .iter()
        .map(|(step, t, [x, y], q)| {
            let pose = Pose::at(model, biped, q)?;
            let moved = |[px, py]: [f64; 2]| [x + px, y + py];
            Ok(Frame {
                t: *t,
                hip: moved(pose.hip),
                knees: pose.knees.map(moved),
                ankles: pose.ankles.map(moved),
                torso_top: moved(pose.torso_top),
                step: *step,
            })
        })
        .collect()
}

/// A walk, for the text and JSON reports.
struct Report<'a> {
    request: &'a Request<'a>,
    neutral_angle: f64,
    period: f64,
    walk: &'a Walk,
    periodic: Option<&'a Result<PeriodicGait, PeriodicGaitError>>,
    region: Option<&'a Region>,
    info: &'a ModelInfo,
}

/// `settings` with the ankle springs' β₀ at `neutral_angle`.
fn with_neutral_angle(settings: &FullStepSettings, neutral_angle: f64) -> FullStepSettings {
    FullStepSettings { step: StepSettings { neutral_angle, ..settings.step }, ..*settings }
}

/// A failure's kind, as the JSON names it.
fn kind(reason: &WalkFailureReason) -> &'static str {
    match reason {
        WalkFailureReason::HipFell { .. } | WalkFailureReason::TorsoFell { .. } => "fall",
        WalkFailureReason::LiftOff { .. } => "lift_off",
        WalkFailureReason::Stub { .. } => "stub",
        WalkFailureReason::MissedFloor { .. } => "missed_floor",
        WalkFailureReason::Slip { .. } => "slip",
        WalkFailureReason::Touchdown { .. } => "touchdown",
        WalkFailureReason::Step(_) => "step",
    }
}

fn impulse_json(impulse: &Impulse) -> Value {
    json!([impulse.tangential, impulse.normal])
}

fn step_json(s: &WalkedStep) -> Value {
    let touchdown = &s.touchdown;
    json!({
        "step": s.step,
        "rho_cm": s.rho * 100.0,
        "psi_min_rad": s.psi_range[0],
        "psi_max_rad": s.psi_range[1],
        // Adding zero prints an exact −0 (a foot unloaded on purpose) as 0.
        "min_normal_force_front_n": s.front.min_normal_force + 0.0,
        "min_normal_force_rear_n": s.rear.min_normal_force + 0.0,
        "required_friction": s.required_friction,
        "touchdown_speed_m_s": touchdown.speed,
        "impact_energy_loss_j": touchdown.energy_loss,
        "landing_m": touchdown.landing,
        "landing_impulse_n_s": impulse_json(&touchdown.landing_impulse),
        "trailing_impulse_n_s": impulse_json(&touchdown.trailing_impulse),
        "trailing_load_n": touchdown.trailing_load,
        "trailing_unloading_s": touchdown.unloading_time(),
    })
}

fn failure_json(failure: &WalkFailure) -> Value {
    json!({
        "step": failure.step,
        "t_s": failure.t,
        "kind": kind(&failure.reason),
        "reason": failure.reason.to_string(),
    })
}

/// The periodic gait's keys: the fixed point by coordinate (and `<coordinate>_rate`), the
/// multipliers, stability, and the periodic step walked.
fn periodic_json(info: &ModelInfo, periodic: &PeriodicGait) -> serde_json::Map<String, Value> {
    let [q, qd] = &periodic.state;
    let mut fixed_point = serde_json::Map::new();
    for (k, coordinate) in info.coordinates.iter().enumerate() {
        fixed_point.insert(coordinate.name.to_string(), json!(q[k]));
    }
    for (k, coordinate) in info.coordinates.iter().enumerate() {
        fixed_point.insert(format!("{}_rate", coordinate.name), json!(qd[k]));
    }
    let multipliers: Vec<Value> = periodic
        .multipliers
        .iter()
        .map(|m| json!({"re": m.re, "im": m.im + 0.0, "abs": m.norm()}))
        .collect();
    let start: serde_json::Map<String, Value> = START_NAMES
        .iter()
        .zip(periodic.fixed_point.numbers())
        .map(|(name, value)| (name.to_string(), json!(value)))
        .collect();
    [
        ("fixed_point", Value::Object(fixed_point)),
        ("periodic_beta0_rad", json!(periodic.neutral_angle)),
        ("fixed_point_start", Value::Object(start)),
        ("floquet_multipliers", json!(multipliers)),
        ("jacobian_check", json!(periodic.jacobian_check)),
        ("jacobian_check_relative", json!(periodic.relative_jacobian_check())),
        ("stable", json!(periodic.stable())),
        ("spectral_radius", json!(periodic.spectral_radius())),
        ("newton_iterations", json!(periodic.iterations)),
        ("fixed_point_residual", json!(periodic.residual)),
        ("return_residual", json!(periodic.residual_at_settings)),
        (
            "periodic_step",
            json!({
                "steps": periodic.walked.steps.iter().map(step_json).collect::<Vec<_>>(),
                "failure": periodic.walked.failure.as_ref().map(failure_json),
            }),
        ),
    ]
    .into_iter()
    .map(|(key, value)| (key.to_string(), value))
    .collect()
}

/// The region's map over the torso's angle and rate, and the steps against the ankle's change.
fn region_figures(region: &Region, asked: usize) -> [(&'static str, String); 2] {
    let values: Vec<Vec<Option<f64>>> =
        region.grid.iter().map(|row| row.iter().map(|o| Some(o.steps as f64)).collect()).collect();
    let grid = Grid {
        x_label: "change of psi, rad",
        y_label: "change of psi rate, rad/s",
        columns: &region.torso,
        rows: &region.torso_rate,
        values: &values,
        value_label: "steps walked",
        range: [0.0, asked as f64],
    };
    let map = heat_map("Steps walked from perturbed starts", &grid, Some([0.0, 0.0]));
    let line = Series {
        name: "steps walked",
        points: region.ankle.iter().map(|o| (o.perturbation.ankle, o.steps as f64)).collect(),
    };
    let ankle = line_chart(
        "Steps walked with the front ankle's angle changed at the start",
        "change of beta1, rad",
        "steps",
        &[line],
    );
    [("region.svg", map), ("region_ankle.svg", ankle)]
}

/// Steps walked from each perturbed start, and the failures that stopped them.
fn region_json(region: &Region) -> Value {
    let steps = |outcomes: &[Outcome]| outcomes.iter().map(|o| o.steps).collect::<Vec<_>>();
    let kinds = |outcomes: &[Outcome]| {
        outcomes.iter().map(|o| o.failure.as_ref().map(kind)).collect::<Vec<_>>()
    };
    json!({
        "torso_rad": region.torso,
        "torso_rate_rad_s": region.torso_rate,
        "steps_walked": region.grid.iter().map(|row| steps(row)).collect::<Vec<_>>(),
        "failures": region.grid.iter().map(|row| kinds(row)).collect::<Vec<_>>(),
        "ankle_rad": region.ankle.iter().map(|o| o.perturbation.ankle).collect::<Vec<_>>(),
        "ankle_steps_walked": steps(&region.ankle),
        "ankle_failures": kinds(&region.ankle),
    })
}

/// How many perturbed starts walked how far.
fn region_text(out: &mut String, region: &Region, asked: usize) {
    let outcomes: Vec<&Outcome> = region.grid.iter().flatten().chain(&region.ankle).collect();
    let all = outcomes.iter().filter(|o| o.steps == asked).count();
    let fewest = outcomes.iter().map(|o| o.steps).min().unwrap_or(0);
    let most = outcomes.iter().map(|o| o.steps).max().unwrap_or(0);
    let mut reasons = std::collections::BTreeMap::new();
    for outcome in &outcomes {
        if let Some(failure) = &outcome.failure {
            *reasons.entry(kind(failure)).or_insert(0usize) += 1;
        }
    }
    let reasons: Vec<String> =
        reasons.iter().map(|(kind, count)| format!("{kind} {count}")).collect();
    let _ = writeln!(
        out,
        "\nfrom {} perturbed starts (torso ±{:.3} rad × ±{:.3} rad/s, ankle ±{:.3} rad): {all} walked all {asked} steps; the others {fewest} to {most} steps; stopped by: {}",
        outcomes.len(),
        region.torso.last().copied().unwrap_or(0.0),
        region.torso_rate.last().copied().unwrap_or(0.0),
        region.ankle.last().map_or(0.0, |o| o.perturbation.ankle),
        if reasons.is_empty() { "nothing".to_string() } else { reasons.join(", ") },
    );
}

impl Report<'_> {
    fn json(&self) -> Value {
        let request = self.request;
        let mut json = json!({
            "model": request.cases.model,
            "case": request.case + 1,
            "beta0_rad": self.neutral_angle,
            "tuned": request.tuned,
            "friction": request.friction,
            "touchdown_s": request.touchdown_duration,
            "steps_asked": request.steps,
            "steps": self.walk.steps.iter().map(step_json).collect::<Vec<_>>(),
            "failure": self.walk.failure.as_ref().map(failure_json),
        });
        if let (Some(periodic), Value::Object(map)) = (self.periodic, &mut json) {
            match periodic {
                Ok(gait) => map.extend(periodic_json(self.info, gait)),
                Err(error) => {
                    map.insert("periodic_error".into(), json!(error.to_string()));
                }
            }
        }
        if let (Some(region), Value::Object(map)) = (self.region, &mut json) {
            map.insert("region".into(), region_json(region));
        }
        json
    }

    fn text(&self) -> String {
        let request = self.request;
        let case = &request.cases.cases[request.case];
        let mut out = String::new();
        let beta0 = if request.tuned { "tuned" } else { "the case's" };
        let friction = request
            .friction
            .map_or("not given, slipping not checked".to_string(), |f| format!("f = {f}"));
        let touchdown = match request.touchdown_duration {
            0.0 => "rigid, every normal impulse must push".to_string(),
            duration => format!("{duration} s long, the trailing foot's load pushing over it"),
        };
        let _ = writeln!(
            out,
            "paper B's biped walking on (model {}): case {}, law {}, c = {} N·m/rad, β₀ = {:.4} rad ({beta0}); {} steps of T = {} s asked; the floor's friction: {friction}; touchdown: {touchdown}\n",
            request.cases.model,
            request.case + 1,
            case.law,
            case.c_nm,
            self.neutral_angle,
            request.steps,
            self.period,
        );
        let _ = writeln!(
            out,
            "| step | ρ, cm | ψ range, rad | min R_1y, N | min R_2y, N | friction needed | touchdown speed, m/s | impact loss, J | landing (x, y), m |"
        );
        let _ = writeln!(out, "| ---: | ---: | :---: | ---: | ---: | ---: | ---: | ---: | :---: |");
        for s in &self.walk.steps {
            let t = &s.touchdown;
            let friction = s.required_friction.map_or("—".to_string(), |f| format!("{f:.3}"));
            let _ = writeln!(
                out,
                "| {} | {:.3} | [{:.4}, {:.4}] | {:.1} | {:.1} | {friction} | {:.2e} | {:.2e} | ({:.4}, {:+.1e}) |",
                s.step,
                s.rho * 100.0,
                s.psi_range[0],
                s.psi_range[1],
                s.front.min_normal_force + 0.0,
                s.rear.min_normal_force + 0.0,
                t.speed,
                t.energy_loss,
                t.landing[0],
                t.landing[1],
            );
        }
        match &self.walk.failure {
            None => {
                let _ = writeln!(out, "\nwalked all {} steps", self.walk.steps.len());
            }
            Some(failure) => {
                let _ = writeln!(
                    out,
                    "\nstopped in step {} at t = {:.4} s (from the walk's start): {}",
                    failure.step, failure.t, failure.reason
                );
            }
        }
        match self.periodic {
            Some(Ok(gait)) => self.periodic_text(&mut out, gait),
            Some(Err(error)) => {
                let _ = writeln!(out, "\nno periodic gait found: {error}");
            }
            None => {}
        }
        if let Some(region) = self.region {
            region_text(&mut out, region, self.request.steps);
        }
        let _ = writeln!(
            out,
            "\neach step starts where the one before ended, after its touchdown impact, the legs swapped and the origin at the foot that landed; R_2y is over double support only"
        );
        out
    }

    fn periodic_text(&self, out: &mut String, periodic: &PeriodicGait) {
        let verdict = if periodic.stable() { "stable" } else { "unstable" };
        let chosen = if self.request.level_ground { ", chosen for level ground" } else { "" };
        let _ = writeln!(
            out,
            "\nthe periodic gait at β₀ = {:.4} rad{chosen}: the step that returns to its own start, by Newton's method on the return map ({} iterations, start and image {:.1e} apart; {:.1e} at the walk's tolerances); {verdict}: a small error is multiplied by up to {:.4} per step",
            periodic.neutral_angle,
            periodic.iterations,
            periodic.residual,
            periodic.residual_at_settings,
            periodic.spectral_radius(),
        );
        let numbers: Vec<String> = START_NAMES
            .iter()
            .zip(periodic.fixed_point.numbers())
            .map(|(name, value)| format!("{name} = {value:.5}"))
            .collect();
        let _ = writeln!(out, "its start: {}", numbers.join(", "));
        let multipliers: Vec<String> = periodic
            .multipliers
            .iter()
            .map(|m| match m.im {
                0.0 => format!("{:.4}", m.re),
                im => format!(
                    "{:.4} {} {:.4}i (|{:.4}|)",
                    m.re,
                    if im < 0.0 { "−" } else { "+" },
                    im.abs(),
                    m.norm()
                ),
            })
            .collect();
        let _ = writeln!(
            out,
            "Floquet multipliers: {}, of the return map's Jacobian from the variational equations (central differences of the map differ from it by at most {:.1e}, {:.1e} of its largest entry)",
            multipliers.join(", "),
            periodic.jacobian_check,
            periodic.relative_jacobian_check()
        );
        let walked = match (&periodic.walked.failure, periodic.walked.steps.first()) {
            (None, Some(step)) => format!(
                "it can be walked: ρ = {:.3} cm, touchdown at {:.3} m/s losing {:.3} J",
                step.rho * 100.0,
                step.touchdown.speed,
                step.touchdown.energy_loss
            ),
            (Some(failure), _) => format!("it cannot be walked: {}", failure.reason),
            (None, None) => "it was not walked".to_string(),
        };
        let _ = writeln!(out, "{walked}");
    }

    /// The per-step figures against the step number.
    fn figure(&self) -> String {
        let steps = &self.walk.steps;
        let series = |name, value: fn(&WalkedStep) -> f64| Series {
            name,
            points: steps.iter().map(|s| (s.step as f64, value(s))).collect(),
        };
        let panel = |y_label, series| Panel { y_label, series, references: Vec::new() };
        let figures = [
            panel("rho, cm", vec![series("rho", |s| s.rho * 100.0)]),
            panel(
                "psi, rad",
                vec![series("psi min", |s| s.psi_range[0]), series("psi max", |s| s.psi_range[1])],
            ),
            panel(
                "min R_y, N",
                vec![
                    series("front foot", |s| s.front.min_normal_force),
                    series("rear foot (double support)", |s| s.rear.min_normal_force),
                ],
            ),
            panel("touchdown speed, m/s", vec![series("swing foot", |s| s.touchdown.speed)]),
        ];
        panels("Walking on: each step's figures", "step", &figures)
    }
}

/// The periodic gait of every case of `cases` at the paper's and at the tuned β₀, and on
/// level ground, with touchdowns of `touchdown_duration`: a Markdown table and its JSON.
pub fn periodic_study(
    file: &exo_model_spec::Model,
    cases: &Cases,
    touchdown_duration: f64,
    backend: Backend,
) -> Result<Findings, Failure> {
    let model = crate::backend::open(file, backend)?;
    cases.check_model(model.info())?;
    let progress = super::ProgressBars::default();
    let rows = study_periodic_gaits(model.as_ref(), cases, None, touchdown_duration, &progress)
        .map_err(Problem::request)?;
    let mut text = String::from(
        "| case | law | c, N·m/rad | β₀, rad | periodic gait | largest abs(μ) | stable | Jacobian: variational against differences, relative | rear foot's height at its start, mm | its step walked |\n| ---: | ---: | ---: | ---: | --- | ---: | :---: | ---: | ---: | --- |\n",
    );
    for row in &rows {
        let case = &cases.cases[row.case];
        let beta0 = row_beta0(row).1.map_or(String::new(), |value| format!("{value:.4} "));
        let cells = match &row.gait {
            Ok(gait) => format!(
                "found ({} Newton steps) | {:.4} | {} | {:.1e} | {:+.2} | {}",
                gait.iterations,
                gait.spectral_radius(),
                if gait.stable() { "yes" } else { "no" },
                gait.relative_jacobian_check(),
                gait.fixed_point.rear_foot[1] * 1e3,
                gait.walked
                    .failure
                    .as_ref()
                    .map_or("yes".to_string(), |f| format!("no: {}", f.reason)),
            ),
            Err(error) => format!("not found: {error} | — | — | — | — | —"),
        };
        let (law, c) = (case.law, case.c_nm);
        let kind = match row.beta0 {
            Beta0::Paper => "paper's",
            Beta0::Tuned => "tuned",
            Beta0::LevelGround => "level ground",
        };
        let _ = writeln!(text, "| {} | {law} | {c} | {beta0}({kind}) | {cells} |", row.case + 1);
    }
    let json_rows: Vec<Value> =
        rows.iter().map(|row| periodic_row_json(model.info(), row)).collect();
    Ok(Findings {
        text,
        json: json!({ "touchdown_s": touchdown_duration, "periodic_gaits": json_rows }),
    })
}

/// Where a row's β₀ came from, as the JSON names it, and its value (the gait's own on level
/// ground, unknown if none was found).
fn row_beta0(row: &PeriodicRow) -> (&'static str, Option<f64>) {
    match (row.beta0, &row.gait) {
        (Beta0::Paper, _) => ("paper", Some(row.neutral_angle)),
        (Beta0::Tuned, _) => ("tuned", Some(row.neutral_angle)),
        (Beta0::LevelGround, gait) => ("level_ground", gait.as_ref().ok().map(|g| g.neutral_angle)),
    }
}

/// A row of the study: its case, its β₀, and the periodic gait's keys or why there is none.
fn periodic_row_json(info: &ModelInfo, row: &PeriodicRow) -> Value {
    let mut map = match &row.gait {
        Ok(gait) => periodic_json(info, gait),
        Err(_) => serde_json::Map::new(),
    };
    let (kind, beta0) = row_beta0(row);
    map.insert("case".into(), json!(row.case + 1));
    map.insert("beta0".into(), json!(kind));
    map.insert("beta0_rad".into(), json!(beta0));
    map.insert("error".into(), json!(row.gait.as_ref().err().map(ToString::to_string)));
    Value::Object(map)
}
