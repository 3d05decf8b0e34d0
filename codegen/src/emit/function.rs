//! One function item: the signature from the function's arrays and shape, the doc, and the
//! body printed from its program.

use proc_macro2::{Literal, TokenStream};
use quote::quote;

use super::absolute::delegate_item;
use super::names::local;
use super::program::{Naming, States, all_snake_case, block};
use crate::ir::{Body, FunctionIr, Program, Shape};

/// The function item `name`, operands spelled by `naming`, for `n` coordinates.
pub(crate) fn item(
    name: &str,
    function: &FunctionIr,
    naming: &Naming<'_>,
    n: usize,
) -> TokenStream {
    match &function.body {
        Body::Program(program) => printed(name, function, program, naming, n, States::One),
        _ => delegate_item(name, function, n),
    }
}

/// `<name>_lanes`: the function at [`exo_interface::lanes::LANES`] states at once, the same
/// statements with lanes for numbers (a function computed as a whole in another module,
/// like an energy of a model in joint angles, has none).
pub(crate) fn lanes_item(
    name: &str,
    function: &FunctionIr,
    naming: &Naming<'_>,
    n: usize,
) -> Option<TokenStream> {
    let Body::Program(program) = &function.body else { return None };
    Some(printed(&format!("{name}_lanes"), function, program, naming, n, States::Lanes))
}

/// The item of `function`, whose body is `program`.
fn printed(
    name: &str,
    function: &FunctionIr,
    program: &Program,
    naming: &Naming<'_>,
    n: usize,
    states: States,
) -> TokenStream {
    let reads = program.reads();
    let argument =
        |name: &str, used: bool| local(&if used { name.to_string() } else { format!("_{name}") });
    let p = argument("p", reads.parameters);
    let size = Literal::usize_unsuffixed(n);
    let number = match states {
        States::One => quote!(f64),
        States::Lanes => quote!(::exo_interface::lanes::Lanes),
    };
    let arrays = function.arrays.iter().map(|array| {
        let name = argument(array.name(), reads.arrays.contains(array));
        quote!(#name: &[#number; #size])
    });
    let output = shape_type(function.shape, &number);
    let name = local(name);
    let mut doc = documented(function);
    if states == States::Lanes {
        doc.insert(0, String::new());
        doc.insert(
            0,
            "At `exo_interface::lanes::LANES` states at once, each lane one state: the same \
             statements as the one-state function, with lanes for numbers."
                .into(),
        );
    }
    let doc = doc.iter().map(|line| format!(" {line}"));
    let allow = (!all_snake_case(program)).then(|| quote!(#[allow(non_snake_case)]));
    let block = block(program, naming, function.shape, states);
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

/// The return type of a function of `shape` whose entries are `number`s.
fn shape_type(shape: Shape, number: &TokenStream) -> TokenStream {
    let size = Literal::usize_unsuffixed;
    match shape {
        Shape::Scalar => quote!(#number),
        Shape::Vector(n) => {
            let n = size(n);
            quote!([#number; #n])
        }
        Shape::Matrix(..) | Shape::Jacobians { .. } | Shape::Forces { .. } => {
            let (rows, columns) = shape.rows_and_columns();
            let (rows, columns) = (size(rows), size(columns));
            quote!([[#number; #columns]; #rows])
        }
        Shape::System { rows, columns } => {
            let (rows, columns) = (size(rows), size(columns));
            quote!(([[#number; #columns]; #rows], [#number; #rows]))
        }
    }
}
