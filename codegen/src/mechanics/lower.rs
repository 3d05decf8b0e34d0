//! From a loaded model to the symbolic engine: one symbol per parameter, coordinate and
//! input (torques and reactions), and the model's expressions lowered to exact [`Expr`]s,
//! body angles to [`LinearForm`]s. A model expression the engine cannot represent exactly is
//! a diagnostic that points at it in the model file.

use crate::symbolic::{Expr, LinearForm, Rational, SymbolId, SymbolicError, Symbols};
use model_spec::checks::RATE_SUFFIX;
use model_spec::expr::{BinaryOp, Expr as Syntax, ExprKind, Function};
use model_spec::model::{ContactKind, CoordinateKind, Model};
use model_spec::{Diagnostic, ErrorKind};

/// The symbols of a model's equations, in a fixed order: parameters, coordinates (each with
/// its rate and acceleration), actuator torques, spring torques, contact reactions.
#[derive(Debug, Clone)]
pub struct ModelSymbols {
    pub symbols: Symbols,
    pub parameters: Vec<SymbolId>,
    pub coordinates: Vec<SymbolId>,
    pub velocities: Vec<SymbolId>,
    pub accelerations: Vec<SymbolId>,
    pub actuators: Vec<SymbolId>,
    pub springs: Vec<SymbolId>,
    /// Per contact: tangential, normal, and (flat contacts) moment reaction.
    pub reactions: Vec<Vec<SymbolId>>,
}

impl ModelSymbols {
    pub fn new(model: &Model) -> Result<ModelSymbols, Diagnostic> {
        let mut symbols = Symbols::new();
        let at = |span| move |error: SymbolicError| engine_error(error, span);
        let parameters = model
            .parameters
            .iter()
            .map(|p| symbols.add_parameter(&p.name).map_err(at(p.span)))
            .collect::<Result<Vec<_>, _>>()?;
        let mut coordinates = Vec::with_capacity(model.coordinates.len());
        for c in &model.coordinates {
            let id = match c.kind {
                CoordinateKind::Angle(_) => symbols.add_angle_coordinate(&c.name),
                CoordinateKind::Length => symbols.add_length_coordinate(&c.name),
            };
            coordinates.push(id.map_err(at(c.span))?);
        }
        let derivative = |of: Option<SymbolId>, span| {
            of.ok_or_else(|| {
                Diagnostic::new(
                    ErrorKind::UnsupportedExpression,
                    span,
                    "a coordinate has no rate symbol",
                )
            })
        };
        let velocities = coordinates
            .iter()
            .zip(&model.coordinates)
            .map(|(&q, c)| derivative(symbols.velocity_of(q), c.span))
            .collect::<Result<Vec<_>, _>>()?;
        let accelerations = coordinates
            .iter()
            .zip(&model.coordinates)
            .map(|(&q, c)| derivative(symbols.acceleration_of(q), c.span))
            .collect::<Result<Vec<_>, _>>()?;
        let actuators = model
            .actuators
            .iter()
            .map(|a| symbols.add_input(&a.name).map_err(at(a.span)))
            .collect::<Result<Vec<_>, _>>()?;
        let springs = model
            .springs
            .iter()
            .map(|s| symbols.add_input(&s.name).map_err(at(s.span)))
            .collect::<Result<Vec<_>, _>>()?;
        let mut reactions = Vec::with_capacity(model.contacts.len());
        for contact in &model.contacts {
            let mut names = vec![&contact.tangential, &contact.normal];
            if let ContactKind::Flat { moment, .. } = &contact.kind {
                names.push(moment);
            }
            reactions.push(
                names
                    .into_iter()
                    .map(|name| symbols.add_input(name).map_err(at(contact.span)))
                    .collect::<Result<Vec<_>, _>>()?,
            );
        }
        let mut model_symbols = ModelSymbols {
            symbols,
            parameters,
            coordinates,
            velocities,
            accelerations,
            actuators,
            springs,
            reactions,
        };
        model_symbols.name_in_latex(model);
        Ok(model_symbols)
    }

    /// Paper-style LaTeX for the names the default rule would render poorly: `a_star` is
    /// paper B's a_* (a subscript, so that a power `a_*^2` stays valid LaTeX).
    fn name_in_latex(&mut self, model: &Model) {
        for (p, &id) in model.parameters.iter().zip(&self.parameters) {
            if let Some(base) = p.name.strip_suffix("_star") {
                let _ = self.symbols.set_latex(id, &format!("{}_{{*}}", latex_base(base)));
            }
        }
    }

    /// The symbol a name in a model expression refers to (rates are `q_dot`).
    fn lookup(&self, name: &str) -> Option<SymbolId> {
        if let Some(base) = name.strip_suffix(RATE_SUFFIX)
            && let Some(q) = self.symbols.by_name(base)
            && self.coordinates.contains(&q)
        {
            return self.symbols.velocity_of(q);
        }
        self.symbols.by_name(name)
    }

    /// The exact symbolic form of a model expression.
    pub fn expr(&self, syntax: &Syntax) -> Result<Expr, Diagnostic> {
        let unsupported = |message: String, hint: &str| {
            Diagnostic::new(ErrorKind::UnsupportedExpression, syntax.span, message).with_hint(hint)
        };
        let engine = |error: SymbolicError| engine_error(error, syntax.span);
        match &syntax.kind {
            ExprKind::Number { literal, .. } => Expr::from_decimal(literal).map_err(engine),
            ExprKind::Pi => Err(unsupported(
                "π can only be part of an angle (a body's `angle`, or inside sin/cos)".into(),
                "a length or mass involving π is a number: make it a derived parameter",
            )),
            ExprKind::Symbol(name) => self.lookup(name).map(Expr::symbol).ok_or_else(|| {
                Diagnostic::new(
                    ErrorKind::UnknownSymbol,
                    syntax.span,
                    format!("unknown symbol `{name}`"),
                )
            }),
            ExprKind::Neg(inner) => Ok(-self.expr(inner)?),
            ExprKind::Binary { op, lhs, rhs } => {
                let left = self.expr(lhs)?;
                match op {
                    BinaryOp::Add => Ok(left + self.expr(rhs)?),
                    BinaryOp::Sub => Ok(left - self.expr(rhs)?),
                    BinaryOp::Mul => left.checked_mul(&self.expr(rhs)?).map_err(engine),
                    BinaryOp::Div => left.divide(&self.expr(rhs)?, &self.symbols).map_err(engine),
                    BinaryOp::Pow => {
                        let exponent = integer_exponent(rhs).ok_or_else(|| {
                            unsupported(
                                format!("the exponent `{rhs}` is not a whole number"),
                                "the equations are polynomials: use whole-number powers, or a derived parameter",
                            )
                        })?;
                        let magnitude = exponent.unsigned_abs();
                        let power = left.pow(magnitude).map_err(engine)?;
                        if exponent >= 0 {
                            Ok(power)
                        } else {
                            Expr::one().divide(&power, &self.symbols).map_err(engine)
                        }
                    }
                }
            }
            ExprKind::Call { function: Function::Sin, argument } => {
                Ok(Expr::sin_of(&self.angle(argument)?))
            }
            ExprKind::Call { function: Function::Cos, argument } => {
                Ok(Expr::cos_of(&self.angle(argument)?))
            }
            ExprKind::Call { function: Function::Sqrt, .. } => Err(unsupported(
                "`sqrt` is not available in the symbolic equations".into(),
                "compute it once in a derived parameter (`derived: sqrt(...)`) and use that",
            )),
        }
    }

    /// An angle: a linear combination of angle coordinates and parameters plus a rational
    /// multiple of π.
    pub fn angle(&self, syntax: &Syntax) -> Result<LinearForm, Diagnostic> {
        let not_linear = |why: String| {
            Diagnostic::new(ErrorKind::UnsupportedExpression, syntax.span, format!("`{syntax}` is not an angle the equations can use: {why}"))
                .with_hint("an angle is a sum of angle coordinates and parameters with rational factors, plus a multiple of pi, e.g. `pi/2 - psi`")
        };
        match &syntax.kind {
            ExprKind::Pi => Ok(LinearForm::pi_times(Rational::from(1))),
            ExprKind::Number { value, .. } if *value == 0.0 => Ok(LinearForm::zero()),
            ExprKind::Number { literal, .. } => Err(not_linear(format!(
                "the constant {literal} rad is not a multiple of pi (exact values of its sine and cosine are unknown)"
            ))),
            ExprKind::Symbol(name) => {
                let id =
                    self.lookup(name).ok_or_else(|| not_linear(format!("`{name}` is unknown")))?;
                LinearForm::angle(id, &self.symbols).map_err(|e| engine_error(e, syntax.span))
            }
            ExprKind::Neg(inner) => Ok(-self.angle(inner)?),
            ExprKind::Binary { op: BinaryOp::Add, lhs, rhs } => {
                Ok(self.angle(lhs)? + self.angle(rhs)?)
            }
            ExprKind::Binary { op: BinaryOp::Sub, lhs, rhs } => {
                Ok(self.angle(lhs)? - self.angle(rhs)?)
            }
            ExprKind::Binary { op: BinaryOp::Mul, lhs, rhs } => {
                match (self.rational(lhs), self.rational(rhs)) {
                    (Some(factor), _) => Ok(self.angle(rhs)?.scaled(&factor)),
                    (_, Some(factor)) => Ok(self.angle(lhs)?.scaled(&factor)),
                    _ => Err(not_linear("a product of two non-constant factors".into())),
                }
            }
            ExprKind::Binary { op: BinaryOp::Div, lhs, rhs } => {
                let divisor = self
                    .rational(rhs)
                    .ok_or_else(|| not_linear("division by a non-constant".into()))?;
                let factor = divisor.recip().map_err(|e| engine_error(e, rhs.span))?;
                Ok(self.angle(lhs)?.scaled(&factor))
            }
            ExprKind::Binary { op: BinaryOp::Pow, .. } => Err(not_linear("a power".into())),
            ExprKind::Call { function, .. } => {
                Err(not_linear(format!("a call of `{}`", function.name())))
            }
        }
    }

    /// The value of a constant expression (no symbols), if it is one.
    fn rational(&self, syntax: &Syntax) -> Option<Rational> {
        if !syntax.symbols().is_empty() {
            return None;
        }
        self.expr(syntax).ok().and_then(|e| e.as_rational())
    }
}

/// `n` in `x^n`, when the exponent is written as a whole number (possibly negative).
fn integer_exponent(syntax: &Syntax) -> Option<i32> {
    match &syntax.kind {
        ExprKind::Number { value, .. } if value.fract() == 0.0 && value.abs() <= 64.0 => {
            Some(*value as i32)
        }
        ExprKind::Neg(inner) => integer_exponent(inner).map(|n| -n),
        _ => None,
    }
}

fn engine_error(error: SymbolicError, span: model_spec::Span) -> Diagnostic {
    Diagnostic::new(ErrorKind::UnsupportedExpression, span, error.to_string())
        .with_hint("rewrite the expression, or move the part the equations cannot hold into a derived parameter")
}

/// The LaTeX of a name without its `_star`: greek letters and subscripts as the engine does.
fn latex_base(name: &str) -> String {
    let mut symbols = Symbols::new();
    match symbols.add_parameter(name) {
        Ok(id) => symbols.latex(id).unwrap_or(name).to_string(),
        Err(_) => name.to_string(),
    }
}
