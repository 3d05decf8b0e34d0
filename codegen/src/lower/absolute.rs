//! The free-mechanism functions of a model in relative angles, evaluated in absolute angles.
//!
//! For such a model ([`AbsoluteAngles`]) the mass matrix, biases and energies of the same
//! mechanism are built in p = A·q (each angle coordinate's place taken by its body's
//! absolute angle). The model's own mass matrix, biases and `mass_matrix_and_bias` have the
//! absolute-angle expressions in their own body, with the state mapped to p first and the
//! result mapped back by `let`s on the entries ([`super::coordinate_map`]); the energies call
//! the absolute-angle ones. A is a forest of steps θ_j = θ_parent ± q_j, so each map costs
//! one addition per step (per entry of the lower triangle for the matrix): O(n) for vectors
//! and O(n²) for M, against entries of O(n²) terms each in the relative form.

use super::coordinate_map::CoordinateMap;
use super::error::EmitError;
use super::function::{Context, Function};
use super::names::checked;
use crate::ir::{ABSOLUTE_MODULE as MODULE, AbsoluteIr, Body, FunctionIr, Functions, Shape};
use crate::mechanics::absolute_angles::AbsoluteAngles;
use exo_interface::Function as Key;

/// The absolute-angle functions `functions` (of the equations in absolute angles) and their
/// wrappers; operation counts of both go into `context`.
pub(crate) fn absolute_functions<'e>(
    context: &mut Context<'_>,
    absolute: &AbsoluteAngles,
    functions: impl FnOnce(&mut Context<'_>) -> Result<Vec<(Key, Function<'e>)>, EmitError>,
) -> Result<AbsoluteIr, EmitError> {
    for &theta in &absolute.symbols.coordinates {
        let name = absolute.symbols.symbols.name(theta).unwrap_or("?");
        checked(name, "an absolute angle (a body name followed by `_angle`)")?;
    }
    // The absolute-angle functions share the model's coefficient fields.
    let coefficients = std::mem::take(&mut context.coefficients);
    let mut inner = Context::new(&absolute.sweep.symbols, coefficients);
    let functions = functions(&mut inner)?;
    let map = CoordinateMap { steps: &absolute.steps };
    // Additions per mapped vector: one per step with a parent.
    let additions = absolute.steps.iter().filter(|step| step.parent.is_some()).count();
    let mut inner_functions = Functions::default();
    let mut wrappers = Functions::default();
    for (key, function) in &functions {
        let name = key.name();
        let mut doc = function.doc.clone();
        doc.push(String::new());
        doc.push(
            "Here `q` holds the absolute coordinates p (see [`angles`]) and `qd` their rates ṗ."
                .into(),
        );
        let inner_function =
            Function { path: format!("{MODULE}::{name}"), doc, ..function.clone() };
        inner_functions.push(*key, inner.function(&inner_function)?);
        let mut inner_counts = inner.counts.last().map(|(_, counts)| *counts).unwrap_or_default();
        if function.shape == Shape::Scalar {
            inner_counts.additions += additions * function.arrays.len();
            inner.counts.push((function.path.clone(), inner_counts));
            let mut doc = function.doc.clone();
            doc.push(String::new());
            doc.push(format!("Evaluated at the absolute angles p = A·q ([`{MODULE}::{name}`])."));
            wrappers.push(
                *key,
                FunctionIr {
                    doc,
                    arrays: function.arrays,
                    shape: function.shape,
                    body: Body::InAbsoluteAngles,
                },
            );
        } else {
            let mut doc = function.doc.clone();
            doc.push(String::new());
            let back = match function.shape {
                Shape::Matrix(..) => "M_q = Aᵀ·M_p·A, on the lower triangle",
                Shape::System { .. } => "M_q = Aᵀ·M_p·A, on the lower triangle, and h_q = Aᵀ·h_p",
                Shape::Jacobians { .. } => "X_q = Aᵀ·X_p·A for each matrix",
                Shape::Forces { .. } => "x_q = Aᵀ·x_p for each column",
                _ => "h_q = Aᵀ·h_p",
            };
            doc.push(format!(
                "The expressions of [`{MODULE}::{name}`] in the same body, with the arguments \
                 mapped to p first and the result mapped back ({back})."
            ));
            let mapped = Function { doc, ..function.clone() };
            wrappers.push(*key, inner.function_mapped(&mapped, Some(map))?);
        }
    }
    context.coefficients = inner.coefficients;
    context.counts.append(&mut inner.counts);
    Ok(AbsoluteIr {
        steps: absolute.steps.clone(),
        inner: inner_functions,
        wrappers,
        coordinates: coordinate_list(absolute),
    })
}

/// `x`, `link1_angle`, … for the submodule's doc.
fn coordinate_list(absolute: &AbsoluteAngles) -> String {
    let symbols = &absolute.symbols.symbols;
    absolute
        .symbols
        .coordinates
        .iter()
        .map(|&p| format!("`{}`", symbols.name(p).unwrap_or("?")))
        .collect::<Vec<_>>()
        .join(", ")
}
