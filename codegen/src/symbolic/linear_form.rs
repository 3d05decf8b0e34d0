//! Linear forms: the arguments of trig factors.
//!
//! A [`LinearForm`] is `Σ rᵢ·aᵢ + k·π` with exact rationals `rᵢ`, `k` and angle atoms `aᵢ`
//! (angle coordinates and parameters). Trig factors keep their argument as one linear form
//! instead of expanding `sin(a + b)` into single-angle products: with relative joint angles
//! the absolute angle of link `n` is `φ₁ + … + φₙ`, and expanding would multiply the term count
//! per link.
//!
//! π cannot be an [`Expr`](super::Expr) (it would be a transcendental constant outside the
//! canonical form), so angles with a π offset are built here: [`LinearForm::pi_times`] plus
//! forms obtained from expressions with [`Expr::as_linear_form`](super::Expr::as_linear_form)
//! or [`LinearForm::angle`], combined with `+`, `-` and [`LinearForm::scaled`].

use std::ops::{Add, Neg, Sub};

use smallvec::SmallVec;

use super::error::SymbolicError;
use super::rational::Rational;
use super::symbols::{SymbolId, Symbols};

/// `Σ rᵢ·aᵢ + k·π`, atoms sorted by id with non-zero coefficients.
#[derive(Clone, Debug, Default, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub struct LinearForm {
    atoms: SmallVec<[(SymbolId, Rational); 3]>,
    pi_multiple: Rational,
}

impl LinearForm {
    /// The zero angle.
    pub fn zero() -> Self {
        Self::default()
    }

    /// `k·π`.
    pub fn pi_times(multiple: Rational) -> Self {
        LinearForm { atoms: SmallVec::new(), pi_multiple: multiple }
    }

    /// The angle atom `id`: an angle coordinate or a parameter of `symbols`.
    pub fn angle(id: SymbolId, symbols: &Symbols) -> Result<Self, SymbolicError> {
        let kind = symbols.kind(id).ok_or(SymbolicError::UnknownSymbol { id: id.raw() })?;
        if kind.is_angle_atom() {
            Ok(Self::atom(id))
        } else {
            Err(SymbolicError::NotAnAngle {
                context: "a trig argument".to_string(),
                argument: symbols.display_name(id),
                reason: kind.describe().to_string(),
            })
        }
    }

    /// The atoms with their coefficients, sorted by id.
    pub fn atoms(&self) -> &[(SymbolId, Rational)] {
        &self.atoms
    }

    /// The multiple of π.
    pub fn pi_multiple(&self) -> &Rational {
        &self.pi_multiple
    }

    /// The coefficient of `atom` (zero if absent).
    pub fn coefficient_of(&self, atom: SymbolId) -> Rational {
        self.position_of(atom).map_or_else(Rational::zero, |index| self.atoms[index].1.clone())
    }

    /// Whether `atom` occurs.
    pub fn contains(&self, atom: SymbolId) -> bool {
        self.position_of(atom).is_some()
    }

    /// Whether the form is zero.
    pub fn is_zero(&self) -> bool {
        self.atoms.is_empty() && self.pi_multiple.is_zero()
    }

    /// Whether the form has no atoms (a pure multiple of π).
    pub fn is_constant(&self) -> bool {
        self.atoms.is_empty()
    }

    /// The form multiplied by `factor`.
    pub fn scaled(&self, factor: &Rational) -> Self {
        if factor.is_zero() {
            return Self::zero();
        }
        LinearForm {
            atoms: self
                .atoms
                .iter()
                .map(|(atom, coefficient)| (*atom, coefficient * factor))
                .collect(),
            pi_multiple: &self.pi_multiple * factor,
        }
    }

    /// The value for the given atom values.
    pub fn eval(&self, values: &impl Fn(SymbolId) -> f64) -> f64 {
        self.atoms
            .iter()
            .map(|(atom, coefficient)| coefficient.to_f64() * values(*atom))
            .sum::<f64>()
            + self.pi_multiple.to_f64() * std::f64::consts::PI
    }

    /// The form with `atom` replaced by `replacement`.
    pub fn substitute(&self, atom: SymbolId, replacement: &LinearForm) -> LinearForm {
        match self.position_of(atom) {
            None => self.clone(),
            Some(index) => {
                let coefficient = self.atoms[index].1.clone();
                let mut rest = self.clone();
                rest.atoms.remove(index);
                &rest + &replacement.scaled(&coefficient)
            }
        }
    }

    /// An atom with coefficient one; the caller vouches that it is an angle atom.
    pub(crate) fn atom(id: SymbolId) -> Self {
        Self::term(id, Rational::one())
    }

    /// `coefficient·id`; the caller vouches that `id` is an angle atom.
    pub(crate) fn term(id: SymbolId, coefficient: Rational) -> Self {
        let mut atoms = SmallVec::new();
        if !coefficient.is_zero() {
            atoms.push((id, coefficient));
        }
        LinearForm { atoms, pi_multiple: Rational::zero() }
    }

    /// Replaces the π offset (used by trig normalisation).
    pub(crate) fn with_pi_multiple(mut self, multiple: Rational) -> Self {
        self.pi_multiple = multiple;
        self
    }

    /// Whether the first atom's coefficient is negative (the sign normalisation flips it).
    pub(crate) fn leading_coefficient_is_negative(&self) -> bool {
        self.atoms.first().is_some_and(|(_, coefficient)| coefficient.is_negative())
    }

    fn position_of(&self, atom: SymbolId) -> Option<usize> {
        self.atoms.binary_search_by_key(&atom, |(id, _)| *id).ok()
    }
}

impl Add<&LinearForm> for &LinearForm {
    type Output = LinearForm;
    fn add(self, other: &LinearForm) -> LinearForm {
        let mut atoms = SmallVec::with_capacity(self.atoms.len() + other.atoms.len());
        let (mut left, mut right) = (self.atoms.iter().peekable(), other.atoms.iter().peekable());
        loop {
            let next = match (left.peek(), right.peek()) {
                (Some((a, _)), Some((b, _))) if a < b => left.next().cloned(),
                (Some((a, _)), Some((b, _))) if a > b => right.next().cloned(),
                (Some(_), Some(_)) => match (left.next(), right.next()) {
                    (Some((atom, x)), Some((_, y))) => Some((*atom, x + y)),
                    _ => None,
                },
                (Some(_), None) => left.next().cloned(),
                (None, Some(_)) => right.next().cloned(),
                (None, None) => break,
            };
            if let Some((atom, coefficient)) = next
                && !coefficient.is_zero()
            {
                atoms.push((atom, coefficient));
            }
        }
        LinearForm { atoms, pi_multiple: &self.pi_multiple + &other.pi_multiple }
    }
}

impl Sub<&LinearForm> for &LinearForm {
    type Output = LinearForm;
    fn sub(self, other: &LinearForm) -> LinearForm {
        self + &(-other)
    }
}

impl Neg for &LinearForm {
    type Output = LinearForm;
    fn neg(self) -> LinearForm {
        LinearForm {
            atoms: self.atoms.iter().map(|(atom, coefficient)| (*atom, -coefficient)).collect(),
            pi_multiple: -&self.pi_multiple,
        }
    }
}

impl Add for LinearForm {
    type Output = LinearForm;
    fn add(self, other: LinearForm) -> LinearForm {
        &self + &other
    }
}

impl Sub for LinearForm {
    type Output = LinearForm;
    fn sub(self, other: LinearForm) -> LinearForm {
        &self - &other
    }
}

impl Neg for LinearForm {
    type Output = LinearForm;
    fn neg(self) -> LinearForm {
        -&self
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn arithmetic_merges_and_cancels() -> Result<(), SymbolicError> {
        let mut symbols = Symbols::new();
        let a = LinearForm::angle(symbols.add_angle_coordinate("a")?, &symbols)?;
        let b = LinearForm::angle(symbols.add_parameter("b")?, &symbols)?;
        let half = Rational::new(1, 2)?;
        let sum = &(&a + &b) + &LinearForm::pi_times(half.clone());
        let difference = &sum - &a;
        assert_eq!(difference, &b + &LinearForm::pi_times(half.clone()));
        assert!((&sum - &sum).is_zero());
        let doubled = sum.scaled(&Rational::integer(2));
        assert_eq!(doubled.pi_multiple(), &Rational::one());
        let a_id = symbols.by_name("a").ok_or(SymbolicError::UnknownSymbol { id: 0 })?;
        assert_eq!(doubled.coefficient_of(a_id), Rational::integer(2));
        assert_eq!(
            doubled.substitute(a_id, &LinearForm::pi_times(half)),
            &b.scaled(&Rational::integer(2)) + &LinearForm::pi_times(Rational::integer(2))
        );
        Ok(())
    }

    #[test]
    fn only_angle_atoms_are_angles() -> Result<(), SymbolicError> {
        let mut symbols = Symbols::new();
        let x = symbols.add_length_coordinate("x_o")?;
        let error = LinearForm::angle(x, &symbols);
        assert_eq!(
            error.map_err(|e| e.to_string()),
            Err("a trig argument needs an angle: a linear combination of angle coordinates and \
                 parameters plus a multiple of π; got x_o, a length coordinate"
                .to_string())
        );
        Ok(())
    }
}
