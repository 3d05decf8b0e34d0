//! Monomials: products of non-trigonometric atoms with integer exponents.
//!
//! A [`Monomial`] is `∏ aᵢ^eᵢ` with atoms sorted by id and non-zero `i32` exponents. Negative
//! exponents express division by parameters (`m/l`). Most monomials of a mechanics derivation
//! have a handful of factors, so they live inline in a small vector.
//!
//! Monomials are ordered lexicographically by their exponent vectors (variables in id order):
//! `a² > a·b > a > b > 1 > 1/a`. That is a monomial order — `u < v` implies `u·w < v·w` — so
//! multiplying a sorted expression by one monomial keeps it sorted, which the engine exploits.
//!
//! Exponents are bounded by [`MAX_EXPONENT`] in magnitude; products and powers that would
//! exceed it are reported as [`SymbolicError::ExponentOverflow`]. The bound is far beyond any
//! physical model and leaves room below `i32::MAX` so that lowering an exponent by
//! differentiation never overflows.

use std::cmp::Ordering;

use smallvec::SmallVec;

use super::error::SymbolicError;
use super::symbols::SymbolId;

/// The largest exponent magnitude a product or power may produce.
pub const MAX_EXPONENT: i32 = 1 << 30;

/// `∏ aᵢ^eᵢ`, atoms sorted by id, exponents non-zero. The empty product is one.
#[derive(Clone, Debug, Default, PartialEq, Eq, Hash)]
pub struct Monomial(SmallVec<[(SymbolId, i32); 6]>);

impl Monomial {
    /// The empty product.
    pub fn one() -> Self {
        Self::default()
    }

    /// A single atom to the first power.
    pub fn atom(id: SymbolId) -> Self {
        let mut factors = SmallVec::new();
        factors.push((id, 1));
        Monomial(factors)
    }

    /// The factors `(atom, exponent)`, sorted by atom.
    pub fn factors(&self) -> &[(SymbolId, i32)] {
        &self.0
    }

    /// Whether this is the empty product.
    pub fn is_one(&self) -> bool {
        self.0.is_empty()
    }

    /// The exponent of `atom` (zero if absent).
    pub fn exponent_of(&self, atom: SymbolId) -> i32 {
        self.position_of(atom).map_or(0, |index| self.0[index].1)
    }

    /// The product, or the atom whose exponent would exceed [`MAX_EXPONENT`].
    pub fn checked_mul(&self, other: &Monomial) -> Result<Monomial, SymbolicError> {
        if other.is_one() {
            return Ok(self.clone());
        }
        if self.is_one() {
            return Ok(other.clone());
        }
        let mut factors = SmallVec::with_capacity(self.0.len() + other.0.len());
        let (mut left, mut right) = (self.0.iter().peekable(), other.0.iter().peekable());
        loop {
            match (left.peek(), right.peek()) {
                (Some((a, _)), Some((b, _))) if a < b => factors.extend(left.next().copied()),
                (Some((a, _)), Some((b, _))) if a > b => factors.extend(right.next().copied()),
                (Some(&&(atom, x)), Some(&&(_, y))) => {
                    left.next();
                    right.next();
                    let exponent = bounded_exponent(atom, i64::from(x) + i64::from(y))?;
                    if exponent != 0 {
                        factors.push((atom, exponent));
                    }
                }
                (Some(_), None) => factors.extend(left.next().copied()),
                (None, Some(_)) => factors.extend(right.next().copied()),
                (None, None) => break,
            }
        }
        Ok(Monomial(factors))
    }

    /// `self · atom`: the common case of a product, without the general merge.
    pub fn times_atom(&self, atom: SymbolId) -> Result<Monomial, SymbolicError> {
        let mut product = self.clone();
        match self.0.binary_search_by_key(&atom, |(id, _)| *id) {
            Ok(index) => {
                let exponent = bounded_exponent(atom, i64::from(self.0[index].1) + 1)?;
                if exponent == 0 {
                    product.0.remove(index);
                } else {
                    product.0[index].1 = exponent;
                }
            }
            Err(index) => product.0.insert(index, (atom, 1)),
        }
        Ok(product)
    }

    /// `self^power`, or the atom whose exponent would exceed [`MAX_EXPONENT`].
    pub fn checked_pow(&self, power: u32) -> Result<Monomial, SymbolicError> {
        if power == 0 {
            return Ok(Monomial::one());
        }
        self.0
            .iter()
            .map(|&(atom, exponent)| {
                bounded_exponent(atom, i64::from(exponent) * i64::from(power))
                    .map(|exponent| (atom, exponent))
            })
            .collect::<Result<_, _>>()
            .map(Monomial)
    }

    /// `1 / self`, or the atom whose exponent would exceed [`MAX_EXPONENT`].
    pub fn checked_inverse(&self) -> Result<Monomial, SymbolicError> {
        self.0
            .iter()
            .map(|&(atom, exponent)| {
                bounded_exponent(atom, -i64::from(exponent)).map(|exponent| (atom, exponent))
            })
            .collect::<Result<_, _>>()
            .map(Monomial)
    }

    /// The monomial without `atom`, and the exponent `atom` had.
    pub fn without(&self, atom: SymbolId) -> (Monomial, i32) {
        match self.position_of(atom) {
            None => (self.clone(), 0),
            Some(index) => {
                let mut rest = self.clone();
                let (_, exponent) = rest.0.remove(index);
                (rest, exponent)
            }
        }
    }

    /// Splits into the factors whose atom satisfies `selected` and the others.
    pub fn split(&self, selected: impl Fn(SymbolId) -> bool) -> (Monomial, Monomial) {
        let (chosen, rest) = self.0.iter().copied().partition(|(atom, _)| selected(*atom));
        (Monomial(chosen), Monomial(rest))
    }

    /// `∂/∂atom` as `(exponent, monomial / atom)`, or `None` when `atom` does not occur.
    pub fn derivative(&self, atom: SymbolId) -> Option<(i32, Monomial)> {
        let index = self.position_of(atom)?;
        let mut rest = self.clone();
        let exponent = rest.0[index].1;
        // Products and powers stay within ±MAX_EXPONENT, so only about 2^30 successive
        // derivatives of the most negative exponent could reach i32::MIN; saturating keeps
        // even that impossible-in-practice case from panicking.
        let lowered = exponent.saturating_sub(1);
        if lowered == 0 {
            rest.0.remove(index);
        } else {
            rest.0[index].1 = lowered;
        }
        Some((exponent, rest))
    }

    /// The value for the given atom values.
    pub fn eval(&self, values: &impl Fn(SymbolId) -> f64) -> f64 {
        self.0.iter().map(|&(atom, exponent)| values(atom).powi(exponent)).product()
    }

    fn position_of(&self, atom: SymbolId) -> Option<usize> {
        self.0.binary_search_by_key(&atom, |(id, _)| *id).ok()
    }
}

impl Ord for Monomial {
    /// Lexicographic order of the exponent vectors, reading the sparse factor lists: at the
    /// first atom where the exponents differ (an absent atom has exponent 0), the larger
    /// exponent is the larger monomial.
    #[inline]
    fn cmp(&self, other: &Self) -> Ordering {
        let (left, right) = (&self.0[..], &other.0[..]);
        let (mut i, mut j) = (0, 0);
        loop {
            match (left.get(i), right.get(j)) {
                (None, None) => return Ordering::Equal,
                (Some(&(_, exponent)), None) => return exponent.cmp(&0),
                (None, Some(&(_, exponent))) => return 0.cmp(&exponent),
                (Some(&(a, e)), Some(&(b, f))) => match a.cmp(&b) {
                    Ordering::Less => return e.cmp(&0),
                    Ordering::Greater => return 0.cmp(&f),
                    Ordering::Equal if e != f => return e.cmp(&f),
                    Ordering::Equal => {
                        i += 1;
                        j += 1;
                    }
                },
            }
        }
    }
}

impl PartialOrd for Monomial {
    fn partial_cmp(&self, other: &Self) -> Option<Ordering> {
        Some(self.cmp(other))
    }
}

/// Checks an exponent against [`MAX_EXPONENT`].
fn bounded_exponent(atom: SymbolId, exponent: i64) -> Result<i32, SymbolicError> {
    i32::try_from(exponent)
        .ok()
        .filter(|exponent| exponent.unsigned_abs() <= MAX_EXPONENT.unsigned_abs())
        .ok_or(SymbolicError::ExponentOverflow { atom, exponent, limit: i64::from(MAX_EXPONENT) })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::symbolic::Symbols;

    #[test]
    fn products_merge_exponents() -> Result<(), SymbolicError> {
        let mut symbols = Symbols::new();
        let a = symbols.add_parameter("a")?;
        let b = symbols.add_parameter("b")?;
        let a_b = Monomial::atom(a).checked_mul(&Monomial::atom(b))?;
        assert_eq!(a_b.factors(), &[(a, 1), (b, 1)]);
        let b_over_a = Monomial::atom(b).checked_mul(&Monomial::atom(a).checked_pow(1)?)?;
        assert_eq!(b_over_a, a_b);
        let squared = a_b.checked_pow(2)?;
        assert_eq!(squared.factors(), &[(a, 2), (b, 2)]);
        assert_eq!(
            squared.derivative(a),
            Some((2, Monomial(SmallVec::from_slice(&[(a, 1), (b, 2)]))))
        );
        assert_eq!(squared.without(b), (Monomial(SmallVec::from_slice(&[(a, 2)])), 2));
        let inverse_a = Monomial(SmallVec::from_slice(&[(a, -1)]));
        assert_eq!(Monomial::atom(a).checked_mul(&inverse_a)?, Monomial::one());
        Ok(())
    }

    #[test]
    fn order_is_lexicographic_in_exponents_and_multiplicative() -> Result<(), SymbolicError> {
        let mut symbols = Symbols::new();
        let a = symbols.add_parameter("a")?;
        let b = symbols.add_parameter("b")?;
        let c = symbols.add_parameter("c")?;
        let monomial = |factors: &[(SymbolId, i32)]| Monomial(SmallVec::from_slice(factors));
        // Written down in increasing order by hand: exponent vectors (a, b, c).
        let increasing = [
            monomial(&[(a, -1)]),         // (-1, 0, 0)
            monomial(&[(a, -1), (c, 1)]), // (-1, 0, 1)
            Monomial::one(),              // (0, 0, 0)
            monomial(&[(c, 2)]),          // (0, 0, 2)
            monomial(&[(b, 1), (c, -1)]), // (0, 1, -1)
            monomial(&[(b, 1)]),          // (0, 1, 0)
            monomial(&[(a, 1)]),          // (1, 0, 0)
            monomial(&[(a, 1), (b, 1)]),  // (1, 1, 0)
            monomial(&[(a, 2)]),          // (2, 0, 0)
        ];
        for window in increasing.windows(2) {
            assert!(window[0] < window[1], "{:?} < {:?}", window[0], window[1]);
        }
        for factor in &increasing {
            for window in increasing.windows(2) {
                assert!(window[0].checked_mul(factor)? < window[1].checked_mul(factor)?);
            }
        }
        Ok(())
    }

    #[test]
    fn exponent_overflow_is_an_error() -> Result<(), SymbolicError> {
        let mut symbols = Symbols::new();
        let a = symbols.add_parameter("a")?;
        let big = Monomial::atom(a).checked_pow(MAX_EXPONENT.unsigned_abs())?;
        assert!(matches!(
            big.checked_mul(&Monomial::atom(a)),
            Err(SymbolicError::ExponentOverflow { .. })
        ));
        assert!(matches!(big.checked_pow(2), Err(SymbolicError::ExponentOverflow { .. })));
        Ok(())
    }
}
