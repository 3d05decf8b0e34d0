//! A wrong type in the papers' input files is an error with its place, never a different
//! reading. Every scalar (key or value) of paper B's tables and cases files and of paper A's
//! scenario is replaced in turn by a number, a boolean, `null`, a list and a mapping
//! (`model-spec/tests/support/mutations.rs`), and each mutated file must either
//!
//! - read to the same value (compared by its `Debug` text, which holds every field); or,
//! - for a number written where a string was, read as the string spelling the number would
//!   (a constant such as a scenario's `rate: 0.5` is the expression it spells); or
//! - be refused with an error one of whose places is at or inside the replacement, or at the
//!   key the replaced value is written under (where serde-saphyr places an error that a
//!   field's own `Deserialize` raises, such as `exo_model_spec::input::YamlString`'s).
//!
//! The scenario is read against the compiled paper A model, as `exo feasibility` reads it.

#[path = "../../model-spec/tests/support/mutations.rs"]
mod mutations;

use exo_interface::Model;
use exo_model_spec::LoadError;
use exo_model_spec::input::InputFile;
use exo_model_spec::scenario::Scenario;
use exo_papers::paper_a::SCENARIO;
use exo_papers::paper_b::cases::{CASES, Cases};
use exo_papers::paper_b::tables::{TABLES, Tables};
use mutations::{Mutation, Place, YamlType, mutations, tally};
use std::fmt::Debug;

/// What a mutation did to the file, as an index into the counts.
const SAME: usize = 0;
const READ_AS_ITS_TEXT: usize = 1;
const REFUSED: usize = 2;

fn outcome<T: Debug>(
    mutation: &Mutation,
    original: &str,
    file: &str,
    read: &impl Fn(&str) -> Result<T, LoadError>,
) -> usize {
    let label = &mutation.label;
    match read(&mutation.text) {
        Ok(value) if format!("{value:?}") == original => SAME,
        Ok(value)
            if mutation.original == YamlType::String
                && mutation.replacement == YamlType::Number
                && read(&mutation.as_string("\"7\""))
                    .is_ok_and(|spelled| format!("{spelled:?}") == format!("{value:?}")) =>
        {
            READ_AS_ITS_TEXT
        }
        Ok(_) => panic!("{file}: {label} is accepted and read differently"),
        Err(error)
            if error
                .diagnostics
                .iter()
                .any(|d| mutation.is_at(d.span, Place::ReplacementOrItsKey)) =>
        {
            REFUSED
        }
        Err(error) => panic!("{file}: {label} is refused, but not at it: {error}"),
    }
}

/// Mutates the file `(file, text)`, reads each mutation with `read` and prints the counts.
fn check<T: Debug>((file, text): (&str, &str), read: impl Fn(&str) -> Result<T, LoadError> + Sync) {
    let original = format!("{:?}", read(text).expect("the file as shipped reads"));
    let mutations = mutations(text);
    let [same, spelled, refused]: [usize; 3] =
        tally(&mutations, |mutation| outcome(mutation, &original, file, &read));
    eprintln!(
        "{file}: {} mutations, accepted {}: {same} as the same value, {spelled} as a number's \
         text; refused at the mutation {refused}",
        mutations.len(),
        same + spelled
    );
    assert!(refused > 0, "{file}: nothing was refused");
}

#[test]
fn every_wrong_type_in_paper_b_tables_is_refused_where_it_is_written() {
    // The file the tables (and the cases and the scenario) keep for later errors is their
    // text, not a value read from it.
    check(TABLES, |text| {
        Tables::parse(text, TABLES.0).map(|tables| Tables { input: InputFile::default(), ..tables })
    });
}

#[test]
fn every_wrong_type_in_paper_b_cases_is_refused_where_it_is_written() {
    check(CASES, |text| {
        Cases::parse(text, CASES.0).map(|cases| Cases { input: InputFile::default(), ..cases })
    });
}

#[test]
fn every_wrong_type_in_paper_a_scenario_is_refused_where_it_is_written() {
    let model = exo_generated::garcia2023_exoskeleton::Model::default();
    let info = model.info();
    check(SCENARIO, |text| {
        exo_model_spec::scenario::read(info, text, SCENARIO.0)
            .map(|scenario| Scenario { input: InputFile::default(), ..scenario })
    });
}
