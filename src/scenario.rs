//! Scenario files for `exo feasibility`: which phase and contact, how long, and the
//! programme motion of each coordinate (held, or paper A's exponential approach law), with
//! values written as constant expressions (`82*pi/180`). Unknown keys and coordinates are
//! errors with their line.

use model_spec::Span;
use runtime::model::{ContactId, ContactReactions, Model, PhaseId};
use runtime::motion::{Law, ProgrammeMotion};
use serde::Deserialize;
use std::collections::BTreeMap;

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Scenario {
    /// The model the scenario is for (checked against the model file given).
    pub model: Option<String>,
    pub phase: String,
    pub contact: String,
    pub duration_s: f64,
    pub step_s: f64,
    /// Friction coefficient and half foot length to check; the model's values by default.
    pub friction: Option<String>,
    pub half_length: Option<String>,
    pub coordinates: BTreeMap<String, CoordinateLaw>,
    #[serde(default)]
    pub claims: BTreeMap<String, Claim>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields, rename_all = "snake_case")]
pub enum CoordinateLaw {
    Held(String),
    Approach { from: String, to: String, rate: String },
}

/// A number a paper states, to print next to the project's.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Claim {
    pub value: Option<f64>,
    pub at_least: Option<f64>,
    pub text: Option<String>,
}

/// The scenario that reproduces paper A's Figs. 2–3.
pub const PAPER_A: &str = include_str!("../model-spec/scenarios/garcia2023_figs2_3.yaml");

impl Scenario {
    pub fn parse(text: &str, file: &str) -> Result<Scenario, String> {
        let scenario: Scenario =
            serde_saphyr::from_str(text).map_err(|e| format!("{file}: {e}"))?;
        if !(scenario.duration_s.is_finite() && scenario.duration_s > 0.0) {
            return Err(format!(
                "{file}: duration_s must be positive, not {}",
                scenario.duration_s
            ));
        }
        if !(scenario.step_s.is_finite()
            && scenario.step_s > 0.0
            && scenario.step_s <= scenario.duration_s)
        {
            return Err(format!(
                "{file}: step_s must be positive and at most duration_s, not {}",
                scenario.step_s
            ));
        }
        Ok(scenario)
    }

    /// The programme motion for `coordinates` (in model order); unlisted ones are held at 0.
    pub fn motion(&self, coordinates: &[&str]) -> Result<ProgrammeMotion, String> {
        if let Some(unknown) =
            self.coordinates.keys().find(|name| !coordinates.contains(&name.as_str()))
        {
            return Err(format!(
                "scenario: {}",
                model_spec::diagnostic::unknown_name(unknown, "coordinate", coordinates)
            ));
        }
        let laws = coordinates
            .iter()
            .map(|name| match self.coordinates.get(*name) {
                None => Ok(Law::Held(0.0)),
                Some(CoordinateLaw::Held(value)) => Ok(Law::Held(constant(value, name)?)),
                Some(CoordinateLaw::Approach { from, to, rate }) => Ok(Law::ExponentialApproach {
                    start: constant(from, name)?,
                    target: constant(to, name)?,
                    rate: constant(rate, name)?,
                }),
            })
            .collect::<Result<Vec<_>, String>>()?;
        Ok(ProgrammeMotion { laws })
    }

    /// The motion with every approach law's rate set to `rate` and its initial deviation from
    /// the target scaled by `deviation` (1 keeps the scenario's start).
    pub fn varied_motion(
        &self,
        coordinates: &[&str],
        rate: f64,
        deviation: f64,
    ) -> Result<ProgrammeMotion, String> {
        let mut motion = self.motion(coordinates)?;
        for law in &mut motion.laws {
            if let Law::ExponentialApproach { start, target, rate: law_rate } = law {
                *start = *target - deviation * (*target - *start);
                *law_rate = rate;
            }
        }
        Ok(motion)
    }

    pub fn steps(&self) -> usize {
        (self.duration_s / self.step_s).round().max(1.0) as usize
    }
}

/// A constant expression's value (numbers, `pi`, + − * / ^, sin, cos, sqrt).
pub fn constant(text: &str, what: &str) -> Result<f64, String> {
    model_spec::expr::parse(text, Span::default()).and_then(|e| e.eval(&|_| None)).map_err(|d| {
        format!("scenario: the value `{text}` for `{what}` is not a constant: {}", d.message)
    })
}

/// A scenario bound to a model: read from its file (or the model's default), with the phase
/// it runs in, its contact, and where the contact's reactions are among the phase's.
pub struct Bound {
    pub scenario: Scenario,
    pub phase: PhaseId,
    pub contact: ContactId,
    pub reactions: ContactReactions,
}

/// Reads the scenario (`file`, or the model's default) and checks it against the model.
pub fn bind(model: &dyn Model, file: Option<&std::path::Path>) -> Result<Bound, String> {
    let info = model.info();
    let scenario = match file {
        Some(file) => {
            let text = std::fs::read_to_string(file)
                .map_err(|e| format!("cannot read {}: {e}", file.display()))?;
            Scenario::parse(&text, &file.display().to_string())?
        }
        None if info.name == "garcia2023_exoskeleton" => {
            Scenario::parse(PAPER_A, "model-spec/scenarios/garcia2023_figs2_3.yaml")?
        }
        None => {
            return Err(format!(
                "model `{}` has no default scenario: give one with --scenario FILE (see model-spec/scenarios/)",
                info.name
            ));
        }
    };
    if let Some(expected) = &scenario.model
        && expected != &info.name
    {
        return Err(format!("the scenario is for model `{expected}`, not `{}`", info.name));
    }
    let phase = info.phase(&scenario.phase).map_err(|e| format!("scenario: {e}"))?;
    let contact = info.contact(&scenario.contact).map_err(|e| format!("scenario: {e}"))?;
    let Some(active) = info.phase_contact(phase, contact) else {
        return Err(format!(
            "scenario: contact `{}` is not active in phase `{}`",
            scenario.contact, scenario.phase
        ));
    };
    Ok(Bound { scenario, phase, contact, reactions: active.reactions })
}
