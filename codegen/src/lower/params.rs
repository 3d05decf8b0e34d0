//! How the parameters are computed from the given values (the derived parameters, then
//! every parameter and every precomputed coefficient), and the quantities that must stay
//! physical, as programs; and the doc texts of parameters.

use std::collections::BTreeMap;

use exo_model_spec::Model;
use exo_model_spec::expr::{BinaryOp, Expr as Syntax, ExprKind, Function};
use exo_model_spec::model::ParameterDefinition;
use num_bigint::BigInt;
use num_traits::{One, Signed, ToPrimitive};

use super::coefficients::Coefficients;
use super::error::EmitError;
use super::function::fresh;
use super::names::LocalNames;
use crate::ir::{Local, Method, Node, Operand, ParamsIr, Program, Statement};
use crate::mechanics::lower::Sensitivity;
use crate::symbolic::{Expr, LinearForm, Rational, SymbolId, Trig};

/// One parameter of the model as the programs see it.
struct Parameter<'m> {
    name: &'m str,
    symbol: SymbolId,
    definition: &'m ParameterDefinition,
}

fn parameters<'m>(model: &'m Model, symbols: &[SymbolId]) -> Vec<Parameter<'m>> {
    model
        .parameters
        .iter()
        .zip(symbols)
        .map(|(p, &symbol)| Parameter { name: &p.name, symbol, definition: &p.definition })
        .collect()
}

/// The doc of a parameter: what it is, its unit, and its value or definition in the file.
pub(crate) fn parameter_doc(p: &exo_model_spec::model::Parameter) -> String {
    let mut doc = match p.doc.as_deref().map(sentence) {
        Some(text) => format!("`{}`: {text}", p.name),
        None => format!("`{}`.", p.name),
    };
    if let Some(unit) = &p.unit {
        doc.push_str(&format!(" Unit: {unit}."));
    }
    match &p.definition {
        ParameterDefinition::Value(value) => {
            doc.push_str(&format!(" Value in the model file: {value}."))
        }
        ParameterDefinition::Derived(expr) => doc.push_str(&format!(" Derived: `{expr}`.")),
    }
    doc
}

/// A doc text on one line, ending with a full stop.
pub(crate) fn sentence(text: &str) -> String {
    let mut line = one_line(text);
    if !line.ends_with(['.', '!', '?']) {
        line.push('.');
    }
    line
}

/// A doc text on one line: YAML block scalars keep line breaks that would read as
/// Markdown structure in a doc comment.
pub(crate) fn one_line(text: &str) -> String {
    text.split_whitespace().collect::<Vec<_>>().join(" ")
}

/// How the parameters are computed from the given values: a local per given value, the
/// derived parameters as `let`s in dependency order, then one output per parameter (model
/// order) and per coefficient (by number).
pub(crate) fn params_program(
    model: &Model,
    symbols: &[SymbolId],
    sensitivities: &[Sensitivity],
    coefficients: &Coefficients,
) -> Result<ParamsIr, EmitError> {
    let parameters = parameters(model, symbols);
    let mut names = LocalNames::bindings();
    let mut program = Program::default();
    let mut given = Vec::new();
    // How the program reads each parameter: a given value or a derived local.
    let mut reads: BTreeMap<&str, Node> = BTreeMap::new();
    let mut derived_locals: BTreeMap<&str, Local> = BTreeMap::new();
    for p in &parameters {
        let local = fresh(&mut program, &mut names, p.name);
        reads.insert(p.name, Node::read(Operand::Local(local)));
        match p.definition {
            ParameterDefinition::Value(_) => given.push(local),
            ParameterDefinition::Derived(_) => {
                derived_locals.insert(p.name, local);
            }
        }
    }
    let (order, cyclic) = model.parameter_order();
    if !cyclic.is_empty() {
        let names: Vec<&str> = cyclic.iter().map(|id| parameters[id.0].name).collect();
        return Err(EmitError::ParameterCycle { names: names.join(", ") });
    }
    // Per given parameter g, how the program reads ∂p/∂g for each parameter p that depends
    // on it: 1 for g itself, a local for a derived p.
    let mut derivatives: BTreeMap<usize, BTreeMap<&str, Node>> = BTreeMap::new();
    for sensitivity in sensitivities {
        let given = parameters[sensitivity.given].name;
        derivatives.entry(sensitivity.given).or_default().insert(given, Node::Literal(1.0));
    }
    let mut by_symbol: BTreeMap<SymbolId, Node> = BTreeMap::new();
    for (index, p) in order.iter().map(|id| (id.0, &parameters[id.0])) {
        if let (ParameterDefinition::Derived(expr), Some(&local)) =
            (p.definition, derived_locals.get(p.name))
        {
            let what = format!("derived parameter `{}`", p.name);
            let value = syntax_node(expr, &reads, &what)?;
            program.statements.push(Statement::Let(local, value));
            // Its derivatives with respect to the given parameters it depends on, which the
            // chain rule of dτ/dp reads; they read the values and derivatives before them.
            for sensitivity in sensitivities.iter().filter(|s| s.derived == index) {
                let given = parameters[sensitivity.given].name;
                let known = derivatives.entry(sensitivity.given).or_default();
                let what = format!("the derivative of {what} with respect to `{given}`");
                let derivative =
                    syntax_derivative(expr, &reads, known, &what)?.unwrap_or(Node::Literal(0.0));
                let name = format!("d_{}_d_{given}", p.name);
                let local = fresh(&mut program, &mut names, &name);
                program.statements.push(Statement::Let(local, derivative));
                known.insert(p.name, Node::read(Operand::Local(local)));
                by_symbol.insert(sensitivity.symbol, Node::read(Operand::Local(local)));
            }
        }
    }
    by_symbol.extend(
        parameters.iter().filter_map(|p| reads.get(p.name).map(|read| (p.symbol, read.clone()))),
    );
    program.outputs = parameters.iter().filter_map(|p| reads.get(p.name).cloned()).collect();
    for entry in coefficients.entries() {
        program.outputs.push(coefficient_node(&entry.value, &by_symbol, &entry.field)?);
    }
    without_unread_lets(&mut program);
    Ok(ParamsIr { given, program })
}

/// Drops the `let`s nothing reads: the derivatives of a derived parameter that no
/// coefficient of a derivative uses (a total mass printed in the report only).
fn without_unread_lets(program: &mut Program) {
    let mut read: std::collections::BTreeSet<Local> = std::collections::BTreeSet::new();
    let mut operands = Vec::new();
    program.outputs.iter().for_each(|output| output.operands(&mut operands));
    let mut kept = Vec::with_capacity(program.statements.len());
    for statement in std::mem::take(&mut program.statements).into_iter().rev() {
        read.extend(operands.drain(..).filter_map(|operand| match operand {
            Operand::Local(local) => Some(local),
            _ => None,
        }));
        if let Statement::Let(local, value) = &statement {
            if !read.contains(local) {
                continue;
            }
            value.operands(&mut operands);
        }
        kept.push(statement);
    }
    kept.reverse();
    program.statements = kept;
}

/// The model's [`physical_quantities`](exo_model_spec::checks::physical_quantities), computed
/// from `Params`: the outputs of `physical_quantities(p)`.
pub(crate) fn quantities_program(model: &Model) -> Result<Program, EmitError> {
    let reads: BTreeMap<&str, Node> = model
        .parameters
        .iter()
        .enumerate()
        .map(|(index, p)| (p.name.as_str(), Node::read(Operand::Parameter(index))))
        .collect();
    let mut program = Program::default();
    for quantity in exo_model_spec::checks::physical_quantities(model) {
        program.outputs.push(syntax_node(quantity.expr, &reads, &quantity.what)?);
    }
    Ok(program)
}

/// A model expression of parameters in f64 arithmetic; `what` names it in errors.
fn syntax_node(
    syntax: &Syntax,
    reads: &BTreeMap<&str, Node>,
    what: &str,
) -> Result<Node, EmitError> {
    let what = || what.to_string();
    let node = |inner: &Syntax| syntax_node(inner, reads, &what());
    Ok(match &syntax.kind {
        ExprKind::Number { value, .. } => super::literal(*value, &what())?,
        ExprKind::Pi => pi(),
        ExprKind::Symbol(name) => reads.get(name.as_str()).cloned().ok_or_else(|| {
            EmitError::Lowering { what: what(), message: format!("`{name}` is not a parameter") }
        })?,
        ExprKind::Neg(inner) => node(inner)?.negated(),
        ExprKind::Binary { op, lhs, rhs } => match op {
            BinaryOp::Add => Node::sum(vec![(false, node(lhs)?), (false, node(rhs)?)]),
            BinaryOp::Sub => Node::sum(vec![(false, node(lhs)?), (true, node(rhs)?)]),
            BinaryOp::Mul => Node::product(vec![node(lhs)?, node(rhs)?]),
            BinaryOp::Div => Node::quotient(node(lhs)?, node(rhs)?),
            BinaryOp::Pow => match integer_exponent(rhs) {
                Some(power) => node(lhs)?.method(Method::Powi(power)),
                None => node(lhs)?.method(Method::Powf(Box::new(node(rhs)?))),
            },
        },
        ExprKind::Call { function, argument } => node(argument)?.method(match function {
            Function::Sin => Method::Sin,
            Function::Cos => Method::Cos,
            Function::Sqrt => Method::Sqrt,
        }),
    })
}

/// The derivative of a model expression of parameters with respect to one given parameter,
/// in f64 arithmetic, by the rules of calculus on its syntax; `None` where it is zero.
/// `reads` reads each parameter's value and `derivatives` each nonzero ∂p/∂g.
fn syntax_derivative(
    syntax: &Syntax,
    reads: &BTreeMap<&str, Node>,
    derivatives: &BTreeMap<&str, Node>,
    what: &str,
) -> Result<Option<Node>, EmitError> {
    let value = |inner: &Syntax| syntax_node(inner, reads, what);
    let derivative = |inner: &Syntax| syntax_derivative(inner, reads, derivatives, what);
    let product = Node::product;
    Ok(match &syntax.kind {
        ExprKind::Number { .. } | ExprKind::Pi => None,
        ExprKind::Symbol(name) => derivatives.get(name.as_str()).cloned(),
        ExprKind::Neg(inner) => derivative(inner)?.map(Node::negated),
        ExprKind::Binary { op, lhs, rhs } => {
            let (dl, dr) = (derivative(lhs)?, derivative(rhs)?);
            match op {
                BinaryOp::Add | BinaryOp::Sub => {
                    let negative = *op == BinaryOp::Sub;
                    let terms: Vec<(bool, Node)> = [(false, dl), (negative, dr)]
                        .into_iter()
                        .filter_map(|(sign, d)| d.map(|d| (sign, d)))
                        .collect();
                    (!terms.is_empty()).then(|| Node::sum(terms))
                }
                // (a·b)' = a'·b + a·b'
                BinaryOp::Mul => {
                    let mut terms = Vec::new();
                    if let Some(dl) = dl {
                        terms.push((false, product(vec![dl, value(rhs)?])));
                    }
                    if let Some(dr) = dr {
                        terms.push((false, product(vec![value(lhs)?, dr])));
                    }
                    (!terms.is_empty()).then(|| Node::sum(terms))
                }
                // (a/b)' = a'/b − a·b'/b²
                BinaryOp::Div => {
                    let mut terms = Vec::new();
                    if let Some(dl) = dl {
                        terms.push((false, Node::quotient(dl, value(rhs)?)));
                    }
                    if let Some(dr) = dr {
                        let square = value(rhs)?.method(Method::Powi(2));
                        terms.push((true, Node::quotient(product(vec![value(lhs)?, dr]), square)));
                    }
                    (!terms.is_empty()).then(|| Node::sum(terms))
                }
                BinaryOp::Pow => power_derivative(lhs, rhs, dl, dr, &value)?,
            }
        }
        ExprKind::Call { function, argument } => match derivative(argument)? {
            None => None,
            Some(inner) => Some(match function {
                // sin' = cos, cos' = −sin, sqrt(a)' = a'/(2·sqrt(a))
                Function::Sin => product(vec![value(argument)?.method(Method::Cos), inner]),
                Function::Cos => {
                    product(vec![value(argument)?.method(Method::Sin), inner]).negated()
                }
                Function::Sqrt => Node::quotient(
                    inner,
                    product(vec![Node::Literal(2.0), value(argument)?.method(Method::Sqrt)]),
                ),
            }),
        },
    })
}

/// (a^b)': n·a^(n−1)·a' for a whole-number power, b·a^(b−1)·a' for a constant exponent, and
/// a^b·(b'·ln a + b·a'/a) when the exponent depends on the parameters too.
fn power_derivative(
    base: &Syntax,
    exponent: &Syntax,
    d_base: Option<Node>,
    d_exponent: Option<Node>,
    value: &impl Fn(&Syntax) -> Result<Node, EmitError>,
) -> Result<Option<Node>, EmitError> {
    if let (Some(power), None) = (integer_exponent(exponent), &d_exponent) {
        let Some(d_base) = d_base else { return Ok(None) };
        return Ok(match power {
            0 => None,
            1 => Some(d_base),
            _ => {
                let lowered = match power - 1 {
                    1 => value(base)?,
                    lower => value(base)?.method(Method::Powi(lower)),
                };
                Some(Node::product(vec![
                    super::literal(f64::from(power), "a power")?,
                    lowered,
                    d_base,
                ]))
            }
        });
    }
    let mut terms = Vec::new();
    if let Some(d_base) = d_base {
        // b·a^(b−1)·a'
        let lowered = Node::sum(vec![(false, value(exponent)?), (true, Node::Literal(1.0))]);
        let power = value(base)?.method(Method::Powf(Box::new(lowered)));
        terms.push((false, Node::product(vec![value(exponent)?, power, d_base])));
    }
    if let Some(d_exponent) = d_exponent {
        // a^b·ln(a)·b'
        let power = value(base)?.method(Method::Powf(Box::new(value(exponent)?)));
        terms
            .push((false, Node::product(vec![power, value(base)?.method(Method::Ln), d_exponent])));
    }
    Ok((!terms.is_empty()).then(|| Node::sum(terms)))
}

/// `n` for an exponent written as a whole number that fits `powi`.
fn integer_exponent(syntax: &Syntax) -> Option<i32> {
    match &syntax.kind {
        ExprKind::Number { value, .. } if value.fract() == 0.0 && value.abs() <= 1024.0 => {
            value.to_i32()
        }
        ExprKind::Neg(inner) => integer_exponent(inner).map(|n| -n),
        _ => None,
    }
}

fn pi() -> Node {
    Node::read(Operand::Pi)
}

/// A parameter-only coefficient in f64 arithmetic: Σ ±(numbers · powers) / (numbers ·
/// powers), with trig factors of parameter angles.
fn coefficient_node(
    expr: &Expr,
    parameters: &BTreeMap<SymbolId, Node>,
    what: &str,
) -> Result<Node, EmitError> {
    let read = |atom: SymbolId| {
        parameters.get(&atom).cloned().ok_or_else(|| EmitError::Lowering {
            what: what.to_string(),
            message: format!("the coefficient uses symbol {atom}, which is not a parameter"),
        })
    };
    let mut terms = Vec::with_capacity(expr.term_count());
    // In the order the text printer uses (the doc line above the field): the terms of a
    // parameter declared later come later, so a new parameter's terms extend a definition
    // at its end.
    for term in expr.terms().iter().rev() {
        let coefficient = term.coefficient();
        let (mut top, mut bottom) = (Vec::new(), Vec::new());
        let numerator = coefficient.numerator().abs();
        if !numerator.is_one() {
            top.push(integer(&numerator, what)?);
        }
        for &(atom, exponent) in term.monomial().factors() {
            let base = read(atom)?;
            let power = match exponent.unsigned_abs() {
                1 => base,
                power => base.method(Method::Powi(i32::try_from(power).unwrap_or(i32::MAX))),
            };
            if exponent > 0 { top.push(power) } else { bottom.push(power) }
        }
        match term.trig() {
            Trig::One => {}
            Trig::Cos(angle) => top.push(angle_node(angle, &read, what)?.method(Method::Cos)),
            Trig::Sin(angle) => top.push(angle_node(angle, &read, what)?.method(Method::Sin)),
        }
        let denominator = coefficient.denominator();
        if !denominator.is_one() {
            bottom.push(integer(&denominator, what)?);
        }
        let value = if bottom.is_empty() {
            Node::product(top)
        } else {
            Node::quotient(Node::product(top), Node::product(bottom))
        };
        terms.push((coefficient.is_negative(), value));
    }
    Ok(Node::sum(terms))
}

/// A parameter angle `Σ rᵢ·pᵢ + k·π`.
fn angle_node(
    angle: &LinearForm,
    read: &impl Fn(SymbolId) -> Result<Node, EmitError>,
    what: &str,
) -> Result<Node, EmitError> {
    let mut terms = Vec::with_capacity(angle.atoms().len() + 1);
    for (atom, coefficient) in angle.atoms() {
        terms.push((coefficient.is_negative(), scaled(read(*atom)?, coefficient, what)?));
    }
    let multiple = angle.pi_multiple();
    if !multiple.is_zero() {
        terms.push((multiple.is_negative(), scaled(pi(), multiple, what)?));
    }
    Ok(Node::sum(terms))
}

/// `|r|·x` as `a * x / b`.
fn scaled(x: Node, r: &Rational, what: &str) -> Result<Node, EmitError> {
    let numerator = r.numerator().abs();
    let top =
        if numerator.is_one() { x } else { Node::product(vec![integer(&numerator, what)?, x]) };
    let denominator = r.denominator();
    Ok(if denominator.is_one() { top } else { Node::quotient(top, integer(&denominator, what)?) })
}

/// A non-negative integer as an f64 literal (exact below 2⁵³, nearest above).
fn integer(n: &BigInt, what: &str) -> Result<Node, EmitError> {
    super::literal(n.to_f64().unwrap_or(f64::INFINITY), what)
}
