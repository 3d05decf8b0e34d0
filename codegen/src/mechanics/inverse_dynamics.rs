//! The mixed inverse-dynamics problem of a phase as one linear system (paper B's eq. 15):
//! some accelerations are prescribed, some torques are known (springs are laws, so they are
//! always known), and the rest — unknown torques, unknown accelerations, reactions — are
//! solved together. The system is kept whole here, with one column per possible unknown;
//! the runtime moves the columns the user declares known to the right-hand side.
//!
//! Rows 0..n:  M·q̈ − B·u − Jᵀ·λ = −h_v − h_g + Q_springs
//! Rows n..:   J·q̈ = −J̇·q̇

use super::constraints::PhaseEquations;
use super::lagrange::FreeEquations;
use super::lower::ModelSymbols;
use crate::symbolic::{Expr, SymbolId};

/// What a column of the system multiplies.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Unknown {
    /// q̈ of the coordinate with this index.
    Acceleration(usize),
    /// The actuator with this index.
    Torque(usize),
    /// The phase's constraint with this index (its reaction).
    Reaction(usize),
}

#[derive(Debug, Clone)]
pub struct MixedSystem {
    /// One per column: what it multiplies, and that quantity's symbol.
    pub columns: Vec<(Unknown, SymbolId)>,
    /// Rows of A(q), one entry per column.
    pub matrix: Vec<Vec<Expr>>,
    /// b(q, q̇).
    pub rhs: Vec<Expr>,
}

pub fn mixed_system(s: &ModelSymbols, free: &FreeEquations, phase: &PhaseEquations) -> MixedSystem {
    let n = s.coordinates.len();
    let mut columns: Vec<(Unknown, SymbolId)> =
        s.accelerations.iter().enumerate().map(|(j, &a)| (Unknown::Acceleration(j), a)).collect();
    columns.extend(s.actuators.iter().enumerate().map(|(k, &u)| (Unknown::Torque(k), u)));
    columns.extend(
        phase.constraints.iter().enumerate().map(|(r, c)| (Unknown::Reaction(r), c.reaction)),
    );
    let mut matrix = Vec::with_capacity(n + phase.constraints.len());
    let mut rhs = Vec::with_capacity(n + phase.constraints.len());
    for i in 0..n {
        let mut row: Vec<Expr> = free.mass_matrix[i].clone();
        row.extend(free.input_map[i].iter().map(|b| -b));
        row.extend(phase.constraints.iter().map(|c| -&c.jacobian[i]));
        matrix.push(row);
        rhs.push(&phase.spring_forces[i] - &free.velocity_bias[i] - &free.gravity_bias[i]);
    }
    for constraint in &phase.constraints {
        let mut row = constraint.jacobian.clone();
        row.extend((0..s.actuators.len() + phase.constraints.len()).map(|_| Expr::zero()));
        matrix.push(row);
        rhs.push(-&constraint.bias);
    }
    MixedSystem { columns, matrix, rhs }
}
