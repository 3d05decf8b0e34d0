//! Semantic checks of a model that has been read: one namespace for the symbols of the
//! equations, every expression uses only the symbols its place allows, derived parameters
//! are computable, and masses, lengths and inertias are physically possible.

use std::borrow::Cow;
use std::cell::OnceCell;
use std::collections::{HashMap, HashSet};

use crate::diagnostic::{Diagnostic, ErrorKind, Span, suggestion};
use crate::expr::{Expr, Function};
use crate::load::DeclaredInput;
use crate::model::{
    AngleReference, ContactKind, CoordinateKind, Drive, Model, ParameterDefinition, RotationSense,
};
use exo_interface::FREE_FUNCTIONS;

use crate::names::{
    CENTRE_OF_MASS_POINT, INDEX_ITEMS, MODULE_ITEMS, MODULE_PATHS, model_problem, name_problem,
    phase_problem,
};
use crate::values::ParameterValues;

/// Parameter values that replace the file's.
type Overrides = Vec<(crate::model::ParameterId, f64)>;

/// The suffix that names a coordinate's rate in torque laws: `beta1_dot`.
pub const RATE_SUFFIX: &str = "_dot";

/// The suffix that names a coordinate's acceleration in the equations: `beta1_ddot`.
pub const ACCELERATION_SUFFIX: &str = "_ddot";

/// Names that cannot be declared, because expressions or the tree give them a meaning.
const RESERVED: &[&str] = &["pi", "ground", "t"];

/// Which symbols an expression may use.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Allowed {
    /// Parameters only: masses, inertias, body-fixed points, derived parameters, gravity.
    Parameters,
    /// Parameters and coordinates: joint positions and body angles.
    Configuration,
    /// Parameters, coordinates and coordinate rates: torque laws of springs and dampers.
    TorqueLaw,
}

impl Allowed {
    fn describe(self) -> &'static str {
        match self {
            Allowed::Parameters => "may only use parameters",
            Allowed::Configuration => "may use parameters and coordinates",
            Allowed::TorqueLaw => "may use parameters, coordinates and their rates (`q_dot`)",
        }
    }
}

/// What a name in an expression refers to.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Meaning {
    Parameter,
    Coordinate,
    Rate,
    Input(&'static str),
}

/// All semantic diagnostics of `model`; `inputs` are the declared torque and reaction names.
/// Names: one namespace for all symbols, and every expression uses only symbols its place
/// allows. `declared` are all parameter and coordinate names of the file, including entries
/// that could not be read, whose uses are then not reported as unknown.
pub fn check_names(
    model: &Model,
    inputs: &[DeclaredInput],
    declared: &[String],
) -> Vec<Diagnostic> {
    let mut checker = Checker::new(model, inputs, declared);
    checker.namespace();
    checker.all_expressions();
    checker.diagnostics
}

/// Physics: derived parameters computable; mass and length parameters positive, and every
/// [`physical_quantities`] entry within its bound, with the file's values and every
/// variant's. Needs a model whose names all
/// resolve ([`check_names`] found nothing).
pub fn check_physics(model: &Model) -> Vec<Diagnostic> {
    let mut checker = Checker::new(model, &[], &[]);
    checker.physical();
    checker.diagnostics
}

/// The same physics with `overrides` in place of the file's values (a `--params` flag): an
/// override obeys the rules the file's own values do.
pub fn check_overrides(
    model: &Model,
    overrides: &[(crate::model::ParameterId, f64)],
) -> Vec<Diagnostic> {
    let values = match ParameterValues::new(model, overrides) {
        Ok(values) => values,
        Err(errors) => return errors,
    };
    let mut checker = Checker::new(model, &[], &[]);
    checker.physical_with(&model.parameter_names(), &values, Some("the values given"));
    checker.diagnostics
}

struct Checker<'m> {
    model: &'m Model,
    inputs: &'m [DeclaredInput],
    declared: HashSet<&'m str>,
    /// What each name of the equations is, looked up once per symbol of every expression
    /// (a list search would make a file of many parameters quadratic); built on the first
    /// lookup, as the physical checks make none. Hash maps, for lookups only.
    meanings: OnceCell<HashMap<Cow<'m, str>, Meaning>>,
    diagnostics: Vec<Diagnostic>,
}

impl<'m> Checker<'m> {
    fn new(model: &'m Model, inputs: &'m [DeclaredInput], declared: &'m [String]) -> Self {
        let declared = declared.iter().map(String::as_str).collect();
        Checker { model, inputs, declared, meanings: OnceCell::new(), diagnostics: Vec::new() }
    }

    fn meanings(&self) -> &HashMap<Cow<'m, str>, Meaning> {
        let (model, inputs) = (self.model, self.inputs);
        self.meanings.get_or_init(|| {
            let mut meanings = HashMap::new();
            // In the order of precedence: a name is what it is first declared as.
            let borrowed = |name: &'m String| Cow::Borrowed(name.as_str());
            let parameters =
                model.parameters.iter().map(|p| (borrowed(&p.name), Meaning::Parameter));
            let coordinates =
                model.coordinates.iter().map(|c| (borrowed(&c.name), Meaning::Coordinate));
            let rates = model
                .coordinates
                .iter()
                .map(|c| (Cow::Owned(format!("{}{RATE_SUFFIX}", c.name)), Meaning::Rate));
            let inputs = inputs.iter().map(|i| (borrowed(&i.name), Meaning::Input(i.what)));
            for (name, meaning) in parameters.chain(coordinates).chain(rates).chain(inputs) {
                meanings.entry(name).or_insert(meaning);
            }
            meanings
        })
    }
}

impl Checker<'_> {
    /// Parameters, coordinates, rates, torques and reactions all become symbols of the same
    /// equations, so their names must differ.
    fn namespace(&mut self) {
        let (model, inputs) = (self.model, self.inputs);
        let mut declared: Vec<(&str, Span, &str)> = Vec::new();
        for p in &model.parameters {
            declared.push((&p.name, p.span, "a parameter"));
        }
        for c in &model.coordinates {
            declared.push((&c.name, c.span, "a coordinate"));
        }
        for input in inputs {
            declared.push((&input.name, input.span, input.what));
        }
        // The first declaration of each name, for the message of a second one (looked up,
        // never iterated).
        let mut first: HashMap<&str, (Span, &str)> = HashMap::with_capacity(declared.len());
        for &(name, span, what) in &declared {
            if RESERVED.contains(&name) || Function::from_name(name).is_some() {
                self.diagnostics.push(
                    Diagnostic::new(ErrorKind::DuplicateName, span, format!("`{name}` is reserved and cannot name {what}"))
                        .with_hint("`pi`, `t`, `ground` and the function names sin, cos, sqrt have fixed meanings; choose another name"),
                );
            }
            if let Some(base) = name.strip_suffix(RATE_SUFFIX)
                && self.model.coordinate(base).is_some()
            {
                self.diagnostics.push(
                        Diagnostic::new(ErrorKind::DuplicateName, span, format!("`{name}` is the rate of coordinate `{base}` and cannot name {what}"))
                            .with_hint(format!("`{base}{RATE_SUFFIX}` is written in torque laws for the rate of `{base}`; choose another name")),
                    );
            }
            if let Some(base) = name.strip_suffix(ACCELERATION_SUFFIX)
                && self.model.coordinate(base).is_some()
            {
                self.diagnostics.push(
                        Diagnostic::new(ErrorKind::DuplicateName, span, format!("`{name}` is the acceleration of coordinate `{base}` and cannot name {what}"))
                            .with_hint(format!("the equations call the acceleration of `{base}` `{base}{ACCELERATION_SUFFIX}`; choose another name")),
                    );
            }
            if let Some(&(first_span, first_what)) = first.get(name) {
                let first = self.line_of(first_span);
                self.diagnostics.push(
                    Diagnostic::new(ErrorKind::DuplicateName, span, format!("`{name}` names both {first_what} (line {first}) and {what}"))
                        .with_hint("every parameter, coordinate, torque and reaction is a symbol of the equations: give each its own name"),
                );
            } else {
                first.insert(name, (span, what));
            }
        }
        self.names();
        let mut bodies: Vec<&str> = Vec::new();
        for body in &self.model.bodies {
            if body.name == "ground" {
                self.diagnostics.push(
                    Diagnostic::new(
                        ErrorKind::DuplicateName,
                        body.span,
                        "a body cannot be called `ground`",
                    )
                    .with_hint("`ground` is the fixed world that root bodies are attached to"),
                );
            }
            bodies.push(&body.name);
            let mut points: Vec<&str> = Vec::new();
            for point in &body.points {
                if points.contains(&point.name.as_str()) {
                    self.diagnostics.push(Diagnostic::new(
                        ErrorKind::DuplicateName,
                        point.span,
                        format!("body `{}` has two points named `{}`", body.name, point.name),
                    ));
                }
                points.push(&point.name);
            }
        }
    }

    /// Every name the file declares (but the model's own, which the loader checks where it
    /// reads it) follows [`name_rule`]; phases and points also stay clear of the names the
    /// generated code gives them.
    fn names(&mut self) {
        let model = self.model;
        let mut named: Vec<(&str, Span, &str)> = Vec::new();
        named.extend(model.parameters.iter().map(|p| (p.name.as_str(), p.span, "a parameter")));
        named.extend(model.coordinates.iter().map(|c| (c.name.as_str(), c.span, "a coordinate")));
        for body in &model.bodies {
            named.push((&body.name, body.span, "a body"));
            named.extend(body.points.iter().map(|p| (p.name.as_str(), p.span, "a point")));
        }
        named.extend(model.point_masses.iter().map(|p| (p.name.as_str(), p.span, "a point mass")));
        // Actuators, springs and reactions are the declared inputs.
        named.extend(self.inputs.iter().map(|i| (i.name.as_str(), i.span, i.what)));
        named.extend(model.forces.iter().map(|f| (f.name.as_str(), f.span, "a force element")));
        named.extend(model.contacts.iter().map(|c| (c.name.as_str(), c.span, "a contact")));
        named.extend(model.loops.iter().map(|l| (l.name.as_str(), l.span, "a loop")));
        named.extend(model.phases.iter().map(|p| (p.name.as_str(), p.span, "a phase")));
        // Variants name no code, but one rule for every name keeps them writable wherever a
        // name is asked for.
        named.extend(model.variants.iter().map(|v| (v.name.as_str(), v.span, "a variant")));
        for (name, span, what) in named {
            self.diagnostics.extend(name_rule(name, span, what));
        }
        for phase in &model.phases {
            if let Some(why) = phase_problem(&phase.name) {
                let functions: Vec<&str> = FREE_FUNCTIONS.iter().map(|f| f.name()).collect();
                self.diagnostics.push(
                    Diagnostic::new(ErrorKind::InvalidName, phase.span, format!("a phase cannot be called `{}`: {why}", phase.name))
                        .with_hint(format!("each phase becomes a submodule of the generated module, next to its items {} and its functions {} (with their versions `_into` and `_lanes`), and the module's code writes the paths {}; choose another name", MODULE_ITEMS.join(", "), functions.join(", "), MODULE_PATHS.join(", "))),
                );
            }
        }
        for body in &model.bodies {
            for point in body.points.iter().filter(|p| p.name == CENTRE_OF_MASS_POINT) {
                self.diagnostics.push(
                    Diagnostic::new(ErrorKind::InvalidName, point.span, format!("a point of body `{}` cannot be called `{CENTRE_OF_MASS_POINT}`", body.name))
                        .with_hint(format!("`{}.{CENTRE_OF_MASS_POINT}` is already the body's centre of mass in the list of points; choose another name", body.name)),
                );
            }
        }
    }

    fn line_of(&self, span: Span) -> usize {
        let text = &self.model.source.text;
        crate::diagnostic::LineIndex::new(text).line_column(text, span.offset).0
    }

    fn all_expressions(&mut self) {
        let model = self.model;
        for component in &model.gravity {
            self.expression(component, Allowed::Parameters, "the gravity vector");
        }
        for p in &model.parameters {
            if let ParameterDefinition::Derived(expr) = &p.definition {
                self.expression(
                    expr,
                    Allowed::Parameters,
                    &format!("the formula of parameter `{}`", p.name),
                );
            }
        }
        for c in &model.coordinates {
            self.expression(
                &c.reference,
                Allowed::Parameters,
                &format!("the reference value of coordinate `{}`", c.name),
            );
        }
        for body in &model.bodies {
            let owner = format!("body `{}`", body.name);
            for e in &body.joint {
                self.expression(
                    e,
                    Allowed::Configuration,
                    &format!("the joint position of {owner}"),
                );
            }
            self.expression(&body.angle, Allowed::Configuration, &format!("the angle of {owner}"));
            self.expression(&body.mass, Allowed::Parameters, &format!("the mass of {owner}"));
            self.expression(&body.inertia, Allowed::Parameters, &format!("the inertia of {owner}"));
            for e in &body.com {
                self.expression(e, Allowed::Parameters, &format!("the centre of mass of {owner}"));
            }
            for point in &body.points {
                for e in &point.position {
                    self.expression(
                        e,
                        Allowed::Parameters,
                        &format!("point `{}` of {owner}", point.name),
                    );
                }
            }
        }
        for pm in &model.point_masses {
            let owner = format!("point mass `{}`", pm.name);
            self.expression(&pm.mass, Allowed::Parameters, &format!("the mass of {owner}"));
            for e in &pm.position {
                self.expression(e, Allowed::Parameters, &format!("the position of {owner}"));
            }
        }
        for actuator in &model.actuators {
            for (what, e) in actuator.drive.iter().flat_map(Drive::expressions) {
                let place = format!("the {what} of actuator `{}`", actuator.name);
                self.expression(e, Allowed::Parameters, &place);
            }
        }
        for force in &model.forces {
            let owner = format!("force `{}`", force.name);
            for e in force.at.iter().flatten() {
                self.expression(e, Allowed::Parameters, &format!("a point of {owner}"));
            }
            for (what, _, e) in force.kind.expressions() {
                self.expression(e, Allowed::Parameters, &format!("the {what} of {owner}"));
            }
            if let Some(limit) = &force.max_force {
                self.expression(limit, Allowed::Parameters, &format!("the force limit of {owner}"));
            }
        }
        for closing in &model.loops {
            let owner = format!("loop `{}`", closing.name);
            for e in closing.at.iter().flatten() {
                self.expression(e, Allowed::Parameters, &format!("a point of {owner}"));
            }
        }
        for spring in &model.springs {
            self.expression(
                &spring.torque,
                Allowed::TorqueLaw,
                &format!("the torque of spring `{}`", spring.name),
            );
        }
        for contact in &model.contacts {
            let owner = format!("contact `{}`", contact.name);
            for e in &contact.point {
                self.expression(e, Allowed::Parameters, &format!("the point of {owner}"));
            }
            if let Some(f) = &contact.friction {
                self.expression(
                    f,
                    Allowed::Parameters,
                    &format!("the friction coefficient of {owner}"),
                );
            }
            if let ContactKind::Flat { half_length, .. } = &contact.kind {
                self.expression(
                    half_length,
                    Allowed::Parameters,
                    &format!("the half-length of {owner}"),
                );
            }
        }
    }

    fn meaning(&self, name: &str) -> Option<Meaning> {
        self.meanings().get(name).copied()
    }

    fn expression(&mut self, expr: &Expr, allowed: Allowed, place: &str) {
        for (name, span) in expr.symbols() {
            let permitted = |m: Meaning| match allowed {
                Allowed::Parameters => m == Meaning::Parameter,
                Allowed::Configuration => matches!(m, Meaning::Parameter | Meaning::Coordinate),
                Allowed::TorqueLaw => {
                    matches!(m, Meaning::Parameter | Meaning::Coordinate | Meaning::Rate)
                }
            };
            match self.meaning(name) {
                Some(meaning) if permitted(meaning) => {}
                None if self.declared.contains(name) => {}
                Some(meaning) => {
                    let what = match meaning {
                        Meaning::Parameter => "a parameter",
                        Meaning::Coordinate => "a coordinate",
                        Meaning::Rate => "a coordinate rate",
                        Meaning::Input(what) => what,
                    };
                    self.diagnostics.push(
                        Diagnostic::new(ErrorKind::SymbolNotAllowed, span, format!("`{name}` is {what}; {place} {}", allowed.describe()))
                            .with_hint(match allowed {
                                Allowed::Parameters => "body-fixed quantities cannot change with the motion: use a parameter",
                                Allowed::Configuration => "positions and angles depend on coordinates and parameters only",
                                Allowed::TorqueLaw => "a torque law cannot use other torques or reactions",
                            }),
                    );
                }
                None => {
                    let candidates = self.allowed_names(allowed);
                    let suggestion = suggestion(name, candidates.iter().map(String::as_str));
                    self.diagnostics.push(
                        Diagnostic::new(ErrorKind::UnknownSymbol, span, format!("unknown symbol `{name}` in {place}"))
                            .with_hint(format!("{suggestion}declare it under `parameters` or `coordinates`; {place} {}", allowed.describe())),
                    );
                }
            }
        }
    }

    fn allowed_names(&self, allowed: Allowed) -> Vec<String> {
        let mut names: Vec<String> = self.model.parameters.iter().map(|p| p.name.clone()).collect();
        if allowed != Allowed::Parameters {
            names.extend(self.model.coordinates.iter().map(|c| c.name.clone()));
        }
        if allowed == Allowed::TorqueLaw {
            names.extend(self.model.coordinates.iter().map(|c| format!("{}{RATE_SUFFIX}", c.name)));
        }
        names
    }

    /// Masses and lengths positive, inertias not negative, friction not negative: with the
    /// file's values and with every variant's.
    fn physical(&mut self) {
        let model = self.model;
        let names = model.parameter_names();
        let mut cases: Vec<(Option<&str>, Overrides)> = vec![(None, Vec::new())];
        cases.extend(model.variants.iter().map(|v| (Some(v.name.as_str()), v.values.clone())));
        for (variant, overrides) in cases {
            let values = match ParameterValues::with_names(model, &names, &overrides) {
                Ok(values) => values,
                Err(errors) => {
                    if variant.is_none() {
                        self.diagnostics.extend(errors);
                    }
                    continue;
                }
            };
            let before = self.diagnostics.len();
            let other_values = variant.map(|v| format!("variant `{v}`"));
            self.physical_with(&names, &values, other_values.as_deref());
            if variant.is_some() && self.diagnostics.len() > before {
                // One variant's problems are enough to show; the same places would repeat.
                break;
            }
        }
    }

    /// The physical rules with `values`; `other_values` names values that are not the file's
    /// own (a variant, overrides), whose messages say so and whose conventions were checked
    /// with the file's.
    fn physical_with(
        &mut self,
        names: &HashMap<&str, crate::model::ParameterId>,
        values: &ParameterValues,
        other_values: Option<&str>,
    ) {
        let model = self.model;
        let suffix = other_values.map(|v| format!(" (with {v})")).unwrap_or_default();
        let lookup = |name: &str| names.get(name).map(|&id| values.get(id));
        let before_parameters = self.diagnostics.len();
        for (k, p) in model.parameters.iter().enumerate() {
            let value = values.get(crate::model::ParameterId(k));
            let Some(kind) = p.positive_kind() else { continue };
            if value <= 0.0 {
                self.diagnostics.push(
                    Diagnostic::new(ErrorKind::NonPositive, p.span, format!("parameter `{}` is {kind} and must be positive, but is {}{suffix}", p.name, show(value)))
                        .with_hint(if kind == "a mass" {
                            "masses are positive; check the value and its unit (kg)"
                        } else {
                            "lengths are positive; a signed offset is written as an expression of one, e.g. `-d`"
                        }),
                );
            }
        }
        if self.diagnostics.len() > before_parameters {
            // A parameter out of range makes every quantity built from it out of range too.
            return;
        }
        if other_values.is_none() {
            self.conventions(values);
        }
        for quantity in physical_quantities(model) {
            match quantity.expr.eval(&lookup) {
                Ok(value) if quantity.bound.admits(value) => {}
                Ok(value) => self.diagnostics.push(
                    Diagnostic::new(
                        quantity.kind,
                        quantity.expr.span,
                        format!(
                            "{} must be {}, but `{}` is {}{suffix}",
                            quantity.what,
                            quantity.bound.describe(),
                            quantity.expr,
                            show(value)
                        ),
                    )
                    .with_hint("check the sign and the parameter values it uses"),
                ),
                Err(error) => self.diagnostics.push(error),
            }
        }
    }
}

/// The diagnostic for a name, declared at `span` as `what` (`a parameter`), that breaks the
/// rule of [`crate::names::name_problem`], if it does.
pub fn name_rule(name: &str, span: Span, what: &str) -> Option<Diagnostic> {
    name_problem(name).map(|why| {
        Diagnostic::new(ErrorKind::InvalidName, span, format!("`{name}` cannot name {what}: {why}"))
            .with_hint("every name becomes a symbol of the equations or part of an identifier in the generated Rust code: use ASCII letters, digits and `_`, starting with a letter, and none of `self`, `Self`, `super`, `crate`")
    })
}

/// The diagnostic for the model's own name, declared at `span`, if it breaks the rule of
/// every name ([`name_rule`]) or cannot name a module of the index of generated models
/// ([`crate::names::model_problem`]).
pub fn model_name_rule(name: &str, span: Span) -> Option<Diagnostic> {
    name_rule(name, span, "the model").or_else(|| {
        model_problem(name).map(|why| {
            Diagnostic::new(ErrorKind::InvalidName, span, format!("a model cannot be called `{name}`: {why}"))
                .with_hint(format!("each model becomes a module of the index of generated models, next to {}; choose another name", INDEX_ITEMS.join(", ")))
        })
    })
}

/// A bound a physical quantity must keep.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Bound {
    Positive,
    NonNegative,
}

impl Bound {
    pub fn admits(self, value: f64) -> bool {
        match self {
            Bound::Positive => value > 0.0,
            Bound::NonNegative => value >= 0.0,
        }
    }

    pub fn describe(self) -> &'static str {
        match self {
            Bound::Positive => "positive",
            Bound::NonNegative => "zero or positive",
        }
    }
}

/// A quantity of the model, computed from its parameters, that must stay physical whatever
/// values the parameters take (from the file, a variant or an override).
#[derive(Debug, Clone, PartialEq)]
pub struct PhysicalQuantity<'m> {
    /// `the mass of body `shin``.
    pub what: String,
    pub expr: &'m Expr,
    pub bound: Bound,
    /// The error a value out of bounds gets.
    pub kind: ErrorKind,
}

/// The one list of physical rules beyond the parameters' own: body masses and inertias
/// zero or positive (a massless frame is allowed), point masses zero or positive (one can be
/// switched off), contact half-lengths positive and friction coefficients zero or positive;
/// in model order (bodies, point masses, contacts).
pub fn physical_quantities(model: &Model) -> Vec<PhysicalQuantity<'_>> {
    let mut quantities = Vec::new();
    let mut push = |what: String, expr, bound, kind| {
        quantities.push(PhysicalQuantity { what, expr, bound, kind });
    };
    for body in &model.bodies {
        let owner = format!("body `{}`", body.name);
        push(
            format!("the mass of {owner}"),
            &body.mass,
            Bound::NonNegative,
            ErrorKind::NonPositive,
        );
        push(
            format!("the inertia of {owner}"),
            &body.inertia,
            Bound::NonNegative,
            ErrorKind::NegativeInertia,
        );
    }
    for pm in &model.point_masses {
        push(
            format!("the mass of point mass `{}`", pm.name),
            &pm.mass,
            Bound::NonNegative,
            ErrorKind::NonPositive,
        );
    }
    for actuator in &model.actuators {
        let Some(drive) = &actuator.drive else { continue };
        let owner = format!("actuator `{}`", actuator.name);
        push(
            format!("the gear ratio of {owner}"),
            &drive.gear_ratio,
            Bound::Positive,
            ErrorKind::NonPositive,
        );
        if let Some(inertia) = &drive.rotor_inertia {
            push(
                format!("the rotor inertia of {owner}"),
                inertia,
                Bound::NonNegative,
                ErrorKind::NegativeInertia,
            );
        }
        for (limit, what) in
            [(&drive.max_torque, "motor torque limit"), (&drive.max_speed, "motor speed limit")]
        {
            if let Some(limit) = limit {
                push(
                    format!("the {what} of {owner}"),
                    limit,
                    Bound::Positive,
                    ErrorKind::NonPositive,
                );
            }
        }
    }
    for force in &model.forces {
        let owner = format!("force `{}`", force.name);
        for (what, axis, e) in force.kind.expressions() {
            let along = axis.map_or(String::new(), |axis| format!(" along {axis}"));
            push(
                format!("the {what} of {owner}{along}"),
                e,
                Bound::NonNegative,
                ErrorKind::NonPositive,
            );
        }
        if let Some(limit) = &force.max_force {
            push(
                format!("the force limit of {owner}"),
                limit,
                Bound::Positive,
                ErrorKind::NonPositive,
            );
        }
    }
    for contact in &model.contacts {
        let owner = format!("contact `{}`", contact.name);
        if let ContactKind::Flat { half_length, .. } = &contact.kind {
            push(
                format!("the half-length of {owner}"),
                half_length,
                Bound::Positive,
                ErrorKind::NonPositive,
            );
        }
        if let Some(friction) = &contact.friction {
            push(
                format!("the friction coefficient of {owner}"),
                friction,
                Bound::NonNegative,
                ErrorKind::NonPositive,
            );
        }
    }
    quantities
}

impl Checker<'_> {
    /// A body whose angle is `±q + c` for one angle coordinate `q` shows how `q` is measured:
    /// the sign is the sense of rotation and `c` the direction from which it is measured. It
    /// must agree with what the coordinate declares, or the paper's convention is misread.
    fn conventions(&mut self, values: &ParameterValues) {
        let model = self.model;
        for body in &model.bodies {
            let symbols = body.angle.symbols();
            let Some((name, _)) = symbols.iter().find(|(n, _)| model.coordinate(n).is_some())
            else {
                continue;
            };
            if symbols.iter().any(|(n, _)| n != name && model.coordinate(n).is_some()) {
                continue;
            }
            let Some(id) = model.coordinate(name) else { continue };
            let CoordinateKind::Angle(convention) = model.coordinates[id.0].kind else { continue };
            let at = |q: f64| {
                body.angle.eval(&|symbol: &str| {
                    if symbol == *name {
                        Some(q)
                    } else {
                        model.parameter(symbol).map(|p| values.get(p))
                    }
                })
            };
            let (Ok(f0), Ok(f1), Ok(f2)) = (at(0.0), at(1.0), at(2.0)) else { continue };
            let slope = f1 - f0;
            let affine = (f2 - f0 - 2.0 * slope).abs() < 1e-9;
            if !affine || (slope.abs() - 1.0).abs() > 1e-9 {
                continue;
            }
            let sense = if slope > 0.0 {
                RotationSense::CounterClockwise
            } else {
                RotationSense::Clockwise
            };
            let direction = f0.rem_euclid(std::f64::consts::TAU);
            let near = |target: f64| {
                let d = (direction - target.rem_euclid(std::f64::consts::TAU)).abs();
                d.min(std::f64::consts::TAU - d) < 1e-9
            };
            let from = if near(0.0) {
                Some(AngleReference::Horizontal)
            } else if near(std::f64::consts::FRAC_PI_2) {
                Some(AngleReference::VerticalUp)
            } else if near(-std::f64::consts::FRAC_PI_2) {
                Some(AngleReference::VerticalDown)
            } else {
                None
            };
            let parent_relative = convention.from == AngleReference::ParentAxis;
            let sense_wrong = sense != convention.positive;
            let from_wrong = !parent_relative && from.is_some_and(|f| f != convention.from);
            if !sense_wrong && !from_wrong {
                continue;
            }
            let actual = format!(
                "{} from {}",
                sense.name(),
                from.map_or("an oblique direction".to_string(), |f| f.name().replace('_', " "))
            );
            self.diagnostics.push(
                Diagnostic::new(
                    ErrorKind::ConventionMismatch,
                    body.angle.span,
                    format!(
                        "body `{}` has angle `{}`, so `{name}` is measured {actual}; coordinate `{name}` declares {} from {}",
                        body.name,
                        body.angle,
                        convention.positive.name(),
                        convention.from.name().replace('_', " ")
                    ),
                )
                .with_hint(format!(
                    "correct `measured_from`/`positive` of `{name}` or the angle expression; e.g. an angle from the upward vertical, clockwise, is `pi/2 - {name}`"
                )),
            );
        }
    }
}

/// A value for a message: rounded to 9 decimals, so float noise does not show.
/// A value for a message: rounded to nine decimals, large ones in exponent form (rounding
/// them would overflow), and never `inf` or `NaN`.
fn show(value: f64) -> String {
    if !value.is_finite() {
        "not a finite number".to_string()
    } else if value.abs() >= 1e9 {
        format!("{value:e}")
    } else {
        format!("{}", (value * 1e9).round() / 1e9)
    }
}

#[cfg(test)]
mod tests {
    use super::show;

    /// Found by the CLI fuzz test: `--params f=-1e308` was reported as `-inf`.
    #[test]
    fn values_in_messages_stay_finite() {
        assert_eq!(show(-1e308), "-1e308");
        assert_eq!(show(0.1 + 0.2), "0.3");
        assert_eq!(show(f64::NAN), "not a finite number");
    }
}
