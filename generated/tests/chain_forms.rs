//! The two faster forms of the generated dynamics, compiled and evaluated against the
//! Lagrange equations in the model's own coordinates: an 8-link chain in absolute angles
//! (bias as a Newton–Euler sweep) and the same chain in relative angles (everything
//! evaluated in absolute angles and mapped back by p = A·q, plus the sweep). The chains are
//! not part of the `generated` crate by default, so the test compiles them on their own.

use codegen::emit::emit_model;
use codegen::mechanics::derive;
use codegen::symbolic::Expr;
use model_spec::chain::{AngleStyle, chain_model};

#[path = "support/compiled.rs"]
mod compiled;

const CALLS: [&str; 7] = [
    "mass_matrix(&p, &q)",
    "velocity_bias(&p, &q, &qd)",
    "gravity_bias(&p, &q)",
    "bias(&p, &q, &qd)",
    "mass_matrix_and_bias(&p, &q, &qd)",
    "kinetic_energy(&p, &q, &qd)",
    "potential_energy(&p, &q)",
];

fn assert_chain_agrees_with_lagrange(style: AngleStyle, expected_in_source: &[&str]) {
    let text = chain_model(8, style);
    let model = model_spec::load_str(&text, "chain.yaml").expect("the chain loads");
    let derivation = derive(&model).expect("the chain derives");
    let source = emit_model(&model, &derivation, "chain.yaml", &text).expect("the chain emits");
    for expected in expected_in_source {
        assert!(source.contains(expected), "the source has `{expected}`");
    }
    let n = model.coordinates.len();
    let states = compiled::random_states(n, 10, 0xc4a1_2f0e);
    let printed = compiled::run_calls(&model.name, &source, &CALLS, &states);

    let s = &derivation.symbols;
    let free = &derivation.free;
    let bias = free.bias();
    let mass_matrix: Vec<&Expr> = free.mass_matrix.iter().flatten().collect();
    let expected: [Vec<&Expr>; 7] = [
        mass_matrix.clone(),
        free.velocity_bias.iter().collect(),
        free.gravity_bias.iter().collect(),
        bias.iter().collect(),
        mass_matrix.into_iter().chain(&bias).collect(),
        vec![&derivation.kinetic_energy],
        vec![&derivation.potential_energy],
    ];
    compiled::assert_lines_are(&model, s, &printed, &CALLS, &expected, &states);
}

#[test]
fn absolute_angle_chain_with_a_newton_euler_bias_agrees_with_lagrange() {
    assert_chain_agrees_with_lagrange(AngleStyle::Absolute, &["let joint_link1_x"]);
}

#[test]
fn relative_angle_chain_evaluated_in_absolute_angles_agrees_with_lagrange() {
    assert_chain_agrees_with_lagrange(
        AngleStyle::Relative,
        &["absolute_angles::matrix_to_coordinates(&mut m)", "let joint_link1_x"],
    );
}
