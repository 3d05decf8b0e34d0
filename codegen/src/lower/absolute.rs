//! The free-mechanism functions of a model in relative angles, evaluated in absolute angles.
//!
//! For such a model ([`AbsoluteAngles`]) the mass matrix, biases and energies of the same
//! mechanism are built in p = A·q (each angle coordinate's place taken by its body's
//! absolute angle). The model's own mass matrix, biases and `mass_matrix_and_bias` have the
//! absolute-angle expressions in their own body, with the state mapped to p first and the
//! result mapped back by `let`s on the entries ([`super::coordinate_map`]); the energies call
//! the absolute-angle ones. A is a forest of steps θ_j = θ_parent ± q_j, so each map costs
//! one addition per step (per entry of the lower triangle for the matrix): O(n) for vectors
//! and O(n²) for M, against entries of O(n²) terms each in the relative form. Where the model
//! has M_q from composite bodies ([`crate::mechanics::composite`]), the mass matrix and
//! `mass_matrix_and_bias` take their matrix from it instead (their bias is still mapped),
//! if it costs at most [`COMPOSITE_ALLOWANCE`] times the operations of M_p and the map.

use super::coordinate_map::CoordinateMap;
use super::error::EmitError;
use super::function::{Context, Function};
use super::names::checked;
use crate::ir::{ABSOLUTE_MODULE as MODULE, AbsoluteIr, Body, FunctionIr, Functions, Shape};
use crate::mechanics::absolute_angles::AbsoluteAngles;
use crate::symbolic::{Expr, SymbolId};
use exo_interface::Function as Key;

/// How many times the operations of M_p and its map the composite bodies' form may cost and
/// still be taken: its entries go straight into the outputs, which the compiler vectorizes,
/// where the map's sums of M_p's entries stay in single numbers. Measured on the relative
/// chains (their functions in a crate of their own, best of 60 batches of 500 calls, six
/// rounds): 8 links, 2 % more operations, 94 against 102 ns; 4 links, 22 % more, 39 against
/// 39 ns.
const COMPOSITE_ALLOWANCE: f64 = 1.05;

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
    let mut inner = Context::new(absolute.lowering_symbols(), coefficients);
    let functions = functions(&mut inner)?;
    let map = CoordinateMap { steps: &absolute.steps, maps_matrix: true };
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
            continue;
        }
        let back = match function.shape {
            Shape::Matrix(..) => "M_q = Aᵀ·M_p·A, on the lower triangle",
            Shape::System { .. } => "M_q = Aᵀ·M_p·A, on the lower triangle, and h_q = Aᵀ·h_p",
            Shape::Jacobians { .. } => "X_q = Aᵀ·X_p·A for each matrix",
            Shape::Forces { .. } => "x_q = Aᵀ·x_p for each column",
            _ => "h_q = Aᵀ·h_p",
        };
        let mapped = Function { doc: wrapper_doc(function, name, back), ..function.clone() };
        // The mass matrix from composite bodies, where the model has it and it costs fewer
        // operations than M_p and the map.
        let composite = absolute
            .composite
            .as_ref()
            .filter(|_| matches!(key, Key::MassMatrix | Key::MassMatrixAndBias));
        let by_bodies_steps: Vec<(SymbolId, Expr)>;
        let by_bodies: Function<'_>;
        let in_q = CoordinateMap { maps_matrix: false, ..map };
        let (chosen, chosen_map) = match composite {
            Some(composite) => {
                by_bodies_steps = function.steps.iter().chain(&composite.steps).cloned().collect();
                let n = composite.mass_matrix.len();
                let outputs = composite
                    .mass_matrix
                    .iter()
                    .flatten()
                    .chain(function.outputs[n * n..].iter().copied())
                    .collect();
                let back = match function.shape {
                    Shape::System { .. } => {
                        "M_q from composite bodies, and h_q = Aᵀ·h_p with the arguments \
                         mapped to p first"
                    }
                    _ => "M_q from composite bodies, with the arguments mapped to p first",
                };
                by_bodies = Function {
                    doc: composite_doc(function, back),
                    outputs,
                    steps: &by_bodies_steps,
                    ..function.clone()
                };
                let by_map_flops = inner.trial(&mapped, Some(map))?.flops() as f64;
                let by_bodies_flops = inner.trial(&by_bodies, Some(in_q))?.flops() as f64;
                if by_bodies_flops <= COMPOSITE_ALLOWANCE * by_map_flops {
                    (&by_bodies, in_q)
                } else {
                    (&mapped, map)
                }
            }
            None => (&mapped, map),
        };
        wrappers.push(*key, inner.function_mapped(chosen, Some(chosen_map))?);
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

/// A wrapper's doc: the function's, and how its body is the inner function's mapped (`back`).
fn wrapper_doc(function: &Function<'_>, name: &str, back: &str) -> Vec<String> {
    let mut doc = function.doc.clone();
    doc.push(String::new());
    doc.push(format!(
        "The expressions of [`{MODULE}::{name}`] in the same body, with the arguments mapped \
         to p first and the result mapped back ({back})."
    ));
    doc
}

/// The doc of a wrapper whose mass matrix is from composite bodies (`how`).
fn composite_doc(function: &Function<'_>, how: &str) -> Vec<String> {
    let mut doc = function.doc.clone();
    doc.push(String::new());
    doc.push(format!(
        "Computed in the model's coordinates ({how}): `pivot_…` are the joints' pivots \
         relative to the root's, `moment_…` and `inertia_…` the first moment and the inertia \
         about its pivot of everything each joint turns, and an entry of M off the diagonal \
         is `coupling_…` minus the deeper joint's moment dotted with the other's pivot."
    ));
    doc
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
