//! Every derived quantity of both papers' models (and of the orthosis, four-bar and cuffed models), pinned: a change to a model file or to the
//! derivation shows up as a reviewed diff of these listings (`cargo insta review`).

use exo_codegen::mechanics::derive;
use exo_codegen::mechanics::print::{Format, listing};
use std::path::Path;

fn listing_of(name: &str, format: Format) -> String {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../model-spec/models").join(name);
    let model = exo_model_spec::load_file(&path).expect("model loads");
    listing(&derive(&model).expect("model derives"), format).expect("listed")
}

#[test]
fn paper_a_equations_text() {
    insta::assert_snapshot!(listing_of("garcia2023_exoskeleton.yaml", Format::Text));
}

#[test]
fn paper_a_equations_latex() {
    insta::assert_snapshot!(listing_of("garcia2023_exoskeleton.yaml", Format::Latex));
}

#[test]
fn paper_b_equations_text() {
    insta::assert_snapshot!(listing_of("lavrovsky2014_biped.yaml", Format::Text));
}

#[test]
fn paper_b_equations_latex() {
    insta::assert_snapshot!(listing_of("lavrovsky2014_biped.yaml", Format::Latex));
}

#[test]
fn orthosis_equations_text() {
    insta::assert_snapshot!(listing_of("knee_ankle_orthosis.yaml", Format::Text));
}

#[test]
fn four_bar_knee_orthosis_equations_text() {
    // The loop's two constraints and reactions R_x, R_y in the stance phase, after the foot's.
    insta::assert_snapshot!(listing_of("four_bar_knee_orthosis.yaml", Format::Text));
}

#[test]
fn cuffed_exoskeleton_equations_text() {
    // The cuffs' forces and their generalized forces in the stance phase's equations.
    insta::assert_snapshot!(listing_of("cuffed_exoskeleton.yaml", Format::Text));
}
