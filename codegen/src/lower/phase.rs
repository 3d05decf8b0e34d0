//! One phase's functions: the constraint Jacobian and J̇·q̇, the spring forces, the mixed
//! inverse-dynamics system and, where the contacts hold coordinates, the closed-form
//! reactions and torques, with the names behind their indices; and, lowered after every
//! other function, their derivatives.

use exo_interface::PhaseFunction as Key;
use exo_model_spec::model::Phase;
use exo_model_spec::names::phase_problem;

use super::error::EmitError;
use super::function::{Context, Function};
use super::names::{checked, checked_by};
use super::params::sentence;
use crate::ir::{Array, ClosedFormIr, Functions, PhaseIr, Shape};
use crate::mechanics::DerivedPhase;
use crate::mechanics::derivatives::{StateColumns, derivative_rows};
use crate::mechanics::reactions::ClosedForm;
use crate::symbolic::{Expr, SymbolId};

/// The functions of `phase`, whose active contacts are called `contacts`.
pub(crate) fn phase_ir(
    context: &mut Context<'_>,
    phase: &Phase,
    contacts: &[&str],
    derived: &DerivedPhase,
    actuators: usize,
) -> Result<PhaseIr, EmitError> {
    checked(&phase.name, "the phase")?;
    // The loader refuses these names; the module must not be built with one regardless.
    checked_by(&phase.name, "the phase", phase_problem)?;
    let n = context.n;
    let equations = &derived.equations;
    let m = equations.constraints.len();
    let name_of = |id: SymbolId| context.symbols.symbols.name(id).unwrap_or("?").to_string();
    let constraints: Vec<String> = equations.constraints.iter().map(|c| c.name.clone()).collect();
    let reactions: Vec<String> = equations.reactions().into_iter().map(name_of).collect();
    let springs: Vec<String> = equations.springs.iter().map(|s| name_of(s.symbol)).collect();
    let columns: Vec<String> = derived.mixed.columns.iter().map(|(_, id)| name_of(*id)).collect();
    let path = |name: &str| format!("{}::{name}", phase.name);

    let jacobian: Vec<&Expr> = equations.constraints.iter().flat_map(|c| &c.jacobian).collect();
    let bias: Vec<&Expr> = equations.constraints.iter().map(|c| &c.bias).collect();
    let system: Vec<&Expr> =
        derived.mixed.matrix.iter().flatten().chain(&derived.mixed.rhs).collect();
    let specifications = [
        (
            Key::ConstraintJacobian,
            Function {
                path: path(Key::ConstraintJacobian.name()),
                doc: vec!["The constraint Jacobian J(q): one row per constraint, ∂φ/∂q.".into()],
                arrays: &[Array::Q],
                shape: Shape::Matrix(m, n),
                outputs: jacobian,
                steps: &[],
            },
        ),
        (
            Key::ConstraintBias,
            Function {
                path: path(Key::ConstraintBias.name()),
                doc: vec![
                    "J̇·q̇, one entry per constraint: J·q̈ + J̇·q̇ = 0 holds the contacts.".into(),
                ],
                arrays: &[Array::Q, Array::Qd],
                shape: Shape::Vector(m),
                outputs: bias,
                steps: &[],
            },
        ),
        (
            Key::SpringForces,
            Function {
                path: path(Key::SpringForces.name()),
                doc: vec![if equations.force_elements.is_empty() {
                    "The generalized forces of the springs active in this phase.".into()
                } else {
                    format!(
                        "The generalized forces of the springs active in this phase and of the force elements ({}).",
                        equations.force_elements.join(", ")
                    )
                }],
                arrays: &[Array::Q, Array::Qd],
                shape: Shape::Vector(n),
                outputs: equations.spring_forces.iter().collect(),
                steps: &[],
            },
        ),
        (
            Key::MixedSystem,
            Function {
                path: path(Key::MixedSystem.name()),
                doc: vec![
                    "The mixed inverse-dynamics system A·x = b with x the phase's `columns` in \
                 [`INFO`](super::INFO) (all q̈, all \
                 torques, all reactions): rows 0..N are M·q̈ − B·u − Jᵀ·λ = −h + Q_springs, \
                 the remaining rows J·q̈ = −J̇·q̇. Move the columns of known quantities to \
                 the right-hand side and solve for the rest."
                        .into(),
                ],
                arrays: &[Array::Q, Array::Qd],
                shape: Shape::System { rows: n + m, columns: n + actuators + m },
                outputs: system,
                steps: &[],
            },
        ),
    ];
    let mut functions = Functions::default();
    for (key, function) in &specifications {
        functions.push(*key, context.function(function)?);
    }
    let mut doc = vec![match phase.doc.as_deref() {
        Some(text) => format!("Phase `{}`: {}", phase.name, sentence(text)),
        None => format!("Phase `{}`.", phase.name),
    }];
    doc.push(String::new());
    doc.push(if contacts.is_empty() {
        "No contacts are active.".to_string()
    } else {
        format!("Active contacts: {}.", contacts.join(", "))
    });
    let closed_form = match &derived.closed_form {
        Ok(closed) => {
            let held: Vec<String> = closed
                .fixed
                .iter()
                .map(|(q, value)| {
                    let name = context.symbols.symbols.name(*q).unwrap_or("?");
                    format!("`{name}` = {}", value.to_text(&context.symbols.symbols))
                })
                .collect();
            doc.push(String::new());
            doc.push(format!(
                "The contacts hold {}; the other coordinates are free (`closed_form` of the \
                 phase in [`INFO`]).",
                held.join(", ")
            ));
            Some(closed_form_ir(context, &phase.name, closed, actuators, &mut functions)?)
        }
        Err(why) => {
            doc.push(String::new());
            doc.push(format!("No closed-form reactions: {why}."));
            None
        }
    };
    Ok(PhaseIr {
        name: phase.name.clone(),
        doc,
        constraints,
        reactions,
        springs,
        columns,
        functions,
        closed_form,
    })
}

/// The closed form of a phase; its `reactions` and `torques` go into `functions`.
fn closed_form_ir(
    context: &mut Context<'_>,
    phase: &str,
    closed: &ClosedForm,
    actuators: usize,
    functions: &mut Functions<Key>,
) -> Result<ClosedFormIr, EmitError> {
    let reactions: Vec<&Expr> = closed.reactions.iter().map(|(_, e)| e).collect();
    let torques: Vec<&Expr> = closed.torques.iter().map(|(_, e)| e).collect();
    let reactions = context.function(&Function {
        path: format!("{phase}::{}", Key::Reactions.name()),
        doc: vec![
            "The reactions (in the order of the phase's `reactions` in [`INFO`](super::INFO)) that make the contacts hold \
             while the free coordinates move with the given rates and accelerations; the \
             held coordinates' entries of q, q̇, q̈ are not read."
                .into(),
        ],
        arrays: &[Array::Q, Array::Qd, Array::Qdd],
        shape: Shape::Vector(closed.reactions.len()),
        outputs: reactions,
        steps: &[],
    })?;
    let torques = context.function(&Function {
        path: format!("{phase}::{}", Key::Torques.name()),
        doc: vec![
            "The actuator torques that produce the given motion of the free coordinates \
             (held coordinates as for [`reactions`])."
                .into(),
        ],
        arrays: &[Array::Q, Array::Qd, Array::Qdd],
        shape: Shape::Vector(actuators),
        outputs: torques,
        steps: &[],
    })?;
    functions.push(Key::Reactions, reactions);
    functions.push(Key::Torques, torques);
    Ok(ClosedFormIr { free: closed.free.clone() })
}

/// The phase's derivative functions, added to `ir`: those of J, J̇·q̇ and the spring forces,
/// and of the closed form where it has one, by the state and the given parameters `given`.
pub(crate) fn phase_derivatives(
    context: &mut Context<'_>,
    ir: &mut PhaseIr,
    derived: &DerivedPhase,
    given: &[SymbolId],
) -> Result<(), EmitError> {
    let (n, symbols) = (context.n, context.symbols);
    let equations = &derived.equations;
    let m = equations.constraints.len();
    let differentiated: Vec<&Expr> = equations
        .constraints
        .iter()
        .flat_map(|c| &c.jacobian)
        .chain(equations.constraints.iter().map(|c| &c.bias))
        .chain(&equations.spring_forces)
        .collect();
    let rows = derivative_rows(symbols, given, StateColumns::PositionsAndRates, &differentiated);
    let key = Key::ConstraintAndSpringDerivatives;
    let function = context.function(&Function {
        path: format!("{}::{}", ir.name, key.name()),
        doc: vec![
            "The derivatives of J (rows 0..m·N, entry (r, i) at row r·N + i), of J̇·q̇ (the \
             next m rows) and of the spring forces (the last N rows): columns ∂/∂q, ∂/∂q̇ \
             and d/dp of each given parameter (in the order of \
             `INFO.given_parameter_names()`)."
                .into(),
        ],
        arrays: &[Array::Q, Array::Qd],
        shape: Shape::Matrix(m * n + m + n, 2 * n + given.len()),
        outputs: rows.iter().collect(),
        steps: &[],
    })?;
    ir.functions.push(key, function);
    if let Ok(closed) = &derived.closed_form {
        let loads: Vec<&Expr> =
            closed.reactions.iter().chain(&closed.torques).map(|(_, e)| e).collect();
        let rows = derivative_rows(symbols, given, StateColumns::WholeState, &loads);
        let key = Key::ClosedFormDerivatives;
        let function = context.function(&Function {
            path: format!("{}::{}", ir.name, key.name()),
            doc: vec![
                "The derivatives of [`reactions`] (a row each) and then [`torques`]: columns \
                 ∂/∂q, ∂/∂q̇, ∂/∂q̈ and d/dp of each given parameter; the held coordinates' \
                 columns are zero, as the closed form does not read them."
                    .into(),
            ],
            arrays: &[Array::Q, Array::Qd, Array::Qdd],
            shape: Shape::Matrix(loads.len(), 3 * n + given.len()),
            outputs: rows.iter().collect(),
            steps: &[],
        })?;
        ir.functions.push(key, function);
    }
    Ok(())
}
