//! Where a `*_into` function writes its outputs: the caller's arrays it takes (`out`, or
//! `matrix` and `vector` for a system), each entry's place in them, and, in a large
//! function, the statement after which its store goes. A `*_lanes` function stores the same
//! way into arrays of its own, which it returns.
//!
//! A function that stores its outputs at its end holds them all until then. In a large
//! function they are hundreds of values, more than the registers hold, and the compiler
//! spills them to the stack and reads them back for the stores. In a 20-link chain's
//! `mass_matrix_and_bias` (561 statements), storing each entry into the caller's arrays as
//! soon as it is computed cut a third of the call. A small function's outputs fit in the
//! registers, and there the stores next to their values were slower (paper A's
//! `mass_matrix_and_bias`, 21 statements: 1.08 of the call that returns, against 0.91 for
//! the stores at the end).

use proc_macro2::{Literal, TokenStream};
use quote::quote;

use crate::ir::{Array, Node, Operand, Program, Shape, Statement};

/// From how many statements a function stores each entry right after the statement it
/// last reads. Measured on the chains' `mass_matrix_and_bias` (median of 201 interleaved
/// pairs, as a share of the call that returned its arrays): the stores at the end were as
/// fast or faster up to the 241 statements of a 12-link chain (0.98 against 1.08 at 8
/// links, 0.92 against 0.94 at 12), those next to their values from a 16-link chain's 385
/// on (0.85 against 0.98; 0.66 against 0.82 at 20 links).
const STORES_NEXT_TO_VALUES_FROM: usize = 300;

/// The output arrays of a function of `shape`: (name, type, how many entries) of each, in
/// argument order; none for a scalar, which is returned.
pub(crate) fn arrays(shape: Shape) -> Vec<(&'static str, TokenStream, usize)> {
    let size = Literal::usize_unsuffixed;
    let (rows, columns) = shape.rows_and_columns();
    let entries = rows * columns;
    let (rows, columns) = (size(rows), size(columns));
    match shape {
        Shape::Scalar => Vec::new(),
        Shape::Vector(n) => {
            let length = size(n);
            vec![("out", quote!(&mut [f64; #length]), n)]
        }
        Shape::Matrix(..) | Shape::Jacobians { .. } | Shape::Forces { .. } => {
            vec![("out", quote!(&mut [[f64; #columns]; #rows]), entries)]
        }
        Shape::System { rows: count, .. } => vec![
            ("matrix", quote!(&mut [[f64; #columns]; #rows]), entries),
            ("vector", quote!(&mut [f64; #rows]), count),
        ],
    }
}

/// Zeros of the output arrays of `shape` (one array, or a system's two as a pair), each
/// entry spelled `zero`.
pub(crate) fn zeros(shape: Shape, zero: &TokenStream) -> TokenStream {
    let size = Literal::usize_unsuffixed;
    let (rows, columns) = shape.rows_and_columns();
    let (rows, columns) = (size(rows), size(columns));
    match shape {
        Shape::Vector(n) => {
            let n = size(n);
            quote!([#zero; #n])
        }
        Shape::System { .. } => quote!(([[#zero; #columns]; #rows], [#zero; #rows])),
        _ => quote!([[#zero; #columns]; #rows]),
    }
}

/// The place of each output entry, as the text that precedes ` = value;`.
fn targets(shape: Shape) -> Vec<String> {
    let (rows, columns) = shape.rows_and_columns();
    let matrix = |name: &'static str| {
        (0..rows)
            .flat_map(move |row| (0..columns).map(move |column| format!("{name}[{row}][{column}]")))
    };
    match shape {
        Shape::Scalar => Vec::new(),
        Shape::Vector(n) => (0..n).map(|k| format!("out[{k}]")).collect(),
        Shape::Matrix(..) | Shape::Jacobians { .. } | Shape::Forces { .. } => {
            matrix("out").collect()
        }
        Shape::System { rows, .. } => {
            matrix("matrix").chain((0..rows).map(|k| format!("vector[{k}]"))).collect()
        }
    }
}

/// The stores of a large program's outputs, each as (place, value), grouped by where they
/// go: `stores[0]` before the first statement, `stores[k + 1]` right after statement k.
pub(crate) type Stores<'p> = Vec<Vec<(String, &'p Node)>>;

/// The stores of `program`'s outputs next to their values, if it is large enough for that to
/// pay; `None` for a small program, which stores them all at its end (or a scalar, which
/// returns its value).
pub(crate) fn next_to_values(program: &Program, shape: Shape) -> Option<Stores<'_>> {
    let statements = program.statements.len();
    if statements < STORES_NEXT_TO_VALUES_FROM || shape == Shape::Scalar {
        return None;
    }
    let mut placed = vec![Vec::new(); statements + 1];
    let defined = definitions(program);
    for (target, output) in targets(shape).into_iter().zip(&program.outputs) {
        placed[last_read(output, &defined, program)].push((target, output));
    }
    Some(placed)
}

/// The position (as [`next_to_values`] counts) after the last statement that defines a value
/// `node` reads; 0 if it reads none.
fn last_read(node: &Node, defined: &[usize], program: &Program) -> usize {
    let mut operands = Vec::new();
    node.operands(&mut operands);
    let mapped = |array: Array| {
        program
            .statements
            .iter()
            .rposition(|statement| matches!(statement, Statement::AbsoluteAngles(a) if *a == array))
            .map_or(0, |k| k + 1)
    };
    operands
        .into_iter()
        .map(|operand| match operand {
            Operand::Local(local) => defined.get(local.0 as usize).copied().unwrap_or(0),
            Operand::Input(array, _) => mapped(array),
            Operand::Parameter(_) | Operand::Coefficient(_) | Operand::Pi => 0,
        })
        .max()
        .unwrap_or(0)
}

/// For each local, the position after the last statement that defines it.
fn definitions(program: &Program) -> Vec<usize> {
    let mut defined = vec![0; program.locals.len()];
    let mut define = |local: &crate::ir::Local, position: usize| {
        if let Some(slot) = defined.get_mut(local.0 as usize) {
            *slot = position;
        }
    };
    for (k, statement) in program.statements.iter().enumerate() {
        match statement {
            Statement::Let(target, _) => define(target, k + 1),
            Statement::SinCos { sin, cos, .. } => {
                [sin, cos].into_iter().flatten().for_each(|value| define(value, k + 1))
            }
            Statement::SinCosBatch(angles) => angles
                .iter()
                .flat_map(|(_, sin, cos)| [sin, cos])
                .flatten()
                .for_each(|value| define(value, k + 1)),
            Statement::AbsoluteAngles(_) => {}
        }
    }
    defined
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::ir::Local;

    /// A program of `count` statements, each a `let` of a number except statement 3, which
    /// maps `q` to absolute angles, with `outputs`.
    fn program(count: usize, outputs: Vec<Node>) -> Program {
        let mut program = Program { outputs, ..Program::default() };
        for k in 0..count {
            let local = program.push_local(format!("v_{k}"));
            program.statements.push(if k == 3 {
                Statement::AbsoluteAngles(Array::Q)
            } else {
                Statement::Let(local, Node::Literal(k as f64))
            });
        }
        program
    }

    fn local(k: u32) -> Node {
        Node::read(Operand::Local(Local(k)))
    }

    /// Where each output of a vector-valued `program` is stored.
    fn positions(program: &Program) -> Option<Vec<usize>> {
        let stores = next_to_values(program, Shape::Vector(program.outputs.len()))?;
        let mut positions = vec![usize::MAX; program.outputs.len()];
        for (position, placed) in stores.iter().enumerate() {
            for (target, _) in placed {
                let index: usize = target["out[".len()..target.len() - 1].parse().ok()?;
                positions[index] = position;
            }
        }
        Some(positions)
    }

    #[test]
    fn each_store_of_a_large_function_follows_the_last_statement_it_reads() {
        let outputs = vec![
            local(10),
            Node::read(Operand::Parameter(0)),
            Node::sum(vec![(false, local(250)), (false, local(5))]),
            Node::read(Operand::Input(Array::Q, 1)),
            Node::read(Operand::Input(Array::Qd, 1)),
            Node::product(vec![local(299), Node::read(Operand::Parameter(1))]),
        ];
        let large = program(300, outputs.clone());
        // After the statement that defines what it reads (statement k is position k + 1);
        // a parameter before every statement; q after its change to absolute angles, the
        // rates (bound before the statements) at the start.
        assert_eq!(positions(&large), Some(vec![11, 0, 251, 4, 0, 300]));
        // A small function stores everything at its end.
        assert_eq!(positions(&program(299, outputs)), None);
    }
}
