//! Substitution of an atom by an expression or an angle.
//!
//! Used to fix coordinates in constrained phases (`φ₀ = 0`) or to rewrite one coordinate in
//! terms of others. Where the atom sits inside a trig argument, the replacement must itself be
//! an angle (a linear form), since the result has to be a trig factor again.

use std::collections::BTreeMap;

use super::error::SymbolicError;
use super::expr::Expr;
use super::linear_form::LinearForm;
use super::monomial::Monomial;
use super::rational::Rational;
use super::symbols::{SymbolId, Symbols};
use super::term::Trig;

impl Expr {
    /// `self` with `atom` replaced by `replacement`. Inside trig arguments the replacement must
    /// be a linear form in angle atoms (see [`Expr::as_linear_form`]); where `atom` has a
    /// negative exponent it must be invertible (see [`Expr::divide`]).
    pub fn substitute(
        &self,
        atom: SymbolId,
        replacement: &Expr,
        symbols: &Symbols,
    ) -> Result<Expr, SymbolicError> {
        let inside_trig = self.terms().iter().any(|term| term.trig().contains(atom));
        let angle = if inside_trig {
            let context =
                format!("substituting for {} inside a trig argument", symbols.display_name(atom));
            Some(replacement.angle_for(&context, symbols)?)
        } else {
            None
        };
        Substitution {
            atom,
            replacement: Some(replacement),
            angle: angle.as_ref(),
            symbols,
            powers: BTreeMap::new(),
        }
        .apply(self)
    }

    /// `self` with the angle atom `atom` replaced by `angle`, which may carry a π offset
    /// (`φ = ψ + π/2`). A π offset is only representable inside trig arguments, so it is an
    /// error if `atom` also occurs in a monomial.
    pub fn substitute_angle(
        &self,
        atom: SymbolId,
        angle: &LinearForm,
        symbols: &Symbols,
    ) -> Result<Expr, SymbolicError> {
        let replacement = Expr::from_linear_form(angle);
        let in_monomial = self.terms().iter().any(|term| term.monomial().exponent_of(atom) != 0);
        if replacement.is_none() && in_monomial {
            return Err(SymbolicError::InvalidSubstitution {
                atom: symbols.display_name(atom),
                replacement: "an angle with a π offset".to_string(),
                reason: format!(
                    "{} also occurs outside trig arguments, where π is not representable",
                    symbols.display_name(atom)
                ),
            });
        }
        Substitution {
            atom,
            replacement: replacement.as_ref(),
            angle: Some(angle),
            symbols,
            powers: BTreeMap::new(),
        }
        .apply(self)
    }
}

/// One substitution in progress, with the powers of the replacement computed so far.
struct Substitution<'a> {
    atom: SymbolId,
    /// The replacement in monomials (present whenever the atom occurs in one).
    replacement: Option<&'a Expr>,
    /// The replacement in trig arguments (present whenever the atom occurs in one).
    angle: Option<&'a LinearForm>,
    symbols: &'a Symbols,
    powers: BTreeMap<i32, Expr>,
}

impl Substitution<'_> {
    fn apply(mut self, expr: &Expr) -> Result<Expr, SymbolicError> {
        let mut parts = Vec::with_capacity(expr.term_count());
        for term in expr.terms() {
            let (rest, exponent) = term.monomial().without(self.atom);
            let trig = match (term.trig(), self.angle) {
                (Trig::Cos(argument), Some(angle)) if argument.contains(self.atom) => {
                    Expr::cos_of(&argument.substitute(self.atom, angle))
                }
                (Trig::Sin(argument), Some(angle)) if argument.contains(self.atom) => {
                    Expr::sin_of(&argument.substitute(self.atom, angle))
                }
                (trig, _) => Expr::single(Rational::one(), Monomial::one(), trig.clone()),
            };
            let factor = Expr::single(term.coefficient().clone(), rest, Trig::One);
            let power = self.power(exponent)?;
            parts.push(factor.checked_mul(&trig)?.checked_mul(&power)?);
        }
        Ok(parts.into_iter().sum())
    }

    /// `replacement^exponent`, cached.
    fn power(&mut self, exponent: i32) -> Result<Expr, SymbolicError> {
        if exponent == 0 {
            return Ok(Expr::one());
        }
        if let Some(power) = self.powers.get(&exponent) {
            return Ok(power.clone());
        }
        let invalid = |reason: String| SymbolicError::InvalidSubstitution {
            atom: self.symbols.display_name(self.atom),
            replacement: self
                .replacement
                .map_or_else(|| "an angle".to_string(), |r| r.to_text(self.symbols)),
            reason,
        };
        let replacement = self
            .replacement
            .ok_or_else(|| invalid("the atom occurs outside trig arguments".to_string()))?;
        let base = if exponent > 0 {
            replacement.clone()
        } else {
            Expr::one()
                .divide(replacement, self.symbols)
                .map_err(|error| invalid(format!("it has a negative exponent, and {error}")))?
        };
        let power = base.pow(exponent.unsigned_abs())?;
        self.powers.insert(exponent, power.clone());
        Ok(power)
    }
}
