//! Property tests: random expression trees are built with the engine and, independently,
//! evaluated directly in f64. The engine's canonical form must evaluate to the same value, and
//! its derivatives and substitutions must agree with finite differences and with evaluating the
//! tree at substituted values.

use std::f64::consts::PI;

use exo_codegen::symbolic::{Expr, LinearForm, Rational, SymbolId, SymbolicError, Symbols};
use proptest::prelude::*;

/// The atoms of the random trees, in registry order.
struct Atoms {
    symbols: Symbols,
    phi1: SymbolId,
    phi2: SymbolId,
    x: SymbolId,
    a: SymbolId,
    b: SymbolId,
    alpha: SymbolId,
    phi1_dot: SymbolId,
    x_dot: SymbolId,
}

impl Atoms {
    fn new() -> Result<Self, SymbolicError> {
        let mut symbols = Symbols::new();
        let a = symbols.add_parameter("a")?;
        let b = symbols.add_parameter("b")?;
        let alpha = symbols.add_parameter("alpha")?;
        let phi1 = symbols.add_angle_coordinate("phi1")?;
        let phi2 = symbols.add_angle_coordinate("phi2")?;
        let x = symbols.add_length_coordinate("x")?;
        let missing = SymbolicError::UnknownSymbol { id: 0 };
        let phi1_dot = symbols.velocity_of(phi1).ok_or(missing.clone())?;
        let x_dot = symbols.velocity_of(x).ok_or(missing)?;
        Ok(Atoms { symbols, phi1, phi2, x, a, b, alpha, phi1_dot, x_dot })
    }

    /// Atoms a tree may use outside trig arguments (no accelerations, so the time derivative
    /// stays defined).
    fn monomial_atoms(&self) -> [SymbolId; 8] {
        [self.phi1, self.phi2, self.x, self.a, self.b, self.alpha, self.phi1_dot, self.x_dot]
    }

    /// Atoms allowed inside trig arguments.
    fn angle_atoms(&self) -> [SymbolId; 3] {
        [self.phi1, self.phi2, self.alpha]
    }
}

/// An angle: integer coefficients of the angle atoms plus `numerator/denominator · π`.
#[derive(Clone, Debug)]
struct Angle {
    coefficients: [i64; 3],
    pi_numerator: i64,
    pi_denominator: i64,
}

#[derive(Clone, Debug)]
enum Tree {
    Constant(i64, i64),
    /// Index into [`Atoms::monomial_atoms`].
    Atom(usize),
    Add(Box<Tree>, Box<Tree>),
    Sub(Box<Tree>, Box<Tree>),
    Mul(Box<Tree>, Box<Tree>),
    Neg(Box<Tree>),
    Pow(Box<Tree>, u32),
    /// Division by `factor · a` (a parameter, so the engine can divide).
    DivByA(Box<Tree>, i64),
    Sin(Angle),
    Cos(Angle),
}

/// Angles with any of the π offsets a model may use (π/6, π/4, …).
fn angle_strategy() -> impl Strategy<Value = Angle> {
    angle_strategy_with(prop_oneof![Just(1i64), Just(2), Just(3), Just(4), Just(6)])
}

/// Angles whose π offsets are multiples of π/2: the regime in which the canonical form is
/// unique (see the limits in the module documentation of `exo_codegen::symbolic`).
fn quarter_turn_angle_strategy() -> impl Strategy<Value = Angle> {
    angle_strategy_with(prop_oneof![Just(1i64), Just(2)])
}

fn angle_strategy_with(
    pi_denominators: impl Strategy<Value = i64>,
) -> impl Strategy<Value = Angle> {
    (proptest::array::uniform3(-2i64..=2), -8i64..=8, pi_denominators).prop_map(
        |(coefficients, pi_numerator, pi_denominator)| Angle {
            coefficients,
            pi_numerator,
            pi_denominator,
        },
    )
}

fn tree_strategy() -> impl Strategy<Value = Tree> {
    tree_strategy_with(angle_strategy)
}

fn quarter_turn_tree_strategy() -> impl Strategy<Value = Tree> {
    tree_strategy_with(quarter_turn_angle_strategy)
}

/// Constants, atoms, sines and cosines of angles drawn from `angles`.
fn leaf_strategy<S: Strategy<Value = Angle> + 'static>(
    angles: impl Fn() -> S + 'static,
) -> impl Strategy<Value = Tree> + Clone {
    prop_oneof![
        (-5i64..=5, 1i64..=4).prop_map(|(n, d)| Tree::Constant(n, d)),
        (0usize..8).prop_map(Tree::Atom),
        angles().prop_map(Tree::Sin),
        angles().prop_map(Tree::Cos),
    ]
}

fn tree_strategy_with<S: Strategy<Value = Angle> + 'static>(
    angles: impl Fn() -> S + 'static,
) -> impl Strategy<Value = Tree> {
    let leaf = leaf_strategy(angles);
    // Binary nodes are favoured so that trees expand into sums of dozens of terms.
    leaf.prop_recursive(6, 96, 2, |inner| {
        prop_oneof![
            3 => (inner.clone(), inner.clone())
                .prop_map(|(l, r)| Tree::Add(Box::new(l), Box::new(r))),
            2 => (inner.clone(), inner.clone())
                .prop_map(|(l, r)| Tree::Sub(Box::new(l), Box::new(r))),
            3 => (inner.clone(), inner.clone())
                .prop_map(|(l, r)| Tree::Mul(Box::new(l), Box::new(r))),
            1 => inner.clone().prop_map(|t| Tree::Neg(Box::new(t))),
            1 => (inner.clone(), 0u32..=3).prop_map(|(t, n)| Tree::Pow(Box::new(t), n)),
            1 => (inner, prop_oneof![Just(1i64), Just(-2), Just(3)])
                .prop_map(|(t, k)| Tree::DivByA(Box::new(t), k)),
        ]
    })
}

/// Replacements for a substitution: sums and products of at most four leaves, without
/// powers. Every occurrence of the replaced atom is expanded with the replacement, to the
/// powers the tree raises it to, so a replacement as large as a whole tree (dozens of terms,
/// raised to a nested power) made one case of the substitution test run for over 20 minutes;
/// a small polynomial with trig factors exercises the same substitution and expansion code.
fn replacement_strategy() -> impl Strategy<Value = Tree> {
    leaf_strategy(angle_strategy).prop_recursive(2, 4, 2, |inner| {
        prop_oneof![
            (inner.clone(), inner.clone()).prop_map(|(l, r)| Tree::Add(Box::new(l), Box::new(r))),
            (inner.clone(), inner.clone()).prop_map(|(l, r)| Tree::Sub(Box::new(l), Box::new(r))),
            (inner.clone(), inner).prop_map(|(l, r)| Tree::Mul(Box::new(l), Box::new(r))),
        ]
    })
}

/// The largest product of the exponents of the powers nested along one path of `tree` (an
/// exponent of 0 or 1 counting as 1): the power a substituted atom can be raised to.
fn nested_power(tree: &Tree) -> u32 {
    match tree {
        Tree::Constant(..) | Tree::Atom(_) | Tree::Sin(_) | Tree::Cos(_) => 1,
        Tree::Add(l, r) | Tree::Sub(l, r) | Tree::Mul(l, r) => nested_power(l).max(nested_power(r)),
        Tree::Neg(t) | Tree::DivByA(t, _) => nested_power(t),
        Tree::Pow(t, n) => (*n).max(1).saturating_mul(nested_power(t)),
    }
}

/// Values for every symbol of the registry, indexed by id.
fn values_strategy(count: usize) -> impl Strategy<Value = Vec<f64>> {
    proptest::collection::vec(-2.0f64..2.0, count)
}

fn angle_form(angle: &Angle, atoms: &Atoms) -> Result<LinearForm, SymbolicError> {
    let mut sum = Expr::zero();
    for (atom, coefficient) in atoms.angle_atoms().iter().zip(angle.coefficients) {
        sum += Expr::symbol(*atom) * Expr::integer(coefficient);
    }
    let offset = Rational::new(angle.pi_numerator, angle.pi_denominator)?;
    Ok(sum.as_linear_form(&atoms.symbols)? + LinearForm::pi_times(offset))
}

/// The tree built with the engine's operations.
fn build(tree: &Tree, atoms: &Atoms) -> Result<Expr, SymbolicError> {
    Ok(match tree {
        Tree::Constant(n, d) => Expr::rational(*n, *d)?,
        Tree::Atom(index) => Expr::symbol(atoms.monomial_atoms()[*index]),
        Tree::Add(l, r) => build(l, atoms)? + build(r, atoms)?,
        Tree::Sub(l, r) => build(l, atoms)? - build(r, atoms)?,
        Tree::Mul(l, r) => build(l, atoms)?.checked_mul(&build(r, atoms)?)?,
        Tree::Neg(t) => -build(t, atoms)?,
        Tree::Pow(t, n) => build(t, atoms)?.pow(*n)?,
        Tree::DivByA(t, k) => {
            build(t, atoms)?.divide(&(Expr::symbol(atoms.a) * Expr::integer(*k)), &atoms.symbols)?
        }
        Tree::Sin(angle) => Expr::sin_of(&angle_form(angle, atoms)?),
        Tree::Cos(angle) => Expr::cos_of(&angle_form(angle, atoms)?),
    })
}

/// The tree evaluated directly, and a bound on the magnitudes that enter the result (the
/// tolerance scale: cancellation can make the value itself arbitrarily small).
fn direct(tree: &Tree, atoms: &Atoms, values: &dyn Fn(SymbolId) -> f64) -> (f64, f64) {
    match tree {
        Tree::Constant(n, d) => {
            let value = *n as f64 / *d as f64;
            (value, value.abs())
        }
        Tree::Atom(index) => {
            let value = values(atoms.monomial_atoms()[*index]);
            (value, value.abs())
        }
        Tree::Add(l, r) | Tree::Sub(l, r) => {
            let ((x, sx), (y, sy)) = (direct(l, atoms, values), direct(r, atoms, values));
            (if matches!(tree, Tree::Add(..)) { x + y } else { x - y }, sx + sy)
        }
        Tree::Mul(l, r) => {
            let ((x, sx), (y, sy)) = (direct(l, atoms, values), direct(r, atoms, values));
            (x * y, sx * sy)
        }
        Tree::Neg(t) => {
            let (x, s) = direct(t, atoms, values);
            (-x, s)
        }
        Tree::Pow(t, n) => {
            let (x, s) = direct(t, atoms, values);
            (x.powi(*n as i32), s.powi(*n as i32))
        }
        Tree::DivByA(t, k) => {
            let (x, s) = direct(t, atoms, values);
            let divisor = *k as f64 * values(atoms.a);
            (x / divisor, s / divisor.abs())
        }
        Tree::Sin(angle) | Tree::Cos(angle) => {
            let argument = atoms
                .angle_atoms()
                .iter()
                .zip(angle.coefficients)
                .map(|(atom, coefficient)| coefficient as f64 * values(*atom))
                .sum::<f64>()
                + angle.pi_numerator as f64 / angle.pi_denominator as f64 * PI;
            let value = if matches!(tree, Tree::Sin(_)) { argument.sin() } else { argument.cos() };
            (value, 1.0)
        }
    }
}

/// Parameters stay away from zero (`a` is a divisor); everything else is free.
fn adjust(values: &mut [f64], atoms: &Atoms) {
    for parameter in [atoms.a, atoms.b, atoms.alpha] {
        let value = &mut values[parameter.index()];
        *value = 0.5 + value.abs() * 0.75;
    }
}

/// Richardson-extrapolated central difference of `f` at 0 (error O(h⁴)).
fn derivative_at_zero(f: impl Fn(f64) -> f64) -> f64 {
    let h = 1e-3;
    let central = |h: f64| (f(h) - f(-h)) / (2.0 * h);
    (4.0 * central(h / 2.0) - central(h)) / 3.0
}

/// The canonical-form invariant, checked from outside: terms strictly increasing in
/// (monomial, trig factor), no zero coefficients.
fn check_canonical(expr: &Expr) -> Result<(), TestCaseError> {
    let terms = expr.terms();
    for pair in terms.windows(2) {
        let key = |index: usize| (pair[index].monomial(), pair[index].trig());
        prop_assert!(key(0) < key(1), "out of order: {:?} then {:?}", pair[0], pair[1]);
    }
    prop_assert!(terms.iter().all(|term| !term.coefficient().is_zero()));
    Ok(())
}

fn failure(error: SymbolicError) -> TestCaseError {
    TestCaseError::fail(error.to_string())
}

/// Trees whose magnitudes are astronomically large (high powers of quotients) carry no
/// information at double precision; they are skipped.
const MAX_SCALE: f64 = 1e8;

proptest! {
    #![proptest_config(ProptestConfig::with_cases(256))]

    #[test]
    fn canonical_form_evaluates_like_the_tree(tree in tree_strategy(), values in values_strategy(16)) {
        let atoms = Atoms::new().map_err(failure)?;
        let mut values = values;
        values.truncate(atoms.symbols.len());
        adjust(&mut values, &atoms);
        let lookup = |id: SymbolId| values[id.index()];
        let (expected, scale) = direct(&tree, &atoms, &lookup);
        prop_assume!(scale < MAX_SCALE);
        let expr = build(&tree, &atoms).map_err(failure)?;
        check_canonical(&expr)?;
        let actual = expr.eval(lookup);
        prop_assert!(
            (actual - expected).abs() <= 1e-9 * (1.0 + scale),
            "engine {actual}, direct {expected}, scale {scale}, expr {}",
            expr.to_text(&atoms.symbols)
        );
    }

    #[test]
    fn diff_agrees_with_finite_differences(
        tree in tree_strategy(),
        values in values_strategy(16),
        atom_index in 0usize..8,
    ) {
        let atoms = Atoms::new().map_err(failure)?;
        let mut values = values;
        values.truncate(atoms.symbols.len());
        adjust(&mut values, &atoms);
        let atom = atoms.monomial_atoms()[atom_index];
        let (_, scale) = direct(&tree, &atoms, &|id: SymbolId| values[id.index()]);
        prop_assume!(scale < MAX_SCALE);
        let numeric = derivative_at_zero(|h| {
            let shifted = |id: SymbolId| values[id.index()] + if id == atom { h } else { 0.0 };
            direct(&tree, &atoms, &shifted).0
        });
        let expr = build(&tree, &atoms).map_err(failure)?;
        let derivative = expr.diff(atom);
        check_canonical(&derivative)?;
        let symbolic = derivative.eval(|id| values[id.index()]);
        prop_assert!(
            (symbolic - numeric).abs() <= 1e-6 * (1.0 + scale),
            "d/d{}: engine {symbolic}, finite difference {numeric}, scale {scale}",
            atoms.symbols.name(atom).unwrap_or("?")
        );
    }

    #[test]
    fn time_derivative_follows_the_chain_rule(
        tree in tree_strategy(),
        values in values_strategy(16),
    ) {
        // Along q(t) = q₀ + q̇₀ t + ½ q̈₀ t², q̇(t) = q̇₀ + q̈₀ t for every coordinate, with
        // constant parameters, d/dt of the tree at t = 0 is what time_derivative must give at
        // (q₀, q̇₀, q̈₀).
        let atoms = Atoms::new().map_err(failure)?;
        let mut values = values;
        values.truncate(atoms.symbols.len());
        adjust(&mut values, &atoms);
        let (_, scale) = direct(&tree, &atoms, &|id: SymbolId| values[id.index()]);
        prop_assume!(scale < MAX_SCALE);
        let symbols = &atoms.symbols;
        let at_time = |t: f64| {
            let mut moved = values.clone();
            for coordinate in symbols.coordinates() {
                let (Some(v), Some(a)) =
                    (symbols.velocity_of(coordinate), symbols.acceleration_of(coordinate))
                else {
                    continue;
                };
                let (q0, v0, a0) = (values[coordinate.index()], values[v.index()], values[a.index()]);
                moved[coordinate.index()] = q0 + v0 * t + 0.5 * a0 * t * t;
                moved[v.index()] = v0 + a0 * t;
            }
            moved
        };
        let numeric = derivative_at_zero(|t| {
            let moved = at_time(t);
            direct(&tree, &atoms, &|id: SymbolId| moved[id.index()]).0
        });
        let expr = build(&tree, &atoms).map_err(failure)?;
        let derivative = expr.time_derivative(symbols).map_err(failure)?;
        check_canonical(&derivative)?;
        let symbolic = derivative.eval(|id| values[id.index()]);
        prop_assert!(
            (symbolic - numeric).abs() <= 1e-6 * (1.0 + scale),
            "engine {symbolic}, finite difference {numeric}, scale {scale}"
        );
    }

    #[test]
    fn substitution_agrees_with_evaluation_at_the_substituted_value(
        tree in tree_strategy(),
        replacement in replacement_strategy(),
        angle in angle_strategy(),
        values in values_strategy(16),
        target in 0usize..3,
    ) {
        // A replacement of a few terms raised to the 27th power or more expands into
        // thousands of terms; those cases test nothing the others do not.
        prop_assume!(nested_power(&tree) <= 9);
        let atoms = Atoms::new().map_err(failure)?;
        let mut values = values;
        values.truncate(atoms.symbols.len());
        adjust(&mut values, &atoms);
        let lookup = |id: SymbolId| values[id.index()];
        let expr = build(&tree, &atoms).map_err(failure)?;
        let symbols = &atoms.symbols;
        // x and b never occur inside trig arguments or as divisors: any tree may replace them.
        // φ1 occurs inside trig arguments: it is replaced by an angle without π offset.
        let (atom, replacement_tree) = match target {
            0 => (atoms.x, replacement),
            1 => (atoms.b, replacement),
            _ => (
                atoms.phi1,
                Tree::Add(
                    Box::new(Tree::Mul(Box::new(Tree::Constant(angle.coefficients[0], 1)), Box::new(Tree::Atom(1)))),
                    Box::new(Tree::Mul(Box::new(Tree::Constant(angle.coefficients[1], 1)), Box::new(Tree::Atom(5)))),
                ),
            ),
        };
        let (replacement_value, replacement_scale) = direct(&replacement_tree, &atoms, &lookup);
        let substituted_values = |id: SymbolId| if id == atom { replacement_value } else { values[id.index()] };
        let (expected, scale) = direct(&tree, &atoms, &substituted_values);
        prop_assume!(scale < MAX_SCALE && replacement_scale < MAX_SCALE);
        let replacement_expr = build(&replacement_tree, &atoms).map_err(failure)?;
        let result = expr.substitute(atom, &replacement_expr, symbols).map_err(failure)?;
        check_canonical(&result)?;
        prop_assert!(!result.contains(atom) || replacement_expr.contains(atom));
        let actual = result.eval(lookup);
        prop_assert!(
            (actual - expected).abs() <= 1e-9 * (1.0 + scale),
            "engine {actual}, direct {expected}, scale {scale}"
        );
    }

    #[test]
    fn angle_substitution_with_pi_offsets(
        tree in tree_strategy(),
        angle in angle_strategy(),
        values in values_strategy(16),
    ) {
        let atoms = Atoms::new().map_err(failure)?;
        let mut values = values;
        values.truncate(atoms.symbols.len());
        adjust(&mut values, &atoms);
        let lookup = |id: SymbolId| values[id.index()];
        let expr = build(&tree, &atoms).map_err(failure)?;
        // φ1 := c₂ φ2 + c₃ α + kπ (the angle's own φ1 coefficient is dropped).
        let without_phi1 = Angle { coefficients: [0, angle.coefficients[1], angle.coefficients[2]], ..angle };
        let form = angle_form(&without_phi1, &atoms).map_err(failure)?;
        let replacement_value = form.eval(&lookup);
        let in_monomial = expr.terms().iter().any(|term| term.monomial().exponent_of(atoms.phi1) != 0);
        match expr.substitute_angle(atoms.phi1, &form, &atoms.symbols) {
            Ok(result) => {
                check_canonical(&result)?;
                let substituted = |id: SymbolId| if id == atoms.phi1 { replacement_value } else { values[id.index()] };
                let (expected, scale) = direct(&tree, &atoms, &substituted);
                prop_assume!(scale < MAX_SCALE);
                let actual = result.eval(lookup);
                prop_assert!((actual - expected).abs() <= 1e-9 * (1.0 + scale));
            }
            Err(SymbolicError::InvalidSubstitution { .. }) => {
                prop_assert!(in_monomial && !form.pi_multiple().is_zero());
            }
            Err(other) => return Err(failure(other)),
        }
    }

    /// Exactness: equal functions are equal structures (for quarter-turn π offsets).
    #[test]
    fn algebraic_laws_hold_structurally(
        first in quarter_turn_tree_strategy(),
        second in quarter_turn_tree_strategy(),
        third in quarter_turn_tree_strategy(),
    ) {
        let atoms = Atoms::new().map_err(failure)?;
        let (e, f, g) = (
            build(&first, &atoms).map_err(failure)?,
            build(&second, &atoms).map_err(failure)?,
            build(&third, &atoms).map_err(failure)?,
        );
        prop_assert_eq!(&e + &f, &f + &e);
        prop_assert_eq!(&e * &f, &f * &e);
        prop_assert_eq!((&e + &f) + &g, &e + &(&f + &g));
        prop_assert_eq!((&e * &f) * &g, &e * &(&f * &g));
        prop_assert_eq!((&e + &f) * &g, &e * &g + &f * &g);
        prop_assert!((&e - &e).is_zero());
        prop_assert_eq!([e.clone(), f.clone(), g.clone()].into_iter().sum::<Expr>(), &(&e + &f) + &g);
        // The product rule, structurally.
        prop_assert_eq!((&e * &f).diff(atoms.phi1), e.diff(atoms.phi1) * &f + &e * f.diff(atoms.phi1));
    }
}
