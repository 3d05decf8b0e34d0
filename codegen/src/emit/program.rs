//! A program ([`Program`]) as a Rust block: the inputs bound by name, the statements as
//! `let`s, the batched trig call, and the outputs laid out in the function's shape.

use proc_macro2::{Ident, Literal, TokenStream};
use quote::quote;

use super::arith::Print;
use super::names::{identifier, local};
use crate::ir::{ABSOLUTE_MODULE, Array, Local, Operand, Program, Shape, Statement};

/// `{ inputs; statements; returned }` with operands spelled by `naming`.
pub(crate) fn block(program: &Program, naming: &Naming<'_>, shape: Shape) -> TokenStream {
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
            if read.contains(&(array, index)) { quote!(#name) } else { quote!(_) }
        });
        quote!([#(#elements),*])
    };
    let mapped = program.mapped_arrays();
    let bindings = program
        .inputs
        .iter()
        .filter(|(array, _)| !mapped.contains(array) && read.iter().any(|(a, _)| a == array));
    let bindings = bindings.map(|(array, _)| {
        let (pattern, argument) = (pattern(*array), local(array.name()));
        quote!(let #pattern = *#argument;)
    });
    let statements = program.statements.iter().map(|statement| match statement {
        Statement::AbsoluteAngles(array) => {
            let (pattern, module, argument) =
                (pattern(*array), local(ABSOLUTE_MODULE), local(array.name()));
            quote!(let #pattern = #module::angles(#argument);)
        }
        statement => statement_tokens(statement, &naming),
    });
    let entries: Vec<TokenStream> =
        program.outputs.iter().map(|output| output.tokens(&naming)).collect();
    let returned = arrange(shape, &entries);
    quote!({ #(#bindings)* #(#statements)* #returned })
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
    pub(crate) fn operand(&self, operand: Operand) -> TokenStream {
        match operand {
            Operand::Parameter(index) => {
                let field = &self.parameters[index];
                quote!(p.#field)
            }
            Operand::Coefficient(number) => {
                let field = &self.coefficients[number];
                quote!(p.#field)
            }
            Operand::Input(array, index) => {
                let named = self.inputs.iter().find(|(a, _)| *a == array);
                if let Some(name) = named.and_then(|(_, names)| names.get(index)) {
                    return quote!(#name);
                }
                let array = local(array.name());
                let index = Literal::usize_unsuffixed(index);
                quote!(#array[#index])
            }
            Operand::Local(name) => {
                let name = &self.locals[name.0 as usize];
                quote!(#name)
            }
            Operand::Pi => quote!(core::f64::consts::PI),
        }
    }
}

fn statement_tokens(statement: &Statement, naming: &Naming<'_>) -> TokenStream {
    let name = |local: &Local| naming.locals[local.0 as usize].clone();
    match statement {
        Statement::Let(target, value) => {
            let target = name(target);
            let value = value.tokens(naming);
            quote!(let #target = #value;)
        }
        Statement::SinCos { angle, sin, cos } => {
            let call = |method| angle.clone().method(method).tokens(naming);
            use crate::ir::Method;
            match (sin.as_ref().map(name), cos.as_ref().map(name)) {
                (Some(s), Some(c)) => {
                    let call = angle.sin_cos_tokens(naming);
                    quote!(let (#s, #c) = #call;)
                }
                (Some(s), None) => {
                    let call = call(Method::Sin);
                    quote!(let #s = #call;)
                }
                (None, Some(c)) => {
                    let call = call(Method::Cos);
                    quote!(let #c = #call;)
                }
                (None, None) => quote!(),
            }
        }
        Statement::SinCosBatch(angles) => {
            let pattern = |value: &Option<Local>| match value {
                Some(value) => {
                    let value = name(value);
                    quote!(#value)
                }
                None => quote!(_),
            };
            let sines = angles.iter().map(|(_, sin, _)| pattern(sin));
            let cosines = angles.iter().map(|(_, _, cos)| pattern(cos));
            let angles = angles.iter().map(|(angle, _, _)| angle.tokens(naming));
            quote! {
                let ([#(#sines),*], [#(#cosines),*]) =
                    ::exo_interface::kernel::sin_cos_batch([#(#angles),*]);
            }
        }
        // Printed by `block`, which binds the mapped array's names.
        Statement::AbsoluteAngles(_) => quote!(),
    }
}

/// The entries laid out in the shape.
fn arrange(shape: Shape, entries: &[TokenStream]) -> TokenStream {
    // Row by row; a matrix without columns is still `rows` empty rows.
    let matrix = |rows: usize, columns: usize, entries: &[TokenStream]| {
        let rows = (0..rows).map(|row| {
            let row = entries.get(row * columns..(row + 1) * columns).unwrap_or_default();
            quote!([#(#row),*])
        });
        quote!([#(#rows),*])
    };
    match shape {
        Shape::Scalar => entries.first().cloned().unwrap_or_else(|| quote!(0.0)),
        Shape::Vector(_) => quote!([#(#entries),*]),
        Shape::Matrix(..) | Shape::Jacobians { .. } | Shape::Forces { .. } => {
            let (rows, columns) = shape.rows_and_columns();
            matrix(rows, columns, entries)
        }
        Shape::System { rows, columns } => {
            let (matrix_entries, rhs) = entries.split_at((rows * columns).min(entries.len()));
            let matrix = matrix(rows, columns, matrix_entries);
            quote!((#matrix, [#(#rhs),*]))
        }
    }
}
