//! The variational equations of a tracked simulation against differences of the simulation
//! itself, for paper B's biped:
//! - on one foot, four angles tracking sines and the front shin free under its ankle spring,
//!   its end state differentiated by given parameters (a mass, a length that moves the start
//!   too, the spring's neutral angle), by a parameter of the desired motion and by the
//!   start's free shin angle and rate;
//! - on both feet, two angles tracking sines and two reaction relations whose weights move
//!   with the state, the rear foot's vertical constraint on a target that moves with the
//!   state too, differentiated by parameters, the start, and a parameter of the relations and
//!   one of the target.
//!
//! With fixed steps the variations are the derivatives of the computed end state, so
//! Richardson-extrapolated central differences of reruns must agree to their own accuracy.

use exo_interface::{Model, PhaseId, owned};
use exo_runtime::control::{
    DesiredMotion, Goals, Stepping, Tracking, TrackingController, simulate,
};
use exo_runtime::variational::{
    Directions, GoalDerivatives, StepControl, Variations, simulate_with_variations,
};
use exo_test_support::differences::{relative_error, richardson};
use std::convert::Infallible;

const STEPPING: Stepping = Stepping::Fixed { step: 0.002 };
const SPAN: [f64; 2] = [0.0, 0.3];
/// The tracked coordinates (ψ, α₁, α₂, β₂) and their sines: base, amplitude, rate, phase.
const TRACKED: [(&str, [f64; 4]); 4] = [
    ("psi", [0.05, 0.02, 4.0, 0.3]),
    ("alpha1", [0.25, -0.1, 3.0, 0.0]),
    ("alpha2", [-0.2, 0.15, 3.0, 0.5]),
    ("beta2", [-0.35, 0.1, 5.0, 1.0]),
];
/// The free front shin's start angle and rate.
const SHIN_START: [f64; 2] = [0.1, -0.4];

/// What a direction changes.
#[derive(Clone, Copy)]
enum Change {
    Parameter(&'static str),
    /// The amplitude of α₁'s sine.
    Amplitude,
    ShinAngle,
    ShinRate,
    /// The share of the horizontal load in the first relation (double support).
    Share,
    /// The scale of the rear foot's target's acceleration (double support).
    Target,
}

/// Which controller a run has.
#[derive(Clone, Copy, PartialEq)]
enum Support {
    /// On the front foot, tracking all four sines.
    Single,
    /// On both feet, tracking ψ and α₁ with two reaction relations and a moving target.
    Double,
}

/// The settings a change moves.
#[derive(Clone, Copy)]
struct Settings {
    amplitude: f64,
    shin: [f64; 2],
    share: f64,
    target: f64,
}

impl Settings {
    const NOMINAL: Settings =
        Settings { amplitude: TRACKED[1].1[1], shin: SHIN_START, share: 0.5, target: 1.0 };

    /// The settings with `change` moved by `h`, and the model with it (a parameter's).
    fn moved(change: Change, h: f64, model: &mut dyn Model) -> Option<Settings> {
        let mut settings = Settings::NOMINAL;
        match change {
            Change::Parameter(name) => {
                let id = model.info().parameter(name).unwrap();
                let value = model.parameter(id).unwrap();
                model.set_parameters(&[(id, value + h)]).ok()?;
            }
            Change::Amplitude => settings.amplitude += h,
            Change::ShinAngle => settings.shin[0] += h,
            Change::ShinRate => settings.shin[1] += h,
            Change::Share => settings.share += h,
            Change::Target => settings.target += h,
        }
        Some(settings)
    }
}

struct Biped {
    model: Box<dyn Model>,
    phase: PhaseId,
    tracked: Vec<Tracking>,
}

fn biped(support: Support) -> Biped {
    let model: Box<dyn Model> = Box::new(exo_generated::lavrovsky2014_biped::Model::default());
    let info = model.info();
    let (phase, tracked_count) = match support {
        Support::Single => ("single_support", TRACKED.len()),
        Support::Double => ("double_support", 2),
    };
    let phase = info.phase(phase).unwrap();
    let tracked = TRACKED[..tracked_count]
        .iter()
        .map(|(name, _)| Tracking {
            coordinate: info.coordinate(name).unwrap(),
            roots: [-7.0, -5.0],
        })
        .collect();
    Biped { model, phase, tracked }
}

/// The start with the front ankle at the origin: the angles at their sines' t = 0 values
/// (rates too), the shin's given, the hip where the legs put it.
fn start(model: &dyn Model, amplitude: f64, shin: [f64; 2]) -> (Vec<f64>, Vec<f64>) {
    let info = model.info();
    let n = info.coordinates.len();
    let (mut q, mut qd) = (vec![0.0; n], vec![0.0; n]);
    for (k, (name, [base, amp, rate, phase])) in TRACKED.iter().enumerate() {
        let amp = if k == 1 { amplitude } else { *amp };
        let c = info.coordinate(name).unwrap().index();
        q[c] = base + amp * phase.sin();
        qd[c] = amp * rate * phase.cos();
    }
    let beta1 = info.coordinate("beta1").unwrap().index();
    (q[beta1], qd[beta1]) = (shin[0], shin[1]);
    let ankle = info.point("shin1.ankle").unwrap().index();
    let position = owned::point_positions(model, &q).unwrap()[ankle];
    let mut velocities = vec![0.0; 2 * info.points.len()];
    model.point_velocities(&q, &qd, &mut velocities).unwrap();
    for (axis, name) in ["x", "y"].into_iter().enumerate() {
        let c = info.coordinate(name).unwrap().index();
        q[c] = -position[axis];
        qd[c] = -velocities[2 * ankle + axis];
    }
    (q, qd)
}

/// The tracked sines (α₁'s with `amplitude`).
fn sines(amplitude: f64) -> impl FnMut(f64, &[f64], &[f64], &mut Goals) -> Result<(), Infallible> {
    move |t, _, _, goals: &mut Goals| {
        for (k, (slot, (_, [base, amp, rate, phase]))) in
            goals.motion.iter_mut().zip(&TRACKED).enumerate()
        {
            let amp = if k == 1 { amplitude } else { *amp };
            let angle = rate * t + phase;
            *slot = [
                base + amp * angle.sin(),
                amp * rate * angle.cos(),
                -amp * rate * rate * angle.sin(),
            ];
        }
        Ok(())
    }
}

/// The indices of ψ, α₂, x and y.
fn indices(model: &dyn Model) -> [usize; 4] {
    ["psi", "alpha2", "x", "y"].map(|name| model.info().coordinate(name).unwrap().index())
}

/// The rear foot's normal reaction, the constraint whose target moves.
const REAR_NORMAL: usize = 3;

/// The goals of double support: the sines, then the relations R₂ₓ = χ·(R₁ₓ + R₂ₓ) and
/// R₂ᵧ = κ·(R₁ᵧ + R₂ᵧ) with χ = share + 0.2·sin ψ and κ = 0.6 + 0.1·cos α₂, and the rear
/// foot's vertical target with ∇g = (0.1·y, 0.05) over (x, y) and the rest of g̈
/// c = target·(0.2·ẋ² + 0.1·x).
fn shared_load(
    model: &dyn Model,
    settings: Settings,
) -> impl FnMut(f64, &[f64], &[f64], &mut Goals) -> Result<(), Infallible> {
    let [psi, alpha2, x, y] = indices(model);
    let n = model.info().coordinates.len();
    let mut sines = sines(settings.amplitude);
    move |t, q, qd, goals: &mut Goals| {
        sines(t, q, qd, goals)?;
        let horizontal = settings.share + 0.2 * q[psi].sin();
        let vertical = 0.6 + 0.1 * q[alpha2].cos();
        goals.relations.copy_from_slice(&[
            -horizontal,
            0.0,
            1.0 - horizontal,
            0.0,
            0.0,
            -vertical,
            0.0,
            1.0 - vertical,
        ]);
        let gradient = &mut goals.constraint_gradients[REAR_NORMAL * n..(REAR_NORMAL + 1) * n];
        gradient.fill(0.0);
        gradient[x] = 0.1 * q[y];
        gradient[y] = 0.05;
        goals.constraint_accelerations.fill(0.0);
        goals.constraint_accelerations[REAR_NORMAL] =
            settings.target * (0.2 * qd[x] * qd[x] + 0.1 * q[x]);
        Ok(())
    }
}

/// The controller and the goals of `support` on `model` with `settings`.
fn run(
    model: &dyn Model,
    support: Support,
    settings: Settings,
    variations: Option<Directions<'_, Infallible>>,
) -> Option<Variations> {
    let biped = biped(support);
    let relations = if support == Support::Double { 2 } else { 0 };
    let mut controller =
        TrackingController::new(model, biped.phase, biped.tracked.clone(), relations).ok()?;
    let (q0, qd0) = start(model, settings.amplitude, settings.shin);
    let mut single = sines(settings.amplitude);
    let mut double = shared_load(model, settings);
    let desired: &mut DesiredMotion<'_, Infallible> = match support {
        Support::Single => &mut single,
        Support::Double => &mut double,
    };
    match variations {
        Some(directions) => simulate_with_variations(
            &mut controller,
            desired,
            SPAN,
            [&q0, &qd0],
            STEPPING,
            directions,
        )
        .ok(),
        None => {
            let (q, qd) =
                simulate(&mut controller, desired, SPAN, [&q0, &qd0], STEPPING, None).ok()?;
            Some(Variations { q, qd, sensitivities: Vec::new() })
        }
    }
}

/// The end state (q then q̇) of `support` with `change` moved by `h`.
fn end_state(support: Support, change: Change, h: f64) -> Option<Vec<f64>> {
    let mut model = biped(support).model;
    let settings = Settings::moved(change, h, model.as_mut())?;
    let end = run(model.as_ref(), support, settings, None)?;
    Some(end.q.into_iter().chain(end.qd).collect())
}

/// The goals' derivatives along each of `changes` (the sines' by the amplitude; the
/// relations' and the target's by the state and by their own parameters).
fn goal_derivatives(
    model: &dyn Model,
    changes: &[(Change, f64)],
) -> Box<GoalDerivatives<'static, Infallible>> {
    let [psi, alpha2, x, y] = indices(model);
    let n = model.info().coordinates.len();
    let changes: Vec<Change> = changes.iter().map(|&(change, _)| change).collect();
    let [_, _, rate, phase] = TRACKED[1].1;
    Box::new(move |t, [q, qd]: [&[f64]; 2], sensitivities: &[f64], out: &mut [Goals]| {
        let per_direction = changes.iter().zip(sensitivities.chunks_exact(2 * n)).zip(out);
        for ((change, s), along) in per_direction {
            let (s_q, s_qd) = s.split_at(n);
            if let Change::Amplitude = change {
                let angle = rate * t + phase;
                along.motion[1] = [angle.sin(), rate * angle.cos(), -rate * rate * angle.sin()];
            }
            if along.relations.is_empty() {
                continue;
            }
            let own = |wanted: fn(&Change) -> bool| if wanted(change) { 1.0 } else { 0.0 };
            let horizontal = 0.2 * q[psi].cos() * s_q[psi] + own(|c| matches!(c, Change::Share));
            let vertical = -0.1 * q[alpha2].sin() * s_q[alpha2];
            along.relations.copy_from_slice(&[
                -horizontal,
                0.0,
                -horizontal,
                0.0,
                0.0,
                -vertical,
                0.0,
                -vertical,
            ]);
            along.constraint_gradients[REAR_NORMAL * n + x] = 0.1 * s_q[y];
            along.constraint_accelerations[REAR_NORMAL] = Settings::NOMINAL.target
                * (0.4 * qd[x] * s_qd[x] + 0.1 * s_q[x])
                + own(|c| matches!(c, Change::Target)) * (0.2 * qd[x] * qd[x] + 0.1 * q[x]);
        }
        Ok(())
    })
}

/// The variations of `support` along `changes` against Richardson-extrapolated central
/// differences of reruns, each to 1e-9 relative, each moving the end state.
fn assert_variations_match_differences(support: Support, changes: &[(Change, f64)]) {
    let biped = biped(support);
    let model = biped.model.as_ref();
    let info = model.info();
    let n = info.coordinates.len();
    let given = info.given_parameter_names();
    // The start's derivatives: it is a closed form of the changes, differenced finely.
    let mut initial = Vec::new();
    for &(change, _) in changes {
        let moved = |h: f64| -> Option<Vec<f64>> {
            let mut copy = model.clone_box();
            let settings = Settings::moved(change, h, copy.as_mut())?;
            let (q, qd) = start(copy.as_ref(), settings.amplitude, settings.shin);
            Some(q.into_iter().chain(qd).collect())
        };
        initial.extend(richardson(1e-3, 3, moved).unwrap());
    }
    let parameters = changes
        .iter()
        .map(|(change, _)| match change {
            Change::Parameter(name) => given.iter().position(|g| g == name),
            _ => None,
        })
        .collect();
    let mut along = goal_derivatives(model, changes);
    let step_control = StepControl::State;
    let directions = Directions { initial, parameters, goals: &mut *along, step_control };
    let ours = run(model, support, Settings::NOMINAL, Some(directions)).unwrap();
    // The state is the plain simulation's.
    let plain = end_state(support, Change::Amplitude, 0.0).unwrap();
    assert_eq!([ours.q.clone(), ours.qd.clone()].concat(), plain);
    for (j, &(change, step)) in changes.iter().enumerate() {
        let expected = richardson(step, 3, |h| end_state(support, change, h)).unwrap();
        let error = relative_error(ours.direction(j), &expected);
        assert!(error < 1e-9, "direction {j}: {error:e}\n{:?}\n{expected:?}", ours.direction(j));
        let largest = expected.iter().fold(0.0f64, |m, v| m.max(v.abs()));
        assert!(largest > 1e-4, "direction {j} moves the end state");
        assert_eq!(ours.direction(j).len(), 2 * n);
    }
}

#[test]
fn the_variations_of_a_tracked_step_match_differences_of_reruns() {
    assert_variations_match_differences(
        Support::Single,
        &[
            (Change::Parameter("m_load"), 1.0),
            (Change::Parameter("thigh_length"), 0.01),
            (Change::Parameter("beta0"), 0.01),
            (Change::Amplitude, 0.01),
            (Change::ShinAngle, 0.01),
            (Change::ShinRate, 0.05),
        ],
    );
}

#[test]
fn the_variations_with_reaction_relations_and_a_moving_target_match_differences_of_reruns() {
    assert_variations_match_differences(
        Support::Double,
        &[
            (Change::Parameter("m_load"), 1.0),
            (Change::Parameter("beta0"), 0.01),
            (Change::Amplitude, 0.01),
            (Change::ShinAngle, 0.01),
            (Change::Share, 0.01),
            (Change::Target, 0.01),
        ],
    );
}
