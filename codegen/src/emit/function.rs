//! One function item: the signature from the function's arrays and shape, the doc, and the
//! body printed from its program.

use proc_macro2::{Literal, TokenStream};
use quote::quote;

use super::absolute::delegate_item;
use super::names::local;
use super::program::{Naming, all_snake_case, block};
use crate::ir::{Body, FunctionIr, Shape};

/// The function item `name`, operands spelled by `naming`, for `n` coordinates.
pub(crate) fn item(
    name: &str,
    function: &FunctionIr,
    naming: &Naming<'_>,
    n: usize,
) -> TokenStream {
    let Body::Program(program) = &function.body else {
        return delegate_item(name, function, n);
    };
    let reads = program.reads();
    let argument =
        |name: &str, used: bool| local(&if used { name.to_string() } else { format!("_{name}") });
    let p = argument("p", reads.parameters);
    let size = Literal::usize_unsuffixed(n);
    let arrays = function.arrays.iter().map(|array| {
        let name = argument(array.name(), reads.arrays.contains(array));
        quote!(#name: &[f64; #size])
    });
    let output = shape_type(function.shape);
    let name = local(name);
    let doc = documented(function);
    let doc = doc.iter().map(|line| format!(" {line}"));
    let allow = (!all_snake_case(program)).then(|| quote!(#[allow(non_snake_case)]));
    let block = block(program, naming, function.shape);
    quote! {
        #(#[doc = #doc])*
        #allow
        pub fn #name(#p: &Params, #(#arrays),*) -> #output #block
    }
}

/// The function's doc with a last paragraph that says what its arguments are.
pub(crate) fn documented(function: &FunctionIr) -> Vec<String> {
    let mut doc = function.doc.clone();
    let inputs: Vec<String> = function
        .arrays
        .iter()
        .map(|array| format!("`{}` the {}", array.name(), array.doc()))
        .collect();
    if !inputs.is_empty() {
        doc.push(String::new());
        doc.push(format!("Arguments: `p` the parameters, {}.", inputs.join(", ")));
    }
    doc
}

fn shape_type(shape: Shape) -> TokenStream {
    let size = Literal::usize_unsuffixed;
    match shape {
        Shape::Scalar => quote!(f64),
        Shape::Vector(n) => {
            let n = size(n);
            quote!([f64; #n])
        }
        Shape::Matrix(..) | Shape::Jacobians { .. } | Shape::Forces { .. } => {
            let (rows, columns) = shape.rows_and_columns();
            let (rows, columns) = (size(rows), size(columns));
            quote!([[f64; #columns]; #rows])
        }
        Shape::System { rows, columns } => {
            let (rows, columns) = (size(rows), size(columns));
            quote!(([[f64; #columns]; #rows], [f64; #rows]))
        }
    }
}
