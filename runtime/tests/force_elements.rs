//! Force elements (bushings) against hand-derived mechanics.
//!
//! A bar (mass m, length l, pinned at the origin, angle θ from the horizontal) is cuffed at
//! its tip to the ground point (l, 0). The tip is at l·(cos θ, sin θ), so Δ = (l − l·cos θ,
//! −l·sin θ), and the cuff's generalized force is Q = F·∂tip/∂θ:
//! - in the world's axes, F = K·Δ: Q = −l²·sin θ·(k_x·(1 − cos θ) + k_y·cos θ);
//! - in the bar's own axes, Rᵀ·Δ = (l·cos θ − l, −l·sin θ) and ∂tip/∂θ is (0, l) there, so
//!   Q = −k_y·l²·sin θ, whatever k_x.
//!
//! With M = m·l²/3 and gravity's −m·g·(l/2)·cos θ, θ̈ = (Q − m·g·(l/2)·cos θ)/M; the bar
//! rests where they balance (tan θ = −m·g/(2·k·l) for an isotropic cuff). Two bars pinned at
//! misaligned axes and cuffed tip to tip conserve T + V_gravity + ½·Δᵀ·K·Δ when the cuff is
//! undamped and in the world's axes (it then has that potential), and lose energy with damping.

use exo_codegen::interpret::Interpreted;
use exo_interface::{Model, owned};
use exo_runtime::forward::forward;
use exo_runtime::integrate::rk4;

const M: f64 = 2.0;
const L: f64 = 0.6;
const G: f64 = 9.81;

fn bar(frame: &str, stiffness: [f64; 2]) -> Interpreted {
    let text = format!(
        r#"
name: cuffed_bar
gravity: [0, -g]
parameters:
  g: {{value: {G}, unit: m/s^2}}
  m: {{value: {M}, unit: kg}}
  l: {{value: {L}, unit: m}}
  kx: {{value: {}, unit: N/m}}
  ky: {{value: {}, unit: N/m}}
coordinates:
  theta: {{kind: angle, measured_from: horizontal, positive: counterclockwise}}
bodies:
  bar: {{parent: ground, at: [0, 0], angle: theta, mass: m, inertia: m*l^2/12, com: [l/2, 0], points: {{tip: [l, 0]}}}}
forces:
  cuff: {{between: [bar, ground], at: [tip, [l, 0]], kind: bushing, stiffness: [kx, ky], frame: {frame}}}
phases:
  free: []
"#,
        stiffness[0], stiffness[1]
    );
    Interpreted::new(&exo_model_spec::load_str(&text, "cuffed_bar.yaml").unwrap()).unwrap()
}

fn acceleration(model: &dyn Model, theta: f64) -> f64 {
    let phase = model.info().phase("free").unwrap();
    forward(model, phase, &[theta], &[0.0], &[]).unwrap().0[0]
}

#[test]
fn a_cuff_in_the_worlds_axes_and_in_the_bars_give_the_hand_derived_torques() {
    let inertia = M * L * L / 3.0;
    let gravity = |theta: f64| -M * G * L / 2.0 * f64::cos(theta);
    for theta in [0.3f64, -0.7, 1.2] {
        let (kx, ky) = (400.0, 150.0);
        let world = -L * L * theta.sin() * (kx * (1.0 - theta.cos()) + ky * theta.cos());
        let own = -ky * L * L * theta.sin();
        for (frame, q) in [("world", world), ("bar", own)] {
            let got = acceleration(&bar(frame, [kx, ky]), theta);
            let want = (q + gravity(theta)) / inertia;
            assert!(
                (got - want).abs() < 1e-10 * want.abs(),
                "{frame} at {theta}: {got} against {want}"
            );
        }
    }
    // An isotropic cuff holds the bar where tan θ = −m·g/(2·k·l).
    let k = 300.0;
    let rest = (-M * G / (2.0 * k * L)).atan();
    assert!(acceleration(&bar("world", [k, k]), rest).abs() < 1e-12);
    assert!(acceleration(&bar("world", [k, k]), rest + 0.01).abs() > 1.0);
}

fn coupled(damping: f64) -> Interpreted {
    let text = format!(
        r#"
name: coupled_bars
gravity: [0, -g]
parameters:
  g: {{value: 9.81, unit: m/s^2}}
  offset: {{value: 0.05, unit: m, doc: the limb's axis ahead of the device's}}
  d: {{value: {damping}, unit: N*s/m}}
coordinates:
  device: {{kind: angle, measured_from: horizontal, positive: counterclockwise}}
  limb: {{kind: angle, measured_from: horizontal, positive: counterclockwise}}
bodies:
  frame: {{parent: ground, at: [0, 0], angle: device, mass: 1.5, inertia: 0.02, com: [0.2, 0], points: {{strap: [0.35, 0]}}}}
  limb: {{parent: ground, at: [offset, 0], angle: limb, mass: 4, inertia: 0.06, com: [0.18, 0], points: {{strap: [0.3, 0]}}}}
forces:
  cuff: {{between: [limb, frame], at: [strap, strap], kind: bushing, stiffness: [2000, 800], damping: [d, d], frame: world}}
phases:
  free: []
"#
    );
    Interpreted::new(&exo_model_spec::load_str(&text, "coupled_bars.yaml").unwrap()).unwrap()
}

/// T + V_gravity + ½·Δᵀ·K·Δ along two seconds from a pose with the cuff stretched.
fn energies(model: &Interpreted) -> Vec<f64> {
    let phase = model.info().phase("free").unwrap();
    let info = model.info();
    let straps =
        [info.point("limb.strap").unwrap().index(), info.point("frame.strap").unwrap().index()];
    let energy = |y: &[f64]| {
        let (q, qd) = y.split_at(2);
        let points = owned::point_positions(model, q).unwrap();
        let gap = [0, 1].map(|a| points[straps[1]][a] - points[straps[0]][a]);
        let elastic = 0.5 * (2000.0 * gap[0] * gap[0] + 800.0 * gap[1] * gap[1]);
        model.kinetic_energy(q, qd).unwrap() + model.potential_energy(q).unwrap() + elastic
    };
    let mut values = Vec::new();
    let mut rhs = |_t: f64, y: &[f64], dy: &mut [f64]| -> Result<(), std::convert::Infallible> {
        let (q, qd) = y.split_at(2);
        let (qdd, _) = forward(model, phase, q, qd, &[]).unwrap();
        dy[..2].copy_from_slice(qd);
        dy[2..].copy_from_slice(&qdd);
        Ok(())
    };
    rk4(&mut rhs, 0.0, &[-0.2, 0.1, 0.0, 0.0], 1e-4, 20_000, |_, y| values.push(energy(y)))
        .unwrap();
    values
}

#[test]
fn an_undamped_cuff_between_misaligned_bars_conserves_energy_and_a_damped_one_takes_it() {
    let undamped = energies(&coupled(0.0));
    let start = undamped[0];
    let drift = undamped.iter().fold(0.0f64, |m, e| m.max((e - start).abs()));
    assert!(drift < 1e-8 * start.abs().max(1.0), "drift {drift:e} of {start}");
    let damped = energies(&coupled(15.0));
    let lost = damped[0] - damped[damped.len() - 1];
    assert!(lost > 0.01 * start.abs().max(1.0), "the damper took {lost} J of {start}");
    assert!(damped.windows(2).all(|w| w[1] <= w[0] + 1e-9), "a damper only takes energy");
}

/// A device bar (mass m, length 2·c) hanging by two cuffs, one at each end, from a limb bar
/// held level above it: the device is free in the plane (x, y and its angle), so the cuffs
/// alone carry it. By symmetry each carries m·g/2, so at rest each is stretched by
/// m·g/(2·k_y) and the device is level: the cuffs' forces on the limb, as the model reports
/// them, are −m·g/2 each (the device pulls the limb down), and the limb's holding torque about
/// its pin is that of the whole device's weight at the middle.
#[test]
fn a_device_hanging_on_two_cuffs_rests_where_each_carries_half_its_weight() {
    let (m, c, k, g) = (3.0, 0.2, 5000.0, 9.81);
    let text = format!(
        r#"
name: hanging_device
gravity: [0, -g]
parameters:
  g: {{value: {g}, unit: m/s^2}}
coordinates:
  limb: {{kind: angle, measured_from: horizontal, positive: counterclockwise}}
  x: {{kind: length}}
  y: {{kind: length}}
  tilt: {{kind: angle, measured_from: horizontal, positive: counterclockwise}}
bodies:
  limb: {{parent: ground, at: [0, 0], angle: limb, mass: 5, inertia: 0.1, com: [0.3, 0], points: {{near: [0.3, 0], far: [0.7, 0]}}}}
  device: {{parent: ground, at: [x, y], angle: tilt, mass: {m}, inertia: 0.04, com: [0, 0], points: {{near: [-{c}, 0], far: [{c}, 0]}}}}
forces:
  near_cuff: {{between: [limb, device], at: [near, near], kind: bushing, stiffness: [{k}, {k}], damping: [30, 30], frame: device}}
  far_cuff: {{between: [limb, device], at: [far, far], kind: bushing, stiffness: [{k}, {k}], damping: [30, 30], frame: device}}
actuators:
  shoulder: {{between: [ground, limb]}}
phases:
  free: []
"#
    );
    let model =
        Interpreted::new(&exo_model_spec::load_str(&text, "hanging.yaml").unwrap()).unwrap();
    let phase = model.info().phase("free").unwrap();
    let stretch = m * g / (2.0 * k);
    // The limb level, the device level and centred under the cuffs, lower by the stretch.
    let q = [0.0, 0.5, -stretch, 0.0];
    let torque = 5.0 * g * 0.3 + m * g * 0.5;
    let (qdd, _) = forward(&model, phase, &q, &[0.0; 4], &[torque]).unwrap();
    assert!(qdd.iter().all(|a| a.abs() < 1e-12), "at rest: {qdd:?}");
    let mut forces = [0.0; 4];
    model.element_forces(&q, &[0.0; 4], &mut forces).unwrap();
    for (got, want) in forces.iter().zip([0.0, -m * g / 2.0, 0.0, -m * g / 2.0]) {
        assert!((got - want).abs() < 1e-12, "{forces:?}");
    }
    // Stretched less, the device falls; more, it rises.
    let higher = [0.0, 0.5, -0.5 * stretch, 0.0];
    assert!(forward(&model, phase, &higher, &[0.0; 4], &[torque]).unwrap().0[2] < -1.0);
}

/// A bar (mass m, length l, pinned at the origin, angle θ) with a spring from its tip to the
/// ground point (0, h): ℓ = √(l² + h² − 2·l·h·sin θ), ℓ̇ = −l·h·cos θ·θ̇/ℓ, and the spring's
/// pull f = k·(ℓ − ℓ₀) + d·ℓ̇ along the tip-to-anchor line gives the torque f·l·h·cos θ/ℓ
/// about the pin (r × F with r = l·(cos θ, sin θ) and F = f·(−l·cos θ, h − l·sin θ)/ℓ).
fn sprung_bar(damping: f64) -> Interpreted {
    let text = format!(
        r#"
name: sprung_bar
gravity: [0, -g]
parameters:
  g: {{value: {G}, unit: m/s^2}}
  m: {{value: {M}, unit: kg}}
  l: {{value: {L}, unit: m}}
  h: {{value: 0.9, unit: m}}
  k: {{value: 250, unit: N/m}}
  rest: {{value: 0.4, unit: m}}
  d: {{value: {damping}, unit: N*s/m}}
coordinates:
  theta: {{kind: angle, measured_from: horizontal, positive: counterclockwise}}
bodies:
  bar: {{parent: ground, at: [0, 0], angle: theta, mass: m, inertia: m*l^2/12, com: [l/2, 0], points: {{tip: [l, 0]}}}}
forces:
  tether: {{between: [bar, ground], at: [tip, [0, h]], kind: spring, stiffness: k, damping: d, rest_length: rest}}
actuators:
  shoulder: {{between: [ground, bar]}}
phases:
  free: []
"#
    );
    Interpreted::new(&exo_model_spec::load_str(&text, "sprung_bar.yaml").unwrap()).unwrap()
}

/// The spring's torque about the pin and its length, by hand.
fn tether(theta: f64, rate: f64, damping: f64) -> (f64, f64) {
    let (h, k, rest) = (0.9, 250.0, 0.4);
    let length = (L * L + h * h - 2.0 * L * h * theta.sin()).sqrt();
    let stretch_rate = -L * h * theta.cos() * rate / length;
    let pull = k * (length - rest) + damping * stretch_rate;
    (pull * L * h * theta.cos() / length, length)
}

#[test]
fn a_spring_along_the_line_gives_the_hand_derived_torque() {
    let inertia = M * L * L / 3.0;
    for damping in [0.0, 12.0] {
        let model = sprung_bar(damping);
        let phase = model.info().phase("free").unwrap();
        for (theta, rate) in [(0.3f64, 0.0), (-0.7, 1.5), (1.2, -2.0), (2.4, 0.7)] {
            let (spring, _) = tether(theta, rate, damping);
            let want = (spring - M * G * L / 2.0 * theta.cos()) / inertia;
            let got = forward(&model, phase, &[theta], &[rate], &[0.0]).unwrap().0[0];
            assert!(
                (got - want).abs() < 1e-11 * want.abs().max(1.0),
                "{theta}: {got} against {want}"
            );
            // The spring's force on the bar, by hand along the tip-to-anchor line.
            let (_, length) = tether(theta, rate, damping);
            let pull = 250.0 * (length - 0.4) + damping * (-L * 0.9 * theta.cos() * rate / length);
            let direction = [-L * theta.cos() / length, (0.9 - L * theta.sin()) / length];
            let mut force = [0.0; 2];
            model.element_forces(&[theta], &[rate], &mut force).unwrap();
            for axis in 0..2 {
                assert!((force[axis] - pull * direction[axis]).abs() < 1e-11 * pull.abs().max(1.0));
            }
        }
    }
}

#[test]
fn an_undamped_spring_conserves_energy_with_its_elastic_energy() {
    let model = sprung_bar(0.0);
    let phase = model.info().phase("free").unwrap();
    let energy = |y: &[f64]| {
        let (_, length) = tether(y[0], y[1], 0.0);
        let elastic = 0.5 * 250.0 * (length - 0.4).powi(2);
        model.kinetic_energy(&y[..1], &y[1..]).unwrap()
            + model.potential_energy(&y[..1]).unwrap()
            + elastic
    };
    let mut values = Vec::new();
    let mut rhs = |_t: f64, y: &[f64], dy: &mut [f64]| -> Result<(), std::convert::Infallible> {
        let (qdd, _) = forward(&model, phase, &y[..1], &y[1..], &[0.0]).unwrap();
        dy[0] = y[1];
        dy[1] = qdd[0];
        Ok(())
    };
    rk4(&mut rhs, 0.0, &[0.2, 0.0], 1e-4, 20_000, |_, y| values.push(energy(y))).unwrap();
    let drift = values.iter().fold(0.0f64, |m, e| m.max((e - values[0]).abs()));
    assert!(drift < 1e-8 * values[0].abs().max(1.0), "drift {drift:e} of {}", values[0]);
}

#[test]
fn the_springs_exact_derivatives_match_differences_through_its_length() {
    // The torque the shoulder needs for a motion, and its derivatives by θ, θ̇, θ̈ and every
    // parameter (h and the rest length move the length's square root), against Richardson
    // differences of the same solve.
    use exo_runtime::derivatives::load_derivatives;
    use exo_runtime::inverse_dynamics::loads;
    use exo_test_support::differences::{relative_error, richardson};
    let model = sprung_bar(12.0);
    let phase = model.info().phase("free").unwrap();
    let info = model.info().clone();
    let given: Vec<_> =
        info.given_parameter_names().iter().map(|name| info.parameter(name).unwrap()).collect();
    for state in [[0.3, 0.8, -1.2], [1.9, -1.1, 2.5]] {
        let ours =
            load_derivatives(&model, phase, [&state[..1], &state[1..2], &state[2..]]).unwrap();
        let row = ours.torque(0);
        let torque = |d: &dyn Model, s: [f64; 3]| {
            loads(d, phase, &s[..1], &s[1..2], &s[2..]).ok().map(|l| l.torques)
        };
        for j in 0..3 {
            let by_difference = richardson(1e-3, 3, |h| {
                let mut moved = state;
                moved[j] += h;
                torque(&model, moved)
            })
            .unwrap();
            assert!(relative_error(&row[j..j + 1], &by_difference) < 1e-9, "column {j}");
        }
        for (k, &parameter) in given.iter().enumerate() {
            let value = model.parameter(parameter).unwrap();
            let by_difference = richardson(1e-3 * value.abs().max(0.1), 3, |h| {
                let mut moved = model.clone_box();
                moved.set_parameter(parameter, value + h).ok()?;
                torque(moved.as_ref(), state)
            })
            .unwrap();
            let name = info.given_parameter_names()[k];
            assert!(relative_error(&row[3 + k..4 + k], &by_difference) < 1e-9, "{name}");
        }
    }
}
