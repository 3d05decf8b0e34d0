//! One full step of paper B's biped: double support for 0 ≤ t ≤ τ, then single support to
//! T, the state carried across the switch, and ρ (16) at T.
//!
//! On double support both feet are held (19), both ankle springs act (18), and the load
//! sharing (20) closes the system ([`crate::paper_b::double_support`]); the rear heel lifts once the
//! rear leg cannot reach the floor. The controller tracks the front thigh α₁ and either the
//! torso ψ (the first torso law, (17) with (25)) or the front shin β₁ (the second law, (26),
//! ψ then moving freely). On single support it tracks α₁, α₂, β₂ and ψ as the
//! single-support step does ([`crate::paper_b::step`]), the hip's and the swing foot's desired paths
//! handed over from where double support left them, ψ* from the first law or, for the
//! second, predicted at τ so that the torso's motion is periodic ([`crate::paper_b::torso`]).

use crate::paper_b::double_support::{Handover, HeelOff, LoadSharing, RearAnkle};
use crate::paper_b::gait::{Gait, Path, Torso};
use crate::paper_b::leg::Angle;
use crate::paper_b::step::{
    Biped, Desired, DoubleSupportPhase, MoreGoals, StepEnd, StepSettings, WalkError, track,
    track_with_variations, tracked,
};
use crate::paper_b::torso::{PredictedTorso, TorsoGains, TwoPhaseTorso};
use crate::paper_b::tuning::{Search, Tuned, tune_by};
use exo_interface::{Model, owned};
use exo_runtime::control::{Goals, Sample, Tracking, TrackingController};
use exo_runtime::integrate::Tolerances;
use exo_runtime::variational::{Directions, GoalDerivatives, StepControl, Variations};

/// The torso law a full step runs, built from its [`TorsoChoice`]: the first law's ψ*(t),
/// or the second law's start (ψ₀, ψ̇₀).
#[derive(Debug, Clone, Copy)]
enum TorsoLaw {
    First(TwoPhaseTorso),
    Second([f64; 2]),
}

/// The torso's law over the full step.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum TorsoChoice {
    /// (24)–(25) with its gains; ψ tracked throughout.
    First(TorsoGains),
    /// (26)–(27): ψ free on double support from `start` = (ψ₀, ψ̇₀), predicted on single
    /// support to return there at T.
    Second { start: [f64; 2] },
}

impl TorsoChoice {
    /// 1 or 2, as the paper numbers the laws.
    pub fn number(&self) -> u8 {
        match self {
            TorsoChoice::First(_) => 1,
            TorsoChoice::Second { .. } => 2,
        }
    }
}

/// What one full step is run with.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FullStepSettings {
    /// The gait, the springs (both ankles share c and β₀, (18)), the roots, the tolerances.
    pub step: StepSettings,
    /// τ and the horizontal share's factor.
    pub load_sharing: LoadSharing,
    pub heel_off: HeelOff,
    pub torso: TorsoChoice,
}

impl FullStepSettings {
    /// Paper B's: τ = 0.17 s, χ₂ = 1.2·χ₁, the default heel-off, the single-support step's
    /// roots and tolerances.
    pub fn paper(gait: Gait, stiffness: f64, neutral_angle: f64, torso: TorsoChoice) -> Self {
        FullStepSettings {
            step: StepSettings::paper(gait, stiffness, neutral_angle),
            load_sharing: LoadSharing { duration: 0.17, horizontal_factor: 1.2 },
            heel_off: HeelOff::default(),
            torso,
        }
    }
}

/// One accepted integration step of the full step, with each foot's reactions (zero for the
/// rear foot once it swings).
pub struct FullStepSample<'a> {
    pub t: f64,
    pub q: &'a [f64],
    pub qd: &'a [f64],
    pub torques: &'a [f64],
    /// (R_x, R_y) of the front foot and of the rear foot.
    pub front: [f64; 2],
    pub rear: [f64; 2],
    pub double_support: bool,
}

/// The full step's end, and when the rear heel lifts.
#[derive(Debug, Clone, PartialEq)]
pub struct FullStepEnd {
    pub end: StepEnd,
    /// t at which the rear heel lifts with the hip on its desired path (10).
    pub heel_off: f64,
}

/// One full step from the desired state at t = 0 (the torso's start as its law says), with
/// both ankle springs set to the settings' c and β₀; `observe` sees every accepted
/// integration step.
pub fn full_step(
    model: &mut dyn Model,
    biped: &Biped,
    settings: &FullStepSettings,
    observe: Option<&mut dyn FnMut(FullStepSample<'_>)>,
) -> Result<FullStepEnd, WalkError> {
    full_step_from(model, biped, settings, None, observe)
}

/// [`full_step`] from `start` = (q, q̇) at t = 0 where given (a state of double support: both
/// feet still, the front one at the origin, as the walk hands over from the step before),
/// else from the desired state. The controller tracks the same desired motion either way, so
/// a start off it is an error the error dynamics (9) take out.
pub fn full_step_from(
    model: &mut dyn Model,
    biped: &Biped,
    settings: &FullStepSettings,
    start: Option<[&[f64]; 2]>,
    observe: Option<&mut dyn FnMut(FullStepSample<'_>)>,
) -> Result<FullStepEnd, WalkError> {
    run_full_step(model, biped, settings, start, Run::Observed(observe)).map(|(end, _)| end)
}

/// What a full step's variations are taken along, one direction θ each.
#[derive(Debug, Clone, PartialEq)]
pub struct StepDirections {
    /// ∂(q, q̇)(0)/∂θ: 2n entries per direction (q's then q̇'s), direction after direction.
    pub initial: Vec<f64>,
    /// The given parameter each direction changes (its place among the given parameters), or
    /// `None` where it changes only the start.
    pub parameters: Vec<Option<usize>>,
}

/// [`full_step_from`] `start` with the variational equations integrated beside it
/// ([`exo_runtime::variational`]): the step's end and ∂(q, q̇)(T)/∂θ along each of
/// `directions` (2n entries per direction, q's then q̇'s).
///
/// A direction moves the step four ways, and each is followed:
/// - the dynamics, through the state and a given parameter, exactly;
/// - where the rear foot stands (J_ankle·S_q at t = 0, exact), and so the rear ankle's lift:
///   its target's gradient and acceleration move with the hip's state and with the foot;
/// - at τ, the single-support desired motion, which double support's end hands over (the
///   hip's and the swing foot's corrections, the second torso law's prediction), and which
///   moves with the state reached and with the rear foot.
///
/// The lift is differentiated exactly ([`RearAnkle::lift_with_tangent`]). The hand-over is a
/// closed form of a few numbers (inverse kinematics of corrected paths), differenced
/// centrally along each direction, a change of [`CLOSED_FORM_STEP`] in its largest entry: its
/// truncation error is about 1e-12 of the derivative, its rounding about 1e-10. The
/// double-support desired motion of the tracked coordinates (the front leg, the torso) does
/// not depend on the rear foot, and the load sharing depends on t alone, so neither moves.
///
/// Over double support the steps are chosen by the error of the sensitivities too
/// ([`StepControl::StateAndSensitivities`]): the heel-off law's second derivative has a kink,
/// a jump in the sensitivities' right-hand side that the state hardly feels. Over single
/// support the state's error chooses them, as for a plain step.
pub fn full_step_with_variations(
    model: &mut dyn Model,
    biped: &Biped,
    settings: &FullStepSettings,
    start: [&[f64]; 2],
    directions: StepDirections,
) -> Result<(FullStepEnd, Vec<f64>), WalkError> {
    run_full_step(model, biped, settings, Some(start), Run::Varied(directions))
}

/// The change along a direction, in its largest entry, by which the closed forms of a full
/// step (the lift, the hand-over) are differenced.
pub const CLOSED_FORM_STEP: f64 = 1e-6;

/// The factor that scales a direction whose entries are `entries` to a change of
/// [`CLOSED_FORM_STEP`] in its largest (1 for a direction that changes nothing).
pub(crate) fn difference_scale<'a>(entries: impl IntoIterator<Item = &'a f64>) -> f64 {
    let largest = entries.into_iter().fold(0.0f64, |m, v| m.max(v.abs()));
    if largest > 0.0 { CLOSED_FORM_STEP / largest } else { 1.0 }
}

/// How a full step is run: observed (or not), or with its variational equations.
enum Run<'o> {
    Observed(Option<&'o mut dyn FnMut(FullStepSample<'_>)>),
    Varied(StepDirections),
}

/// One phase of a full step: its span and tolerances, what a sample reports of each foot's
/// reactions (front, rear), and whose error chooses its steps when varied.
struct Phase<'f> {
    span: [f64; 2],
    tolerances: Tolerances,
    feet: &'f dyn Fn(&[f64]) -> [[f64; 2]; 2],
    double_support: bool,
    step_control: StepControl,
}

impl Phase<'_> {
    /// The phase run as `run` says from (q, q̇) and, if varied, the sensitivities there, with
    /// `goals_along` the goals' derivatives.
    fn run<'a>(
        &self,
        run: &mut Run<'_>,
        controller: &mut TrackingController<'_>,
        desired: &Desired<'_>,
        rest: &mut MoreGoals<'_>,
        [q, qd, sensitivities]: [&[f64]; 3],
        goals_along: &'a mut GoalDerivatives<'a, WalkError>,
    ) -> Result<Variations, WalkError> {
        match run {
            Run::Observed(observe) => {
                let observing = observe.is_some();
                let mut forward = |sample: Sample<'_>| {
                    if let Some(observe) = observe.as_mut() {
                        let [front, rear] = (self.feet)(&sample.loads.reactions);
                        observe(FullStepSample {
                            t: sample.t,
                            q: sample.q,
                            qd: sample.qd,
                            torques: &sample.loads.torques,
                            front,
                            rear,
                            double_support: self.double_support,
                        });
                    }
                };
                let observer: Option<&mut dyn FnMut(Sample<'_>)> =
                    if observing { Some(&mut forward) } else { None };
                let (span, tolerances) = (self.span, self.tolerances);
                let (q, qd) =
                    track(controller, desired, rest, span, [q, qd], tolerances, observer)?;
                Ok(Variations { q, qd, sensitivities: Vec::new() })
            }
            Run::Varied(directions) => {
                let directions = Directions {
                    initial: sensitivities.to_vec(),
                    parameters: directions.parameters.clone(),
                    goals: goals_along,
                    step_control: self.step_control,
                };
                track_with_variations(
                    controller,
                    desired,
                    rest,
                    self.span,
                    [q, qd],
                    self.tolerances,
                    directions,
                )
            }
        }
    }
}

/// A full step run as `run` says: its end, and its sensitivities at T if varied (else empty).
fn run_full_step(
    model: &mut dyn Model,
    biped: &Biped,
    settings: &FullStepSettings,
    start: Option<[&[f64]; 2]>,
    mut run: Run<'_>,
) -> Result<(FullStepEnd, Vec<f64>), WalkError> {
    let step = &settings.step;
    let gait = step.gait;
    let tau = settings.load_sharing.duration;
    let model = with_springs(model, biped, settings)?;
    let n = model.info().coordinates.len();
    let biped = &biped.measured(model)?;
    let rear_foot = match start {
        Some([q, _]) => Some(owned::point_positions(model, q)?[biped.ankles[1].index()]),
        None => None,
    };
    let plan = DoubleSupportPlan::new(model, biped, settings, rear_foot)?;
    let (double, rear, torso, torso_law) = (plan.phase, plan.rear, plan.torso, plan.torso_law);
    let double_desired = &plan.desired;
    let (q0, qd0): (Vec<f64>, Vec<f64>) = match start {
        Some([q, qd]) if q.len() == n && qd.len() == n => (q.to_vec(), qd.to_vec()),
        Some([q, qd]) => {
            return Err(WalkError::StartLength { coordinates: n, q: q.len(), qd: qd.len() });
        }
        None => plan.start(n)?,
    };

    // Double support.
    let leg = |coordinate| Tracking { coordinate, roots: step.leg_roots };
    let tracked_double = match settings.torso {
        TorsoChoice::First(_) => {
            vec![leg(biped.alpha[0]), Tracking { coordinate: biped.psi, roots: step.torso_roots }]
        }
        TorsoChoice::Second { .. } => vec![leg(biped.alpha[0]), leg(biped.beta[0])],
    };
    let mut controller = TrackingController::new(model, double.phase, tracked_double, 2)?;
    let reactions = model.info().phase_info(double.phase)?.reactions.len();
    let sharing = settings.load_sharing;
    let rear_height = double.reactions[1].normal.index();
    let [x, y] = [biped.x.index(), biped.y.index()];
    let mut rest = |t: f64, q: &[f64], qd: &[f64], goals: &mut Goals| {
        sharing.write_relations(t, double.reactions, reactions, &mut goals.relations);
        let lift = rear.lift([q[x], q[y]], [qd[x], qd[y]]);
        goals.constraint_accelerations.fill(0.0);
        goals.constraint_accelerations[rear_height] = lift.curvature;
        let gradient = &mut goals.constraint_gradients[rear_height * n..(rear_height + 1) * n];
        gradient.fill(0.0);
        gradient[x] = lift.gradient[0];
        gradient[y] = lift.gradient[1];
    };
    let reaction_pair = |loads: &[f64], r: exo_interface::ContactReactions| {
        [loads[r.tangential.index()], loads[r.normal.index()]]
    };
    // Where the rear foot stands moves along each direction with the start (no directions
    // when the step is not varied, so the goals' derivatives below are then empty).
    let (initial, foot_moves): (Vec<f64>, Vec<[f64; 2]>) = match &run {
        Run::Observed(_) => (Vec::new(), Vec::new()),
        Run::Varied(directions) => {
            let ankle = biped.ankles[1].index();
            let mut velocities = vec![0.0; 2 * model.info().points.len()];
            let mut moves = Vec::with_capacity(directions.parameters.len());
            for s in directions.initial.chunks_exact(2 * n) {
                model.point_velocities(&q0, &s[..n], &mut velocities)?;
                moves.push([velocities[2 * ankle], velocities[2 * ankle + 1]]);
            }
            (directions.initial.clone(), moves)
        }
    };
    // The lift's gradient and acceleration along each direction: the hip's state moved by S,
    // the foot by its move.
    let mut lift_along = |_: f64, [q, qd]: [&[f64]; 2], s: &[f64], out: &mut [Goals]| {
        for ((s, goals), &foot) in s.chunks_exact(2 * n).zip(out).zip(&foot_moves) {
            let change = [[s[x], s[y]], [s[n + x], s[n + y]], foot];
            let (_, tangent) = rear.lift_with_tangent([q[x], q[y]], [qd[x], qd[y]], change);
            let gradient = &mut goals.constraint_gradients[rear_height * n..];
            gradient[x] = tangent.gradient[0];
            gradient[y] = tangent.gradient[1];
            goals.constraint_accelerations[rear_height] = tangent.curvature;
        }
        Ok(())
    };
    let double_support = Phase {
        span: [0.0, tau],
        tolerances: step.tolerances,
        feet: &|reactions| {
            [
                reaction_pair(reactions, double.reactions[0]),
                reaction_pair(reactions, double.reactions[1]),
            ]
        },
        double_support: true,
        step_control: StepControl::StateAndSensitivities,
    };
    let Variations { q, qd, sensitivities } = double_support.run(
        &mut run,
        &mut controller,
        double_desired,
        &mut rest,
        [&q0, &qd0, &initial],
        &mut lift_along,
    )?;

    // Single support, from the state double support reached.
    let handed_over = |rear: RearAnkle, [q, qd]: [&[f64]; 2]| {
        single_support_desired(biped, gait, tau, rear, torso_law, &torso, [q, qd])
    };
    let single_desired = handed_over(rear, [&q, &qd])?;
    // The hand-over moved along each direction: the state reached by S(τ), the rear foot by
    // its move.
    let mut moved_desired = Vec::with_capacity(foot_moves.len());
    for (s, foot) in sensitivities.chunks_exact(2 * n).zip(&foot_moves) {
        let h = difference_scale(s.iter().chain(foot));
        let at = |sign: f64| {
            let shifted: Vec<f64> =
                q.iter().chain(&qd).zip(s).map(|(v, d)| v + sign * h * d).collect();
            let foot = [rear.foot()[0] + sign * h * foot[0], rear.foot()[1] + sign * h * foot[1]];
            handed_over(rear.standing_at(foot), [&shifted[..n], &shifted[n..]])
        };
        moved_desired.push((h, [at(1.0)?, at(-1.0)?]));
    }
    let mut controller =
        TrackingController::new(model, biped.single_support, tracked(biped, step, false), 0)?;
    let coordinates: Vec<usize> =
        controller.tracked().iter().map(|t| t.coordinate.index()).collect();
    let mut sides = [vec![Angle::default(); n], vec![Angle::default(); n]];
    let mut handover_along = |t: f64, _: [&[f64]; 2], _: &[f64], out: &mut [Goals]| {
        for (goals, (h, pair)) in out.iter_mut().zip(&moved_desired) {
            for (side, desired) in sides.iter_mut().zip(pair) {
                desired.at_into(t, side)?;
            }
            for (slot, &k) in goals.motion.iter_mut().zip(&coordinates) {
                let [plus, minus] = [&sides[0][k], &sides[1][k]];
                let difference = |a: f64, b: f64| (a - b) / (2.0 * h);
                *slot = [
                    difference(plus.value, minus.value),
                    difference(plus.rate, minus.rate),
                    difference(plus.acceleration, minus.acceleration),
                ];
            }
        }
        Ok(())
    };
    let single_support = Phase {
        span: [tau, gait.period],
        tolerances: step.tolerances,
        feet: &|reactions| [reaction_pair(reactions, biped.stance_reactions), [0.0; 2]],
        double_support: false,
        step_control: StepControl::State,
    };
    let Variations { q, qd, sensitivities } = single_support.run(
        &mut run,
        &mut controller,
        &single_desired,
        &mut |_, _, _, _| {},
        [&q, &qd, &sensitivities],
        &mut handover_along,
    )?;
    let heel_off = rear.desired_heel_off;
    Ok((FullStepEnd { end: StepEnd::at(model, biped, gait, q, qd)?, heel_off }, sensitivities))
}

/// The single-support desired motion that double support hands over at τ, from where it left
/// the state `reached` = (q, q̇) with the rear ankle `rear`: the hip's path (10) and the swing
/// foot's (11) each corrected from where they were, the torso by the first law or, for the
/// second, predicted from ψ and ψ̇ reached to return to its start at T.
fn single_support_desired<'b>(
    biped: &'b Biped,
    gait: Gait,
    tau: f64,
    rear: RearAnkle,
    torso_law: TorsoLaw,
    torso: &Torso,
    [q, qd]: [&[f64]; 2],
) -> Result<Desired<'b>, WalkError> {
    let [x, y] = [biped.x.index(), biped.y.index()];
    let lift = rear.lift([q[x], q[y]], [qd[x], qd[y]]);
    let ankle = Path {
        position: [rear.foot()[0], lift.height],
        rate: [0.0, lift.rate],
        acceleration: [0.0, lift.curvature],
    };
    let reached_hip = Path { position: [q[x], q[y]], rate: [qd[x], qd[y]], acceleration: [0.0; 2] };
    let span = [tau, gait.period];
    let hip_handover = Handover::new(span, reached_hip, gait.hip(tau));
    let swing = move |t| gait.swing_from(tau, t);
    let swing_handover = Handover::new(span, ankle, swing(tau));
    let single_torso: Box<dyn Fn(f64) -> Angle> = match torso_law {
        TorsoLaw::First(law) => Box::new(move |t| law.at(t)),
        TorsoLaw::Second([value, rate]) => {
            let omega = gait.torso_law(torso).omega;
            let reached = [q[biped.psi.index()], qd[biped.psi.index()]];
            let law = PredictedTorso::fit(omega, [tau, gait.period], reached, [value, rate])
                .ok_or(WalkError::NoTorsoPrediction(omega * (gait.period - tau)))?;
            Box::new(move |t| law.at(t))
        }
    };
    Ok(Desired::with(
        biped,
        move |t| hip_handover.apply(t, gait.hip(t)),
        single_torso,
        move |t| swing_handover.apply(t, swing(t)),
    ))
}

/// The desired state at t = 0 of a full step with `settings` (both ankle springs set to its c
/// and β₀): where [`full_step`] starts, and a walk's first step.
pub fn desired_start(
    model: &mut dyn Model,
    biped: &Biped,
    settings: &FullStepSettings,
) -> Result<[Vec<f64>; 2], WalkError> {
    let model = with_springs(model, biped, settings)?;
    let biped = &biped.measured(model)?;
    let plan = DoubleSupportPlan::new(model, biped, settings, None)?;
    let (q, qd) = plan.start(model.info().coordinates.len())?;
    Ok([q, qd])
}

/// `model` with both ankle springs set to the settings' c and β₀, to be read only from here on.
fn with_springs<'m>(
    model: &'m mut dyn Model,
    biped: &Biped,
    settings: &FullStepSettings,
) -> Result<&'m dyn Model, WalkError> {
    let step = &settings.step;
    model.set_parameters(&[
        (biped.stiffness, step.stiffness),
        (biped.neutral_angle, step.neutral_angle),
    ])?;
    Ok(model)
}

/// What double support runs with: its phase, the rear ankle's lift, the torso (its mass
/// moments and its law) and the desired motion.
struct DoubleSupportPlan<'b> {
    phase: DoubleSupportPhase,
    rear: RearAnkle,
    torso: Torso,
    torso_law: TorsoLaw,
    desired: Desired<'b>,
}

impl<'b> DoubleSupportPlan<'b> {
    /// The plan of `settings` on `model`, whose springs are set, for `biped` as measured on it,
    /// with the rear foot standing at `rear_foot` (where the gait puts it if `None`).
    fn new(
        model: &dyn Model,
        biped: &'b Biped,
        settings: &FullStepSettings,
        rear_foot: Option<[f64; 2]>,
    ) -> Result<DoubleSupportPlan<'b>, WalkError> {
        let phase = biped.double_support.ok_or(WalkError::NoDoubleSupport)?;
        let gait = settings.step.gait;
        let tau = settings.load_sharing.duration;
        if !(tau > 0.0 && tau < gait.period) {
            return Err(WalkError::DoubleSupportDuration { duration: tau, period: gait.period });
        }
        let torso = biped.torso(model)?;
        let leg_length = biped.legs[1].thigh + biped.legs[1].shin;
        let rear = RearAnkle::new(gait, leg_length, settings.heel_off)?;
        let rear = rear_foot.map_or(rear, |foot| rear.standing_at(foot));
        let torso_law = match settings.torso {
            TorsoChoice::First(gains) => TorsoLaw::First(
                TwoPhaseTorso::new(gait, &torso, tau, &gains)
                    .ok_or(WalkError::NoPeriodicTorsoLaw)?,
            ),
            TorsoChoice::Second { start } => TorsoLaw::Second(start),
        };
        let start_torso = match torso_law {
            TorsoLaw::First(law) => law.at(0.0),
            TorsoLaw::Second([value, rate]) => Angle { value, rate, acceleration: 0.0 },
        };
        let desired = Desired::with(
            biped,
            move |t| gait.hip(t),
            move |t| match torso_law {
                TorsoLaw::First(law) => law.at(t),
                TorsoLaw::Second(_) => start_torso,
            },
            move |t| rear.along_desired(t),
        );
        Ok(DoubleSupportPlan { phase, rear, torso, torso_law, desired })
    }

    /// The desired (q, q̇) at t = 0, of `n` coordinates.
    fn start(&self, n: usize) -> Result<(Vec<f64>, Vec<f64>), WalkError> {
        let desired = self.desired.at(0.0, n)?;
        Ok((desired.iter().map(|a| a.value).collect(), desired.iter().map(|a| a.rate).collect()))
    }
}

/// The β₀ that minimises ρ of the full step with `settings` (its own β₀ is not used).
pub fn tune_full_step(
    model: &mut dyn Model,
    biped: &Biped,
    settings: &FullStepSettings,
    search: &Search,
) -> Result<Tuned, WalkError> {
    let rho = |neutral_angle| {
        let step = StepSettings { neutral_angle, ..settings.step };
        let settings = FullStepSettings { step, ..*settings };
        full_step(model, biped, &settings, None).map(|end| end.end.rho)
    };
    tune_by(rho, search)
}
