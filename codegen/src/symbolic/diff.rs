//! Differentiation: partial derivatives and the total time derivative.
//!
//! Both work term by term and never leave the canonical form: the derivative of a monomial is a
//! monomial, and `d cos(L) = −sin(L)·dL`, `d sin(L) = cos(L)·dL` keep the (already normalised)
//! argument `L`. The time derivative maps coordinates to velocities and velocities to
//! accelerations; parameters and inputs are constant.

use super::error::SymbolicError;
use super::expr::Expr;
use super::linear_form::LinearForm;
use super::monomial::Monomial;
use super::rational::Rational;
use super::symbols::{SymbolId, Symbols, TimeDerivative};
use super::term::{Term, Trig};

impl Expr {
    /// `∂self/∂atom`, for any atom, including angle atoms inside trig arguments.
    pub fn diff(&self, atom: SymbolId) -> Expr {
        let mut derivative = Vec::new();
        for term in self.terms() {
            if let Some((exponent, lowered)) = term.monomial().derivative(atom) {
                derivative.push(Term::new(
                    term.coefficient() * &Rational::integer(i64::from(exponent)),
                    lowered,
                    term.trig().clone(),
                ));
            }
            if let Some((argument, sign, derived)) = trig_derivative(term.trig()) {
                let rate = argument.coefficient_of(atom);
                if !rate.is_zero() {
                    derivative.push(Term::new(
                        &(term.coefficient() * &rate) * &sign,
                        term.monomial().clone(),
                        derived,
                    ));
                }
            }
        }
        Expr::from_terms(derivative)
    }

    /// `d self/dt`: coordinates become velocities and velocities accelerations. An error only
    /// for atoms whose derivative the registry does not hold: accelerations (there are no third
    /// derivatives) and ids from another registry, or an exponent overflow.
    pub fn time_derivative(&self, symbols: &Symbols) -> Result<Expr, SymbolicError> {
        let mut derivative = Vec::new();
        for term in self.terms() {
            for &(atom, _) in term.monomial().factors() {
                if let TimeDerivative::Symbol(rate) = symbols.time_derivative(atom)?
                    && let Some((exponent, lowered)) = term.monomial().derivative(atom)
                {
                    derivative.push(Term::new(
                        term.coefficient() * &Rational::integer(i64::from(exponent)),
                        lowered.checked_mul(&Monomial::atom(rate))?,
                        term.trig().clone(),
                    ));
                }
            }
            if let Some((argument, sign, derived)) = trig_derivative(term.trig()) {
                let signed = term.coefficient() * &sign;
                for (atom, coefficient) in argument.atoms() {
                    if let TimeDerivative::Symbol(rate) = symbols.time_derivative(*atom)? {
                        derivative.push(Term::new(
                            &signed * coefficient,
                            term.monomial().checked_mul(&Monomial::atom(rate))?,
                            derived.clone(),
                        ));
                    }
                }
            }
        }
        Ok(Expr::from_terms(derivative))
    }
}

/// For `cos(L)` and `sin(L)`: the argument `L` and the derivative with respect to `L` as
/// `(sign, trig)`: `cos' = −sin`, `sin' = cos`. The argument stays normalised.
fn trig_derivative(trig: &Trig) -> Option<(&LinearForm, Rational, Trig)> {
    match trig {
        Trig::One => None,
        Trig::Cos(argument) => Some((argument, -Rational::one(), Trig::Sin(argument.clone()))),
        Trig::Sin(argument) => Some((argument, Rational::one(), Trig::Cos(argument.clone()))),
    }
}
