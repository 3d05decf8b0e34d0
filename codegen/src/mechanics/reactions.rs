//! Closed-form reactions for phases whose contacts fix coordinates.
//!
//! When every constraint of a phase holds one coordinate (paper A's foot: ẋ_o = ẏ_o = 0,
//! φ0 = 0, eq. 6), the fixed coordinates drop out: their rates and accelerations are zero and
//! their values are those that put the contact on the ground at the origin. If the actuators
//! then drive the remaining coordinates one-to-one (a constant, invertible input map on the
//! free rows), the free rows give the torques and the fixed rows give the reactions, both as
//! functions of the free coordinates, rates and accelerations — paper A's eq. (7).

use super::constraints::PhaseEquations;
use super::lagrange::FreeEquations;
use super::linear::invert;
use super::lower::ModelSymbols;
use crate::symbolic::{Expr, Rational, SymbolId, SymbolicError};

/// Reactions and torques of a phase as functions of the free coordinates' motion.
#[derive(Debug, Clone)]
pub struct ClosedForm {
    /// Each fixed coordinate and the value it is held at.
    pub fixed: Vec<(SymbolId, Expr)>,
    /// Indices (into the model's coordinates) of the coordinates left free.
    pub free: Vec<usize>,
    /// Actuator torques that produce the motion: (actuator, expression).
    pub torques: Vec<(SymbolId, Expr)>,
    /// Reactions: (reaction, expression).
    pub reactions: Vec<(SymbolId, Expr)>,
}

/// Why a phase has no closed form (said in reports, not an error).
#[derive(Debug, Clone, PartialEq)]
pub enum NoClosedForm {
    /// A constraint is not "one coordinate held": e.g. a foot at the end of a leg.
    NotCoordinateFixing(String),
    /// The actuators do not drive the free coordinates one-to-one.
    NotFullyActuated { free: usize, actuators: usize },
}

impl std::fmt::Display for NoClosedForm {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            NoClosedForm::NotCoordinateFixing(name) => {
                write!(
                    f,
                    "constraint {name} does not hold a single coordinate; use the mixed inverse-dynamics system"
                )
            }
            NoClosedForm::NotFullyActuated { free, actuators } => write!(
                f,
                "{actuators} actuators do not drive the {free} free coordinates one-to-one; use the mixed inverse-dynamics system"
            ),
        }
    }
}

pub fn closed_form(
    s: &ModelSymbols,
    free_equations: &FreeEquations,
    phase: &PhaseEquations,
) -> Result<Result<ClosedForm, NoClosedForm>, SymbolicError> {
    let n = s.coordinates.len();
    // Each constraint must be φ = sign·q_k + c with a distinct k.
    let mut held: Vec<(usize, Rational)> = Vec::new();
    let mut fixed: Vec<(SymbolId, Expr)> = Vec::new();
    for constraint in &phase.constraints {
        let nonzero: Vec<(usize, &Expr)> =
            constraint.jacobian.iter().enumerate().filter(|(_, e)| !e.is_zero()).collect();
        let single = match nonzero.as_slice() {
            [(k, entry)] => entry.as_rational().filter(|r| r.abs().is_one()).map(|sign| (*k, sign)),
            _ => None,
        };
        let Some((k, sign)) = single.filter(|(k, _)| !held.iter().any(|(h, _)| h == k)) else {
            return Ok(Err(NoClosedForm::NotCoordinateFixing(constraint.name.clone())));
        };
        let q = Expr::symbol(s.coordinates[k]);
        let offset = &constraint.function - &(Expr::constant(sign.clone()) * &q);
        if s.coordinates.iter().any(|&c| offset.contains(c)) {
            return Ok(Err(NoClosedForm::NotCoordinateFixing(constraint.name.clone())));
        }
        // The contact on the ground at the origin: φ = 0, so q_k = −c/sign = −sign·c.
        fixed.push((s.coordinates[k], -(Expr::constant(sign.clone()) * &offset)));
        held.push((k, sign));
    }
    let free: Vec<usize> = (0..n).filter(|i| !held.iter().any(|(k, _)| k == i)).collect();
    let actuators = s.actuators.len();
    let free_input: Vec<Vec<Rational>> = free
        .iter()
        .map(|&i| {
            free_equations.input_map[i].iter().map(|e| e.as_rational()).collect::<Option<Vec<_>>>()
        })
        .collect::<Option<Vec<_>>>()
        .unwrap_or_default();
    let inverse = (free.len() == actuators && free_input.len() == free.len())
        .then(|| invert(&free_input))
        .flatten();
    let Some(inverse) = inverse else {
        return Ok(Err(NoClosedForm::NotFullyActuated { free: free.len(), actuators }));
    };
    // E_i = Σ_j M_ij q̈_j + h_i − Q_springs,i, with the held coordinates substituted.
    let hold = |e: &Expr| -> Result<Expr, SymbolicError> {
        let mut held_expr = e.clone();
        for (k, (coordinate, value)) in held.iter().map(|(k, _)| *k).zip(&fixed) {
            held_expr = held_expr
                .substitute(s.velocities[k], &Expr::zero(), &s.symbols)?
                .substitute(s.accelerations[k], &Expr::zero(), &s.symbols)?
                .substitute(*coordinate, value, &s.symbols)?;
        }
        Ok(held_expr)
    };
    let mut residual = Vec::with_capacity(n);
    for i in 0..n {
        let inertial: Expr = (0..n)
            .map(|j| &free_equations.mass_matrix[i][j] * &Expr::symbol(s.accelerations[j]))
            .sum();
        let row = inertial + &free_equations.velocity_bias[i] + &free_equations.gravity_bias[i]
            - &phase.spring_forces[i];
        residual.push(hold(&row)?);
    }
    // u = B_f⁻¹ E_f.
    let torques: Vec<Expr> = (0..actuators)
        .map(|k| {
            free.iter()
                .enumerate()
                .map(|(f, &i)| Expr::constant(inverse[k][f].clone()) * &residual[i])
                .sum()
        })
        .collect();
    // Σ_r J_r,k λ_r = E_k − Σ B_k,a u_a for a held k; J_r,k = sign_r for the one r holding k.
    let mut reactions = Vec::with_capacity(held.len());
    for ((k, sign), constraint) in held.iter().zip(&phase.constraints) {
        let driven: Expr = (0..actuators)
            .map(|a| hold(&free_equations.input_map[*k][a]).map(|b| b * &torques[a]))
            .sum::<Result<Expr, _>>()?;
        let value = Expr::constant(sign.clone()) * (&residual[*k] - &driven);
        reactions.push((constraint.reaction, value));
    }
    Ok(Ok(ClosedForm {
        fixed,
        free,
        torques: s.actuators.iter().copied().zip(torques).collect(),
        reactions,
    }))
}
