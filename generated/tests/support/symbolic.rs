//! Generated functions against the derivation's expressions: random states, and the check
//! that a function's entries (through the runtime interface, row by row) are the values of
//! the expressions it was generated from.

#![allow(dead_code)]

use exo_codegen::mechanics::lower::ModelSymbols;
use exo_codegen::symbolic::{Expr, SymbolId};
use exo_interface::{Function, Model};
use exo_model_spec::{Model as ModelFile, ParameterValues};

/// The entries of `function` at (q, q̇, q̈ = 0), row by row.
pub fn entries(
    model: &dyn Model,
    function: Function,
    q: &[f64],
    qd: &[f64],
    count: usize,
) -> Vec<f64> {
    let mut values = vec![f64::NAN; count];
    let qdd = vec![0.0; q.len()];
    model.evaluate_into(function, [q, qd, &qdd], &mut values).expect("the function's output");
    values
}

/// Each function of `calls` gives, at every state, the values of its expressions (with the
/// model file's parameters), to 1e-12 of the largest term.
pub fn assert_functions_are(
    model: &dyn Model,
    file: &ModelFile,
    s: &ModelSymbols,
    calls: &[(Function, Vec<&Expr>)],
    states: &[[Vec<f64>; 2]],
) {
    for [q, qd] in states {
        let values = symbol_values(file, s, q, qd);
        let value = |id: SymbolId| values[id.index()];
        for (function, exprs) in calls {
            let got = entries(model, *function, q, qd, exprs.len());
            assert_values_are(&format!("{function:?}"), &got, exprs, &value);
        }
    }
}

/// The value of every symbol of the derivation: the model file's parameter values, q and q̇.
pub fn symbol_values(file: &ModelFile, s: &ModelSymbols, q: &[f64], qd: &[f64]) -> Vec<f64> {
    let parameters = ParameterValues::new(file, &[]).expect("parameter values");
    let mut values = vec![0.0; s.symbols.len()];
    for (&id, value) in s.parameters.iter().zip(parameters.as_slice()) {
        values[id.index()] = *value;
    }
    for (i, (&coordinate, &rate)) in s.coordinates.iter().zip(&s.velocities).enumerate() {
        values[coordinate.index()] = q[i];
        values[rate.index()] = qd[i];
    }
    // A spring's ℓ², ℓ and 1/ℓ follow from the state, as the generated code binds them.
    for length in &s.lengths {
        let squared = length.squared_value().eval(|id: SymbolId| values[id.index()]);
        values[length.squared.index()] = squared;
        values[length.length.index()] = squared.sqrt();
        values[length.inverse.index()] = 1.0 / squared.sqrt();
    }
    values
}

/// `got` holds the values of `exprs` at `value`, to 1e-12 of the largest term.
pub fn assert_values_are(
    what: &str,
    got: &[f64],
    exprs: &[&Expr],
    value: &impl Fn(SymbolId) -> f64,
) {
    assert_eq!(got.len(), exprs.len(), "{what}");
    let scale: f64 = exprs
        .iter()
        .map(|e| {
            let terms = e.terms().iter();
            terms.map(|t| (t.coefficient().to_f64() * t.monomial().eval(value)).abs()).sum()
        })
        .fold(0.0, f64::max);
    for (index, (got, e)) in got.iter().zip(exprs).enumerate() {
        let want = e.eval(value);
        assert!((got - want).abs() <= 1e-12 * scale, "{what}[{index}]: {got} vs {want}");
    }
}
