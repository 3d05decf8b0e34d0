//! Results of absolute-angle expressions mapped to the model's coordinates inside the
//! generated function itself: v ← Aᵀ·v and M ← Aᵀ·M·A written as `let`s on the entries.
//!
//! A = S·D is a forest of steps θ_j = θ_parent ± q_j ([`AngleStep`]): S adds each parent's
//! angle to its children's, D flips the signs of the negated coordinates. Sᵀ·M·S is applied
//! one step at a time as a congruence, which keeps M symmetric, so only its lower triangle is
//! computed: the step (parent, j) adds row j to row parent (and column j to column parent),
//! and the diagonal entry becomes M_pp + 2·M_pj + M_jj. That is one addition per step and
//! coordinate, half of what two passes over a stored matrix take, and no entry makes a
//! round trip through memory. D then only decides signs, which cost nothing. Zero entries
//! stay zero without an addition, so sparse mass matrices (floating bases, trees) map for
//! less.

use crate::ir::{Array, Node};
use crate::mechanics::absolute_angles::AngleStep;

/// The change of coordinates p = A·q, for functions whose expressions are in p (their
/// programs start with [`crate::ir::Statement::AbsoluteAngles`] for each argument).
#[derive(Debug, Clone, Copy)]
pub(crate) struct CoordinateMap<'s> {
    pub(crate) steps: &'s [AngleStep],
}

impl CoordinateMap<'_> {
    /// The additions of the prologue: one per step with a parent, per argument array.
    pub(crate) fn prologue_additions(&self, arrays: &[Array]) -> usize {
        arrays.len() * self.steps.iter().filter(|step| step.parent.is_some()).count()
    }

    /// (parent, child) pairs in the order Aᵀ collects them: children before parents.
    fn carried(&self) -> impl Iterator<Item = (usize, usize)> + '_ {
        self.steps.iter().rev().filter_map(|step| Some((step.parent?, step.coordinate)))
    }

    fn negated(&self, n: usize) -> Vec<bool> {
        let mut negated = vec![false; n];
        for step in self.steps.iter().filter(|step| step.negated) {
            negated[step.coordinate] = true;
        }
        negated
    }

    /// v ← Aᵀ·v. `entries` must be values that can be read more than once (variables,
    /// fields, literals, or their negations); `bind` turns a new sum into such a value.
    pub(crate) fn vector(
        &self,
        entries: Vec<Node>,
        bind: &mut impl FnMut(String, Node) -> Node,
    ) -> Vec<Node> {
        let mut entries: Vec<Option<Node>> = entries.into_iter().map(nonzero).collect();
        for (parent, j) in self.carried() {
            let sum = add(entries[parent].clone(), entries[j].clone());
            entries[parent] = sum.map(|node| bound(node, format!("v_{parent}"), bind));
        }
        let negated = self.negated(entries.len());
        entries.into_iter().zip(negated).map(|(entry, negated)| signed(entry, negated)).collect()
    }

    /// M ← Aᵀ·M·A for a symmetric M given row by row (n × n `entries`, readable more than
    /// once like those of [`CoordinateMap::vector`]); the lower triangle is read.
    pub(crate) fn matrix(
        &self,
        n: usize,
        entries: Vec<Node>,
        bind: &mut impl FnMut(String, Node) -> Node,
    ) -> Vec<Node> {
        let mut lower = Lower::new(n, entries);
        for (parent, j) in self.carried() {
            let (pp, pj, jj) = (lower.get(parent, parent), lower.get(parent, j), lower.get(j, j));
            for k in (0..n).filter(|&k| k != parent) {
                let sum = add(lower.get(parent, k), lower.get(j, k));
                lower.set(parent, k, sum.map(|node| bound(node, entry_name(parent, k), bind)));
            }
            let twice = pj.map(|pj| Node::product(vec![Node::Literal(2.0), pj]));
            let diagonal = add(add(pp, twice), jj);
            let diagonal = diagonal.map(|node| bound(node, entry_name(parent, parent), bind));
            lower.set(parent, parent, diagonal);
        }
        let negated = self.negated(n);
        (0..n * n)
            .map(|position| {
                let (row, column) = (position / n, position % n);
                signed(lower.get(row, column), negated[row] != negated[column])
            })
            .collect()
    }

    /// X ← Aᵀ·X·A for an n × n matrix X given row by row whose rows are generalized forces
    /// and whose columns are coordinates (a derivative ∂τ/∂q), not symmetric: the steps
    /// combine its rows as Aᵀ combines a vector's entries, then its columns likewise.
    pub(crate) fn jacobian(
        &self,
        n: usize,
        entries: Vec<Node>,
        bind: &mut impl FnMut(String, Node) -> Node,
    ) -> Vec<Node> {
        let mut entries: Vec<Option<Node>> = entries.into_iter().map(nonzero).collect();
        // Sᵀ·X on the rows, then X·S on the columns.
        self.combine(n, n, |column, k| (k, column), &mut entries, bind);
        self.combine(n, n, |row, k| (row, k), &mut entries, bind);
        let negated = self.negated(n);
        entries
            .into_iter()
            .enumerate()
            .map(|(position, entry)| signed(entry, negated[position / n] != negated[position % n]))
            .collect()
    }

    /// X ← Aᵀ·X for an n × `columns` matrix X given row by row whose columns are generalized
    /// forces (a derivative ∂τ/∂p): each column maps as a vector does.
    pub(crate) fn forces(
        &self,
        n: usize,
        columns: usize,
        entries: Vec<Node>,
        bind: &mut impl FnMut(String, Node) -> Node,
    ) -> Vec<Node> {
        let mut entries: Vec<Option<Node>> = entries.into_iter().map(nonzero).collect();
        self.combine(columns, columns, |column, k| (k, column), &mut entries, bind);
        let negated = self.negated(n);
        entries
            .into_iter()
            .enumerate()
            .map(|(position, entry)| signed(entry, negated[position / columns.max(1)]))
            .collect()
    }

    /// The steps applied along `lines` lines of a matrix of `columns` columns given row by
    /// row: each step adds the entry of its coordinate to its parent's, the entry of line
    /// `line` and coordinate k being at (row, column) `at(line, k)`. Lines of columns
    /// (`at(c, k) = (k, c)`) make it Sᵀ·X, lines of rows (`at(r, k) = (r, k)`) X·S.
    fn combine(
        &self,
        lines: usize,
        columns: usize,
        at: impl Fn(usize, usize) -> (usize, usize),
        entries: &mut [Option<Node>],
        bind: &mut impl FnMut(String, Node) -> Node,
    ) {
        for (parent, j) in self.carried() {
            for line in 0..lines {
                let ((row, column), (child_row, child_column)) = (at(line, parent), at(line, j));
                let (at_parent, at_child) =
                    (row * columns + column, child_row * columns + child_column);
                let sum = add(entries[at_parent].clone(), entries[at_child].clone());
                entries[at_parent] = sum.map(|node| bound(node, cell_name(row, column), bind));
            }
        }
    }
}

/// `x_4_2`: a mapped entry at row 4, column 2 of a matrix that is not symmetric.
fn cell_name(row: usize, column: usize) -> String {
    format!("x_{row}_{column}")
}

/// The lower triangle of a symmetric matrix; `None` is a zero entry.
struct Lower {
    entries: Vec<Option<Node>>,
}

impl Lower {
    fn new(n: usize, full: Vec<Node>) -> Self {
        let mut entries = Vec::with_capacity(n * (n + 1) / 2);
        for (position, entry) in full.into_iter().enumerate() {
            if position % n <= position / n {
                entries.push(nonzero(entry));
            }
        }
        Lower { entries }
    }

    fn index(row: usize, column: usize) -> usize {
        let (high, low) = if row >= column { (row, column) } else { (column, row) };
        high * (high + 1) / 2 + low
    }

    fn get(&self, row: usize, column: usize) -> Option<Node> {
        self.entries[Self::index(row, column)].clone()
    }

    fn set(&mut self, row: usize, column: usize, entry: Option<Node>) {
        self.entries[Self::index(row, column)] = entry;
    }
}

/// `node` as a value that can be read again: itself if trivial (a sum with a zero term is
/// the other term), else a new `let`.
fn bound(node: Node, name: String, bind: &mut impl FnMut(String, Node) -> Node) -> Node {
    if node.is_trivial() { node } else { bind(name, node) }
}

/// `m_4_2`: the mapped entry of the lower triangle at row 4, column 2.
fn entry_name(row: usize, column: usize) -> String {
    format!("m_{}_{}", row.max(column), row.min(column))
}

fn nonzero(node: Node) -> Option<Node> {
    match node {
        Node::Literal(0.0) => None,
        node => Some(node),
    }
}

/// a + b, where `None` is zero and costs nothing.
fn add(a: Option<Node>, b: Option<Node>) -> Option<Node> {
    match (a, b) {
        (Some(a), Some(b)) => Some(Node::sum(vec![(false, a), (false, b)])),
        (a, None) => a,
        (None, b) => b,
    }
}

fn signed(entry: Option<Node>, negated: bool) -> Node {
    match entry {
        Some(node) if negated => node.negated(),
        Some(node) => node,
        None => Node::Literal(0.0),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::ir::{Local, Operand};

    /// Evaluates the map on numbers: each entry a local whose number is its value's index,
    /// each bound sum recorded, then everything computed back from the records.
    fn evaluate(
        map: &CoordinateMap<'_>,
        n: usize,
        matrix: &[f64],
        vector: &[f64],
    ) -> (Vec<f64>, Vec<f64>) {
        let mut values: Vec<f64> = matrix.iter().chain(vector).copied().collect();
        let atom = |index: usize| Node::read(Operand::Local(Local(index as u32)));
        let mut bind = |_: String, node: Node| {
            let value = value_of(&node, &values);
            values.push(value);
            atom(values.len() - 1)
        };
        let matrix_atoms = (0..n * n).map(atom).collect();
        let vector_atoms = (n * n..n * n + n).map(atom).collect();
        let mapped_matrix = map.matrix(n, matrix_atoms, &mut bind);
        let mapped_vector = map.vector(vector_atoms, &mut bind);
        let read = |nodes: Vec<Node>| nodes.iter().map(|node| value_of(node, &values)).collect();
        (read(mapped_matrix), read(mapped_vector))
    }

    /// The value of a sum or product of locals (the only shapes the map builds).
    fn value_of(node: &Node, values: &[f64]) -> f64 {
        match node {
            Node::Literal(value) => *value,
            Node::Read(Operand::Local(Local(index))) => values[*index as usize],
            Node::Sum(terms) => terms
                .iter()
                .map(|(negative, term)| if *negative { -1.0 } else { 1.0 } * value_of(term, values))
                .sum(),
            Node::Product(factors) => {
                factors.iter().map(|factor| value_of(factor, values)).product()
            }
            Node::Negative(inner) => -value_of(inner, values),
            other => panic!("the map does not build {other:?}"),
        }
    }

    /// A by its definition: p = A·q with the steps applied in order.
    fn change_matrix(steps: &[AngleStep], n: usize) -> Vec<Vec<f64>> {
        (0..n)
            .map(|row| {
                (0..n)
                    .map(|column| {
                        let mut p: Vec<f64> = (0..n).map(|k| f64::from(k == column)).collect();
                        for step in steps {
                            let own =
                                if step.negated { -p[step.coordinate] } else { p[step.coordinate] };
                            p[step.coordinate] = step.parent.map_or(0.0, |parent| p[parent]) + own;
                        }
                        p[row]
                    })
                    .collect()
            })
            .collect()
    }

    #[test]
    fn congruence_on_the_lower_triangle_equals_a_transposed_m_a() {
        // A tree: 2 and 3 hang from 1 (3 negated), 4 from 3, 0 alone and negated, 5 free.
        let steps = [
            AngleStep { coordinate: 0, parent: None, negated: true },
            AngleStep { coordinate: 1, parent: None, negated: false },
            AngleStep { coordinate: 2, parent: Some(1), negated: false },
            AngleStep { coordinate: 3, parent: Some(1), negated: true },
            AngleStep { coordinate: 4, parent: Some(3), negated: false },
        ];
        let n = 6;
        let map = CoordinateMap { steps: &steps };
        // A symmetric M with one zero pair, and a vector.
        let mut m = vec![0.0; n * n];
        for i in 0..n {
            for j in 0..=i {
                let value = if (i, j) == (5, 2) { 0.0 } else { 1.0 + (3 * i + 7 * j) as f64 / 5.0 };
                m[i * n + j] = value;
                m[j * n + i] = value;
            }
        }
        let v: Vec<f64> = (0..n).map(|k| 0.5 - k as f64).collect();
        let (mapped, mapped_vector) = evaluate(&map, n, &m, &v);

        let a = change_matrix(&steps, n);
        for row in 0..n {
            let expected: f64 = (0..n).map(|k| a[k][row] * v[k]).sum();
            assert!((mapped_vector[row] - expected).abs() < 1e-12, "v[{row}]");
            for column in 0..n {
                let expected: f64 = (0..n)
                    .flat_map(|k| (0..n).map(move |l| (k, l)))
                    .map(|(k, l)| a[k][row] * m[k * n + l] * a[l][column])
                    .sum();
                let got = mapped[row * n + column];
                assert!(
                    (got - expected).abs() < 1e-12,
                    "M[{row}][{column}] = {got}, want {expected}"
                );
            }
        }
    }
}
