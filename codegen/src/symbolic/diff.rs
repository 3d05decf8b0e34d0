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

/// Where a term of a derivative comes from. Within one source (and one atom), the map from
/// the original terms to the derivative's terms preserves their order — dividing by an atom
/// and multiplying by its rate are monotone in the monomial order, and `cos → sin` keeps the
/// order of arguments — so each source yields a sorted run, and the runs are merged.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord)]
enum Source {
    Monomial,
    CosToSin,
    SinToCos,
}

impl Source {
    fn of_trig(trig: &Trig) -> Source {
        match trig {
            Trig::Sin(_) => Source::SinToCos,
            Trig::One | Trig::Cos(_) => Source::CosToSin,
        }
    }
}

impl Expr {
    /// `∂self/∂atom`, for any atom, including angle atoms inside trig arguments.
    pub fn diff(&self, atom: SymbolId) -> Expr {
        let mut runs: BTreeMap<Source, Vec<Term>> = BTreeMap::new();
        for term in self.terms() {
            if let Some((exponent, lowered)) = term.monomial().derivative(atom) {
                runs.entry(Source::Monomial).or_default().push(Term::new(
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
                    runs.entry(Source::of_trig(term.trig())).or_default().push(Term::new(
                        &(term.coefficient() * &rate) * &sign,
                        term.monomial().clone(),
                        derived,
                    ));
                }
            }
        }
        Expr::from_sorted_runs(runs.into_values().collect())
    }

    /// `d self/dt`: coordinates become velocities and velocities accelerations. An error only
    /// for atoms whose derivative the registry does not hold: accelerations (there are no third
    /// derivatives) and ids from another registry, or an exponent overflow.
    pub fn time_derivative(&self, symbols: &Symbols) -> Result<Expr, SymbolicError> {
        // One sorted run per (atom, source); a BTreeMap keeps their order deterministic.
        let mut runs: BTreeMap<(SymbolId, Source), Vec<Term>> = BTreeMap::new();
        for term in self.terms() {
            for &(atom, _) in term.monomial().factors() {
                if let TimeDerivative::Symbol(rate) = symbols.time_derivative(atom)?
                    && let Some((exponent, lowered)) = term.monomial().derivative(atom)
                {
                    runs.entry((atom, Source::Monomial)).or_default().push(Term::new(
                        term.coefficient() * &Rational::integer(i64::from(exponent)),
                        lowered.times_atom(rate)?,
                        term.trig().clone(),
                    ));
                }
            }
            if let Some((argument, sign, derived)) = trig_derivative(term.trig()) {
                let signed = term.coefficient() * &sign;
                let source = Source::of_trig(term.trig());
                for (atom, coefficient) in argument.atoms() {
                    if let TimeDerivative::Symbol(rate) = symbols.time_derivative(*atom)? {
                        runs.entry((*atom, source)).or_default().push(Term::new(
                            &signed * coefficient,
                            term.monomial().times_atom(rate)?,
                            derived.clone(),
                        ));
                    }
                }
            }
        }
        Ok(Expr::from_sorted_runs(runs.into_values().collect()))
    }
}

/// For `cos(L)` and `sin(L)`: the argument `L` and the derivative with respect to `L` as
/// `(sign, trig)`: `cos' = −sin`, `sin' = cos`. The argument stays normalised.
fn trig_derivative(trig: &Trig) -> Option<(&LinearForm, Rational, Trig)> {
    match trig {
        Trig::One => None,
        Trig::Cos(argument) => Some((argument, Rational::MINUS_ONE, Trig::Sin(argument.clone()))),
        Trig::Sin(argument) => Some((argument, Rational::one(), Trig::Cos(argument.clone()))),
    }
}
