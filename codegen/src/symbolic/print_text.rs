//! Plain-text printing, laid out for a mechanician.
//!
//! Terms are grouped by their monomial in velocities, accelerations and inputs, and a group's
//! coefficient is printed once, in parentheses when it has several terms:
//! `(l^2*m1 + 1/4*J)*phi1_ddot + 1/2*l*mu2*cos(phi1 - phi2)*phi2_dot^2 - g*m*cos(phi3)`.
//! Groups with accelerations come first, then velocities, then inputs, then the rest, which
//! reads like `M(q)·q̈ + C(q, q̇) + G(q) = τ`. Within that, everything follows the canonical
//! order, so the output is a deterministic function of the expression and the registry.
//!
//! Each factor is printed as `coefficient * parameters and coordinates / divisors * trig *
//! collected monomial`, which parses back with the usual precedence.

use super::expr::Expr;
use super::linear_form::LinearForm;
use super::monomial::Monomial;
use super::rational::Rational;
use super::symbols::{SymbolId, SymbolKind, Symbols};
use super::term::{Term, Trig};

/// One printed group: `± (terms) · collected`, the first term positive.
pub(super) struct PrintedGroup {
    pub(super) negative: bool,
    /// The coefficient's terms in printing order.
    pub(super) terms: Vec<Term>,
    pub(super) collected: Monomial,
}

/// The groups of `expr` in printing order (shared with the LaTeX printer): accelerations,
/// velocities, inputs, rest; within that, monomials in decreasing order, as polynomials are
/// usually written (`a^2 + a*b + b + 1`), and for equal monomials 1, then cos, then sin.
pub(super) fn layout(expr: &Expr, symbols: &Symbols) -> Vec<PrintedGroup> {
    let rank = |collected: &Monomial| {
        collected
            .factors()
            .iter()
            .filter_map(|(atom, _)| collected_rank(symbols, *atom))
            .min()
            .unwrap_or(u8::MAX)
    };
    let mut groups = expr.collect_by(|atom| collected_rank(symbols, atom).is_some());
    groups.sort_by(|(a, _), (b, _)| rank(a).cmp(&rank(b)).then_with(|| b.cmp(a)));
    let mut printed = Vec::with_capacity(groups.len());
    for (collected, coefficient) in groups {
        let mut terms: Vec<Term> = coefficient.terms().to_vec();
        terms.sort_by(|a, b| b.monomial().cmp(a.monomial()).then_with(|| a.trig().cmp(b.trig())));
        if collected.is_one() || terms.len() == 1 {
            // Without a collected factor parentheses would only add noise.
            for term in terms {
                let negative = term.coefficient().is_negative();
                let (coefficient, monomial, trig) = term.into_parts();
                printed.push(PrintedGroup {
                    negative,
                    terms: vec![Term::new(coefficient.abs(), monomial, trig)],
                    collected: collected.clone(),
                });
            }
        } else {
            let negative = terms.first().is_some_and(|term| term.coefficient().is_negative());
            if negative {
                terms.iter_mut().for_each(Term::negate);
            }
            printed.push(PrintedGroup { negative, terms, collected });
        }
    }
    printed
}

/// The sign before the `index`-th summand: nothing or `-` first, then ` + ` or ` - `.
pub(super) fn sign_prefix(index: usize, negative: bool) -> &'static str {
    match (index, negative) {
        (0, false) => "",
        (0, true) => "-",
        (_, false) => " + ",
        (_, true) => " - ",
    }
}

/// The printing rank of atoms that are collected: accelerations, velocities, inputs.
fn collected_rank(symbols: &Symbols, atom: SymbolId) -> Option<u8> {
    match symbols.kind(atom)? {
        SymbolKind::Acceleration { .. } => Some(0),
        SymbolKind::Velocity { .. } => Some(1),
        SymbolKind::Input => Some(2),
        SymbolKind::Parameter | SymbolKind::Coordinate { .. } => None,
    }
}

impl Expr {
    /// The expression as plain text (see the module documentation for the layout).
    pub fn to_text(&self, symbols: &Symbols) -> String {
        let groups = layout(self, symbols);
        if groups.is_empty() {
            return "0".to_string();
        }
        let mut text = String::new();
        for (index, group) in groups.iter().enumerate() {
            text.push_str(sign_prefix(index, group.negative));
            match group.terms.as_slice() {
                [term] => text.push_str(&term_text(
                    term.coefficient(),
                    term.monomial(),
                    term.trig(),
                    &group.collected,
                    symbols,
                )),
                terms => {
                    text.push('(');
                    text.push_str(&sum_text(terms, symbols));
                    text.push_str(")*");
                    text.push_str(&product_text(&group.collected, symbols));
                }
            }
        }
        text
    }
}

/// Terms joined with their signs, without grouping.
fn sum_text(terms: &[Term], symbols: &Symbols) -> String {
    let mut text = String::new();
    for (index, term) in terms.iter().enumerate() {
        let negative = term.coefficient().is_negative();
        text.push_str(sign_prefix(index, negative));
        text.push_str(&term_text(
            &term.coefficient().abs(),
            term.monomial(),
            term.trig(),
            &Monomial::one(),
            symbols,
        ));
    }
    text
}

/// `coefficient*numerator/denominator*trig*collected` for a positive coefficient.
fn term_text(
    coefficient: &Rational,
    monomial: &Monomial,
    trig: &Trig,
    collected: &Monomial,
    symbols: &Symbols,
) -> String {
    let mut head: Vec<String> = Vec::new();
    if !coefficient.is_one() {
        head.push(coefficient.to_string());
    }
    let mut divisors: Vec<String> = Vec::new();
    for &(atom, exponent) in monomial.factors() {
        if exponent > 0 {
            head.push(power_text(atom, exponent, symbols));
        } else {
            divisors.push(power_text(atom, -exponent, symbols));
        }
    }
    let mut factors: Vec<String> = Vec::new();
    if !divisors.is_empty() {
        let numerator = if head.is_empty() { "1".to_string() } else { head.join("*") };
        let denominator = match divisors.as_slice() {
            [single] => single.clone(),
            several => format!("({})", several.join("*")),
        };
        factors.push(format!("{numerator}/{denominator}"));
    } else {
        factors.extend(head);
    }
    if let Some(text) = trig_text(trig, symbols) {
        factors.push(text);
    }
    if !collected.is_one() {
        factors.push(product_text(collected, symbols));
    }
    if factors.is_empty() { "1".to_string() } else { factors.join("*") }
}

/// `a^2*b` for a monomial (exponents as given, also negative ones).
fn product_text(monomial: &Monomial, symbols: &Symbols) -> String {
    monomial
        .factors()
        .iter()
        .map(|&(atom, exponent)| power_text(atom, exponent, symbols))
        .collect::<Vec<_>>()
        .join("*")
}

fn power_text(atom: SymbolId, exponent: i32, symbols: &Symbols) -> String {
    let name = symbols.display_name(atom);
    if exponent == 1 { name } else { format!("{name}^{exponent}") }
}

fn trig_text(trig: &Trig, symbols: &Symbols) -> Option<String> {
    match trig {
        Trig::One => None,
        Trig::Cos(argument) => Some(format!("cos({})", linear_form_text(argument, symbols))),
        Trig::Sin(argument) => Some(format!("sin({})", linear_form_text(argument, symbols))),
    }
}

impl LinearForm {
    /// The angle as plain text: `phi1 - 2*phi2 + pi/3`.
    pub fn to_text(&self, symbols: &Symbols) -> String {
        linear_form_text(self, symbols)
    }
}

fn linear_form_text(form: &LinearForm, symbols: &Symbols) -> String {
    let mut parts: Vec<(bool, String)> = form
        .atoms()
        .iter()
        .map(|(atom, coefficient)| {
            let name = symbols.display_name(*atom);
            let magnitude = coefficient.abs();
            let text = if magnitude.is_one() { name } else { format!("{magnitude}*{name}") };
            (coefficient.is_negative(), text)
        })
        .collect();
    let pi = form.pi_multiple();
    if !pi.is_zero() {
        let magnitude = pi.abs();
        let numerator = magnitude.numerator();
        let denominator = magnitude.denominator();
        let mut text =
            if numerator == 1.into() { "pi".to_string() } else { format!("{numerator}*pi") };
        if denominator != 1.into() {
            text.push_str(&format!("/{denominator}"));
        }
        parts.push((pi.is_negative(), text));
    }
    if parts.is_empty() {
        return "0".to_string();
    }
    let mut text = String::new();
    for (index, (negative, part)) in parts.iter().enumerate() {
        text.push_str(sign_prefix(index, *negative));
        text.push_str(part);
    }
    text
}
