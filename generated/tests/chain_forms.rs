//! The two faster forms of the generated dynamics, compiled and evaluated against the
//! Lagrange equations in the model's own coordinates: an 8-link chain in absolute angles
//! (bias as a Newton–Euler sweep) and the same chain in relative angles (everything
//! evaluated in absolute angles and mapped back by p = A·q inside each function, plus the
//! sweep; and the absolute-angle functions mapped by the module's public maps). The chains
//! are not part of the `generated` crate by default, so the test compiles them on their own.

use codegen::emit::emit_model;
use codegen::mechanics::derive;
use codegen::symbolic::Expr;
use model_spec::chain::{AngleStyle, chain_model};

#[path = "support/compiled.rs"]
mod compiled;

const CALLS: &[&str] = &[
    "mass_matrix(&p, &q)",
    "velocity_bias(&p, &q, &qd)",
    "gravity_bias(&p, &q)",
    "bias(&p, &q, &qd)",
    "mass_matrix_and_bias(&p, &q, &qd)",
    "kinetic_energy(&p, &q, &qd)",
    "potential_energy(&p, &q)",
];

/// The absolute-angle functions mapped by the module's public maps, for the relative chain:
/// the same M and h as the functions that map inside themselves.
const MAPPED_CALLS: &[&str] = &[
    "{ let mut m = model::absolute_angles::mass_matrix(&p, &model::absolute_angles::angles(&q)); \
     model::absolute_angles::matrix_to_coordinates(&mut m); m }",
    "{ let (a, ad) = (model::absolute_angles::angles(&q), model::absolute_angles::angles(&qd)); \
     let mut v = model::absolute_angles::bias(&p, &a, &ad); \
     model::absolute_angles::forces_to_coordinates(&mut v); v }",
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
    let mut calls = CALLS.to_vec();
    if style == AngleStyle::Relative {
        calls.extend(MAPPED_CALLS);
    }
    let printed = compiled::run_calls(&model.name, &source, &calls, &states);

    let s = &derivation.symbols;
    let free = &derivation.free;
    let bias = free.bias();
    let mass_matrix: Vec<&Expr> = free.mass_matrix.iter().flatten().collect();
    let mut expected: Vec<Vec<&Expr>> = vec![
        mass_matrix.clone(),
        free.velocity_bias.iter().collect(),
        free.gravity_bias.iter().collect(),
        bias.iter().collect(),
        mass_matrix.iter().copied().chain(&bias).collect(),
        vec![&derivation.kinetic_energy],
        vec![&derivation.potential_energy],
    ];
    if style == AngleStyle::Relative {
        expected.extend([mass_matrix, bias.iter().collect()]);
    }
    compiled::assert_lines_are(&model, s, &printed, &calls, &expected, &states);
}

#[test]
fn absolute_angle_chain_with_a_newton_euler_bias_agrees_with_lagrange() {
    assert_chain_agrees_with_lagrange(AngleStyle::Absolute, &["let joint_link1_x"]);
}

#[test]
fn relative_angle_chain_evaluated_in_absolute_angles_agrees_with_lagrange() {
    assert_chain_agrees_with_lagrange(
        AngleStyle::Relative,
        &["let q = &absolute_angles::angles(q);", "let m_2_2 =", "let joint_link1_x"],
    );
}
