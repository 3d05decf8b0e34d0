//! `Precomputed`, everything the generated functions read (every parameter, given or
//! derived, and the parameter-only coefficients of the equations), and the function that
//! computes it from the given values. Parameters are looked up, set and validated by the
//! interface's generic `Params`, from the module's `INFO`.

use exo_model_spec::Model;
use proc_macro2::{Ident, Literal, TokenStream};
use quote::quote;

use super::arith::Print;
use super::layout::{Lines, Piece, item_placeholder, placeholder};
use super::names::{identifier, is_snake_case};
use super::program::{Naming, list};
use crate::ir::{Coefficient, Node, Operand, ParamsIr};
use crate::lower::params::parameter_doc;

/// The `Precomputed` struct, one field per parameter and per coefficient (printed as text:
/// a field and its doc for each coefficient make it long).
pub(crate) fn precomputed(model: &Model, coefficients: &[Coefficient]) -> TokenStream {
    let mut lines = Lines::new();
    for doc in [
        "Everything the equations read, computed once from the given parameters: every",
        "parameter, given and derived, and the parameter-only coefficients of the",
        "equations. The functions take it through [`Params`], which dereferences to it.",
    ] {
        lines.line(0, &["/// ", doc]);
    }
    lines.line(0, &["#[derive(Debug, Clone, Copy, PartialEq)]"]);
    if !model.parameters.iter().all(|p| is_snake_case(&p.name)) {
        lines.line(0, &["#[allow(non_snake_case)]"]);
    }
    lines.line(0, &["pub struct Precomputed {"]);
    let mut field = |name: &str, doc: &str| {
        for doc_line in doc.lines() {
            lines.line(4, &["/// ", doc_line]);
        }
        lines.line(4, &["pub ", &identifier(name).to_string(), ": f64,"]);
    };
    for parameter in &model.parameters {
        field(&parameter.name, &parameter_doc(parameter));
    }
    for coefficient in coefficients {
        let doc = format!(
            "Precomputed coefficient `{}`, first read in {}.",
            coefficient.value, coefficient.first_use
        );
        field(&coefficient.field, &doc);
    }
    lines.line(0, &["}"]);
    item_placeholder(lines)
}

/// `fn precompute` of the module's `Equations`: the given values bound by name, the derived
/// parameters in dependency order, then every parameter's value and `Precomputed`.
pub(crate) fn precompute(
    model: &Model,
    params: &ParamsIr,
    coefficients: &[Coefficient],
) -> TokenStream {
    let program = &params.program;
    let parameters: Vec<Ident> = model.parameters.iter().map(|p| identifier(&p.name)).collect();
    let coefficient_fields: Vec<Ident> =
        coefficients.iter().map(|c| identifier(&c.field)).collect();
    let locals: Vec<Ident> = program.locals.iter().map(|name| identifier(name)).collect();
    let naming = Naming {
        parameters: &parameters,
        coefficients: &coefficient_fields,
        locals: &locals,
        inputs: &[],
    };
    let given: Vec<String> =
        params.given.iter().map(|local| locals[local.0 as usize].to_string()).collect();
    let count = Literal::usize_unsuffixed(given.len());
    let mut lines = Lines::new();
    let argument = if given.is_empty() {
        quote!(_given)
    } else {
        lines.line(0, &["let [", &given.join(", "), "] = *given;"]);
        quote!(given)
    };
    let mut near_constant = false;
    for statement in &program.statements {
        if let crate::ir::Statement::Let(local, value) = statement {
            near_constant |= value.has_near_constant();
            let head = format!("let {} = ", locals[local.0 as usize]);
            lines.put(0, &head, &value.piece(&naming), ";");
        }
    }
    let (values, coefficient_values) = program.outputs.split_at(parameters.len());
    let values = values.iter().map(|value| Piece::Text(value.text(&naming))).collect();
    let mut initialisers = Vec::new();
    let initialiser = |field: &Ident, value: &Node| Piece::Field {
        name: format!("{field}: "),
        value: Box::new(value.piece(&naming)),
    };
    for (field, value) in parameters.iter().zip(&program.outputs) {
        initialisers.push(match value {
            Node::Read(Operand::Local(local)) if &locals[local.0 as usize] == field => {
                Piece::Text(field.to_string())
            }
            value => initialiser(field, value),
        });
    }
    for (field, value) in coefficient_fields.iter().zip(coefficient_values) {
        near_constant |= value.has_near_constant();
        initialisers.push(initialiser(field, value));
    }
    let precomputed =
        Piece::List { open: "Precomputed {".into(), items: initialisers, close: "}", padded: true };
    lines.put(0, "", &list("(", vec![list("[", values, "]"), precomputed], ")"), "");
    let block = placeholder(lines);
    let size = Literal::usize_unsuffixed(parameters.len());
    // Derived parameters are the model file's formulas, with its numbers.
    let approx = near_constant.then(|| quote!(#[allow(clippy::approx_constant)]));
    let allow = allow_non_snake_case(program.locals.iter().map(String::as_str));
    quote! {
        #approx
        #allow
        fn precompute(#argument: &[f64; #count]) -> ([f64; #size], Precomputed) #block
    }
}

/// `fn is_finite` of the module's `Equations`: every field of `Precomputed`, one per line,
/// so that a new parameter adds a line and reflows nothing.
pub(crate) fn is_finite(model: &Model, coefficients: &[Coefficient]) -> TokenStream {
    let fields: Vec<Ident> = model
        .parameters
        .iter()
        .map(|p| identifier(&p.name))
        .chain(coefficients.iter().map(|c| identifier(&c.field)))
        .collect();
    let (argument, finite) = if fields.is_empty() {
        (quote!(_p), quote!(true))
    } else {
        (quote!(p), quote!([#(p.#fields),*].iter().all(|value| value.is_finite())))
    };
    quote! {
        fn is_finite(#argument: &Precomputed) -> bool {
            #finite
        }
    }
}

fn allow_non_snake_case<'a>(mut names: impl Iterator<Item = &'a str>) -> TokenStream {
    if names.all(is_snake_case) { quote!() } else { quote!(#[allow(non_snake_case)]) }
}
