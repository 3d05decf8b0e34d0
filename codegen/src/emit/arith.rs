//! Arithmetic trees ([`Node`]) as Rust tokens, with exactly the parentheses precedence needs
//! (token streams do not carry grouping, and rustc warns on unnecessary parentheses), and the
//! literal spellings clippy accepts.

use proc_macro2::{Literal, TokenStream};
use quote::{ToTokens, quote};

use super::program::Naming;
use crate::ir::{Method, Node};

/// Binding strength, loosest first: what a child must reach to go without parentheses.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord)]
enum Level {
    Any,
    Sum,
    Product,
    Unary,
    Postfix,
}

/// A tree as Rust.
pub(crate) trait Print {
    /// The tokens, with operands spelled by `naming`.
    fn tokens(&self, naming: &Naming<'_>) -> TokenStream;
    /// `self.sin_cos()`: the one call that returns a pair (a statement, not a tree).
    fn sin_cos_tokens(&self, naming: &Naming<'_>) -> TokenStream;
    /// Whether a literal of the tree is close to a constant of `std::f64::consts`, which
    /// clippy's `approx_constant` would flag (the test is wider than clippy's, so that an
    /// allowance is never missing).
    fn has_near_constant(&self) -> bool;
}

impl Print for Node {
    fn tokens(&self, naming: &Naming<'_>) -> TokenStream {
        write(self, Level::Any, false, naming)
    }

    fn sin_cos_tokens(&self, naming: &Naming<'_>) -> TokenStream {
        let receiver = write(self, Level::Postfix, is_constant(self), naming);
        quote!(#receiver.sin_cos())
    }

    fn has_near_constant(&self) -> bool {
        match self {
            Node::Literal(value) => is_near_constant(*value),
            Node::Read(_) => false,
            Node::Sum(terms) => terms.iter().any(|(_, term)| term.has_near_constant()),
            Node::Product(factors) => factors.iter().any(Node::has_near_constant),
            Node::Quotient(numerator, denominator) => {
                numerator.has_near_constant() || denominator.has_near_constant()
            }
            Node::Negative(inner) => inner.has_near_constant(),
            Node::Method { receiver, method } => {
                receiver.has_near_constant()
                    || matches!(method, Method::Powf(exponent) if exponent.has_near_constant())
            }
        }
    }
}

/// Whether the tree has no variables: a method called on it would not know its float type,
/// so its literals are written with an `f64` suffix.
fn is_constant(node: &Node) -> bool {
    match node {
        Node::Literal(_) => true,
        Node::Read(_) => false,
        Node::Sum(terms) => terms.iter().all(|(_, term)| is_constant(term)),
        Node::Product(factors) => factors.iter().all(is_constant),
        Node::Quotient(numerator, denominator) => {
            is_constant(numerator) && is_constant(denominator)
        }
        Node::Negative(inner) => is_constant(inner),
        Node::Method { receiver, method } => {
            is_constant(receiver)
                && match method {
                    Method::Powf(exponent) => is_constant(exponent),
                    _ => true,
                }
        }
    }
}

fn level(node: &Node) -> Level {
    match node {
        Node::Literal(_) | Node::Read(_) | Node::Method { .. } => Level::Postfix,
        Node::Sum(_) => Level::Sum,
        Node::Product(_) | Node::Quotient(..) => Level::Product,
        Node::Negative(_) => Level::Unary,
    }
}

/// The tokens, parenthesised if this node binds more loosely than `context` requires.
fn write(node: &Node, context: Level, suffixed: bool, naming: &Naming<'_>) -> TokenStream {
    let inner = write_bare(node, suffixed, naming);
    if level(node) < context { quote!((#inner)) } else { inner }
}

fn write_bare(node: &Node, suffixed: bool, naming: &Naming<'_>) -> TokenStream {
    match node {
        Node::Literal(value) => {
            let literal = float_literal(*value, suffixed);
            quote!(#literal)
        }
        Node::Read(operand) => naming.operand(*operand),
        Node::Sum(terms) => {
            let mut tokens = TokenStream::new();
            for (index, (negative, term)) in terms.iter().enumerate() {
                let written = write(term, Level::Product, suffixed, naming);
                tokens.extend(match (index, negative) {
                    (0, false) => written,
                    (0, true) => quote!(-#written),
                    (_, false) => quote!(+ #written),
                    (_, true) => quote!(- #written),
                });
            }
            tokens
        }
        Node::Product(factors) => {
            let mut tokens = TokenStream::new();
            for (index, factor) in factors.iter().enumerate() {
                if index > 0 {
                    tokens.extend(quote!(*));
                }
                tokens.extend(write(factor, Level::Unary, suffixed, naming));
            }
            tokens
        }
        Node::Quotient(numerator, denominator) => {
            let top = write(numerator, Level::Product, suffixed, naming);
            let bottom = write(denominator, Level::Unary, suffixed, naming);
            quote!(#top / #bottom)
        }
        Node::Negative(inner) => {
            let written = write(inner, Level::Unary, suffixed, naming);
            quote!(-#written)
        }
        Node::Method { receiver, method } => {
            let receiver =
                write(receiver, Level::Postfix, suffixed || is_constant(receiver), naming);
            match method {
                Method::Sin => quote!(#receiver.sin()),
                Method::Cos => quote!(#receiver.cos()),
                Method::Sqrt => quote!(#receiver.sqrt()),
                Method::Ln => quote!(#receiver.ln()),
                Method::Powi(power) => {
                    let power = Literal::i32_unsuffixed(*power);
                    quote!(#receiver.powi(#power))
                }
                Method::Powf(exponent) => {
                    let exponent = write(exponent, Level::Any, suffixed, naming);
                    quote!(#receiver.powf(#exponent))
                }
            }
        }
    }
}

/// Whether `value` is within 1 % of a named constant (π, e, √2, ln 2, …): clippy flags a
/// literal that spells the first three to five digits of one.
pub(crate) fn is_near_constant(value: f64) -> bool {
    use std::f64::consts::*;
    const NAMED: [f64; 19] = [
        E,
        FRAC_1_PI,
        FRAC_1_SQRT_2,
        FRAC_2_PI,
        FRAC_2_SQRT_PI,
        FRAC_PI_2,
        FRAC_PI_3,
        FRAC_PI_4,
        FRAC_PI_6,
        FRAC_PI_8,
        LN_2,
        LN_10,
        LOG2_10,
        LOG2_E,
        LOG10_2,
        LOG10_E,
        PI,
        SQRT_2,
        TAU,
    ];
    NAMED.iter().any(|constant| (value.abs() - constant).abs() <= 0.01 * constant)
}

/// A float literal in the shortest form that reads back as the same `f64` (so clippy's
/// `excessive_precision` never fires), with an exponent for very large or small values.
fn float_literal(value: f64, suffixed: bool) -> TokenStream {
    let text = format!("{value:?}");
    let text = if suffixed { format!("{text}_f64") } else { text };
    // `{:?}` of a finite f64 is a valid float literal ("2.0", "1e-20"); proc-macro2's own
    // spelling (exact as well, but without exponent) is the fallback.
    text.parse().unwrap_or_else(|_| {
        let literal =
            if suffixed { Literal::f64_suffixed(value) } else { Literal::f64_unsuffixed(value) };
        literal.into_token_stream()
    })
}
