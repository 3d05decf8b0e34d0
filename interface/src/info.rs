//! What a model is made of ([`ModelInfo`]), in the order of every buffer the model reads and
//! writes, and the lookups from names to typed handles.
//!
//! A description is plain data whose texts and lists are `Cow<'static, …>`: a generated
//! module holds its description as a `static` (nothing is built when a model is made or
//! cloned), and the interpreter builds an owned one from the model file; both are the same
//! type.

use std::borrow::Cow;

use crate::error::ModelError;
use crate::function::{Function, PhaseFunction};
use crate::handle::{
    ActuatorId, ContactId, CoordinateId, ForceId, LoopId, ParameterId, PhaseId, PointId,
    ReactionId, SpringId,
};

/// A text of a description: borrowed from a `static` or owned.
pub type Text = Cow<'static, str>;
/// A list of a description: borrowed from a `static` or owned.
pub type List<T> = Cow<'static, [T]>;

/// What a model is made of, in the order of every array the model reads and writes.
#[derive(Debug, Clone, PartialEq)]
pub struct ModelInfo {
    pub name: Text,
    /// The fingerprint of what the equations depend on, leaving out parameter values, docs
    /// and comments: two model files with the same structure have the same equations for the
    /// same parameter values (`exo_codegen::fingerprint`).
    pub structure: Text,
    /// SHA-256 of the model file's text.
    pub source_sha256: Text,
    /// The generalized coordinates, in the order of q, q̇ and q̈ ([`CoordinateId`]).
    pub coordinates: List<CoordinateInfo>,
    /// The actuator torques, in the order of the input map's columns ([`ActuatorId`]).
    pub actuators: List<Text>,
    /// The springs, in the order of the spring torques ([`SpringId`]).
    pub springs: List<Text>,
    /// Every parameter, given and derived, in model-file order ([`ParameterId`]).
    pub parameters: List<ParameterInfo>,
    /// The points of the point positions and velocities ([`PointId`]): every body's named
    /// points (`body.point`), every body's centre of mass (`body.com`), every point mass.
    pub points: List<Text>,
    /// Quantities computed from the parameters that must stay physical (masses, inertias,
    /// friction coefficients, half-lengths), in the order of [`Model::quantities`](crate::Model::quantities).
    pub quantities: List<QuantityInfo>,
    pub contacts: List<ContactInfo>,
    /// The force elements, in the order of the element forces ([`ForceId`]); they act in
    /// every phase.
    pub forces: List<ForceInfo>,
    /// The loop-closing pins, in the order of the loop gaps ([`LoopId`]); active in every
    /// phase, after its contacts.
    pub loops: List<LoopInfo>,
    pub phases: List<PhaseInfo>,
    /// The geared motors behind actuators, for the actuators the model file gives one.
    pub drives: List<DriveInfo>,
}

/// A geared motor behind an actuator. The actuator's torque τ is the joint-side torque of the
/// equations; the motor gives τ/G at G times the joint's relative rate. Its numbers are
/// places in [`Model::quantities`](crate::Model::quantities) (parameter expressions, so they
/// follow the parameters); [`Model::drive`](crate::Model::drive) gives their values.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DriveInfo {
    pub actuator: ActuatorId,
    /// G, motor turns per joint turn.
    pub gear_ratio: usize,
    /// The rotor's inertia, kg·m² (it is part of the mass matrix).
    pub rotor_inertia: Option<usize>,
    /// The motor's torque (N·m) and speed (rad/s) limits.
    pub max_torque: Option<usize>,
    pub max_speed: Option<usize>,
}

/// A drive's numbers with the current parameters.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Drive {
    pub gear_ratio: f64,
    pub rotor_inertia: Option<f64>,
    pub max_torque: Option<f64>,
    pub max_speed: Option<f64>,
}

#[derive(Debug, Clone, PartialEq)]
pub struct CoordinateInfo {
    pub name: Text,
    /// An angle in radians (else a length in metres).
    pub angle: bool,
    /// Its value in the model file's reference pose, with the file's parameter values (where
    /// a loop's solve starts).
    pub reference: f64,
}

#[derive(Debug, Clone, PartialEq)]
pub struct ParameterInfo {
    pub name: Text,
    pub unit: Option<Text>,
    /// Given in the model file (a number the user may change) or derived from others.
    pub source: ParameterSource,
    /// A mass or a length (unit kg or m): must be positive.
    pub positive: bool,
}

/// Where a parameter's value comes from.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum ParameterSource {
    /// A number of the model file: `place` among the given parameters (the order of
    /// [`Model::set_parameters`](crate::Model::set_parameters)'s values and of a generated
    /// module's given array), and the file's value.
    Given { place: usize, file_value: f64 },
    /// Computed from other parameters by the model file's definition.
    Derived,
}

impl ParameterInfo {
    /// The place among the given parameters, `None` for a derived parameter.
    pub fn given_place(&self) -> Option<usize> {
        match self.source {
            ParameterSource::Given { place, .. } => Some(place),
            ParameterSource::Derived => None,
        }
    }
}

/// A quantity that must stay physical, and what it is (`the mass of body `shin``).
#[derive(Debug, Clone, PartialEq)]
pub struct QuantityInfo {
    pub what: Text,
    pub rule: Rule,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Rule {
    Positive,
    NonNegative,
}

impl Rule {
    pub fn admits(self, value: f64) -> bool {
        match self {
            Rule::Positive => value > 0.0,
            Rule::NonNegative => value >= 0.0,
        }
    }

    pub fn describe(self) -> &'static str {
        match self {
            Rule::Positive => "positive",
            Rule::NonNegative => "zero or positive",
        }
    }
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ContactKind {
    /// Holds a point: a tangential and a normal reaction.
    Point,
    /// Holds a flat foot: the point and the body's angle, with a reaction moment bounded by
    /// the normal force times the half-length.
    Flat,
}

#[derive(Debug, Clone, PartialEq)]
pub struct ContactInfo {
    pub name: Text,
    pub kind: ContactKind,
    /// The body in contact.
    pub body: Text,
    /// The named point of the body the contact is at, if it was given by name.
    pub point: Option<Text>,
    /// The contact point in the body frame, as written in the model file.
    pub position: [Text; 2],
    /// The names of its tangential (x) and normal (y) reaction forces, and of the reaction
    /// moment of a flat contact.
    pub tangential: Text,
    pub normal: Text,
    pub moment: Option<Text>,
    /// The friction coefficient and half-length, as places in
    /// [`Model::quantities`](crate::Model::quantities).
    pub friction: Option<usize>,
    pub half_length: Option<usize>,
}

/// A force element between a point of one body and a point of another (a cuff).
#[derive(Debug, Clone, PartialEq)]
pub struct ForceInfo {
    pub name: Text,
    /// The two bodies (`ground` for the world); the element's force is the one on the first.
    pub bodies: [Text; 2],
    /// The largest force it may carry, as a place in [`Model::quantities`](crate::Model::quantities).
    pub max_force: Option<usize>,
}

/// A pin that closes a loop of the tree: the two points coincide in every phase, held by
/// two reactions (the force the first body exerts on the second, world axes).
#[derive(Debug, Clone, PartialEq)]
pub struct LoopInfo {
    pub name: Text,
    /// The two bodies (`ground` for the world).
    pub bodies: [Text; 2],
    /// The two points, each in its body's frame, as written in the model file.
    pub at: [[Text; 2]; 2],
    /// The names of the reactions along world x and y.
    pub reactions: [Text; 2],
}

#[derive(Debug, Clone, PartialEq)]
pub struct PhaseInfo {
    pub name: Text,
    /// The active contacts, with where their reactions are.
    pub contacts: List<PhaseContact>,
    /// Where each loop's reactions are among the phase's (every loop, in model order).
    pub loops: List<LoopReactions>,
    /// The scalar constraints, in the order of the constraint Jacobian's rows.
    pub constraints: List<Text>,
    /// The reaction that holds each constraint, in the same order ([`ReactionId`]).
    pub reactions: List<Text>,
    /// What each column of the mixed system multiplies: all q̈, all torques, all reactions.
    pub columns: List<Text>,
    /// The springs that act in the phase.
    pub springs: List<Text>,
    /// The closed-form reactions and torques, where the contacts hold coordinates.
    pub closed_form: Option<ClosedFormInfo>,
}

impl PhaseInfo {
    /// The place of the first reaction among the mixed system's columns (after the
    /// accelerations and the torques).
    pub fn first_reaction_column(&self) -> usize {
        self.columns.len() - self.reactions.len()
    }

    /// The rows of the loops' constraints (x then y of each loop), which are also the places
    /// of their reactions.
    pub fn loop_rows(&self) -> Vec<usize> {
        self.loops.iter().flat_map(|r| [r.x.index(), r.y.index()]).collect()
    }

    /// The mixed system's column of `reaction`.
    pub fn reaction_column(&self, reaction: ReactionId) -> usize {
        self.first_reaction_column() + reaction.index()
    }
}

/// An active contact of a phase.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct PhaseContact {
    pub contact: ContactId,
    pub reactions: ContactReactions,
}

/// A contact's reactions among its phase's reactions.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct ContactReactions {
    pub tangential: ReactionId,
    pub normal: ReactionId,
    pub moment: Option<ReactionId>,
}

/// A loop's reactions among its phase's reactions: the pin's force on the second body along
/// world x and y.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct LoopReactions {
    pub x: ReactionId,
    pub y: ReactionId,
}

#[derive(Debug, Clone, PartialEq)]
pub struct ClosedFormInfo {
    /// The coordinates the contacts leave free; the others are held.
    pub free: List<CoordinateId>,
}

/// The friction coefficient and half-length a contact has with the current parameters.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ContactLimits {
    pub friction: Option<f64>,
    pub half_length: Option<f64>,
}

impl ModelInfo {
    pub fn coordinate(&self, name: &str) -> Result<CoordinateId, ModelError> {
        self.find(CoordinateId::KIND, self.coordinates.iter().map(|c| &*c.name), name)
            .map(CoordinateId::new)
    }

    pub fn point(&self, name: &str) -> Result<PointId, ModelError> {
        self.find(PointId::KIND, self.points.iter().map(|p| &**p), name).map(PointId::new)
    }

    pub fn actuator(&self, name: &str) -> Result<ActuatorId, ModelError> {
        self.find(ActuatorId::KIND, self.actuators.iter().map(|a| &**a), name).map(ActuatorId::new)
    }

    pub fn spring(&self, name: &str) -> Result<SpringId, ModelError> {
        self.find(SpringId::KIND, self.springs.iter().map(|s| &**s), name).map(SpringId::new)
    }

    pub fn contact(&self, name: &str) -> Result<ContactId, ModelError> {
        self.find(ContactId::KIND, self.contacts.iter().map(|c| &*c.name), name).map(ContactId::new)
    }

    pub fn force(&self, name: &str) -> Result<ForceId, ModelError> {
        self.find(ForceId::KIND, self.forces.iter().map(|f| &*f.name), name).map(ForceId::new)
    }

    pub fn loop_joint(&self, name: &str) -> Result<LoopId, ModelError> {
        self.find(LoopId::KIND, self.loops.iter().map(|l| &*l.name), name).map(LoopId::new)
    }

    pub fn phase(&self, name: &str) -> Result<PhaseId, ModelError> {
        self.find(PhaseId::KIND, self.phases.iter().map(|p| &*p.name), name).map(PhaseId::new)
    }

    pub fn parameter(&self, name: &str) -> Result<ParameterId, ModelError> {
        self.find(ParameterId::KIND, self.parameters.iter().map(|p| &*p.name), name)
            .map(ParameterId::new)
    }

    /// The reaction `name` of `phase`.
    pub fn reaction(&self, phase: PhaseId, name: &str) -> Result<ReactionId, ModelError> {
        let info = self.phase_info(phase)?;
        self.find(ReactionId::KIND, info.reactions.iter().map(|r| &**r), name).map(ReactionId::new)
    }

    /// The place of `name` among `names`, or the error that lists them.
    fn find<'a>(
        &self,
        what: &'static str,
        names: impl Iterator<Item = &'a str> + Clone,
        name: &str,
    ) -> Result<usize, ModelError> {
        names.clone().position(|candidate| candidate == name).ok_or_else(|| ModelError::Unknown {
            model: self.name.to_string(),
            what,
            name: name.to_string(),
            known: names.map(str::to_string).collect(),
        })
    }

    /// `list[index]`, or the error for a handle of another model.
    fn checked<'a, T>(
        &self,
        list: &'a [T],
        index: usize,
        what: &'static str,
    ) -> Result<&'a T, ModelError> {
        list.get(index).ok_or_else(|| ModelError::ForeignHandle {
            model: self.name.to_string(),
            what,
            count: list.len(),
        })
    }

    pub fn coordinate_info(&self, id: CoordinateId) -> Result<&CoordinateInfo, ModelError> {
        self.checked(&self.coordinates, id.index(), CoordinateId::KIND)
    }

    pub fn phase_info(&self, id: PhaseId) -> Result<&PhaseInfo, ModelError> {
        self.checked(&self.phases, id.index(), PhaseId::KIND)
    }

    pub fn actuator_name(&self, id: ActuatorId) -> Result<&str, ModelError> {
        self.checked(&self.actuators, id.index(), ActuatorId::KIND).map(|name| &**name)
    }

    pub fn force_info(&self, id: ForceId) -> Result<&ForceInfo, ModelError> {
        self.checked(&self.forces, id.index(), ForceId::KIND)
    }

    pub fn contact_info(&self, id: ContactId) -> Result<&ContactInfo, ModelError> {
        self.checked(&self.contacts, id.index(), ContactId::KIND)
    }

    pub fn parameter_info(&self, id: ParameterId) -> Result<&ParameterInfo, ModelError> {
        self.checked(&self.parameters, id.index(), ParameterId::KIND)
    }

    /// `contact` as active in `phase`, with its reactions; an error if it is not active there.
    pub fn phase_contact(
        &self,
        phase: PhaseId,
        contact: ContactId,
    ) -> Result<PhaseContact, ModelError> {
        let phase_info = self.phase_info(phase)?;
        let contact_info = self.contact_info(contact)?;
        phase_info.contacts.iter().copied().find(|c| c.contact == contact).ok_or_else(|| {
            ModelError::InactiveContact {
                model: self.name.to_string(),
                phase: phase_info.name.to_string(),
                contact: contact_info.name.to_string(),
            }
        })
    }

    /// Every phase's handle, in order.
    pub fn phase_ids(&self) -> impl Iterator<Item = PhaseId> + use<> {
        (0..self.phases.len()).map(PhaseId::new)
    }

    pub fn coordinate_names(&self) -> Vec<&str> {
        self.coordinates.iter().map(|c| &*c.name).collect()
    }

    /// The names of the given parameters, in model order.
    pub fn given_parameter_names(&self) -> Vec<&str> {
        self.parameters.iter().filter(|p| p.given_place().is_some()).map(|p| &*p.name).collect()
    }

    /// How many parameters are given (the columns of ∂τ/∂p).
    pub fn given_parameters(&self) -> usize {
        self.parameters.iter().filter(|p| p.given_place().is_some()).count()
    }

    /// The model file's values of the given parameters, in their order.
    pub fn file_values(&self) -> Vec<f64> {
        self.parameters
            .iter()
            .filter_map(|p| match p.source {
                ParameterSource::Given { file_value, .. } => Some(file_value),
                ParameterSource::Derived => None,
            })
            .collect()
    }

    /// How many entries `function` writes (a matrix row by row; a system its matrix, then its
    /// right-hand side); an error for a phase of another model or a function the phase lacks.
    pub fn output_len(&self, function: Function) -> Result<usize, ModelError> {
        let n = self.coordinates.len();
        Ok(match function {
            Function::MassMatrix => n * n,
            Function::VelocityBias | Function::GravityBias | Function::Bias => n,
            Function::MassMatrixAndBias => n * n + n,
            Function::InputMap => n * self.actuators.len(),
            Function::KineticEnergy | Function::PotentialEnergy => 1,
            Function::PointPositions | Function::PointVelocities => 2 * self.points.len(),
            Function::SpringTorques => self.springs.len(),
            Function::LoopGaps => 2 * self.loops.len(),
            Function::ElementForces => 2 * self.forces.len(),
            Function::InverseDynamics => n,
            Function::InverseDynamicsStateDerivatives => 2 * n * n,
            Function::InverseDynamicsParameterDerivatives => n * self.given_parameters(),
            Function::InputMapDerivatives => {
                n * self.actuators.len() * (2 * n + self.given_parameters())
            }
            Function::Phase(phase, function) => {
                let info = self.phase_info(phase)?;
                let constraints = info.constraints.len();
                match function {
                    PhaseFunction::ConstraintJacobian => constraints * n,
                    PhaseFunction::ConstraintBias => constraints,
                    PhaseFunction::SpringForces => n,
                    PhaseFunction::MixedSystem => (n + constraints) * (info.columns.len() + 1),
                    PhaseFunction::ConstraintAndSpringDerivatives => {
                        (constraints * n + constraints + n) * (2 * n + self.given_parameters())
                    }
                    PhaseFunction::Reactions
                    | PhaseFunction::Torques
                    | PhaseFunction::ClosedFormDerivatives => {
                        if info.closed_form.is_none() {
                            return Err(ModelError::NoClosedForm {
                                model: self.name.to_string(),
                                phase: info.name.to_string(),
                            });
                        }
                        match function {
                            PhaseFunction::Reactions => info.reactions.len(),
                            PhaseFunction::Torques => self.actuators.len(),
                            _ => {
                                (info.reactions.len() + self.actuators.len())
                                    * (3 * n + self.given_parameters())
                            }
                        }
                    }
                }
            }
        })
    }
}
