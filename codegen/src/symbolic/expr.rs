//! Expressions in canonical form: construction, arithmetic and queries.
//!
//! An [`Expr`] is a sorted vector of [`Term`]s with distinct (monomial, trig factor) keys and
//! non-zero coefficients. Every operation restores that invariant, so equality is structural
//! and the zero test is `terms.is_empty()`. Addition merges two sorted vectors in `O(n + m)`;
//! multiplication by a single term keeps the order (the monomial order is multiplicative);
//! general multiplication computes each product of two trig factors once, collects the term
//! products in bounded chunks and sorts them, and sums of many expressions merge pairwise.

use std::borrow::Cow;
use std::iter::Sum;
use std::ops::{Add, AddAssign, Mul, MulAssign, Neg, Sub, SubAssign};

use super::error::SymbolicError;
use super::linear_form::LinearForm;
use super::monomial::Monomial;
use super::rational::Rational;
use super::symbols::{SymbolId, SymbolKind, Symbols};
use super::term::{Term, Trig, TrigFunction, TrigProduct};

/// The largest power [`Expr::pow`] accepts: `x^65536` is far beyond any model, and the bound
/// keeps a typo such as `2^4000000000` from exhausting memory.
pub const MAX_POWER: u32 = 1 << 16;

/// The largest table of trig-factor products [`Expr::checked_mul`] builds (entries of a few
/// dozen bytes); beyond it products are computed pair by pair.
const MAX_TRIG_PRODUCT_TABLE: usize = 1 << 16;

/// How many product terms [`Expr::checked_mul`] collects before merging them into the result,
/// so that memory follows the size of the result rather than the number of term pairs.
const PRODUCT_CHUNK: usize = 1 << 18;

/// An exact expression: a sum of `rational · monomial · trig factor` terms in canonical order.
#[derive(Clone, Debug, Default, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub struct Expr {
    terms: Vec<Term>,
}

impl Expr {
    /// Zero.
    pub fn zero() -> Self {
        Self::default()
    }

    /// One.
    pub fn one() -> Self {
        Self::constant(Rational::one())
    }

    /// An integer constant.
    pub fn integer(value: i64) -> Self {
        Self::constant(Rational::integer(value))
    }

    /// The constant `numerator / denominator`.
    pub fn rational(numerator: i64, denominator: i64) -> Result<Self, SymbolicError> {
        Rational::new(numerator, denominator).map(Self::constant)
    }

    /// A decimal literal, exactly: `"0.45"` is `9/20` (see [`Rational::from_decimal`]).
    pub fn from_decimal(literal: &str) -> Result<Self, SymbolicError> {
        Rational::from_decimal(literal).map(Self::constant)
    }

    /// A rational constant.
    pub fn constant(value: Rational) -> Self {
        Self::single(value, Monomial::one(), Trig::One)
    }

    /// A symbol.
    pub fn symbol(id: SymbolId) -> Self {
        Self::single(Rational::one(), Monomial::atom(id), Trig::One)
    }

    /// `sin(angle)`.
    pub fn sin_of(angle: &LinearForm) -> Self {
        Self::trig(TrigFunction::Sin, angle)
    }

    /// `cos(angle)`.
    pub fn cos_of(angle: &LinearForm) -> Self {
        Self::trig(TrigFunction::Cos, angle)
    }

    /// `sin(self)`; `self` must be an angle (see [`Expr::as_linear_form`]). Angles with a
    /// π offset are built as [`LinearForm`]s and passed to [`Expr::sin_of`].
    pub fn sin(&self, symbols: &Symbols) -> Result<Self, SymbolicError> {
        Ok(Self::sin_of(&self.angle_for("sin()", symbols)?))
    }

    /// `cos(self)`; `self` must be an angle (see [`Expr::as_linear_form`]).
    pub fn cos(&self, symbols: &Symbols) -> Result<Self, SymbolicError> {
        Ok(Self::cos_of(&self.angle_for("cos()", symbols)?))
    }

    /// The expression as a linear form: it must be `Σ rᵢ·aᵢ` with rational `rᵢ` and angle atoms
    /// `aᵢ` (angle coordinates or parameters), without a constant term.
    pub fn as_linear_form(&self, symbols: &Symbols) -> Result<LinearForm, SymbolicError> {
        self.angle_for("a trig argument", symbols)
    }

    /// The product, or an error if an exponent would exceed
    /// [`MAX_EXPONENT`](super::monomial::MAX_EXPONENT). The `*` operator panics in that case;
    /// use this where exponents come from user input.
    pub fn checked_mul(&self, other: &Expr) -> Result<Self, SymbolicError> {
        if let Some(product) = self.times_single_term(other)? {
            return Ok(product);
        }
        if let Some(product) = other.times_single_term(self)? {
            return Ok(product);
        }
        // A square needs each pair of distinct terms once, doubled: half the work.
        let square = self.terms.len() > 1 && self == other;
        let two = Rational::integer(2);
        let mut products =
            ProductTerms::new(self.terms.len().saturating_mul(other.terms.len()).saturating_mul(2));
        let mut trig_products = TrigProducts::new(self, other);
        for (i, left) in self.terms.iter().enumerate() {
            let first = if square { i } else { 0 };
            for (j, right) in other.terms.iter().enumerate().skip(first) {
                let trig_product = trig_products.get(i, j, left, right);
                let start = products.pending.len();
                left.multiply_into(right, &trig_product, &mut products.pending)?;
                if square && j != i {
                    products.pending[start..].iter_mut().for_each(|term| term.scale(&two));
                }
            }
            products.merge_if_full();
        }
        Ok(products.finish())
    }

    /// `self · other` when `other` is one term without trig factor: the monomial order is
    /// compatible with multiplication, so the product is already sorted and needs no merging.
    fn times_single_term(&self, other: &Expr) -> Result<Option<Self>, SymbolicError> {
        let [factor] = other.terms.as_slice() else {
            return Ok(None);
        };
        if factor.trig() != &Trig::One {
            return Ok(None);
        }
        let terms = self
            .terms
            .iter()
            .map(|term| {
                Ok(Term::new(
                    term.coefficient() * factor.coefficient(),
                    term.monomial().checked_mul(factor.monomial())?,
                    term.trig().clone(),
                ))
            })
            .collect::<Result<_, SymbolicError>>()?;
        Ok(Some(Expr { terms }))
    }

    /// `self^power` (`x^0 = 1`, also for `x = 0`).
    pub fn pow(&self, power: u32) -> Result<Self, SymbolicError> {
        if power > MAX_POWER {
            return Err(SymbolicError::PowerTooLarge { power, limit: MAX_POWER });
        }
        // Binary exponentiation; `result` stays `None` until the first factor, which saves
        // a multiplication by one.
        let mut result: Option<Expr> = None;
        let mut base = self.clone();
        let mut remaining = power;
        while remaining > 0 {
            if remaining & 1 == 1 {
                result = Some(match result {
                    // The highest bit is the last use of `base`.
                    None if remaining == 1 => std::mem::take(&mut base),
                    None => base.clone(),
                    Some(result) => result.checked_mul(&base)?,
                });
            }
            remaining >>= 1;
            if remaining > 0 {
                base = base.checked_mul(&base)?;
            }
        }
        Ok(result.unwrap_or_else(Expr::one))
    }

    /// `self / divisor`. The divisor must be one term without trig factor whose atoms are
    /// parameters (`2·l²`, `m`): the canonical form has negative exponents for parameters only.
    pub fn divide(&self, divisor: &Expr, symbols: &Symbols) -> Result<Self, SymbolicError> {
        let not_invertible = |reason: String| SymbolicError::NotInvertible {
            divisor: divisor.to_text(symbols),
            reason,
        };
        let term = match divisor.terms.as_slice() {
            [] => return Err(SymbolicError::DivisionByZero),
            [term] => term,
            _ => return Err(not_invertible("and it is a sum".to_string())),
        };
        if term.trig() != &Trig::One {
            return Err(not_invertible("and it has a trig factor".to_string()));
        }
        for &(atom, _) in term.monomial().factors() {
            let kind = symbols.kind(atom);
            if kind != Some(SymbolKind::Parameter) {
                return Err(not_invertible(format!(
                    "but {} is {}",
                    symbols.display_name(atom),
                    kind.map_or("not in the registry", SymbolKind::describe)
                )));
            }
        }
        let inverse = Self::single(
            term.coefficient().recip()?,
            term.monomial().checked_inverse()?,
            Trig::One,
        );
        self.checked_mul(&inverse)
    }

    /// The expression multiplied by a rational.
    pub fn scaled(&self, factor: &Rational) -> Self {
        if factor.is_zero() {
            return Self::zero();
        }
        let mut result = self.clone();
        for term in &mut result.terms {
            term.scale(factor);
        }
        result
    }

    /// The value for the given atom values.
    pub fn eval(&self, values: impl Fn(SymbolId) -> f64) -> f64 {
        self.terms.iter().map(|term| term.eval(&values)).sum()
    }

    /// Whether the expression is exactly zero.
    pub fn is_zero(&self) -> bool {
        self.terms.is_empty()
    }

    /// The number of terms.
    pub fn term_count(&self) -> usize {
        self.terms.len()
    }

    /// The terms in canonical order (for emitters).
    pub fn terms(&self) -> &[Term] {
        &self.terms
    }

    /// The value if the expression is a rational constant.
    pub fn as_rational(&self) -> Option<Rational> {
        match self.terms.as_slice() {
            [] => Some(Rational::zero()),
            [term] if term.monomial().is_one() && term.trig() == &Trig::One => {
                Some(term.coefficient().clone())
            }
            _ => None,
        }
    }

    /// The atoms that occur (in monomials or trig arguments), sorted and without duplicates.
    pub fn symbols(&self) -> Vec<SymbolId> {
        let mut atoms: Vec<SymbolId> = self
            .terms
            .iter()
            .flat_map(|term| {
                let in_monomial = term.monomial().factors().iter().map(|(atom, _)| *atom);
                let in_trig = term
                    .trig()
                    .argument()
                    .into_iter()
                    .flat_map(|argument| argument.atoms().iter().map(|(atom, _)| *atom));
                in_monomial.chain(in_trig)
            })
            .collect();
        atoms.sort_unstable();
        atoms.dedup();
        atoms
    }

    /// Whether `atom` occurs (in a monomial or a trig argument).
    pub fn contains(&self, atom: SymbolId) -> bool {
        self.terms
            .iter()
            .any(|term| term.monomial().exponent_of(atom) != 0 || term.trig().contains(atom))
    }

    /// The highest exponent of `atom` over all terms (terms without `atom` count as exponent
    /// 0, and so does the zero expression), or `None` if `atom` occurs inside a trig argument,
    /// where the expression is not a polynomial in it. Negative for `m/l` in `l`.
    pub fn degree_in(&self, atom: SymbolId) -> Option<i32> {
        let mut degree: Option<i32> = None;
        for term in &self.terms {
            if term.trig().contains(atom) {
                return None;
            }
            let exponent = term.monomial().exponent_of(atom);
            degree = Some(degree.map_or(exponent, |degree| degree.max(exponent)));
        }
        Some(degree.unwrap_or(0))
    }

    /// The part multiplying `atom^power`: the terms in which `atom` has exactly that exponent,
    /// with `atom^power` divided out. Exponents are read from monomials only, so trig factors
    /// whose argument contains `atom` count as part of the coefficient. For expressions linear
    /// in accelerations, `coefficient_of(q_ddot, 1)` is a mass-matrix entry.
    pub fn coefficient_of(&self, atom: SymbolId, power: i32) -> Self {
        Self::from_terms(
            self.terms
                .iter()
                .filter(|term| term.monomial().exponent_of(atom) == power)
                .map(|term| {
                    let (coefficient, monomial, trig) = term.clone().into_parts();
                    Term::new(coefficient, monomial.without(atom).0, trig)
                })
                .collect(),
        )
    }

    /// The terms that contain none of `atoms` (neither in a monomial nor a trig argument).
    pub fn constant_in(&self, atoms: &[SymbolId]) -> Self {
        Expr {
            terms: self
                .terms
                .iter()
                .filter(|term| {
                    atoms.iter().all(|&atom| {
                        term.monomial().exponent_of(atom) == 0 && !term.trig().contains(atom)
                    })
                })
                .cloned()
                .collect(),
        }
    }

    /// Collects terms by the part of their monomial over the atoms for which `selected` holds:
    /// `Σ (collected monomial) · (coefficient expression)`, groups in canonical monomial order.
    /// Collecting in accelerations gives mass-matrix rows; printers collect in velocities,
    /// accelerations and inputs.
    pub fn collect_by(&self, selected: impl Fn(SymbolId) -> bool) -> Vec<(Monomial, Expr)> {
        let mut split: Vec<(Monomial, Term)> = self
            .terms
            .iter()
            .map(|term| {
                let (chosen, rest) = term.monomial().split(&selected);
                let (coefficient, _, trig) = term.clone().into_parts();
                (chosen, Term::new(coefficient, rest, trig))
            })
            .collect();
        split.sort_by(|(a, _), (b, _)| a.cmp(b));
        let mut groups: Vec<(Monomial, Vec<Term>)> = Vec::new();
        for (chosen, term) in split {
            match groups.last_mut() {
                Some((last, terms)) if *last == chosen => terms.push(term),
                _ => groups.push((chosen, vec![term])),
            }
        }
        groups.into_iter().map(|(chosen, terms)| (chosen, Self::from_terms(terms))).collect()
    }

    /// Builds an expression from terms in any order: sorts, merges like terms, drops zeros.
    pub(crate) fn from_terms(mut terms: Vec<Term>) -> Self {
        // A stable sort finds the sorted runs that products and derivatives produce (see the
        // monomial order) and merges them instead of sorting from scratch.
        terms.sort_by(Term::cmp_key);
        terms.dedup_by(|later, earlier| {
            let like = earlier.same_key(later);
            if like {
                earlier.absorb(later);
            }
            like
        });
        terms.retain(|term| !term.coefficient().is_zero());
        Expr { terms }
    }

    /// Sums runs of terms that are each already in canonical order (strictly increasing keys,
    /// non-zero coefficients), by balanced pairwise merging: like terms combine as early as
    /// possible and no sort is needed.
    pub(crate) fn from_sorted_runs(runs: Vec<Vec<Term>>) -> Self {
        let mut sums: Vec<Expr> = runs
            .into_iter()
            .filter(|terms| !terms.is_empty())
            .map(|terms| {
                debug_assert!(terms.windows(2).all(|pair| pair[0].cmp_key(&pair[1]).is_lt()));
                Expr { terms }
            })
            .collect();
        while sums.len() > 1 {
            let mut pairs = sums.into_iter();
            let mut merged = Vec::new();
            while let Some(first) = pairs.next() {
                merged.push(match pairs.next() {
                    Some(second) => first + second,
                    None => first,
                });
            }
            sums = merged;
        }
        sums.pop().unwrap_or_default()
    }

    /// The expression of a linear form without π offset (`None` if it has one).
    pub(crate) fn from_linear_form(form: &LinearForm) -> Option<Self> {
        if !form.pi_multiple().is_zero() {
            return None;
        }
        // Degree-one monomials ascend as their atom ids descend (`b < a` for ids `a < b`).
        Some(Expr {
            terms: form
                .atoms()
                .iter()
                .rev()
                .map(|(atom, coefficient)| {
                    Term::new(coefficient.clone(), Monomial::atom(*atom), Trig::One)
                })
                .collect(),
        })
    }

    /// A one-term expression (zero if the coefficient is zero).
    pub(crate) fn single(coefficient: Rational, monomial: Monomial, trig: Trig) -> Self {
        if coefficient.is_zero() {
            return Self::zero();
        }
        Expr { terms: vec![Term::new(coefficient, monomial, trig)] }
    }

    fn trig(function: TrigFunction, angle: &LinearForm) -> Self {
        match Trig::normalized(function, angle.clone()) {
            Some((factor, trig)) => Self::single(factor, Monomial::one(), trig),
            None => Self::zero(),
        }
    }

    /// The linear form of `self`, or an error saying why `context` cannot take it as angle.
    pub(crate) fn angle_for(
        &self,
        context: &str,
        symbols: &Symbols,
    ) -> Result<LinearForm, SymbolicError> {
        let not_an_angle = |reason: String| SymbolicError::NotAnAngle {
            context: context.to_string(),
            argument: self.to_text(symbols),
            reason,
        };
        let mut form = LinearForm::zero();
        for term in &self.terms {
            if term.trig() != &Trig::One {
                return Err(not_an_angle("which contains a trig function".to_string()));
            }
            let atom = match term.monomial().factors() {
                [] => {
                    return Err(not_an_angle(format!(
                        "whose constant {} is not a multiple of π (angles with π are built \
                         with LinearForm::pi_times)",
                        term.coefficient()
                    )));
                }
                [(atom, 1)] => *atom,
                _ => return Err(not_an_angle("which is not linear".to_string())),
            };
            match symbols.kind(atom) {
                Some(kind) if kind.is_angle_atom() => {}
                kind => {
                    let what = kind.map_or("not in the registry", SymbolKind::describe);
                    return Err(not_an_angle(if self.terms.len() == 1 {
                        what.to_string()
                    } else {
                        format!("in which {} is {what}", symbols.display_name(atom))
                    }));
                }
            }
            form = &form + &LinearForm::term(atom, term.coefficient().clone());
        }
        Ok(form)
    }
}

/// The products of the trig factors of two expressions. Mechanics expressions repeat few trig
/// factors over many monomials (a velocity is Σ sin(Φᵢ)·(φ̇₁ + … + φ̇ᵢ)), so each product of
/// two distinct factors is computed once and kept in a table, unless the table would be large.
enum TrigProducts<'a> {
    Table {
        /// For each term of the left and right expression, the index of its trig factor.
        left_index: Vec<usize>,
        right_index: Vec<usize>,
        left: Vec<&'a Trig>,
        right: Vec<&'a Trig>,
        table: Vec<Option<TrigProduct>>,
    },
    Direct,
}

impl<'a> TrigProducts<'a> {
    fn new(left: &'a Expr, right: &'a Expr) -> Self {
        let (left_trigs, left_index) = distinct_trigs(left);
        let (right_trigs, right_index) = distinct_trigs(right);
        let size = left_trigs.len().saturating_mul(right_trigs.len());
        if size > MAX_TRIG_PRODUCT_TABLE {
            return TrigProducts::Direct;
        }
        TrigProducts::Table {
            left_index,
            right_index,
            left: left_trigs,
            right: right_trigs,
            table: vec![None; size],
        }
    }

    /// The product of the trig factors of the `i`-th left and `j`-th right term.
    fn get(&mut self, i: usize, j: usize, left: &Term, right: &Term) -> Cow<'_, TrigProduct> {
        match self {
            TrigProducts::Table { left_index, right_index, left: lefts, right: rights, table } => {
                let (a, b) = (left_index[i], right_index[j]);
                Cow::Borrowed(
                    table[a * rights.len() + b].get_or_insert_with(|| lefts[a].product(rights[b])),
                )
            }
            TrigProducts::Direct => Cow::Owned(left.trig().product(right.trig())),
        }
    }
}

/// The distinct trig factors of `expr` (sorted) and, for each term, the index of its factor.
fn distinct_trigs(expr: &Expr) -> (Vec<&Trig>, Vec<usize>) {
    let mut trigs: Vec<&Trig> = expr.terms.iter().map(Term::trig).collect();
    trigs.sort_unstable();
    trigs.dedup();
    let index = expr
        .terms
        .iter()
        // Every term's factor is in the list, so the search always succeeds.
        .map(|term| trigs.binary_search(&term.trig()).unwrap_or_default())
        .collect();
    (trigs, index)
}

/// The terms of a product under construction: merged ones and a pending chunk.
struct ProductTerms {
    merged: Expr,
    pending: Vec<Term>,
}

impl ProductTerms {
    fn new(expected: usize) -> Self {
        ProductTerms {
            merged: Expr::zero(),
            pending: Vec::with_capacity(expected.min(PRODUCT_CHUNK)),
        }
    }

    fn merge_if_full(&mut self) {
        if self.pending.len() >= PRODUCT_CHUNK {
            let chunk = std::mem::replace(&mut self.pending, Vec::with_capacity(PRODUCT_CHUNK));
            self.merged = std::mem::take(&mut self.merged) + Expr::from_terms(chunk);
        }
    }

    fn finish(self) -> Expr {
        self.merged + Expr::from_terms(self.pending)
    }
}

impl From<Rational> for Expr {
    fn from(value: Rational) -> Self {
        Expr::constant(value)
    }
}

/// Merges two sorted term sequences, summing like terms and dropping cancelled ones.
fn merge(left: impl Iterator<Item = Term>, right: impl Iterator<Item = Term>) -> Expr {
    let (mut left, mut right) = (left.peekable(), right.peekable());
    let mut terms = Vec::with_capacity(left.size_hint().0 + right.size_hint().0);
    loop {
        let ordering = match (left.peek(), right.peek()) {
            (Some(a), Some(b)) => a.cmp_key(b),
            (Some(_), None) => std::cmp::Ordering::Less,
            (None, Some(_)) => std::cmp::Ordering::Greater,
            (None, None) => break,
        };
        let next = match ordering {
            std::cmp::Ordering::Less => left.next(),
            std::cmp::Ordering::Greater => right.next(),
            std::cmp::Ordering::Equal => match (left.next(), right.next()) {
                (Some(mut a), Some(b)) => {
                    a.absorb(&b);
                    Some(a)
                }
                (a, b) => a.or(b),
            },
        };
        if let Some(term) = next
            && !term.coefficient().is_zero()
        {
            terms.push(term);
        }
    }
    Expr { terms }
}

fn negated(mut term: Term) -> Term {
    term.negate();
    term
}

impl Add<&Expr> for &Expr {
    type Output = Expr;
    fn add(self, other: &Expr) -> Expr {
        merge(self.terms.iter().cloned(), other.terms.iter().cloned())
    }
}

impl Add<Expr> for Expr {
    type Output = Expr;
    fn add(self, other: Expr) -> Expr {
        merge(self.terms.into_iter(), other.terms.into_iter())
    }
}

impl Add<&Expr> for Expr {
    type Output = Expr;
    fn add(self, other: &Expr) -> Expr {
        merge(self.terms.into_iter(), other.terms.iter().cloned())
    }
}

impl Add<Expr> for &Expr {
    type Output = Expr;
    fn add(self, other: Expr) -> Expr {
        merge(self.terms.iter().cloned(), other.terms.into_iter())
    }
}

impl Sub<&Expr> for &Expr {
    type Output = Expr;
    fn sub(self, other: &Expr) -> Expr {
        merge(self.terms.iter().cloned(), other.terms.iter().cloned().map(negated))
    }
}

impl Sub<Expr> for Expr {
    type Output = Expr;
    fn sub(self, other: Expr) -> Expr {
        merge(self.terms.into_iter(), other.terms.into_iter().map(negated))
    }
}

impl Sub<&Expr> for Expr {
    type Output = Expr;
    fn sub(self, other: &Expr) -> Expr {
        merge(self.terms.into_iter(), other.terms.iter().cloned().map(negated))
    }
}

impl Sub<Expr> for &Expr {
    type Output = Expr;
    fn sub(self, other: Expr) -> Expr {
        merge(self.terms.iter().cloned(), other.terms.into_iter().map(negated))
    }
}

impl Neg for Expr {
    type Output = Expr;
    fn neg(mut self) -> Expr {
        for term in &mut self.terms {
            term.negate();
        }
        self
    }
}

impl Neg for &Expr {
    type Output = Expr;
    fn neg(self) -> Expr {
        -self.clone()
    }
}

/// The product.
///
/// # Panics
/// If an exponent would exceed [`MAX_EXPONENT`](super::monomial::MAX_EXPONENT) (`x^(2^30)`);
/// [`Expr::checked_mul`] reports that as an error instead.
impl Mul<&Expr> for &Expr {
    type Output = Expr;
    fn mul(self, other: &Expr) -> Expr {
        match self.checked_mul(other) {
            Ok(product) => product,
            Err(error) => panic!("{error} (use Expr::checked_mul to handle this)"),
        }
    }
}

impl Mul<Expr> for Expr {
    type Output = Expr;
    fn mul(self, other: Expr) -> Expr {
        &self * &other
    }
}

impl Mul<&Expr> for Expr {
    type Output = Expr;
    fn mul(self, other: &Expr) -> Expr {
        &self * other
    }
}

impl Mul<Expr> for &Expr {
    type Output = Expr;
    fn mul(self, other: Expr) -> Expr {
        self * &other
    }
}

impl AddAssign<&Expr> for Expr {
    fn add_assign(&mut self, other: &Expr) {
        *self = std::mem::take(self) + other;
    }
}

impl AddAssign<Expr> for Expr {
    fn add_assign(&mut self, other: Expr) {
        *self = std::mem::take(self) + other;
    }
}

impl SubAssign<&Expr> for Expr {
    fn sub_assign(&mut self, other: &Expr) {
        *self = std::mem::take(self) - other;
    }
}

impl SubAssign<Expr> for Expr {
    fn sub_assign(&mut self, other: Expr) {
        *self = std::mem::take(self) - other;
    }
}

impl MulAssign<&Expr> for Expr {
    fn mul_assign(&mut self, other: &Expr) {
        *self = &*self * other;
    }
}

impl MulAssign<Expr> for Expr {
    fn mul_assign(&mut self, other: Expr) {
        *self = &*self * &other;
    }
}

/// Sums many expressions by balanced merging instead of a left-to-right chain of merges.
impl Sum for Expr {
    fn sum<I: Iterator<Item = Expr>>(iter: I) -> Expr {
        Expr::from_sorted_runs(iter.map(|expr| expr.terms).collect())
    }
}

impl<'a> Sum<&'a Expr> for Expr {
    fn sum<I: Iterator<Item = &'a Expr>>(iter: I) -> Expr {
        Expr::from_sorted_runs(iter.map(|expr| expr.terms.clone()).collect())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Expressions and the registry can be shared across threads (arguments are `Arc`s).
    #[test]
    fn expressions_are_send_and_sync() {
        fn assert_send_sync<T: Send + Sync>() {}
        assert_send_sync::<Expr>();
        assert_send_sync::<Symbols>();
        assert_send_sync::<SymbolicError>();
    }

    #[test]
    fn linear_forms_convert_to_canonical_expressions() -> Result<(), SymbolicError> {
        let mut symbols = Symbols::new();
        let a = Expr::symbol(symbols.add_angle_coordinate("a")?);
        let b = Expr::symbol(symbols.add_parameter("b")?);
        let sum = &a - &(&b * &Expr::integer(2));
        let form = sum.as_linear_form(&symbols)?;
        assert_eq!(Expr::from_linear_form(&form), Some(sum));
        let shifted = &form + &LinearForm::pi_times(Rational::one());
        assert_eq!(Expr::from_linear_form(&shifted), None);
        Ok(())
    }
}
