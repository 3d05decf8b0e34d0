//! Scenario files (`exo feasibility`, `exo sweep`): which phase and contact, how long, and the
//! programme motion of each coordinate (held, or paper A's exponential approach law), with
//! values written as constant expressions (`82*pi/180`); in a model with loops, of its
//! independent coordinates only, the others left to the loops. A file is read and checked against
//! the model's description in one step, so that every error, a YAML one, a value out of
//! range or a name the model lacks, points at its line and column.

use std::collections::BTreeMap;

use exo_interface::motion::{Law, ProgrammeMotion};
use exo_interface::{
    ContactId, ContactLimits, ContactReactions, CoordinateId, ForceId, ModelInfo, PhaseId,
};
use serde::Deserialize;
use serde_saphyr::Spanned;

use crate::checks::Bound as ValueBound;
use crate::diagnostic::{ErrorKind, LoadError};
use crate::input::{ConstantText, InputFile, YamlString, constant, present, present_string};

/// The file as written, every value with its place; names and texts must be YAML strings and
/// an optional key, where written, must hold a value (see [`crate::input`]).
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct ScenarioFile {
    /// The model the scenario is for (checked against the model file given).
    #[serde(default, deserialize_with = "present")]
    model: Option<Spanned<YamlString>>,
    phase: Spanned<YamlString>,
    contact: Spanned<YamlString>,
    duration_s: Spanned<f64>,
    step_s: Spanned<f64>,
    /// Friction coefficient and half foot length to check; the model's values by default.
    #[serde(default, deserialize_with = "present")]
    friction: Option<Spanned<ConstantText>>,
    #[serde(default, deserialize_with = "present")]
    half_length: Option<Spanned<ConstantText>>,
    /// Force elements' limits to check, in place of the model's (`thigh_cuff: 200`).
    #[serde(default)]
    max_force: BTreeMap<YamlString, Spanned<ConstantText>>,
    coordinates: BTreeMap<YamlString, Spanned<CoordinateLaw>>,
    #[serde(default)]
    claims: BTreeMap<YamlString, Claim>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields, rename_all = "snake_case")]
enum CoordinateLaw {
    Held(ConstantText),
    Approach { from: ConstantText, to: ConstantText, rate: ConstantText },
}

/// A number a paper states, to print next to the project's.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Claim {
    #[serde(default, deserialize_with = "present")]
    pub value: Option<f64>,
    #[serde(default, deserialize_with = "present")]
    pub at_least: Option<f64>,
    #[serde(default, deserialize_with = "present_string")]
    pub text: Option<String>,
}

/// A scenario checked against its model: every value in range, every name the model's.
#[derive(Debug)]
pub struct Scenario {
    pub phase: PhaseId,
    pub contact: ContactId,
    /// Where the contact's reactions are among the phase's.
    pub reactions: ContactReactions,
    pub duration_s: f64,
    pub step_s: f64,
    pub friction: Option<f64>,
    pub half_length: Option<f64>,
    /// The force elements' limits the file gives in place of the model's.
    pub max_force: Vec<(ForceId, f64)>,
    /// A law for every coordinate, in model order; those the file does not list are held at 0,
    /// or, in a model with loops, left to the loops ([`Law::ClosedByLoops`], from the
    /// reference pose).
    pub motion: ProgrammeMotion,
    /// The coordinates the file lists, in model order.
    pub listed: Vec<CoordinateId>,
    pub claims: BTreeMap<String, Claim>,
    /// The file it was read from, for the places of its values (a coordinate's law that
    /// makes the run overflow).
    pub input: InputFile,
}

/// The scenario in `text` (named `file` in errors), checked against the model `info`
/// describes; every mistake of the file is reported at once.
pub fn read(info: &ModelInfo, text: &str, file: &str) -> Result<Scenario, LoadError> {
    let (raw, mut input): (ScenarioFile, InputFile) = InputFile::read(text, file)?;
    if let Some(expected) = &raw.model {
        input.for_model("model", &expected.value.0, &info.name);
    }
    let phase = match info.phase(&raw.phase.value.0) {
        Ok(phase) => Some(phase),
        Err(e) => {
            input.error_at(&raw.phase.referenced, ErrorKind::UnknownPhase, e.to_string());
            None
        }
    };
    let contact = match info.contact(&raw.contact.value.0) {
        Ok(contact) => Some(contact),
        Err(e) => {
            input.error_at(&raw.contact.referenced, ErrorKind::UnknownContact, e.to_string());
            None
        }
    };
    let active = match (phase, contact) {
        (Some(phase), Some(contact)) => match info.phase_contact(phase, contact) {
            Ok(active) => Some(active),
            Err(e) => {
                input.error_at(&raw.contact.referenced, ErrorKind::UnknownContact, e.to_string());
                None
            }
        },
        _ => None,
    };
    let (duration, step) = (&raw.duration_s, &raw.step_s);
    if duration.value <= 0.0 {
        let message = format!("duration_s must be positive, not `{}`", duration.value);
        input.error_at(&duration.referenced, ErrorKind::NonPositive, message);
    }
    if !(step.value > 0.0 && step.value <= duration.value) {
        let message =
            format!("step_s must be positive and at most duration_s, not `{}`", step.value);
        input.error_at(&step.referenced, ErrorKind::InvalidValue, message);
    }
    // The contact's own rules (exo_model_spec::checks::physical_quantities) for the values a
    // scenario puts in place of the contact's.
    let coefficient = |input: &mut InputFile,
                       value: &Option<Spanned<ConstantText>>,
                       what: &str,
                       bound: ValueBound| {
        let value = value.as_ref()?;
        match constant(&value.value.0) {
            Ok(number) if bound.admits(number) => Some(number),
            Ok(number) => {
                let message = format!("{what} must be {}, not {number}", bound.describe());
                input.error_at(&value.referenced, ErrorKind::InvalidValue, message);
                None
            }
            Err(e) => {
                input.error_at(
                    &value.referenced,
                    ErrorKind::ExpressionSyntax,
                    format!("{what}: {e}"),
                );
                None
            }
        }
    };
    let friction = coefficient(&mut input, &raw.friction, "friction", ValueBound::NonNegative);
    let half_length =
        coefficient(&mut input, &raw.half_length, "half_length", ValueBound::Positive);
    let mut max_force = Vec::new();
    for (YamlString(name), limit) in &raw.max_force {
        let force = match info.force(name) {
            Ok(force) => force,
            Err(_) => {
                let known: Vec<&str> = info.forces.iter().map(|f| &*f.name).collect();
                let message = crate::diagnostic::unknown_name(name, "force element", &known);
                input.error_at(&limit.referenced, ErrorKind::UnknownSymbol, message);
                continue;
            }
        };
        let what = format!("the force limit of `{name}`");
        if let Some(value) =
            coefficient(&mut input, &Some(limit.clone()), &what, ValueBound::Positive)
        {
            max_force.push((force, value));
        }
    }
    let names = info.coordinate_names();
    let mut coordinates = BTreeMap::new();
    for (YamlString(name), law) in &raw.coordinates {
        if !names.contains(&name.as_str()) {
            let message = crate::diagnostic::unknown_name(name, "coordinate", &names);
            input.error_at(&law.referenced, ErrorKind::UnknownSymbol, message);
            continue;
        }
        let mut value = |ConstantText(text): &ConstantText, what: &str| match constant(text) {
            Ok(number) => Some(number),
            Err(e) => {
                let message = format!("`{name}`'s {what}: {e}");
                input.error_at(&law.referenced, ErrorKind::ExpressionSyntax, message);
                None
            }
        };
        let motion = match &law.value {
            CoordinateLaw::Held(text) => value(text, "value").map(Law::Held),
            CoordinateLaw::Approach { from, to, rate } => {
                let (start, target, rate) =
                    (value(from, "start"), value(to, "target"), value(rate, "rate"));
                match rate {
                    Some(rate) if rate <= 0.0 => {
                        let message = format!(
                            "`{name}`'s rate must be positive (the law approaches its target), not {rate}"
                        );
                        input.error_at(&law.referenced, ErrorKind::NonPositive, message);
                        None
                    }
                    _ => match (start, target, rate) {
                        (Some(start), Some(target), Some(rate)) => {
                            Some(Law::ExponentialApproach { start, target, rate })
                        }
                        _ => None,
                    },
                }
            }
        };
        if let Some(motion) = motion {
            coordinates.insert(name.as_str(), motion);
        }
    }
    // With loops, the file prescribes the independent coordinates only, and those it leaves
    // out are the loops' to solve: exactly as many as the loops close.
    let closed = 2 * info.loops.len();
    let left: Vec<&str> = names
        .iter()
        .copied()
        .filter(|name| !raw.coordinates.contains_key(&YamlString(name.to_string())))
        .collect();
    if closed > 0 && left.len() != closed {
        let message = format!(
            "model `{}` has {} loop{} closing {closed} constraints, so a scenario prescribes {} of its {} coordinates and leaves {closed} to the loops; this one leaves {} ({})",
            info.name,
            info.loops.len(),
            if info.loops.len() == 1 { "" } else { "s" },
            names.len() - closed,
            names.len(),
            left.len(),
            if left.is_empty() { "none".to_string() } else { left.join(", ") },
        );
        let hint = if left.len() < closed {
            format!(
                "leave {} more of the coordinates the loops determine out of `coordinates`; `exo check` on the model names a choice the loops can solve",
                closed - left.len()
            )
        } else {
            format!(
                "prescribe {} more of the coordinates left out; `exo check` on the model names a choice the loops can solve",
                left.len() - closed
            )
        };
        input.error_with_hint("coordinates", ErrorKind::InvalidValue, message, hint);
    }
    let ((phase, contact), active) = input.require(phase.zip(contact).zip(active))?;
    let listed = (0..names.len())
        .filter(|&k| coordinates.contains_key(names[k]))
        .map(CoordinateId::new)
        .collect();
    let unlisted = |k: usize| match closed {
        0 => Law::Held(0.0),
        _ => Law::ClosedByLoops { guess: info.coordinates[k].reference },
    };
    let laws = names
        .iter()
        .enumerate()
        .map(|(k, name)| coordinates.remove(name).unwrap_or_else(|| unlisted(k)));
    Ok(Scenario {
        phase,
        contact,
        reactions: active.reactions,
        duration_s: duration.value,
        step_s: step.value,
        friction,
        half_length,
        max_force,
        motion: ProgrammeMotion { laws: laws.collect() },
        listed,
        claims: raw.claims.into_iter().map(|(YamlString(name), claim)| (name, claim)).collect(),
        input,
    })
}

impl Scenario {
    /// `(line, column)` of the law of the coordinate `name` in the file.
    pub fn law_place(&self, name: &str) -> (u64, u64) {
        self.input.line_column(&format!("coordinates.{name}"))
    }

    /// The friction coefficient and half-length a motion is checked against: the scenario's
    /// where it gives them, else those of its contact in the model (`contact`).
    pub fn checked_limits(&self, contact: ContactLimits) -> ContactLimits {
        ContactLimits {
            friction: self.friction.or(contact.friction),
            half_length: self.half_length.or(contact.half_length),
        }
    }

    /// The motion with every approach law's rate set to `rate` (`None` keeps each law's own)
    /// and its initial deviation from the target scaled by `deviation` (1 keeps the
    /// scenario's start).
    pub fn varied_motion(&self, rate: Option<f64>, deviation: f64) -> ProgrammeMotion {
        let laws = self.motion.laws.iter().map(|law| match *law {
            Law::ExponentialApproach { start, target, rate: own } => Law::ExponentialApproach {
                start: target - deviation * (target - start),
                target,
                rate: rate.unwrap_or(own),
            },
            ref other => other.clone(),
        });
        ProgrammeMotion { laws: laws.collect() }
    }

    /// Steps of `step_s` over the duration, at least one.
    pub fn steps(&self) -> usize {
        self.instants() as usize - 1
    }

    /// Instants of the motion, the start included: in floating point, so that a limit can be
    /// checked before anything is sized by it.
    pub fn instants(&self) -> f64 {
        (self.duration_s / self.step_s).round().max(1.0) + 1.0
    }
}
