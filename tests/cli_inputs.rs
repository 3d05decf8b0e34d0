//! Input files other than the model file are held to its standard, and every error names
//! the input that caused it: a tables, cases or scenario file lists all its errors at once,
//! each with its line, column and code; a file for another model is refused the same way by
//! every command; files and their rows and cases are bounded before work starts; a number
//! that overflows is blamed on the flag or the file line that gave it. The lines and
//! columns expected are those of the edits each test makes to the project's own files.

mod support;

use serde_json::Value;
use support::cli::{Scratch, exo, json};

const BIPED: &str = "model-spec/models/lavrovsky2014_biped.yaml";
const EXOSKELETON: &str = "model-spec/models/garcia2023_exoskeleton.yaml";
const TABLES: &str = include_str!("../model-spec/scenarios/lavrovsky2014_tables.yaml");
const CASES: &str = include_str!("../model-spec/scenarios/lavrovsky2014_full_step.yaml");
const SCENARIO: &str = include_str!("../model-spec/scenarios/garcia2023_figs2_3.yaml");

/// `text` with the `n`-th line (1-based) passed through `edit`.
fn with_line(text: &str, n: usize, edit: impl Fn(&str) -> String) -> String {
    text.lines()
        .enumerate()
        .map(|(k, line)| if k + 1 == n { edit(line) } else { line.to_string() })
        .collect::<Vec<_>>()
        .join("\n")
}

/// Each error's (code, line, column).
fn places(errors: &Value) -> Vec<(String, u64, u64)> {
    errors["errors"]
        .as_array()
        .expect("errors")
        .iter()
        .map(|e| {
            let code = e["code"].as_str().expect("a code").to_string();
            (code, e["line"].as_u64().expect("a line"), e["column"].as_u64().expect("a column"))
        })
        .collect()
}

#[test]
fn a_tables_file_lists_every_error_with_its_line_and_column() {
    let scratch = Scratch::new("inputs-tables");
    // Line 16 is Table 1's first row, line 17 its second.
    let text = with_line(TABLES, 16, |line| line.replace("rho_cm: 0.0015", "rho_cm: .nan"));
    let text = with_line(&text, 17, |line| line.replace("h_cm: 85,", "h_cm: -85,"));
    let file = scratch.0.join("tables.yaml");
    std::fs::write(&file, &text).expect("write");
    let file = file.to_str().expect("a path");
    let output = exo(&["tune", BIPED, "--tables", file, "--json"]);
    assert_eq!(output.status.code(), Some(1));
    let errors = json(&output);
    assert_eq!(errors["file"], file);
    let nan_column = text.lines().nth(15).and_then(|l| l.find(".nan")).expect("edited") + 1;
    let h_column = text.lines().nth(16).and_then(|l| l.find("-85")).expect("edited") + 1;
    assert_eq!(
        places(&errors),
        [
            ("not_a_number".to_string(), 16, nan_column as u64),
            ("non_positive".to_string(), 17, h_column as u64)
        ]
    );
    for error in errors["errors"].as_array().expect("errors") {
        assert!(error["flag"].is_null(), "{error}");
        assert!(error["hint"].is_string() || error["hint"].is_null(), "{error}");
    }
    // Without --json: both, each with its line shown.
    let output = exo(&["tune", BIPED, "--tables", file]);
    let text = String::from_utf8_lossy(&output.stderr);
    assert!(
        text.contains(&format!("{file}:16:{nan_column}: `.nan` is not a finite number")),
        "{text}"
    );
    assert!(text.contains(&format!("{file}:17:{h_column}: h must be positive, not -85")), "{text}");
    assert!(text.contains("2 errors in"), "{text}");
}

#[test]
fn a_file_for_another_model_is_refused_alike_by_every_command() {
    let scratch = Scratch::new("inputs-model");
    let other = |text: &str, from: &str, to: &str, name: &str| {
        let path = scratch.0.join(name);
        std::fs::write(&path, text.replace(&format!("model: {from}"), &format!("model: {to}")))
            .expect("write");
        path.to_str().expect("a path").to_string()
    };
    let tables = other(TABLES, "lavrovsky2014_biped", "knee_ankle_orthosis", "tables.yaml");
    let cases = other(CASES, "lavrovsky2014_biped", "knee_ankle_orthosis", "cases.yaml");
    let scenario = other(SCENARIO, "garcia2023_exoskeleton", "knee_ankle_orthosis", "s.yaml");
    let line_of =
        |text: &str| text.lines().position(|l| l.starts_with("model:")).expect("model") + 1;
    for (command, model, flag, file, line) in [
        ("tune", BIPED, "--tables", &tables, line_of(TABLES)),
        ("step", BIPED, "--cases", &cases, line_of(CASES)),
        ("feasibility", EXOSKELETON, "--scenario", &scenario, line_of(SCENARIO)),
    ] {
        let output = exo(&[command, model, flag, file, "--json"]);
        assert_eq!(output.status.code(), Some(1), "{command}");
        let errors = json(&output);
        assert_eq!(places(&errors), [("invalid_value".to_string(), line as u64, 8)], "{command}");
        let message = errors["errors"][0]["message"].as_str().expect("a message");
        assert!(message.contains("is for model `knee_ankle_orthosis`"), "{command}: {message}");
    }
}

#[test]
fn an_unknown_load_parameter_is_an_error_at_its_line_with_the_closest_name() {
    let scratch = Scratch::new("inputs-load");
    let path = scratch.0.join("cases.yaml");
    std::fs::write(&path, CASES.replace("load_parameter: m_load", "load_parameter: m_lod"))
        .expect("write");
    let output = exo(&["step", BIPED, "--cases", path.to_str().expect("a path"), "--json"]);
    let errors = json(&output);
    let line = CASES.lines().position(|l| l.starts_with("load_parameter:")).expect("key") + 1;
    assert_eq!(places(&errors), [("unknown_symbol".to_string(), line as u64, 17)]);
    let message = errors["errors"][0]["message"].as_str().expect("a message");
    assert!(message.contains("did you mean `m_load`"), "{message}");
}

#[test]
fn files_rows_and_cases_are_bounded_before_work_starts() {
    // The model file itself, past a lowered input size limit.
    let output = exo(&["check", BIPED, "--max-input-bytes", "1000", "--json"]);
    assert_eq!(output.status.code(), Some(1));
    let error = &json(&output)["errors"][0];
    assert_eq!(error["code"], "limit");
    let message = error["message"].as_str().expect("a message");
    assert!(message.contains("larger than the input size limit of 1000 bytes"), "{message}");
    // Another input file: a limit error naming the flag that gave the file.
    // (The biped's model file is 12,483 bytes, within 20,000.)
    let output =
        exo(&["tune", BIPED, "--tables", "/dev/zero", "--max-input-bytes", "20000", "--json"]);
    let error = &json(&output)["errors"][0];
    assert_eq!(error["code"], "limit");
    assert_eq!(error["flag"], "--tables");
    assert!(error["hint"].as_str().expect("a hint").contains("--max-input-bytes"), "{error}");
    // Paper B's 31 rows and 6 cases, past limits of 30 and 5.
    let output = exo(&["tune", BIPED, "--max-rows", "30", "--json"]);
    let error = &json(&output)["errors"][0];
    assert_eq!(error["code"], "limit");
    assert!(error["message"].as_str().expect("a message").contains("3.100e1 rows"), "{error}");
    assert!(error["hint"].as_str().expect("a hint").contains("--max-rows N"), "{error}");
    let output = exo(&["step", BIPED, "--max-cases", "5", "--json"]);
    let error = &json(&output)["errors"][0];
    assert!(error["message"].as_str().expect("a message").contains("6.000e0 cases"), "{error}");
}

#[test]
fn an_overflow_is_blamed_on_the_flag_that_gave_the_value() {
    // q̇² = 1e400 overflows in the velocity terms.
    let output = exo(&["eval", EXOSKELETON, "--phase", "stance", "--qd", "phi1=1e200", "--json"]);
    assert_eq!(output.status.code(), Some(1));
    let error = &json(&output)["errors"][0];
    assert_eq!(error["code"], "non_finite");
    assert_eq!(error["flag"], "--qd");
    assert!(error["hint"].as_str().expect("a hint").contains("phi1 = 1e200"), "{error}");
    // λ = 1e300 makes the approach law's accelerations λ²·deviation overflow.
    let output =
        exo(&["sweep", EXOSKELETON, "--rates", "1e300:1e301:2", "--deviations", "1:1:1", "--json"]);
    let error = &json(&output)["errors"][0];
    assert_eq!(
        (&error["code"], &error["flag"]),
        (&Value::from("non_finite"), &Value::from("--rates"))
    );
    assert!(error["message"].as_str().expect("a message").contains("λ = 1e300 1/s"), "{error}");
    // A value a flag takes as a number is read as one even when it starts with a minus.
    let output = exo(&["sweep", EXOSKELETON, "--rates", "-1:2:3", "--json"]);
    assert_eq!(output.status.code(), Some(2));
    let error = &json(&output)["errors"][0];
    assert_eq!(error["flag"], "--rates");
    assert!(!error["message"].as_str().expect("a message").contains("unexpected argument"));
}

#[test]
fn a_step_that_fails_is_blamed_on_the_walk_flags_that_made_it_fail() {
    let walk = |flags: &[&str]| {
        let scratch = Scratch::new("inputs-walk");
        let out = scratch.0.join("out");
        let mut args = vec!["walk", BIPED, "--json", "--out", out.to_str().expect("a path")];
        args.extend_from_slice(flags);
        let output = exo(&args);
        (output.status.code(), json(&output)["errors"][0].clone())
    };
    // The spring torque c·(β₁ − β₁⁰) overflows: the step stops as singular, and putting
    // --c alone back to Table 1's -100 lets it finish.
    let (code, error) = walk(&["--c", "1e308"]);
    assert_eq!(
        (code, &error["code"], &error["flag"]),
        (Some(2), &Value::from("flag"), &Value::from("--c"))
    );
    assert!(error["hint"].as_str().expect("a hint").contains("--c at its default"), "{error}");
    // A step of 1e-300 s.
    let (_, error) = walk(&["--T", "1e-300"]);
    assert_eq!(error["flag"], "--T", "{error}");
    // Neither flag alone puts the foot within reach; both back together do.
    let (_, error) = walk(&["--h", "5", "--L", "3"]);
    assert_eq!(error["flag"], "--h", "{error}");
    assert!(
        error["hint"].as_str().expect("a hint").contains("--h, --L all at their defaults"),
        "{error}"
    );
    // A distance of 5e299 m is printed as that, not as three hundred digits.
    let (_, error) = walk(&["--L", "1e300"]);
    assert_eq!(error["flag"], "--L", "{error}");
    assert!(
        error["message"].as_str().expect("a message").contains("5.0000e299 m from the hip"),
        "{error}"
    );
}

#[test]
fn a_scenario_law_that_overflows_the_run_is_blamed_at_its_line() {
    let scratch = Scratch::new("inputs-law");
    // phi2's rate of 1e200 makes its acceleration rate²·deviation overflow.
    let line =
        SCENARIO.lines().position(|l| l.trim_start().starts_with("phi2:")).expect("phi2") + 1;
    let text = with_line(SCENARIO, line, |l| l.replace("rate: 0.5", "rate: 1e200"));
    let path = scratch.0.join("s.yaml");
    std::fs::write(&path, &text).expect("write");
    let out = scratch.0.join("out");
    let output = exo(&[
        "feasibility",
        EXOSKELETON,
        "--scenario",
        path.to_str().expect("a path"),
        "--out",
        out.to_str().expect("a path"),
        "--json",
    ]);
    assert_eq!(output.status.code(), Some(1));
    let errors = json(&output);
    // The error is at the law, the value of `phi2:`.
    let column = text.lines().nth(line - 1).and_then(|l| l.find('{')).expect("a law") + 1;
    assert_eq!(places(&errors), [("non_finite".to_string(), line as u64, column as u64)]);
    let hint = errors["errors"][0]["hint"].as_str().expect("a hint");
    assert!(hint.contains("the law of `phi2` gives phi2'' beyond the range of numbers"), "{hint}");
}

#[test]
fn masses_whose_total_overflows_are_an_error_at_the_mass() {
    let scratch = Scratch::new("inputs-mass");
    let model = std::fs::read_to_string(
        std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
            .join("examples/own_crate/models/knee_assist.yaml"),
    )
    .expect("the example model");
    let masses: Vec<usize> = model
        .lines()
        .enumerate()
        .filter(|(_, l)| l.contains("mass:"))
        .map(|(k, _)| k + 1)
        .collect();
    assert!(masses.len() >= 2, "the example has two bodies");
    let edited = masses.iter().fold(model.clone(), |text, &n| {
        with_line(&text, n, |line| {
            let start = line.find("mass:").expect("a mass") + "mass:".len();
            let end = line[start..].find([',', '}']).map_or(line.len(), |e| start + e);
            format!("{} 1e308{}", &line[..start], &line[end..])
        })
    });
    let path = scratch.0.join("heavy.yaml");
    std::fs::write(&path, edited).expect("write");
    let output = exo(&["check", path.to_str().expect("a path"), "--json"]);
    assert_eq!(output.status.code(), Some(1));
    let errors = json(&output);
    let (code, line, _) = places(&errors).remove(0);
    assert_eq!(code, "not_a_number");
    assert_eq!(line, masses[1] as u64, "the second mass makes the sum overflow");
    assert!(!String::from_utf8_lossy(&output.stdout).contains("inf"));
}
