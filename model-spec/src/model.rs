//! The validated model: what a model file says, with every name resolved to a typed handle
//! and every expression checked. Downstream crates (`codegen`) start from here.
//!
//! Conventions (the format reference in `model-spec/README.md` explains them at length):
//! - the plane is (x, y), x forward and y up; gravity is a vector given in the file;
//! - each body has a frame whose origin is the joint that attaches it to its parent and
//!   whose x axis makes the angle `angle` (an expression of coordinates) with the world x
//!   axis, counter-clockwise; centres of mass and named points are given in that frame;
//! - a torque named in `actuators` or `springs` acts positively (counter-clockwise) on the
//!   second body of `between` and negatively on the first.

use std::collections::HashMap;

use crate::diagnostic::Span;
use crate::expr::Expr;

macro_rules! handle {
    ($(#[$doc:meta])* $name:ident) => {
        $(#[$doc])*
        #[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash)]
        pub struct $name(pub usize);
    };
}

handle!(
    /// Index into [`Model::parameters`].
    ParameterId
);
handle!(
    /// Index into [`Model::coordinates`].
    CoordinateId
);
handle!(
    /// Index into [`Model::bodies`]; parents have smaller ids than their children.
    BodyId
);
handle!(
    /// Index into [`Model::contacts`].
    ContactId
);
handle!(
    /// Index into [`Model::phases`].
    PhaseId
);

/// A 2-vector of expressions, `[x, y]`.
pub type Vector = [Expr; 2];

/// The file a model came from, kept so that later stages can point at it.
#[derive(Debug, Clone, PartialEq)]
pub struct SourceFile {
    pub path: String,
    pub text: String,
}

#[derive(Debug, Clone, PartialEq)]
pub struct Model {
    pub name: String,
    pub description: Option<String>,
    pub source: SourceFile,
    /// Acceleration of gravity as a vector in the plane, in m/s².
    pub gravity: Vector,
    pub parameters: Vec<Parameter>,
    pub coordinates: Vec<Coordinate>,
    /// Bodies in tree order: every parent before its children.
    pub bodies: Vec<Body>,
    pub point_masses: Vec<PointMass>,
    pub actuators: Vec<Actuator>,
    pub springs: Vec<Spring>,
    /// Forces between points of two bodies, acting in every phase.
    pub forces: Vec<ForceElement>,
    pub contacts: Vec<Contact>,
    /// Joints that close loops of the tree, active in every phase.
    pub loops: Vec<Loop>,
    pub phases: Vec<Phase>,
    pub variants: Vec<Variant>,
}

#[derive(Debug, Clone, PartialEq)]
pub struct Parameter {
    pub name: String,
    pub span: Span,
    pub definition: ParameterDefinition,
    pub unit: Option<String>,
    pub doc: Option<String>,
}

impl Parameter {
    /// "a mass" (unit kg) or "a length" (unit m): what the parameter is when its value must
    /// be positive; `None` for other units.
    pub fn positive_kind(&self) -> Option<&'static str> {
        match self.unit.as_deref() {
            Some("kg") => Some("a mass"),
            Some("m") => Some("a length"),
            _ => None,
        }
    }
}

#[derive(Debug, Clone, PartialEq)]
pub enum ParameterDefinition {
    /// A number given in the file (the default of the generated `Params`).
    Value(f64),
    /// An expression of other parameters (e.g. a lumped mass), recomputed when they change.
    Derived(Expr),
}

#[derive(Debug, Clone, PartialEq)]
pub struct Coordinate {
    pub name: String,
    pub span: Span,
    pub kind: CoordinateKind,
    pub doc: Option<String>,
    /// The value at the model's reference pose (used by summaries), in SI units: an
    /// expression of parameters, e.g. `pi/2` or `2*a + 2*b`.
    pub reference: Expr,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum CoordinateKind {
    /// A length in metres.
    Length,
    /// An angle in radians, with the convention the paper measures it in.
    Angle(AngleConvention),
}

/// How an angle coordinate is measured, as the source of the model states it.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct AngleConvention {
    pub from: AngleReference,
    pub positive: RotationSense,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum AngleReference {
    /// The horizontal, pointing forward (+x).
    Horizontal,
    /// The vertical, pointing up (+y).
    VerticalUp,
    /// The vertical, pointing down (−y).
    VerticalDown,
    /// The axis of the parent body (a relative joint angle).
    ParentAxis,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum RotationSense {
    CounterClockwise,
    Clockwise,
}

impl AngleReference {
    pub const NAMES: [&'static str; 4] =
        ["horizontal", "vertical_up", "vertical_down", "parent_axis"];

    pub fn name(self) -> &'static str {
        match self {
            AngleReference::Horizontal => "horizontal",
            AngleReference::VerticalUp => "vertical_up",
            AngleReference::VerticalDown => "vertical_down",
            AngleReference::ParentAxis => "parent_axis",
        }
    }

    pub fn from_name(name: &str) -> Option<AngleReference> {
        [
            AngleReference::Horizontal,
            AngleReference::VerticalUp,
            AngleReference::VerticalDown,
            AngleReference::ParentAxis,
        ]
        .into_iter()
        .find(|r| r.name() == name)
    }
}

impl RotationSense {
    pub const NAMES: [&'static str; 2] = ["counterclockwise", "clockwise"];

    pub fn name(self) -> &'static str {
        match self {
            RotationSense::CounterClockwise => "counterclockwise",
            RotationSense::Clockwise => "clockwise",
        }
    }

    pub fn from_name(name: &str) -> Option<RotationSense> {
        match name {
            "counterclockwise" => Some(RotationSense::CounterClockwise),
            "clockwise" => Some(RotationSense::Clockwise),
            _ => None,
        }
    }
}

/// What a body, a torque or a contact is attached to.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Attachment {
    Ground,
    Body(BodyId),
}

#[derive(Debug, Clone, PartialEq)]
pub struct Body {
    pub name: String,
    pub span: Span,
    pub parent: Attachment,
    /// The origin of the body frame: in the parent's frame, or in the world for the ground.
    pub joint: Vector,
    /// The parent point named in `at:`, if the joint was given by name.
    pub joint_point: Option<String>,
    /// Absolute angle of the body's x axis from the world x axis, counter-clockwise.
    pub angle: Expr,
    pub mass: Expr,
    /// Centre of mass in the body frame.
    pub com: Vector,
    /// Central moment of inertia about the axis normal to the plane, kg·m².
    pub inertia: Expr,
    pub points: Vec<Point>,
    pub doc: Option<String>,
}

/// A named point fixed in a body (knee, hip, foot, load point), in the body frame.
#[derive(Debug, Clone, PartialEq)]
pub struct Point {
    pub name: String,
    pub span: Span,
    pub position: Vector,
}

/// A mass without rotational inertia fixed to a body, e.g. a load carried on the torso.
#[derive(Debug, Clone, PartialEq)]
pub struct PointMass {
    pub name: String,
    pub span: Span,
    pub body: BodyId,
    pub position: Vector,
    pub mass: Expr,
    pub doc: Option<String>,
}

/// A torque input between two bodies (or a body and the ground).
#[derive(Debug, Clone, PartialEq)]
pub struct Actuator {
    pub name: String,
    pub span: Span,
    /// Acts −τ on the first and +τ on the second.
    pub between: [Attachment; 2],
    /// The geared motor that produces the torque, if the file describes one.
    pub drive: Option<Drive>,
    pub doc: Option<String>,
}

/// A geared motor behind an actuator (parameter expressions). The actuator's torque τ stays
/// the joint-side torque of the equations; the motor gives τ/G at G times the joint's
/// relative rate.
#[derive(Debug, Clone, PartialEq)]
pub struct Drive {
    /// G, motor turns per turn of the joint; 1 where the file gives only limits or a rotor.
    pub gear_ratio: Expr,
    /// The rotor's inertia about its axis, kg·m². The rotor is carried by the first body and
    /// turns relative to it G times as fast as the joint: ω_rotor = ω_first + G·(ω_second −
    /// ω_first), and ½·I_rotor·ω_rotor² belongs to the kinetic energy.
    pub rotor_inertia: Option<Expr>,
    /// The motor's torque and speed limits (motor side), N·m and rad/s.
    pub max_torque: Option<Expr>,
    pub max_speed: Option<Expr>,
}

impl Drive {
    /// The file's drive expressions with what each is, for the checks.
    pub fn expressions(&self) -> impl Iterator<Item = (&'static str, &Expr)> {
        [
            Some(("gear ratio", &self.gear_ratio)),
            self.rotor_inertia.as_ref().map(|e| ("rotor inertia", e)),
            self.max_torque.as_ref().map(|e| ("motor torque limit", e)),
            self.max_speed.as_ref().map(|e| ("motor speed limit", e)),
        ]
        .into_iter()
        .flatten()
    }
}

/// A force between a point of one body and a point of another (a cuff strapping a device to
/// a limb), acting in every phase: F on the first body at its point, −F on the second at its.
#[derive(Debug, Clone, PartialEq)]
pub struct ForceElement {
    pub name: String,
    pub span: Span,
    pub between: [Attachment; 2],
    /// The two points, each in its body's frame (the world's, for the ground).
    pub at: [Vector; 2],
    pub kind: ForceKind,
    /// The largest force the element may carry (its size, N), a feasibility condition.
    pub max_force: Option<Expr>,
    pub doc: Option<String>,
}

#[derive(Debug, Clone, PartialEq)]
pub enum ForceKind {
    /// With Δ the second point minus the first and Δ̇ its rate (world frame), resolved along
    /// the axes of `frame` by its rotation R: F = K·(Rᵀ·Δ) + D·(Rᵀ·Δ̇) in those axes, K and D
    /// diagonal (parameter expressions, x then y).
    Bushing { stiffness: [Expr; 2], damping: [Expr; 2], frame: Attachment },
    /// Along the line between the points, with ℓ = |Δ| and ℓ̇ its rate: a pull of
    /// k·(ℓ − ℓ₀) + d·ℓ̇ on the first body towards the second (a push where negative), and the
    /// opposite on the second.
    Spring { stiffness: Expr, damping: Expr, rest_length: Expr },
}

impl ForceKind {
    /// The kind's expressions, each as (what, along which axis, the expression), for the
    /// checks: `the stiffness of force `cuff` along x`.
    pub fn expressions(&self) -> Vec<(&'static str, Option<&'static str>, &Expr)> {
        match self {
            ForceKind::Bushing { stiffness, damping, .. } => {
                [("stiffness", stiffness), ("damping", damping)]
                    .into_iter()
                    .flat_map(|(what, pair)| {
                        ["x", "y"].into_iter().zip(pair).map(move |(axis, e)| (what, Some(axis), e))
                    })
                    .collect()
            }
            ForceKind::Spring { stiffness, damping, rest_length } => vec![
                ("stiffness", None, stiffness),
                ("damping", None, damping),
                ("rest length", None, rest_length),
            ],
        }
    }
}

/// A torque given by a law (an expression of coordinates, their rates and parameters).
#[derive(Debug, Clone, PartialEq)]
pub struct Spring {
    pub name: String,
    pub span: Span,
    pub between: [Attachment; 2],
    pub torque: Expr,
    /// The phases in which the spring acts; `None` means all.
    pub phases: Option<Vec<PhaseId>>,
    pub doc: Option<String>,
}

#[derive(Debug, Clone, PartialEq)]
pub struct Contact {
    pub name: String,
    pub span: Span,
    pub body: BodyId,
    /// The contact point in the body frame.
    pub point: Vector,
    pub point_name: Option<String>,
    pub kind: ContactKind,
    /// Name of the tangential (x) reaction force, as the source names it.
    pub tangential: String,
    /// Name of the normal (y) reaction force.
    pub normal: String,
    pub friction: Option<Expr>,
    pub doc: Option<String>,
}

#[derive(Debug, Clone, PartialEq)]
pub enum ContactKind {
    /// Holds the point still: two reactions.
    Point,
    /// A flat foot resting on the ground: the point is held and the body cannot turn; the
    /// reaction moment is bounded by the normal force times the half-length.
    Flat { moment: String, half_length: Expr },
}

impl ContactKind {
    /// The number of scalar constraints the contact imposes.
    pub fn constraint_count(&self) -> usize {
        match self {
            ContactKind::Point => 2,
            ContactKind::Flat { .. } => 3,
        }
    }
}

/// A pin joint between two bodies already connected through the tree (a four-bar knee's
/// rocker and shank): the two points coincide in every phase. Two holonomic constraints,
/// φ = p_second − p_first = 0 in world axes, held by two reactions: the force the first
/// body exerts on the second at the pin (world x and y); the second exerts its opposite on
/// the first.
#[derive(Debug, Clone, PartialEq)]
pub struct Loop {
    pub name: String,
    pub span: Span,
    pub bodies: [Attachment; 2],
    /// The two points, each in its body's frame (the world's, for the ground).
    pub at: [Vector; 2],
    /// The names of the reactions along world x and y.
    pub reactions: [String; 2],
    pub doc: Option<String>,
}

/// A named set of active contacts (stance, single support, double support, flight).
#[derive(Debug, Clone, PartialEq)]
pub struct Phase {
    pub name: String,
    pub span: Span,
    pub contacts: Vec<ContactId>,
    pub doc: Option<String>,
}

/// A named set of parameter values (e.g. the loads of a paper's tables).
#[derive(Debug, Clone, PartialEq)]
pub struct Variant {
    pub name: String,
    pub span: Span,
    pub values: Vec<(ParameterId, f64)>,
    pub doc: Option<String>,
}

impl Model {
    pub fn parameter(&self, name: &str) -> Option<ParameterId> {
        self.parameters.iter().position(|p| p.name == name).map(ParameterId)
    }

    /// Every parameter's handle by name, for code that looks many of them up (a lookup in
    /// [`Model::parameter`] reads the list); the first of two with one name, as there. A hash
    /// map, for lookups only: nothing iterates it, so no order of its own reaches an output.
    pub fn parameter_names(&self) -> HashMap<&str, ParameterId> {
        let mut names = HashMap::with_capacity(self.parameters.len());
        for (k, parameter) in self.parameters.iter().enumerate() {
            names.entry(parameter.name.as_str()).or_insert(ParameterId(k));
        }
        names
    }

    /// The parameters in the order they can be computed: passes over the file's order, each
    /// placing every parameter whose inputs are placed (the given ones in the first pass).
    /// The one order every evaluation of the parameters uses (the numeric values, the
    /// generated `Params`). Second: what no pass can place, on or behind a cycle.
    ///
    /// The passes are not run one by one, which takes as many passes as the longest chain
    /// of derived parameters written against the file's order: a parameter's pass is one
    /// more than that of an input written after it, and that of an input written before it
    /// (placed earlier in the same pass), and the order is by pass, then by file order. Each
    /// pass number is found once, in dependency order (Kahn's algorithm), so the whole takes
    /// time linear in the parameters and their inputs.
    pub fn parameter_order(&self) -> (Vec<ParameterId>, Vec<ParameterId>) {
        self.parameter_order_by(&self.parameter_names())
    }

    /// [`Model::parameter_order`] with the name map already built.
    pub fn parameter_order_by(
        &self,
        names: &HashMap<&str, ParameterId>,
    ) -> (Vec<ParameterId>, Vec<ParameterId>) {
        let count = self.parameters.len();
        let inputs: Vec<Vec<usize>> = self
            .parameters
            .iter()
            .map(|parameter| match &parameter.definition {
                ParameterDefinition::Value(_) => Vec::new(),
                ParameterDefinition::Derived(expr) => {
                    let mut inputs: Vec<usize> = expr
                        .symbols()
                        .iter()
                        .filter_map(|(name, _)| names.get(name))
                        .map(|id| id.0)
                        .collect();
                    inputs.sort_unstable();
                    inputs.dedup();
                    inputs
                }
            })
            .collect();
        let mut users: Vec<Vec<usize>> = vec![Vec::new(); count];
        for (user, inputs) in inputs.iter().enumerate() {
            for &input in inputs {
                users[input].push(user);
            }
        }
        let mut waiting: Vec<usize> = inputs.iter().map(Vec::len).collect();
        let mut pass = vec![0usize; count];
        let mut ready: Vec<usize> = (0..count).filter(|&k| waiting[k] == 0).collect();
        let mut placed = Vec::with_capacity(count);
        while let Some(parameter) = ready.pop() {
            pass[parameter] = inputs[parameter]
                .iter()
                .map(|&input| pass[input] + usize::from(input > parameter))
                .max()
                .unwrap_or(0);
            placed.push(parameter);
            for &user in &users[parameter] {
                waiting[user] -= 1;
                if waiting[user] == 0 {
                    ready.push(user);
                }
            }
        }
        placed.sort_unstable_by_key(|&k| (pass[k], k));
        let order = placed.into_iter().map(ParameterId).collect();
        let unplaced = (0..count).filter(|&k| waiting[k] > 0).map(ParameterId).collect();
        (order, unplaced)
    }

    pub fn coordinate(&self, name: &str) -> Option<CoordinateId> {
        self.coordinates.iter().position(|c| c.name == name).map(CoordinateId)
    }

    pub fn body(&self, name: &str) -> Option<BodyId> {
        self.bodies.iter().position(|b| b.name == name).map(BodyId)
    }

    pub fn phase(&self, name: &str) -> Option<PhaseId> {
        self.phases.iter().position(|p| p.name == name).map(PhaseId)
    }

    pub fn attachment_name(&self, attachment: Attachment) -> &str {
        match attachment {
            Attachment::Ground => "ground",
            Attachment::Body(id) => &self.bodies[id.0].name,
        }
    }
}
