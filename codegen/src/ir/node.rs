//! Floating-point arithmetic as a small tree over typed operands ([`Operand`]): the value of
//! a statement or an output. The Rust printer writes it with exactly the parentheses
//! precedence needs, the interpreter evaluates it in the order the printed Rust does, and the
//! operation counts are read off the same tree.

use super::counts::Counts;
use super::operand::Operand;

/// An `f64` expression.
#[derive(Debug, Clone)]
pub(crate) enum Node {
    /// A finite, non-negative literal (signs are [`Node::Negative`] or sum signs).
    Literal(f64),
    /// A value read as it is: a local, a parameter, a coefficient, an array element, π.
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
    /// The natural logarithm (only in derivatives of a power whose exponent depends on
    /// parameters).
    Ln,
    Powi(i32),
    Powf(Box<Node>),
}

impl Node {
    /// A literal of any sign; `None` if the value is not finite.
    pub(crate) fn number(value: f64) -> Option<Node> {
        if !value.is_finite() {
            return None;
        }
        let literal = Node::Literal(value.abs());
        Some(if value.is_sign_negative() && value != 0.0 { literal.negated() } else { literal })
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
                    Method::Sqrt | Method::Ln => {}
                    Method::Powf(exponent) => exponent.count_into(counts),
                }
                receiver.count_into(counts);
            }
        }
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
}
