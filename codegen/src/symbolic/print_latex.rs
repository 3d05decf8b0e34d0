//! LaTeX printing, with the same layout as the plain text.
//!
//! `\left(l^{2} m_{1} + \frac{1}{4} J\right) \ddot{\varphi}_{1} + \frac{1}{2} l \mu_{2}
//! \cos(\varphi_{1} - \varphi_{2}) \dot{\varphi}_{2}^{2} - g m \cos(\varphi_{3})`: factors are
//! juxtaposed with a space, divisions by parameters become one `\frac` in front of the trig
//! factor and the collected monomial (`\frac{m}{2 l} \cos(\varphi) \dot{\varphi}^{2}`).
//! Symbol spellings come from the registry ([`Symbols::latex`]).

use super::expr::Expr;
use super::linear_form::LinearForm;
use super::monomial::Monomial;
use super::print_text::{layout, sign_prefix};
use super::rational::Rational;
use super::symbols::{SymbolId, Symbols};
use super::term::{Term, Trig};

impl Expr {
    /// The expression as LaTeX math (without surrounding `$`).
    pub fn to_latex(&self, symbols: &Symbols) -> String {
        let groups = layout(self, symbols);
        if groups.is_empty() {
            return "0".to_string();
        }
        let mut latex = String::new();
        for (index, group) in groups.iter().enumerate() {
            latex.push_str(sign_prefix(index, group.negative));
            match group.terms.as_slice() {
                [term] => latex.push_str(&term_latex(
                    term.coefficient(),
                    term.monomial(),
                    term.trig(),
                    &group.collected,
                    symbols,
                )),
                terms => {
                    latex.push_str("\\left(");
                    latex.push_str(&sum_latex(terms, symbols));
                    latex.push_str("\\right) ");
                    latex.push_str(&product_latex(&group.collected, symbols));
                }
            }
        }
        latex
    }
}

impl LinearForm {
    /// The angle as LaTeX: `\varphi_{1} - 2 \varphi_{2} + \frac{\pi}{3}`.
    pub fn to_latex(&self, symbols: &Symbols) -> String {
        let mut parts: Vec<(bool, String)> = self
            .atoms()
            .iter()
            .map(|(atom, coefficient)| {
                let name = symbols.display_latex(*atom);
                let magnitude = coefficient.abs();
                let latex = if magnitude.is_one() {
                    name
                } else {
                    format!("{} {name}", rational_latex(&magnitude))
                };
                (coefficient.is_negative(), latex)
            })
            .collect();
        let pi = self.pi_multiple();
        if !pi.is_zero() {
            let magnitude = pi.abs();
            let numerator = magnitude.numerator();
            let denominator = magnitude.denominator();
            let scaled_pi = if numerator == 1.into() {
                "\\pi".to_string()
            } else {
                format!("{numerator} \\pi")
            };
            let latex = if denominator == 1.into() {
                scaled_pi
            } else {
                format!("\\frac{{{scaled_pi}}}{{{denominator}}}")
            };
            parts.push((pi.is_negative(), latex));
        }
        if parts.is_empty() {
            return "0".to_string();
        }
        parts
            .iter()
            .enumerate()
            .map(|(index, (negative, part))| format!("{}{part}", sign_prefix(index, *negative)))
            .collect()
    }
}

/// Terms joined with their signs, without grouping.
fn sum_latex(terms: &[Term], symbols: &Symbols) -> String {
    terms
        .iter()
        .enumerate()
        .map(|(index, term)| {
            format!(
                "{}{}",
                sign_prefix(index, term.coefficient().is_negative()),
                term_latex(
                    &term.coefficient().abs(),
                    term.monomial(),
                    term.trig(),
                    &Monomial::one(),
                    symbols,
                )
            )
        })
        .collect()
}

/// One term with positive coefficient: the coefficient and monomial (one `\frac` if there are
/// divisors), then the trig factor, then the collected monomial.
fn term_latex(
    coefficient: &Rational,
    monomial: &Monomial,
    trig: &Trig,
    collected: &Monomial,
    symbols: &Symbols,
) -> String {
    let mut numerator: Vec<String> = Vec::new();
    let mut divisors: Vec<String> = Vec::new();
    for &(atom, exponent) in monomial.factors() {
        if exponent > 0 {
            numerator.push(power_latex(atom, exponent, symbols));
        } else {
            divisors.push(power_latex(atom, -exponent, symbols));
        }
    }
    let mut factors: Vec<String> = Vec::new();
    if divisors.is_empty() {
        if !coefficient.is_one() {
            factors.push(rational_latex(coefficient));
        }
        factors.extend(numerator);
    } else {
        let (top, bottom) = (coefficient.numerator(), coefficient.denominator());
        if top != 1.into() || numerator.is_empty() {
            numerator.insert(0, top.to_string());
        }
        if bottom != 1.into() {
            divisors.insert(0, bottom.to_string());
        }
        factors.push(format!("\\frac{{{}}}{{{}}}", numerator.join(" "), divisors.join(" ")));
    }
    match trig {
        Trig::One => {}
        Trig::Cos(argument) => factors.push(format!("\\cos({})", argument.to_latex(symbols))),
        Trig::Sin(argument) => factors.push(format!("\\sin({})", argument.to_latex(symbols))),
    }
    if !collected.is_one() {
        factors.push(product_latex(collected, symbols));
    }
    if factors.is_empty() { "1".to_string() } else { factors.join(" ") }
}

fn product_latex(monomial: &Monomial, symbols: &Symbols) -> String {
    monomial
        .factors()
        .iter()
        .map(|&(atom, exponent)| power_latex(atom, exponent, symbols))
        .collect::<Vec<_>>()
        .join(" ")
}

fn power_latex(atom: SymbolId, exponent: i32, symbols: &Symbols) -> String {
    let name = symbols.display_latex(atom);
    if exponent == 1 { name } else { format!("{name}^{{{exponent}}}") }
}

/// `3`, `\frac{1}{2}` (for a positive value).
fn rational_latex(value: &Rational) -> String {
    if value.is_integer() {
        value.numerator().to_string()
    } else {
        format!("\\frac{{{}}}{{{}}}", value.numerator(), value.denominator())
    }
}
