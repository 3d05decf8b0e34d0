//! Rigid inelastic impacts against hand-derived ones and against their own equations.
//!
//! A uniform rod (mass m, length l) falling flat at speed v and moving sideways at u, struck
//! at one end: with the end's velocity stopped and the impulse (Λ_t, Λ_n) there, m·(ẏ⁺ + v) =
//! Λ_n, (m·l²/12)·θ̇⁺ = −(l/2)·Λ_n and ẏ⁺ − (l/2)·θ̇⁺ = 0 give θ̇⁺ = −3v/(2l), ẏ⁺ = −3v/4,
//! Λ_n = m·v/4 (the textbook quarter), and m·(ẋ⁺ − u) = Λ_t with ẋ⁺ = 0 gives Λ_t = −m·u; the
//! energy lost is m·v²/8 + m·u²/2. It slides when m·u > f·m·v/4. Paper B's biped touching
//! down with its rear foot: the rates after satisfy both feet's constraints and the momentum
//! balance M·(q̇⁺ − q̇⁻) = Jᵀ·Λ to rounding, the energy lost is the kinetic energy's drop, and
//! the interpreter's equations give the same impact as the compiled ones.

use exo_codegen::interpret::Interpreted;
use exo_interface::{Model, owned};
use exo_runtime::impact::{ImpactError, SLIDING, impact};

const ROD: &str = r#"
name: rod
gravity: [0, -g]
parameters:
  g: {value: 9.81, unit: m/s^2}
  m: {value: 2, unit: kg}
  l: {value: 0.8, unit: m}
  f: {value: 0.5, unit: "1"}
coordinates:
  x: {kind: length}
  y: {kind: length}
  theta: {kind: angle, measured_from: horizontal, positive: counterclockwise}
bodies:
  rod: {parent: ground, at: [x, y], angle: theta, mass: m, inertia: m*l^2/12, points: {end: [-l/2, 0]}}
contacts:
  end: {body: rod, point: end, kind: point, reactions: {tangential: F, normal: N}, friction: f}
phases:
  flight: []
  landed: [end]
"#;

fn rod() -> Interpreted {
    Interpreted::new(&exo_model_spec::load_str(ROD, "rod.yaml").unwrap()).unwrap()
}

#[test]
fn a_rod_falling_flat_on_its_end_takes_a_quarter_of_its_momentum() {
    let model = rod();
    let info = model.info();
    let phases = [info.phase("flight").unwrap(), info.phase("landed").unwrap()];
    let (m, l, v, u) = (2.0, 0.8, 3.0, 0.2);
    let result = impact(&model, phases, &[0.0, 1.0, 0.0], &[u, -v, 0.0]).unwrap();
    let expected = [0.0, -0.75 * v, -1.5 * v / l];
    for (got, want) in result.rates_after.iter().zip(expected) {
        assert!((got - want).abs() < 1e-12, "{:?} against {expected:?}", result.rates_after);
    }
    let reactions = &info.phase_info(phases[1]).unwrap().reactions;
    let named = |name: &str| result.impulses[reactions.iter().position(|r| &**r == name).unwrap()];
    assert!((named("N") - m * v / 4.0).abs() < 1e-12, "{}", named("N"));
    assert!((named("F") + m * u).abs() < 1e-12, "{}", named("F"));
    let lost = m * v * v / 8.0 + m * u * u / 2.0;
    assert!((result.energy_loss - lost).abs() < 1e-12, "{} against {lost}", result.energy_loss);
    // u = 0.2 < f·v/4 = 0.375: the end sticks.
    assert!(result.feasible(), "{:?}", result.failures);
    let sliding = impact(&model, phases, &[0.0, 1.0, 0.0], &[0.5, -v, 0.0]).unwrap();
    assert_eq!(sliding.failures.len(), 1);
    assert_eq!(sliding.failures[0].condition, SLIDING);
    // Moving away from the floor, the end would have to pull it back.
    let pulled = impact(&model, phases, &[0.0, 1.0, 0.0], &[0.0, v, 0.0]).unwrap();
    assert!(!pulled.feasible());
}

#[test]
fn rates_that_break_the_phase_before_are_refused() {
    let model = rod();
    let info = model.info();
    let landed = info.phase("landed").unwrap();
    // Already landed, the end may not move: its rates must keep it still.
    let error = impact(&model, [landed, landed], &[0.0, 1.0, 0.0], &[0.0, -1.0, 0.0]).unwrap_err();
    assert!(matches!(error, ImpactError::NotInPhase { .. }), "{error}");
}

#[test]
fn the_bipeds_touchdown_satisfies_both_feet_and_the_momentum_balance() {
    let model = exo_generated::lavrovsky2014_biped::Model::default();
    let info = model.info();
    let phases = [info.phase("single_support").unwrap(), info.phase("double_support").unwrap()];
    // A stride with the feet 0.5 m apart, the rear foot arriving; the rates keep the front
    // foot still (hip rates from the front leg's angles).
    let q = touchdown_pose(&model);
    let n = q.len();
    let mut before = vec![0.0; n];
    for (name, rate) in
        [("psi", 0.1), ("alpha1", -0.8), ("alpha2", 0.6), ("beta1", -0.5), ("beta2", 0.9)]
    {
        before[info.coordinate(name).unwrap().index()] = rate;
    }
    let front = owned_front_velocity(&model, &q, &before);
    before[info.coordinate("x").unwrap().index()] = -front[0];
    before[info.coordinate("y").unwrap().index()] = -front[1];
    let result = impact(&model, phases, &q, &before).unwrap();
    let jacobian = owned::constraint_jacobian(&model, phases[1], &q).unwrap();
    for row in jacobian.row_slices() {
        let moving: f64 = row.iter().zip(&result.rates_after).map(|(j, v)| j * v).sum();
        assert!(moving.abs() < 1e-12, "a foot still moves at {moving}");
    }
    let mass = owned::mass_matrix(&model, &q).unwrap();
    for i in 0..n {
        let change: f64 = (0..n).map(|j| mass[(i, j)] * (result.rates_after[j] - before[j])).sum();
        let impulse: f64 = (0..jacobian.rows).map(|r| jacobian[(r, i)] * result.impulses[r]).sum();
        assert!((change - impulse).abs() < 1e-10 * (1.0 + impulse.abs()), "row {i}");
    }
    let energy = |v: &[f64]| {
        0.5 * (0..n).map(|i| (0..n).map(|j| v[i] * mass[(i, j)] * v[j]).sum::<f64>()).sum::<f64>()
    };
    let lost = energy(&before) - energy(&result.rates_after);
    assert!((result.energy_loss - lost).abs() < 1e-9 * lost && lost > 0.0, "{lost}");
    // The interpreter's equations give the same impact.
    let text = include_str!("../../model-spec/models/lavrovsky2014_biped.yaml");
    let interpreted =
        Interpreted::new(&exo_model_spec::load_str(text, "lavrovsky2014_biped.yaml").unwrap())
            .unwrap();
    let again = impact(&interpreted, phases, &q, &before).unwrap();
    for (a, b) in again
        .rates_after
        .iter()
        .chain(&again.impulses)
        .zip(result.rates_after.iter().chain(&result.impulses))
    {
        assert!((a - b).abs() <= 1e-12 * (1.0 + b.abs()), "{a} against {b}");
    }
}

/// Both feet on the floor 0.5 m apart under a hip 0.85 m high.
fn touchdown_pose(model: &dyn Model) -> Vec<f64> {
    let info = model.info();
    let mut q = vec![0.0; info.coordinates.len()];
    let mut set = |name: &str, value: f64| q[info.coordinate(name).unwrap().index()] = value;
    // Each leg's angles put its ankle ±0.25 m from under the hip (thigh 0.514, shin 0.402).
    let (thigh, shin, height) = (0.514, 0.402, 0.85);
    for (leg, side) in [("1", 1.0), ("2", -1.0)] {
        let reach = (0.25f64 * 0.25 + height * height).sqrt();
        let direction = (side * 0.25f64).atan2(height);
        let knee = ((thigh * thigh + reach * reach - shin * shin) / (2.0 * thigh * reach)).acos();
        let alpha = direction + knee;
        let (kx, ky) = (thigh * alpha.sin(), thigh * alpha.cos());
        let beta = (side * 0.25 - kx).atan2(height - ky);
        set(&format!("alpha{leg}"), alpha);
        set(&format!("beta{leg}"), beta);
    }
    set("x", -0.25);
    set("y", height);
    q
}

/// The front ankle's velocity with the hip still.
fn owned_front_velocity(model: &dyn Model, q: &[f64], qd: &[f64]) -> [f64; 2] {
    let ankle = model.info().point("shin1.ankle").unwrap().index();
    let mut velocities = vec![0.0; 2 * model.info().points.len()];
    model.point_velocities(q, qd, &mut velocities).unwrap();
    [velocities[2 * ankle], velocities[2 * ankle + 1]]
}
