//! Exact inversion of small matrices of rationals, for input maps with constant entries.

use crate::symbolic::Rational;

/// The inverse of a square matrix, or `None` if it is singular (or not square).
pub fn invert(matrix: &[Vec<Rational>]) -> Option<Vec<Vec<Rational>>> {
    let n = matrix.len();
    if matrix.iter().any(|row| row.len() != n) {
        return None;
    }
    // [A | I] reduced to [I | A⁻¹] by Gauss–Jordan elimination; exact, so any non-zero pivot will do.
    let mut augmented: Vec<Vec<Rational>> = matrix
        .iter()
        .enumerate()
        .map(|(i, row)| {
            let mut extended = row.clone();
            extended.extend((0..n).map(|j| Rational::from(i64::from(i == j))));
            extended
        })
        .collect();
    for column in 0..n {
        let pivot = (column..n).find(|&r| !augmented[r][column].is_zero())?;
        augmented.swap(column, pivot);
        let scale = augmented[column][column].recip().ok()?;
        augmented[column] = augmented[column].iter().map(|v| v * &scale).collect();
        for row in 0..n {
            if row == column || augmented[row][column].is_zero() {
                continue;
            }
            let factor = augmented[row][column].clone();
            let pivot_row = augmented[column].clone();
            for (entry, pivot_entry) in augmented[row].iter_mut().zip(&pivot_row) {
                *entry = &*entry - &(&factor * pivot_entry);
            }
        }
    }
    Some(augmented.into_iter().map(|row| row[n..].to_vec()).collect())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn r(n: i64) -> Rational {
        Rational::from(n)
    }

    #[test]
    fn inverts_paper_a_input_map_by_hand() {
        // Rows φ1, φ2, φ3; columns M1, M2, M3 (eq. 4): [[1, -1, 0], [0, 1, -1], [0, 0, 1]].
        let b = vec![vec![r(1), r(-1), r(0)], vec![r(0), r(1), r(-1)], vec![r(0), r(0), r(1)]];
        // Its inverse, by back substitution: [[1, 1, 1], [0, 1, 1], [0, 0, 1]].
        let expected = vec![vec![r(1), r(1), r(1)], vec![r(0), r(1), r(1)], vec![r(0), r(0), r(1)]];
        assert_eq!(invert(&b), Some(expected));
    }

    #[test]
    fn singular_and_non_square_matrices_have_no_inverse() {
        assert_eq!(invert(&[vec![r(1), r(2)], vec![r(2), r(4)]]), None);
        assert_eq!(invert(&[vec![r(1), r(2)]]), None);
    }
}
