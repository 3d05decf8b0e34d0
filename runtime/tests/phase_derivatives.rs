//! The derivatives of what a phase solves for, against independent numbers: the torques'
//! and reactions' derivatives of every phase of every model file against Richardson-
//! extrapolated central differences of the runtime's own inverse dynamics (closed form or
//! least squares, whichever the phase uses), and the linearised forward dynamics against
//! differences of `forward` and, for a pendulum, against A and B derived by hand.

use exo_codegen::interpret::Interpreted;
use exo_interface::{CoordinateId, Model, PhaseId};
use exo_runtime::closure::{LoopClosure, dependent_choice};
use exo_runtime::derivatives::{linearization, load_derivatives, response_derivatives};
use exo_runtime::forward::forward;
use exo_runtime::inverse_dynamics::loads;
use exo_test_support::differences::{one_sided, relative_error, richardson};
use exo_test_support::random::Random;

/// A random state of a model with loops made one the loops allow: the coordinates the
/// loops solve best (taken from the last, so that a tree's root stays as drawn) completed by
/// the runtime, or `None` where the draw puts the linkage out of its reach. A state of a
/// model without loops as it is.
fn closed(d: &dyn Model, phase: PhaseId, mut state: [Vec<f64>; 3]) -> Option<[Vec<f64>; 3]> {
    if d.info().loops.is_empty() {
        return Some(state);
    }
    let n = d.info().coordinates.len();
    let preference: Vec<CoordinateId> = (0..n).rev().map(CoordinateId::new).collect();
    let dependent = dependent_choice(d, phase, &state[0], &preference).ok()?;
    let mut closure = LoopClosure::new(d, phase, &dependent).ok()?;
    let [q, qd, qdd] = &mut state;
    closure.close(None, q, qd, qdd).ok()?;
    Some(state)
}

/// [`richardson`] with three levels (error O(step⁶)).
fn derivative(step: f64, f: impl Fn(f64) -> Option<Vec<f64>>) -> Option<Vec<f64>> {
    richardson(step, 3, f)
}

/// The torques, then the reactions, of `phase` at a state.
fn solved(d: &dyn Model, phase: PhaseId, state: [&[f64]; 3]) -> Option<Vec<f64>> {
    let [q, qd, qdd] = state;
    let loads = loads(d, phase, q, qd, qdd).ok()?;
    Some(loads.torques.into_iter().chain(loads.reactions).collect())
}

#[test]
fn every_phases_load_derivatives_match_differences_of_its_solution() {
    let mut checked = 0;
    for compiled in exo_generated::all_models() {
        let info = compiled.info().clone();
        let n = info.coordinates.len();
        let given: Vec<_> =
            info.given_parameter_names().iter().map(|name| info.parameter(name).unwrap()).collect();
        for phase in info.phase_ids() {
            let name = format!("{}::{}", info.name, info.phase_info(phase).unwrap().name);
            let mut random = Random::new(0xFACE ^ phase.index() as u64);
            let mut worst = 0.0f64;
            let mut states = 0;
            for _ in 0..200 {
                let mut draw =
                    || -> Vec<f64> { (0..n).map(|_| random.between(0.3, 2.5)).collect() };
                let Some([q, qd, qdd]) = closed(compiled.as_ref(), phase, [draw(), draw(), draw()])
                else {
                    continue;
                };
                let state = [q.as_slice(), qd.as_slice(), qdd.as_slice()];
                let Ok(ours) = load_derivatives(compiled.as_ref(), phase, state) else {
                    // The phase's dynamics do not determine its loads here (double support):
                    // the values are refused too.
                    assert!(solved(compiled.as_ref(), phase, state).is_none(), "{name}");
                    continue;
                };
                states += 1;
                let rows: Vec<&[f64]> = (0..info.actuators.len())
                    .map(|k| ours.torque(k))
                    .chain((0..ours.loads.reactions.len()).map(|r| ours.reaction(r)))
                    .collect();
                let column = |c: usize| -> Vec<f64> { rows.iter().map(|row| row[c]).collect() };
                for (array, values) in [&q, &qd, &qdd].into_iter().enumerate() {
                    for j in 0..n {
                        let by_difference = derivative(0.01, |h| {
                            let mut moved = [q.clone(), qd.clone(), qdd.clone()];
                            moved[array][j] = values[j] + h;
                            solved(compiled.as_ref(), phase, [&moved[0], &moved[1], &moved[2]])
                        })
                        .expect("the solution exists near the state");
                        worst = worst.max(relative_error(&column(array * n + j), &by_difference));
                    }
                }
                for (k, &parameter) in given.iter().enumerate() {
                    let value = compiled.parameter(parameter).unwrap();
                    let at = |h: f64| {
                        let mut moved = compiled.clone_box();
                        moved.set_parameter(parameter, value + h).ok()?;
                        solved(moved.as_ref(), phase, state)
                    };
                    // The best of two steps: where the phase's system is ill-conditioned (a
                    // linkage drawn at random) the rounding of its solve over a small step
                    // swamps a derivative that a larger step resolves (a wrong derivative
                    // disagrees with both).
                    let error = [0.01, 0.05]
                        .map(|fraction| {
                            let step = fraction * value.abs().max(0.1);
                            let by_difference = derivative(step, at)
                                .or_else(|| one_sided(step, at))
                                .expect("parameters on one side at least are valid");
                            relative_error(&column(3 * n + k), &by_difference)
                        })
                        .into_iter()
                        .fold(f64::INFINITY, f64::min);
                    worst = worst.max(error);
                }
            }
            println!("{name}: worst relative difference {worst:.1e} over {states} states");
            assert!(worst < 1e-7, "{name}: derivatives differ from differences by {worst:e}");
            checked += usize::from(states > 0);
        }
    }
    assert!(checked >= 3, "at least paper A's, paper B's and the orthosis's phases were checked");
}

/// The steps of the differences of forward dynamics.
const STEPS: [f64; 4] = [0.005, 0.01, 0.02, 0.05];

#[test]
fn linearisations_match_differences_of_forward_dynamics() {
    for compiled in exo_generated::all_models() {
        let info = compiled.info().clone();
        let (n, na) = (info.coordinates.len(), info.actuators.len());
        for phase in info.phase_ids() {
            let name = format!("{}::{}", info.name, info.phase_info(phase).unwrap().name);
            let mut random = Random::new(0xBEE ^ phase.index() as u64);
            let mut worst = 0.0f64;
            for _ in 0..50 {
                let mut draw = |count: usize| -> Vec<f64> {
                    (0..count).map(|_| random.between(0.3, 2.5)).collect()
                };
                let Some([q, qd, _]) =
                    closed(compiled.as_ref(), phase, [draw(n), draw(n), draw(n)])
                else {
                    continue;
                };
                let u = draw(na);
                let Ok(linear) = linearization(compiled.as_ref(), phase, &q, &qd, &u) else {
                    assert!(forward(compiled.as_ref(), phase, &q, &qd, &u).is_err(), "{name}");
                    continue;
                };
                let accelerations = |q: &[f64], qd: &[f64], u: &[f64]| {
                    forward(compiled.as_ref(), phase, q, qd, u).ok().map(|(qdd, _)| qdd)
                };
                for j in 0..2 * n {
                    let ours: Vec<f64> = (0..n).map(|i| linear.a[(n + i) * 2 * n + j]).collect();
                    // Near a singular pose the accelerations' higher derivatives are large
                    // and no one step suits every state: the best of a few steps is taken
                    // (a wrong derivative disagrees with all of them).
                    let error = STEPS
                        .iter()
                        .map(|&step| {
                            let by_difference = derivative(step, |h| {
                                let (mut q, mut qd) = (q.clone(), qd.clone());
                                if j < n {
                                    q[j] += h
                                } else {
                                    qd[j - n] += h
                                }
                                accelerations(&q, &qd, &u)
                            })
                            .expect("forward dynamics near the state");
                            relative_error(&ours, &by_difference)
                        })
                        .fold(f64::INFINITY, f64::min);
                    worst = worst.max(error);
                }
                for k in 0..na {
                    let by_difference = derivative(0.1, |h| {
                        let mut u = u.clone();
                        u[k] += h;
                        accelerations(&q, &qd, &u)
                    })
                    .expect("forward dynamics near the state");
                    let ours: Vec<f64> = (0..n).map(|i| linear.b[(n + i) * na + k]).collect();
                    worst = worst.max(relative_error(&ours, &by_difference));
                }
            }
            println!("{name}: worst relative difference of A and B {worst:.1e}");
            assert!(worst < 1e-7, "{name}: the linearisation differs by {worst:e}");
        }
    }
}

const PENDULUM: &str = "
name: pendulum
gravity: [0, -g]
parameters:
  g: {value: 9.81, unit: m/s^2}
  m: {value: 2, unit: kg}
  l: {value: 0.5, unit: m}
  I: {value: 0.03, unit: kg*m^2}
coordinates:
  theta: {kind: angle, measured_from: horizontal, positive: counterclockwise}
bodies:
  link: {parent: ground, at: [0, 0], angle: theta, mass: m, inertia: I, com: [l, 0]}
actuators:
  drive: {between: [ground, link]}
phases:
  swinging: []
";

/// θ̈ = (u − m·g·l·cos θ)/(I + m·l²): A = [[0, 1], [m·g·l·sin θ/(I + m·l²), 0]] and
/// B = [0, 1/(I + m·l²)]; hanging (θ = −π/2) the eigenvalues are ±i·√(m·g·l/(I + m·l²)),
/// upright (θ = π/2) they are real, ±√(…): the inverted pendulum falls.
#[test]
fn a_pendulums_linearisation_is_the_hand_derived_one() {
    let file = exo_model_spec::load_str(PENDULUM, "pendulum.yaml").expect("the pendulum loads");
    let pendulum = Interpreted::new(&file).expect("interprets");
    let phase = pendulum.info().phase("swinging").expect("the phase");
    let (m, g, l, inertia) = (2.0, 9.81, 0.5, 0.03);
    let moment = inertia + m * l * l;
    for theta in [-1.2, 0.4, 1.0, 2.9] {
        let linear = linearization(&pendulum, phase, &[theta], &[0.7], &[1.5]).expect("linear");
        let expected_a = [0.0, 1.0, m * g * l * f64::sin(theta) / moment, 0.0];
        for (ours, expected) in linear.a.iter().zip(expected_a) {
            assert!((ours - expected).abs() < 1e-12, "A at θ = {theta}: {:?}", linear.a);
        }
        assert!(linear.b[0].abs() < 1e-15 && (linear.b[1] - 1.0 / moment).abs() < 1e-12);
    }
    let omega = (m * g * l / moment).sqrt();
    let hanging =
        linearization(&pendulum, phase, &[-std::f64::consts::FRAC_PI_2], &[0.0], &[0.0]).unwrap();
    for (re, im) in &hanging.eigenvalues {
        assert!(re.abs() < 1e-12 && (im.abs() - omega).abs() < 1e-12, "{:?}", hanging.eigenvalues);
    }
    let upright =
        linearization(&pendulum, phase, &[std::f64::consts::FRAC_PI_2], &[0.0], &[0.0]).unwrap();
    for (re, im) in &upright.eigenvalues {
        assert!(im.abs() < 1e-12 && (re.abs() - omega).abs() < 1e-12, "{:?}", upright.eigenvalues);
    }
}

/// Paper B's controller solves its single-support system for the hip's accelerations, the
/// front shin's, the four motor torques and the stance foot's reactions, with the torso's,
/// both thighs' and the rear shin's accelerations given (its eq. 15): the derivatives of
/// that solution by q, q̇, each given acceleration and each parameter match differences of
/// the solution itself.
#[test]
fn a_mixed_problems_derivatives_match_differences_of_its_solution() {
    let biped = exo_generated::all_models()
        .into_iter()
        .find(|m| m.info().name == "lavrovsky2014_biped")
        .expect("paper B's model");
    let info = biped.info().clone();
    let phase = info.phase("single_support").unwrap();
    let n = info.coordinates.len();
    let inputs: Vec<usize> = ["psi", "alpha1", "alpha2", "beta2"]
        .iter()
        .map(|name| info.coordinate(name).unwrap().index())
        .collect();
    let given: Vec<_> =
        info.given_parameter_names().iter().map(|name| info.parameter(name).unwrap()).collect();
    let solution = |d: &dyn Model, q: &[f64], qd: &[f64], values: &[f64]| -> Option<Vec<f64>> {
        response_derivatives(d, phase, [q, qd], &inputs, values).ok().map(|r| r.values)
    };
    let mut random = Random::new(0x15);
    let mut worst = 0.0f64;
    for _ in 0..50 {
        let mut draw =
            |count: usize| -> Vec<f64> { (0..count).map(|_| random.between(0.2, 0.8)).collect() };
        let (q, qd, values) = (draw(n), draw(n), draw(inputs.len()));
        let ours = response_derivatives(biped.as_ref(), phase, [&q, &qd], &inputs, &values)
            .expect("the problem is solvable here");
        let column = |c: usize| -> Vec<f64> {
            ours.derivatives.iter().skip(c).step_by(ours.columns).copied().collect()
        };
        for j in 0..2 * n {
            let by_difference = derivative(0.01, |h| {
                let (mut q, mut qd) = (q.clone(), qd.clone());
                if j < n {
                    q[j] += h
                } else {
                    qd[j - n] += h
                }
                solution(biped.as_ref(), &q, &qd, &values)
            })
            .expect("solvable nearby");
            worst = worst.max(relative_error(&column(j), &by_difference));
        }
        for k in 0..inputs.len() {
            let by_difference = derivative(0.1, |h| {
                let mut values = values.clone();
                values[k] += h;
                solution(biped.as_ref(), &q, &qd, &values)
            })
            .expect("solvable nearby");
            worst = worst.max(relative_error(&column(2 * n + k), &by_difference));
        }
        for (k, &parameter) in given.iter().enumerate() {
            let value = biped.parameter(parameter).unwrap();
            let at = |h: f64| {
                let mut moved = biped.clone_box();
                moved.set_parameter(parameter, value + h).ok()?;
                solution(moved.as_ref(), &q, &qd, &values)
            };
            let step = 0.01 * value.abs().max(0.1);
            let by_difference =
                derivative(step, at).or_else(|| one_sided(step, at)).expect("valid");
            worst = worst.max(relative_error(&column(2 * n + inputs.len() + k), &by_difference));
        }
    }
    println!("paper B's eq. (15): worst relative difference {worst:.1e}");
    assert!(worst < 1e-7, "the mixed problem's derivatives differ by {worst:e}");
}
