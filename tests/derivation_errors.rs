//! Model expressions that load but that the exact derivation cannot represent are reported
//! at their place in the file, never a panic or an approximation.

use model_spec::{LoadError, load_str};

const BASE: &str = include_str!("models/fixture_base.yaml");

/// Derives the base model with one substitution; returns (code, line, column) of the error.
fn derive_error(old: &str, new: &str) -> (String, usize, usize) {
    assert!(BASE.contains(old), "the base model contains `{old}`");
    let text = BASE.replacen(old, new, 1);
    let model = load_str(&text, "mutated.yaml").unwrap_or_else(|e| panic!("loads: {e}"));
    let diagnostic = codegen::mechanics::derive(&model).expect_err("the derivation refuses it");
    let error =
        LoadError { file: "mutated.yaml".into(), source: text, diagnostics: vec![diagnostic] };
    let located = &error.located()[0];
    (located.diagnostic.kind.code().to_string(), located.line, located.column)
}

#[test]
fn a_constant_angle_offset_that_is_not_a_multiple_of_pi_is_refused_where_it_is() {
    // Line 21 of fixture_base.yaml is `    angle: theta1`; the offending constant starts at column 21.
    let (code, line, column) = derive_error("    angle: theta1", "    angle: theta1 + 0.1");
    assert_eq!((code.as_str(), line, column), ("unsupported_expression", 21, 21));
}

#[test]
fn a_square_root_in_the_geometry_is_refused_with_a_hint() {
    let text = BASE.replacen("    com: [l/2, 0]", "    com: [sqrt(l), 0]", 1);
    let model = load_str(&text, "mutated.yaml").expect("loads");
    let diagnostic = codegen::mechanics::derive(&model).expect_err("refused");
    assert!(diagnostic.message.contains("sqrt"), "{}", diagnostic.message);
    assert!(diagnostic.hint.as_deref().is_some_and(|h| h.contains("derived parameter")));
}

#[test]
fn a_fractional_power_in_the_geometry_is_refused() {
    // Line 24 is the thigh's `    com: [l/2, 0]`; `l^0.5` starts at column 11.
    let (code, line, column) = derive_error("    com: [l/2, 0]", "    com: [l^0.5, 0]");
    assert_eq!((code.as_str(), line, column), ("unsupported_expression", 24, 11));
}
