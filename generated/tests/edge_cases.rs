//! The emitter on a model made of its special cases (`tests/models/edge_cases.yaml`: trig
//! arguments offset by a parameter and by π/3, a half angle, a damper, a keyword and
//! upper-case names, a derived parameter called `N`): the emitted module compiles with
//! clippy's lints and `-D warnings`, and at a set of random states every function prints what the
//! derivation evaluates to. The model is not part of the `generated` crate, so the test
//! compiles it on its own.

use codegen::emit::emit_model;
use codegen::mechanics::derive;
use codegen::mechanics::kinematics::{vector, velocity};
use codegen::symbolic::Expr;
use model_spec::load_file;
use std::path::Path;

#[path = "support/compiled.rs"]
mod compiled;

const STATES: usize = 25;

/// The functions the program prints, one line each per state, with their arguments.
const CALLS: [&str; 15] = [
    "mass_matrix(&p, &q)",
    "velocity_bias(&p, &q, &qd)",
    "gravity_bias(&p, &q)",
    "bias(&p, &q, &qd)",
    "mass_matrix_and_bias(&p, &q, &qd)",
    "input_map(&p, &q)",
    "kinetic_energy(&p, &q, &qd)",
    "potential_energy(&p, &q)",
    "point_positions(&p, &q)",
    "point_velocities(&p, &q, &qd)",
    "spring_torques(&p, &q, &qd)",
    "held::constraint_jacobian(&p, &q)",
    "held::constraint_bias(&p, &q, &qd)",
    "held::spring_forces(&p, &q, &qd)",
    "held::mixed_system(&p, &q, &qd)",
];

#[test]
fn edge_cases_compile_without_warnings_and_agree_with_the_derivation() {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/models/edge_cases.yaml");
    let model = load_file(&path).expect("the fixture loads");
    let derivation = derive(&model).expect("the fixture derives");
    let source = emit_model(&model, &derivation, "edge_cases.yaml", &model.source.text)
        .expect("the fixture emits");
    // What the special cases must have produced.
    assert!(source.contains("pub r#type: f64"), "a keyword becomes a raw identifier");
    assert!(source.contains("pub k1_0: f64"), "coefficient fields avoid `k_1`");
    assert!(source.contains("#[allow(non_snake_case)]"), "`Phi` needs the allowance");
    assert!(source.contains("(q[2] / 2.0).sin()"), "the half angle is a base angle");

    let n = model.coordinates.len();
    let states = compiled::random_states(n, STATES, 0x0edd_ca5e);
    let printed = compiled::run_calls("edge-cases", &source, &CALLS, &states);

    let s = &derivation.symbols;
    let free = &derivation.free;
    let bias = free.bias();
    let mut positions = Vec::new();
    for (body, motion) in model.bodies.iter().zip(&derivation.bodies) {
        for point in &body.points {
            positions.push(motion.world(&vector(s, &point.position).expect("a point")));
        }
        positions.push(motion.center_of_mass.clone());
    }
    let velocities: Vec<_> =
        positions.iter().map(|p| velocity(p, s).expect("a velocity")).collect();
    let springs: Vec<Expr> =
        model.springs.iter().map(|spring| s.expr(&spring.torque).expect("a law")).collect();
    let held = derivation.phases.iter().find(|p| p.equations.name == "held").expect("held");
    let constraints = &held.equations.constraints;
    let mut system: Vec<&Expr> = held.mixed.matrix.iter().flatten().collect();
    system.extend(&held.mixed.rhs);
    let expected: [Vec<&Expr>; 15] = [
        free.mass_matrix.iter().flatten().collect(),
        free.velocity_bias.iter().collect(),
        free.gravity_bias.iter().collect(),
        bias.iter().collect(),
        free.mass_matrix.iter().flatten().chain(&bias).collect(),
        free.input_map.iter().flatten().collect(),
        vec![&derivation.kinetic_energy],
        vec![&derivation.potential_energy],
        positions.iter().flatten().collect(),
        velocities.iter().flatten().collect(),
        springs.iter().collect(),
        constraints.iter().flat_map(|c| &c.jacobian).collect(),
        constraints.iter().map(|c| &c.bias).collect(),
        held.equations.spring_forces.iter().collect(),
        system,
    ];
    compiled::assert_lines_are(&model, s, &printed, &CALLS, &expected, &states);
}
