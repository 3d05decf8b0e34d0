//! The emitted source itself: the files the build wrote for every model file are exactly
//! what the emitter gives for them now, they start with the generated-from
//! line, and they keep the promises about their shape: one trig call per angle coordinate
//! at most, no allocation or panicking calls.

#[path = "support/model_files.rs"]
mod model_files;

use exo_codegen::emit::{emit_model, operation_counts};
use exo_codegen::mechanics::derive;
use exo_model_spec::load_file;
use exo_model_spec::model::CoordinateKind;
use model_files::model_files;
use std::path::Path;

/// Every model file of `model-spec/models/` (sorted by file name, as the build takes them),
/// with what the build wrote for it.
fn built() -> Vec<(String, exo_model_spec::Model, String)> {
    model_files("../model-spec/models")
        .into_iter()
        .map(|path| {
            let model = load_file(&path).expect("the model loads");
            let output = Path::new(env!("OUT_DIR")).join(format!("{}.rs", model.name));
            let source = std::fs::read_to_string(&output).expect("the build's output");
            let file = path.file_name().expect("a file name").to_string_lossy().into_owned();
            (file, model, source)
        })
        .collect()
}

#[test]
fn the_build_output_is_what_the_emitter_gives() {
    for (file, model, built) in built() {
        let derivation = derive(&model).expect("the model derives");
        let relative = format!("model-spec/models/{file}");
        let source = emit_model(&model, &derivation, &relative, &model.source.text)
            .expect("the model emits");
        assert_eq!(source, built, "{file}: the build wrote something else");
    }
}

#[test]
fn files_start_with_the_generated_from_line() {
    for (file, _, built) in built() {
        let first_line = built.lines().next().unwrap_or_default();
        let prefix = format!("// Generated from model-spec/models/{file} (sha256 ");
        assert!(first_line.starts_with(&prefix), "{first_line}");
        assert!(first_line.ends_with(") by codegen; do not edit."), "{first_line}");
        let hex = &first_line[prefix.len()..prefix.len() + 64];
        assert!(hex.bytes().all(|b| b.is_ascii_hexdigit() && !b.is_ascii_uppercase()), "{hex}");
    }
}

#[test]
fn at_most_one_trig_call_per_angle_coordinate_and_nothing_that_allocates_or_panics() {
    for (file, model, built) in built() {
        let derivation = derive(&model).expect("the model derives");
        let angles =
            model.coordinates.iter().filter(|c| matches!(c.kind, CoordinateKind::Angle(_))).count();
        for (function, counts) in operation_counts(&model, &derivation).expect("counts") {
            assert!(counts.sin_cos_calls <= angles, "{file}: {function} makes {counts:?}");
        }
        // The functions allocate nothing, and the model's description for the interface, at
        // the end of the module, is static data: it allocates nothing either.
        let (functions, interface) =
            built.split_once("/// What this model is made of").expect("the interface");
        for word in ["unwrap", "expect(", "panic!", "Vec", "Box", "dyn ", "unsafe", "vec!"] {
            assert!(!functions.contains(word), "{file} contains {word}");
        }
        assert!(!functions.contains("to_string()"), "{file}");
        // The interface's one `unsafe`: the batch's call of its code compiled for AVX2 or for
        // AVX-512, behind the checks that the processor has them.
        let words: Vec<&str> = interface.split_whitespace().collect();
        let guarded = "unsafe { if wide.has_thirty_two_registers() {";
        let interface = words.join(" ").replacen(guarded, "", 1);
        let interface = interface.replacen("#[allow(unused_unsafe)]", "", 1);
        for word in ["unwrap", "expect(", "panic!", "unsafe", "Vec", "vec!", "to_string", "Owned"] {
            assert!(!interface.contains(word), "{file}'s interface contains {word}");
        }
    }
}
