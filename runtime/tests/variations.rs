//! The variational equations of a tracked simulation against differences of the simulation
//! itself: paper B's biped on one foot, four angles tracking sines and the front shin free
//! under its ankle spring, its end state differentiated by given parameters (a mass, a length
//! that moves the start too, the spring's neutral angle), by a parameter of the desired
//! motion and by the start's free shin angle and rate. With fixed steps the variations are
//! the derivatives of the computed end state, so Richardson-extrapolated central differences
//! of reruns must agree to their own accuracy.

use exo_interface::{Model, PhaseId, owned};
use exo_runtime::control::{
    DesiredMotion, Goals, Stepping, Tracking, TrackingController, simulate,
};
use exo_runtime::variational::{Directions, simulate_with_variations};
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
}

struct Biped {
    model: Box<dyn Model>,
    phase: PhaseId,
    tracked: Vec<Tracking>,
}

fn biped() -> Biped {
    let model: Box<dyn Model> = Box::new(exo_generated::lavrovsky2014_biped::Model::default());
    let info = model.info();
    let phase = info.phase("single_support").unwrap();
    let tracked = TRACKED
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

/// The end state (q then q̇) with `change` moved by `h`.
fn end_state(change: Change, h: f64) -> Option<Vec<f64>> {
    let mut biped = biped();
    let mut amplitude = TRACKED[1].1[1];
    let mut shin = SHIN_START;
    match change {
        Change::Parameter(name) => {
            let id = biped.model.info().parameter(name).unwrap();
            let value = biped.model.parameter(id).unwrap();
            biped.model.set_parameters(&[(id, value + h)]).ok()?;
        }
        Change::Amplitude => amplitude += h,
        Change::ShinAngle => shin[0] += h,
        Change::ShinRate => shin[1] += h,
    }
    let (q0, qd0) = start(biped.model.as_ref(), amplitude, shin);
    let mut controller =
        TrackingController::new(biped.model.as_ref(), biped.phase, biped.tracked.clone(), 0)
            .ok()?;
    let mut desired = sines(amplitude);
    let desired: &mut DesiredMotion<'_, Infallible> = &mut desired;
    let (q, qd) = simulate(&mut controller, desired, SPAN, [&q0, &qd0], STEPPING, None).ok()?;
    Some(q.into_iter().chain(qd).collect())
}

#[test]
fn the_variations_of_a_tracked_step_match_differences_of_reruns() {
    let changes = [
        (Change::Parameter("m_load"), 1.0),
        (Change::Parameter("thigh_length"), 0.01),
        (Change::Parameter("beta0"), 0.01),
        (Change::Amplitude, 0.01),
        (Change::ShinAngle, 0.01),
        (Change::ShinRate, 0.05),
    ];
    let biped = biped();
    let model = biped.model.as_ref();
    let info = model.info();
    let n = info.coordinates.len();
    let given = info.given_parameter_names();
    let amplitude = TRACKED[1].1[1];
    // The start's derivatives: it is a closed form of the changes, differenced finely.
    let mut initial = Vec::new();
    for &(change, _) in &changes {
        let moved = |h: f64| -> Option<Vec<f64>> {
            let mut copy = model.clone_box();
            let (mut amp, mut shin) = (amplitude, SHIN_START);
            match change {
                Change::Parameter(name) => {
                    let id = info.parameter(name).unwrap();
                    copy.set_parameters(&[(id, copy.parameter(id).unwrap() + h)]).ok()?;
                }
                Change::Amplitude => amp += h,
                Change::ShinAngle => shin[0] += h,
                Change::ShinRate => shin[1] += h,
            }
            let (q, qd) = start(copy.as_ref(), amp, shin);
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
    // Only the amplitude moves the desired motion: α₁'s (sin, ω·cos, −ω²·sin).
    let [_, _, rate, phase] = TRACKED[1].1;
    let mut along = |t: f64, out: &mut [[f64; 3]]| -> Result<(), Infallible> {
        out.fill([0.0; 3]);
        let angle = rate * t + phase;
        out[3 * TRACKED.len() + 1] = [angle.sin(), rate * angle.cos(), -rate * rate * angle.sin()];
        Ok(())
    };
    let (q0, qd0) = start(model, amplitude, SHIN_START);
    let mut controller =
        TrackingController::new(model, biped.phase, biped.tracked.clone(), 0).unwrap();
    let mut desired = sines(amplitude);
    let desired: &mut DesiredMotion<'_, Infallible> = &mut desired;
    let directions = Directions { initial, parameters, desired: &mut along };
    let ours =
        simulate_with_variations(&mut controller, desired, SPAN, [&q0, &qd0], STEPPING, directions)
            .unwrap();
    // The state is the plain simulation's.
    let plain = end_state(Change::Amplitude, 0.0).unwrap();
    assert_eq!([ours.q.clone(), ours.qd.clone()].concat(), plain);
    for (j, &(change, step)) in changes.iter().enumerate() {
        let expected = richardson(step, 3, |h| end_state(change, h)).unwrap();
        let error = relative_error(ours.direction(j), &expected);
        assert!(error < 1e-9, "direction {j}: {error:e}\n{:?}\n{expected:?}", ours.direction(j));
        let largest = expected.iter().fold(0.0f64, |m, v| m.max(v.abs()));
        assert!(largest > 1e-4, "direction {j} moves the end state");
        assert_eq!(ours.direction(j).len(), 2 * n);
    }
}

#[test]
fn a_controller_with_reaction_relations_is_refused() {
    let model = exo_generated::lavrovsky2014_biped::Model::default();
    let info = model.info();
    let phase = info.phase("double_support").unwrap();
    let tracked: Vec<Tracking> = ["psi", "alpha1", "alpha2"]
        .iter()
        .map(|name| Tracking { coordinate: info.coordinate(name).unwrap(), roots: [-7.0, -5.0] })
        .collect();
    let mut controller = TrackingController::new(&model, phase, tracked, 1).unwrap();
    let n = info.coordinates.len();
    let mut desired =
        |_: f64, _: &[f64], _: &[f64], _: &mut Goals| -> Result<(), Infallible> { Ok(()) };
    let mut along = |_: f64, _: &mut [[f64; 3]]| -> Result<(), Infallible> { Ok(()) };
    let directions =
        Directions { initial: vec![0.0; 2 * n], parameters: vec![None], desired: &mut along };
    let error = simulate_with_variations(
        &mut controller,
        &mut desired,
        SPAN,
        [&vec![0.0; n], &vec![0.0; n]],
        STEPPING,
        directions,
    )
    .unwrap_err();
    assert!(error.to_string().contains("no reaction relations"), "{error}");
}
