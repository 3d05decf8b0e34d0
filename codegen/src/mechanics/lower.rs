//! From a loaded model to the symbolic engine: one symbol per parameter, coordinate and
//! input (torques and reactions), and the model's expressions lowered to exact [`Expr`]s,
//! body angles to [`LinearForm`]s, by `exo_model_spec::exact`'s walk, for which the engine is an
//! [`Algebra`]. The loader runs the same walk over shapes first, so a model that loaded
//! lowers; an engine error is still a diagnostic that points at the expression in the file.

use super::kinematics::{BodyMotion, gap};
use crate::symbolic::{Expr, LinearForm, Rational, SymbolId, SymbolicError, Symbols};
use exo_model_spec::checks::RATE_SUFFIX;
use exo_model_spec::exact::{self, Algebra, Trig};
use exo_model_spec::expr::Expr as Syntax;
use exo_model_spec::model::{ContactKind, CoordinateKind, ForceKind, Model, ParameterDefinition};
use exo_model_spec::{Diagnostic, ErrorKind, Span};

/// The symbols of a model's equations, in a fixed order: parameters, coordinates (each with
/// its rate and acceleration), actuator torques, spring torques, contact reactions, loop
/// reactions.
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
    /// Per loop: its pin's force on the second body along world x and y.
    pub loop_reactions: Vec<[SymbolId; 2]>,
    /// The length of every spring force element, in model order ([`Length`]).
    pub lengths: Vec<Length>,
    /// ∂(derived parameter)/∂(given parameter) for every pair where the one depends on the
    /// other, as parameter symbols: the chain rule of a derivative with respect to the given
    /// parameters reads them, and the parameters' program computes them from the definitions.
    pub sensitivities: Vec<Sensitivity>,
}

/// The length ℓ = |Δ| of a spring force element, a square root that stays outside the
/// polynomial core (as division by anything but parameters does): ℓ², a polynomial of the
/// state, ℓ and 1/ℓ are symbols, which the generated code binds in that order before what
/// reads them ([`Length::squared_value`] is ℓ²'s expression), and which derivatives take
/// by the chain rule, ∂ℓ/∂x = (1/ℓ)·Δ·∂Δ/∂x and ∂(1/ℓ)/∂x = −(1/ℓ)³·Δ·∂Δ/∂x
/// ([`ModelSymbols::partial`]).
#[derive(Debug, Clone)]
pub struct Length {
    /// The force element's place in the model file.
    pub force: usize,
    pub squared: SymbolId,
    pub length: SymbolId,
    pub inverse: SymbolId,
    /// Δ, the second point minus the first, set once the bodies' motions are known
    /// ([`ModelSymbols::set_lengths`]).
    pub gap: [Expr; 2],
}

impl Length {
    /// ℓ² = ΔᵀΔ, the value of [`Length::squared`].
    pub fn squared_value(&self) -> Expr {
        let [x, y] = &self.gap;
        &(x * x) + &(y * y)
    }
}

/// The symbol of ∂p_derived/∂p_given, a number computed once from the parameters.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Sensitivity {
    /// The derived parameter's place in the model file.
    pub derived: usize,
    /// The given parameter's place in the model file.
    pub given: usize,
    pub symbol: SymbolId,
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
        let loop_reactions = model
            .loops
            .iter()
            .map(|l| {
                let [x, y] = &l.reactions;
                Ok([
                    symbols.add_input(x).map_err(at(l.span))?,
                    symbols.add_input(y).map_err(at(l.span))?,
                ])
            })
            .collect::<Result<Vec<_>, Diagnostic>>()?;
        let mut lengths = Vec::new();
        for (force, element) in model.forces.iter().enumerate() {
            if let ForceKind::Spring { .. } = element.kind {
                let mut add = |suffix: &str| {
                    symbols
                        .add_input(&format!("{}_{suffix}", element.name))
                        .map_err(at(element.span))
                };
                lengths.push(Length {
                    force,
                    squared: add("length_squared")?,
                    length: add("length")?,
                    inverse: add("inverse_length")?,
                    gap: [Expr::zero(), Expr::zero()],
                });
            }
        }
        // Last, so that every other symbol keeps the id it has without them.
        let sensitivities = sensitivities(model, &mut symbols).map_err(at(Span::default()))?;
        let mut model_symbols = ModelSymbols {
            symbols,
            parameters,
            coordinates,
            velocities,
            accelerations,
            actuators,
            springs,
            reactions,
            loop_reactions,
            lengths,
            sensitivities,
        };
        model_symbols.name_in_latex(model);
        Ok(model_symbols)
    }

    /// Sets every spring's gap Δ from the bodies' motions.
    pub fn set_lengths(&mut self, model: &Model, motions: &[BodyMotion]) -> Result<(), Diagnostic> {
        for k in 0..self.lengths.len() {
            let element = &model.forces[self.lengths[k].force];
            self.lengths[k].gap = gap(self, motions, element.between, &element.at)?;
        }
        Ok(())
    }

    /// The spring element's length, where the element is a spring.
    pub fn length_of(&self, force: usize) -> Option<&Length> {
        self.lengths.iter().find(|l| l.force == force)
    }

    /// ∂expr/∂atom for any atom the equations are written in (a coordinate, rate,
    /// acceleration or parameter), through the springs' lengths by the chain rule.
    pub fn partial(&self, expr: &Expr, atom: SymbolId) -> Expr {
        let mut total = expr.diff(atom);
        for length in &self.lengths {
            let (by_length, by_inverse) = (expr.diff(length.length), expr.diff(length.inverse));
            if by_length.is_zero() && by_inverse.is_zero() {
                continue;
            }
            // Δ·∂Δ/∂x = ½·∂ℓ²/∂x.
            let [x, y] = &length.gap;
            let dot = &(x * &x.diff(atom)) + &(y * &y.diff(atom));
            if dot.is_zero() {
                continue;
            }
            let inverse = Expr::symbol(length.inverse);
            let cube = &(&inverse * &inverse) * &inverse;
            total += &dot * &(&(&by_length * &inverse) - &(&by_inverse * &cube));
        }
        total
    }

    /// The symbols of the given parameters, in model order.
    pub fn given_parameters<'m>(&'m self, model: &'m Model) -> impl Iterator<Item = SymbolId> + 'm {
        model
            .parameters
            .iter()
            .zip(&self.parameters)
            .filter(|(p, _)| matches!(p.definition, ParameterDefinition::Value(_)))
            .map(|(_, &symbol)| symbol)
    }

    /// Paper-style LaTeX for the names the default rule would render poorly: `a_star` is
    /// paper B's a_* (a subscript, so that a power `a_*^2` stays valid LaTeX).
    fn name_in_latex(&mut self, model: &Model) {
        for (p, &id) in model.parameters.iter().zip(&self.parameters) {
            if let Some(base) = p.name.strip_suffix("_star") {
                let _ = self.symbols.set_latex(id, &format!("{}_{{*}}", latex_base(base)));
            }
        }
        // A spring's length is ℓ with the element's name below it.
        for length in &self.lengths {
            let name = model.forces[length.force].name.replace('_', "\\_");
            let ell = format!("\\ell_{{\\mathrm{{{name}}}}}");
            // Braced, so that a power of one stays one superscript: {ℓ^{-1}}^{2}.
            for (symbol, latex) in [
                (length.squared, format!("{{{ell}^{{2}}}}")),
                (length.length, ell.clone()),
                (length.inverse, format!("{{{ell}^{{-1}}}}")),
            ] {
                let _ = self.symbols.set_latex(symbol, &latex);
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

    /// The exact symbolic form of a model expression, by the walk that decides what the
    /// derivation can represent (the loader's checks run the same walk).
    pub fn expr(&self, syntax: &Syntax) -> Result<Expr, Diagnostic> {
        exact::lower(self, syntax)
    }

    /// An angle: a linear combination of angle coordinates and parameters plus a rational
    /// multiple of π.
    pub fn angle(&self, syntax: &Syntax) -> Result<LinearForm, Diagnostic> {
        exact::lower_angle(self, syntax)
    }

    fn unknown(name: &str, span: Span) -> Diagnostic {
        Diagnostic::new(ErrorKind::UnknownSymbol, span, format!("unknown symbol `{name}`"))
    }
}

/// The exact engine behind the loader's walk over model expressions.
/// A [`Sensitivity`] symbol, named `d_<derived>_d_<given>`, for every derived parameter and
/// every given one it depends on, directly or through other derived ones.
fn sensitivities(model: &Model, symbols: &mut Symbols) -> Result<Vec<Sensitivity>, SymbolicError> {
    let names = model.parameter_names();
    let (order, _) = model.parameter_order_by(&names);
    // The given parameters each derived one depends on, in model order.
    let mut depends: Vec<Vec<usize>> = vec![Vec::new(); model.parameters.len()];
    for id in order {
        let ParameterDefinition::Derived(definition) = &model.parameters[id.0].definition else {
            continue;
        };
        let mut given: Vec<usize> = Vec::new();
        for (name, _) in definition.symbols() {
            let Some(&used) = names.get(name) else { continue };
            match model.parameters[used.0].definition {
                ParameterDefinition::Value(_) => given.push(used.0),
                ParameterDefinition::Derived(_) => given.extend(&depends[used.0]),
            }
        }
        given.sort_unstable();
        given.dedup();
        depends[id.0] = given;
    }
    let mut sensitivities = Vec::new();
    for (derived, given) in depends.iter().enumerate() {
        for &given in given {
            let base =
                format!("d_{}_d_{}", model.parameters[derived].name, model.parameters[given].name);
            let mut name = base.clone();
            while symbols.by_name(&name).is_some() {
                name.push('_');
            }
            let symbol = symbols.add_parameter(&name)?;
            sensitivities.push(Sensitivity { derived, given, symbol });
        }
    }
    Ok(sensitivities)
}

impl Algebra for ModelSymbols {
    type Value = Expr;
    type Angle = LinearForm;
    type Factor = Rational;

    fn number(&self, literal: &str, _value: f64, span: Span) -> Result<Expr, Diagnostic> {
        Expr::from_decimal(literal).map_err(|e| engine_error(e, span))
    }

    fn symbol(&self, name: &str, span: Span) -> Result<Expr, Diagnostic> {
        self.lookup(name).map(Expr::symbol).ok_or_else(|| Self::unknown(name, span))
    }

    fn negate(&self, value: Expr) -> Expr {
        -value
    }

    fn add(&self, lhs: Expr, rhs: Expr) -> Expr {
        lhs + rhs
    }

    fn subtract(&self, lhs: Expr, rhs: Expr) -> Expr {
        lhs - rhs
    }

    fn multiply(&self, lhs: Expr, rhs: Expr, span: Span) -> Result<Expr, Diagnostic> {
        lhs.checked_mul(&rhs).map_err(|e| engine_error(e, span))
    }

    fn divide(&self, lhs: Expr, rhs: Expr, divisor: &Syntax) -> Result<Expr, Diagnostic> {
        lhs.divide(&rhs, &self.symbols).map_err(|e| engine_error(e, divisor.span))
    }

    fn power(&self, base: Expr, exponent: i32, syntax: &Syntax) -> Result<Expr, Diagnostic> {
        let engine = |error| engine_error(error, syntax.span);
        let power = base.pow(exponent.unsigned_abs()).map_err(engine)?;
        if exponent >= 0 {
            Ok(power)
        } else {
            Expr::one().divide(&power, &self.symbols).map_err(engine)
        }
    }

    fn trig(&self, function: Trig, angle: &LinearForm) -> Expr {
        match function {
            Trig::Sin => Expr::sin_of(angle),
            Trig::Cos => Expr::cos_of(angle),
        }
    }

    fn factor(&self, value: &Expr) -> Option<Rational> {
        value.as_rational()
    }

    fn reciprocal(&self, factor: Rational, span: Span) -> Result<Rational, Diagnostic> {
        factor.recip().map_err(|e| engine_error(e, span))
    }

    fn pi(&self) -> LinearForm {
        LinearForm::pi_times(Rational::from(1))
    }

    fn zero_angle(&self) -> LinearForm {
        LinearForm::zero()
    }

    fn angle_symbol(&self, name: &str, span: Span) -> Result<LinearForm, Diagnostic> {
        let id = self.lookup(name).ok_or_else(|| Self::unknown(name, span))?;
        LinearForm::angle(id, &self.symbols).map_err(|e| engine_error(e, span))
    }

    fn negate_angle(&self, angle: LinearForm) -> LinearForm {
        -angle
    }

    fn add_angles(&self, lhs: LinearForm, rhs: LinearForm) -> LinearForm {
        lhs + rhs
    }

    fn subtract_angles(&self, lhs: LinearForm, rhs: LinearForm) -> LinearForm {
        lhs - rhs
    }

    fn scale_angle(&self, angle: LinearForm, factor: &Rational) -> LinearForm {
        angle.scaled(factor)
    }
}

fn engine_error(error: SymbolicError, span: Span) -> Diagnostic {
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
