//! Owned results for one-off evaluations (a report, a test): each allocates its output.
//! Hot loops call [`Model`]'s methods with buffers of their own instead.

use crate::error::ModelError;
use crate::handle::PhaseId;
use crate::model::Model;

/// A matrix that owns its entries, row by row.
#[derive(Debug, Clone, PartialEq)]
pub struct Matrix {
    pub rows: usize,
    pub columns: usize,
    /// `rows × columns` entries, row by row.
    pub entries: Vec<f64>,
}

impl Matrix {
    pub fn zeros(rows: usize, columns: usize) -> Matrix {
        Matrix { rows, columns, entries: vec![0.0; rows * columns] }
    }

    /// The entry at `row`, `column` (both within the matrix).
    pub fn at(&self, row: usize, column: usize) -> f64 {
        self.entries[row * self.columns + column]
    }

    /// Row `row`.
    pub fn row(&self, row: usize) -> &[f64] {
        &self.entries[row * self.columns..(row + 1) * self.columns]
    }

    /// The rows in order.
    pub fn row_slices(&self) -> impl Iterator<Item = &[f64]> {
        self.entries.chunks(self.columns.max(1)).take(self.rows)
    }
}

impl std::ops::Index<(usize, usize)> for Matrix {
    type Output = f64;

    fn index(&self, (row, column): (usize, usize)) -> &f64 {
        &self.entries[row * self.columns + column]
    }
}

pub fn mass_matrix(model: &dyn Model, q: &[f64]) -> Result<Matrix, ModelError> {
    let n = model.info().coordinates.len();
    let mut out = Matrix::zeros(n, n);
    model.mass_matrix(q, &mut out.entries).map(|()| out)
}

pub fn bias(model: &dyn Model, q: &[f64], qd: &[f64]) -> Result<Vec<f64>, ModelError> {
    let mut out = vec![0.0; model.info().coordinates.len()];
    model.bias(q, qd, &mut out).map(|()| out)
}

pub fn velocity_bias(model: &dyn Model, q: &[f64], qd: &[f64]) -> Result<Vec<f64>, ModelError> {
    let mut out = vec![0.0; model.info().coordinates.len()];
    model.velocity_bias(q, qd, &mut out).map(|()| out)
}

pub fn gravity_bias(model: &dyn Model, q: &[f64]) -> Result<Vec<f64>, ModelError> {
    let mut out = vec![0.0; model.info().coordinates.len()];
    model.gravity_bias(q, &mut out).map(|()| out)
}

pub fn input_map(model: &dyn Model, q: &[f64]) -> Result<Matrix, ModelError> {
    let info = model.info();
    let mut out = Matrix::zeros(info.coordinates.len(), info.actuators.len());
    model.input_map(q, &mut out.entries).map(|()| out)
}

/// (x, y) of every point.
pub fn point_positions(model: &dyn Model, q: &[f64]) -> Result<Vec<[f64; 2]>, ModelError> {
    let mut flat = vec![0.0; 2 * model.info().points.len()];
    model.point_positions(q, &mut flat)?;
    Ok(flat.chunks_exact(2).map(|pair| [pair[0], pair[1]]).collect())
}

/// J(q) of `phase`: a row per constraint, a column per coordinate.
pub fn constraint_jacobian(
    model: &dyn Model,
    phase: PhaseId,
    q: &[f64],
) -> Result<Matrix, ModelError> {
    let info = model.info();
    let rows = info.phase_info(phase)?.constraints.len();
    let mut out = Matrix::zeros(rows, info.coordinates.len());
    model.constraint_jacobian(phase, q, &mut out.entries).map(|()| out)
}

/// The mixed system A·x = b of `phase`.
pub fn mixed_system(
    model: &dyn Model,
    phase: PhaseId,
    q: &[f64],
    qd: &[f64],
) -> Result<(Matrix, Vec<f64>), ModelError> {
    let info = model.info();
    let phase_info = info.phase_info(phase)?;
    let rows = info.coordinates.len() + phase_info.constraints.len();
    let mut matrix = Matrix::zeros(rows, phase_info.columns.len());
    let mut rhs = vec![0.0; rows];
    model.mixed_system(phase, q, qd, &mut matrix.entries, &mut rhs).map(|()| (matrix, rhs))
}

/// (reactions, torques) in closed form, where the phase has them.
pub fn closed_form(
    model: &dyn Model,
    phase: PhaseId,
    state: [&[f64]; 3],
) -> Result<(Vec<f64>, Vec<f64>), ModelError> {
    let info = model.info();
    let reactions = info.phase_info(phase)?.reactions.len();
    let (mut r, mut u) = (vec![0.0; reactions], vec![0.0; info.actuators.len()]);
    model.closed_form(phase, state, &mut r, &mut u).map(|()| (r, u))
}
