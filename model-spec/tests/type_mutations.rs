//! A wrong type anywhere in a model file is a located error, never a different model. Every
//! scalar (key or value) of every model in `model-spec/models/` and of the fixtures' base
//! model (which has empty sections) is replaced in turn by a number, a boolean, `null`, a list
//! and a mapping (`support/mutations.rs`), and each mutated file must either
//!
//! - load to the same model, equal field by field except for positions in the file; or,
//! - for a number written where a string was, load to the model that the string spelling the
//!   number gives: a number is an expression (`mass: 7` is `mass: "7"`), and nothing else;
//! - for a list written where a point's name was (`at: knee`, `point: foot`), load to the
//!   same model with that one location at the position the list gives: a location is a named
//!   point or `[x, y]`; or
//! - be refused with a diagnostic at or inside the replacement.

#[path = "support/mutations.rs"]
mod mutations;

use exo_model_spec::model::Vector;
use exo_model_spec::{Model, load_str};
use mutations::{Mutation, Place, YamlType, mutations, tally};
use std::path::{Path, PathBuf};

/// What a mutation did to the file.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Outcome {
    /// It loads to the same model.
    Same,
    /// A number where a string was: it loads as the string spelling the number would.
    ReadAsItsText,
    /// A list where a point's name was: it loads with the position the list gives there.
    ReadAsAPosition,
    Refused,
}

/// The model as its users see it: everything but positions in the file and the file's text,
/// which a mutation changes by construction.
fn comparable(model: &Model) -> String {
    let mut model = model.clone();
    model.source.text.clear();
    without_spans(&format!("{model:?}"))
}

/// A `Debug` text with every `Span { offset: …, len: … }` written as `Span`.
fn without_spans(debug: &str) -> String {
    let mut kept = String::with_capacity(debug.len());
    let mut rest = debug;
    while let Some(at) = rest.find("Span { offset: ") {
        kept.push_str(&rest[..at + "Span".len()]);
        let close = rest[at..].find('}').expect("a span's Debug text is closed");
        rest = &rest[at + close + 1..];
    }
    kept.push_str(rest);
    kept
}

/// `original` with the one location (a body's `at`, a point mass's `at`, a contact's
/// `point`) that `mutated` reads from inside the mutation taken from `mutated`; `None` if
/// there is not exactly one.
fn with_mutated_location(original: &Model, mutated: &Model, mutation: &Mutation) -> Option<Model> {
    let inside =
        |vector: &Vector| vector.iter().all(|e| mutation.is_at(e.span, Place::Replacement));
    let mut expected = original.clone();
    let mut taken = 0;
    for (body, from) in expected.bodies.iter_mut().zip(&mutated.bodies) {
        if inside(&from.joint) {
            (body.joint, body.joint_point) = (from.joint.clone(), from.joint_point.clone());
            taken += 1;
        }
    }
    for (mass, from) in expected.point_masses.iter_mut().zip(&mutated.point_masses) {
        if inside(&from.position) {
            mass.position = from.position.clone();
            taken += 1;
        }
    }
    for (contact, from) in expected.contacts.iter_mut().zip(&mutated.contacts) {
        if inside(&from.point) {
            (contact.point, contact.point_name) = (from.point.clone(), from.point_name.clone());
            taken += 1;
        }
    }
    // A force element's or a loop's two points, each read as a name or as a position.
    let at_of = |e: &Model| -> Vec<[Vector; 2]> {
        e.forces.iter().map(|f| f.at.clone()).chain(e.loops.iter().map(|l| l.at.clone())).collect()
    };
    let mutated_pairs = at_of(mutated);
    let forces = expected.forces.len();
    for (k, from) in mutated_pairs.iter().enumerate() {
        for (side, point) in from.iter().enumerate() {
            if inside(point) {
                match k.checked_sub(forces) {
                    None => expected.forces[k].at[side] = point.clone(),
                    Some(l) => expected.loops[l].at[side] = point.clone(),
                }
                taken += 1;
            }
        }
    }
    (taken == 1).then_some(expected)
}

/// The file as loaded: its model and that model's [`comparable`] text.
struct Original {
    model: Model,
    comparable: String,
}

fn outcome(mutation: &Mutation, original: &Original, path: &str) -> Outcome {
    let label = &mutation.label;
    match load_str(&mutation.text, path) {
        Ok(model) if comparable(&model) == original.comparable => Outcome::Same,
        Ok(model)
            if mutation.original == YamlType::String
                && mutation.replacement == YamlType::List
                && with_mutated_location(&original.model, &model, mutation)
                    .is_some_and(|expected| comparable(&expected) == comparable(&model)) =>
        {
            Outcome::ReadAsAPosition
        }
        Ok(model)
            if mutation.original == YamlType::String
                && mutation.replacement == YamlType::Number
                && load_str(&mutation.as_string("\"7\""), path)
                    .is_ok_and(|spelled| comparable(&spelled) == comparable(&model)) =>
        {
            Outcome::ReadAsItsText
        }
        Ok(_) => panic!("{path}: {label} is accepted and changes the model"),
        Err(error)
            if error.diagnostics.iter().any(|d| mutation.is_at(d.span, Place::Replacement)) =>
        {
            Outcome::Refused
        }
        Err(error) => {
            let messages: Vec<&str> =
                error.diagnostics.iter().map(|d| d.message.as_str()).collect();
            panic!("{path}: {label} is refused, but with no error at it: {messages:#?}")
        }
    }
}

fn model_files() -> Vec<PathBuf> {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let mut files =
        exo_model_spec::load::model_files(&root.join("models")).expect("model-spec/models exists");
    files.push(root.join("../tests/models/fixture_base.yaml"));
    files
}

#[test]
fn every_wrong_type_in_a_model_file_is_refused_where_it_is_written() {
    let mut totals = [0usize; 4];
    for path in model_files() {
        let text = std::fs::read_to_string(&path).expect("readable model file");
        let name = path.display().to_string();
        let model = load_str(&text, &name).expect("the model file loads");
        let original = Original { comparable: comparable(&model), model };
        let mutations = mutations(&text);
        let counts: [usize; 4] =
            tally(&mutations, |mutation| outcome(mutation, &original, &name) as usize);
        eprintln!("{name}: {} mutations, {}", mutations.len(), describe(counts));
        assert!(counts[Outcome::Refused as usize] > 0, "{name}: nothing was refused");
        totals.iter_mut().zip(counts).for_each(|(total, count)| *total += count);
    }
    eprintln!("model files: {} mutations, {}", totals.iter().sum::<usize>(), describe(totals));
}

fn describe([same, text, position, refused]: [usize; 4]) -> String {
    format!(
        "accepted {}: {same} as the same model, {text} as a number's text, {position} as a \
         position; refused at the mutation {refused}",
        same + text + position
    )
}
