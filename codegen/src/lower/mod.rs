//! From a derivation to the instruction list ([`crate::ir`]): the stage both backends share.
//!
//! # How the code is made fast
//! - Every coefficient that depends on parameters only is computed once, with the
//!   parameters: M_ij = K_ij·cos(q_i − q_j) reads a precomputed `k_<n>` instead of summing
//!   mass·length products on every call. Coefficients are hash-consed over the whole model
//!   (up to sign), so equal ones are one value ([`coefficients`]). Trig arguments that mix
//!   coordinates with parameters or π are opened by the angle-sum identities first
//!   ([`split`]).
//! - Each function evaluates the sines and cosines of the angle coordinates it uses in one
//!   call of the batched kernel, and builds every other sine and cosine from those by the
//!   angle-sum identities ([`trig`]).
//! - Products of rates that occur more than once, and outputs that occur more than once up to
//!   sign (both triangles of M), are computed once per call ([`function`]).
//! - A model whose body angles are sums of coordinates is evaluated in absolute angles and
//!   mapped back by the constant change of coordinates ([`absolute`]): O(n²) for M instead of
//!   O(n⁴) terms. The map is written into each function as `let`s on the entries, one
//!   addition per step and entry of M's lower triangle ([`coordinate_map`]). Where the
//!   joints turn the bodies beyond them, M is instead built in q from composite bodies
//!   (`let`s of pivots, first moments and inertias, four operations an entry,
//!   [`crate::mechanics::composite`]) when that costs at most 5 % more operations: its
//!   entries go straight into the outputs, which the compiler vectorizes.
//! - The bias is the derivation's Newton–Euler sweep (`let`s of intermediate accelerations
//!   and forces, O(n)) when that costs fewer operations than the Lagrange form, which is
//!   decided by building both ([`function::Context::trial`]).
//! - `mass_matrix_and_bias` gives both in one call, sharing the trig values and products.
//! - A function's steps (the sweep's, the composite bodies') are bound just before the first
//!   statement that reads them ([`deferred`]), so one part of a function's values are dead
//!   before the next part's are computed.
//!
//! # Determinism
//! The same model gives the same instruction list: every table is a `BTreeMap` or a `Vec`
//! filled in model order, and the symbolic engine is canonical. Names from the model are
//! checked by the loader's rule ([`names`]) before anything is named after them; a construct
//! the generated code cannot express is an [`EmitError`].

mod absolute;
mod coefficients;
mod coordinate_map;
mod deferred;
mod error;
mod function;
mod info;
mod module;
mod names;
pub(crate) mod params;
mod phase;
mod points;
mod split;
mod trig;

pub use error::EmitError;
pub(crate) use module::module;
pub(crate) use names::{checked as checked_name, checked_by as checked_name_by};

use crate::ir::Node;

/// A literal; an error naming `what` if the value is not finite.
pub(crate) fn literal(value: f64, what: &str) -> Result<Node, EmitError> {
    Node::number(value).ok_or_else(|| EmitError::NonFiniteConstant {
        what: what.to_string(),
        value: value.to_string(),
    })
}
