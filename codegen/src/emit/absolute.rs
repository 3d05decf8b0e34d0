//! The free-mechanism functions of a model in relative angles, evaluated in absolute angles.
//!
//! For such a model ([`AbsoluteAngles`]) the module gets a submodule `absolute_angles` with
//! the mass matrix, biases and energies of the same mechanism in p = A·q (each angle
//! coordinate's place taken by its body's absolute angle), and three small functions for
//! the constant change of coordinates: `angles` (p = A·q, also ṗ = A·q̇),
//! `forces_to_coordinates` (v ← Aᵀ·v) and `matrix_to_coordinates` (M ← Aᵀ·M·A). The
//! module's own `mass_matrix`, biases and `mass_matrix_and_bias` have the absolute-angle
//! expressions in their own body, with the state mapped to p first and the result mapped back
//! by `let`s on the entries ([`super::coordinate_map`]); the energies call the absolute-angle
//! ones. A is a forest of steps θ_j = θ_parent ± q_j, so each map costs one addition per step
//! (per entry of the lower triangle for the matrix): O(n) for vectors and O(n²) for M, against
//! entries of O(n²) terms each in the relative form.

use proc_macro2::{Literal, TokenStream};
use quote::quote;

use super::constants::doc_lines;
use super::coordinate_map::CoordinateMap;
use super::error::EmitError;
use super::function::{Body, Context, Function, FunctionIr};
use super::module::Dynamics;
use super::names::{identifier, local};
use super::program::{ABSOLUTE_MODULE as MODULE, Naming, Shape};
use crate::mechanics::absolute_angles::{AbsoluteAngles, AngleStep};

/// The functions of a model in relative angles: those of the `absolute_angles` submodule
/// (in p) and those of the same names in the model module (in q).
#[derive(Debug, Clone)]
pub(crate) struct AbsoluteFunctions {
    pub(crate) steps: Vec<AngleStep>,
    /// The absolute-angle equations, in p.
    pub(crate) inner: Vec<FunctionIr>,
    /// The model module's functions of the same names: the inner expressions with the state
    /// mapped to p and the result mapped back, or a call of the inner energy.
    pub(crate) wrappers: Vec<FunctionIr>,
    /// `x`, `link1_angle`, …: the absolute coordinates, for the submodule's doc.
    coordinates: String,
}

/// The functions of `dynamics` (the absolute-angle equations) and their wrappers; operation
/// counts of both go into `context`.
pub(crate) fn absolute_functions(
    context: &mut Context<'_>,
    absolute: &AbsoluteAngles,
    dynamics: &Dynamics<'_>,
) -> Result<AbsoluteFunctions, EmitError> {
    for &theta in &absolute.symbols.coordinates {
        let name = absolute.symbols.symbols.name(theta).unwrap_or("?");
        identifier(name, "an absolute angle (a body name followed by `_angle`)")?;
    }
    let change = Change { steps: &absolute.steps, n: context.n };
    // The absolute-angle functions share the model's coefficient fields.
    let coefficients = std::mem::take(&mut context.coefficients);
    let mut inner = Context::new(&absolute.sweep.symbols, coefficients);
    let functions = dynamics.functions(&mut inner)?;
    let map = CoordinateMap { steps: &absolute.steps };
    let mut inner_functions = Vec::with_capacity(functions.len());
    let mut wrappers = Vec::with_capacity(functions.len());
    for function in &functions {
        let mut doc = function.doc.clone();
        doc.push(String::new());
        doc.push(
            "Here `q` holds the absolute coordinates p (see [`angles`]) and `qd` their rates ṗ."
                .into(),
        );
        let inner_function =
            Function { path: format!("{MODULE}::{}", function.name), doc, ..function.clone() };
        inner_functions.push(inner.function(&inner_function)?);
        let mut inner_counts = inner.counts.last().map(|(_, counts)| *counts).unwrap_or_default();
        if function.shape == Shape::Scalar {
            inner_counts.additions += change.additions() * function.arrays.len();
            inner.counts.push((function.path.clone(), inner_counts));
            let mut doc = function.doc.clone();
            doc.push(String::new());
            doc.push(format!(
                "Evaluated at the absolute angles p = A·q ([`{MODULE}::{}`]).",
                function.name
            ));
            wrappers.push(FunctionIr {
                name: function.name,
                doc,
                arrays: function.arrays,
                shape: function.shape,
                body: Body::InAbsoluteAngles,
            });
        } else {
            let mut doc = function.doc.clone();
            doc.push(String::new());
            let back = match function.shape {
                Shape::Matrix(..) => "M_q = Aᵀ·M_p·A, on the lower triangle",
                Shape::System { .. } => "M_q = Aᵀ·M_p·A, on the lower triangle, and h_q = Aᵀ·h_p",
                _ => "h_q = Aᵀ·h_p",
            };
            doc.push(format!(
                "The expressions of [`{MODULE}::{}`] in the same body, with the arguments \
                 mapped to p first and the result mapped back ({back}).",
                function.name
            ));
            let mapped = Function { doc, ..function.clone() };
            wrappers.push(inner.function_mapped(&mapped, Some(map))?);
        }
    }
    context.coefficients = inner.coefficients;
    context.counts.append(&mut inner.counts);
    Ok(AbsoluteFunctions {
        steps: absolute.steps.clone(),
        inner: inner_functions,
        wrappers,
        coordinates: coordinate_list(absolute),
    })
}

impl AbsoluteFunctions {
    /// The `absolute_angles` submodule: the change of coordinates and the functions in p.
    pub(crate) fn module(&self, naming: &Naming<'_>, n: usize) -> TokenStream {
        let change = Change { steps: &self.steps, n };
        let mut items = change.items();
        items.extend(self.inner.iter().map(|function| function.item(naming, n)));
        let module = local(MODULE);
        let doc = doc_lines(&[
            "The mass matrix, biases and energies in absolute coordinates p = A·q: the model's \
             coordinates with each angle coordinate's place taken by the absolute angle of the \
             body it turns. The functions of the same names in the parent module map q to p, \
             call these and map the result back (M_q = Aᵀ·M_p·A, h_q = Aᵀ·h_p), which is exact \
             because A is constant; in p the bodies couple pairwise, so the equations are short."
                .into(),
            String::new(),
            format!("p, in the order of `q`: {}.", self.coordinates),
        ]);
        quote! {
            #doc
            pub mod #module {
                use super::Params;

                #(#items)*
            }
        }
    }
}

/// A model-module energy: map the state and call the absolute-angle one (an energy is a
/// scalar, so nothing maps back).
pub(crate) fn delegate_item(function: &FunctionIr, n: usize) -> TokenStream {
    let module = local(MODULE);
    let name = local(function.name);
    let size = Literal::usize_unsuffixed(n);
    let arguments = function.arrays.iter().map(|array| {
        let array = local(array.name());
        quote!(&#module::angles(#array))
    });
    let mut doc = function.doc.clone();
    let inputs: Vec<String> = function
        .arrays
        .iter()
        .map(|array| format!("`{}` the {}", array.name(), array.doc()))
        .collect();
    doc.push(String::new());
    doc.push(format!("Arguments: `p` the parameters, {}.", inputs.join(", ")));
    let doc = doc_lines(&doc);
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

/// `x`, `link1_angle`, … for the submodule's doc.
fn coordinate_list(absolute: &AbsoluteAngles) -> String {
    let symbols = &absolute.symbols.symbols;
    absolute
        .symbols
        .coordinates
        .iter()
        .map(|&p| format!("`{}`", symbols.name(p).unwrap_or("?")))
        .collect::<Vec<_>>()
        .join(", ")
}

/// The change of coordinates p = A·q as emitted code.
struct Change<'s> {
    steps: &'s [AngleStep],
    n: usize,
}

impl Change<'_> {
    /// Additions per mapped vector: one per step with a parent.
    fn additions(&self) -> usize {
        self.steps.iter().filter(|step| step.parent.is_some()).count()
    }

    /// `angles`, `forces_to_coordinates` and `matrix_to_coordinates`.
    fn items(&self) -> Vec<TokenStream> {
        let n = Literal::usize_unsuffixed(self.n);
        let index = |i: usize| Literal::usize_unsuffixed(i);
        let forward = self.steps.iter().map(|step| {
            let j = index(step.coordinate);
            match (step.parent.map(index), step.negated) {
                (Some(parent), false) => quote!(theta[#j] += theta[#parent];),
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
                /// coordinate. The same map takes rates q̇ to ṗ.
                #[inline]
                pub fn angles(q: &[f64; #n]) -> [f64; #n] {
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
