//! The `absolute_angles` submodule of a model in relative angles: the change of coordinates
//! (`angles`, p = A·q, also ṗ = A·q̇; `forces_to_coordinates`, v ← Aᵀ·v;
//! `matrix_to_coordinates`, M ← Aᵀ·M·A) and the functions in p; and the model module's
//! energies, which call the absolute-angle ones.

use proc_macro2::{Literal, TokenStream};
use quote::quote;

use super::constants::doc_lines;
use super::function::{documented, item};
use super::names::local;
use super::program::Naming;
use crate::ir::{ABSOLUTE_MODULE as MODULE, AbsoluteIr, FunctionIr};
use crate::mechanics::absolute_angles::AngleStep;

/// The `absolute_angles` submodule: the change of coordinates and the functions in p.
pub(crate) fn module(absolute: &AbsoluteIr, naming: &Naming<'_>, n: usize) -> TokenStream {
    let change = Change { steps: &absolute.steps, n };
    let mut items = change.items();
    items
        .extend(absolute.inner.iter().map(|(key, function)| item(key.name(), function, naming, n)));
    let module = local(MODULE);
    let doc = doc_lines(&[
        "The mass matrix, biases and energies in absolute coordinates p = A·q: the model's \
         coordinates with each angle coordinate's place taken by the absolute angle of the \
         body it turns. The functions of the same names in the parent module map q to p, \
         call these and map the result back (M_q = Aᵀ·M_p·A, h_q = Aᵀ·h_p), which is exact \
         because A is constant; in p the bodies couple pairwise, so the equations are short."
            .into(),
        String::new(),
        format!("p, in the order of `q`: {}.", absolute.coordinates),
    ]);
    quote! {
        #doc
        pub mod #module {
            use super::Params;

            #(#items)*
        }
    }
}

/// A model-module energy: map the state and call the absolute-angle one (an energy is a
/// scalar, so nothing maps back).
pub(crate) fn delegate_item(name: &str, function: &FunctionIr, n: usize) -> TokenStream {
    let module = local(MODULE);
    let name = local(name);
    let size = Literal::usize_unsuffixed(n);
    let arguments = function.arrays.iter().map(|array| {
        let array = local(array.name());
        quote!(&#module::angles(#array))
    });
    let doc = doc_lines(&documented(function));
    let arrays = function.arrays.iter().map(|array| {
        let array = local(array.name());
        quote!(#array: &[f64; #size])
    });
    quote! {
        #doc
        pub fn #name(p: &Params, #(#arrays),*) -> f64 {
            #module::#name(p, #(#arguments),*)
        }
    }
}

/// The change of coordinates p = A·q as emitted code.
struct Change<'s> {
    steps: &'s [AngleStep],
    n: usize,
}

impl Change<'_> {
    /// `angles`, `forces_to_coordinates` and `matrix_to_coordinates`.
    fn items(&self) -> Vec<TokenStream> {
        let n = Literal::usize_unsuffixed(self.n);
        let index = |i: usize| Literal::usize_unsuffixed(i);
        let forward = self.steps.iter().map(|step| {
            let j = index(step.coordinate);
            match (step.parent.map(index), step.negated) {
                (Some(parent), false) => quote!(theta[#j] = theta[#j] + theta[#parent];),
                (Some(parent), true) => quote!(theta[#j] = theta[#parent] - theta[#j];),
                (None, true) => quote!(theta[#j] = -theta[#j];),
                (None, false) => quote!(),
            }
        });
        let carried: Vec<(Literal, Literal)> = self
            .steps
            .iter()
            .rev()
            .filter_map(|step| Some((index(step.parent?), index(step.coordinate))))
            .collect();
        let negated: Vec<Literal> = self
            .steps
            .iter()
            .filter(|step| step.negated)
            .map(|step| index(step.coordinate))
            .collect();
        let vector_sums = carried.iter().map(|(parent, j)| quote!(v[#parent] += v[#j];));
        let vector_signs = negated.iter().map(|j| quote!(v[#j] = -v[#j];));
        // Columns first, one step at a time across all rows: the rows are independent, so
        // the additions of a step overlap instead of forming one long chain per row.
        let column_sums = carried.iter().map(|(parent, j)| {
            quote! {
                for row in m.iter_mut() {
                    row[#parent] += row[#j];
                }
            }
        });
        let column_signs = negated.iter().map(|j| {
            quote! {
                for row in m.iter_mut() {
                    row[#j] = -row[#j];
                }
            }
        });
        let row_sums = carried.iter().map(|(parent, j)| {
            quote! {
                let row = m[#j];
                for (sum, value) in m[#parent].iter_mut().zip(row) {
                    *sum += value;
                }
            }
        });
        let row_signs = negated.iter().map(|j| {
            quote! {
                for value in m[#j].iter_mut() {
                    *value = -*value;
                }
            }
        });
        vec![
            quote! {
                /// p = A·q: each absolute angle is its parent body's plus (or minus) one
                /// coordinate. The same map takes rates q̇ to ṗ, of one state (`f64`) or of
                /// several (`exo_interface::lanes::Lanes`). Always inlined: a batch calls it
                /// in code compiled for AVX2, and a call would take the lanes' additions out of
                /// that code.
                #[inline(always)]
                pub fn angles<T>(q: &[T; #n]) -> [T; #n]
                where
                    T: Copy + ::core::ops::Add<Output = T> + ::core::ops::Sub<Output = T> + ::core::ops::Neg<Output = T>,
                {
                    let mut theta = *q;
                    #(#forward)*
                    theta
                }
            },
            quote! {
                /// v ← Aᵀ·v: generalized forces of the absolute coordinates as generalized
                /// forces of the model's coordinates (each angle collects the forces of the
                /// angles beyond it).
                #[inline]
                pub fn forces_to_coordinates(v: &mut [f64; #n]) {
                    #(#vector_sums)*
                    #(#vector_signs)*
                }
            },
            quote! {
                /// m ← Aᵀ·m·A: a mass matrix of the absolute coordinates as the mass matrix
                /// of the model's coordinates (the steps of `forces_to_coordinates` on the
                /// columns, then on the rows).
                #[inline]
                pub fn matrix_to_coordinates(m: &mut [[f64; #n]; #n]) {
                    #(#column_sums)*
                    #(#column_signs)*
                    #(#row_sums)*
                    #(#row_signs)*
                }
            },
        ]
    }
}
