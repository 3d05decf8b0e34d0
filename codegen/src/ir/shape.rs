//! What a generated function returns: the layout of its output entries.

/// What a function returns.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Shape {
    Scalar,
    Vector(usize),
    /// Rows, columns; outputs row by row.
    Matrix(usize, usize),
    /// A matrix and a right-hand side with one entry per row: the matrix row by row, then
    /// the right-hand side.
    System {
        rows: usize,
        columns: usize,
    },
    /// `blocks` n × n matrices one after the other, row by row, whose rows are generalized
    /// forces and whose columns are coordinates (∂τ/∂q, ∂τ/∂q̇): like a matrix of
    /// `blocks · n` rows, but under a change of coordinates each block maps as Aᵀ·X·A.
    Jacobians {
        blocks: usize,
        n: usize,
    },
    /// An n × `columns` matrix whose columns are generalized forces (∂τ/∂p): like a matrix,
    /// but under a change of coordinates each column maps as Aᵀ·x.
    Forces {
        n: usize,
        columns: usize,
    },
}

impl Shape {
    /// Rows and columns of the matrix the entries form (a system's matrix without its
    /// right-hand side); a scalar is 1 × 1 and a vector one column.
    pub(crate) fn rows_and_columns(self) -> (usize, usize) {
        match self {
            Shape::Scalar => (1, 1),
            Shape::Vector(n) => (n, 1),
            Shape::Matrix(rows, columns) | Shape::System { rows, columns } => (rows, columns),
            Shape::Jacobians { blocks, n } => (blocks * n, n),
            Shape::Forces { n, columns } => (n, columns),
        }
    }
}
