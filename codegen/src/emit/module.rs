//! A whole generated module: constants, parameter types, the free-mechanism functions, one
//! submodule per phase, and the operation-count table, in that order.

use std::collections::BTreeMap;

use model_spec::Model;
use proc_macro2::{Ident, TokenStream};
use quote::quote;

use super::arith::Counts;
use super::coefficients::Coefficients;
use super::constants::{counts_table, model_constants};
use super::error::EmitError;
use super::function::{Array, Context, Function, Shape};
use super::names::identifier;
use super::params;
use super::phase::phase_module;
use super::points::points;
use crate::mechanics::Derivation;
use crate::symbolic::Expr;

/// The tokens of a module and the operation counts of its functions.
pub(crate) struct Generated {
    pub(crate) tokens: TokenStream,
    pub(crate) counts: Vec<(String, Counts)>,
}

pub(crate) fn generate(model: &Model, derivation: &Derivation) -> Result<Generated, EmitError> {
    identifier(&model.name, "the model name")?;
    let s = &derivation.symbols;
    let fields: Vec<Ident> = model
        .parameters
        .iter()
        .map(|p| identifier(&p.name, "the parameter"))
        .collect::<Result<_, _>>()?;
    let by_symbol: BTreeMap<_, _> =
        s.parameters.iter().copied().zip(fields.iter().cloned()).collect();
    let mut context = Context::new(s, Coefficients::new(by_symbol));
    for coordinate in &model.coordinates {
        // Coordinate names become parts of local names (`s_phi1`).
        identifier(&coordinate.name, "the coordinate")?;
    }

    let free = &derivation.free;
    let (n, na, ns) = (s.coordinates.len(), s.actuators.len(), s.springs.len());
    let bias: Vec<Expr> =
        free.velocity_bias.iter().zip(&free.gravity_bias).map(|(v, g)| v + g).collect();
    let points = points(model, derivation)?;
    let springs: Vec<Expr> = model
        .springs
        .iter()
        .map(|spring| {
            s.expr(&spring.torque).map_err(|d| EmitError::Lowering {
                what: format!("the torque of spring `{}`", spring.name),
                message: d.message,
            })
        })
        .collect::<Result<_, _>>()?;
    let np = points.names.len();
    let functions = [
        Function {
            name: "mass_matrix",
            path: "mass_matrix".into(),
            doc: vec!["The mass matrix M(q), both triangles.".into()],
            arrays: &[Array::Q],
            shape: Shape::Matrix(n, n),
            outputs: free.mass_matrix.iter().flatten().collect(),
        },
        Function {
            name: "velocity_bias",
            path: "velocity_bias".into(),
            doc: vec!["The velocity bias h_v(q, q̇): Coriolis and centrifugal terms.".into()],
            arrays: &[Array::Q, Array::Qd],
            shape: Shape::Vector(n),
            outputs: free.velocity_bias.iter().collect(),
        },
        Function {
            name: "gravity_bias",
            path: "gravity_bias".into(),
            doc: vec!["The gravity bias h_g(q) = ∂V/∂q.".into()],
            arrays: &[Array::Q],
            shape: Shape::Vector(n),
            outputs: free.gravity_bias.iter().collect(),
        },
        Function {
            name: "bias",
            path: "bias".into(),
            doc: vec![
                "h(q, q̇) = h_v + h_g, in one pass: the free equations are \
                 M(q)·q̈ + h(q, q̇) = B·u + Q_springs."
                    .into(),
            ],
            arrays: &[Array::Q, Array::Qd],
            shape: Shape::Vector(n),
            outputs: bias.iter().collect(),
        },
        Function {
            name: "input_map",
            path: "input_map".into(),
            doc: vec![
                "The input map B(q): column k is how the torque of [`ACTUATORS`]`[k]` enters \
                 the equations."
                    .into(),
            ],
            arrays: &[Array::Q],
            shape: Shape::Matrix(n, na),
            outputs: free.input_map.iter().flatten().collect(),
        },
        Function {
            name: "kinetic_energy",
            path: "kinetic_energy".into(),
            doc: vec!["The kinetic energy T(q, q̇).".into()],
            arrays: &[Array::Q, Array::Qd],
            shape: Shape::Scalar,
            outputs: vec![&derivation.kinetic_energy],
        },
        Function {
            name: "potential_energy",
            path: "potential_energy".into(),
            doc: vec!["The potential energy V(q) of gravity.".into()],
            arrays: &[Array::Q],
            shape: Shape::Scalar,
            outputs: vec![&derivation.potential_energy],
        },
        Function {
            name: "point_positions",
            path: "point_positions".into(),
            doc: vec!["The world position [x, y] of each of the [`POINTS`].".into()],
            arrays: &[Array::Q],
            shape: Shape::Matrix(np, 2),
            outputs: points.positions.iter().collect(),
        },
        Function {
            name: "point_velocities",
            path: "point_velocities".into(),
            doc: vec!["The world velocity [ẋ, ẏ] of each of the [`POINTS`].".into()],
            arrays: &[Array::Q, Array::Qd],
            shape: Shape::Matrix(np, 2),
            outputs: points.velocities.iter().collect(),
        },
        Function {
            name: "spring_torques",
            path: "spring_torques".into(),
            doc: vec!["The torque of each of the [`SPRINGS`], by its law.".into()],
            arrays: &[Array::Q, Array::Qd],
            shape: Shape::Vector(ns),
            outputs: springs.iter().collect(),
        },
    ];
    let mut items = Vec::new();
    for function in &functions {
        items.push(context.function(function)?);
    }
    let mut phases = Vec::new();
    for (phase, derived) in model.phases.iter().zip(&derivation.phases) {
        let contacts: Vec<&str> =
            phase.contacts.iter().map(|id| model.contacts[id.0].name.as_str()).collect();
        phases.push(phase_module(&mut context, phase, &contacts, derived, na)?);
    }
    let constants = model_constants(model, &points.names);
    let describe = |expr: &Expr| expr.to_text(&s.symbols);
    let parameters = params::items(model, &s.parameters, &fields, &context.coefficients, describe)?;
    let table = counts_table(&context.counts);
    Ok(Generated {
        tokens: quote! {
            #constants
            #parameters
            #(#items)*
            #(#phases)*
            #table
        },
        counts: context.counts,
    })
}
