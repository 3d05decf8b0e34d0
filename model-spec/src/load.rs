//! Reading a model file into a [`Model`]: the YAML tree is walked section by section
//! against the schema, names are resolved to handles as they are met, and entries that
//! cannot be read are skipped (after their diagnostic) so that reading goes on. The
//! semantic checks of [`crate::checks`] then run over what was read.

use crate::checks;
use crate::diagnostic::{Diagnostic, ErrorKind, LoadError, Span, known_names, suggestion};
use crate::exact;
use crate::expr::Expr;
use crate::model::*;
use crate::reader::{Fields, Reader};
use crate::tree::{self, Key, Node, Value};
use std::io::Read;
use std::path::Path;

/// The largest model file [`load_file`] reads, in bytes: the project's largest is under
/// 20 kB, so 16 MiB is far past any written by hand, and a path named by mistake
/// (`/dev/zero`, a log) is refused after that much instead of read whole.
pub const MAX_FILE_BYTES: u64 = 16 << 20;

/// Loads and validates the model file at `path` (at most [`MAX_FILE_BYTES`] long).
pub fn load_file(path: &Path) -> Result<Model, FileError> {
    load_file_within(path, MAX_FILE_BYTES)
}

/// [`load_file`] with another size limit: a file longer than `limit` bytes is refused.
pub fn load_file_within(path: &Path, limit: u64) -> Result<Model, FileError> {
    let text = read_text(path, limit)
        .map_err(|error| FileError::Unreadable { file: path.display().to_string(), error })?;
    Ok(load_str(&text, &path.display().to_string())?)
}

/// Why a model file did not load: it could not be read (missing, unreadable, past the size
/// limit), or its text is not a valid model (every mistake, located).
#[derive(Debug, thiserror::Error)]
pub enum FileError {
    #[error("cannot read the model file {file}: {error}")]
    Unreadable { file: String, error: ReadError },
    #[error(transparent)]
    Invalid(#[from] LoadError),
}

/// Every `*.yaml` file of `folder`, sorted by file name: the model files a build takes
/// from a folder, and the ones the tests go through.
pub fn model_files(folder: &Path) -> std::io::Result<Vec<std::path::PathBuf>> {
    let mut files = Vec::new();
    for entry in std::fs::read_dir(folder)? {
        let path = entry?.path();
        if path.extension().is_some_and(|extension| extension == "yaml") {
            files.push(path);
        }
    }
    files.sort();
    Ok(files)
}

/// Why a file could not be read as text.
#[derive(Debug, thiserror::Error)]
pub enum ReadError {
    #[error(transparent)]
    Io(#[from] std::io::Error),
    #[error("larger than the limit of {limit} bytes")]
    TooLarge { limit: u64 },
}

/// The text of the file at `path`, read no further than `limit` bytes: the model file's
/// and every other input file's one way in.
pub fn read_text(path: &Path, limit: u64) -> Result<String, ReadError> {
    let file = std::fs::File::open(path)?;
    let mut bytes = Vec::new();
    file.take(limit.saturating_add(1)).read_to_end(&mut bytes)?;
    if bytes.len() as u64 > limit {
        return Err(ReadError::TooLarge { limit });
    }
    String::from_utf8(bytes).map_err(|_| {
        ReadError::Io(std::io::Error::new(
            std::io::ErrorKind::InvalidData,
            "stream did not contain valid UTF-8",
        ))
    })
}

/// Loads and validates a model from its text; `path` is used in messages.
pub fn load_str(text: &str, path: &str) -> Result<Model, LoadError> {
    let fail =
        |diagnostics| LoadError { file: path.to_string(), source: text.to_string(), diagnostics };
    let root = tree::parse_document(text).map_err(|d| fail(vec![d]))?;
    let mut loader =
        Loader { reader: Reader::new(text), inputs: Vec::new(), declared: Declared::default() };
    let model = loader.model(&root, SourceFile { path: path.to_string(), text: text.to_string() });
    let mut diagnostics = loader.reader.diagnostics;
    if let Some(model) = &model {
        diagnostics.extend(checks::check_names(model, &loader.inputs, &loader.declared.symbols));
        // What the derivation can represent, and then the physical checks, which evaluate
        // expressions: both need every entry read and every name resolved, or they would
        // only repeat the problems already reported.
        if diagnostics.is_empty() {
            diagnostics.extend(exact::check(model));
        }
        if diagnostics.is_empty() {
            diagnostics.extend(checks::check_physics(model));
        }
    }
    match model {
        Some(model) if diagnostics.is_empty() => Ok(model),
        _ => Err(fail(diagnostics)),
    }
}

const TOP_KEYS: &[&str] = &[
    "name",
    "description",
    "gravity",
    "parameters",
    "coordinates",
    "bodies",
    "point_masses",
    "actuators",
    "forces",
    "springs",
    "contacts",
    "loops",
    "phases",
    "variants",
];
const PARAMETER_KEYS: &[&str] = &["value", "derived", "unit", "doc"];
const COORDINATE_KEYS: &[&str] = &["kind", "measured_from", "positive", "reference", "doc"];
const BODY_KEYS: &[&str] = &["parent", "at", "angle", "mass", "com", "inertia", "points", "doc"];
const POINT_MASS_KEYS: &[&str] = &["body", "at", "mass", "doc"];
const ACTUATOR_KEYS: &[&str] =
    &["between", "gear_ratio", "rotor_inertia", "max_torque", "max_speed", "doc"];
const SPRING_KEYS: &[&str] = &["between", "torque", "phases", "doc"];
const FORCE_KEYS: &[&str] =
    &["between", "at", "kind", "stiffness", "damping", "frame", "rest_length", "max_force", "doc"];
const CONTACT_KEYS: &[&str] =
    &["body", "point", "kind", "reactions", "friction", "half_length", "doc"];
const REACTION_KEYS: &[&str] = &["tangential", "normal", "moment"];
const LOOP_KEYS: &[&str] = &["bodies", "at", "reactions", "doc"];
const LOOP_REACTION_KEYS: &[&str] = &["x", "y"];
const PHASE_KEYS: &[&str] = &["contacts", "doc"];
const VARIANT_KEYS: &[&str] = &["values", "doc"];

/// The units a parameter may state; they are checked so that a typo does not pass silently.
pub const UNITS: &[&str] = &[
    "1",
    "kg",
    "m",
    "s",
    "rad",
    "kg*m",
    "kg*m^2",
    "m/s",
    "m/s^2",
    "rad/s",
    "1/s",
    "N",
    "N*m",
    "N*m/rad",
    "N*m*s/rad",
    "N/m",
    "N*s/m",
];

/// A name that becomes a symbol of the equations (an input, a reaction), with where it is
/// declared and what it is, for the namespace check.
pub struct DeclaredInput {
    pub name: String,
    pub span: Span,
    pub what: &'static str,
}

struct Loader<'s> {
    reader: Reader<'s>,
    inputs: Vec<DeclaredInput>,
    /// Names declared in each section, including entries that could not be read: a
    /// reference to one of those is not reported again (its own diagnostic explains it).
    declared: Declared,
}

/// The keys of the sections that other sections refer to.
#[derive(Default)]
pub struct Declared {
    pub bodies: Vec<String>,
    pub contacts: Vec<String>,
    pub phases: Vec<String>,
    pub symbols: Vec<String>,
}

impl Declared {
    fn read(top: &Fields<'_>) -> Declared {
        let keys = |section: &str| -> Vec<String> {
            match top.get(section).map(|n| &n.value) {
                Some(Value::Map(entries)) => entries.iter().map(|(k, _)| k.name.clone()).collect(),
                _ => Vec::new(),
            }
        };
        let mut symbols = keys("parameters");
        symbols.extend(keys("coordinates"));
        Declared {
            bodies: keys("bodies"),
            contacts: keys("contacts"),
            phases: keys("phases"),
            symbols,
        }
    }
}

impl Loader<'_> {
    fn model(&mut self, root: &Node, source: SourceFile) -> Option<Model> {
        let top = self.reader.fields(root, "the model file".into(), root.span, TOP_KEYS);
        self.declared = Declared::read(&top);
        let name = top.required(
            &mut self.reader,
            "name",
            "the model's name, e.g. `garcia2023_exoskeleton`",
        );
        let name = name.and_then(|node| {
            let name = self.reader.string(node, "`name`")?;
            self.reader.diagnostics.extend(checks::model_name_rule(&name, node.span));
            Some(name)
        });
        let description = self.optional_string(&top, "description");
        let gravity = top
            .required(&mut self.reader, "gravity", "the gravity vector in m/s², e.g. `[0, -g]`")
            .and_then(|g| self.reader.vector(g, "`gravity`"));
        let parameters = self.section(&top, "parameters", |l, key, node| l.parameter(key, node));
        let coordinates = self.section(&top, "coordinates", |l, key, node| l.coordinate(key, node));
        let bodies = self.bodies(&top);
        let model_so_far = Partial { bodies: &bodies };
        let point_masses = self
            .section(&top, "point_masses", |l, key, node| l.point_mass(key, node, &model_so_far));
        let actuators =
            self.section(&top, "actuators", |l, key, node| l.actuator(key, node, &model_so_far));
        let contacts =
            self.section(&top, "contacts", |l, key, node| l.contact(key, node, &model_so_far));
        let loops =
            self.section(&top, "loops", |l, key, node| l.loop_joint(key, node, &model_so_far));
        let phases = self.section(&top, "phases", |l, key, node| l.phase(key, node, &contacts));
        let springs = self
            .section(&top, "springs", |l, key, node| l.spring(key, node, &model_so_far, &phases));
        let forces = self.section(&top, "forces", |l, key, node| l.force(key, node, &model_so_far));
        let variants =
            self.section(&top, "variants", |l, key, node| l.variant(key, node, &parameters));
        // A loop acts in the phases; a model without any would drop it from its equations.
        if let (Some(first), None) = (loops.first(), top.get("phases")) {
            self.reader.push(
                Diagnostic::new(ErrorKind::MissingField, first.span, format!("loop `{}` needs a phase to act in, and the model has no `phases`", first.name))
                    .with_hint("loops act in every phase beside its contacts; add one, e.g. `phases: {free: []}` for a mechanism without contacts"),
            );
        }
        Some(Model {
            name: name?,
            description,
            source,
            gravity: gravity?,
            parameters,
            coordinates,
            bodies,
            point_masses,
            actuators,
            springs,
            forces,
            contacts,
            loops,
            phases,
            variants,
        })
    }

    fn optional_string(&mut self, fields: &Fields<'_>, key: &str) -> Option<String> {
        fields.get(key).and_then(|node| self.reader.string(node, &format!("`{key}`")))
    }

    /// Reads each `name: entry` of a top-level section with `read`, keeping what could be read.
    fn section<T>(
        &mut self,
        top: &Fields<'_>,
        section: &str,
        mut read: impl FnMut(&mut Self, &Key, &Node) -> Option<T>,
    ) -> Vec<T> {
        let Some(node) = top.get(section) else { return Vec::new() };
        let entries = self.reader.entries(node, &format!("`{section}`"));
        entries.into_iter().filter_map(|(key, value)| read(self, key, value)).collect()
    }

    fn parameter(&mut self, key: &Key, node: &Node) -> Option<Parameter> {
        let owner = format!("parameter `{}`", key.name);
        // `m1: 7.0` is the short form of `m1: {value: 7.0}`.
        if let Value::Number(_) = node.value {
            let value = self.reader.number(node, &owner)?;
            return Some(Parameter {
                name: key.name.clone(),
                span: key.span,
                definition: ParameterDefinition::Value(value),
                unit: None,
                doc: None,
            });
        }
        let fields = self.reader.fields(node, owner.clone(), key.span, PARAMETER_KEYS);
        // `unit: 1` (dimensionless) is a YAML number; every other unit is a string.
        let unit = fields.get("unit").and_then(|node| match self.reader.written_number(node) {
            Some(written) => Some(written.to_string()),
            None => self.reader.string(node, &format!("the unit of {owner}")),
        });
        if let (Some(unit), Some(unit_node)) = (&unit, fields.get("unit"))
            && !UNITS.contains(&unit.as_str())
        {
            let suggestion = suggestion(unit, UNITS.iter().copied());
            self.reader.push(
                Diagnostic::new(
                    ErrorKind::InvalidValue,
                    unit_node.span,
                    format!("unknown unit `{unit}` for {owner}"),
                )
                .with_hint(format!("{suggestion}units are written as {}", UNITS.join(", "))),
            );
        }
        let doc = self.optional_string(&fields, "doc");
        let definition = match (fields.get("value"), fields.get("derived")) {
            (Some(value), None) => ParameterDefinition::Value(
                self.reader.number(value, &format!("the value of {owner}"))?,
            ),
            (None, Some(derived)) => ParameterDefinition::Derived(
                self.reader.expr(derived, &format!("the formula of {owner}"))?,
            ),
            (Some(_), Some(derived)) => {
                self.reader.push(
                    Diagnostic::new(ErrorKind::InvalidValue, derived.span, format!("{owner} has both `value` and `derived`"))
                        .with_hint("a parameter is either given (`value: 7.0`) or computed (`derived: m0 + m1`)"),
                );
                return None;
            }
            (None, None) => {
                self.reader.push(
                    Diagnostic::new(
                        ErrorKind::MissingField,
                        key.span,
                        format!("{owner} has neither `value` nor `derived`"),
                    )
                    .with_hint("add `value: <number>` or `derived: <formula of other parameters>`"),
                );
                return None;
            }
        };
        Some(Parameter { name: key.name.clone(), span: key.span, definition, unit, doc })
    }

    fn coordinate(&mut self, key: &Key, node: &Node) -> Option<Coordinate> {
        let owner = format!("coordinate `{}`", key.name);
        let fields = self.reader.fields(node, owner.clone(), key.span, COORDINATE_KEYS);
        let kind_node = fields.required(&mut self.reader, "kind", "`angle` or `length`")?;
        let kind_name = self.reader.string(kind_node, &format!("the kind of {owner}"))?;
        let doc = self.optional_string(&fields, "doc");
        let reference = match fields.get("reference") {
            Some(node) => self.reader.expr(node, &format!("the reference value of {owner}"))?,
            None => Expr::number(0.0, Span::new(key.span.offset, 0)),
        };
        let kind = match kind_name.as_str() {
            "length" => {
                for key in ["measured_from", "positive"] {
                    if let Some(node) = fields.get(key) {
                        self.reader.push(
                            Diagnostic::new(
                                ErrorKind::InvalidValue,
                                node.span,
                                format!("`{key}` is for angles; {owner} is a length"),
                            )
                            .with_hint("remove it, or declare `kind: angle`"),
                        );
                    }
                }
                CoordinateKind::Length
            }
            "angle" => {
                let from = fields.required(
                    &mut self.reader,
                    "measured_from",
                    "one of horizontal, vertical_up, vertical_down, parent_axis",
                );
                let positive = fields.required(
                    &mut self.reader,
                    "positive",
                    "`counterclockwise` or `clockwise`",
                );
                let from = self.choice(
                    from?,
                    &owner,
                    "measured_from",
                    &AngleReference::NAMES,
                    AngleReference::from_name,
                );
                let positive = self.choice(
                    positive?,
                    &owner,
                    "positive",
                    &RotationSense::NAMES,
                    RotationSense::from_name,
                );
                CoordinateKind::Angle(AngleConvention { from: from?, positive: positive? })
            }
            other => {
                self.reader.push(
                    Diagnostic::new(
                        ErrorKind::InvalidValue,
                        kind_node.span,
                        format!("unknown coordinate kind `{other}` for {owner}"),
                    )
                    .with_hint(
                        "a coordinate is `kind: angle` (radians) or `kind: length` (metres)",
                    ),
                );
                return None;
            }
        };
        Some(Coordinate { name: key.name.clone(), span: key.span, kind, doc, reference })
    }

    /// A string that must be one of `names`.
    fn choice<T>(
        &mut self,
        node: &Node,
        owner: &str,
        key: &str,
        names: &[&str],
        parse: impl Fn(&str) -> Option<T>,
    ) -> Option<T> {
        let text = self.reader.string(node, &format!("`{key}` of {owner}"))?;
        let value = parse(&text);
        if value.is_none() {
            let suggestion = suggestion(&text, names.iter().copied());
            self.reader.push(
                Diagnostic::new(
                    ErrorKind::InvalidValue,
                    node.span,
                    format!("`{text}` is not a valid `{key}` for {owner}"),
                )
                .with_hint(format!("{suggestion}it is one of: {}", names.join(", "))),
            );
        }
        value
    }

    /// Bodies in tree order. Parents are found first (a pre-pass over `parent:`), so that the
    /// file may list bodies in any order, and cycles and unknown parents are reported once.
    fn bodies(&mut self, top: &Fields<'_>) -> Vec<Body> {
        let Some(section) = top.get("bodies") else {
            let span = Span::default();
            self.reader.push(
                Diagnostic::new(ErrorKind::MissingField, span, "the model file has no `bodies`")
                    .with_hint(
                        "add a `bodies:` section; a body needs parent, at, angle, mass and inertia",
                    ),
            );
            return Vec::new();
        };
        let entries = self.reader.entries(section, "`bodies`");
        let names: Vec<&str> = entries.iter().map(|(k, _)| k.name.as_str()).collect();
        // parent[i]: None for the ground, Some(j) for body j; entries whose parent is unknown
        // or missing are left out of the tree (their diagnostic says why).
        let mut parent: Vec<Option<Option<usize>>> = Vec::with_capacity(entries.len());
        for (key, node) in &entries {
            let parent_node = match &node.value {
                Value::Map(map) => map.iter().find(|(k, _)| k.name == "parent").map(|(_, v)| v),
                _ => None,
            };
            let resolved = parent_node.and_then(|p| match &p.value {
                Value::String(name) if name == "ground" => Some(None),
                Value::String(name) => match names.iter().position(|n| n == name) {
                    Some(j) => Some(Some(j)),
                    None => {
                        let suggestion = suggestion(name, names.iter().copied().chain(["ground"]));
                        self.reader.push(
                            Diagnostic::new(
                                ErrorKind::UnknownParent,
                                p.span,
                                format!(
                                    "body `{}` has parent `{name}`, which is not a body",
                                    key.name
                                ),
                            )
                            .with_hint(format!(
                                "{suggestion}the parent is `ground` or one of: {}",
                                names.join(", ")
                            )),
                        );
                        None
                    }
                },
                _ => None,
            });
            if parent_node.is_none_or(|p| !matches!(p.value, Value::String(_))) {
                // The body cannot be placed in the tree, so it is not read further: say why
                // here (a missing or misspelt `parent`, a wrong type, or not a mapping).
                let owner = format!("body `{}`", key.name);
                let fields = self.reader.fields(node, owner.clone(), key.span, BODY_KEYS);
                if let Some(p) = fields.required(
                    &mut self.reader,
                    "parent",
                    "`ground` or the name of another body",
                ) {
                    let expected = format!("`ground` or one of: {}", names.join(", "));
                    self.reader.name(p, &format!("the parent of {owner}"), &expected);
                }
            }
            parent.push(resolved);
        }
        if entries.is_empty() {
            self.reader.push(
                Diagnostic::new(ErrorKind::MissingField, section.span, "the model has no bodies")
                    .with_hint("a model needs at least one body, attached to `ground`"),
            );
        }
        let order = self.tree_order(&entries, &parent);
        // Ids are given as bodies are read, parents first. A body that cannot be read is
        // left out, and so are its descendants, silently: its own diagnostic explains them.
        let mut id_of: Vec<Option<BodyId>> = vec![None; entries.len()];
        let mut bodies: Vec<Body> = Vec::with_capacity(order.len());
        for index in order {
            let (key, node) = entries[index];
            let parent = match parent[index] {
                Some(Some(j)) => id_of[j].map(Attachment::Body),
                _ => Some(Attachment::Ground),
            };
            if let Some(body) = parent.and_then(|p| self.body(key, node, p, &bodies)) {
                id_of[index] = Some(BodyId(bodies.len()));
                bodies.push(body);
            }
        }
        bodies
    }

    /// Bodies reachable from the ground, parents first; cycles are reported.
    fn tree_order(
        &mut self,
        entries: &[(&Key, &Node)],
        parent: &[Option<Option<usize>>],
    ) -> Vec<usize> {
        let mut order = Vec::with_capacity(entries.len());
        let mut placed = vec![false; entries.len()];
        loop {
            let before = order.len();
            for i in 0..entries.len() {
                if placed[i] {
                    continue;
                }
                let ready = match parent[i] {
                    Some(None) => true,
                    Some(Some(j)) => placed[j],
                    None => false,
                };
                if ready {
                    placed[i] = true;
                    order.push(i);
                }
            }
            if order.len() == before {
                break;
            }
        }
        // What is left either has a bad parent (reported) or lies on or below a cycle.
        let mut reported = vec![false; entries.len()];
        for start in 0..entries.len() {
            if placed[start] || reported[start] {
                continue;
            }
            let mut path = vec![start];
            let mut current = start;
            while let Some(Some(next)) = parent[current] {
                if placed[next] {
                    break;
                }
                if let Some(at) = path.iter().position(|&p| p == next) {
                    let cycle: Vec<&str> =
                        path[at..].iter().map(|&i| entries[i].0.name.as_str()).collect();
                    if !path[at..].iter().any(|&i| reported[i]) {
                        let (key, _) = entries[path[at]];
                        self.reader.push(
                            Diagnostic::new(
                                ErrorKind::TreeCycle,
                                key.span,
                                format!("the bodies form a cycle: {} → {}", cycle.join(" → "), cycle[0]),
                            )
                            .with_hint("bodies form a tree: follow `parent:` from any body and you must reach `ground`"),
                        );
                    }
                    break;
                }
                path.push(next);
                current = next;
            }
            for &i in &path {
                reported[i] = true;
            }
        }
        order
    }

    fn body(
        &mut self,
        key: &Key,
        node: &Node,
        parent: Attachment,
        bodies: &[Body],
    ) -> Option<Body> {
        let owner = format!("body `{}`", key.name);
        let fields = self.reader.fields(node, owner.clone(), key.span, BODY_KEYS);
        fields.required(&mut self.reader, "parent", "`ground` or the name of another body");
        let at = fields.required(
            &mut self.reader,
            "at",
            "where the body is attached: a point of the parent, or `[x, y]`",
        );
        let angle = fields.required(
            &mut self.reader,
            "angle",
            "the body's absolute angle, e.g. `phi1` or `pi/2 - psi`",
        );
        let mass = fields.required(&mut self.reader, "mass", "the mass in kg, e.g. `m1`");
        let inertia =
            fields.required(&mut self.reader, "inertia", "the central moment of inertia in kg·m²");
        let com = match fields.get("com") {
            Some(node) => self.reader.vector(node, &format!("the centre of mass of {owner}")),
            None => Some(zero_vector(key.span)),
        };
        let points = match fields.get("points") {
            Some(node) => self.points(node, &owner),
            None => Some(Vec::new()),
        };
        let doc = self.optional_string(&fields, "doc");
        let angle = angle.and_then(|n| self.reader.expr(n, &format!("the angle of {owner}")));
        let mass = mass.and_then(|n| self.reader.expr(n, &format!("the mass of {owner}")));
        let inertia = inertia.and_then(|n| self.reader.expr(n, &format!("the inertia of {owner}")));
        let (joint, joint_point) = self.location(at?, &owner, "`at`", parent, bodies)?;
        Some(Body {
            name: key.name.clone(),
            span: key.span,
            parent,
            joint,
            joint_point,
            angle: angle?,
            mass: mass?,
            com: com?,
            inertia: inertia?,
            points: points?,
            doc,
        })
    }

    fn points(&mut self, node: &Node, owner: &str) -> Option<Vec<Point>> {
        let entries = self.reader.entries(node, &format!("the points of {owner}"));
        let mut points = Vec::with_capacity(entries.len());
        let mut complete = true;
        for (key, value) in entries {
            match self.reader.vector(value, &format!("point `{}` of {owner}", key.name)) {
                Some(position) => {
                    points.push(Point { name: key.name.clone(), span: key.span, position })
                }
                None => complete = false,
            }
        }
        complete.then_some(points)
    }

    /// A location on `on`: a named point of that body, or `[x, y]` in its frame (or in the
    /// world, for the ground).
    fn location(
        &mut self,
        node: &Node,
        owner: &str,
        key: &str,
        on: Attachment,
        bodies: &[Body],
    ) -> Option<(Vector, Option<String>)> {
        let Value::String(name) = &node.value else {
            return self.reader.vector(node, &format!("{key} of {owner}")).map(|v| (v, None));
        };
        let body = match on {
            Attachment::Body(id) => &bodies[id.0],
            Attachment::Ground => {
                self.reader.push(
                    Diagnostic::new(
                        ErrorKind::UnknownPoint,
                        node.span,
                        format!(
                            "{owner} names point `{name}` on the ground, which has no named points"
                        ),
                    )
                    .with_hint("give the position on the ground as `[x, y]`, e.g. `[x_o, y_o]`"),
                );
                return None;
            }
        };
        match body.points.iter().find(|p| &p.name == name) {
            Some(point) => Some((point.position.clone(), Some(name.clone()))),
            None => {
                let names: Vec<&str> = body.points.iter().map(|p| p.name.as_str()).collect();
                let known = if names.is_empty() {
                    "it has no named points".to_string()
                } else {
                    format!("its points are: {}", names.join(", "))
                };
                let suggestion = suggestion(name, names.iter().copied());
                self.reader.push(
                    Diagnostic::new(
                        ErrorKind::UnknownPoint,
                        node.span,
                        format!(
                            "{owner} names point `{name}`, which body `{}` does not have",
                            body.name
                        ),
                    )
                    .with_hint(format!("{suggestion}{known}; or give `[x, y]` in the body frame")),
                );
                None
            }
        }
    }

    fn body_reference(
        &mut self,
        node: &Node,
        owner: &str,
        partial: &Partial<'_>,
        ground_allowed: bool,
    ) -> Option<Attachment> {
        let name = self.reader.string(node, &format!("the body of {owner}"))?;
        if name == "ground" && ground_allowed {
            return Some(Attachment::Ground);
        }
        if let Some(index) = partial.bodies.iter().position(|b| b.name == name) {
            return Some(Attachment::Body(BodyId(index)));
        }
        if self.declared.bodies.contains(&name) {
            return None;
        }
        let names: Vec<&str> = self.declared.bodies.iter().map(String::as_str).collect();
        let suggestion = suggestion(&name, names.iter().copied());
        let choices = if ground_allowed {
            format!("`ground` or one of: {}", names.join(", "))
        } else {
            format!("one of: {}", names.join(", "))
        };
        self.reader.push(
            Diagnostic::new(
                ErrorKind::UnknownBody,
                node.span,
                format!("{owner} names body `{name}`, which is not in `bodies`"),
            )
            .with_hint(format!("{suggestion}the body is {choices}")),
        );
        None
    }

    fn point_mass(&mut self, key: &Key, node: &Node, partial: &Partial<'_>) -> Option<PointMass> {
        let owner = format!("point mass `{}`", key.name);
        let fields = self.reader.fields(node, owner.clone(), key.span, POINT_MASS_KEYS);
        let body = fields.required(&mut self.reader, "body", "the body that carries it");
        let at = fields.required(
            &mut self.reader,
            "at",
            "a point of the body, or `[x, y]` in its frame",
        );
        let mass = fields.required(&mut self.reader, "mass", "the mass in kg");
        let doc = self.optional_string(&fields, "doc");
        let body = self.body_reference(body?, &owner, partial, false)?;
        let mass = self.reader.expr(mass?, &format!("the mass of {owner}"));
        let (position, _) = self.location(at?, &owner, "`at`", body, partial.bodies)?;
        let Attachment::Body(body) = body else { return None };
        Some(PointMass { name: key.name.clone(), span: key.span, body, position, mass: mass?, doc })
    }

    /// The two bodies of `key` (`between`, a loop's `bodies`): different, either may be
    /// `ground`.
    fn between(
        &mut self,
        fields: &Fields<'_>,
        key: &str,
        owner: &str,
        partial: &Partial<'_>,
    ) -> Option<[Attachment; 2]> {
        let node = fields.required(
            &mut self.reader,
            key,
            "the two bodies it acts between, `[first, second]`",
        )?;
        match &node.value {
            Value::List(items) if items.len() == 2 => {
                let first = self.body_reference(&items[0], owner, partial, true);
                let second = self.body_reference(&items[1], owner, partial, true);
                let pair = [first?, second?];
                if pair[0] == pair[1] {
                    self.reader.push(
                        Diagnostic::new(
                            ErrorKind::InvalidValue,
                            node.span,
                            format!("{owner} acts between a body and itself"),
                        )
                        .with_hint("name two different bodies (or a body and `ground`)"),
                    );
                    return None;
                }
                Some(pair)
            }
            _ => {
                self.reader.push(
                    Diagnostic::new(ErrorKind::WrongType, node.span, format!("`{key}` of {owner} must list two bodies, found {}", node.value.describe()))
                        .with_hint(format!("write `{key}: [shin, thigh]`: the first body, then the second (what acts on which is in this section's entry of model-spec/README.md)")),
                );
                None
            }
        }
    }

    fn actuator(&mut self, key: &Key, node: &Node, partial: &Partial<'_>) -> Option<Actuator> {
        let owner = format!("actuator `{}`", key.name);
        let fields = self.reader.fields(node, owner.clone(), key.span, ACTUATOR_KEYS);
        let doc = self.optional_string(&fields, "doc");
        self.inputs.push(DeclaredInput {
            name: key.name.clone(),
            span: key.span,
            what: "an actuator torque",
        });
        let drive_key = |loader: &mut Self, key: &str, what: &str| -> Option<Option<Expr>> {
            match fields.get(key) {
                None => Some(None),
                Some(node) => loader.reader.expr(node, &format!("the {what} of {owner}")).map(Some),
            }
        };
        let gear_ratio = drive_key(self, "gear_ratio", "gear ratio");
        let rotor_inertia = drive_key(self, "rotor_inertia", "rotor inertia");
        let max_torque = drive_key(self, "max_torque", "motor torque limit");
        let max_speed = drive_key(self, "max_speed", "motor speed limit");
        let between = self.between(&fields, "between", &owner, partial)?;
        let (gear_ratio, rotor_inertia, max_torque, max_speed) =
            (gear_ratio?, rotor_inertia?, max_torque?, max_speed?);
        let described = gear_ratio.is_some()
            || rotor_inertia.is_some()
            || max_torque.is_some()
            || max_speed.is_some();
        let drive = described.then(|| Drive {
            gear_ratio: gear_ratio.unwrap_or_else(|| Expr::number(1.0, key.span)),
            rotor_inertia,
            max_torque,
            max_speed,
        });
        Some(Actuator { name: key.name.clone(), span: key.span, between, drive, doc })
    }

    fn force(&mut self, key: &Key, node: &Node, partial: &Partial<'_>) -> Option<ForceElement> {
        let owner = format!("force `{}`", key.name);
        let fields = self.reader.fields(node, owner.clone(), key.span, FORCE_KEYS);
        let doc = self.optional_string(&fields, "doc");
        let between = self.between(&fields, "between", &owner, partial);
        let at = fields.required(
            &mut self.reader,
            "at",
            "the two points, `[first's, second's]`: each a named point of its body or `[x, y]`",
        );
        let kind_name =
            fields.required(&mut self.reader, "kind", "`bushing` or `spring`").and_then(|n| {
                self.reader.string(n, &format!("the kind of {owner}")).map(|k| (k, n.span))
            });
        let kind = match kind_name {
            Some((kind, _)) if kind == "bushing" => self.bushing(&fields, &owner, key, partial),
            Some((kind, _)) if kind == "spring" => self.spring_element(&fields, &owner, key),
            Some((other, span)) => {
                self.reader.push(
                    Diagnostic::new(ErrorKind::InvalidValue, span, format!("unknown force kind `{other}` for {owner}"))
                        .with_hint("a force element is `kind: bushing` (it pulls its two points together by a stiffness and a damping along a frame's axes) or `kind: spring` (along the line between them, with a rest length)"),
                );
                None
            }
            None => None,
        };
        let max_force = match fields.get("max_force") {
            Some(node) => Some(self.reader.expr(node, &format!("the force limit of {owner}"))?),
            None => None,
        };
        let between = between?;
        let points = self.two_points(at?, &owner, between, partial, "`at: [cuff, cuff]`")?;
        Some(ForceElement {
            name: key.name.clone(),
            span: key.span,
            between,
            at: points,
            kind: kind?,
            max_force,
            doc,
        })
    }

    /// A bushing's keys: `stiffness` and `damping` as `[x, y]` along `frame`'s axes.
    fn bushing(
        &mut self,
        fields: &Fields<'_>,
        owner: &str,
        key: &Key,
        partial: &Partial<'_>,
    ) -> Option<ForceKind> {
        self.not_for_kind(
            fields,
            "rest_length",
            owner,
            "bushing",
            "a bushing pulls its points together: it has no rest length (a `kind: spring` has)",
        );
        let pair = |loader: &mut Self, node: &Node, key: &str, what: &str| -> Option<[Expr; 2]> {
            let exprs = match &node.value {
                Value::List(items) if items.len() == 2 => [0, 1].map(|k| {
                    loader
                        .reader
                        .expr(&items[k], &format!("the {what} of {owner} along {}", ["x", "y"][k]))
                }),
                _ => {
                    loader.reader.push(
                        Diagnostic::new(ErrorKind::WrongType, node.span, format!("the {what} of {owner} must list two values (along the frame's x and y), found {}", node.value.describe()))
                            .with_hint(format!("write `{key}: [k_x, k_y]`")),
                    );
                    return None;
                }
            };
            let [x, y] = exprs;
            Some([x?, y?])
        };
        let stiffness = fields
            .required(&mut self.reader, "stiffness", "`[k_x, k_y]` in N/m")
            .and_then(|node| pair(self, node, "stiffness", "stiffness"));
        let damping = match fields.get("damping") {
            Some(node) => pair(self, node, "damping", "damping"),
            None => Some([Expr::number(0.0, key.span), Expr::number(0.0, key.span)]),
        };
        let frame = match fields.get("frame") {
            None => Some(Attachment::Ground),
            Some(node) => match &node.value {
                Value::String(name) if name == "world" => Some(Attachment::Ground),
                _ => self.body_reference(node, &format!("the frame of {owner}"), partial, false),
            },
        };
        Some(ForceKind::Bushing { stiffness: stiffness?, damping: damping?, frame: frame? })
    }

    /// A spring's keys: a `stiffness`, a `damping` and a `rest_length`, each one number.
    fn spring_element(&mut self, fields: &Fields<'_>, owner: &str, key: &Key) -> Option<ForceKind> {
        self.not_for_kind(fields, "frame", owner, "spring", "a spring acts along the line between its points, in no frame's axes (a `kind: bushing` has a frame)");
        let stiffness = fields
            .required(&mut self.reader, "stiffness", "the stiffness along the line, in N/m")
            .and_then(|node| self.reader.expr(node, &format!("the stiffness of {owner}")));
        let damping = match fields.get("damping") {
            Some(node) => self.reader.expr(node, &format!("the damping of {owner}")),
            None => Some(Expr::number(0.0, key.span)),
        };
        let rest_length = fields
            .required(
                &mut self.reader,
                "rest_length",
                "the length at which it pulls with no force, in m",
            )
            .and_then(|node| self.reader.expr(node, &format!("the rest length of {owner}")));
        Some(ForceKind::Spring {
            stiffness: stiffness?,
            damping: damping?,
            rest_length: rest_length?,
        })
    }

    /// An error at `key` of a force element of a kind that has no such key.
    fn not_for_kind(
        &mut self,
        fields: &Fields<'_>,
        key: &str,
        owner: &str,
        kind: &str,
        hint: &str,
    ) {
        if let Some(node) = fields.get(key) {
            self.reader.push(
                Diagnostic::new(
                    ErrorKind::InvalidValue,
                    node.span,
                    format!("{owner} is a {kind}, which has no `{key}`"),
                )
                .with_hint(hint),
            );
        }
    }

    /// The two points of `at` (a force element's, a loop's), each a named point of its body
    /// or `[x, y]` in its frame; `example` is how to write them.
    fn two_points(
        &mut self,
        at: &Node,
        owner: &str,
        bodies: [Attachment; 2],
        partial: &Partial<'_>,
        example: &str,
    ) -> Option<[Vector; 2]> {
        match &at.value {
            Value::List(items) if items.len() == 2 => {
                let first =
                    self.location(&items[0], owner, "the first point", bodies[0], partial.bodies);
                let second =
                    self.location(&items[1], owner, "the second point", bodies[1], partial.bodies);
                Some([first?.0, second?.0])
            }
            _ => {
                self.reader.push(
                    Diagnostic::new(
                        ErrorKind::WrongType,
                        at.span,
                        format!(
                            "`at` of {owner} must list two points, found {}",
                            at.value.describe()
                        ),
                    )
                    .with_hint(format!(
                        "write {example}: the first body's point, then the second's"
                    )),
                );
                None
            }
        }
    }

    /// A loop-closing pin: `{bodies: [a, b], at: [p, q], reactions: {x: R_x, y: R_y}}`.
    fn loop_joint(&mut self, key: &Key, node: &Node, partial: &Partial<'_>) -> Option<Loop> {
        let owner = format!("loop `{}`", key.name);
        let fields = self.reader.fields(node, owner.clone(), key.span, LOOP_KEYS);
        let doc = self.optional_string(&fields, "doc");
        let bodies = self.between(&fields, "bodies", &owner, partial);
        let at = fields.required(
            &mut self.reader,
            "at",
            "the two points that coincide, `[first's, second's]`: each a named point of its body or `[x, y]`",
        );
        let reactions = fields
            .required(
                &mut self.reader,
                "reactions",
                "the names of the pin's forces on the second body, `{x: R_x, y: R_y}`",
            )
            .map(|n| {
                self.reader.fields(
                    n,
                    format!("the reactions of {owner}"),
                    key.span,
                    LOOP_REACTION_KEYS,
                )
            });
        let [x, y] = ["x", "y"].map(|axis| {
            let node = reactions.as_ref()?.required(
                &mut self.reader,
                axis,
                &format!("the name of the pin's force on the second body along world {axis}, e.g. `R_{axis}`"),
            )?;
            let name = self.reader.string(node, &format!("the {axis} reaction of {owner}"))?;
            self.inputs.push(DeclaredInput {
                name: name.clone(),
                span: node.span,
                what: "a loop reaction",
            });
            Some(name)
        });
        let bodies = bodies?;
        let at =
            self.two_points(at?, &owner, bodies, partial, "`at: [rocker_tip, upper_pivot]`")?;
        Some(Loop { name: key.name.clone(), span: key.span, bodies, at, reactions: [x?, y?], doc })
    }

    fn spring(
        &mut self,
        key: &Key,
        node: &Node,
        partial: &Partial<'_>,
        phases: &[Phase],
    ) -> Option<Spring> {
        let owner = format!("spring `{}`", key.name);
        let fields = self.reader.fields(node, owner.clone(), key.span, SPRING_KEYS);
        let doc = self.optional_string(&fields, "doc");
        self.inputs.push(DeclaredInput {
            name: key.name.clone(),
            span: key.span,
            what: "a spring torque",
        });
        let torque = fields.required(
            &mut self.reader,
            "torque",
            "the torque law, e.g. `c*(beta1 - beta1_0)`",
        );
        let between = self.between(&fields, "between", &owner, partial);
        let torque = torque.and_then(|n| self.reader.expr(n, &format!("the torque of {owner}")));
        let active = match fields.get("phases") {
            None => Some(None),
            Some(node) => {
                let mut ids = Vec::new();
                let names = self.reader.names(node, &format!("the phases of {owner}"));
                let mut complete = names.is_some();
                for (name, span) in names.into_iter().flatten() {
                    match phases.iter().position(|p| p.name == name) {
                        Some(index) => ids.push(PhaseId(index)),
                        None if self.declared.phases.contains(&name) => complete = false,
                        None => {
                            complete = false;
                            let names: Vec<&str> =
                                self.declared.phases.iter().map(String::as_str).collect();
                            let suggestion = suggestion(&name, names.iter().copied());
                            self.reader.push(
                                Diagnostic::new(ErrorKind::UnknownPhase, span, format!("{owner} is active in phase `{name}`, which is not in `phases`"))
                                    .with_hint(format!("{suggestion}{}", known_names("phases", &names, "the model has no phases"))),
                            );
                        }
                    }
                }
                complete.then_some(Some(ids))
            }
        };
        Some(Spring {
            name: key.name.clone(),
            span: key.span,
            between: between?,
            torque: torque?,
            phases: active?,
            doc,
        })
    }

    fn contact(&mut self, key: &Key, node: &Node, partial: &Partial<'_>) -> Option<Contact> {
        let owner = format!("contact `{}`", key.name);
        let fields = self.reader.fields(node, owner.clone(), key.span, CONTACT_KEYS);
        let body = fields.required(&mut self.reader, "body", "the body that touches the ground");
        let point = fields.required(
            &mut self.reader,
            "point",
            "the contact point: a named point of the body, or `[x, y]`",
        );
        let kind = fields.required(&mut self.reader, "kind", "`point` or `flat`");
        let reactions = fields.required(
            &mut self.reader,
            "reactions",
            "the names of the reactions, `{tangential: F, normal: N}`",
        );
        let doc = self.optional_string(&fields, "doc");
        let friction = fields
            .get("friction")
            .and_then(|n| self.reader.expr(n, &format!("the friction coefficient of {owner}")));
        let kind_name = kind.and_then(|n| self.reader.string(n, &format!("the kind of {owner}")));
        let reactions = reactions.map(|n| {
            self.reader.fields(n, format!("the reactions of {owner}"), key.span, REACTION_KEYS)
        });
        let reaction = |loader: &mut Self, role: &str, meaning: &str| {
            let node = reactions.as_ref()?.required(&mut loader.reader, role, meaning)?;
            let name = loader.reader.string(node, &format!("the {role} reaction of {owner}"))?;
            loader.inputs.push(DeclaredInput {
                name: name.clone(),
                span: node.span,
                what: "a contact reaction",
            });
            Some(name)
        };
        let tangential =
            reaction(self, "tangential", "the name of the force along the ground, e.g. `F_TP`");
        let normal =
            reaction(self, "normal", "the name of the force normal to the ground, e.g. `N`");
        let kind = match kind_name.as_deref() {
            Some("point") => {
                if let Some(moment) = reactions.as_ref().and_then(|r| r.get("moment")) {
                    self.reader.push(
                        Diagnostic::new(
                            ErrorKind::InvalidValue,
                            moment.span,
                            format!("{owner} is a point contact, which has no reaction moment"),
                        )
                        .with_hint("use `kind: flat` for a foot that transmits a moment"),
                    );
                }
                Some(ContactKind::Point)
            }
            Some("flat") => {
                let moment =
                    reaction(self, "moment", "the name of the reaction moment, e.g. `M_TP`");
                let half_length = fields
                    .required(
                        &mut self.reader,
                        "half_length",
                        "the foot's half-length in m (bounds the moment: |M| ≤ a·N)",
                    )
                    .and_then(|n| self.reader.expr(n, &format!("the half-length of {owner}")));
                Some(ContactKind::Flat { moment: moment?, half_length: half_length? })
            }
            Some(other) => {
                let span = kind.map_or(key.span, |n| n.span);
                self.reader.push(
                    Diagnostic::new(ErrorKind::InvalidValue, span, format!("unknown contact kind `{other}` for {owner}"))
                        .with_hint("a contact is `kind: point` (holds a point) or `kind: flat` (holds a flat foot: point and angle)"),
                );
                None
            }
            None => None,
        };
        let body = self.body_reference(body?, &owner, partial, false)?;
        let (point, point_name) = self.location(point?, &owner, "`point`", body, partial.bodies)?;
        let Attachment::Body(body) = body else { return None };
        Some(Contact {
            name: key.name.clone(),
            span: key.span,
            body,
            point,
            point_name,
            kind: kind?,
            tangential: tangential?,
            normal: normal?,
            friction,
            doc,
        })
    }

    fn phase(&mut self, key: &Key, node: &Node, contacts: &[Contact]) -> Option<Phase> {
        let owner = format!("phase `{}`", key.name);
        // `stance: [floor]` is the short form of `stance: {contacts: [floor]}`.
        let (list, doc) = match &node.value {
            Value::Map(_) => {
                let fields = self.reader.fields(node, owner.clone(), key.span, PHASE_KEYS);
                let doc = self.optional_string(&fields, "doc");
                (
                    fields.required(
                        &mut self.reader,
                        "contacts",
                        "the active contacts, `[a, b]` (`[]` for flight)",
                    ),
                    doc,
                )
            }
            _ => (Some(node), None),
        };
        let mut ids = Vec::new();
        let mut complete = true;
        let names = self.reader.names(list?, &format!("the contacts of {owner}"))?;
        for (name, span) in names {
            match contacts.iter().position(|c| c.name == name) {
                Some(index) if ids.contains(&ContactId(index)) => {
                    self.reader.push(Diagnostic::new(
                        ErrorKind::DuplicateName,
                        span,
                        format!("{owner} lists contact `{name}` twice"),
                    ));
                }
                Some(index) => ids.push(ContactId(index)),
                None if self.declared.contacts.contains(&name) => complete = false,
                None => {
                    complete = false;
                    let names: Vec<&str> =
                        self.declared.contacts.iter().map(String::as_str).collect();
                    let suggestion = suggestion(&name, names.iter().copied());
                    let known = known_names("contacts", &names, "the model has no contacts");
                    self.reader.push(
                        Diagnostic::new(
                            ErrorKind::UnknownContact,
                            span,
                            format!("{owner} names contact `{name}`, which is not in `contacts`"),
                        )
                        .with_hint(format!("{suggestion}{known}")),
                    );
                }
            }
        }
        complete.then(|| Phase { name: key.name.clone(), span: key.span, contacts: ids, doc })
    }

    fn variant(&mut self, key: &Key, node: &Node, parameters: &[Parameter]) -> Option<Variant> {
        let owner = format!("variant `{}`", key.name);
        let fields = self.reader.fields(node, owner.clone(), key.span, VARIANT_KEYS);
        let doc = self.optional_string(&fields, "doc");
        let values = fields.required(
            &mut self.reader,
            "values",
            "the parameter values it sets, `{m_load: 50}`",
        )?;
        let mut set = Vec::new();
        for (name, value) in self.reader.entries(values, &format!("the values of {owner}")) {
            let number =
                self.reader.number(value, &format!("the value of `{}` in {owner}", name.name));
            match parameters.iter().position(|p| p.name == name.name) {
                Some(index)
                    if matches!(parameters[index].definition, ParameterDefinition::Derived(_)) =>
                {
                    self.reader.push(
                        Diagnostic::new(
                            ErrorKind::InvalidValue,
                            name.span,
                            format!("{owner} sets `{}`, a derived parameter", name.name),
                        )
                        .with_hint("set the parameters it is derived from instead"),
                    );
                }
                Some(index) => set.extend(number.map(|n| (ParameterId(index), n))),
                None if self.declared.symbols.contains(&name.name) => {}
                None => {
                    let names = parameters.iter().map(|p| p.name.as_str());
                    let suggestion = suggestion(&name.name, names);
                    self.reader.push(
                        Diagnostic::new(
                            ErrorKind::UnknownSymbol,
                            name.span,
                            format!("{owner} sets `{}`, which is not a parameter", name.name),
                        )
                        .with_hint(format!("{suggestion}variants set values of `parameters`")),
                    );
                }
            }
        }
        Some(Variant { name: key.name.clone(), span: key.span, values: set, doc })
    }
}

/// What has been read so far, for resolving references to bodies.
struct Partial<'a> {
    bodies: &'a [Body],
}

fn zero_vector(span: Span) -> Vector {
    [Expr::number(0.0, Span::new(span.offset, 0)), Expr::number(0.0, Span::new(span.offset, 0))]
}
