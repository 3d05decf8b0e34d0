//! Differentiation: partial derivatives and the total time derivative.
//!
//! Both work term by term and never leave the canonical form: the derivative of a monomial is a
//! monomial, and `d cos(L) = −sin(L)·dL`, `d sin(L) = cos(L)·dL` keep the (already normalised)
//! argument `L`. The time derivative maps coordinates to velocities and velocities to
//! accelerations; parameters and inputs are constant.

use std::collections::BTreeMap;

use super::error::SymbolicError;
use super::expr::Expr;
use super::linear_form::LinearForm;
use super::rational::Rational;
use super::symbols::{SymbolId, Symbols, TimeDerivative};
use super::term::{Term, Trig};

impl Expr {
    /// `∂self/∂atom`, for any atom, including angle atoms inside trig arguments.
    pub fn diff(&self, atom: SymbolId) -> Expr {
        // Dividing by `atom` preserves the monomial order, and the trig part keeps monomials,
        // so each half comes out (nearly) sorted; collecting them apart keeps the final sort
        // a merge of runs.
        let mut from_monomials = Vec::new();
        let mut from_trig = Vec::new();
        for term in self.terms() {
            if let Some((exponent, lowered)) = term.monomial().derivative(atom) {
                from_monomials.push(Term::new(
                    term.coefficient() * &Rational::integer(i64::from(exponent)),
                    lowered,
                    term.trig().clone(),
                ));
            }
            if let Some(argument) = term.trig().argument() {
                let rate = argument.coefficient_of(atom);
                if let (false, Some((_, sign, derived))) =
                    (rate.is_zero(), trig_derivative(term.trig()))
                {
                    from_trig.push(Term::new(
                        &(term.coefficient() * &rate) * &sign,
                        term.monomial().clone(),
                        derived,
                    ));
                }
            }
        }
        from_monomials.append(&mut from_trig);
        Expr::from_terms(from_monomials)
    }

    /// `d self/dt`: coordinates become velocities and velocities accelerations. An error only
    /// for atoms whose derivative the registry does not hold: accelerations (there are no third
    /// derivatives) and ids from another registry, or an exponent overflow.
    pub fn time_derivative(&self, symbols: &Symbols) -> Result<Expr, SymbolicError> {
        // The contributions of one atom, from monomials (· ȧ/a) or from trig arguments (· ȧ),
        // are each a monotone image of the sorted terms: bucketing them keeps the final sort
        // a merge of sorted runs. A BTreeMap keeps the bucket order deterministic.
        let mut buckets: BTreeMap<(SymbolId, bool), Vec<Term>> = BTreeMap::new();
        for term in self.terms() {
            for &(atom, _) in term.monomial().factors() {
                if let TimeDerivative::Symbol(rate) = symbols.time_derivative(atom)?
                    && let Some((exponent, lowered)) = term.monomial().derivative(atom)
                {
                    buckets.entry((atom, false)).or_default().push(Term::new(
                        term.coefficient() * &Rational::integer(i64::from(exponent)),
                        lowered.times_atom(rate)?,
                        term.trig().clone(),
                    ));
                }
            }
            if let Some((argument, sign, derived)) = trig_derivative(term.trig()) {
                let signed = term.coefficient() * &sign;
                for (atom, coefficient) in argument.atoms() {
                    if let TimeDerivative::Symbol(rate) = symbols.time_derivative(*atom)? {
                        buckets.entry((*atom, true)).or_default().push(Term::new(
                            &signed * coefficient,
                            term.monomial().times_atom(rate)?,
                            derived.clone(),
                        ));
                    }
                }
            }
        }
        Ok(Expr::from_terms(buckets.into_values().flatten().collect()))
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
