//! Paper B's full-step cases (`model-spec/scenarios/lavrovsky2014_full_step.yaml`): the six
//! settings its text reports for a step with double support, each run on a model at the
//! paper's β₀ and with β₀ tuned: ρ, the torso's range and each foot's feasibility.

use crate::paper_b::double_support::{HeelOff, LoadSharing};
use crate::paper_b::full_step::{
    FullStepSample, FullStepSettings, TorsoChoice, full_step, tune_full_step,
};
use crate::paper_b::gait::Gait;
use crate::paper_b::step::{Biped, StepSettings, WalkError};
use crate::paper_b::torso::{GainUnits, TorsoGains};
use crate::paper_b::tuning::{Search, Tuned};
use exo_interface::{Model, ModelInfo, ParameterId};
use exo_model_spec::input::InputFile;
use exo_model_spec::{ErrorKind, LoadError};
use exo_runtime::sizing::{ActuatorSizing, size_actuators};
use serde::Deserialize;

/// The cases' file, as built into the program.
pub const CASES: (&str, &str) = (
    "model-spec/scenarios/lavrovsky2014_full_step.yaml",
    include_str!("../../../model-spec/scenarios/lavrovsky2014_full_step.yaml"),
);

/// The friction a foot needs is reported where it carries at least this share of the weight:
/// at touchdown a foot's vertical reaction is zero while its horizontal one need not be, and
/// the ratio is unbounded there.
pub const LOADED_SHARE: f64 = 0.05;

#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Cases {
    #[serde(deserialize_with = "exo_model_spec::input::string")]
    pub model: String,
    pub gait: GaitRow,
    #[serde(deserialize_with = "exo_model_spec::input::string")]
    pub load_parameter: String,
    pub load_kg: f64,
    pub double_support_s: f64,
    pub horizontal_share: f64,
    pub other_horizontal_shares: Vec<f64>,
    pub heel_off: HeelOffRow,
    pub other_heel_off_starts: Vec<f64>,
    pub cases: Vec<Case>,
    /// The file the cases were read from, for errors found later (a model they do not fit,
    /// a case that cannot be run).
    #[serde(skip)]
    pub input: InputFile,
}

#[derive(Debug, Clone, Copy, Deserialize)]
#[serde(deny_unknown_fields)]
#[allow(non_snake_case)]
pub struct GaitRow {
    pub h_cm: f64,
    pub L_cm: f64,
    pub T_s: f64,
    pub swing_height_cm: f64,
}

#[derive(Debug, Clone, Copy, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct HeelOffRow {
    pub start_reach: f64,
    pub longest_reach: f64,
}

/// One reported setting, as printed.
#[derive(Debug, Clone, Copy, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Case {
    pub law: u8,
    pub c_nm: f64,
    pub beta0_rad: f64,
    /// The first law's gains ξ_d, η_d, ξ_s, η_s as printed.
    #[serde(default, deserialize_with = "exo_model_spec::input::present")]
    pub gains: Option<Gains>,
    /// The second law's start (ψ₀, ψ̇₀).
    #[serde(default, deserialize_with = "exo_model_spec::input::present")]
    pub psi0: Option<[f64; 2]>,
    pub rho_cm: f64,
    #[serde(default, deserialize_with = "exo_model_spec::input::present")]
    pub psi_range_rad: Option<[f64; 2]>,
    /// Where the case is among the file's, counting from 0.
    #[serde(skip)]
    pub index: usize,
}

#[derive(Debug, Clone, Copy, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Gains {
    pub xi_d: f64,
    pub eta_d: f64,
    pub xi_s: f64,
    pub eta_s: f64,
}

impl Gains {
    /// The gains as the first torso law takes them, read in `units`.
    pub fn in_units(self, units: GainUnits) -> TorsoGains {
        TorsoGains { double: [self.xi_d, self.eta_d], single: [self.xi_s, self.eta_s], units }
    }
}

impl Cases {
    /// The cases in `text` (named `file` in errors), every value checked; all of the file's
    /// errors at once, each at its line.
    pub fn parse(text: &str, file: &str) -> Result<Cases, LoadError> {
        let (mut cases, mut input): (Cases, InputFile) = InputFile::read(text, file)?;
        let g = cases.gait;
        input.positive("gait.h_cm", g.h_cm, "h");
        input.positive("gait.L_cm", g.L_cm, "L");
        input.positive("gait.T_s", g.T_s, "T");
        input.positive("gait.swing_height_cm", g.swing_height_cm, "the swing height");
        input.positive("load_kg", cases.load_kg, "the load");
        if !(cases.double_support_s > 0.0 && cases.double_support_s < g.T_s) {
            let message = format!(
                "double support must end within the step (0 < {} < T = {})",
                cases.double_support_s, g.T_s
            );
            input.error("double_support_s", ErrorKind::InvalidValue, message);
        }
        let heel_off = cases.heel_off;
        let starts = std::iter::once(("heel_off.start_reach".to_string(), heel_off.start_reach))
            .chain(
                cases
                    .other_heel_off_starts
                    .iter()
                    .enumerate()
                    .map(|(k, &start)| (format!("other_heel_off_starts.{k}"), start)),
            );
        for (path, start) in starts {
            if !(0.0 < start && start < heel_off.longest_reach && heel_off.longest_reach < 1.0) {
                let message = format!(
                    "the heel-off reaches must satisfy 0 < start < longest < 1 (shares of the leg's length), not {start} and {}",
                    heel_off.longest_reach
                );
                input.error(&path, ErrorKind::InvalidValue, message);
            }
        }
        if cases.cases.is_empty() {
            input.error("cases", ErrorKind::InvalidValue, "the file has no cases");
        }
        for (k, case) in cases.cases.iter_mut().enumerate() {
            case.index = k;
            let message = match (case.law, case.gains, case.psi0) {
                (1, Some(_), None) | (2, None, Some(_)) => continue,
                (1, _, _) => "law 1 takes `gains` and no `psi0`".to_string(),
                (2, _, _) => "law 2 takes `psi0` and no `gains`".to_string(),
                (law, _, _) => format!("law {law}: the paper has laws 1 and 2"),
            };
            input.error(
                &format!("cases.{k}"),
                ErrorKind::InvalidValue,
                format!("case {}: {message}", k + 1),
            );
        }
        input.finish()?;
        cases.input = input;
        Ok(cases)
    }

    pub fn paper() -> Result<Cases, LoadError> {
        Cases::parse(CASES.1, CASES.0)
    }

    /// Checks that the cases are for `model`: the model they name, and a load parameter it
    /// has and that can be set.
    pub fn check_model(&self, model: &ModelInfo) -> Result<(), LoadError> {
        self.input.check_model(&self.model, &self.load_parameter, model)
    }

    /// `(line, column)` of `case` in the file.
    pub fn place(&self, case: &Case) -> (u64, u64) {
        self.input.line_column(&format!("cases.{}", case.index))
    }

    pub fn gait(&self) -> Gait {
        let g = self.gait;
        Gait {
            height: g.h_cm / 100.0,
            length: g.L_cm / 100.0,
            period: g.T_s,
            swing_height: g.swing_height_cm / 100.0,
        }
    }

    /// A case's settings at `neutral_angle`, with the file's readings but for `reading`.
    pub fn settings(&self, case: &Case, neutral_angle: f64, reading: &Reading) -> FullStepSettings {
        let torso = match case.gains {
            Some(gains) => TorsoChoice::First(gains.in_units(reading.units)),
            None => TorsoChoice::Second { start: case.psi0.unwrap_or_default() },
        };
        FullStepSettings {
            step: StepSettings::paper(self.gait(), case.c_nm, neutral_angle),
            load_sharing: LoadSharing {
                duration: self.double_support_s,
                horizontal_factor: reading.horizontal_share.unwrap_or(self.horizontal_share),
            },
            heel_off: HeelOff {
                start_reach: reading.heel_off_start.unwrap_or(self.heel_off.start_reach),
                longest_reach: self.heel_off.longest_reach,
            },
            torso,
        }
    }
}

/// Which reading of what the paper leaves open a run takes; `None` is the file's.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Reading {
    pub units: GainUnits,
    pub horizontal_share: Option<f64>,
    pub heel_off_start: Option<f64>,
}

impl Default for Reading {
    fn default() -> Self {
        Reading { units: GainUnits::Torque, horizontal_share: None, heel_off_start: None }
    }
}

/// One foot along a step: its smallest vertical reaction and the largest |R_x|/R_y where it
/// carries at least [`LOADED_SHARE`] of the weight (`None` if it never does).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Foot {
    pub min_normal_force: f64,
    pub required_friction: Option<f64>,
}

impl Foot {
    pub(crate) fn new() -> Foot {
        Foot { min_normal_force: f64::INFINITY, required_friction: None }
    }

    pub(crate) fn push(&mut self, [tangential, normal]: [f64; 2], weight: f64) {
        self.min_normal_force = self.min_normal_force.min(normal);
        if normal >= LOADED_SHARE * weight {
            let ratio = tangential.abs() / normal;
            self.required_friction = Some(self.required_friction.map_or(ratio, |r| r.max(ratio)));
        }
    }
}

/// One full step watched: ψ's range, each foot, and ψ(t) with the front foot's reactions.
#[derive(Debug, Clone, PartialEq)]
pub struct Watched {
    pub rho: f64,
    pub heel_off: f64,
    pub psi_range: [f64; 2],
    pub front: Foot,
    /// Over double support only: the rear foot swings after.
    pub rear: Foot,
    /// (t, ψ, R₁ₓ, R₁ᵧ) at every accepted step.
    pub samples: Vec<[f64; 4]>,
    /// Every actuator's peaks, RMS torque, work and motor side over the step.
    pub actuators: Vec<ActuatorSizing>,
}

/// An accepted step's state and torques, kept to size the actuators once the step is done
/// (the model is the step's while it runs).
struct Loaded {
    t: f64,
    q: Vec<f64>,
    qd: Vec<f64>,
    torques: Vec<f64>,
}

/// Runs one full step and watches it.
pub fn watch(
    model: &mut dyn Model,
    biped: &Biped,
    settings: &FullStepSettings,
) -> Result<Watched, WalkError> {
    let weight = {
        let torso = biped.torso(model)?;
        torso.total_mass * torso.gravity
    };
    let (mut front, mut rear) = (Foot::new(), Foot::new());
    let mut psi_range = [f64::INFINITY, f64::NEG_INFINITY];
    let mut samples = Vec::new();
    let mut states = Vec::new();
    let mut observe = |s: FullStepSample<'_>| {
        states.push(Loaded {
            t: s.t,
            q: s.q.to_vec(),
            qd: s.qd.to_vec(),
            torques: s.torques.to_vec(),
        });
        let psi = s.q[biped.psi.index()];
        psi_range = [psi_range[0].min(psi), psi_range[1].max(psi)];
        front.push(s.front, weight);
        if s.double_support {
            rear.push(s.rear, weight);
        }
        samples.push([s.t, psi, s.front[0], s.front[1]]);
    };
    let end = full_step(model, biped, settings, Some(&mut observe))?;
    let along =
        states.iter().map(|s| (s.t, [s.q.as_slice(), s.qd.as_slice()], s.torques.as_slice()));
    let actuators = size_actuators(model, along)?;
    Ok(Watched {
        rho: end.end.rho,
        heel_off: end.heel_off,
        psi_range,
        front,
        rear,
        samples,
        actuators,
    })
}

/// Where β₀ is searched for the full step: wider than for single support, since the second
/// law's printed β₀ reach 0.3 rad.
pub const SEARCH: Search = Search { range: [-0.8, 0.8], points: 81, tolerance: 1e-6 };

/// A case on the project's model, at the paper's β₀ and tuned.
#[derive(Debug, Clone)]
pub struct CaseResult {
    pub case: Case,
    pub at_paper: Watched,
    pub tuned: Tuned,
    pub at_tuned: Watched,
}

impl CaseResult {
    /// How much more torque the springs exert at the paper's β₀ than at the tuned one, at
    /// every β, N·m: c·(β − β₀ᵖ) − c·(β − β₀*) = c·(β₀* − β₀ᵖ).
    pub fn spring_torque_difference(&self) -> f64 {
        self.case.c_nm * (self.tuned.neutral_angle - self.case.beta0_rad)
    }
}

/// Runs `case` on `model` (its load set through `load`) with `reading`.
pub fn run_case(
    model: &mut dyn Model,
    biped: &Biped,
    cases: &Cases,
    load: ParameterId,
    case: &Case,
    reading: &Reading,
) -> Result<CaseResult, WalkError> {
    model.set_parameter(load, cases.load_kg)?;
    let settings = cases.settings(case, case.beta0_rad, reading);
    let at_paper = watch(model, biped, &settings)?;
    let tuned = tune_full_step(model, biped, &settings, &SEARCH)?;
    let at_tuned = watch(model, biped, &cases.settings(case, tuned.neutral_angle, reading))?;
    Ok(CaseResult { case: *case, at_paper, tuned, at_tuned })
}
