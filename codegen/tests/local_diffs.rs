//! Reviewable diffs of the generated code. Edits a user makes to a model file every day (a
//! point mass at a new point, a centre of mass moved, a parameter added to a derived one)
//! change the emitted module where the edit is: the parameter types (new fields, the
//! definitions of the precomputed coefficients), the name lists, and the lines of new
//! points. The functions of the equations are left alone, because a coefficient's name says
//! where it is first read and its sign follows its value, neither how many terms it has.
//! Each edit's diff is pinned, so `cargo insta review` shows what a reviewer of such an edit
//! reads.

use std::collections::BTreeMap;
use std::fmt::Write as _;

use similar::{ChangeTag, TextDiff};

const PATH: &str = "model-spec/models/knee_ankle_orthosis.yaml";
const ORTHOSIS: &str = include_str!("../../model-spec/models/knee_ankle_orthosis.yaml");

/// Functions whose lines an edit that adds a point may extend (never rewrite).
const POINT_FUNCTIONS: [&str; 2] = ["point_positions", "point_velocities"];

/// Functions that an edit of the parameters rewrites by their nature, besides the
/// definitions: the quantities that must stay physical, and the derivatives with columns
/// d/dp, one per given parameter, whose entries are derivatives of the definitions' terms
/// (the module's, its absolute-angle twin's and each phase's, named by their last segment).
const PARAMETER_FUNCTIONS: [&str; 5] = [
    "physical_quantities",
    "inverse_dynamics_parameter_derivatives",
    "input_map_derivatives",
    "constraint_and_spring_derivatives",
    "closed_form_derivatives",
];

fn emitted(text: &str) -> String {
    let model = exo_model_spec::load_str(text, PATH).expect("loads");
    let derivation = exo_codegen::mechanics::derive(&model).expect("derives");
    exo_codegen::emit::emit_model(&model, &derivation, PATH, text).expect("emits")
}

/// The orthosis with each `(from, to)` replacement made once.
fn edited(replacements: &[(&str, &str)]) -> String {
    let mut text = ORTHOSIS.to_string();
    for (from, to) in replacements {
        assert_eq!(text.matches(from).count(), 1, "`{from}` occurs once in the model file");
        text = text.replacen(from, to, 1);
    }
    text
}

/// What a line of the module belongs to.
#[derive(Debug, Clone, PartialEq, Eq)]
struct Owner {
    /// `mass_matrix`, `stance::mixed_system`, `Precomputed`, `INFO`.
    name: String,
    is_function: bool,
}

/// The owner of every line of a pretty-printed module: the item it is in, with doc comments
/// and attributes counted to the item they precede; items of a `pub mod` are qualified.
fn owners(source: &str) -> Vec<Owner> {
    let mut owners = Vec::new();
    let mut current = Owner { name: "header".into(), is_function: false };
    let mut module: Option<String> = None;
    let mut pending = 0;
    for line in source.lines() {
        let depth = line.len() - line.trim_start().len();
        let text = line.trim_start();
        let item_depth = if module.is_some() { 4 } else { 0 };
        if depth == 0 && text.starts_with("pub mod ") {
            let name = text["pub mod ".len()..].trim_end_matches(" {").to_string();
            current = Owner { name: name.clone(), is_function: false };
            module = Some(name);
        } else if depth == 0 && text == "}" && module.is_some() {
            module = None;
        } else if depth == item_depth && (text.starts_with("///") || text.starts_with("#[")) {
            pending += 1;
            owners.push(current.clone());
            continue;
        } else if depth == item_depth
            && let Some(header) = item_header(text)
        {
            let name = match &module {
                Some(module) => format!("{module}::{}", header.name),
                None => header.name,
            };
            current = Owner { name, is_function: header.is_function };
            let start = owners.len() - pending;
            owners[start..].iter_mut().for_each(|owner| *owner = current.clone());
        }
        pending = 0;
        owners.push(current.clone());
    }
    owners
}

/// The item a line at item depth opens, if it opens one.
fn item_header(text: &str) -> Option<Owner> {
    let word_after = |prefix: &str| {
        text.strip_prefix(prefix).map(|rest| {
            rest.split(|c: char| !(c.is_alphanumeric() || c == '_'))
                .next()
                .unwrap_or("")
                .to_string()
        })
    };
    if let Some(name) = word_after("pub fn ").or_else(|| word_after("fn ")) {
        return Some(Owner { name, is_function: true });
    }
    for prefix in ["pub struct ", "pub enum ", "pub const ", "pub type ", "pub static "] {
        if let Some(name) = word_after(prefix) {
            return Some(Owner { name, is_function: false });
        }
    }
    text.starts_with("impl")
        .then(|| Owner { name: text.trim_end_matches(" {").to_string(), is_function: false })
}

/// Asserts that the edit left every function of the equations alone and only extended the
/// point functions, and returns the report that is pinned: the lines changed per item and
/// the diff.
fn local_diff(description: &str, replacements: &[(&str, &str)]) -> String {
    let before = emitted(ORTHOSIS);
    let after = emitted(&edited(replacements));
    let (old_owners, new_owners) = (owners(&before), owners(&after));
    let diff = TextDiff::from_lines(&before, &after);
    let mut per_item: BTreeMap<String, (usize, usize)> = BTreeMap::new();
    let mut rewritten = Vec::new();
    for change in diff.iter_all_changes() {
        let owner = match (change.tag(), change.old_index(), change.new_index()) {
            (ChangeTag::Delete, Some(index), _) => &old_owners[index],
            (ChangeTag::Insert, _, Some(index)) => &new_owners[index],
            _ => continue,
        };
        let counts = per_item.entry(owner.name.clone()).or_default();
        if change.tag() == ChangeTag::Delete {
            counts.0 += 1
        } else {
            counts.1 += 1
        }
        // A function's body is its `*_into` version; the one of its name returns the arrays.
        let function = owner.name.strip_suffix("_into").unwrap_or(&owner.name);
        // An extended point function changes only the size of its output array (in the
        // signatures and the returned array's zeros) and adds lines.
        let line = change.value().trim_start();
        let sizes_the_output =
            line.starts_with("out: &mut [") || line.starts_with("let mut out = [");
        let extends_points = POINT_FUNCTIONS.contains(&function)
            && (change.tag() == ChangeTag::Insert || line.contains("pub fn ") || sizes_the_output);
        let last_segment = function.rsplit("::").next().unwrap_or_default();
        let of_parameters = PARAMETER_FUNCTIONS.contains(&last_segment);
        if owner.is_function && !extends_points && !of_parameters {
            rewritten.push(format!(
                "{} {}: {}",
                change.tag(),
                owner.name,
                change.value().trim_end()
            ));
        }
    }
    assert!(
        rewritten.is_empty(),
        "{description}: the edit rewrote lines of the equations' functions:\n{}",
        rewritten.join("\n")
    );
    let functions: Vec<&str> = {
        let mut names: Vec<&str> =
            new_owners.iter().filter(|o| o.is_function).map(|o| o.name.as_str()).collect();
        names.dedup();
        names
    };
    let mut report = format!("{description}\n\nlines removed / added, by item:\n");
    for (item, (removed, added)) in &per_item {
        let _ = writeln!(report, "  {item}: -{removed} +{added}");
    }
    let _ = writeln!(
        report,
        "every other item unchanged: {} of the module's {} functions\n",
        functions.iter().filter(|name| !per_item.contains_key(**name)).count(),
        functions.len()
    );
    let _ = write!(report, "{}", diff.unified_diff().context_radius(1).header("before", "after"));
    report
}

#[test]
fn a_point_mass_at_a_new_point_changes_definitions_and_adds_the_points_lines() {
    let report = local_diff(
        "a 4 kg point mass at a new point of the trunk",
        &[
            (
                "  f: {value: 0.6, unit: \"1\", doc: friction coefficient sole-floor}\n",
                "  f: {value: 0.6, unit: \"1\", doc: friction coefficient sole-floor}\n  \
                 m_pack: {value: 4, unit: kg, doc: backpack}\n  \
                 pack_height: {value: 0.25, unit: m, doc: backpack above the hip}\n",
            ),
            (
                "    com: [trunk_com, 0]\n",
                "    com: [trunk_com, 0]\n    points: {pack: [pack_height, 0]}\n",
            ),
            (
                "  battery: {body: thigh, at: battery, mass: m_battery}\n",
                "  battery: {body: thigh, at: battery, mass: m_battery}\n  \
                 pack: {body: trunk, at: pack, mass: m_pack}\n",
            ),
        ],
    );
    insta::assert_snapshot!(report);
}

#[test]
fn a_moved_centre_of_mass_changes_only_definitions() {
    let report = local_diff(
        "the shank's centre of mass moved along the shank, from 1/2 to 0.45 of its length",
        &[("    com: [shank_length/2, 0]\n", "    com: [0.45*shank_length, 0]\n")],
    );
    insta::assert_snapshot!(report);
}

#[test]
fn a_new_parameter_in_a_derived_one_changes_only_definitions() {
    let report = local_diff(
        "a new parameter, the thigh cuff's inertia, added to the thigh's",
        &[(
            "  I_thigh: {derived: m_thigh*thigh_length^2/12, unit: kg*m^2, doc: uniform thigh}\n",
            "  I_thigh: {derived: m_thigh*thigh_length^2/12 + I_cuff, unit: kg*m^2, doc: uniform thigh and its cuff}\n  \
             I_cuff: {value: 0.01, unit: kg*m^2, doc: thigh cuff}\n",
        )],
    );
    insta::assert_snapshot!(report);
}

/// The owner of a line is what the report and the assertion rest on: pinned on a small
/// module with a submodule, doc comments and an impl.
#[test]
fn lines_are_owned_by_their_items() {
    let source = "/// doc\npub fn a() {\n    1\n}\npub mod m {\n    /// doc\n    pub fn b() {}\n}\nimpl X for Y {\n    fn c() {}\n}\n";
    let names: Vec<String> = owners(source).into_iter().map(|owner| owner.name).collect();
    assert_eq!(
        names,
        [
            "a",
            "a",
            "a",
            "a",
            "m",
            "m::b",
            "m::b",
            "m::b",
            "impl X for Y",
            "impl X for Y",
            "impl X for Y"
        ]
    );
}
