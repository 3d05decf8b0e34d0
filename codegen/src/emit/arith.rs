//! Arithmetic trees ([`Node`]) as Rust text, with exactly the parentheses precedence needs
//! (rustc warns on unnecessary parentheses), and the literal spellings clippy accepts; a sum
//! at the top is kept as its terms, for the layout to break (`layout`).

use super::layout::Piece;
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
    /// The expression on one line, with operands spelled by `naming`.
    fn text(&self, naming: &Naming<'_>) -> String;
    /// The expression to be laid out: a sum as its terms, anything else whole.
    fn piece(&self, naming: &Naming<'_>) -> Piece;
    /// `self.sin_cos()`: the one call that returns a pair (a statement, not a tree).
    fn sin_cos_text(&self, naming: &Naming<'_>) -> String;
    /// Whether a literal of the tree is close to a constant of `std::f64::consts`, which
    /// clippy's `approx_constant` would flag (the test is wider than clippy's, so that an
    /// allowance is never missing).
    fn has_near_constant(&self) -> bool;
}

impl Print for Node {
    fn text(&self, naming: &Naming<'_>) -> String {
        let mut out = String::new();
        write(self, Level::Any, false, naming, &mut out);
        out
    }

    fn piece(&self, naming: &Naming<'_>) -> Piece {
        let Node::Sum(terms) = self else {
            return Piece::Text(self.text(naming));
        };
        let terms = terms.iter().enumerate().map(|(index, (negative, term))| {
            let mut out = String::from(operator(index, *negative));
            write(term, Level::Product, false, naming, &mut out);
            out
        });
        Piece::Terms(terms.collect())
    }

    fn sin_cos_text(&self, naming: &Naming<'_>) -> String {
        let mut out = String::new();
        write(self, Level::Postfix, is_constant(self), naming, &mut out);
        out.push_str(".sin_cos()");
        out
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

/// What precedes a sum's term: a sign on the first (`-a`), an operator and a space on the
/// others (`+ b`, `- c`).
fn operator(index: usize, negative: bool) -> &'static str {
    match (index, negative) {
        (0, false) => "",
        (0, true) => "-",
        (_, false) => "+ ",
        (_, true) => "- ",
    }
}

fn level(node: &Node) -> Level {
    match node {
        // A negative literal is printed with its sign, which binds as a unary minus.
        Node::Literal(value) if value.is_sign_negative() => Level::Unary,
        Node::Literal(_) | Node::Read(_) | Node::Method { .. } => Level::Postfix,
        Node::Sum(_) => Level::Sum,
        Node::Product(_) | Node::Quotient(..) => Level::Product,
        Node::Negative(_) => Level::Unary,
    }
}

/// The text, parenthesised if this node binds more loosely than `context` requires.
fn write(node: &Node, context: Level, suffixed: bool, naming: &Naming<'_>, out: &mut String) {
    if level(node) < context {
        out.push('(');
        write_bare(node, suffixed, naming, out);
        out.push(')');
    } else {
        write_bare(node, suffixed, naming, out);
    }
}

fn write_bare(node: &Node, suffixed: bool, naming: &Naming<'_>, out: &mut String) {
    match node {
        Node::Literal(value) => write_float(*value, suffixed, out),
        Node::Read(operand) => naming.write_operand(*operand, out),
        Node::Sum(terms) => {
            for (index, (negative, term)) in terms.iter().enumerate() {
                if index > 0 {
                    out.push(' ');
                }
                out.push_str(operator(index, *negative));
                write(term, Level::Product, suffixed, naming, out);
            }
        }
        Node::Product(factors) => {
            for (index, factor) in factors.iter().enumerate() {
                if index > 0 {
                    out.push_str(" * ");
                }
                write(factor, Level::Unary, suffixed, naming, out);
            }
        }
        Node::Quotient(numerator, denominator) => {
            write(numerator, Level::Product, suffixed, naming, out);
            out.push_str(" / ");
            write(denominator, Level::Unary, suffixed, naming, out);
        }
        Node::Negative(inner) => {
            out.push('-');
            write(inner, Level::Unary, suffixed, naming, out);
        }
        Node::Method { receiver, method } => {
            write(receiver, Level::Postfix, suffixed || is_constant(receiver), naming, out);
            match method {
                Method::Sin => out.push_str(".sin()"),
                Method::Cos => out.push_str(".cos()"),
                Method::Sqrt => out.push_str(".sqrt()"),
                Method::Ln => out.push_str(".ln()"),
                Method::Powi(power) => out.push_str(&format!(".powi({power})")),
                Method::Powf(exponent) => {
                    out.push_str(".powf(");
                    write(exponent, Level::Any, suffixed, naming, out);
                    out.push(')');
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
/// `excessive_precision` never fires), with an exponent for very large or small values
/// (`{:?}` of a finite `f64` is a valid literal: "2.0", "1e-20").
fn write_float(value: f64, suffixed: bool, out: &mut String) {
    out.push_str(&format!("{value:?}"));
    if suffixed {
        out.push_str("_f64");
    }
}
