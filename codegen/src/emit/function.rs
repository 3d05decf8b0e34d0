//! One function item: the signature from the function's arrays and shape, the doc, and the
//! body printed from its program.

use proc_macro2::{Literal, TokenStream};
use quote::quote;

use super::absolute::delegate_item;
use super::names::local;
use super::program::{LANES_TOKEN, Naming, Outputs, States, all_snake_case, block};
use super::stores;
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
    // A lanes function makes its constant lanes with the `Wide` it is given.
    let wide = local(LANES_TOKEN);
    let token = match states {
        States::One => quote!(),
        States::Lanes => quote!(#wide: ::exo_interface::lanes::Wide,),
    };
    if states == States::Lanes {
        doc.insert(0, String::new());
        doc.insert(
            0,
            "At `exo_interface::lanes::LANES` states at once, each lane one state: the same \
             statements as the one-state function, with lanes for numbers (`wide` makes the \
             constant ones)."
                .into(),
        );
    }
    let allow = (!all_snake_case(program)).then(|| quote!(#[allow(non_snake_case)]));
    let doc: Vec<String> = doc.iter().map(|line| format!(" {line}")).collect();
    let outputs = stores::arrays(function.shape);
    if outputs.is_empty() {
        let body = block(program, naming, function.shape, states, Outputs::Returned);
        return quote! {
            #(#[doc = #doc])*
            #allow
            pub fn #name(#token #p: &Params, #(#arrays),*) -> #output #body
        };
    }
    let names: Vec<_> = outputs.iter().map(|(name, _, _)| local(name)).collect();
    let (pattern, returned) = match names.as_slice() {
        [out] => (quote!(mut #out), quote!(#out)),
        _ => (quote!((#(mut #names),*)), quote!((#(#names),*))),
    };
    let body = block(program, naming, function.shape, states, Outputs::Stored);
    if states == States::Lanes {
        // A lanes function stores into arrays of its own as `_into` does into the caller's (a
        // large one each entry next to its value, so that the entries, four numbers each, do
        // not stay live to its end). It is inlined where the batch calls it, in code compiled
        // for AVX2 (`evaluate_lanes`), which an ordinary call would not be.
        let zeros = stores::zeros(function.shape, &quote!(#wide.splat(0.0)));
        let borrowed = outputs.iter().map(|(name, _, entries)| {
            let (place, array) = (argument(name, *entries > 0), local(name));
            quote!(let #place = &mut #array;)
        });
        return quote! {
            #(#[doc = #doc])*
            #allow
            #[inline(always)]
            pub fn #name(#token #p: &Params, #(#arrays),*) -> #output {
                let #pattern = #zeros;
                {
                    #(#borrowed)*
                    #body
                }
                #returned
            }
        };
    }
    // The body writes into the caller's arrays (`<name>_into`, what the interface calls);
    // the function of the name returns arrays of its own.
    let into = local(&format!("{name}_into"));
    let what = match outputs.as_slice() {
        [(out, _, _)] => format!("array `{out}`"),
        _ => "arrays `matrix` and `vector`".to_string(),
    };
    let into_doc =
        format!(" [`{name}`] written into the caller's {what}, each entry where it returns it.");
    let output_arguments = outputs.iter().map(|(name, kind, entries)| {
        let name = argument(name, *entries > 0);
        quote!(#name: #kind)
    });
    let passed = function.arrays.iter().map(|array| local(array.name()));
    let typed_arrays = function.arrays.iter().map(|array| {
        let name = local(array.name());
        quote!(#name: &[f64; #size])
    });
    let zeros = stores::zeros(function.shape, &quote!(0.0));
    quote! {
        #(#[doc = #doc])*
        #[inline]
        pub fn #name(p: &Params, #(#typed_arrays),*) -> #output {
            let #pattern = #zeros;
            #into(p, #(#passed,)* #(&mut #names),*);
            #returned
        }

        #[doc = #into_doc]
        #allow
        pub fn #into(#p: &Params, #(#arrays,)* #(#output_arguments),*) #body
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
