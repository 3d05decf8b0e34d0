//! The two faster forms of the generated dynamics, compiled (`exo_generated::fixtures`) and
//! evaluated against the Lagrange equations in the model's own coordinates: an 8-link chain
//! in absolute angles (bias as a Newton–Euler sweep) and the same chain in relative angles
//! (everything evaluated in absolute angles and mapped back by p = A·q inside each function,
//! plus the sweep, but the mass matrix, which comes from composite bodies in q; and the
//! absolute-angle functions mapped by the module's public maps).

use exo_codegen::emit::emit_model;
use exo_codegen::mechanics::derive;
use exo_codegen::symbolic::{Expr, SymbolId};
use exo_generated::fixtures::chain8_relative::absolute_angles;
use exo_interface::{Function, Model};
use exo_model_spec::Model as ModelFile;
use exo_model_spec::chain::{AngleStyle, chain_model};

#[path = "support/symbolic.rs"]
mod symbolic;

fn chain(style: AngleStyle) -> (ModelFile, exo_codegen::mechanics::Derivation, String) {
    let text = chain_model(8, style);
    let model = exo_model_spec::load_str(&text, "chain.yaml").expect("the chain loads");
    let derivation = derive(&model).expect("the chain derives");
    let source = emit_model(&model, &derivation, "chain.yaml", &text).expect("the chain emits");
    (model, derivation, source)
}

fn assert_chain_agrees_with_lagrange(
    style: AngleStyle,
    compiled: &dyn Model,
    expected_in_source: &[&str],
) {
    let (model, derivation, source) = chain(style);
    for expected in expected_in_source {
        assert!(source.contains(expected), "the source has `{expected}`");
    }
    let form = derivation.in_coordinates().expect("in coordinates");
    let free = &form.free;
    let bias = free.bias();
    let mass_matrix: Vec<&Expr> = free.mass_matrix.iter().flatten().collect();
    let calls = vec![
        (Function::MassMatrix, mass_matrix.clone()),
        (Function::VelocityBias, free.velocity_bias.iter().collect()),
        (Function::GravityBias, free.gravity_bias.iter().collect()),
        (Function::Bias, bias.iter().collect()),
        (Function::MassMatrixAndBias, mass_matrix.iter().copied().chain(&bias).collect()),
        (Function::KineticEnergy, vec![&form.kinetic_energy]),
        (Function::PotentialEnergy, vec![&form.potential_energy]),
    ];
    let states = exo_test_support::random::states(model.coordinates.len(), 10, 0xc4a1_2f0e);
    symbolic::assert_functions_are(compiled, &model, &derivation.symbols, &calls, &states);
}

#[test]
fn absolute_angle_chain_with_a_newton_euler_bias_agrees_with_lagrange() {
    let compiled = exo_generated::fixtures::chain8_absolute::Model::default();
    assert_chain_agrees_with_lagrange(AngleStyle::Absolute, &compiled, &["let joint_link1_x"]);
}

#[test]
fn relative_angle_chain_evaluated_in_absolute_angles_agrees_with_lagrange() {
    let compiled = exo_generated::fixtures::chain8_relative::Model::default();
    assert_chain_agrees_with_lagrange(
        AngleStyle::Relative,
        &compiled,
        &["] = absolute_angles::angles(", "let coupling_link3 =", "let joint_link1_x"],
    );
}

/// The absolute-angle functions mapped by the module's public maps give the same M and h as
/// the functions that map inside themselves, and as the Lagrange equations.
#[test]
fn absolute_angle_functions_mapped_by_the_public_maps_agree_with_lagrange() {
    let (model, derivation, _) = chain(AngleStyle::Relative);
    let s = &derivation.symbols;
    let p = exo_generated::fixtures::chain8_relative::Params::default();
    let bias = derivation.in_coordinates().expect("in coordinates").free.bias();
    for [q, qd] in exo_test_support::random::states(model.coordinates.len(), 10, 0x0a55_1e55) {
        let (q, qd): ([f64; 10], [f64; 10]) =
            (q.try_into().expect("10 coordinates"), qd.try_into().expect("10 rates"));
        let mut mass = absolute_angles::mass_matrix(&p, &absolute_angles::angles(&q));
        absolute_angles::matrix_to_coordinates(&mut mass);
        let (a, ad) = (absolute_angles::angles(&q), absolute_angles::angles(&qd));
        let mut h = absolute_angles::bias(&p, &a, &ad);
        absolute_angles::forces_to_coordinates(&mut h);
        let values = symbolic::symbol_values(&model, s, &q, &qd);
        let value = |id: SymbolId| values[id.index()];
        let free = &derivation.in_coordinates().expect("in coordinates").free;
        let mass_exprs: Vec<&Expr> = free.mass_matrix.iter().flatten().collect();
        symbolic::assert_values_are("mapped M", mass.as_flattened(), &mass_exprs, &value);
        symbolic::assert_values_are("mapped h", &h, &bias.iter().collect::<Vec<_>>(), &value);
    }
}

/// The bug this pins: a long chain in joint angles was derived in its own coordinates first,
/// O(n⁵) terms (60 links ran for minutes and aborted at 5.3 GB), although only its
/// absolute-angle form is evaluated. Now that form alone is derived, and the interpreted
/// 40-link joint-angle chain gives the absolute chain's equations (derived separately, in
/// its own coordinates) mapped by p = A·q: M_q = Aᵀ·M_p·A and h_q = Aᵀ·h_p.
#[test]
fn a_long_joint_angle_chain_is_evaluated_through_the_absolute_chain() {
    use exo_codegen::interpret::Interpreted;
    use nalgebra::{DMatrix, DVector};
    let links = 40;
    let load =
        |style| exo_model_spec::load_str(&chain_model(links, style), "chain").expect("loads");
    let relative = Interpreted::new(&load(AngleStyle::Relative)).expect("interprets");
    let absolute = Interpreted::new(&load(AngleStyle::Absolute)).expect("interprets");
    let n = links + 2;
    // p = A·q: x and y as they are, each absolute angle the sum of the joint angles up to it.
    let map = DMatrix::from_fn(n, n, |row, column| {
        let angle_sum = row >= 2 && column >= 2 && column <= row;
        if row == column || angle_sum { 1.0 } else { 0.0 }
    });
    for [q, qd] in exo_test_support::random::states(n, 3, 0x104e_c4a1) {
        let (p, pd) = (&map * DVector::from_vec(q.clone()), &map * DVector::from_vec(qd.clone()));
        let (mut mass_q, mut bias_q) = (vec![0.0; n * n], vec![0.0; n]);
        relative.mass_matrix_and_bias(&q, &qd, &mut mass_q, &mut bias_q).expect("evaluates");
        let (mut mass_p, mut bias_p) = (vec![0.0; n * n], vec![0.0; n]);
        absolute
            .mass_matrix_and_bias(p.as_slice(), pd.as_slice(), &mut mass_p, &mut bias_p)
            .expect("evaluates");
        let (mass_p, bias_p) =
            (DMatrix::from_row_slice(n, n, &mass_p), DVector::from_column_slice(&bias_p));
        let (mass_q, bias_q) =
            (DMatrix::from_row_slice(n, n, &mass_q), DVector::from_column_slice(&bias_q));
        let mapped_mass = map.transpose() * &mass_p * &map;
        let mapped_bias = map.transpose() * &bias_p;
        let scale = mass_p.amax().max(bias_p.amax());
        assert!((mass_q - mapped_mass).amax() < 1e-12 * scale, "M_q = Aᵀ·M_p·A");
        assert!((bias_q - mapped_bias).amax() < 1e-12 * scale, "h_q = Aᵀ·h_p");
    }
}
