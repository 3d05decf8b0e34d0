//! Every class of mistake in a model file has a fixture in `tests/models/fail/`: a valid model
//! (`tests/models/fixture_base.yaml`) with one mistake (or several, in `many_errors.yaml`).
//! Each fixture states in `# expect:` lines which error it must produce and where, located by
//! hand from the file's text; the full messages are pinned by snapshots.

use exo_model_spec::{FileError, LoadError, load_file};
use std::path::{Path, PathBuf};

fn fixtures() -> Vec<PathBuf> {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../tests/models/fail");
    exo_model_spec::load::model_files(&dir).expect("tests/models/fail exists")
}

/// `# expect: code at line:column` or `# expect: code near line` (the line or the next).
#[derive(Debug)]
struct Expectation {
    code: String,
    line: usize,
    column: Option<usize>,
}

fn expectations(text: &str) -> Vec<Expectation> {
    text.lines()
        .filter_map(|line| line.strip_prefix("# expect: "))
        .map(|rest| {
            let (code, place) = rest.split_once(' ').expect("`code at l:c` or `code near l`");
            if let Some(position) = place.strip_prefix("at ") {
                let (line, column) = position.split_once(':').expect("line:column");
                Expectation {
                    code: code.to_string(),
                    line: line.parse().expect("line number"),
                    column: Some(column.parse().expect("column number")),
                }
            } else {
                let line = place.strip_prefix("near ").expect("`at` or `near`");
                Expectation {
                    code: code.to_string(),
                    line: line.parse().expect("line"),
                    column: None,
                }
            }
        })
        .collect()
}

fn load_error(path: &Path) -> LoadError {
    match load_file(path) {
        Ok(_) => panic!("{} loaded, but it has a mistake", path.display()),
        Err(FileError::Invalid(error)) => error,
        Err(error) => panic!("{error}"),
    }
}

#[test]
fn the_fixture_base_model_is_valid() {
    let base = Path::new(env!("CARGO_MANIFEST_DIR")).join("../tests/models/fixture_base.yaml");
    let model = load_file(&base).unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(model.bodies.len(), 2);
}

#[test]
fn every_error_class_has_a_fixture() {
    let codes: Vec<String> = fixtures()
        .iter()
        .flat_map(|path| expectations(&std::fs::read_to_string(path).expect("readable fixture")))
        .map(|e| e.code)
        .collect();
    for code in [
        "yaml_syntax",
        "unknown_key",
        "missing_field",
        "wrong_type",
        "invalid_value",
        "duplicate_name",
        "unknown_parent",
        "unknown_body",
        "unknown_point",
        "unknown_symbol",
        "unknown_function",
        "symbol_not_allowed",
        "tree_cycle",
        "parameter_cycle",
        "non_positive",
        "negative_inertia",
        "unknown_contact",
        "unknown_phase",
        "expression_syntax",
        "not_a_number",
        "convention_mismatch",
        "unsupported_expression",
        "invalid_name",
    ] {
        assert!(codes.iter().any(|c| c == code), "no fixture expects `{code}`");
    }
}

#[test]
fn each_fixture_reports_its_mistakes_where_they_are() {
    for path in fixtures() {
        let text = std::fs::read_to_string(&path).expect("readable fixture");
        let expected = expectations(&text);
        assert!(!expected.is_empty(), "{} has no `# expect:` line", path.display());
        let error = load_error(&path);
        let found: Vec<(String, usize, usize)> = error
            .located()
            .iter()
            .map(|l| (l.diagnostic.kind.code().to_string(), l.line, l.column))
            .collect();
        for e in &expected {
            let hit = found.iter().any(|(code, line, column)| {
                code == &e.code
                    && match e.column {
                        Some(c) => *line == e.line && *column == c,
                        None => *line == e.line || *line == e.line + 1,
                    }
            });
            assert!(hit, "{}: expected {e:?}, found {found:?}", path.display());
        }
        // No cascade: a fixture reports its mistakes and nothing else.
        assert_eq!(found.len(), expected.len(), "{}: {found:?}", path.display());
        for l in error.located() {
            let hint = l.diagnostic.hint.as_deref().unwrap_or("");
            assert!(
                !hint.trim().is_empty(),
                "{}: `{}` has no hint",
                path.display(),
                l.diagnostic.message
            );
        }
    }
}

#[test]
fn fixture_messages_are_pinned() {
    insta::glob!("../../tests/models", "fail/*.yaml", |path| {
        let error = load_error(path);
        let relative =
            path.file_name().map(|n| n.to_string_lossy().to_string()).unwrap_or_default();
        let shown = LoadError { file: relative, ..error };
        insta::assert_snapshot!(shown.to_string());
    });
}
