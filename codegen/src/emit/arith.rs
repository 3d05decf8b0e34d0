//! Floating-point arithmetic as a small tree over typed operands ([`Operand`]): turned into
//! tokens with exactly the parentheses precedence needs (token streams do not carry grouping,
//! and rustc warns on unnecessary parentheses), counted (the operation counts are read off the
//! same tree that is printed), and lowered to the interpreter's instructions, which evaluate
//! it in the order the printed Rust does.

use proc_macro2::{Literal, TokenStream};
use quote::{ToTokens, quote};

use super::error::EmitError;
use super::program::{Naming, Operand};

/// How many floating-point operations a piece of generated code performs. Negations are
/// sign flips and are not counted; divisions count as multiplications; every call of
/// `sin`, `cos` or `sin_cos` counts once in `sin_cos_calls`, and so does every angle of a
/// `sin_cos_batch` call.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub struct Counts {
    pub additions: usize,
    pub multiplications: usize,
    pub sin_cos_calls: usize,
}

impl std::ops::AddAssign for Counts {
    fn add_assign(&mut self, other: Counts) {
        self.additions += other.additions;
        self.multiplications += other.multiplications;
        self.sin_cos_calls += other.sin_cos_calls;
    }
}

/// An `f64` expression.
#[derive(Debug, Clone)]
pub(crate) enum Node {
    /// A finite, non-negative literal (signs are [`Node::Negative`] or sum signs).
    Literal(f64),
    /// A value read as it is (needs no parentheses): a local, `p.k_3`, `q[3]`, π.
    Read(Operand),
    /// `±a ± b ± …`: (negative, term).
    Sum(Vec<(bool, Node)>),
    /// `a * b * …`.
    Product(Vec<Node>),
    /// `a / b`.
    Quotient(Box<Node>, Box<Node>),
    /// `-a`.
    Negative(Box<Node>),
    /// `receiver.method(argument)`.
    Method { receiver: Box<Node>, method: Method },
}

/// The methods generated code calls on an `f64`.
#[derive(Debug, Clone)]
pub(crate) enum Method {
    Sin,
    Cos,
    Sqrt,
    Powi(i32),
    Powf(Box<Node>),
}

/// Binding strength, loosest first: what a child must reach to go without parentheses.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord)]
enum Level {
    Any,
    Sum,
    Product,
    Unary,
    Postfix,
}

impl Node {
    /// A literal; an error if the value is not finite.
    pub(crate) fn number(value: f64, what: &str) -> Result<Node, EmitError> {
        if !value.is_finite() {
            return Err(EmitError::NonFiniteConstant {
                what: what.to_string(),
                value: value.to_string(),
            });
        }
        let literal = Node::Literal(value.abs());
        Ok(if value.is_sign_negative() && value != 0.0 { literal.negated() } else { literal })
    }

    pub(crate) fn read(operand: Operand) -> Node {
        Node::Read(operand)
    }

    /// `Σ ±terms`, flattening nested sums; an empty sum is `0.0`, and a sum that starts with
    /// a subtraction is reordered to start with an addition where it has one.
    pub(crate) fn sum(terms: Vec<(bool, Node)>) -> Node {
        let mut flat: Vec<(bool, Node)> = Vec::with_capacity(terms.len());
        for (negative, term) in terms {
            match term {
                Node::Sum(inner) => {
                    flat.extend(inner.into_iter().map(|(sign, t)| (sign != negative, t)))
                }
                Node::Negative(inner) => flat.push((!negative, *inner)),
                term => flat.push((negative, term)),
            }
        }
        if let Some(first_positive) = flat.iter().position(|(negative, _)| !negative) {
            let term = flat.remove(first_positive);
            flat.insert(0, term);
        }
        match flat.len() {
            0 => Node::Literal(0.0),
            1 => match flat.pop() {
                Some((true, term)) => term.negated(),
                Some((false, term)) => term,
                None => Node::Literal(0.0),
            },
            _ => Node::Sum(flat),
        }
    }

    /// `Π factors`, flattening nested products; an empty product is `1.0`.
    pub(crate) fn product(factors: Vec<Node>) -> Node {
        let mut flat = Vec::with_capacity(factors.len());
        let mut negative = false;
        for factor in factors {
            match factor {
                Node::Product(inner) => flat.extend(inner),
                Node::Negative(inner) => {
                    negative = !negative;
                    flat.push(*inner);
                }
                factor => flat.push(factor),
            }
        }
        let product = match flat.len() {
            0 => Node::Literal(1.0),
            1 => flat.pop().unwrap_or(Node::Literal(1.0)),
            _ => Node::Product(flat),
        };
        if negative { product.negated() } else { product }
    }

    pub(crate) fn quotient(numerator: Node, denominator: Node) -> Node {
        Node::Quotient(Box::new(numerator), Box::new(denominator))
    }

    pub(crate) fn method(self, method: Method) -> Node {
        Node::Method { receiver: Box::new(self), method }
    }

    /// A value cheaper to repeat than to bind: a variable, a field, a literal, or its negation.
    pub(crate) fn is_trivial(&self) -> bool {
        match self {
            Node::Read(_) | Node::Literal(_) => true,
            Node::Negative(inner) => inner.is_trivial(),
            _ => false,
        }
    }

    /// `-self`, without double negation.
    pub(crate) fn negated(self) -> Node {
        match self {
            Node::Negative(inner) => *inner,
            node => Node::Negative(Box::new(node)),
        }
    }

    /// The operations this tree performs.
    pub(crate) fn counts(&self) -> Counts {
        let mut counts = Counts::default();
        self.count_into(&mut counts);
        counts
    }

    fn count_into(&self, counts: &mut Counts) {
        match self {
            Node::Literal(_) | Node::Read(_) => {}
            Node::Sum(terms) => {
                counts.additions += terms.len() - 1;
                terms.iter().for_each(|(_, term)| term.count_into(counts));
            }
            Node::Product(factors) => {
                counts.multiplications += factors.len() - 1;
                factors.iter().for_each(|factor| factor.count_into(counts));
            }
            Node::Quotient(numerator, denominator) => {
                counts.multiplications += 1;
                numerator.count_into(counts);
                denominator.count_into(counts);
            }
            Node::Negative(inner) => inner.count_into(counts),
            Node::Method { receiver, method } => {
                match method {
                    Method::Sin | Method::Cos => counts.sin_cos_calls += 1,
                    Method::Powi(power) => {
                        counts.multiplications += power.unsigned_abs().saturating_sub(1) as usize
                    }
                    Method::Sqrt => {}
                    Method::Powf(exponent) => exponent.count_into(counts),
                }
                receiver.count_into(counts);
            }
        }
    }

    /// Whether a literal of the tree is close to a constant of `std::f64::consts`, which
    /// clippy's `approx_constant` would flag (the test is wider than clippy's, so that an
    /// allowance is never missing).
    pub(crate) fn has_near_constant(&self) -> bool {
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

    /// Whether the tree has no variables: a method called on it would not know its float
    /// type, so its literals are written with an `f64` suffix.
    fn is_constant(&self) -> bool {
        match self {
            Node::Literal(_) => true,
            Node::Read(_) => false,
            Node::Sum(terms) => terms.iter().all(|(_, term)| term.is_constant()),
            Node::Product(factors) => factors.iter().all(Node::is_constant),
            Node::Quotient(numerator, denominator) => {
                numerator.is_constant() && denominator.is_constant()
            }
            Node::Negative(inner) => inner.is_constant(),
            Node::Method { receiver, method } => {
                receiver.is_constant()
                    && match method {
                        Method::Powf(exponent) => exponent.is_constant(),
                        _ => true,
                    }
            }
        }
    }

    fn level(&self) -> Level {
        match self {
            Node::Literal(_) | Node::Read(_) | Node::Method { .. } => Level::Postfix,
            Node::Sum(_) => Level::Sum,
            Node::Product(_) | Node::Quotient(..) => Level::Product,
            Node::Negative(_) => Level::Unary,
        }
    }

    /// The tokens, with operands spelled by `naming`.
    pub(crate) fn tokens(&self, naming: &Naming<'_>) -> TokenStream {
        self.write(Level::Any, false, naming)
    }

    /// `self.sin_cos()`: the one call that returns a pair (a statement, not a tree).
    pub(crate) fn sin_cos_tokens(&self, naming: &Naming<'_>) -> TokenStream {
        let receiver = self.write(Level::Postfix, self.is_constant(), naming);
        quote!(#receiver.sin_cos())
    }

    /// Every operand the tree reads, in reading order.
    pub(crate) fn operands(&self, found: &mut Vec<Operand>) {
        match self {
            Node::Literal(_) => {}
            Node::Read(operand) => found.push(*operand),
            Node::Sum(terms) => terms.iter().for_each(|(_, term)| term.operands(found)),
            Node::Product(factors) => factors.iter().for_each(|factor| factor.operands(found)),
            Node::Quotient(numerator, denominator) => {
                numerator.operands(found);
                denominator.operands(found);
            }
            Node::Negative(inner) => inner.operands(found),
            Node::Method { receiver, method } => {
                receiver.operands(found);
                if let Method::Powf(exponent) = method {
                    exponent.operands(found);
                }
            }
        }
    }

    /// The tokens, parenthesised if this node binds more loosely than `context` requires.
    fn write(&self, context: Level, suffixed: bool, naming: &Naming<'_>) -> TokenStream {
        let inner = self.write_bare(suffixed, naming);
        if self.level() < context { quote!((#inner)) } else { inner }
    }

    fn write_bare(&self, suffixed: bool, naming: &Naming<'_>) -> TokenStream {
        match self {
            Node::Literal(value) => {
                let literal = float_literal(*value, suffixed);
                quote!(#literal)
            }
            Node::Read(operand) => naming.operand(*operand),
            Node::Sum(terms) => {
                let mut tokens = TokenStream::new();
                for (index, (negative, term)) in terms.iter().enumerate() {
                    let written = term.write(Level::Product, suffixed, naming);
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
                    tokens.extend(factor.write(Level::Unary, suffixed, naming));
                }
                tokens
            }
            Node::Quotient(numerator, denominator) => {
                let top = numerator.write(Level::Product, suffixed, naming);
                let bottom = denominator.write(Level::Unary, suffixed, naming);
                quote!(#top / #bottom)
            }
            Node::Negative(inner) => {
                let written = inner.write(Level::Unary, suffixed, naming);
                quote!(-#written)
            }
            Node::Method { receiver, method } => {
                let receiver =
                    receiver.write(Level::Postfix, suffixed || receiver.is_constant(), naming);
                match method {
                    Method::Sin => quote!(#receiver.sin()),
                    Method::Cos => quote!(#receiver.cos()),
                    Method::Sqrt => quote!(#receiver.sqrt()),
                    Method::Powi(power) => {
                        let power = Literal::i32_unsuffixed(*power);
                        quote!(#receiver.powi(#power))
                    }
                    Method::Powf(exponent) => {
                        let exponent = exponent.write(Level::Any, suffixed, naming);
                        quote!(#receiver.powf(#exponent))
                    }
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
