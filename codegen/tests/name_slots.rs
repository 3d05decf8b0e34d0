//! One set of name rules: every Rust keyword and every name the generated code uses itself,
//! put into every name slot of a small model, is either refused by the loader at the name,
//! or emits Rust that parses, that the interpreter evaluates, and whose identifiers keep to
//! what Rust resolves as meant: no plain keyword, no `let` of a name that is a constant or a
//! prelude variant, no name bound twice in one function, and no module that takes the name
//! of an item beside it or of a path the code writes. `generated/tests/models/gen.yaml` has
//! the same kinds of names compiled (and linted) by the build.

use std::collections::{BTreeMap, BTreeSet};

use exo_codegen::interpret::Interpreted;
use exo_interface::{FREE_FUNCTIONS, Function, Model, PHASE_FUNCTIONS, PhaseId};
use exo_model_spec::{ErrorKind, LoadError};
use rayon::prelude::*;
use syn::visit::Visit;

/// The keywords of Rust 2024 (the Reference's lists), which must be written raw where they
/// are identifiers.
const STRICT_KEYWORDS: [&str; 38] = [
    "as", "async", "await", "break", "const", "continue", "crate", "dyn", "else", "enum", "extern",
    "false", "fn", "for", "if", "impl", "in", "let", "loop", "match", "mod", "move", "mut", "pub",
    "ref", "return", "self", "Self", "static", "struct", "super", "trait", "true", "type",
    "unsafe", "use", "where", "while",
];
const RESERVED_KEYWORDS: [&str; 14] = [
    "abstract", "become", "box", "do", "final", "gen", "macro", "override", "priv", "try",
    "typeof", "unsized", "virtual", "yield",
];
/// Keywords only in some places; identifiers wherever a model's name goes.
const WEAK_KEYWORDS: [&str; 4] = ["macro_rules", "raw", "safe", "union"];

/// Rust writes these as path segments, never as raw identifiers.
const PATH_KEYWORDS: [&str; 4] = ["self", "Self", "super", "crate"];

/// Names the generated module uses itself, and names next to those it derives from the
/// template's names (`s_phi` is the sine of coordinate `phi`, `arm_angle` the absolute angle
/// of body `arm`, `f_arm_x` a step of the Newton–Euler sweep).
const OWN_NAMES: &[&str] = &[
    // Arguments and locals the emitter writes.
    "p",
    "q",
    "qd",
    "qdd",
    "given",
    "out",
    "call",
    "function",
    "phase",
    "theta",
    "v",
    "m",
    "row",
    "sum",
    "value",
    "e_0_1",
    "a_0_0",
    "b_0",
    // Items of a generated module, of its phases and of its absolute-angle submodule.
    "N",
    "NA",
    "INFO",
    "OPERATION_COUNTS",
    "Params",
    "Precomputed",
    "Model",
    "Equations",
    "precompute",
    "is_finite",
    "info",
    "quantities",
    "evaluate",
    "ZERO",
    "Given",
    "Values",
    "State",
    "physical_quantities",
    "absolute_angles",
    "angles",
    "forces_to_coordinates",
    "matrix_to_coordinates",
    // Paths and imports its code writes.
    "core",
    "std",
    "exo_interface",
    "F",
    "P",
    "B",
    "Some",
    "None",
    "Ok",
    "Err",
    "Box",
    "Vec",
    "Option",
    "Cow",
    "f64",
    "usize",
    "bool",
    "str",
    "u8",
    // The index of generated models.
    "MODELS",
    "all_models",
    // Private fields of `exo_interface::compiled::Params`, which dereferences to the fields.
    "values",
    "precomputed",
    // Derived from the template's names: sines and cosines, rates, absolute angles, sweep
    // steps, the names of precomputed coefficients.
    "s_phi",
    "c_phi",
    "s_psi",
    "phi_dot",
    "phi_ddot",
    "phi_dot_sq",
    "psi_dot",
    "arm_angle",
    "link_angle",
    "a_arm_x",
    "f_arm_x",
    "joint_arm_x",
    "f_load_x",
    "k_mm_0_0",
    "k_gb_1",
];

/// A model with one of each slot: a relative angle (so it is evaluated in absolute angles),
/// a point and a flat contact (all three reaction slots), a point mass, a spring, a variant.
/// Each placeholder is replaced by a name; every one in a YAML scalar position is quoted, so
/// that `true` stays a string.
const SMALL: &str = r#"
name: "MODEL"
gravity: [0, -grav]
parameters:
  grav: {value: 9.81, unit: m/s^2}
  mass: {value: 2, unit: kg}
  len: {value: 0.5, unit: m}
  inert: {derived: mass*len^2/12, unit: kg*m^2}
  "PARAM": {value: 0.3, unit: kg}
coordinates:
  xc: {kind: length}
  "COORD": {kind: angle, measured_from: horizontal, positive: counterclockwise}
  psi: {kind: angle, measured_from: parent_axis, positive: counterclockwise}
bodies:
  cart: {parent: ground, at: [xc, 0], angle: 0, mass: mass, inertia: inert, com: [0, 0]}
  "BODY": {parent: cart, at: [0, 0], angle: "COORD", mass: mass, inertia: inert, com: [len/2, 0], points: {"POINT": [len, 0]}}
  link: {parent: "BODY", at: "POINT", angle: COORD + psi, mass: mass, inertia: inert, com: [len/2, 0], points: {tip: [len, 0]}}
point_masses:
  "PMASS": {body: link, at: [len/2, 0], mass: "PARAM"}
actuators:
  "ACTUATOR": {between: [cart, "BODY"]}
springs:
  "SPRING": {between: ["BODY", link], torque: -PARAM*psi - 0.1*COORD_dot}
contacts:
  "CONTACT": {body: link, point: tip, kind: point, reactions: {tangential: "TANGENTIAL", normal: "NORMAL"}}
  sole: {body: cart, point: [0, 0], kind: flat, half_length: len, reactions: {tangential: F_s, normal: N_s, moment: "MOMENT"}}
phases:
  "PHASE": ["CONTACT"]
  both: ["CONTACT", sole]
variants:
  "VARIANT": {values: {mass: 3}}
"#;

/// The slots of [`SMALL`] and the name each has when another slot is tried.
const SMALL_SLOTS: &[(&str, &str)] = &[
    ("MODEL", "slots"),
    ("PARAM", "m_load"),
    ("COORD", "phi"),
    ("BODY", "arm"),
    ("POINT", "knee"),
    ("PMASS", "load"),
    ("ACTUATOR", "drive"),
    ("SPRING", "twist"),
    ("CONTACT", "end"),
    ("TANGENTIAL", "F_e"),
    ("NORMAL", "N_e"),
    ("MOMENT", "M_s"),
    ("PHASE", "held"),
    ("VARIANT", "heavy"),
];

/// Six links, enough for the bias to be the Newton–Euler sweep, whose steps are named after
/// bodies and point masses (`f_arm_x`).
fn sweep_template() -> String {
    let chain = exo_model_spec::chain::chain_model(6, exo_model_spec::chain::AngleStyle::Absolute);
    let chain = replace_word(&chain, "link3", "\"BODY\"");
    let chain = replace_word(&chain, "q3", "\"COORD\"");
    format!("{chain}point_masses:\n  \"PMASS\": {{body: \"BODY\", at: [0, 0], mass: m3}}\n")
}

const SWEEP_SLOTS: &[(&str, &str)] = &[("BODY", "arm"), ("COORD", "phi"), ("PMASS", "load")];

/// `text` with every `word` replaced that is not part of a longer name (but may have a
/// suffix: `COORD_dot` is the rate of `COORD`).
fn replace_word(text: &str, word: &str, with: &str) -> String {
    let letter = |c: Option<char>| c.is_some_and(|c| c.is_ascii_alphanumeric());
    let mut out = String::with_capacity(text.len());
    let mut rest = text;
    while let Some(at) = rest.find(word) {
        let (before, after) = (rest[..at].chars().last(), rest[at + word.len()..].chars().next());
        out.push_str(&rest[..at]);
        let whole = !letter(before) && before != Some('_') && !letter(after);
        out.push_str(if whole { with } else { word });
        rest = &rest[at + word.len()..];
    }
    out.push_str(rest);
    out
}

/// The template with `name` in `slot` and the other slots' own names.
fn with_name(template: &str, slots: &[(&str, &str)], slot: &str, name: &str) -> String {
    slots.iter().fold(template.to_string(), |text, (placeholder, default)| {
        replace_word(&text, placeholder, if *placeholder == slot { name } else { default })
    })
}

/// Every name tried: the keywords, the weak keywords and the module's own names.
fn names() -> BTreeSet<&'static str> {
    let mut names: BTreeSet<&str> = STRICT_KEYWORDS.into_iter().chain(RESERVED_KEYWORDS).collect();
    names.extend(WEAK_KEYWORDS);
    names.extend(OWN_NAMES);
    names.extend(FREE_FUNCTIONS.iter().map(|f| f.name()));
    names.extend(PHASE_FUNCTIONS.iter().map(|f| f.name()));
    names
}

/// The outcome of one name in one slot.
enum Outcome {
    Refused,
    Accepted,
}

/// Loads, emits and checks one model text; a problem is described in the error.
fn try_model(text: &str, slot: &str, name: &str) -> Result<Outcome, String> {
    let model = match exo_model_spec::load_str(text, "slots.yaml") {
        Ok(model) => model,
        Err(error) => return located(&error, text, name).map(|()| Outcome::Refused),
    };
    let source = exo_codegen::compile::rust_source(&model).map_err(|e| format!("emits: {e}"))?;
    let file = syn::parse_file(&source).map_err(|e| format!("parses: {e}"))?;
    check_identifiers(&file, None)?;
    if slot == "MODEL" {
        let index = exo_codegen::emit::models_index(&[&model], std::path::Path::new(""))
            .map_err(|e| format!("indexes: {e}"))?;
        let index = syn::parse_file(&index).map_err(|e| format!("the index parses: {e}"))?;
        check_identifiers(&index, Some(&file)).map_err(|e| format!("the index: {e}"))?;
    }
    let interpreted = Interpreted::new(&model).map_err(|e| format!("interprets: {e}"))?;
    evaluates(&interpreted)?;
    Ok(Outcome::Accepted)
}

/// A refusal must be of the name, at the name.
fn located(error: &LoadError, text: &str, name: &str) -> Result<(), String> {
    let at_name = error.diagnostics.iter().any(|d| {
        matches!(d.kind, ErrorKind::InvalidName | ErrorKind::DuplicateName)
            && text
                .get(d.span.offset..d.span.offset + d.span.len)
                .is_some_and(|spanned| spanned.trim_matches('"') == name)
    });
    if at_name { Ok(()) } else { Err(format!("refused, but not at the name: {error}")) }
}

/// Every function the model has, at a state, gives finite numbers.
fn evaluates(model: &Interpreted) -> Result<(), String> {
    let info = model.info();
    let n = info.coordinates.len();
    let q: Vec<f64> = (0..n).map(|i| 0.3 + 0.1 * i as f64).collect();
    let (qd, qdd) = (vec![0.2; n], vec![-0.1; n]);
    let mut functions: Vec<Function> = FREE_FUNCTIONS.to_vec();
    for (index, phase) in info.phases.iter().enumerate() {
        let closed_form = phase.closed_form.is_some();
        functions.extend(
            PHASE_FUNCTIONS
                .iter()
                .filter(|f| closed_form || !f.needs_closed_form())
                .map(|&f| Function::Phase(PhaseId::new(index), f)),
        );
    }
    for function in functions {
        let length = info.output_len(function).map_err(|e| e.to_string())?;
        let mut out = vec![0.0; length];
        model
            .evaluate_into(function, [&q, &qd, &qdd], &mut out)
            .map_err(|e| format!("{}: {e}", function.name()))?;
        if !out.iter().all(|value| value.is_finite()) {
            return Err(format!("{}: {out:?}", function.name()));
        }
    }
    Ok(())
}

/// The emitted file's identifiers keep to what Rust resolves as meant. `contents` stands for
/// the contents of modules that the file includes (the index's model modules).
fn check_identifiers(file: &syn::File, contents: Option<&syn::File>) -> Result<(), String> {
    let mut unshadowable: BTreeSet<String> =
        ["Some", "None", "Ok", "Err"].into_iter().map(String::from).collect();
    for item in file.items.iter().chain(contents.into_iter().flat_map(|c| &c.items)) {
        collect_unshadowable(item, &mut unshadowable);
    }
    let included = contents.map(|c| item_names(&c.items)).unwrap_or_default();
    let mut checker = Checker {
        unshadowable,
        included,
        scopes: Vec::new(),
        block_imports: Vec::new(),
        problems: Vec::new(),
    };
    checker.enter(&file.items);
    checker.visit_file(file);
    match checker.problems.first() {
        Some(problem) => Err(problem.clone()),
        None => Ok(()),
    }
}

/// Constants, statics and unit or tuple structs, at any depth: a `let` of their name would be
/// a pattern, not a binding.
fn collect_unshadowable(item: &syn::Item, names: &mut BTreeSet<String>) {
    match item {
        syn::Item::Const(c) => {
            names.insert(unraw(&c.ident));
        }
        syn::Item::Static(s) => {
            names.insert(unraw(&s.ident));
        }
        syn::Item::Struct(s) if !matches!(s.fields, syn::Fields::Named(_)) => {
            names.insert(unraw(&s.ident));
        }
        syn::Item::Mod(m) => {
            for inner in m.content.iter().flat_map(|(_, items)| items) {
                collect_unshadowable(inner, names);
            }
        }
        _ => {}
    }
}

/// The name of an item, if it has one (a `use` names what it imports).
fn item_name(item: &syn::Item) -> Option<String> {
    let ident = match item {
        syn::Item::Const(i) => &i.ident,
        syn::Item::Static(i) => &i.ident,
        syn::Item::Struct(i) => &i.ident,
        syn::Item::Enum(i) => &i.ident,
        syn::Item::Type(i) => &i.ident,
        syn::Item::Fn(i) => &i.sig.ident,
        syn::Item::Mod(i) => &i.ident,
        syn::Item::Trait(i) => &i.ident,
        syn::Item::Use(u) => return use_name(&u.tree),
        _ => return None,
    };
    Some(unraw(ident))
}

fn use_name(tree: &syn::UseTree) -> Option<String> {
    match tree {
        syn::UseTree::Path(path) => use_name(&path.tree),
        syn::UseTree::Name(name) => Some(unraw(&name.ident)),
        syn::UseTree::Rename(rename) => Some(unraw(&rename.rename)),
        syn::UseTree::Glob(_) | syn::UseTree::Group(_) => None,
    }
}

fn item_names(items: &[syn::Item]) -> Vec<String> {
    items.iter().filter_map(item_name).collect()
}

fn unraw(ident: &syn::Ident) -> String {
    let text = ident.to_string();
    text.strip_prefix("r#").map(String::from).unwrap_or(text)
}

/// One module's scope: its modules and what each holds.
struct Scope {
    modules: BTreeMap<String, Vec<String>>,
}

struct Checker {
    unshadowable: BTreeSet<String>,
    /// The items of a module whose contents are included rather than written.
    included: Vec<String>,
    scopes: Vec<Scope>,
    /// The names `use` items bring into the enclosing blocks.
    block_imports: Vec<Vec<String>>,
    problems: Vec<String>,
}

impl Checker {
    /// Enters the scope of a module with `items`: no submodule may share a name with another
    /// item or be a primitive type.
    fn enter(&mut self, items: &[syn::Item]) {
        let names = item_names(items);
        let mut modules = BTreeMap::new();
        for item in items {
            let syn::Item::Mod(module) = item else { continue };
            let name = unraw(&module.ident);
            if names.iter().filter(|other| **other == name).count() > 1 {
                self.problems.push(format!("module `{name}` shares its name with another item"));
            }
            let held = match &module.content {
                // `pub mod model { include!(…); }`
                Some((_, inner)) if inner.iter().all(|i| matches!(i, syn::Item::Macro(_))) => {
                    self.included.clone()
                }
                Some((_, inner)) => item_names(inner),
                None => self.included.clone(),
            };
            modules.insert(name, held);
        }
        self.scopes.push(Scope { modules });
    }

    fn module_named(&self, name: &str) -> Option<&Vec<String>> {
        self.scopes.last().and_then(|scope| scope.modules.get(name))
    }

    /// A function's own names (arguments and the `let`s of its body) are bound once each.
    fn bound_once(&mut self, function: &syn::ItemFn) {
        let mut bound: Vec<String> = Vec::new();
        for argument in &function.sig.inputs {
            if let syn::FnArg::Typed(typed) = argument {
                pattern_names(&typed.pat, &mut bound);
            }
        }
        let reads_params = bound.iter().any(|name| name == "p" || name == "_p");
        if !reads_params && function.sig.ident != "precompute" {
            // The change of coordinates reuses `row` per step; it names nothing from a model.
            return;
        }
        for statement in &function.block.stmts {
            if let syn::Stmt::Local(local) = statement {
                pattern_names(&local.pat, &mut bound);
            }
        }
        let unique: BTreeSet<&String> = bound.iter().collect();
        if unique.len() != bound.len() {
            let name = &function.sig.ident;
            self.problems.push(format!("`{name}` binds a name twice: {bound:?}"));
        }
    }
}

fn pattern_names(pattern: &syn::Pat, names: &mut Vec<String>) {
    match pattern {
        syn::Pat::Ident(ident) => names.push(unraw(&ident.ident)),
        syn::Pat::Slice(slice) => slice.elems.iter().for_each(|p| pattern_names(p, names)),
        syn::Pat::Tuple(tuple) => tuple.elems.iter().for_each(|p| pattern_names(p, names)),
        syn::Pat::Type(typed) => pattern_names(&typed.pat, names),
        _ => {}
    }
}

impl<'ast> Visit<'ast> for Checker {
    fn visit_ident(&mut self, ident: &'ast syn::Ident) {
        let text = ident.to_string();
        let keyword =
            STRICT_KEYWORDS.contains(&text.as_str()) || RESERVED_KEYWORDS.contains(&text.as_str());
        if keyword && !PATH_KEYWORDS.contains(&text.as_str()) {
            self.problems.push(format!("the keyword `{text}` is written as a plain identifier"));
        }
    }

    // `'static` holds the identifier `static`.
    fn visit_lifetime(&mut self, _: &'ast syn::Lifetime) {}

    fn visit_pat_ident(&mut self, pattern: &'ast syn::PatIdent) {
        let name = unraw(&pattern.ident);
        if self.unshadowable.contains(&name) {
            self.problems.push(format!("`{name}` is bound by a `let` but names an item"));
        }
        syn::visit::visit_pat_ident(self, pattern);
    }

    fn visit_item_fn(&mut self, function: &'ast syn::ItemFn) {
        self.bound_once(function);
        syn::visit::visit_item_fn(self, function);
    }

    fn visit_item_mod(&mut self, module: &'ast syn::ItemMod) {
        let Some((_, items)) = &module.content else {
            return syn::visit::visit_item_mod(self, module);
        };
        self.enter(items);
        let outer = std::mem::take(&mut self.block_imports);
        syn::visit::visit_item_mod(self, module);
        self.block_imports = outer;
        self.scopes.pop();
    }

    fn visit_block(&mut self, block: &'ast syn::Block) {
        let imports = block
            .stmts
            .iter()
            .filter_map(|statement| match statement {
                syn::Stmt::Item(item @ syn::Item::Use(_)) => item_name(item),
                _ => None,
            })
            .collect();
        self.block_imports.push(imports);
        syn::visit::visit_block(self, block);
        self.block_imports.pop();
    }

    fn visit_type_path(&mut self, path: &'ast syn::TypePath) {
        if let (None, [segment]) =
            (&path.qself, path.path.segments.iter().collect::<Vec<_>>().as_slice())
        {
            let name = unraw(&segment.ident);
            if self.module_named(&name).is_some() {
                self.problems.push(format!("the type `{name}` is hidden by a module"));
            }
        }
        syn::visit::visit_type_path(self, path);
    }

    fn visit_path(&mut self, path: &'ast syn::Path) {
        let segments: Vec<String> = path.segments.iter().map(|s| unraw(&s.ident)).collect();
        if path.leading_colon.is_none()
            && let [first, second, ..] = segments.as_slice()
            && let Some(held) = self.module_named(first)
        {
            // A path to one of the module's items means the module; any other path must
            // reach something else of that name, an import.
            let imported = self.block_imports.iter().flatten().any(|import| import == first);
            if imported && held.contains(second) {
                self.problems
                    .push(format!("`{first}::{second}` reaches an import, not the module"));
            } else if !imported && !held.contains(second) {
                self.problems
                    .push(format!("`{first}::{second}`: module `{first}` has no `{second}`"));
            }
        }
        syn::visit::visit_path(self, path);
    }
}

/// Every name in every slot of `template`: the refusals, and how many were accepted.
fn run(
    template: &str,
    slots: &[(&'static str, &'static str)],
) -> (Vec<(&'static str, &'static str)>, usize) {
    let cases: Vec<(&'static str, &'static str)> = names()
        .into_iter()
        .flat_map(|name| slots.iter().map(move |&(slot, _)| (name, slot)))
        .collect();
    let outcomes: Vec<_> = cases
        .par_iter()
        .map(|&(name, slot)| {
            (name, slot, try_model(&with_name(template, slots, slot, name), slot, name))
        })
        .collect();
    let (mut refused, mut accepted, mut failures) = (Vec::new(), 0, Vec::new());
    for (name, slot, outcome) in outcomes {
        match outcome {
            Ok(Outcome::Refused) => refused.push((name, slot)),
            Ok(Outcome::Accepted) => accepted += 1,
            Err(problem) => failures.push(format!("`{name}` as {slot}: {problem}")),
        }
    }
    assert!(failures.is_empty(), "{} failures:\n{}", failures.len(), failures.join("\n"));
    (refused, accepted)
}

/// Whether the loader may refuse `name` in `slot`: a word Rust cannot write, a module whose
/// name the generated code has for itself, or the rate or acceleration of a template's
/// coordinate, which the equations already call so.
fn refusable(name: &str, slot: &str) -> bool {
    let derivative = ["phi_dot", "phi_ddot", "psi_dot", "psi_ddot"].contains(&name);
    PATH_KEYWORDS.contains(&name) || ["MODEL", "PHASE"].contains(&slot) || derivative
}

#[test]
fn every_name_in_every_slot_is_refused_at_the_name_or_emits_and_evaluates() {
    let (mut refused, mut accepted) = run(SMALL, SMALL_SLOTS);
    let (sweep_refused, sweep_accepted) = run(&sweep_template(), SWEEP_SLOTS);
    refused.extend(sweep_refused);
    accepted += sweep_accepted;
    let slots = SMALL_SLOTS.len() + SWEEP_SLOTS.len();
    eprintln!(
        "{} names × {slots} slots: {} refused, {accepted} accepted",
        names().len(),
        refused.len()
    );
    let mut by_slot: BTreeMap<&str, Vec<&str>> = BTreeMap::new();
    for &(name, slot) in &refused {
        by_slot.entry(slot).or_default().push(name);
    }
    for (slot, names) in &by_slot {
        eprintln!("  refused as {slot}: {}", names.join(", "));
    }
    let needless: Vec<_> = refused.iter().filter(|(name, slot)| !refusable(name, slot)).collect();
    assert!(needless.is_empty(), "refused although the emitter can write them: {needless:?}");
    // Keywords are refused only where Rust cannot write them even raw, and then everywhere.
    for keyword in STRICT_KEYWORDS.into_iter().chain(RESERVED_KEYWORDS).chain(WEAK_KEYWORDS) {
        let refusals = refused.iter().filter(|(name, _)| *name == keyword).count();
        let expected = if PATH_KEYWORDS.contains(&keyword) { slots } else { 0 };
        assert_eq!(refusals, expected, "`{keyword}` is refused in {refusals} slots");
    }
    // The sweep template names its steps after the body and the point mass: the sweep is
    // what it is there for.
    let text = with_name(&sweep_template(), SWEEP_SLOTS, "", "");
    let model = exo_model_spec::load_str(&text, "sweep.yaml").expect("the sweep template loads");
    let source = exo_codegen::compile::rust_source(&model).expect("emits");
    assert!(source.contains("let f_arm_x") && source.contains("let f_load_x"), "{source}");
}
