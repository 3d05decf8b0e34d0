//! Closed loops against independent mechanics, on the four-bar knee orthosis
//! (model-spec/models/four_bar_knee_orthosis.yaml).
//!
//! The same mechanism as an open tree, with the pin's reaction R as an unknown external
//! force: by d'Alembert, the generalized forces the motion needs, τ_gen = M·q̈ + h (from
//! model-spec's kinematics alone, test-support's `Reference`), are given by the actuators,
//! the floor and the pin, τ_gen = B·τ + J_floorᵀ·λ_floor + (∂gap/∂q)ᵀ·R, where every Jacobian
//! is a central difference of model-spec's numeric positions (the floor's point and the
//! feet's angle, the loop's gap p₂ − p₁: R acts on the second body at p₂ and −R on the first
//! at p₁, the virtual work R·δp₂ − R·δp₁ = R·δgap) and B's columns are the relative rotations
//! the actuators' torques do work on. Solved as one square system, it gives the torques and
//! the floor's and the pin's reactions the derived equations give, through both backends.
//!
//! And the closure itself: its positions close the loop, and its rates and accelerations
//! are the derivatives of its positions along a motion (central differences).

use exo_codegen::interpret::Interpreted;
use exo_interface::{CoordinateId, Model};
use exo_model_spec::ParameterValues;
use exo_model_spec::kinematics::Evaluator;
use exo_runtime::closure::{ClosureError, GAP_TOLERANCE, LoopClosure};
use exo_runtime::inverse_dynamics::loads;
use exo_test_support::differences::richardson;
use exo_test_support::random::Random;
use exo_test_support::reference::Reference;
use nalgebra::{DMatrix, DVector};

const MODEL: &str = include_str!("../../model-spec/models/four_bar_knee_orthosis.yaml");

fn file() -> exo_model_spec::Model {
    exo_model_spec::load_str(MODEL, "four_bar_knee_orthosis.yaml").expect("loads")
}

/// The coordinates by name: x_o, y_o, phi0, phi1, phi_front, phi_rear, phi2, phi3.
fn place(model: &dyn Model, name: &str) -> usize {
    model.info().coordinate(name).expect("a coordinate").index()
}

fn dependent(model: &dyn Model) -> Vec<CoordinateId> {
    ["phi_front", "phi_rear"].map(|name| CoordinateId::new(place(model, name))).to_vec()
}

/// A random state of the squat's range with the feet held still (at the origin, flat), the
/// loop closed by the runtime.
fn random_state(model: &dyn Model, random: &mut Random) -> [Vec<f64>; 3] {
    let n = model.info().coordinates.len();
    let (mut q, mut qd, mut qdd) = (vec![0.0; n], vec![0.0; n], vec![0.0; n]);
    q[place(model, "y_o")] = 0.08;
    q[place(model, "phi_front")] = std::f64::consts::FRAC_PI_2;
    q[place(model, "phi_rear")] = std::f64::consts::FRAC_PI_2;
    for (name, low, high) in [("phi1", 60.0, 95.0), ("phi2", 85.0, 150.0), ("phi3", 50.0, 100.0)] {
        let k = place(model, name);
        q[k] = random.between(low, high).to_radians();
        qd[k] = random.between(-2.0, 2.0);
        qdd[k] = random.between(-5.0, 5.0);
    }
    let phase = model.info().phase("stance").unwrap();
    let mut closure = LoopClosure::new(model, phase, &dependent(model)).expect("a closure");
    closure.close(None, &mut q, &mut qd, &mut qdd).expect("the loop closes");
    [q, qd, qdd]
}

/// Extrapolated central differences of `f` over the coordinates at `q`: column k is ∂f/∂q_k.
fn jacobian(q: &[f64], f: impl Fn(&[f64]) -> Vec<f64>) -> Vec<Vec<f64>> {
    (0..q.len())
        .map(|k| {
            richardson(1e-3, 3, |h| {
                let mut moved = q.to_vec();
                moved[k] += h;
                Some(f(&moved))
            })
            .expect("positions everywhere")
        })
        .collect()
}

/// (torques, floor's F, N, M, pin's R_x, R_y) of the open tree with the pin as an unknown
/// force, by d'Alembert and differences of model-spec's kinematics.
fn open_tree_loads(file: &exo_model_spec::Model, [q, qd, qdd]: &[Vec<f64>; 3]) -> Vec<f64> {
    let values = ParameterValues::new(file, &[]).expect("values");
    let reference = Reference::new(file, values.clone());
    let evaluator = Evaluator::new(file, values);
    let needed = reference.equations(q, qd, qdd);
    let n = q.len();
    let coordinate = |name: &str| file.coordinate(name).expect("a coordinate").0;
    let unit = |name: &str| {
        let mut e = vec![0.0; n];
        e[coordinate(name)] = 1.0;
        e
    };
    let relative = |first: &str, second: &str| -> Vec<f64> {
        unit(second).iter().zip(unit(first)).map(|(a, b)| a - b).collect()
    };
    // Ankle (feet → shanks), knee (shanks → thighs), hip (thighs → trunk), in absolute angles.
    let mut columns =
        vec![relative("phi0", "phi1"), relative("phi1", "phi2"), relative("phi2", "phi3")];
    let floor = jacobian(q, |pose| {
        let point = evaluator.contact_positions(pose).expect("positions")[0];
        vec![point[0], point[1], pose[coordinate("phi0")]]
    });
    let gap = jacobian(q, |pose| evaluator.loop_gaps(pose).expect("gaps")[0].to_vec());
    // A constraint's column of the system is its row of the Jacobian: ∂φ/∂q_k over k.
    for derivatives in [&floor, &gap] {
        let count = derivatives[0].len();
        columns.extend((0..count).map(|row| derivatives.iter().map(|d| d[row]).collect()));
    }
    let system = DMatrix::from_fn(n, columns.len(), |i, j| columns[j][i]);
    let solution = system.lu().solve(&DVector::from_vec(needed)).expect("a regular system");
    solution.iter().copied().collect()
}

#[test]
fn the_four_bars_torques_and_pin_forces_match_the_open_tree_with_the_pin_as_an_unknown_force() {
    let file = file();
    let interpreted = Interpreted::new(&file).expect("interprets");
    let compiled = exo_generated::four_bar_knee_orthosis::Model::default();
    let mut random = Random::new(41);
    let mut largest_difference = 0.0f64;
    for _ in 0..20 {
        let state = random_state(&interpreted, &mut random);
        let expected = open_tree_loads(&file, &state);
        let scale = expected.iter().fold(1.0f64, |m, v| m.max(v.abs()));
        for model in [&interpreted as &dyn Model, &compiled] {
            let phase = model.info().phase("stance").unwrap();
            let got = loads(model, phase, &state[0], &state[1], &state[2]).expect("loads");
            let ours: Vec<f64> = got.torques.iter().chain(&got.reactions).copied().collect();
            assert_eq!(ours.len(), expected.len());
            assert!(got.residual < 1e-9 * scale, "the mixed system's residual {}", got.residual);
            for (a, b) in ours.iter().zip(&expected) {
                largest_difference = largest_difference.max((a - b).abs() / scale);
            }
        }
    }
    // Extrapolated differences (error O(step⁶)) leave the Jacobians good to rounding.
    println!("largest difference {largest_difference:.1e} of the scale");
    assert!(largest_difference < 1e-9, "largest difference {largest_difference:e} of the scale");
}

#[test]
fn the_pin_force_is_the_first_bodys_push_on_the_second() {
    // Standing still at the reference pose, the thighs and trunk hang from the two links: the
    // rear link pushes the thighs up (R_y > 0 on the second body, the thighs), and the two
    // links together carry their weight, so R_y is less than the weight above the knee.
    let model = Interpreted::new(&file()).expect("interprets");
    let info = model.info();
    let n = info.coordinates.len();
    let q: Vec<f64> = info.coordinates.iter().map(|c| c.reference).collect();
    let phase = info.phase("stance").unwrap();
    let got = loads(&model, phase, &q, &vec![0.0; n], &vec![0.0; n]).expect("loads");
    let r_y = got.reactions[info.reaction(phase, "R_y").unwrap().index()];
    let weight_above = (17.0 + 0.678 * 75.0) * 9.81;
    assert!(r_y > 0.0 && r_y < weight_above, "R_y = {r_y} N against {weight_above} N above");
}

#[test]
fn the_closures_rates_and_accelerations_are_the_derivatives_of_its_positions() {
    let model = Interpreted::new(&file()).expect("interprets");
    let phase = model.info().phase("stance").unwrap();
    let mut random = Random::new(7);
    for _ in 0..5 {
        let [q, qd, qdd] = random_state(&model, &mut random);
        let mut gaps = vec![0.0; 2];
        model.loop_gaps(&q, &mut gaps).unwrap();
        assert!(gaps.iter().all(|g| g.abs() <= GAP_TOLERANCE), "closed: {gaps:?}");
        // The prescribed coordinates along q(t) = q + t·q̇ + t²/2·q̈, the others solved.
        let solved_at = |t: f64| {
            let mut at: Vec<f64> =
                (0..q.len()).map(|k| q[k] + t * qd[k] + 0.5 * t * t * qdd[k]).collect();
            let mut closure = LoopClosure::new(&model, phase, &dependent(&model)).unwrap();
            closure.close_positions(None, &mut at).unwrap();
            at
        };
        let h = 1e-4;
        let (plus, minus) = (solved_at(h), solved_at(-h));
        for k in dependent(&model).iter().map(|c| c.index()) {
            let rate = (plus[k] - minus[k]) / (2.0 * h);
            let acceleration = (plus[k] - 2.0 * q[k] + minus[k]) / (h * h);
            assert!((rate - qd[k]).abs() < 1e-6 * (1.0 + qd[k].abs()), "{rate} against {}", qd[k]);
            assert!(
                (acceleration - qdd[k]).abs() < 1e-4 * (1.0 + qdd[k].abs()),
                "{acceleration} against {}",
                qdd[k]
            );
        }
    }
}

#[test]
fn a_pose_the_linkage_cannot_reach_is_an_error_not_a_wrong_answer() {
    // With the front link prescribed and turned forward, its tip is 7.6 cm from the rear
    // link's pivot: beyond the rear link (4.1 cm) and the thighs' two upper pivots (1.1 cm)
    // together, so no rear link and thigh angles close the loop.
    let model = Interpreted::new(&file()).expect("interprets");
    let info = model.info();
    let phase = info.phase("stance").unwrap();
    let n = info.coordinates.len();
    let mut q: Vec<f64> = info.coordinates.iter().map(|c| c.reference).collect();
    q[place(&model, "phi_front")] -= 1.8;
    let left = ["phi_rear", "phi2"].map(|name| CoordinateId::new(place(&model, name)));
    let mut closure = LoopClosure::new(&model, phase, &left).unwrap();
    let (mut qd, mut qdd) = (vec![0.0; n], vec![0.0; n]);
    let error = closure.close(Some(0.25), &mut q, &mut qd, &mut qdd);
    assert!(
        matches!(
            error,
            Err(ClosureError::DoesNotClose { t: Some(_), .. } | ClosureError::Singular { .. })
        ),
        "{error:?}"
    );
    let message = error.unwrap_err().to_string();
    assert!(message.contains("t = 0.25 s"), "{message}");
    // The wrong number of coordinates left to the loops is refused at once.
    let three = [dependent(&model), vec![CoordinateId::new(place(&model, "phi3"))]].concat();
    assert!(matches!(
        LoopClosure::new(&model, phase, &three),
        Err(ClosureError::WrongCount { given: 3, needed: 2 })
    ));
}
