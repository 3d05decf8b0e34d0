//! A program ([`Program`]) as a Rust block: the inputs bound by name, the statements as
//! `let`s, the batched trig call, and the outputs laid out in the function's shape. The
//! block is printed as text (`layout`), the bulk of a module's source.

use proc_macro2::{Ident, TokenStream};

use super::arith::Print;
use super::layout::{INDENT, Lines, Piece, placeholder};
use super::names::{identifier, local};
use crate::ir::{ABSOLUTE_MODULE, Array, Local, Operand, Program, Shape, Statement};

/// How many states a printed function evaluates: one (`f64`), or several at once
/// (`exo_interface::lanes::Lanes`, the same statements with lanes for numbers).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum States {
    One,
    Lanes,
}

/// The argument of a `*_lanes` function that makes its constant lanes (an
/// `exo_interface::lanes::Wide`).
pub(crate) const LANES_TOKEN: &str = "wide";

/// What a printed block does with its outputs: returns them (laid out in the function's
/// shape), or stores them into the output arrays a `*_into` function takes
/// ([`super::stores`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Outputs {
    Returned,
    Stored,
}

/// `{ inputs; statements; returned }` (or with the outputs stored) with operands spelled by
/// `naming`, for `states`.
pub(crate) fn block(
    program: &Program,
    naming: &Naming<'_>,
    shape: Shape,
    states: States,
    outputs: Outputs,
) -> TokenStream {
    let locals: Vec<Ident> = program.locals.iter().map(|name| identifier(name)).collect();
    let inputs: Vec<(Array, Vec<Ident>)> = program
        .inputs
        .iter()
        .map(|(array, names)| (*array, names.iter().map(|name| identifier(name)).collect()))
        .collect();
    let naming = Naming { locals: &locals, inputs: &inputs, ..*naming };
    let read = program.inputs_read();
    let pattern = |array: Array| {
        let names = inputs.iter().find(|(a, _)| *a == array).map(|(_, names)| names);
        let elements = names.into_iter().flatten().enumerate().map(|(index, name)| {
            if read.contains(&(array, index)) { name.to_string() } else { "_".to_string() }
        });
        format!("[{}]", elements.collect::<Vec<_>>().join(", "))
    };
    let mut lines = Lines::new();
    let mapped = program.mapped_arrays();
    let bound = program
        .inputs
        .iter()
        .filter(|(array, _)| !mapped.contains(array) && read.iter().any(|(a, _)| a == array));
    for (array, _) in bound {
        lines.line(0, &["let ", &pattern(*array), " = *", array.name(), ";"]);
    }
    let varying = Varying::of(program);
    let stores = match outputs {
        Outputs::Stored => super::stores::next_to_values(program, shape),
        Outputs::Returned => None,
    };
    let store = |position: usize, lines: &mut Lines| {
        for (target, value) in stores.iter().filter_map(|stores| stores.get(position)).flatten() {
            let value =
                varying.splatted(value, &naming, states).unwrap_or_else(|| value.piece(&naming));
            lines.put(0, &format!("{target} = "), &value, ";");
        }
    };
    store(0, &mut lines);
    for (k, statement) in program.statements.iter().enumerate() {
        match statement {
            Statement::AbsoluteAngles(array) => {
                let call = format!("{ABSOLUTE_MODULE}::angles({});", array.name());
                lines.line(0, &["let ", &pattern(*array), " = ", &call]);
            }
            statement => write_statement(statement, &naming, &varying, states, &mut lines),
        }
        store(k + 1, &mut lines);
    }
    if stores.is_some() {
        return placeholder(lines);
    }
    // In lanes, an output that does not depend on the state (a zero, a parameter) is the
    // same in every lane.
    let entries: Vec<Piece> = program
        .outputs
        .iter()
        .map(|output| {
            varying.splatted(output, &naming, states).unwrap_or_else(|| output.piece(&naming))
        })
        .collect();
    match (outputs, shape) {
        (Outputs::Returned, _) => lines.put(0, "", &arrange(shape, entries), ""),
        // A small function stores its outputs at its end, laid out as it would return them;
        // an array without entries (`_out`) has nothing to store.
        (Outputs::Stored, Shape::System { rows, columns }) => {
            let mut matrix = entries;
            let vector = matrix.split_off((rows * columns).min(matrix.len()));
            if !matrix.is_empty() {
                lines.put(0, "*matrix = ", &arrange(Shape::Matrix(rows, columns), matrix), ";");
            }
            if !vector.is_empty() {
                lines.put(0, "*vector = ", &list("[", vector, "]"), ";");
            }
        }
        (Outputs::Stored, _) if entries.is_empty() => {}
        (Outputs::Stored, _) => lines.put(0, "*out = ", &arrange(shape, entries), ";"),
    }
    placeholder(lines)
}

/// Whether every local is a snake-case name (else the function needs an allowance).
pub(crate) fn all_snake_case(program: &Program) -> bool {
    program.locals.iter().all(|name| super::names::is_snake_case(name))
}

/// How operands are spelled in Rust.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Naming<'a> {
    /// The `Precomputed` field of each parameter, in model order.
    pub(crate) parameters: &'a [Ident],
    /// The `Precomputed` field of each coefficient, by number.
    pub(crate) coefficients: &'a [Ident],
    /// The locals of the program being printed, by [`Local`].
    pub(crate) locals: &'a [Ident],
    /// The names of its inputs (an array without names is read by index, `q[3]`).
    pub(crate) inputs: &'a [(Array, Vec<Ident>)],
}

impl Naming<'_> {
    /// The operand as Rust, appended to `out`.
    pub(crate) fn write_operand(&self, operand: Operand, out: &mut String) {
        use std::fmt::Write;
        // Writing into a `String` cannot fail.
        let _ = match operand {
            Operand::Parameter(index) => write!(out, "p.{}", self.parameters[index]),
            Operand::Coefficient(number) => write!(out, "p.{}", self.coefficients[number]),
            Operand::Input(array, index) => {
                let named = self.inputs.iter().find(|(a, _)| *a == array);
                match named.and_then(|(_, names)| names.get(index)) {
                    Some(name) => write!(out, "{name}"),
                    None => write!(out, "{}[{index}]", local(array.name())),
                }
            }
            Operand::Local(name) => write!(out, "{}", self.locals[name.0 as usize]),
            Operand::Pi => write!(out, "core::f64::consts::PI"),
        };
    }
}

/// Which locals depend on the state (the inputs): in lanes they are lanes, the others
/// numbers.
struct Varying {
    locals: Vec<bool>,
}

impl Varying {
    fn of(program: &Program) -> Varying {
        let mut varying = Varying { locals: vec![false; program.locals.len()] };
        for statement in &program.statements {
            match statement {
                Statement::Let(target, value) => {
                    let reads = varying.reads(value);
                    varying.set(target, reads);
                }
                Statement::SinCos { angle, sin, cos } => {
                    let reads = varying.reads(angle);
                    for value in [sin, cos].into_iter().flatten() {
                        varying.set(value, reads);
                    }
                }
                Statement::SinCosBatch(angles) => {
                    for (angle, sin, cos) in angles {
                        let reads = varying.reads(angle);
                        for value in [sin, cos].into_iter().flatten() {
                            varying.set(value, reads);
                        }
                    }
                }
                // Its names are inputs.
                Statement::AbsoluteAngles(_) => {}
            }
        }
        varying
    }

    fn set(&mut self, local: &Local, varies: bool) {
        if let Some(slot) = self.locals.get_mut(local.0 as usize) {
            *slot = varies;
        }
    }

    /// In lanes, a value that does not depend on the state (a zero, a parameter, a constant
    /// angle) as `wide.splat(value)`, the same in every lane; `None` for any other.
    fn splatted(
        &self,
        node: &crate::ir::Node,
        naming: &Naming<'_>,
        states: States,
    ) -> Option<Piece> {
        (states == States::Lanes && !self.reads(node))
            .then(|| Piece::Text(format!("{LANES_TOKEN}.splat({})", node.text(naming))))
    }

    /// Whether `node` reads an input or a local that does.
    fn reads(&self, node: &crate::ir::Node) -> bool {
        use crate::ir::{Method, Node};
        match node {
            Node::Literal(_) => false,
            Node::Read(Operand::Input(..)) => true,
            Node::Read(Operand::Local(local)) => {
                self.locals.get(local.0 as usize).copied().unwrap_or(true)
            }
            Node::Read(_) => false,
            Node::Sum(terms) => terms.iter().any(|(_, term)| self.reads(term)),
            Node::Product(factors) => factors.iter().any(|factor| self.reads(factor)),
            Node::Quotient(numerator, denominator) => {
                self.reads(numerator) || self.reads(denominator)
            }
            Node::Negative(inner) => self.reads(inner),
            Node::Method { receiver, method } => {
                self.reads(receiver)
                    || matches!(method, Method::Powf(exponent) if self.reads(exponent))
            }
        }
    }
}

fn write_statement(
    statement: &Statement,
    naming: &Naming<'_>,
    varying: &Varying,
    states: States,
    lines: &mut Lines,
) {
    let name = |local: &Local| naming.locals[local.0 as usize].to_string();
    match statement {
        Statement::Let(target, value) => {
            lines.put(0, &format!("let {} = ", name(target)), &value.piece(naming), ";");
        }
        Statement::SinCos { angle, sin, cos } => {
            let call = |method| angle.clone().method(method).text(naming);
            use crate::ir::Method;
            match (sin.as_ref().map(name), cos.as_ref().map(name)) {
                (Some(s), Some(c)) => {
                    lines.line(
                        0,
                        &["let (", &s, ", ", &c, ") = ", &angle.sin_cos_text(naming), ";"],
                    );
                }
                (Some(s), None) => lines.line(0, &["let ", &s, " = ", &call(Method::Sin), ";"]),
                (None, Some(c)) => lines.line(0, &["let ", &c, " = ", &call(Method::Cos), ";"]),
                (None, None) => {}
            }
        }
        Statement::SinCosBatch(angles) => {
            let pattern = |value: &Option<Local>| value.as_ref().map_or("_".to_string(), name);
            let sines: Vec<String> = angles.iter().map(|(_, sin, _)| pattern(sin)).collect();
            let cosines: Vec<String> = angles.iter().map(|(_, _, cos)| pattern(cos)).collect();
            let text = |names: Vec<String>| names.into_iter().map(Piece::Text).collect();
            let patterns = [list("[", text(sines), "]"), list("[", text(cosines), "]")];
            // In lanes, every angle is lanes (a constant one the same in each).
            let angles = angles.iter().map(|(angle, _, _)| {
                varying
                    .splatted(angle, naming, states)
                    .unwrap_or_else(|| Piece::Text(angle.text(naming)))
            });
            let kernel = match states {
                States::One => "::exo_interface::kernel::sin_cos_batch([",
                States::Lanes => "::exo_interface::lanes::sin_cos_batch([",
            };
            let call = list(kernel, angles.collect(), "])");
            let head = format!("let ({}, {}) = ", patterns[0].flat(), patterns[1].flat());
            if lines.fits(0, &format!("{head}{kernel}")) {
                lines.put(0, &head, &call, ";");
            } else {
                // The patterns on lines of their own, then the call.
                lines.line(0, &["let ("]);
                for pattern in &patterns {
                    lines.put(INDENT, "", pattern, ",");
                }
                lines.put(0, ") = ", &call, ";");
            }
        }
        // Printed by `block`, which binds the mapped array's names.
        Statement::AbsoluteAngles(_) => {}
    }
}

/// `open items close`.
pub(crate) fn list(open: &str, items: Vec<Piece>, close: &'static str) -> Piece {
    Piece::List { open: open.to_string(), items, close, padded: false }
}

/// The entries laid out in the shape.
fn arrange(shape: Shape, mut entries: Vec<Piece>) -> Piece {
    // Row by row; a matrix without columns is still `rows` empty rows.
    let matrix = |rows: usize, columns: usize, entries: &mut std::vec::IntoIter<Piece>| {
        let rows = (0..rows).map(|_| list("[", entries.by_ref().take(columns).collect(), "]"));
        list("[", rows.collect(), "]")
    };
    match shape {
        Shape::Scalar => {
            if entries.is_empty() {
                Piece::Text("0.0".into())
            } else {
                entries.swap_remove(0)
            }
        }
        Shape::Vector(_) => list("[", entries, "]"),
        Shape::Matrix(..) | Shape::Jacobians { .. } | Shape::Forces { .. } => {
            let (rows, columns) = shape.rows_and_columns();
            matrix(rows, columns, &mut entries.into_iter())
        }
        Shape::System { rows, columns } => {
            let mut entries = entries.into_iter();
            let matrix = matrix(rows, columns, &mut entries);
            list("(", vec![matrix, list("[", entries.collect(), "]")], ")")
        }
    }
}
