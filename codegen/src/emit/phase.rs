//! One phase submodule (`pub mod stance { … }`): the phase's functions (the names behind
//! their indices are in `INFO`'s phase).

use proc_macro2::TokenStream;
use quote::quote;

use super::constants::doc_lines;
use super::function::{item, lanes_item};
use super::module::lanes_phase_functions;
use super::names::{identifier, is_snake_case};
use super::program::Naming;
use crate::ir::PhaseIr;

/// The phase submodule (`pub mod stance { … }`).
pub(crate) fn module(phase: &PhaseIr, naming: &Naming<'_>, n: usize) -> TokenStream {
    let mut items: Vec<TokenStream> = phase
        .functions
        .iter()
        .map(|(key, function)| item(key.name(), function, naming, n))
        .collect();
    // The functions that also evaluate several states at once.
    for (key, function) in lanes_phase_functions(phase) {
        items.extend(lanes_item(key.name(), function, naming, n));
    }
    let doc = doc_lines(&phase.doc);
    let allow = (!is_snake_case(&phase.name)).then(|| quote!(#[allow(non_snake_case)]));
    let module = identifier(&phase.name);
    quote! {
        #doc
        #allow
        pub mod #module {
            use super::Params;

            #(#items)*
        }
    }
}
