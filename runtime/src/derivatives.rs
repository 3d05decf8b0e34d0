//! Exact derivatives of what a phase solves for: the torques and reactions that produce a
//! motion (inverse dynamics), and the accelerations under given torques (forward dynamics,
//! linearised to ẋ = A·x + B·u).
//!
//! A phase's mixed system is A(q)·x = b(q, q̇) with x = (q̈, u, λ), rows
//! R = M·q̈ + h − B·u − Jᵀ·λ − Q_springs and J·q̈ + J̇·q̇. Where x solves it, the implicit
//! function theorem gives the derivative of the unknowns with respect to anything θ the rows
//! depend on: A_unknowns · dx/dθ = −∂R/∂θ at fixed x. The model's generated functions give
//! every piece of ∂R/∂θ exactly (∂τ/∂q, ∂τ/∂q̇ and M from the free equations, the derivatives
//! of J, J̇·q̇, the springs and B from the phase's), and the solve is the one the runtime
//! uses for the values: least squares by singular values for inverse dynamics (with the
//! residual's term, zero where the motion is consistent), LU for a square problem with any
//! columns known ([`response_derivatives`], forward dynamics among them). A phase with a
//! closed form has its loads' derivatives generated outright.
//!
//! The columns of every derivative here are, in order: ∂/∂q (n), ∂/∂q̇ (n), ∂/∂q̈ (n), then
//! d/dp of each given parameter (in the order of `ModelInfo::given_parameter_names`).

use exo_interface::{Model, ModelError, PhaseId, owned};
use nalgebra::{Complex, DMatrix, DVector};
use thiserror::Error;

use crate::forward::ForwardError;
use crate::inverse_dynamics::{InverseDynamicsError, Loads, loads};
use crate::linear_response::AffineResponse;

#[derive(Debug, Clone, PartialEq, Error)]
pub enum DerivativeError {
    #[error(transparent)]
    Model(#[from] ModelError),
    #[error(transparent)]
    InverseDynamics(#[from] InverseDynamicsError),
    #[error(transparent)]
    Forward(#[from] ForwardError),
    #[error(
        "the phase's system is singular here, so its solution has no derivative (a singular pose, or dependent contacts)"
    )]
    Singular,
    #[error("a derivative is not finite at this state (a singular pose?)")]
    NotFinite,
}

/// The torques and reactions of a phase at a state, with their derivatives.
#[derive(Debug, Clone, PartialEq)]
pub struct LoadDerivatives {
    pub loads: Loads,
    /// Columns per row: 3n + given parameters.
    pub columns: usize,
    /// A row per actuator, row by row.
    pub torques: Vec<f64>,
    /// A row per reaction of the phase, row by row.
    pub reactions: Vec<f64>,
}

impl LoadDerivatives {
    /// The derivatives of actuator `k`'s torque.
    pub fn torque(&self, k: usize) -> &[f64] {
        &self.torques[k * self.columns..(k + 1) * self.columns]
    }

    /// The derivatives of the phase's reaction `r`.
    pub fn reaction(&self, r: usize) -> &[f64] {
        &self.reactions[r * self.columns..(r + 1) * self.columns]
    }
}

/// The torques and reactions of `phase` at (q, q̇, q̈), as [`loads`] gives them, and their
/// exact derivatives by q, q̇, q̈ and every given parameter.
pub fn load_derivatives(
    d: &dyn Model,
    phase: PhaseId,
    state: [&[f64]; 3],
) -> Result<LoadDerivatives, DerivativeError> {
    let [q, qd, qdd] = state;
    let loads = loads(d, phase, q, qd, qdd)?;
    let info = d.info();
    let (n, na, given) = (q.len(), info.actuators.len(), info.given_parameters());
    let m = loads.reactions.len();
    let columns = 3 * n + given;
    let (torques, reactions) = if info.phase_info(phase)?.closed_form.is_some() {
        let mut rows = vec![0.0; (m + na) * columns];
        d.closed_form_derivatives(phase, state, &mut rows)?;
        let torques = rows.split_off(m * columns);
        (torques, rows)
    } else {
        let pieces = Pieces::at(d, phase, state)?;
        let sensitivity = pieces.residual_derivatives(&loads.torques, &loads.reactions);
        // The unknowns' columns of A: −B for the torques, −Jᵀ for the reactions, zero in
        // the constraint rows, which do not involve them.
        let mut unknowns = DMatrix::zeros(n + m, na + m);
        for i in 0..n {
            for a in 0..na {
                unknowns[(i, a)] = -pieces.input_map[i * na + a];
            }
            for r in 0..m {
                unknowns[(i, na + r)] = -pieces.jacobian[r * n + i];
            }
        }
        let residual = pieces.residual(&loads.torques, &loads.reactions);
        let svd = unknowns.svd(true, true);
        let largest = svd.singular_values.max();
        if svd.singular_values.iter().any(|&sigma| sigma <= 1e-10 * largest) || largest == 0.0 {
            return Err(DerivativeError::Singular);
        }
        let mut derivatives = DMatrix::zeros(na + m, columns);
        for c in 0..columns {
            let rhs = -sensitivity.column(c);
            let mut column = svd.solve(&rhs, 0.0).map_err(|_| DerivativeError::Singular)?;
            // The residual's term of a least-squares solution's derivative, (AᵀA)⁻¹·dAᵀ·e
            // with e = b − A·y, which vanishes where the motion is consistent.
            let transposed = pieces.unknowns_derivative_transposed(c, &residual);
            column += least_squares_normal_solve(&svd, &transposed);
            derivatives.set_column(c, &column);
        }
        let rows = |range: std::ops::Range<usize>| -> Vec<f64> {
            range.flat_map(|row| derivatives.row(row).iter().copied().collect::<Vec<_>>()).collect()
        };
        (rows(0..na), rows(na..na + m))
    };
    if !torques.iter().chain(&reactions).all(|v| v.is_finite()) {
        return Err(DerivativeError::NotFinite);
    }
    Ok(LoadDerivatives { loads, columns, torques, reactions })
}

/// (AᵀA)⁻¹·v from A's singular values: V·Σ⁻²·Vᵀ·v.
fn least_squares_normal_solve(
    svd: &nalgebra::SVD<f64, nalgebra::Dyn, nalgebra::Dyn>,
    v: &DVector<f64>,
) -> DVector<f64> {
    let Some(v_t) = &svd.v_t else { return DVector::zeros(v.len()) };
    let mut projected = v_t * v;
    for (value, sigma) in projected.iter_mut().zip(svd.singular_values.iter()) {
        *value /= sigma * sigma;
    }
    v_t.transpose() * projected
}

/// The linearised forward dynamics of a phase under given torques: ẋ = A·x + B·u for
/// x = (q, q̇), with the contacts held by their reactions.
#[derive(Debug, Clone, PartialEq)]
pub struct Linearization {
    /// 2n × 2n, row by row: `[[0, I], [∂q̈/∂q, ∂q̈/∂q̇]]`.
    pub a: Vec<f64>,
    /// 2n × actuators, row by row: `[[0], [∂q̈/∂u]]`.
    pub b: Vec<f64>,
    /// A's eigenvalues, (real, imaginary), in the order the solver gives them.
    pub eigenvalues: Vec<(f64, f64)>,
}

/// The derivatives of the unknowns of a phase's mixed system when the columns `inputs` are
/// known (any mix of accelerations and torques, the rest solved as
/// [`AffineResponse`] solves them, by LU).
#[derive(Debug, Clone, PartialEq)]
pub struct ResponseDerivatives {
    /// The unknown columns, in column order: the rows of `derivatives`.
    pub unknowns: Vec<usize>,
    /// Their values.
    pub values: Vec<f64>,
    /// Columns per row: n + n + inputs + given parameters.
    pub columns: usize,
    /// A row per unknown: ∂/∂q, ∂/∂q̇, ∂/∂(each input, in the order given), d/dp.
    pub derivatives: Vec<f64>,
}

impl ResponseDerivatives {
    /// The derivatives of the unknown in column `column` of the system, if it is one.
    pub fn of(&self, column: usize) -> Option<&[f64]> {
        let row = self.unknowns.iter().position(|&c| c == column)?;
        Some(&self.derivatives[row * self.columns..(row + 1) * self.columns])
    }
}

/// The unknowns of `phase`'s mixed system at (q, q̇) with the columns `inputs` known at
/// `input_values`, and their exact derivatives.
pub fn response_derivatives(
    d: &dyn Model,
    phase: PhaseId,
    [q, qd]: [&[f64]; 2],
    inputs: &[usize],
    input_values: &[f64],
) -> Result<ResponseDerivatives, DerivativeError> {
    let info = d.info();
    let (n, na, given) = (q.len(), info.actuators.len(), info.given_parameters());
    let (matrix, rhs) = owned::mixed_system(d, phase, q, qd)?;
    let response = AffineResponse::new(&matrix, &rhs, inputs).map_err(ForwardError::from)?;
    let solved = response.evaluate(&DVector::from_row_slice(input_values));
    let mut x = vec![0.0; matrix.columns];
    for (&column, &value) in inputs.iter().zip(input_values) {
        x[column] = value;
    }
    for (&column, &value) in response.unknowns.iter().zip(solved.iter()) {
        x[column] = value;
    }
    let (accelerations, rest) = x.split_at(n);
    let (torques, reactions) = rest.split_at(na);
    let pieces = Pieces::at(d, phase, [q, qd, accelerations])?;
    let sensitivity = pieces.residual_derivatives(torques, reactions);
    let system = DMatrix::from_row_slice(matrix.rows, matrix.columns, &matrix.entries);
    let lu = system.select_columns(&response.unknowns).lu();
    let columns = 2 * n + inputs.len() + given;
    let mut derivatives = DMatrix::zeros(response.unknowns.len(), columns);
    // By q, q̇ and the parameters: A_unknowns·dx = −∂R/∂θ at fixed x.
    let state_and_parameters =
        (0..2 * n).map(|c| (c, c)).chain((0..given).map(|k| (2 * n + inputs.len() + k, 3 * n + k)));
    for (target, source) in state_and_parameters {
        let solved = lu.solve(&-sensitivity.column(source)).ok_or(DerivativeError::Singular)?;
        derivatives.set_column(target, &solved);
    }
    // By an input: its column moves to the right-hand side, which is the response's gain.
    for k in 0..inputs.len() {
        derivatives.set_column(2 * n + k, &response.gain.column(k));
    }
    if !derivatives.iter().all(|v| v.is_finite()) {
        return Err(DerivativeError::NotFinite);
    }
    Ok(ResponseDerivatives {
        unknowns: response.unknowns,
        values: solved.iter().copied().collect(),
        columns,
        derivatives: derivatives.transpose().iter().copied().collect(),
    })
}

/// The linearisation of `phase`'s forward dynamics at (q, q̇) under the torques `u`: the
/// response to the torque columns, whose q̈ rows are those of A and B.
pub fn linearization(
    d: &dyn Model,
    phase: PhaseId,
    q: &[f64],
    qd: &[f64],
    u: &[f64],
) -> Result<Linearization, DerivativeError> {
    let info = d.info();
    let (n, na) = (q.len(), info.actuators.len());
    if u.len() != na {
        return Err(ForwardError::Torques { expected: na, found: u.len() }.into());
    }
    let torques: Vec<usize> = (n..n + na).collect();
    let response = response_derivatives(d, phase, [q, qd], &torques, u)?;
    let mut a = DMatrix::zeros(2 * n, 2 * n);
    let mut b = DMatrix::zeros(2 * n, na);
    for i in 0..n {
        a[(i, n + i)] = 1.0;
        let row = response.of(i).ok_or(DerivativeError::Singular)?;
        for c in 0..2 * n {
            a[(n + i, c)] = row[c];
        }
        for k in 0..na {
            b[(n + i, k)] = row[2 * n + k];
        }
    }
    let eigenvalues = a.complex_eigenvalues().iter().map(|z: &Complex<f64>| (z.re, z.im)).collect();
    let rows = |matrix: &DMatrix<f64>| -> Vec<f64> { matrix.transpose().iter().copied().collect() };
    Ok(Linearization { a: rows(&a), b: rows(&b), eigenvalues })
}

/// Everything ∂R/∂θ is made of, at one state.
pub(crate) struct Pieces {
    pub(crate) n: usize,
    pub(crate) actuators: usize,
    pub(crate) constraints: usize,
    given: usize,
    /// ∂τ/∂q and ∂τ/∂q̇ at (q, q̇, q̈), n × n each, row by row.
    d_dq: Vec<f64>,
    d_dqd: Vec<f64>,
    /// M row by row; with `input_map` (B) and `jacobian` (J), the unknowns' columns of the
    /// phase's system.
    pub(crate) mass_matrix: Vec<f64>,
    /// dτ/dp, n × given.
    d_dparams: Vec<f64>,
    /// The phase's derivative rows (J's entries, J̇·q̇, the springs), 2n + given columns.
    phase_rows: Vec<f64>,
    /// B's derivative rows, 2n + given columns.
    input_map_rows: Vec<f64>,
    pub(crate) input_map: Vec<f64>,
    pub(crate) jacobian: Vec<f64>,
    /// q̈ of the state.
    accelerations: Vec<f64>,
    /// τ − Q_springs and J̇·q̇ at the state, for the residual.
    forces: Vec<f64>,
    constraint_bias: Vec<f64>,
}

impl Pieces {
    pub(crate) fn at(
        d: &dyn Model,
        phase: PhaseId,
        state: [&[f64]; 3],
    ) -> Result<Pieces, ModelError> {
        let [q, qd, qdd] = state;
        let info = d.info();
        let (n, actuators, given) = (q.len(), info.actuators.len(), info.given_parameters());
        let constraints = info.phase_info(phase)?.constraints.len();
        let wide = 2 * n + given;
        let (mut d_dq, mut d_dqd) = (vec![0.0; n * n], vec![0.0; n * n]);
        d.inverse_dynamics_state_derivatives(state, &mut d_dq, &mut d_dqd)?;
        let mut mass_matrix = vec![0.0; n * n];
        d.mass_matrix(q, &mut mass_matrix)?;
        let mut d_dparams = vec![0.0; n * given];
        d.inverse_dynamics_parameter_derivatives(state, &mut d_dparams)?;
        let mut phase_rows = vec![0.0; (constraints * n + constraints + n) * wide];
        d.constraint_and_spring_derivatives(phase, q, qd, &mut phase_rows)?;
        let mut input_map_rows = vec![0.0; n * actuators * wide];
        d.input_map_derivatives(q, &mut input_map_rows)?;
        let mut input_map = vec![0.0; n * actuators];
        d.input_map(q, &mut input_map)?;
        let mut jacobian = vec![0.0; constraints * n];
        d.constraint_jacobian(phase, q, &mut jacobian)?;
        let mut torques = vec![0.0; n];
        d.inverse_dynamics(q, qd, qdd, &mut torques)?;
        let mut springs = vec![0.0; n];
        d.spring_forces(phase, q, qd, &mut springs)?;
        let forces = torques.iter().zip(&springs).map(|(t, s)| t - s).collect();
        let mut constraint_bias = vec![0.0; constraints];
        d.constraint_bias(phase, q, qd, &mut constraint_bias)?;
        Ok(Pieces {
            n,
            actuators,
            constraints,
            given,
            d_dq,
            d_dqd,
            mass_matrix,
            d_dparams,
            phase_rows,
            input_map_rows,
            input_map,
            jacobian,
            accelerations: qdd.to_vec(),
            forces,
            constraint_bias,
        })
    }

    /// The column of a 3n + given derivative among the 2n + given ones of the phase's and
    /// B's rows, which do not depend on q̈.
    fn narrow(&self, column: usize) -> Option<usize> {
        let n = self.n;
        match column {
            c if c < 2 * n => Some(c),
            c if c < 3 * n => None,
            c => Some(c - n),
        }
    }

    /// The derivative of a phase row (`row`) or of B's entry by column `column`.
    fn phase_row(&self, row: usize, column: usize) -> f64 {
        let wide = 2 * self.n + self.given;
        self.narrow(column).map_or(0.0, |c| self.phase_rows[row * wide + c])
    }

    fn input_map_row(&self, entry: usize, column: usize) -> f64 {
        let wide = 2 * self.n + self.given;
        self.narrow(column).map_or(0.0, |c| self.input_map_rows[entry * wide + c])
    }

    /// ∂τ_i by column `column`.
    fn torque_derivative(&self, i: usize, column: usize) -> f64 {
        let n = self.n;
        match column {
            c if c < n => self.d_dq[i * n + c],
            c if c < 2 * n => self.d_dqd[i * n + c - n],
            c if c < 3 * n => self.mass_matrix[i * n + c - 2 * n],
            c => self.d_dparams[i * self.given + c - 3 * n],
        }
    }

    /// ∂R/∂θ at x = (q̈, `torques`, `reactions`) held fixed: (n + m) × (3n + given).
    pub(crate) fn residual_derivatives(&self, torques: &[f64], reactions: &[f64]) -> DMatrix<f64> {
        let columns: Vec<usize> = (0..3 * self.n + self.given).collect();
        self.residual_derivatives_in(torques, reactions, &columns)
    }

    /// The `columns` of [`Pieces::residual_derivatives`] alone, in that order: what the
    /// variational equations need (the state's and the directions' parameters') without the
    /// rest.
    pub(crate) fn residual_derivatives_in(
        &self,
        torques: &[f64],
        reactions: &[f64],
        columns: &[usize],
    ) -> DMatrix<f64> {
        let (n, na, m) = (self.n, self.actuators, self.constraints);
        let springs = m * n + m;
        let mut derivatives = DMatrix::zeros(n + m, columns.len());
        for (place, &c) in columns.iter().enumerate() {
            for i in 0..n {
                let driven: f64 =
                    (0..na).map(|a| self.input_map_row(i * na + a, c) * torques[a]).sum();
                let held: f64 = (0..m).map(|r| self.phase_row(r * n + i, c) * reactions[r]).sum();
                derivatives[(i, place)] =
                    self.torque_derivative(i, c) - driven - held - self.phase_row(springs + i, c);
            }
            for r in 0..m {
                let value = match c {
                    // ∂(J·q̈)/∂q̈_k = J[r][k].
                    c if (2 * n..3 * n).contains(&c) => self.jacobian[r * n + c - 2 * n],
                    c => {
                        let through_jacobian: f64 = (0..n)
                            .map(|i| self.phase_row(r * n + i, c) * self.accelerations[i])
                            .sum();
                        through_jacobian + self.phase_row(m * n + r, c)
                    }
                };
                derivatives[(n + r, place)] = value;
            }
        }
        derivatives
    }

    /// e = b − A·x at x = (q̈, `torques`, `reactions`): what a least-squares solution leaves.
    fn residual(&self, torques: &[f64], reactions: &[f64]) -> DVector<f64> {
        let (n, na, m) = (self.n, self.actuators, self.constraints);
        let mut residual = DVector::zeros(n + m);
        for i in 0..n {
            let driven: f64 = (0..na).map(|a| self.input_map[i * na + a] * torques[a]).sum();
            let held: f64 = (0..m).map(|r| self.jacobian[r * n + i] * reactions[r]).sum();
            residual[i] = -(self.forces[i] - driven - held);
        }
        for r in 0..m {
            let along: f64 = (0..n).map(|i| self.jacobian[r * n + i] * self.accelerations[i]).sum();
            residual[n + r] = -(along + self.constraint_bias[r]);
        }
        residual
    }

    /// (∂A_unknowns/∂θ)ᵀ·e for column `column`, with A_unknowns = [−B, −Jᵀ] (zero in the
    /// constraint rows).
    fn unknowns_derivative_transposed(
        &self,
        column: usize,
        residual: &DVector<f64>,
    ) -> DVector<f64> {
        let (n, na, m) = (self.n, self.actuators, self.constraints);
        let mut transposed = DVector::zeros(na + m);
        for a in 0..na {
            transposed[a] =
                -(0..n).map(|i| self.input_map_row(i * na + a, column) * residual[i]).sum::<f64>();
        }
        for r in 0..m {
            transposed[na + r] =
                -(0..n).map(|i| self.phase_row(r * n + i, column) * residual[i]).sum::<f64>();
        }
        transposed
    }
}
