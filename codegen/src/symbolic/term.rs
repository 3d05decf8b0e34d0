//! Terms of the canonical form: `coefficient · monomial · trig factor`.
//!
//! The trig factor of a term is 1, `cos(L)` or `sin(L)` for a normalised linear form `L`.
//! Normalisation makes equal functions structurally equal:
//! - the first atom coefficient of `L` is positive (`cos(−x) = cos x`, `sin(−x) = −sin x`);
//! - the π offset is reduced modulo 2π and whole quarter turns are folded into a sign and a
//!   sin↔cos swap (`cos(x + π/2) = −sin x`), leaving an offset in `[0, π/2)`;
//! - `L = 0` is the constant term (`cos 0 = 1`, `sin 0 = 0`), and for constant arguments
//!   `cos(π/3) = sin(π/6) = 1/2` are folded into the coefficient and `sin(π/4)` is spelled
//!   `cos(π/4)`.
//!
//! Products of two trig factors use the product-to-sum rules, so a term never carries more than
//! one trig factor and `sin² + cos² = 1` holds by construction.

use std::cmp::Ordering;
use std::sync::Arc;

use smallvec::{SmallVec, smallvec};

use super::error::SymbolicError;
use super::linear_form::LinearForm;
use super::monomial::Monomial;
use super::rational::Rational;
use super::symbols::SymbolId;

/// The trig factor of a term. Arguments are shared: products, derivatives and copies of a
/// term reuse the same argument instead of copying it (order, equality and hashing look at the
/// argument's value only).
#[derive(Clone, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum Trig {
    /// No trig factor.
    One,
    /// `cos(L)` with `L` normalised.
    Cos(Arc<LinearForm>),
    /// `sin(L)` with `L` normalised.
    Sin(Arc<LinearForm>),
}

/// The two trig functions, before normalisation decides which one a term carries.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum TrigFunction {
    Cos,
    Sin,
}

/// The product of two trig factors as a sum of scaled trig factors.
pub(crate) type TrigProduct = SmallVec<[(Rational, Trig); 2]>;

/// A trig function value in canonical form: `factor · trig`, or exactly zero.
pub(crate) type ScaledTrig = Option<(Rational, Trig)>;

impl Trig {
    /// The argument, unless the factor is one.
    pub fn argument(&self) -> Option<&LinearForm> {
        match self {
            Trig::One => None,
            Trig::Cos(argument) | Trig::Sin(argument) => Some(argument),
        }
    }

    /// Whether `atom` occurs in the argument.
    pub fn contains(&self, atom: SymbolId) -> bool {
        self.argument().is_some_and(|argument| argument.contains(atom))
    }

    /// The value for the given atom values.
    pub fn eval(&self, values: &impl Fn(SymbolId) -> f64) -> f64 {
        match self {
            Trig::One => 1.0,
            Trig::Cos(argument) => argument.eval(values).cos(),
            Trig::Sin(argument) => argument.eval(values).sin(),
        }
    }

    /// `function(argument)` in canonical form.
    pub(crate) fn normalized(function: TrigFunction, argument: LinearForm) -> ScaledTrig {
        let mut function = function;
        let mut negative = false;
        let mut argument = argument;
        if argument.leading_coefficient_is_negative() {
            argument = -argument;
            // cos is even, sin is odd.
            negative = function == TrigFunction::Sin;
        }

        if argument.pi_multiple().is_zero() && !argument.is_constant() {
            // The common case in mechanics: nothing to fold.
            let factor = if negative { -Rational::one() } else { Rational::one() };
            return Some((factor, function.of(argument)));
        }

        // Offset k·π with k reduced to [0, 2), then split into quarter turns and a remainder.
        let two = Rational::integer(2);
        let half = Rational::HALF;
        let multiple = argument.pi_multiple();
        let reduced = multiple - &(&two * &(multiple * &half).floor());
        let quarter = (&reduced * &two).floor();
        let remainder = &reduced - &(&quarter * &half);
        let (swap, flip) = quarter_turn(function, &quarter);
        if swap {
            function = function.other();
        }
        negative ^= flip;
        let mut argument = argument.with_pi_multiple(remainder);

        let mut factor = if negative { -Rational::one() } else { Rational::one() };
        if argument.is_constant() {
            let remainder = argument.pi_multiple().clone();
            if remainder.is_zero() {
                return match function {
                    TrigFunction::Cos => Some((factor, Trig::One)),
                    TrigFunction::Sin => None,
                };
            }
            // Remainders above π/4 become their complement: cos(r) = sin(π/2 − r).
            let quarter_turn = Rational::fraction(1, 4);
            if remainder > quarter_turn {
                function = function.other();
                argument = argument.with_pi_multiple(&half - &remainder);
            }
            let remainder = argument.pi_multiple();
            if *remainder == quarter_turn {
                function = TrigFunction::Cos;
            }
            if function == TrigFunction::Sin && *remainder == Rational::fraction(1, 6) {
                factor = &factor * &half;
                return Some((factor, Trig::One));
            }
        }
        Some((factor, function.of(argument)))
    }

    /// The product of two trig factors, by the product-to-sum rules.
    pub(crate) fn product(&self, other: &Trig) -> TrigProduct {
        use TrigFunction::{Cos, Sin};
        let (a, b, first, second, second_sign) = match (self, other) {
            (Trig::One, trig) | (trig, Trig::One) => {
                return smallvec![(Rational::one(), trig.clone())];
            }
            // cos A cos B = ½cos(A−B) + ½cos(A+B)
            (Trig::Cos(a), Trig::Cos(b)) => (a, b, Cos, Cos, 1),
            // sin A sin B = ½cos(A−B) − ½cos(A+B)
            (Trig::Sin(a), Trig::Sin(b)) => (a, b, Cos, Cos, -1),
            // sin A cos B = ½sin(A−B) + ½sin(A+B)
            (Trig::Sin(a), Trig::Cos(b)) => (a, b, Sin, Sin, 1),
            // cos A sin B = −½sin(A−B) + ½sin(A+B)
            (Trig::Cos(a), Trig::Sin(b)) => (b, a, Sin, Sin, 1),
        };
        let half = Rational::HALF;
        let mut result: TrigProduct = SmallVec::new();
        let (a, b): (&LinearForm, &LinearForm) = (a, b);
        for (function, argument, sign) in [(first, a - b, 1), (second, a + b, second_sign)] {
            if let Some((factor, trig)) = Trig::normalized(function, argument) {
                let factor = &factor * &half;
                result.push((if sign < 0 { -factor } else { factor }, trig));
            }
        }
        // In canonical order, so that products with one monomial come out sorted.
        result.sort_by(|(_, x), (_, y)| x.cmp(y));
        result
    }
}

impl TrigFunction {
    /// The trig factor of this function at a normalised argument.
    fn of(self, argument: LinearForm) -> Trig {
        match self {
            TrigFunction::Cos => Trig::Cos(Arc::new(argument)),
            TrigFunction::Sin => Trig::Sin(Arc::new(argument)),
        }
    }

    fn other(self) -> Self {
        match self {
            TrigFunction::Cos => TrigFunction::Sin,
            TrigFunction::Sin => TrigFunction::Cos,
        }
    }
}

/// What `q` quarter turns (q ∈ 0..4) do to `function(x + q·π/2)`: `(swap function, negate)`.
/// cos(x+π/2) = −sin x, cos(x+π) = −cos x, cos(x+3π/2) = sin x;
/// sin(x+π/2) = cos x, sin(x+π) = −sin x, sin(x+3π/2) = −cos x.
fn quarter_turn(function: TrigFunction, quarter: &Rational) -> (bool, bool) {
    let quarter = [0, 1, 2, 3].into_iter().find(|q| *quarter == Rational::integer(*q)).unwrap_or(0);
    match (function, quarter) {
        (_, 0) => (false, false),
        (TrigFunction::Cos, 1) | (TrigFunction::Sin, 3) => (true, true),
        (TrigFunction::Cos, 3) | (TrigFunction::Sin, 1) => (true, false),
        _ => (false, true),
    }
}

/// One term `coefficient · monomial · trig`.
#[derive(Clone, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub struct Term {
    // Field order is the derived order: monomial, then trig factor, then coefficient.
    monomial: Monomial,
    trig: Trig,
    coefficient: Rational,
}

impl Term {
    /// A term; a zero coefficient is allowed here and removed by the expression that
    /// collects the term.
    pub(crate) fn new(coefficient: Rational, monomial: Monomial, trig: Trig) -> Self {
        Term { monomial, trig, coefficient }
    }

    /// The rational coefficient.
    pub fn coefficient(&self) -> &Rational {
        &self.coefficient
    }

    /// The monomial.
    pub fn monomial(&self) -> &Monomial {
        &self.monomial
    }

    /// The trig factor.
    pub fn trig(&self) -> &Trig {
        &self.trig
    }

    /// The value for the given atom values.
    pub fn eval(&self, values: &impl Fn(SymbolId) -> f64) -> f64 {
        self.coefficient.to_f64() * self.monomial.eval(values) * self.trig.eval(values)
    }

    /// Compares the parts that identify a term in an expression (monomial and trig factor).
    #[inline]
    pub(crate) fn cmp_key(&self, other: &Term) -> Ordering {
        self.monomial.cmp(&other.monomial).then_with(|| match (&self.trig, &other.trig) {
            // Shared arguments are common (products and derivatives reuse them).
            (Trig::Cos(a), Trig::Cos(b)) | (Trig::Sin(a), Trig::Sin(b)) if Arc::ptr_eq(a, b) => {
                Ordering::Equal
            }
            (a, b) => a.cmp(b),
        })
    }

    /// Whether two terms have the same monomial and trig factor.
    pub(crate) fn same_key(&self, other: &Term) -> bool {
        self.monomial == other.monomial && self.trig == other.trig
    }

    /// Adds the coefficient of a like term.
    pub(crate) fn absorb(&mut self, other: &Term) {
        self.coefficient = &self.coefficient + &other.coefficient;
    }

    /// Negates the coefficient.
    pub(crate) fn negate(&mut self) {
        self.coefficient = -&self.coefficient;
    }

    /// Multiplies the coefficient.
    pub(crate) fn scale(&mut self, factor: &Rational) {
        self.coefficient = &self.coefficient * factor;
    }

    /// Splits into the parts.
    pub(crate) fn into_parts(self) -> (Rational, Monomial, Trig) {
        (self.coefficient, self.monomial, self.trig)
    }

    /// Pushes the one or two terms of `self · other` onto `out`, given the product of the
    /// two trig factors.
    pub(crate) fn multiply_into(
        &self,
        other: &Term,
        trig_product: &TrigProduct,
        out: &mut Vec<Term>,
    ) -> Result<(), SymbolicError> {
        let monomial = self.monomial.checked_mul(&other.monomial)?;
        let coefficient = &self.coefficient * &other.coefficient;
        for (factor, trig) in trig_product {
            out.push(Term::new(&coefficient * factor, monomial.clone(), trig.clone()));
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::symbolic::Symbols;

    fn cos_trig(argument: LinearForm) -> Trig {
        Trig::Cos(Arc::new(argument))
    }

    fn sin_trig(argument: LinearForm) -> Trig {
        Trig::Sin(Arc::new(argument))
    }

    fn ratio(numerator: i64, denominator: i64) -> Result<Rational, SymbolicError> {
        Rational::new(numerator, denominator)
    }

    #[test]
    fn normalisation_folds_signs_and_quarter_turns() -> Result<(), SymbolicError> {
        let mut symbols = Symbols::new();
        let x = LinearForm::angle(symbols.add_angle_coordinate("x")?, &symbols)?;
        let shifted = |multiple: Rational| &x + &LinearForm::pi_times(multiple);
        let cos = |form| Trig::normalized(TrigFunction::Cos, form);
        let sin = |form| Trig::normalized(TrigFunction::Sin, form);
        let one = Rational::one();
        let minus_one = -Rational::one();
        // Hand table of the reduction formulas.
        assert_eq!(cos(shifted(ratio(1, 2)?)), Some((minus_one.clone(), sin_trig(x.clone()))));
        assert_eq!(cos(shifted(Rational::one())), Some((minus_one.clone(), cos_trig(x.clone()))));
        assert_eq!(cos(shifted(ratio(3, 2)?)), Some((one.clone(), sin_trig(x.clone()))));
        assert_eq!(sin(shifted(ratio(1, 2)?)), Some((one.clone(), cos_trig(x.clone()))));
        assert_eq!(sin(shifted(Rational::one())), Some((minus_one.clone(), sin_trig(x.clone()))));
        assert_eq!(sin(shifted(ratio(-1, 2)?)), Some((minus_one.clone(), cos_trig(x.clone()))));
        assert_eq!(cos(shifted(Rational::integer(-4))), Some((one.clone(), cos_trig(x.clone()))));
        // cos(−x − π/3) = cos(x + π/3); sin(−x) = −sin x.
        assert_eq!(
            cos(-shifted(ratio(1, 3)?)),
            Some((one.clone(), cos_trig(shifted(ratio(1, 3)?))))
        );
        assert_eq!(sin(-x.clone()), Some((minus_one.clone(), sin_trig(x.clone()))));
        // sin(π/2 − x) = cos x.
        assert_eq!(
            sin(&LinearForm::pi_times(ratio(1, 2)?) - &x),
            Some((one.clone(), cos_trig(x.clone())))
        );
        // The remaining offset lies in [0, π/2): x + 5π/6 = (x + π/3) + π/2.
        assert_eq!(cos(shifted(ratio(5, 6)?)), Some((minus_one, sin_trig(shifted(ratio(1, 3)?)))));
        Ok(())
    }

    #[test]
    fn constant_arguments() -> Result<(), SymbolicError> {
        let cos = |k| Trig::normalized(TrigFunction::Cos, LinearForm::pi_times(k));
        let sin = |k| Trig::normalized(TrigFunction::Sin, LinearForm::pi_times(k));
        assert_eq!(cos(Rational::zero()), Some((Rational::one(), Trig::One)));
        assert_eq!(sin(Rational::zero()), None);
        assert_eq!(sin(Rational::integer(7)), None);
        assert_eq!(cos(Rational::integer(3)), Some((-Rational::one(), Trig::One)));
        assert_eq!(sin(ratio(-1, 2)?), Some((-Rational::one(), Trig::One)));
        assert_eq!(cos(ratio(1, 3)?), Some((ratio(1, 2)?, Trig::One)));
        assert_eq!(sin(ratio(7, 6)?), Some((ratio(-1, 2)?, Trig::One)));
        let quarter = LinearForm::pi_times(ratio(1, 4)?);
        assert_eq!(sin(ratio(1, 4)?), Some((Rational::one(), cos_trig(quarter.clone()))));
        assert_eq!(cos(ratio(1, 4)?), Some((Rational::one(), cos_trig(quarter))));
        // sin(π/3) = cos(π/6): kept symbolic (irrational), in one spelling.
        assert_eq!(
            sin(ratio(1, 3)?),
            Some((Rational::one(), cos_trig(LinearForm::pi_times(ratio(1, 6)?))))
        );
        Ok(())
    }
}
