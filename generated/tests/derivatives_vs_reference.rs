//! The generated derivatives of the inverse dynamics τ = M(q)·q̈ + h(q, q̇) (∂τ/∂q, ∂τ/∂q̇
//! and dτ/dp for every given parameter) of every model file and both 8-link chains agree
//! with derivatives of the independent numeric reference (`exo_test_support::reference`,
//! which uses no codegen), to 1e-9 of each matrix's largest entry, and τ itself with the
//! reference's equations.
//!
//! The reference's τ is exact to rounding (its body Jacobians are hyper-dual); its
//! derivatives here are central differences extrapolated three times (Richardson,
//! `exo_test_support::differences`), whose error is O(h⁸): about 1e-12 for these smooth functions, well inside the tolerance, while
//! a slip of a sign, a factor or a chain-rule term in the generated code is of order one.

use exo_interface::Model;
use exo_model_spec::chain::{AngleStyle, chain_model};
use exo_model_spec::model::ParameterId;
use exo_model_spec::{ParameterValues, load_file};
use exo_test_support::differences::{relative_error, richardson};
use exo_test_support::random::Random;
use exo_test_support::reference::Reference;
use std::path::Path;

const TOLERANCE: f64 = 1e-9;

/// Column j of a row-by-row matrix with `columns` columns.
fn column(matrix: &[f64], columns: usize, j: usize) -> Vec<f64> {
    matrix.iter().skip(j).step_by(columns).copied().collect()
}

/// [`richardson`] with four levels (error O(step⁸)) of a function that always has a value.
fn derivative(step: f64, f: impl Fn(f64) -> Vec<f64>) -> Vec<f64> {
    richardson(step, 4, |h| Some(f(h))).expect("a value at every step")
}

fn check(name: &str, model: &exo_model_spec::Model, compiled: &dyn Model, states: usize) {
    let info = compiled.info();
    let n = info.coordinates.len();
    let given: Vec<ParameterId> = model
        .parameters
        .iter()
        .enumerate()
        .filter(|(_, p)| {
            matches!(p.definition, exo_model_spec::model::ParameterDefinition::Value(_))
        })
        .map(|(index, _)| ParameterId(index))
        .collect();
    assert_eq!(given.len(), info.given_parameters(), "{name}: the given parameters");
    let file_values = ParameterValues::new(model, &[]).expect("the file's values");
    let reference = Reference::new(model, file_values.clone());
    let mut random = Random::new(0xD1FF ^ n as u64);
    let mut worst = [0.0f64; 4];
    for _ in 0..states {
        let mut draw = || -> Vec<f64> { (0..n).map(|_| random.between(-2.0, 2.0)).collect() };
        let (q, qd, qdd) = (draw(), draw(), draw());
        let state = [q.as_slice(), qd.as_slice(), qdd.as_slice()];
        let mut torques = vec![0.0; n];
        compiled.inverse_dynamics(&q, &qd, &qdd, &mut torques).expect("τ");
        worst[0] = worst[0].max(relative_error(&torques, &reference.equations(&q, &qd, &qdd)));
        let (mut dq, mut dqd) = (vec![0.0; n * n], vec![0.0; n * n]);
        compiled.inverse_dynamics_state_derivatives(state, &mut dq, &mut dqd).expect("∂τ/∂x");
        let moved = |values: &[f64], j: usize, by: f64| -> Vec<f64> {
            let mut moved = values.to_vec();
            moved[j] += by;
            moved
        };
        for j in 0..n {
            let by_q = derivative(0.2, |h| reference.equations(&moved(&q, j, h), &qd, &qdd));
            worst[1] = worst[1].max(relative_error(&column(&dq, n, j), &by_q));
            let by_qd = derivative(0.5, |h| reference.equations(&q, &moved(&qd, j, h), &qdd));
            worst[2] = worst[2].max(relative_error(&column(&dqd, n, j), &by_qd));
        }
        let mut dparams = vec![0.0; n * given.len()];
        compiled.inverse_dynamics_parameter_derivatives(state, &mut dparams).expect("dτ/dp");
        for (k, &parameter) in given.iter().enumerate() {
            let value = file_values.get(parameter);
            let step = 0.05 * value.abs().max(0.1);
            let by_parameter = derivative(step, |h| {
                let values = ParameterValues::new(model, &[(parameter, value + h)])
                    .expect("a nearby value is valid");
                Reference::new(model, values).equations(&q, &qd, &qdd)
            });
            worst[3] =
                worst[3].max(relative_error(&column(&dparams, given.len(), k), &by_parameter));
        }
    }
    println!(
        "{name}: τ {:.1e}, ∂τ/∂q {:.1e}, ∂τ/∂q̇ {:.1e}, dτ/dp {:.1e} (worst of {states} states)",
        worst[0], worst[1], worst[2], worst[3]
    );
    for (what, error) in ["τ", "∂τ/∂q", "∂τ/∂q̇", "dτ/dp"].iter().zip(worst) {
        assert!(error < TOLERANCE, "{name}: {what} differs from the reference by {error:e}");
    }
}

#[test]
fn every_model_files_derivatives_match_the_reference_at_1000_states() {
    let folder = Path::new(env!("CARGO_MANIFEST_DIR")).join("../model-spec/models");
    for compiled in exo_generated::all_models() {
        let name = compiled.info().name.to_string();
        let model = load_file(&folder.join(format!("{name}.yaml"))).expect("the model loads");
        check(&name, &model, compiled.as_ref(), 1000);
    }
}

#[test]
fn the_chains_derivatives_match_the_reference() {
    for style in [AngleStyle::Absolute, AngleStyle::Relative] {
        let name = format!("chain8_{}", style.name());
        let model = exo_model_spec::load_str(&chain_model(8, style), &name).expect("chain");
        let compiled = exo_generated::fixtures::all_models()
            .into_iter()
            .find(|m| m.info().name == name)
            .expect("the chain is a fixture");
        check(&name, &model, compiled.as_ref(), 100);
    }
}
