//! Results of absolute-angle expressions mapped to the model's coordinates inside the
//! generated function itself: v ← Aᵀ·v and M ← Aᵀ·M·A written as `let`s on the entries.
//!
//! A = S·D is a forest of steps θ_j = θ_parent ± q_j ([`AngleStep`]): S adds each parent's
//! angle to its children's, D flips the signs of the negated coordinates. Sᵀ·M·S keeps M
//! symmetric, so only its lower triangle is computed, one coordinate's row after another
//! from the leaves of the forest up ([`CoordinateMap::matrix`]): each entry is final when
//! it is written and can be stored at once, and what the map holds meanwhile is one row of
//! column sums per open subtree. That is one addition per step and entry, half of what two
//! passes over a stored matrix take, and no entry makes a round trip through memory. D then
//! only decides signs, which cost nothing. Zero entries stay zero without an addition, so
//! sparse mass matrices (floating bases, trees) map for less.

use crate::ir::{Array, Node};
use crate::mechanics::absolute_angles::AngleStep;

/// The change of coordinates p = A·q, for functions whose expressions are in p (their
/// programs start with [`crate::ir::Statement::AbsoluteAngles`] for each argument).
#[derive(Debug, Clone, Copy)]
pub(crate) struct CoordinateMap<'s> {
    pub(crate) steps: &'s [AngleStep],
    /// Whether the matrix of a matrix or system function is in p and mapped by
    /// [`CoordinateMap::matrix`], or is in q already (M from composite bodies,
    /// [`crate::mechanics::composite`]) and taken as it is.
    pub(crate) maps_matrix: bool,
}

/// What [`CoordinateMap::matrix`] reads and writes through: the entries of M in p, asked
/// for as the map first reads them (so that each can be computed just before), and the
/// `let`s of its sums.
pub(crate) trait MatrixSource {
    /// The entry of M at (row, column), either triangle, as a value that can be read more
    /// than once (a variable, a field, a literal, or their negation).
    fn entry(&mut self, row: usize, column: usize) -> Node;

    /// `node` bound to a new `let` named after `base`, as a value to read.
    fn bind(&mut self, base: String, node: Node) -> Node;
}

/// The forest of steps as the matrix map walks it.
struct Forest {
    parent: Vec<Option<usize>>,
    /// Each coordinate's children, in the order of their steps.
    children: Vec<Vec<usize>>,
    /// Every coordinate in post-order: the roots by index, each child's subtree before its
    /// parent.
    order: Vec<usize>,
    /// Each coordinate's position in `order`.
    time: Vec<usize>,
}

impl Forest {
    fn new(n: usize, steps: &[AngleStep]) -> Self {
        let mut parent = vec![None; n];
        let mut children = vec![Vec::new(); n];
        for step in steps {
            parent[step.coordinate] = step.parent;
            if let Some(of) = step.parent {
                children[of].push(step.coordinate);
            }
        }
        let mut order = Vec::with_capacity(n);
        // Depth first with an explicit stack: (coordinate, whether its children are done).
        let mut stack: Vec<(usize, bool)> =
            (0..n).rev().filter(|&k| parent[k].is_none()).map(|k| (k, false)).collect();
        while let Some((k, expanded)) = stack.pop() {
            if expanded {
                order.push(k);
            } else {
                stack.push((k, true));
                stack.extend(children[k].iter().rev().map(|&child| (child, false)));
            }
        }
        let mut time = vec![0; n];
        for (position, &k) in order.iter().enumerate() {
            time[k] = position;
        }
        Forest { parent, children, order, time }
    }

    /// The ancestors of `coordinate`, its parent first.
    fn ancestors(&self, coordinate: usize) -> Vec<usize> {
        std::iter::successors(self.parent[coordinate], |&k| self.parent[k]).collect()
    }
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

    /// M ← Aᵀ·M·A for a symmetric M, whose entries `source` gives one at a time (each pair
    /// once, in the order the map first reads it).
    ///
    /// With sub(i) the coordinate i and those whose angles add to its (its subtree in the
    /// forest of steps), (Sᵀ·M·S)ᵢⱼ = Σ over k in sub(i) and l in sub(j) of M_kl. The
    /// coordinates are taken in post-order, children before parents and each subtree in one
    /// run. For coordinate i, with the coordinates after it called later:
    /// - its column sums C_l = Σ over k in sub(i) of M_kl for the later l: M_il plus its
    ///   children's, so each entry of M is read once, by the first of its row and column;
    /// - its diagonal entry: M_ii, plus each child's diagonal entry and twice its column sum
    ///   at i, plus twice the entry of each pair of children;
    /// - its entries with the later coordinates outside its path to the root: the sums of
    ///   C over their subtrees, all later;
    /// - its entries with its ancestors, up the path: the entry below on the path, plus C at
    ///   the ancestor, plus the ancestor's other children's entries with i (those later are
    ///   the subtree sums above, those before are entries found already).
    ///
    /// So every entry of i's row is final when i is taken, and what is held between two
    /// coordinates is one column sum per open subtree: for a chain one row of values, where
    /// a congruence applied step by step holds partial sums of the whole matrix to its last
    /// step. The additions are as many: one per entry and step.
    pub(crate) fn matrix(&self, n: usize, source: &mut impl MatrixSource) -> Vec<Node> {
        let forest = Forest::new(n, self.steps);
        let mut mapped = Lower::zero(n);
        // The column sums of each coordinate taken whose parent is not yet.
        let mut column_sums: Vec<Vec<Option<Node>>> = vec![Vec::new(); n];
        for (time, &i) in forest.order.iter().enumerate() {
            let later = &forest.order[time + 1..];
            let children = &forest.children[i];
            let mut sums = vec![None; n];
            for &l in later {
                let own = nonzero(source.entry(i, l));
                let sum = children.iter().fold(own, |sum, &c| add(sum, column_sums[c][l].clone()));
                sums[l] = kept(sum, column_name(i, l), source);
            }
            let mut diagonal = nonzero(source.entry(i, i));
            for (position, &c) in children.iter().enumerate() {
                diagonal = add(diagonal, mapped.get(c, c));
                diagonal = add(diagonal, twice(column_sums[c][i].clone()));
                for &d in &children[position + 1..] {
                    diagonal = add(diagonal, twice(mapped.get(c, d)));
                }
            }
            let diagonal = kept(diagonal, entry_name(i, i), source);
            mapped.set(i, i, diagonal.clone());
            let path = forest.ancestors(i);
            let mut subtree_sums = vec![None; n];
            for &j in later.iter().filter(|j| !path.contains(j)) {
                let sum = forest.children[j]
                    .iter()
                    .fold(sums[j].clone(), |sum, &d| add(sum, subtree_sums[d].clone()));
                subtree_sums[j] = kept(sum, entry_name(i, j), source);
                mapped.set(i, j, subtree_sums[j].clone());
            }
            let (mut below, mut entry) = (i, diagonal);
            for &j in &path {
                let mut sum = add(entry, sums[j].clone());
                for &d in forest.children[j].iter().filter(|&&d| d != below) {
                    let other = if forest.time[d] > time {
                        subtree_sums[d].clone()
                    } else {
                        mapped.get(d, i)
                    };
                    sum = add(sum, other);
                }
                entry = kept(sum, entry_name(i, j), source);
                mapped.set(i, j, entry.clone());
                below = j;
            }
            for &c in children {
                column_sums[c] = Vec::new();
            }
            column_sums[i] = sums;
        }
        let negated = self.negated(n);
        (0..n * n)
            .map(|position| {
                let (row, column) = (position / n, position % n);
                signed(mapped.get(row, column), negated[row] != negated[column])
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
    fn zero(n: usize) -> Self {
        Lower { entries: vec![None; n * (n + 1) / 2] }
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

/// A sum of the matrix map as a value that can be read again, bound through `source`.
fn kept(sum: Option<Node>, name: String, source: &mut impl MatrixSource) -> Option<Node> {
    sum.map(|node| bound(node, name, &mut |name, node| source.bind(name, node)))
}

/// `c_4_2`: the sum of column 2 over the subtree of coordinate 4.
fn column_name(coordinate: usize, column: usize) -> String {
    format!("c_{coordinate}_{column}")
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

/// 2·x, where `None` is zero.
fn twice(entry: Option<Node>) -> Option<Node> {
    entry.map(|node| Node::product(vec![Node::Literal(2.0), node]))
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
    use std::collections::BTreeSet;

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
        let mut source = Recorder { n, values: &mut values, read: BTreeSet::new() };
        let mapped_matrix = map.matrix(n, &mut source);
        assert_eq!(source.read.len(), n * (n + 1) / 2, "each pair of M read");
        let mut bind = |_: String, node: Node| {
            let value = value_of(&node, &values);
            values.push(value);
            atom(values.len() - 1)
        };
        let vector_atoms = (n * n..n * n + n).map(atom).collect();
        let mapped_vector = map.vector(vector_atoms, &mut bind);
        let read = |nodes: Vec<Node>| nodes.iter().map(|node| value_of(node, &values)).collect();
        (read(mapped_matrix), read(mapped_vector))
    }

    /// The entries of M as the locals numbered by their places, each sum recorded as a new
    /// local with its value; which pairs were read, to check that none is read twice.
    struct Recorder<'v> {
        n: usize,
        values: &'v mut Vec<f64>,
        read: BTreeSet<(usize, usize)>,
    }

    impl MatrixSource for Recorder<'_> {
        fn entry(&mut self, row: usize, column: usize) -> Node {
            let pair = (row.max(column), row.min(column));
            assert!(self.read.insert(pair), "M[{row}][{column}] read twice");
            Node::read(Operand::Local(Local((row * self.n + column) as u32)))
        }

        fn bind(&mut self, _: String, node: Node) -> Node {
            let value = value_of(&node, self.values);
            self.values.push(value);
            Node::read(Operand::Local(Local((self.values.len() - 1) as u32)))
        }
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

    /// Maps a symmetric M with one zero pair and a vector, on numbers, and checks them
    /// against Aᵀ·M·A and Aᵀ·v computed from A's definition.
    fn check_against_definition(steps: &[AngleStep], n: usize) {
        let map = CoordinateMap { steps, maps_matrix: true };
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

        let a = change_matrix(steps, n);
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
                    (got - expected).abs() < 1e-12 * expected.abs().max(1.0),
                    "M[{row}][{column}] = {got}, want {expected}"
                );
            }
        }
    }

    fn step(coordinate: usize, parent: Option<usize>, negated: bool) -> AngleStep {
        AngleStep { coordinate, parent, negated }
    }

    #[test]
    fn congruence_on_the_lower_triangle_equals_a_transposed_m_a() {
        // A tree: 2 and 3 hang from 1 (3 negated), 4 from 3, 0 alone and negated, 5 free.
        let steps = [
            step(0, None, true),
            step(1, None, false),
            step(2, Some(1), false),
            step(3, Some(1), true),
            step(4, Some(3), false),
        ];
        check_against_definition(&steps, 6);
    }

    #[test]
    fn congruence_of_a_floating_chain_equals_a_transposed_m_a() {
        // Two free coordinates (a floating base's position), then a chain of seven angles.
        let mut steps = vec![step(2, None, false)];
        steps.extend((3..9).map(|k| step(k, Some(k - 1), k == 5)));
        check_against_definition(&steps, 9);
    }

    #[test]
    fn congruence_of_a_bushy_tree_equals_a_transposed_m_a() {
        // Three children under one root, each with a child of its own, the second with two;
        // the steps listed breadth first, so that their order is not the walk's.
        let steps = [
            step(0, None, false),
            step(1, Some(0), false),
            step(2, Some(0), true),
            step(3, Some(0), false),
            step(4, Some(1), false),
            step(5, Some(2), false),
            step(6, Some(2), true),
            step(7, Some(3), false),
        ];
        check_against_definition(&steps, 8);
    }
}
