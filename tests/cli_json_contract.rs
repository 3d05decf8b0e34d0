//! The JSON contract of every refusal: with `--json`, whatever the command and whatever went
//! wrong, standard output is one object `{"file", "errors"}` whose every error has exactly
//! the keys `code`, `message`, `line`, `column`, `hint` and `flag` (`null` where one does
//! not apply), and the exit code is 2 for a flag's value and 1 for anything else. One case
//! per class of refusal and command that can meet it; the codes the cases meet must be every
//! code of the README's table and every model-file code of a fixture.

mod support;

use serde_json::Value;
use std::collections::BTreeSet;
use support::cli::{Scratch, exo};

const BIPED: &str = "model-spec/models/lavrovsky2014_biped.yaml";
const EXOSKELETON: &str = "model-spec/models/garcia2023_exoskeleton.yaml";
const BROKEN: &str = "tests/models/fail/unknown_key.yaml";
const TABLES: &str = include_str!("../model-spec/scenarios/lavrovsky2014_tables.yaml");
const CASES: &str = include_str!("../model-spec/scenarios/lavrovsky2014_full_step.yaml");
const SCENARIO: &str = include_str!("../model-spec/scenarios/garcia2023_figs2_3.yaml");
const README: &str = include_str!("../README.md");

/// The keys of every error, sorted.
const ERROR_KEYS: [&str; 6] = ["code", "column", "flag", "hint", "line", "message"];

/// Checks one refusal's output against the contract and returns its errors' codes.
fn refusal_codes(args: &[&str]) -> Vec<String> {
    let output = exo(args);
    let stdout = String::from_utf8_lossy(&output.stdout);
    let value: Value = serde_json::from_str(&stdout).unwrap_or_else(|e| {
        panic!("{args:?}: standard output is not one JSON object ({e}): {stdout}")
    });
    let object = value.as_object().unwrap_or_else(|| panic!("{args:?}: not an object: {value}"));
    let keys: Vec<&str> = object.keys().map(String::as_str).collect();
    assert_eq!(keys, ["errors", "file"], "{args:?}: {value}");
    assert!(value["file"].is_string() || value["file"].is_null(), "{args:?}: {value}");
    let errors = value["errors"].as_array().unwrap_or_else(|| panic!("{args:?}: {value}"));
    assert!(!errors.is_empty(), "{args:?}: no errors in {value}");
    let mut codes = Vec::new();
    for error in errors {
        let keys: Vec<&str> =
            error.as_object().expect("an object").keys().map(String::as_str).collect();
        assert_eq!(keys, ERROR_KEYS, "{args:?}: {error}");
        let code = error["code"].as_str().unwrap_or_else(|| panic!("{args:?}: {error}"));
        let message = error["message"].as_str().unwrap_or_else(|| panic!("{args:?}: {error}"));
        assert!(!message.is_empty(), "{args:?}: an empty message");
        assert_eq!(error["line"].is_u64(), error["column"].is_u64(), "{args:?}: {error}");
        for key in ["line", "column"] {
            assert!(error[key].is_u64() || error[key].is_null(), "{args:?}: {error}");
        }
        for key in ["hint", "flag"] {
            assert!(error[key].is_string() || error[key].is_null(), "{args:?}: {error}");
        }
        codes.push(code.to_string());
    }
    let expected_exit = if codes.iter().any(|code| code == "flag") { 2 } else { 1 };
    assert_eq!(output.status.code(), Some(expected_exit), "{args:?}: {value}");
    let stderr = String::from_utf8_lossy(&output.stderr);
    assert!(!stderr.contains("panicked"), "{args:?}: {stderr}");
    codes
}

/// The CLI's codes, as the README's table of error codes lists them (its first row is the
/// model file's codes, met by the fixtures).
fn readme_codes() -> BTreeSet<String> {
    README
        .lines()
        .skip_while(|line| *line != "| code | meaning |")
        .skip(3)
        .take_while(|line| line.starts_with('|'))
        .filter_map(|line| line.strip_prefix("| `")?.split_once("` | "))
        .map(|(code, _)| code.to_string())
        .collect()
}

#[test]
fn every_refusal_keeps_the_json_contract() {
    let scratch = Scratch::new("json-contract");
    let write = |name: &str, text: &str| {
        let path = scratch.0.join(name);
        std::fs::write(&path, text).expect("write");
        path.to_str().expect("a path").to_string()
    };
    let nan_tables =
        write("nan_tables.yaml", &TABLES.replacen("rho_cm: 0.0015", "rho_cm: .nan", 1));
    let unreachable_tables =
        write("unreachable_tables.yaml", &TABLES.replacen("h_cm: 85,", "h_cm: 500,", 1));
    let bad_cases = write("bad_cases.yaml", &CASES.replacen("load_kg: 100", "load_kg: -100", 1));
    let bad_scenario = write("bad_scenario.yaml", &format!("{SCENARIO}\nunknown_key: 1\n"));
    let missing = scratch.0.join("missing.yaml");
    let missing = missing.to_str().expect("a path");
    let blocked = write("a_file", "");
    let under_a_file = format!("{blocked}/out");
    let cases: Vec<(&str, Vec<&str>, &str)> = vec![
        // A command line that does not parse, and a value a flag's parser refuses.
        ("unknown flag", vec!["walk", BIPED, "--nonsense"], "flag"),
        ("negative height", vec!["walk", BIPED, "--h", "-1"], "flag"),
        ("unknown backend", vec!["eval", EXOSKELETON, "--backend", "nope"], "flag"),
        ("missing argument", vec!["check"], "flag"),
        // A name the model lacks, a value out of range.
        ("unknown coordinate", vec!["eval", EXOSKELETON, "--q", "phi9=1"], "flag"),
        ("unknown parameter", vec!["check", BIPED, "--params", "m_lod=1"], "flag"),
        ("unknown phase", vec!["eval", BIPED, "--phase", "flying"], "flag"),
        ("bad grid", vec!["sweep", EXOSKELETON, "--rates", "3:1:0"], "flag"),
        // A model file's errors, through every command that reads one.
        ("model file: check", vec!["check", BROKEN], "unknown_key"),
        ("model file: draw", vec!["draw", BROKEN], "unknown_key"),
        ("model file: derive", vec!["derive", BROKEN], "unknown_key"),
        ("model file: eval", vec!["eval", BROKEN], "unknown_key"),
        ("model file: walk", vec!["walk", BROKEN], "unknown_key"),
        ("model file: step", vec!["step", BROKEN], "unknown_key"),
        ("model file: tune", vec!["tune", BROKEN], "unknown_key"),
        ("model file: sweep", vec!["sweep", BROKEN], "unknown_key"),
        ("model file: feasibility", vec!["feasibility", BROKEN], "unknown_key"),
        ("model file: sensitivity", vec!["sensitivity", BROKEN], "unknown_key"),
        // Another input file's errors, and a row of one that cannot be run.
        ("tables file", vec!["tune", BIPED, "--tables", &nan_tables], "not_a_number"),
        ("cases file", vec!["step", BIPED, "--cases", &bad_cases], "non_positive"),
        (
            "scenario file",
            vec!["feasibility", EXOSKELETON, "--scenario", &bad_scenario],
            "unknown_key",
        ),
        ("sweep scenario", vec!["sweep", EXOSKELETON, "--scenario", &bad_scenario], "unknown_key"),
        ("unreachable row", vec!["tune", BIPED, "--tables", &unreachable_tables], "input"),
        // Work past a limit.
        ("input size", vec!["check", BIPED, "--max-input-bytes", "100"], "limit"),
        ("rows", vec!["tune", BIPED, "--max-rows", "3"], "limit"),
        ("cases", vec!["step", BIPED, "--max-cases", "2"], "limit"),
        ("instants", vec!["feasibility", EXOSKELETON, "--max-instants", "10"], "limit"),
        ("sensitivity instants", vec!["sensitivity", EXOSKELETON, "--max-instants", "10"], "limit"),
        ("unknown --params", vec!["sensitivity", EXOSKELETON, "--params", "mass=1"], "flag"),
        ("torques without a phase", vec!["eval", EXOSKELETON, "--torques", "M1=1"], "flag"),
        ("terms", vec!["derive", BIPED, "--max-terms", "10"], "limit"),
        // A result that would not be finite.
        (
            "overflowing rate",
            vec!["eval", EXOSKELETON, "--phase", "stance", "--qd", "phi1=1e200"],
            "non_finite",
        ),
        // What the model cannot do (a model with no compiled code cannot take
        // `--backend compiled`: that flag's value is what cannot be used).
        (
            "no compiled code",
            vec!["eval", "tests/models/fixture_base.yaml", "--backend", "compiled"],
            "flag",
        ),
        ("not a biped", vec!["walk", EXOSKELETON], "request"),
        // Files that cannot be read or written.
        ("missing model", vec!["check", missing], "io"),
        ("missing tables", vec!["tune", BIPED, "--tables", missing], "io"),
        ("unwritable output", vec!["draw", EXOSKELETON, "--out", &under_a_file], "io"),
        ("unwritable report", vec!["reproduce", "--out", &under_a_file], "io"),
    ];
    let mut met = BTreeSet::new();
    let mut wrong = Vec::new();
    for (class, mut args, expected) in cases {
        args.push("--json");
        let codes = refusal_codes(&args);
        if !codes.iter().any(|code| code == expected) {
            wrong.push(format!("{class}: {args:?} gave {codes:?}, not {expected}"));
        }
        met.extend(codes);
    }
    assert!(wrong.is_empty(), "refusals of the wrong class:\n{}", wrong.join("\n"));
    let missing_codes: Vec<String> = readme_codes().difference(&met).cloned().collect();
    assert!(missing_codes.is_empty(), "no case meets the README's codes {missing_codes:?}");
}

#[test]
fn every_model_file_error_keeps_the_json_contract() {
    let folder = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/models/fail");
    let fixtures = exo_model_spec::load::model_files(&folder).expect("the fixtures' folder");
    for fixture in fixtures {
        let stem = fixture.file_stem().and_then(|s| s.to_str()).expect("a name").to_string();
        let path = format!("tests/models/fail/{stem}.yaml");
        let codes = refusal_codes(&["check", &path, "--json"]);
        // A model file's errors carry the model format's codes, never the CLI's.
        assert!(!codes.contains(&"flag".to_string()), "{stem}: {codes:?}");
    }
}
