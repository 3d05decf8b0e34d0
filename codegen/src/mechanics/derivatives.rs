//! Exact derivatives of the inverse dynamics τ(q, q̇, q̈) = M(q)·q̈ + h_v(q, q̇) + h_g(q):
//! with respect to the state, ∂τ/∂q and ∂τ/∂q̇ (∂τ/∂q̈ is M), and with respect to every given
//! parameter of the model file; and rows of derivatives of any expressions of the state
//! ([`derivative_rows`]), from which the runtime differentiates what a phase solves for.
//!
//! Every entry is a derivative of a trigonometric polynomial, which the engine takes term by
//! term without leaving its canonical form, so the results are exact. A derived parameter
//! enters through its definition by the chain rule, dτ/dg = ∂τ/∂g + Σ_d ∂τ/∂p_d · ∂p_d/∂g,
//! where ∂p_d/∂g is a [`Sensitivity`] symbol: a number the parameters' program computes from
//! the definitions (which may hold square roots and quotients the engine does not represent).
//! A spring element's length, a square root of the state, enters the same way
//! ([`ModelSymbols::partial`]).

use super::lower::{ModelSymbols, Sensitivity};
use crate::symbolic::{Expr, SymbolId};

/// τ and its derivatives, in whichever coordinates the equations are written.
#[derive(Debug, Clone)]
pub struct InverseDynamicsDerivatives {
    /// τ_i, n entries.
    pub torques: Vec<Expr>,
    /// ∂τ/∂q then ∂τ/∂q̇, each n × n row by row (row i, column j: ∂τ_i/∂q_j).
    pub state: Vec<Expr>,
    /// dτ/dg, n × given parameters row by row.
    pub parameters: Vec<Expr>,
    /// How many given parameters there are (the columns of `parameters`).
    pub given: usize,
}

/// The derivatives of τ for the equations (M, h_v, h_g) in the coordinates of `s`, with
/// respect to the given parameters `given` (symbols, in model order).
pub fn inverse_dynamics_derivatives(
    s: &ModelSymbols,
    given: &[SymbolId],
    (mass_matrix, velocity_bias, gravity_bias): (&[Vec<Expr>], &[Expr], &[Expr]),
) -> InverseDynamicsDerivatives {
    let n = s.coordinates.len();
    let torques: Vec<Expr> = (0..n)
        .map(|i| {
            let inertial: Expr =
                (0..n).map(|j| &mass_matrix[i][j] * &Expr::symbol(s.accelerations[j])).sum();
            inertial + &velocity_bias[i] + &gravity_bias[i]
        })
        .collect();
    let mut state = Vec::with_capacity(2 * n * n);
    for atoms in [&s.coordinates, &s.velocities] {
        for torque in &torques {
            state.extend(atoms.iter().map(|&atom| torque.diff(atom)));
        }
    }
    let parameters = torques
        .iter()
        .flat_map(|torque| given.iter().map(|&g| total_derivative(s, torque, g)))
        .collect();
    InverseDynamicsDerivatives { torques, state, parameters, given: given.len() }
}

/// Which of q, q̇ and q̈ the columns of [`derivative_rows`] differentiate by, before the
/// given parameters.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum StateColumns {
    /// ∂/∂q, ∂/∂q̇: 2n columns.
    PositionsAndRates,
    /// ∂/∂q, ∂/∂q̇, ∂/∂q̈: 3n columns.
    WholeState,
}

/// For each expression a row of its derivatives: by each coordinate, each rate (and each
/// acceleration, for [`StateColumns::WholeState`]), then by each given parameter in `given`,
/// one row after the other.
pub fn derivative_rows(
    s: &ModelSymbols,
    given: &[SymbolId],
    columns: StateColumns,
    exprs: &[&Expr],
) -> Vec<Expr> {
    let mut atoms: Vec<SymbolId> = s.coordinates.iter().chain(&s.velocities).copied().collect();
    if columns == StateColumns::WholeState {
        atoms.extend(&s.accelerations);
    }
    let mut rows = Vec::with_capacity(exprs.len() * (atoms.len() + given.len()));
    for expr in exprs {
        rows.extend(atoms.iter().map(|&atom| s.partial(expr, atom)));
        rows.extend(given.iter().map(|&g| total_derivative(s, expr, g)));
    }
    rows
}

/// dτ/dg: the partial derivative with respect to the given parameter `g`, plus that through
/// every derived parameter depending on it.
fn total_derivative(s: &ModelSymbols, expr: &Expr, g: SymbolId) -> Expr {
    let mut total = s.partial(expr, g);
    for Sensitivity { derived, symbol, .. } in
        s.sensitivities.iter().filter(|sensitivity| s.parameters.get(sensitivity.given) == Some(&g))
    {
        let through = s.partial(expr, s.parameters[*derived]);
        if !through.is_zero() {
            total += &through * &Expr::symbol(*symbol);
        }
    }
    total
}
