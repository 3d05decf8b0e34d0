//! Contacts, loops and phases: for each phase, the constraint functions of its active
//! contacts and of every loop, their Jacobian J(q) and J̇·q̇, the reactions λ (Q = Jᵀλ), the
//! springs that act (and the force elements, which act in every phase), and the linear system
//! of the mixed inverse-dynamics problem.
//!
//! A loop's constraint is its gap φ = p₂ − p₁ (second point minus first, world axes), so its
//! reactions λ, entering as Q = Jᵀλ = (∂p₂/∂q)ᵀλ − (∂p₁/∂q)ᵀλ, are the force the first body
//! exerts on the second at the pin, and the second's on the first is −λ.

use super::forces::ElementForce;
use super::kinematics::{BodyMotion, Point2, at, vector};
use super::lagrange::torque_direction;
use super::lower::ModelSymbols;
use crate::symbolic::{Expr, SymbolId};
use exo_model_spec::Diagnostic;
use exo_model_spec::model::{ContactKind, Model, PhaseId};

/// One scalar constraint of a contact: the contact point's x or y, or a flat foot's angle,
/// held at its value.
#[derive(Debug, Clone)]
pub struct Constraint {
    /// e.g. "floor.x", "floor.y", "floor.angle".
    pub name: String,
    /// The function held constant: φ(q).
    pub function: Expr,
    /// The reaction that holds it (force along x or y, or moment).
    pub reaction: SymbolId,
    /// Row of J: ∂φ/∂q.
    pub jacobian: Vec<Expr>,
    /// J̇·q̇ for this row: φ̈ with q̈ = 0.
    pub bias: Expr,
}

/// A spring acting in a phase, with its law and how it enters the equations.
#[derive(Debug, Clone)]
pub struct SpringForce {
    pub symbol: SymbolId,
    /// τ(q, q̇, parameters).
    pub torque: Expr,
    /// g with Q = g·τ.
    pub direction: Vec<Expr>,
}

/// The equations of one phase.
#[derive(Debug, Clone)]
pub struct PhaseEquations {
    pub phase: PhaseId,
    pub name: String,
    pub constraints: Vec<Constraint>,
    pub springs: Vec<SpringForce>,
    /// The force elements, which act in every phase (their names).
    pub force_elements: Vec<String>,
    /// Σ g_k·τ_k over the active springs, plus the force elements' Q: the known generalized
    /// forces.
    pub spring_forces: Vec<Expr>,
}

impl PhaseEquations {
    pub fn reactions(&self) -> Vec<SymbolId> {
        self.constraints.iter().map(|c| c.reaction).collect()
    }
}

/// Every phase's equations; `elements` are the force elements' forces and `loop_gaps` every
/// loop's gap, derived once for all phases.
pub fn phase_equations(
    model: &Model,
    s: &ModelSymbols,
    motions: &[BodyMotion],
    (elements, loop_gaps): (&[ElementForce], &[Point2]),
) -> Result<Vec<PhaseEquations>, Diagnostic> {
    let springs = model
        .springs
        .iter()
        .zip(&s.springs)
        .map(|(spring, &symbol)| {
            Ok(SpringForce {
                symbol,
                torque: s.expr(&spring.torque)?,
                direction: torque_direction(&spring.between, s, motions),
            })
        })
        .collect::<Result<Vec<_>, Diagnostic>>()?;
    let n = s.coordinates.len();
    let mut phases = Vec::with_capacity(model.phases.len());
    for (index, phase) in model.phases.iter().enumerate() {
        // (name, φ, reaction, where in the file) of every scalar constraint, in row order.
        let mut closing = Vec::new();
        for contact_id in &phase.contacts {
            let contact = &model.contacts[contact_id.0];
            let motion = &motions[contact.body.0];
            let point: Point2 = motion.world(&vector(s, &contact.point)?);
            let reactions = &s.reactions[contact_id.0];
            let mut functions = vec![
                (format!("{}.x", contact.name), point[0].clone(), reactions[0], contact.span),
                (format!("{}.y", contact.name), point[1].clone(), reactions[1], contact.span),
            ];
            if let ContactKind::Flat { .. } = contact.kind {
                let angle: Expr = s
                    .coordinates
                    .iter()
                    .map(|&q| Expr::constant(motion.angle.coefficient_of(q)) * Expr::symbol(q))
                    .sum();
                functions.push((
                    format!("{}.angle", contact.name),
                    angle,
                    reactions[2],
                    contact.span,
                ));
            }
            closing.extend(functions);
        }
        // The loops close in every phase, after its contacts.
        for ((loop_joint, [gap_x, gap_y]), [x, y]) in
            model.loops.iter().zip(loop_gaps).zip(&s.loop_reactions)
        {
            closing.push((format!("{}.x", loop_joint.name), gap_x.clone(), *x, loop_joint.span));
            closing.push((format!("{}.y", loop_joint.name), gap_y.clone(), *y, loop_joint.span));
        }
        let mut constraints = Vec::with_capacity(closing.len());
        for (name, function, reaction, span) in closing {
            let jacobian: Vec<Expr> = s.coordinates.iter().map(|&q| function.diff(q)).collect();
            let second = function
                .time_derivative(&s.symbols)
                .and_then(|v| v.time_derivative(&s.symbols))
                .map_err(|e| at(e, span))?;
            constraints.push(Constraint {
                name,
                function,
                reaction,
                jacobian,
                bias: second.constant_in(&s.accelerations),
            });
        }
        let active: Vec<SpringForce> = model
            .springs
            .iter()
            .zip(&springs)
            .filter(|(spring, _)| {
                spring.phases.as_ref().is_none_or(|p| p.contains(&PhaseId(index)))
            })
            .map(|(_, force)| force.clone())
            .collect();
        let spring_forces = (0..n)
            .map(|i| {
                let springs: Expr = active.iter().map(|f| &f.direction[i] * &f.torque).sum();
                springs + elements.iter().map(|e| e.generalized[i].clone()).sum::<Expr>()
            })
            .collect();
        phases.push(PhaseEquations {
            phase: PhaseId(index),
            name: phase.name.clone(),
            constraints,
            springs: active,
            force_elements: model.forces.iter().map(|f| f.name.clone()).collect(),
            spring_forces,
        });
    }
    Ok(phases)
}
