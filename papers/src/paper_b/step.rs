//! One single-support step of a biped under paper B's controller, on any model laid out as
//! paper B's (hip x, y; torso ψ; thigh and shin angles α, β from the downward vertical; the
//! front foot held; a spring in the front ankle): the thigh angles, the rear shin and the
//! torso track the comfortable gait ([`crate::paper_b::gait`]) by the error dynamics (9), the front
//! shin angle β₁ moves freely under its ankle spring M₁₁ = c·(β₁ − β₁⁰), and ρ (16) says how
//! far the step ends from where a periodic gait needs it:
//! ρ = √((x(T) − L/2)² + (y(T) − h)² + (x₂ₚ(T) − L)² + y₂ₚ(T)²).
//!
//! The model is found by the names of its coordinates, points, phase, contact and spring
//! parameters ([`BipedNames`], paper B's model file by default), looked up once; the leg
//! lengths and the torso's mass moments are read off the model itself (point positions, the
//! mass matrix), so a user's biped works with its own numbers.

use thiserror::Error;

use crate::paper_b::double_support::RearAnkleError;
use crate::paper_b::gait::{Gait, Path, Torso, TorsoLaw};
use crate::paper_b::leg::{Angle, Leg, LegError};
use exo_interface::{
    ContactReactions, CoordinateId, Model, ModelError, ParameterId, PhaseId, PointId, owned,
};
use exo_runtime::control::{
    ControlError, Goals, Sample, SimulationError, Stepping, Tracking, TrackingController, simulate,
};
use exo_runtime::impact::ImpactError;
use exo_runtime::integrate::Tolerances;
use exo_runtime::sizing::SizingError;
use exo_runtime::variational::{Directions, Variations, simulate_with_variations};

/// The names a biped's model uses for what the step needs.
#[derive(Debug, Clone, PartialEq)]
pub struct BipedNames {
    /// Hip x, hip y, torso ψ, front thigh α₁, rear thigh α₂, front shin β₁, rear shin β₂.
    pub coordinates: [String; 7],
    /// The hip, the front knee and ankle, the rear knee and ankle, the torso's centre of mass.
    pub points: [String; 6],
    pub single_support: String,
    /// The phase with both feet down (optional: a single-support step does not need it).
    pub double_support: String,
    /// The front foot's contact, and the rear foot's.
    pub stance_contact: String,
    pub swing_contact: String,
    /// The ankle spring's stiffness c and neutral angle β₁⁰.
    pub stiffness: String,
    pub neutral_angle: String,
}

impl Default for BipedNames {
    /// Paper B's model file (`lavrovsky2014_biped.yaml`).
    fn default() -> Self {
        BipedNames {
            coordinates: ["x", "y", "psi", "alpha1", "alpha2", "beta1", "beta2"].map(String::from),
            points: [
                "torso.hip",
                "thigh1.knee",
                "shin1.ankle",
                "thigh2.knee",
                "shin2.ankle",
                "torso.com",
            ]
            .map(String::from),
            single_support: "single_support".into(),
            double_support: "double_support".into(),
            stance_contact: "foot1".into(),
            swing_contact: "foot2".into(),
            stiffness: "c".into(),
            neutral_angle: "beta0".into(),
        }
    }
}

/// Where the biped's parts are in a model (handles and indices, found once).
#[derive(Debug, Clone, PartialEq)]
pub struct Biped {
    pub x: CoordinateId,
    pub y: CoordinateId,
    pub psi: CoordinateId,
    /// Front, rear.
    pub alpha: [CoordinateId; 2],
    pub beta: [CoordinateId; 2],
    /// The hip, the knees and ankles (front, rear) and the torso's centre of mass.
    pub hip: PointId,
    pub knees: [PointId; 2],
    pub ankles: [PointId; 2],
    pub torso_com: PointId,
    pub single_support: PhaseId,
    pub stance_reactions: ContactReactions,
    /// The phase with both feet down, if the model has one with both contacts.
    pub double_support: Option<DoubleSupportPhase>,
    pub stiffness: ParameterId,
    pub neutral_angle: ParameterId,
    /// Front, rear: the thigh and shin lengths, measured on the model's points.
    pub legs: [Leg; 2],
}

/// Where a biped's double support is: its phase, and the front and rear feet's reactions
/// among the phase's.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DoubleSupportPhase {
    pub phase: PhaseId,
    pub reactions: [ContactReactions; 2],
}

#[derive(Debug, Clone, PartialEq, Error)]
pub enum WalkError {
    #[error(transparent)]
    Model(#[from] ModelError),
    #[error(transparent)]
    Control(#[from] ControlError),
    #[error(transparent)]
    Sizing(#[from] SizingError),
    #[error("at touchdown: {0}")]
    Impact(#[from] ImpactError),
    #[error("the {leg} leg's desired pose is out of reach at t = {t:.4} s: {error}")]
    Reach { leg: &'static str, t: f64, error: LegError },
    #[error(
        "the model has no point `{0}` (a biped needs the hip, both knees and ankles, and the torso's centre of mass)"
    )]
    NoPoint(String),
    #[error(transparent)]
    RearAnkle(#[from] RearAnkleError),
    #[error("no neutral angle in [{}, {}] rad gives a step the controller can finish", .0[0], .0[1])]
    NoFinishingNeutralAngle([f64; 2]),
    /// argmin's error is neither `Clone` nor `PartialEq`, so it is kept as its message.
    #[error("Brent's method failed: {0}")]
    Optimiser(String),
    #[error("ρ stays below {barrier} m for β₁⁰ over 2 rad on one side")]
    UnboundedBand { barrier: f64 },
    #[error("the model has no double-support phase with both feet's contacts")]
    NoDoubleSupport,
    #[error("double support must end within the step: τ = {duration} s, T = {period} s")]
    DoubleSupportDuration { duration: f64, period: f64 },
    #[error("the first torso law has no periodic solution")]
    NoPeriodicTorsoLaw,
    #[error("no prediction of ψ fits ω(T − τ) = {0:.4}")]
    NoTorsoPrediction(f64),
    #[error("at t = {t} s: {reason}")]
    SingularAnkleTorque { t: f64, reason: &'static str },
    #[error("the step ends exactly where the next should begin (ρ = 0): ρ has no derivative there")]
    ExactStep,
    #[error(
        "ρ does not bend upwards at β₁⁰ = {neutral_angle} rad (∂²ρ/∂β₁⁰² = {curvature:e} m/rad²): it is not a minimum to differentiate"
    )]
    NotAMinimum { neutral_angle: f64, curvature: f64 },
    #[error("the ankle spring's neutral angle is derived in the model file: tuning needs it given")]
    DerivedNeutralAngle,
    #[error(
        "a step's start needs a value and a rate for each of the model's {coordinates} coordinates, not {q} values and {qd} rates"
    )]
    StartLength { coordinates: usize, q: usize, qd: usize },
}

impl Biped {
    /// Looks up `names` in `model`.
    pub fn new(model: &dyn Model, names: &BipedNames) -> Result<Biped, WalkError> {
        let info = model.info();
        let [x, y, psi, alpha1, alpha2, beta1, beta2] =
            [0, 1, 2, 3, 4, 5, 6].map(|k| info.coordinate(&names.coordinates[k]));
        let point = |name: &str| info.point(name).map_err(|_| WalkError::NoPoint(name.into()));
        let points = [0, 1, 2, 3, 4, 5].map(|k| point(&names.points[k]));
        let [hip, front_knee, front_ankle, rear_knee, rear_ankle, torso_com] = points;
        let single_support = info.phase(&names.single_support)?;
        let contact = info.contact(&names.stance_contact)?;
        let stance_reactions = info.phase_contact(single_support, contact)?.reactions;
        let double_support = info.phase(&names.double_support).ok().and_then(|phase| {
            let feet = [&names.stance_contact, &names.swing_contact].map(|name| {
                info.contact(name).ok().and_then(|c| info.phase_contact(phase, c).ok())
            });
            match feet {
                [Some(front), Some(rear)] => {
                    Some(DoubleSupportPhase { phase, reactions: [front.reactions, rear.reactions] })
                }
                _ => None,
            }
        });
        let mut biped = Biped {
            x: x?,
            y: y?,
            psi: psi?,
            alpha: [alpha1?, alpha2?],
            beta: [beta1?, beta2?],
            hip: hip?,
            knees: [front_knee?, rear_knee?],
            ankles: [front_ankle?, rear_ankle?],
            torso_com: torso_com?,
            single_support,
            stance_reactions,
            double_support,
            stiffness: info.parameter(&names.stiffness)?,
            neutral_angle: info.parameter(&names.neutral_angle)?,
            legs: [Leg { thigh: 0.0, shin: 0.0 }; 2],
        };
        biped.legs = biped.measure_legs(model)?;
        Ok(biped)
    }

    /// This biped with its legs measured on `model` as its parameters are now: a step starts
    /// from it, so that a length changed since [`Biped::new`] moves the inverse kinematics too.
    pub fn measured(&self, model: &dyn Model) -> Result<Biped, WalkError> {
        Ok(Biped { legs: self.measure_legs(model)?, ..self.clone() })
    }

    /// The thigh and shin lengths of both legs (front, rear), measured on the model's own
    /// points at any pose (they are rigid), with its parameters as they are now.
    pub fn measure_legs(&self, model: &dyn Model) -> Result<[Leg; 2], WalkError> {
        let positions = owned::point_positions(model, &vec![0.3; model.info().coordinates.len()])?;
        let distance = |a: PointId, b: PointId| {
            let ([ax, ay], [bx, by]) = (positions[a.index()], positions[b.index()]);
            (bx - ax).hypot(by - ay)
        };
        Ok([0, 1].map(|k| Leg {
            thigh: distance(self.hip, self.knees[k]),
            shin: distance(self.knees[k], self.ankles[k]),
        }))
    }

    /// M, K_r, J and g, read off the model's mass matrix and gravity bias at the torso
    /// upright (ψ = 0): M_xx = M, M_xψ = K_r·cos ψ, M_ψψ = J, and ∂V/∂y = M·g.
    pub fn torso(&self, model: &dyn Model) -> Result<Torso, WalkError> {
        let n = model.info().coordinates.len();
        let mut q = vec![0.2; n];
        q[self.psi.index()] = 0.0;
        let mass = owned::mass_matrix(model, &q)?;
        let gravity = owned::gravity_bias(model, &q)?;
        let at = |row: CoordinateId, column: CoordinateId| mass[(row.index(), column.index())];
        let total_mass = at(self.x, self.x);
        Ok(Torso {
            total_mass,
            moment: at(self.x, self.psi),
            inertia: at(self.psi, self.psi),
            gravity: gravity[self.y.index()] / total_mass,
        })
    }
}

/// What one step is run with.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StepSettings {
    pub gait: Gait,
    /// The ankle spring: stiffness c (N·m/rad) and neutral angle β₁⁰ (rad).
    pub stiffness: f64,
    pub neutral_angle: f64,
    /// The roots of the error dynamics of the legs (λ) and of the torso (γ), 1/s.
    pub leg_roots: [f64; 2],
    pub torso_roots: [f64; 2],
    pub tolerances: Tolerances,
}

impl StepSettings {
    /// Paper B's roots, λ₁ = γ₁ = −7 1/s and λ₂ = γ₂ = −5 1/s (Appendix 1), and integration
    /// tolerances of 3e-8 relative, 3e-10 absolute: ρ then agrees with a 1e-12 integration to
    /// 1e-10 m over Table 1's settings, four orders of magnitude below the paper's smallest ρ
    /// (5e-6 m).
    pub fn paper(gait: Gait, stiffness: f64, neutral_angle: f64) -> StepSettings {
        StepSettings {
            gait,
            stiffness,
            neutral_angle,
            leg_roots: [-7.0, -5.0],
            torso_roots: [-7.0, -5.0],
            tolerances: Tolerances {
                relative: 3e-8,
                absolute: 3e-10,
                first_step: 1e-4,
                minimum_step: 1e-12,
                maximum_step: 0.02,
            },
        }
    }
}

/// A step's end, and the accuracy ρ of it.
#[derive(Debug, Clone, PartialEq)]
pub struct StepEnd {
    pub q: Vec<f64>,
    pub qd: Vec<f64>,
    /// ρ in metres.
    pub rho: f64,
    /// The swing foot at T.
    pub swing_foot: [f64; 2],
}

/// The desired motion of a step: every coordinate's q*, q̇*, q̈* (the untracked ones too, for
/// the start and for a controller that tracks them), from the hip's path (10), the feet's
/// paths and a torso law, the legs by inverse kinematics (the front foot at the origin).
pub struct Desired<'b> {
    biped: &'b Biped,
    hip: Box<dyn Fn(f64) -> Path + 'b>,
    torso: Box<dyn Fn(f64) -> Angle + 'b>,
    rear_foot: Box<dyn Fn(f64) -> Path + 'b>,
}

impl<'b> Desired<'b> {
    /// The single-support step's comfortable gait: the torso by (12), the swing foot by (11).
    pub fn new(biped: &'b Biped, gait: Gait, torso: Torso) -> Desired<'b> {
        let law: TorsoLaw = gait.torso_law(&torso);
        Desired::with(biped, move |t| gait.hip(t), move |t| law.at(t), move |t| gait.swing_foot(t))
    }

    /// The front foot at the origin, and the given hip path, torso law and rear foot path.
    pub fn with(
        biped: &'b Biped,
        hip: impl Fn(f64) -> Path + 'b,
        torso: impl Fn(f64) -> Angle + 'b,
        rear_foot: impl Fn(f64) -> Path + 'b,
    ) -> Desired<'b> {
        Desired {
            biped,
            hip: Box::new(hip),
            torso: Box::new(torso),
            rear_foot: Box::new(rear_foot),
        }
    }

    /// (x, y, ψ, α₁, α₂, β₁, β₂)* at t, as angles with rates and accelerations, in the
    /// model's coordinate order (other coordinates zero).
    pub fn at(&self, t: f64, n: usize) -> Result<Vec<Angle>, WalkError> {
        let mut values = vec![Angle::default(); n];
        self.at_into(t, &mut values)?;
        Ok(values)
    }

    /// [`Desired::at`] into `values` (one per coordinate).
    pub fn at_into(&self, t: f64, values: &mut [Angle]) -> Result<(), WalkError> {
        let b = self.biped;
        let hip: Path = (self.hip)(t);
        let front = Path { position: [0.0; 2], rate: [0.0; 2], acceleration: [0.0; 2] };
        let legs = [("front", front), ("rear", (self.rear_foot)(t))];
        for axis in 0..2 {
            values[[b.x, b.y][axis].index()] = Angle {
                value: hip.position[axis],
                rate: hip.rate[axis],
                acceleration: hip.acceleration[axis],
            };
        }
        values[b.psi.index()] = (self.torso)(t);
        for (k, (leg, foot)) in legs.iter().enumerate() {
            let (alpha, beta) = b.legs[k]
                .solve(&hip.to(foot))
                .map_err(|error| WalkError::Reach { leg, t, error })?;
            values[b.alpha[k].index()] = alpha;
            values[b.beta[k].index()] = beta;
        }
        Ok(())
    }
}

/// Writes the goals beyond the tracked motion at t and (q, q̇).
pub(super) type MoreGoals<'a> = dyn FnMut(f64, &[f64], &[f64], &mut Goals) + 'a;

/// Runs `controller` over `span` from `start` = (q, q̇): its tracked coordinates follow
/// `desired`, and `rest` writes the rest of the goals at t and (q, q̇) (the reaction relations,
/// the constraints' moving targets). `observe` sees every accepted step. Returns (q, q̇) at the
/// span's end.
pub(super) fn track(
    controller: &mut TrackingController<'_>,
    desired: &Desired<'_>,
    rest: &mut MoreGoals<'_>,
    span: [f64; 2],
    start: [&[f64]; 2],
    tolerances: Tolerances,
    observe: Option<&mut dyn FnMut(Sample<'_>)>,
) -> Result<(Vec<f64>, Vec<f64>), WalkError> {
    let mut goals = tracking_goals(controller.tracked(), start[0].len(), desired, rest);
    simulate(controller, &mut goals, span, start, Stepping::Adaptive(tolerances), observe)
        .map_err(walk_error)
}

/// The place of the ankle springs' β₀ among `model`'s given parameters; an error if β₀ is
/// derived from others.
pub fn neutral_angle_place(model: &dyn Model, biped: &Biped) -> Result<usize, WalkError> {
    let info = model.info();
    info.given_parameter_names()
        .iter()
        .position(|&name| info.parameter(name).is_ok_and(|id| id == biped.neutral_angle))
        .ok_or(WalkError::DerivedNeutralAngle)
}

/// [`track`] with the variational equations integrated beside it along `directions`
/// ([`simulate_with_variations`]): the span's end and its sensitivities.
pub(super) fn track_with_variations(
    controller: &mut TrackingController<'_>,
    desired: &Desired<'_>,
    rest: &mut MoreGoals<'_>,
    span: [f64; 2],
    start: [&[f64]; 2],
    tolerances: Tolerances,
    directions: Directions<'_, WalkError>,
) -> Result<Variations, WalkError> {
    let mut goals = tracking_goals(controller.tracked(), start[0].len(), desired, rest);
    let stepping = Stepping::Adaptive(tolerances);
    simulate_with_variations(controller, &mut goals, span, start, stepping, directions)
        .map_err(walk_error)
}

/// The goals of a controller tracking `tracked` along `desired` (of a model of `n`
/// coordinates), with `rest` writing the others.
pub(super) fn tracking_goals<'a, 'b, 'c>(
    tracked: &[Tracking],
    n: usize,
    desired: &'a Desired<'b>,
    rest: &'a mut MoreGoals<'c>,
) -> impl FnMut(f64, &[f64], &[f64], &mut Goals) -> Result<(), WalkError> + use<'a, 'b, 'c> {
    let coordinates: Vec<usize> = tracked.iter().map(|t| t.coordinate.index()).collect();
    let mut values = vec![Angle::default(); n];
    move |t, q, qd, goals| {
        desired.at_into(t, &mut values)?;
        for (slot, &k) in goals.motion.iter_mut().zip(&coordinates) {
            *slot = [values[k].value, values[k].rate, values[k].acceleration];
        }
        rest(t, q, qd, goals);
        Ok(())
    }
}

/// A simulation's failure as a walk's: the controller's, or the desired motion's own.
pub(super) fn walk_error(error: SimulationError<WalkError>) -> WalkError {
    match error {
        SimulationError::Control(error) => WalkError::Control(error),
        SimulationError::Desired { cause, .. } => cause,
    }
}

impl StepEnd {
    /// The step's end at (q, q̇), with ρ (16) against `gait`.
    pub fn at(
        model: &dyn Model,
        biped: &Biped,
        gait: Gait,
        q: Vec<f64>,
        qd: Vec<f64>,
    ) -> Result<StepEnd, WalkError> {
        let points = owned::point_positions(model, &q)?;
        let swing_foot = points[biped.ankles[1].index()];
        let rho = misses(biped, gait, &q, swing_foot).iter().map(|m| m.powi(2)).sum::<f64>().sqrt();
        Ok(StepEnd { q, qd, rho, swing_foot })
    }
}

/// The four misses ρ (16) is the length of, at the end state q with the swing foot at
/// `swing_foot`: r = (x − L/2, y − h, x₂ₚ − L, y₂ₚ).
pub fn misses(biped: &Biped, gait: Gait, q: &[f64], swing_foot: [f64; 2]) -> [f64; 4] {
    [
        q[biped.x.index()] - gait.length / 2.0,
        q[biped.y.index()] - gait.height,
        swing_foot[0] - gait.length,
        swing_foot[1],
    ]
}

/// The tracked coordinates of paper B's controller: α₁, α₂, β₂ with the legs' roots, ψ with
/// the torso's; and β₁ too when `track_front_shin` (a fully actuated model).
pub fn tracked(biped: &Biped, settings: &StepSettings, track_front_shin: bool) -> Vec<Tracking> {
    let leg = |coordinate| Tracking { coordinate, roots: settings.leg_roots };
    let mut tracked = vec![leg(biped.alpha[0]), leg(biped.alpha[1]), leg(biped.beta[1])];
    tracked.push(Tracking { coordinate: biped.psi, roots: settings.torso_roots });
    if track_front_shin {
        tracked.push(leg(biped.beta[0]));
    }
    tracked
}

/// One step from the desired state at t = 0 to T, with the spring set to the settings'
/// values; `observe` sees every accepted integration step with its loads.
pub fn single_support_step(
    model: &mut dyn Model,
    biped: &Biped,
    settings: &StepSettings,
    track_front_shin: bool,
    observe: Option<&mut dyn FnMut(Sample<'_>)>,
) -> Result<StepEnd, WalkError> {
    model.set_parameters(&[
        (biped.stiffness, settings.stiffness),
        (biped.neutral_angle, settings.neutral_angle),
    ])?;
    let model: &dyn Model = model;
    let n = model.info().coordinates.len();
    let biped = &biped.measured(model)?;
    let torso = biped.torso(model)?;
    let desired = Desired::new(biped, settings.gait, torso);
    let start = desired.at(0.0, n)?;
    let q0: Vec<f64> = start.iter().map(|a| a.value).collect();
    let qd0: Vec<f64> = start.iter().map(|a| a.rate).collect();
    let tracked = tracked(biped, settings, track_front_shin);
    let mut controller = TrackingController::new(model, biped.single_support, tracked, 0)?;
    let gait = settings.gait;
    let (q, qd) = track(
        &mut controller,
        &desired,
        &mut |_, _, _, _| {},
        [0.0, gait.period],
        [&q0, &qd0],
        settings.tolerances,
        observe,
    )?;
    StepEnd::at(model, biped, gait, q, qd)
}

/// The ankle torque the desired motion needs at t, had the front ankle a motor instead of its
/// spring (paper B's Fig. 2, the nominal M₁₁ against β₁, which motivates a spring of negative
/// stiffness): with every acceleration the desired one, the phase's system is solved in the
/// least-squares sense for the torques, the reactions and that ankle torque, whose column is
/// the spring's generalized force per unit torque. Returns (β₁*, M₁₁) at each of `times`;
/// the model's spring parameters are left as they were.
pub fn required_ankle_torques(
    model: &mut dyn Model,
    biped: &Biped,
    gait: Gait,
    times: &[f64],
) -> Result<Vec<(f64, f64)>, WalkError> {
    use nalgebra::DMatrix;
    let saved = [
        (biped.stiffness, model.parameter(biped.stiffness)?),
        (biped.neutral_angle, model.parameter(biped.neutral_angle)?),
    ];
    let n = model.info().coordinates.len();
    let biped = &biped.measured(model)?;
    let torso = biped.torso(model)?;
    let desired = Desired::new(biped, gait, torso);
    let mut values = vec![Angle::default(); n];
    let mut out = Vec::with_capacity(times.len());
    let result = (|| {
        for &t in times {
            desired.at_into(t, &mut values)?;
            let q: Vec<f64> = values.iter().map(|a| a.value).collect();
            let qd: Vec<f64> = values.iter().map(|a| a.rate).collect();
            let beta = q[biped.beta[0].index()];
            // The spring's generalized force per unit torque: c = 1 with β₁⁰ one radian
            // below β₁ gives a torque of exactly 1.
            model.set_parameters(&[(biped.stiffness, 1.0), (biped.neutral_angle, beta - 1.0)])?;
            let mut direction = vec![0.0; n];
            model.spring_forces(biped.single_support, &q, &qd, &mut direction)?;
            model.set_parameters(&[(biped.stiffness, 0.0)])?;
            let (a, b) = owned::mixed_system(model, biped.single_support, &q, &qd)?;
            let known: Vec<f64> = values.iter().map(|v| v.acceleration).collect();
            let rhs: nalgebra::DVector<f64> = nalgebra::DVector::from_iterator(
                a.rows,
                b.iter().zip(a.row_slices()).map(|(value, row)| {
                    value - row[..n].iter().zip(&known).map(|(x, y)| x * y).sum::<f64>()
                }),
            );
            let others = a.columns - n;
            // M·q̈ − B·u − Jᵀλ = −h + g·τ: the ankle torque's column is −g.
            let unknowns = DMatrix::from_fn(a.rows, others + 1, |row, column| {
                if column < others {
                    a[(row, n + column)]
                } else if row < n {
                    -direction[row]
                } else {
                    0.0
                }
            });
            let solution = unknowns
                .svd(true, true)
                .solve(&rhs, 1e-12)
                .map_err(|reason| WalkError::SingularAnkleTorque { t, reason })?;
            out.push((beta, solution[others]));
        }
        Ok(())
    })();
    model.set_parameters(&saved)?;
    result.map(|()| out)
}
