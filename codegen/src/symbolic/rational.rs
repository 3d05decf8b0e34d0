//! Exact rational numbers that never overflow.
//!
//! Coefficients of the canonical form are rationals. Model files contain decimal constants
//! (`0.45` becomes `9/20`) that get multiplied many times during a derivation, so a fixed-width
//! representation would eventually overflow. [`Rational`] keeps the common case fast — a reduced
//! `i64` fraction, with every intermediate computed in `i128` — and switches to a big-integer
//! fraction only when a result does not fit. Results that fit again are demoted back, so each
//! value has exactly one representation and the derived `Eq`/`Hash` are numeric equality.

use std::cmp::Ordering;
use std::fmt;
use std::ops::{Add, Mul, Neg, Sub};

use num_bigint::BigInt;
use num_integer::Integer;
use num_rational::{BigRational, Ratio};
use num_traits::{Signed, ToPrimitive};

use super::error::SymbolicError;

/// Largest decimal exponent accepted by [`Rational::from_decimal`]: `1e4096` is already far
/// beyond any physical constant, and the bound keeps a malicious literal such as `1e999999999`
/// from allocating a gigantic integer.
const MAX_DECIMAL_EXPONENT: i64 = 4096;

/// An exact rational number in lowest terms with a positive denominator.
#[derive(Clone, PartialEq, Eq, Hash)]
pub struct Rational(Repr);

/// The two representations. Invariant: `Small` whenever numerator and denominator fit in `i64`
/// (so a value has one representation), `den > 0`, and the fraction is reduced.
#[derive(Clone, PartialEq, Eq, Hash)]
enum Repr {
    Small { num: i64, den: i64 },
    Big(Box<BigRational>),
}

impl Rational {
    /// Zero.
    pub const fn zero() -> Self {
        Rational(Repr::Small { num: 0, den: 1 })
    }

    /// One.
    pub const fn one() -> Self {
        Rational(Repr::Small { num: 1, den: 1 })
    }

    /// Minus one.
    pub const MINUS_ONE: Rational = Rational::integer(-1);

    /// One half, used by the product-to-sum rules.
    pub const HALF: Rational = Rational::fraction(1, 2);

    /// A constant fraction that is already in lowest terms with a positive denominator, for
    /// literals in the engine's own formulas (`fraction(1, 4)`).
    pub(crate) const fn fraction(numerator: i64, denominator: i64) -> Self {
        Rational(Repr::Small { num: numerator, den: denominator })
    }

    /// The integer `value`.
    pub const fn integer(value: i64) -> Self {
        Rational(Repr::Small { num: value, den: 1 })
    }

    /// `numerator / denominator`, reduced.
    pub fn new(numerator: i64, denominator: i64) -> Result<Self, SymbolicError> {
        if denominator == 0 {
            return Err(SymbolicError::DivisionByZero);
        }
        Ok(Self::from_i128_fraction(i128::from(numerator), i128::from(denominator)))
    }

    /// Converts a big rational, demoting it to the fast representation when it fits.
    pub fn from_big(value: BigRational) -> Self {
        match (value.numer().to_i64(), value.denom().to_i64()) {
            (Some(num), Some(den)) => Rational(Repr::Small { num, den }),
            _ => Rational(Repr::Big(Box::new(value))),
        }
    }

    /// The value as a big rational (always possible; allocates).
    pub fn to_big(&self) -> BigRational {
        match &self.0 {
            Repr::Small { num, den } => {
                BigRational::new_raw(BigInt::from(*num), BigInt::from(*den))
            }
            Repr::Big(big) => (**big).clone(),
        }
    }

    /// Parses a decimal literal exactly: `"0.45"` is `9/20`, `"1e-3"` is `1/1000`, `"-2.5E+2"`
    /// is `-250`. Accepted: an optional sign, digits with at most one decimal point (at least
    /// one digit), and an optional exponent `e`/`E` with optional sign.
    pub fn from_decimal(literal: &str) -> Result<Self, SymbolicError> {
        let invalid = |reason: &'static str| SymbolicError::InvalidNumber {
            literal: literal.to_string(),
            reason,
        };
        let text = literal.trim();
        let (negative, unsigned) = match text.as_bytes().first() {
            Some(b'-') => (true, &text[1..]),
            Some(b'+') => (false, &text[1..]),
            _ => (false, text),
        };
        let (mantissa, exponent_text) = match unsigned.find(['e', 'E']) {
            Some(position) => (&unsigned[..position], Some(&unsigned[position + 1..])),
            None => (unsigned, None),
        };
        let (integer_part, fraction_part) = match mantissa.split_once('.') {
            Some((integer, fraction)) => (integer, fraction),
            None => (mantissa, ""),
        };
        let all_digits = |part: &str| part.bytes().all(|byte| byte.is_ascii_digit());
        if integer_part.is_empty() && fraction_part.is_empty() {
            return Err(invalid("it has no digits"));
        }
        if !all_digits(integer_part) || !all_digits(fraction_part) {
            return Err(invalid(
                "a decimal number has digits, at most one '.', and an optional exponent",
            ));
        }
        let exponent = match exponent_text {
            None => 0,
            Some(exponent_text) => {
                let digits = exponent_text.strip_prefix(['+', '-']).unwrap_or(exponent_text);
                if digits.is_empty() || !all_digits(digits) {
                    return Err(invalid("the exponent after 'e' must be an integer"));
                }
                exponent_text
                    .parse::<i64>()
                    .ok()
                    .filter(|exponent| exponent.abs() <= MAX_DECIMAL_EXPONENT)
                    .ok_or_else(|| invalid("the exponent is larger than 4096 in magnitude"))?
            }
        };
        let digits = format!("{integer_part}{fraction_part}");
        let mut numerator: BigInt =
            digits.parse().map_err(|_| invalid("its digits do not form an integer"))?;
        if negative {
            numerator = -numerator;
        }
        // The fraction part is bounded by the literal's length, so this cannot overflow in
        // practice; a literal long enough to overflow i64 is rejected instead.
        let scale = i64::try_from(fraction_part.len())
            .ok()
            .and_then(|fraction_digits| exponent.checked_sub(fraction_digits))
            .ok_or_else(|| invalid("it has too many digits"))?;
        let power_of_ten = num_traits::pow(
            BigInt::from(10u8),
            usize::try_from(scale.unsigned_abs()).map_err(|_| invalid("it has too many digits"))?,
        );
        let value = if scale >= 0 {
            BigRational::from_integer(numerator * power_of_ten)
        } else {
            BigRational::new(numerator, power_of_ten)
        };
        Ok(Self::from_big(value))
    }

    /// Whether the value is zero.
    #[inline]
    pub fn is_zero(&self) -> bool {
        matches!(self.0, Repr::Small { num: 0, .. })
    }

    /// Whether the value is one.
    pub fn is_one(&self) -> bool {
        matches!(self.0, Repr::Small { num: 1, den: 1 })
    }

    /// Whether the value is strictly negative.
    #[inline]
    pub fn is_negative(&self) -> bool {
        match &self.0 {
            Repr::Small { num, .. } => *num < 0,
            Repr::Big(big) => big.is_negative(),
        }
    }

    /// Whether the value is an integer.
    pub fn is_integer(&self) -> bool {
        match &self.0 {
            Repr::Small { den, .. } => *den == 1,
            Repr::Big(big) => big.is_integer(),
        }
    }

    /// The absolute value.
    pub fn abs(&self) -> Self {
        if self.is_negative() { -self } else { self.clone() }
    }

    /// The numerator (lowest terms, carries the sign).
    pub fn numerator(&self) -> BigInt {
        match &self.0 {
            Repr::Small { num, .. } => BigInt::from(*num),
            Repr::Big(big) => big.numer().clone(),
        }
    }

    /// The denominator (lowest terms, always positive).
    pub fn denominator(&self) -> BigInt {
        match &self.0 {
            Repr::Small { den, .. } => BigInt::from(*den),
            Repr::Big(big) => big.denom().clone(),
        }
    }

    /// `1 / self`; an error for zero.
    pub fn recip(&self) -> Result<Self, SymbolicError> {
        match &self.0 {
            Repr::Small { num: 0, .. } => Err(SymbolicError::DivisionByZero),
            Repr::Small { num, den } => {
                Ok(Self::from_i128_fraction(i128::from(*den), i128::from(*num)))
            }
            Repr::Big(big) => Ok(Self::from_big(big.recip())),
        }
    }

    /// `self / divisor`; an error when the divisor is zero.
    pub fn checked_div(&self, divisor: &Rational) -> Result<Self, SymbolicError> {
        Ok(self * &divisor.recip()?)
    }

    /// The largest integer not greater than the value.
    pub fn floor(&self) -> Self {
        match &self.0 {
            Repr::Small { num, den } => Rational::integer(num.div_euclid(*den)),
            Repr::Big(big) => Self::from_big(big.floor()),
        }
    }

    /// The nearest `f64` (correctly rounded; ±infinity beyond the `f64` range).
    pub fn to_f64(&self) -> f64 {
        match &self.0 {
            Repr::Small { num, den } => Ratio::new_raw(*num, *den).to_f64(),
            Repr::Big(big) => big.to_f64(),
        }
        // Both conversions only fail for NaN results, which a finite fraction never produces.
        .unwrap_or(f64::NAN)
    }

    /// Reduces an `i64` fraction (denominator non-zero): the fast path of every operation.
    fn from_i64_fraction(numerator: i64, denominator: i64) -> Self {
        let negative = (numerator < 0) != (denominator < 0);
        let (mut top, mut bottom) = (numerator.unsigned_abs(), denominator.unsigned_abs());
        if bottom != 1 {
            // gcd(0, b) = b turns 0/b into 0/1; b ≠ 0, so the divisor is never zero.
            let divisor = top.gcd(&bottom);
            top /= divisor;
            bottom /= divisor;
        }
        Self::from_reduced(negative, u128::from(top), u128::from(bottom))
    }

    /// Reduces an `i128` fraction (denominator non-zero) and picks the representation.
    fn from_i128_fraction(numerator: i128, denominator: i128) -> Self {
        if let (Ok(numerator), Ok(denominator)) =
            (i64::try_from(numerator), i64::try_from(denominator))
        {
            return Self::from_i64_fraction(numerator, denominator);
        }
        let negative = (numerator < 0) != (denominator < 0);
        let (mut top, mut bottom) = (numerator.unsigned_abs(), denominator.unsigned_abs());
        let divisor = top.gcd(&bottom);
        top /= divisor;
        bottom /= divisor;
        Self::from_reduced(negative, top, bottom)
    }

    /// `±top/bottom` from a reduced fraction of magnitudes (working on magnitudes means
    /// `i64::MIN` needs no special case): small when it fits, big otherwise.
    fn from_reduced(negative: bool, top: u128, bottom: u128) -> Self {
        let num = u64::try_from(top).ok().and_then(|top| {
            if negative { 0i64.checked_sub_unsigned(top) } else { i64::try_from(top).ok() }
        });
        match (num, i64::try_from(bottom)) {
            (Some(num), Ok(den)) => Rational(Repr::Small { num, den }),
            _ => {
                let magnitude = BigInt::from(top);
                let num = if negative { -magnitude } else { magnitude };
                Rational(Repr::Big(Box::new(BigRational::new_raw(num, BigInt::from(bottom)))))
            }
        }
    }

    /// The slow path of every operation: compute with big rationals, then demote.
    fn big_op(
        &self,
        other: &Rational,
        op: impl Fn(BigRational, BigRational) -> BigRational,
    ) -> Self {
        Self::from_big(op(self.to_big(), other.to_big()))
    }
}

impl Default for Rational {
    fn default() -> Self {
        Rational::zero()
    }
}

impl From<i64> for Rational {
    fn from(value: i64) -> Self {
        Rational::integer(value)
    }
}

impl Ord for Rational {
    #[inline]
    fn cmp(&self, other: &Self) -> Ordering {
        match (&self.0, &other.0) {
            (Repr::Small { num: a, den: 1 }, Repr::Small { num: c, den: 1 }) => a.cmp(c),
            (Repr::Small { num: a, den: b }, Repr::Small { num: c, den: d }) => {
                // Denominators are positive, so cross-multiplication preserves the order;
                // i64 × i64 always fits in i128.
                (i128::from(*a) * i128::from(*d)).cmp(&(i128::from(*c) * i128::from(*b)))
            }
            _ => self.to_big().cmp(&other.to_big()),
        }
    }
}

impl PartialOrd for Rational {
    fn partial_cmp(&self, other: &Self) -> Option<Ordering> {
        Some(self.cmp(other))
    }
}

impl Add<&Rational> for &Rational {
    type Output = Rational;
    #[inline]
    fn add(self, other: &Rational) -> Rational {
        match (&self.0, &other.0) {
            (Repr::Small { num: a, den: b }, Repr::Small { num: c, den: d }) => {
                if *b == 1
                    && *d == 1
                    && let Some(sum) = a.checked_add(*c)
                {
                    return Rational::integer(sum);
                }
                if let (Some(ad), Some(cb), Some(bd)) =
                    (a.checked_mul(*d), c.checked_mul(*b), b.checked_mul(*d))
                    && let Some(sum) = ad.checked_add(cb)
                {
                    return Rational::from_i64_fraction(sum, bd);
                }
                // |a·d + c·b| < 2^127 and |b·d| < 2^126: no i128 overflow.
                Rational::from_i128_fraction(
                    i128::from(*a) * i128::from(*d) + i128::from(*c) * i128::from(*b),
                    i128::from(*b) * i128::from(*d),
                )
            }
            _ => self.big_op(other, |x, y| x + y),
        }
    }
}

impl Sub<&Rational> for &Rational {
    type Output = Rational;
    fn sub(self, other: &Rational) -> Rational {
        self + &(-other)
    }
}

impl Mul<&Rational> for &Rational {
    type Output = Rational;
    #[inline]
    fn mul(self, other: &Rational) -> Rational {
        match (&self.0, &other.0) {
            (Repr::Small { num: a, den: b }, Repr::Small { num: c, den: d }) => {
                if let (Some(ac), Some(bd)) = (a.checked_mul(*c), b.checked_mul(*d)) {
                    if bd == 1 {
                        return Rational::integer(ac);
                    }
                    return Rational::from_i64_fraction(ac, bd);
                }
                Rational::from_i128_fraction(
                    i128::from(*a) * i128::from(*c),
                    i128::from(*b) * i128::from(*d),
                )
            }
            _ => self.big_op(other, |x, y| x * y),
        }
    }
}

impl Neg for &Rational {
    type Output = Rational;
    #[inline]
    fn neg(self) -> Rational {
        match &self.0 {
            Repr::Small { num, den } => match num.checked_neg() {
                Some(num) => Rational(Repr::Small { num, den: *den }),
                // -i64::MIN does not fit in i64: going through i128 promotes it.
                None => Rational::from_i128_fraction(-i128::from(*num), i128::from(*den)),
            },
            Repr::Big(big) => Rational::from_big(-(**big).clone()),
        }
    }
}

impl Neg for Rational {
    type Output = Rational;
    fn neg(self) -> Rational {
        -&self
    }
}

macro_rules! forward_owned_binary_ops {
    ($($trait:ident $method:ident),*) => {$(
        impl $trait<Rational> for Rational {
            type Output = Rational;
            fn $method(self, other: Rational) -> Rational {
                (&self).$method(&other)
            }
        }
        impl $trait<&Rational> for Rational {
            type Output = Rational;
            fn $method(self, other: &Rational) -> Rational {
                (&self).$method(other)
            }
        }
        impl $trait<Rational> for &Rational {
            type Output = Rational;
            fn $method(self, other: Rational) -> Rational {
                self.$method(&other)
            }
        }
    )*};
}

forward_owned_binary_ops!(Add add, Sub sub, Mul mul);

impl fmt::Display for Rational {
    /// `3`, `-1/2`: the numerator, and `/denominator` unless it is one.
    fn fmt(&self, formatter: &mut fmt::Formatter<'_>) -> fmt::Result {
        match &self.0 {
            Repr::Small { num, den: 1 } => write!(formatter, "{num}"),
            Repr::Small { num, den } => write!(formatter, "{num}/{den}"),
            Repr::Big(big) if big.is_integer() => write!(formatter, "{}", big.numer()),
            Repr::Big(big) => write!(formatter, "{}/{}", big.numer(), big.denom()),
        }
    }
}

impl fmt::Debug for Rational {
    fn fmt(&self, formatter: &mut fmt::Formatter<'_>) -> fmt::Result {
        fmt::Display::fmt(self, formatter)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use num_traits::One;
    use proptest::prelude::*;

    fn big(numerator: i64, denominator: i64) -> BigRational {
        BigRational::new(BigInt::from(numerator), BigInt::from(denominator))
    }

    fn rational(numerator: i64, denominator: i64) -> Rational {
        Rational::from_big(big(numerator, denominator))
    }

    /// Values near the i64 boundary as well as small ones, so both paths and the promotion
    /// between them are exercised.
    fn boundary_i64() -> impl Strategy<Value = i64> {
        prop_oneof![
            -1000i64..1000,
            any::<i64>(),
            (0i64..1000).prop_map(|offset| i64::MAX - offset),
            (0i64..1000).prop_map(|offset| i64::MIN + offset),
            (1i64..1 << 20).prop_map(|value| value << 40),
        ]
    }

    fn nonzero_boundary_i64() -> impl Strategy<Value = i64> {
        boundary_i64().prop_filter("non-zero", |value| *value != 0)
    }

    fn fraction() -> impl Strategy<Value = (i64, i64)> {
        (boundary_i64(), nonzero_boundary_i64())
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(512))]

        #[test]
        fn arithmetic_agrees_with_big_rationals((a, b) in fraction(), (c, d) in fraction()) {
            let (x, y) = (rational(a, b), rational(c, d));
            let (big_x, big_y) = (big(a, b), big(c, d));
            prop_assert_eq!((&x + &y).to_big(), &big_x + &big_y);
            prop_assert_eq!((&x - &y).to_big(), &big_x - &big_y);
            prop_assert_eq!((&x * &y).to_big(), &big_x * &big_y);
            prop_assert_eq!((-&x).to_big(), -big_x.clone());
            prop_assert_eq!(x.cmp(&y), big_x.cmp(&big_y));
            prop_assert_eq!(x.floor().to_big(), big_x.floor());
            if c != 0 {
                prop_assert_eq!(x.checked_div(&y).map(|q| q.to_big()), Ok(&big_x / &big_y));
            } else {
                prop_assert_eq!(x.checked_div(&y), Err(SymbolicError::DivisionByZero));
            }
        }

        #[test]
        fn results_that_fit_are_demoted((a, b) in fraction(), (c, d) in fraction()) {
            // (x·y)·(1/y) = x must be structurally the same value as x, whatever path the
            // intermediate took: the representation is canonical.
            let (x, y) = (rational(a, b), rational(c, d));
            prop_assume!(!y.is_zero());
            let round_trip = (&x * &y).checked_div(&y);
            prop_assert_eq!(round_trip, Ok(x.clone()));
            prop_assert_eq!(x.clone() + y.clone() - y, x);
        }

        #[test]
        fn long_products_of_decimals_stay_exact(count in 1usize..200) {
            let factor = Rational::from_decimal("0.45").map_err(|e| TestCaseError::fail(e.to_string()))?;
            let mut product = Rational::one();
            let mut expected = BigRational::from_integer(BigInt::one());
            for _ in 0..count {
                product = product * &factor;
                expected *= big(9, 20);
            }
            prop_assert_eq!(product.to_big(), expected);
        }

        #[test]
        fn to_f64_is_close((a, b) in fraction()) {
            let expected = a as f64 / b as f64;
            let actual = rational(a, b).to_f64();
            prop_assert!((actual - expected).abs() <= 1e-15 * expected.abs().max(f64::MIN_POSITIVE));
        }

        #[test]
        fn decimal_literals_match_their_definition(
            integer in 0u64..1_000_000,
            fraction in proptest::collection::vec(0u8..10, 0..12),
            exponent in -40i64..40,
            negative in any::<bool>(),
        ) {
            let fraction_digits: String = fraction.iter().map(|d| char::from(b'0' + d)).collect();
            let literal = format!(
                "{}{integer}.{fraction_digits}e{exponent}",
                if negative { "-" } else { "" }
            );
            // Independent reading: (integer + Σ dᵢ·10^-i) · 10^exponent.
            let ten = BigRational::from_integer(BigInt::from(10));
            let mut expected = BigRational::from_integer(BigInt::from(integer));
            let mut place = BigRational::one();
            for digit in &fraction {
                place /= ten.clone();
                expected += place.clone() * BigRational::from_integer(BigInt::from(*digit));
            }
            let power = num_traits::pow(ten.clone(), exponent.unsigned_abs() as usize);
            expected = if exponent >= 0 { expected * power } else { expected / power };
            if negative { expected = -expected; }
            prop_assert_eq!(Rational::from_decimal(&literal).map(|r| r.to_big()), Ok(expected));
        }
    }

    #[test]
    fn decimal_examples() {
        assert_eq!(Rational::from_decimal("0.45"), Ok(rational(9, 20)));
        assert_eq!(Rational::from_decimal("1e-3"), Ok(rational(1, 1000)));
        assert_eq!(Rational::from_decimal("-2.5E+2"), Ok(Rational::integer(-250)));
        assert_eq!(Rational::from_decimal(".5"), Ok(rational(1, 2)));
        assert_eq!(Rational::from_decimal("7"), Ok(Rational::integer(7)));
        assert_eq!(Rational::from_decimal("+7."), Ok(Rational::integer(7)));
        for bad in ["", "-", ".", "1.2.3", "1e", "e5", "1e+", "0x10", "1,5", "1e99999", "--1"] {
            assert!(
                matches!(Rational::from_decimal(bad), Err(SymbolicError::InvalidNumber { .. })),
                "{bad:?} should be rejected"
            );
        }
    }

    #[test]
    fn extreme_small_values_promote_instead_of_overflowing() {
        let min = Rational::integer(i64::MIN);
        let expected_negation = -BigRational::from_integer(BigInt::from(i64::MIN));
        assert_eq!((-&min).to_big(), expected_negation);
        assert_eq!((&min * &min).to_big(), big(i64::MIN, 1) * big(i64::MIN, 1));
        assert_eq!(min.recip().map(|r| r.to_big()), Ok(big(1, i64::MIN)));
        let tiny = rational(1, i64::MIN);
        assert_eq!((&tiny + &tiny).to_big(), big(1, i64::MIN) * big(2, 1));
        assert_eq!(Rational::new(3, 0), Err(SymbolicError::DivisionByZero));
        assert_eq!(Rational::new(6, -4), Ok(rational(-3, 2)));
    }

    #[test]
    fn display() {
        assert_eq!(rational(-1, 2).to_string(), "-1/2");
        assert_eq!(Rational::integer(3).to_string(), "3");
        let huge = &Rational::integer(i64::MAX) * &Rational::integer(4);
        assert_eq!(huge.to_string(), (BigInt::from(i64::MAX) * BigInt::from(4)).to_string());
    }
}
