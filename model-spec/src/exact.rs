//! What the exact symbolic derivation of `codegen` can represent, decided on a model's
//! expressions, so that the loader reports every expression the derivation would refuse, at
//! its place in the file, before any derivation runs.
//!
//! The rules are one walk over the syntax, [`lower`] for a quantity and [`lower_angle`] for
//! an angle, generic over the arithmetic it drives (an [`Algebra`]): `codegen` lowers into
//! its exact engine through it, and [`check`] walks every expression of a model over
//! [`Shape`]s, which know what the engine's operations require of their operands without
//! computing anything. The walk's rules: π only inside an angle; no `sqrt` (a derived
//! parameter computes it); whole-number powers up to [`MAX_WRITTEN_POWER`]; an angle (a
//! body's `angle`, the argument of sin or cos) is a sum of angle coordinates and parameters
//! with constant factors, plus a multiple of π. The shapes' rules are the engine's: a divisor
//! is a non-zero number times a product of parameters (no coordinate, no sum); a length
//! coordinate or a rate is not an angle; and no coordinate's power may exceed what the
//! generated code emits ([`MAX_EMITTED_POWER`]), which bounds a position to half of it,
//! because the kinetic energy squares its derivatives.

use std::collections::{BTreeMap, HashMap};

use crate::checks::RATE_SUFFIX;
use crate::diagnostic::{Diagnostic, ErrorKind, Span};
use crate::expr::{BinaryOp, Expr, ExprKind, Function};
use crate::model::{CoordinateKind, Model, ParameterId};

/// The largest power of a written exponent (`x^64`); beyond it the terms grow without use.
pub const MAX_WRITTEN_POWER: i32 = 64;

/// The largest power of a coordinate or rate the generated code multiplies out.
pub const MAX_EMITTED_POWER: i32 = 16;

/// The largest power of a coordinate in a position: the kinetic energy holds the squares of
/// the positions' derivatives, which double it.
const MAX_POSITION_POWER: i64 = MAX_EMITTED_POWER as i64 / 2;

/// The trigonometric functions the derivation keeps exactly.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Trig {
    Sin,
    Cos,
}

/// The arithmetic [`lower`] and [`lower_angle`] drive: values (quantities), angles (linear
/// forms) and constant factors of angles. An operation the algebra cannot do is a
/// diagnostic at `span`, the operation's place in the file.
pub trait Algebra {
    type Value;
    type Angle;
    type Factor;

    fn number(&self, literal: &str, value: f64, span: Span) -> Result<Self::Value, Diagnostic>;
    fn symbol(&self, name: &str, span: Span) -> Result<Self::Value, Diagnostic>;
    fn negate(&self, value: Self::Value) -> Self::Value;
    fn add(&self, lhs: Self::Value, rhs: Self::Value) -> Self::Value;
    fn subtract(&self, lhs: Self::Value, rhs: Self::Value) -> Self::Value;
    fn multiply(
        &self,
        lhs: Self::Value,
        rhs: Self::Value,
        span: Span,
    ) -> Result<Self::Value, Diagnostic>;
    /// `lhs / rhs`; `divisor` is the divisor's syntax, for the message.
    fn divide(
        &self,
        lhs: Self::Value,
        rhs: Self::Value,
        divisor: &Expr,
    ) -> Result<Self::Value, Diagnostic>;
    /// `base^exponent` for a whole exponent of at most [`MAX_WRITTEN_POWER`] in magnitude;
    /// `syntax` is the whole power.
    fn power(
        &self,
        base: Self::Value,
        exponent: i32,
        syntax: &Expr,
    ) -> Result<Self::Value, Diagnostic>;
    fn trig(&self, function: Trig, angle: &Self::Angle) -> Self::Value;
    /// The value as a constant factor of an angle, if it is one.
    fn factor(&self, value: &Self::Value) -> Option<Self::Factor>;
    fn reciprocal(&self, factor: Self::Factor, span: Span) -> Result<Self::Factor, Diagnostic>;
    fn pi(&self) -> Self::Angle;
    fn zero_angle(&self) -> Self::Angle;
    fn angle_symbol(&self, name: &str, span: Span) -> Result<Self::Angle, Diagnostic>;
    fn negate_angle(&self, angle: Self::Angle) -> Self::Angle;
    fn add_angles(&self, lhs: Self::Angle, rhs: Self::Angle) -> Self::Angle;
    fn subtract_angles(&self, lhs: Self::Angle, rhs: Self::Angle) -> Self::Angle;
    fn scale_angle(&self, angle: Self::Angle, factor: &Self::Factor) -> Self::Angle;
}

/// `syntax` as a value of `algebra`: a polynomial in the symbols with sines and cosines of
/// angles.
pub fn lower<A: Algebra>(algebra: &A, syntax: &Expr) -> Result<A::Value, Diagnostic> {
    let unsupported = |message: String, hint: &str| {
        Diagnostic::new(ErrorKind::UnsupportedExpression, syntax.span, message).with_hint(hint)
    };
    match &syntax.kind {
        ExprKind::Number { literal, value } => algebra.number(literal, *value, syntax.span),
        ExprKind::Pi => Err(unsupported(
            "π can only be part of an angle (a body's `angle`, or inside sin/cos)".into(),
            "a length or mass involving π is a number: make it a derived parameter",
        )),
        ExprKind::Symbol(name) => algebra.symbol(name, syntax.span),
        ExprKind::Neg(inner) => Ok(algebra.negate(lower(algebra, inner)?)),
        ExprKind::Binary { op, lhs, rhs } => {
            let left = lower(algebra, lhs)?;
            match op {
                BinaryOp::Add => Ok(algebra.add(left, lower(algebra, rhs)?)),
                BinaryOp::Sub => Ok(algebra.subtract(left, lower(algebra, rhs)?)),
                BinaryOp::Mul => algebra.multiply(left, lower(algebra, rhs)?, syntax.span),
                BinaryOp::Div => algebra.divide(left, lower(algebra, rhs)?, rhs),
                BinaryOp::Pow => {
                    let exponent = whole_exponent(rhs).ok_or_else(|| {
                        unsupported(
                            format!("the exponent `{rhs}` is not a whole number from -{MAX_WRITTEN_POWER} to {MAX_WRITTEN_POWER}"),
                            "the equations are polynomials: use whole-number powers, or a derived parameter",
                        )
                    })?;
                    algebra.power(left, exponent, syntax)
                }
            }
        }
        ExprKind::Call { function: Function::Sin, argument } => {
            Ok(algebra.trig(Trig::Sin, &lower_angle(algebra, argument)?))
        }
        ExprKind::Call { function: Function::Cos, argument } => {
            Ok(algebra.trig(Trig::Cos, &lower_angle(algebra, argument)?))
        }
        ExprKind::Call { function: Function::Sqrt, .. } => Err(unsupported(
            "`sqrt` is not available in the symbolic equations".into(),
            "compute it once in a derived parameter (`derived: sqrt(...)`) and use that",
        )),
    }
}

/// `syntax` as an angle of `algebra`: a linear combination of angle coordinates and
/// parameters with constant factors, plus a rational multiple of π.
pub fn lower_angle<A: Algebra>(algebra: &A, syntax: &Expr) -> Result<A::Angle, Diagnostic> {
    let not_linear = |why: String| {
        Diagnostic::new(ErrorKind::UnsupportedExpression, syntax.span, format!("`{syntax}` is not an angle the equations can use: {why}"))
            .with_hint("an angle is a sum of angle coordinates and parameters with rational factors, plus a multiple of pi, e.g. `pi/2 - psi`")
    };
    match &syntax.kind {
        ExprKind::Pi => Ok(algebra.pi()),
        ExprKind::Number { value, .. } if *value == 0.0 => Ok(algebra.zero_angle()),
        ExprKind::Number { literal, .. } => Err(not_linear(format!(
            "the constant {literal} rad is not a multiple of pi (exact values of its sine and cosine are unknown)"
        ))),
        ExprKind::Symbol(name) => algebra.angle_symbol(name, syntax.span),
        ExprKind::Neg(inner) => Ok(algebra.negate_angle(lower_angle(algebra, inner)?)),
        ExprKind::Binary { op: BinaryOp::Add, lhs, rhs } => {
            Ok(algebra.add_angles(lower_angle(algebra, lhs)?, lower_angle(algebra, rhs)?))
        }
        ExprKind::Binary { op: BinaryOp::Sub, lhs, rhs } => {
            Ok(algebra.subtract_angles(lower_angle(algebra, lhs)?, lower_angle(algebra, rhs)?))
        }
        ExprKind::Binary { op: BinaryOp::Mul, lhs, rhs } => {
            match (constant(algebra, lhs), constant(algebra, rhs)) {
                (Some(factor), _) => Ok(algebra.scale_angle(lower_angle(algebra, rhs)?, &factor)),
                (_, Some(factor)) => Ok(algebra.scale_angle(lower_angle(algebra, lhs)?, &factor)),
                _ => Err(not_linear("a product of two non-constant factors".into())),
            }
        }
        ExprKind::Binary { op: BinaryOp::Div, lhs, rhs } => {
            let divisor = constant(algebra, rhs)
                .ok_or_else(|| not_linear("division by a non-constant".into()))?;
            let factor = algebra.reciprocal(divisor, rhs.span)?;
            Ok(algebra.scale_angle(lower_angle(algebra, lhs)?, &factor))
        }
        ExprKind::Binary { op: BinaryOp::Pow, .. } => Err(not_linear("a power".into())),
        ExprKind::Call { function, .. } => {
            Err(not_linear(format!("a call of `{}`", function.name())))
        }
    }
}

/// The value of a constant expression (no symbols) as an angle's factor, if it is one.
fn constant<A: Algebra>(algebra: &A, syntax: &Expr) -> Option<A::Factor> {
    if !syntax.symbols().is_empty() {
        return None;
    }
    lower(algebra, syntax).ok().and_then(|value| algebra.factor(&value))
}

/// `n` in `x^n`, when the exponent is written as a whole number (possibly negative) of at
/// most [`MAX_WRITTEN_POWER`] in magnitude.
fn whole_exponent(syntax: &Expr) -> Option<i32> {
    match &syntax.kind {
        ExprKind::Number { value, .. }
            if value.fract() == 0.0 && value.abs() <= f64::from(MAX_WRITTEN_POWER) =>
        {
            Some(*value as i32)
        }
        ExprKind::Neg(inner) => whole_exponent(inner).map(|n| -n),
        _ => None,
    }
}

/// What the engine's operations need to know of a value, without the value: the highest
/// power each coordinate and rate can reach in it, whether it is a non-zero number times a
/// product of parameters (a divisor the engine can invert), and its number if it is a
/// constant.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Shape {
    powers: BTreeMap<String, i64>,
    invertible: bool,
    constant: Option<f64>,
}

impl Shape {
    /// The coordinate or rate with the highest power, and that power.
    fn highest_power(&self) -> Option<(&str, i64)> {
        self.powers
            .iter()
            .max_by_key(|(name, power)| (**power, std::cmp::Reverse(name.as_str())))
            .map(|(name, power)| (name.as_str(), *power))
    }

    fn merged(self, other: Shape, combine: impl Fn(i64, i64) -> i64) -> BTreeMap<String, i64> {
        let mut powers = self.powers;
        for (name, power) in other.powers {
            let entry = powers.entry(name).or_insert(0);
            *entry = combine(*entry, power);
        }
        powers
    }
}

/// The [`Algebra`] of [`Shape`]s over the symbols of one model.
struct Shapes<'m> {
    model: &'m Model,
    /// The parameters by name, so that a symbol is looked up without reading the list.
    parameters: HashMap<&'m str, ParameterId>,
}

/// What a symbol of a model expression is, for the engine.
enum Atom {
    Parameter,
    AngleCoordinate,
    LengthCoordinate,
    Rate,
}

impl Shapes<'_> {
    fn atom(&self, name: &str) -> Option<Atom> {
        if self.parameters.contains_key(name) {
            return Some(Atom::Parameter);
        }
        if let Some(id) = self.model.coordinate(name) {
            return Some(match self.model.coordinates[id.0].kind {
                CoordinateKind::Angle(_) => Atom::AngleCoordinate,
                CoordinateKind::Length => Atom::LengthCoordinate,
            });
        }
        name.strip_suffix(RATE_SUFFIX)
            .filter(|base| self.model.coordinate(base).is_some())
            .map(|_| Atom::Rate)
    }

    fn unknown(name: &str, span: Span) -> Diagnostic {
        Diagnostic::new(ErrorKind::UnknownSymbol, span, format!("unknown symbol `{name}`"))
            .with_hint("declare it under `parameters` or `coordinates`")
    }

    fn not_invertible(divisor: &Expr, span: Span) -> Diagnostic {
        Diagnostic::new(
            ErrorKind::UnsupportedExpression,
            span,
            format!("cannot divide by `{divisor}`: a divisor in the equations is a non-zero number times a product of parameters"),
        )
        .with_hint("the equations are polynomials in the coordinates: divide by parameters only, and compute a quotient by a sum once in a derived parameter (e.g. `derived: 1/(a + b)`)")
    }
}

impl Algebra for Shapes<'_> {
    type Value = Shape;
    type Angle = ();
    type Factor = Shape;

    fn number(&self, _literal: &str, value: f64, _span: Span) -> Result<Shape, Diagnostic> {
        Ok(Shape { powers: BTreeMap::new(), invertible: value != 0.0, constant: Some(value) })
    }

    fn symbol(&self, name: &str, span: Span) -> Result<Shape, Diagnostic> {
        match self.atom(name).ok_or_else(|| Self::unknown(name, span))? {
            Atom::Parameter => Ok(Shape { invertible: true, ..Shape::default() }),
            _ => Ok(Shape { powers: BTreeMap::from([(name.to_string(), 1)]), ..Shape::default() }),
        }
    }

    fn negate(&self, value: Shape) -> Shape {
        Shape { constant: value.constant.map(|c| -c), ..value }
    }

    fn add(&self, lhs: Shape, rhs: Shape) -> Shape {
        // A sum is never a divisor, even of constants: its exact value may be zero where
        // the floating-point one is not.
        let constant = lhs.constant.zip(rhs.constant).map(|(a, b)| a + b);
        Shape { powers: lhs.merged(rhs, i64::max), invertible: false, constant }
    }

    fn subtract(&self, lhs: Shape, rhs: Shape) -> Shape {
        let constant = lhs.constant.zip(rhs.constant).map(|(a, b)| a - b);
        Shape { powers: lhs.merged(rhs, i64::max), invertible: false, constant }
    }

    fn multiply(&self, lhs: Shape, rhs: Shape, _span: Span) -> Result<Shape, Diagnostic> {
        let invertible = lhs.invertible && rhs.invertible;
        let constant = lhs.constant.zip(rhs.constant).map(|(a, b)| a * b);
        Ok(Shape { powers: lhs.merged(rhs, i64::saturating_add), invertible, constant })
    }

    fn divide(&self, lhs: Shape, rhs: Shape, divisor: &Expr) -> Result<Shape, Diagnostic> {
        if !rhs.invertible {
            return Err(Self::not_invertible(divisor, divisor.span));
        }
        let constant = lhs.constant.zip(rhs.constant).map(|(a, b)| a / b);
        Ok(Shape { constant, ..lhs })
    }

    fn power(&self, base: Shape, exponent: i32, syntax: &Expr) -> Result<Shape, Diagnostic> {
        if exponent < 0 && !base.invertible {
            return Err(Self::not_invertible(syntax, syntax.span));
        }
        let times = i64::from(exponent.unsigned_abs());
        Ok(Shape {
            powers: base.powers.into_iter().map(|(n, p)| (n, p.saturating_mul(times))).collect(),
            invertible: base.invertible,
            constant: base.constant.map(|c| c.powi(exponent)),
        })
    }

    /// A sine or cosine adds no power, and is no divisor or factor even when constant: the
    /// engine keeps `sin(pi/3)` as a trig factor.
    fn trig(&self, _function: Trig, _angle: &()) -> Shape {
        Shape::default()
    }

    fn factor(&self, value: &Shape) -> Option<Shape> {
        value.constant.is_some().then(|| value.clone())
    }

    fn reciprocal(&self, factor: Shape, span: Span) -> Result<Shape, Diagnostic> {
        if factor.invertible {
            Ok(factor)
        } else {
            Err(Diagnostic::new(
                ErrorKind::UnsupportedExpression,
                span,
                "an angle's divisor must be a non-zero number or product of numbers",
            )
            .with_hint("write the factor as one number, e.g. `phi/2`"))
        }
    }

    fn pi(&self) {}

    fn zero_angle(&self) {}

    fn angle_symbol(&self, name: &str, span: Span) -> Result<(), Diagnostic> {
        let not_angle = |what: &str| {
            Diagnostic::new(
                ErrorKind::UnsupportedExpression,
                span,
                format!("`{name}` is {what}, not an angle"),
            )
            .with_hint("the argument of sin and cos, and a body's angle, are sums of angle coordinates and parameters with constant factors, plus a multiple of pi")
        };
        match self.atom(name).ok_or_else(|| Self::unknown(name, span))? {
            Atom::Parameter | Atom::AngleCoordinate => Ok(()),
            Atom::LengthCoordinate => Err(not_angle("a length coordinate")),
            Atom::Rate => Err(not_angle("a coordinate rate")),
        }
    }

    fn negate_angle(&self, _angle: ()) {}

    fn add_angles(&self, _lhs: (), _rhs: ()) {}

    fn subtract_angles(&self, _lhs: (), _rhs: ()) {}

    fn scale_angle(&self, _angle: (), _factor: &Shape) {}
}

/// Every expression of `model` that the derivation lowers, checked by the walk over
/// [`Shape`]s; positions and torque laws also for the powers the generated code can emit.
/// Needs a model whose names all resolve.
pub fn check(model: &Model) -> Vec<Diagnostic> {
    let shapes = Shapes { model, parameters: model.parameter_names() };
    let mut diagnostics = Vec::new();
    let mut quantity = |expr: &Expr, limit: Option<(i64, &str)>| {
        let shape = match lower(&shapes, expr) {
            Ok(shape) => shape,
            Err(diagnostic) => return diagnostics.push(diagnostic),
        };
        if let (Some((limit, why)), Some((name, power))) = (limit, shape.highest_power())
            && power > limit
        {
            diagnostics.push(
                Diagnostic::new(
                    ErrorKind::UnsupportedExpression,
                    expr.span,
                    format!("`{name}` can reach the power {power} in `{expr}`; {why} may have powers up to {limit}"),
                )
                .with_hint(format!("the generated code multiplies out powers up to {MAX_EMITTED_POWER}: lower the power, or make the quantity a coordinate of its own")),
            );
        }
    };
    let position = Some((MAX_POSITION_POWER, "a position (its square is in the kinetic energy)"));
    let torque = Some((i64::from(MAX_EMITTED_POWER), "a torque law"));
    for component in &model.gravity {
        quantity(component, None);
    }
    for body in &model.bodies {
        for e in body.joint.iter().chain(&body.com) {
            quantity(e, position);
        }
        for point in &body.points {
            for e in &point.position {
                quantity(e, position);
            }
        }
        quantity(&body.mass, None);
        quantity(&body.inertia, None);
    }
    for pm in &model.point_masses {
        for e in &pm.position {
            quantity(e, position);
        }
        quantity(&pm.mass, None);
    }
    for spring in &model.springs {
        quantity(&spring.torque, torque);
    }
    for contact in &model.contacts {
        for e in &contact.point {
            quantity(e, position);
        }
    }
    for force in &model.forces {
        for e in force.at.iter().flatten() {
            quantity(e, position);
        }
        for (_, _, e) in force.kind.expressions() {
            quantity(e, None);
        }
    }
    for e in model.loops.iter().flat_map(|l| l.at.iter().flatten()) {
        quantity(e, position);
    }
    for body in &model.bodies {
        if let Err(diagnostic) = lower_angle(&shapes, &body.angle) {
            diagnostics.push(diagnostic);
        }
    }
    diagnostics
}
