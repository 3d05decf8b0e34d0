//! `exo gait MODEL.yaml [--steps N] [--case K] [--cases FILE] [--tuned] [--friction F]
//! [--out DIR] [--json] [--backend …]`: paper B's biped walking on, full step after full step
//! with the touchdown impacts between and the legs swapped
//! ([`exo_papers::paper_b::walking`]), for one of the cases file's settings: each step's ρ,
//! torso range, feet's smallest vertical reactions, needed friction, touchdown speed and
//! impact loss, a figure of them against the step number, and where and why the walk
//! stopped if it did.

use crate::backend::Backend;
use crate::failure::{Failure, Problem};
use crate::flags::positive;
use crate::plot::{Panel, Series, panels};
use crate::report::Findings;
use exo_papers::paper_b::cases::{CASES, Cases, Reading, SEARCH};
use exo_papers::paper_b::full_step::tune_full_step;
use exo_papers::paper_b::step::{Biped, BipedNames, WalkError};
use exo_papers::paper_b::walking::{
    Impulse, Walk, WalkFailure, WalkFailureReason, WalkSettings, WalkedStep, walk,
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
    /// Where to write the figure (default `out/gait/<model>`).
    #[arg(long)]
    out: Option<PathBuf>,
    #[command(flatten)]
    backend: Backend,
    /// Refuse more steps than this (default 10,000).
    #[arg(long, value_name = "N", default_value_t = crate::limits::WALKED_STEPS, allow_hyphen_values = true)]
    max_steps: u64,
}

pub fn run(args: &Args, json: bool) -> Result<(), Failure> {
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
    let folder = super::output_folder(args.out.as_deref(), "gait", &model.name);
    let request = Request {
        cases: &cases,
        case: case - 1,
        steps: args.steps as usize,
        tuned: args.tuned,
        friction: args.friction,
        touchdown_duration: args.touchdown_s,
    };
    analyse(&model, &request, &folder, args.backend)?.print(json);
    Ok(())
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
    let walked = walk(model.as_mut(), &biped, &walk_settings).map_err(in_case)?;
    let report = Report {
        request,
        neutral_angle: settings.step.neutral_angle,
        period: settings.step.gait.period,
        walk: &walked,
    };
    let files = crate::files::write_files(folder, [("per_step.svg", report.figure())])?;
    Ok(Findings::with_files(report.text(), report.json(), model.backend().name(), files))
}

/// A walk, for the text and JSON reports.
struct Report<'a> {
    request: &'a Request<'a>,
    neutral_angle: f64,
    period: f64,
    walk: &'a Walk,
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

impl Report<'_> {
    fn json(&self) -> Value {
        let request = self.request;
        json!({
            "model": request.cases.model,
            "case": request.case + 1,
            "beta0_rad": self.neutral_angle,
            "tuned": request.tuned,
            "friction": request.friction,
            "touchdown_s": request.touchdown_duration,
            "steps_asked": request.steps,
            "steps": self.walk.steps.iter().map(step_json).collect::<Vec<_>>(),
            "failure": self.walk.failure.as_ref().map(failure_json),
        })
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
        let _ = writeln!(
            out,
            "\neach step starts where the one before ended, after its touchdown impact, the legs swapped and the origin at the foot that landed; R_2y is over double support only"
        );
        out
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
