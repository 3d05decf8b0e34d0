//! The `exo` binary under hostile input: random flag values, random scenario files and random
//! parameter overrides. Whatever comes in, the command succeeds or fails with exit code 1 and
//! an error that has a code; it never panics or aborts, never prints a non-finite number, and
//! a run past a work limit is refused at once instead of started.

mod support;

use proptest::prelude::*;
use std::process::Output;
use std::time::{Duration, Instant};
use support::cli::{Scratch, exo, json, non_finite_words};

const PAPER_A: &str = "model-spec/models/garcia2023_exoskeleton.yaml";
const PAPER_B: &str = "model-spec/models/lavrovsky2014_biped.yaml";

/// The codes an error may carry: the CLI's (`failure::CODES`) and the model file's.
const CODES: [&str; 6] = ["flag", "input", "limit", "non_finite", "request", "io"];

/// Numbers a user might type, and numbers chosen to break things.
fn number() -> impl Strategy<Value = String> {
    prop_oneof![
        (-1e3f64..1e3).prop_map(|v| format!("{v}")),
        Just("1e308".to_string()),
        Just("-1e308".to_string()),
        Just("1e309".to_string()),
        Just("0".to_string()),
        Just("-0".to_string()),
        Just("1/0".to_string()),
        Just("nan".to_string()),
        Just("pi/2".to_string()),
        Just("abc".to_string()),
        Just("".to_string()),
        Just("2^2000".to_string()),
        Just("sqrt(-1)".to_string()),
    ]
}

fn name() -> impl Strategy<Value = String> {
    prop_oneof![
        Just("phi1".to_string()),
        Just("x_o".to_string()),
        Just("m".to_string()),
        Just("J".to_string()),
        Just("f".to_string()),
        Just("a".to_string()),
        Just("I_3s".to_string()),
        Just("phi9".to_string()),
        Just("".to_string()),
        "[a-z_]{1,6}",
    ]
}

/// `name=value,…`, sometimes malformed.
fn assignments() -> impl Strategy<Value = String> {
    prop::collection::vec((name(), number(), prop::bool::weighted(0.9)), 0..4).prop_map(|items| {
        items
            .iter()
            .map(|(n, v, with_equals)| if *with_equals { format!("{n}={v}") } else { n.clone() })
            .collect::<Vec<_>>()
            .join(",")
    })
}

/// A scenario for paper A's model, every field possibly out of range. Durations and steps
/// are such that an accepted run stays small (at most 2,001 instants) or is past the limit.
fn scenario() -> impl Strategy<Value = String> {
    let duration = prop_oneof![
        Just("1".to_string()),
        Just("0.2".to_string()),
        Just("-1".to_string()),
        Just("0".to_string()),
        Just("1e300".to_string()),
        Just(".inf".to_string()),
        Just("[1]".to_string()),
    ];
    let step = prop_oneof![
        Just("0.01".to_string()),
        Just("0.0005".to_string()),
        Just("1e-300".to_string()),
        Just("0".to_string()),
        Just("5".to_string()),
    ];
    let phase = prop_oneof![Just("stance"), Just("flight"), Just("stanse")];
    let contact = prop_oneof![Just("floor"), Just("flor")];
    let law = prop_oneof![
        number().prop_map(|v| format!("{{held: \"{v}\"}}")),
        (number(), number(), number()).prop_map(|(a, b, r)| format!(
            "{{approach: {{from: \"{a}\", to: \"{b}\", rate: \"{r}\"}}}}"
        )),
        Just("{spin: 1}".to_string()),
    ];
    let coordinates = prop::collection::vec((name(), law), 0..3);
    let (friction, half_length) = (prop::option::of(number()), prop::option::of(number()));
    (duration, step, phase, contact, coordinates, friction, half_length).prop_map(
        |(duration, step, phase, contact, coordinates, friction, half_length)| {
            let mut text = format!(
                "phase: {phase}\ncontact: {contact}\nduration_s: {duration}\nstep_s: {step}\n"
            );
            if let Some(f) = friction {
                text.push_str(&format!("friction: \"{f}\"\n"));
            }
            if let Some(a) = half_length {
                text.push_str(&format!("half_length: \"{a}\"\n"));
            }
            text.push_str("coordinates:\n");
            if coordinates.is_empty() {
                text.push_str("  {}\n");
            }
            for (name, law) in coordinates {
                text.push_str(&format!("  \"{name}\": {law}\n"));
            }
            text
        },
    )
}

/// What every run must keep, whatever its input.
fn assert_well_behaved(args: &[&str], output: &Output, took: Duration) {
    let code = output.status.code();
    let stdout = String::from_utf8_lossy(&output.stdout);
    let stderr = String::from_utf8_lossy(&output.stderr);
    // 1: the command refused its input; 2: a flag's value cannot be used.
    assert!(matches!(code, Some(0..=2)), "exit {code:?} for {args:?}:\n{stderr}");
    assert!(!stderr.contains("panicked"), "a panic for {args:?}:\n{stderr}");
    for text in [&stdout, &stderr] {
        let words = non_finite_words(text);
        assert!(words.is_empty(), "a non-finite number for {args:?}:\n{text}");
    }
    // JSON: success is one object; failure is `errors`, each with a known code.
    if args.contains(&"--json") {
        let value = json(output);
        if code != Some(0) {
            let errors = value["errors"].as_array().expect("an errors list");
            assert!(value.get("file").is_some(), "no `file` in {value}");
            for error in errors {
                let code = error["code"].as_str().expect("a code");
                let known = CODES.contains(&code)
                    || code.chars().all(|c| c.is_ascii_lowercase() || c == '_');
                assert!(known, "unknown code {code}");
                for key in ["message", "line", "column", "hint"] {
                    assert!(error.get(key).is_some(), "no `{key}` in {error}");
                }
            }
        }
    }
    assert!(took < Duration::from_secs(20), "{args:?} took {took:?}");
}

fn run(args: &[&str]) {
    let start = Instant::now();
    let output = exo(args);
    assert_well_behaved(args, &output, start.elapsed());
}

/// 48 cases a test in CI; `PROPTEST_CASES=1000` for a longer hunt.
fn config() -> ProptestConfig {
    let cases = if std::env::var_os("PROPTEST_CASES").is_some() {
        ProptestConfig::default().cases
    } else {
        48
    };
    ProptestConfig { cases, failure_persistence: None, ..ProptestConfig::default() }
}

/// Inputs the fuzz test found printing `inf`: `a=1e308` makes the derived `I0` overflow,
/// `f=-1e308` overflowed while rounded for the message, and a pose of 1e308 rad has no
/// degree value.
#[test]
fn inputs_the_fuzz_test_found_print_no_inf() {
    run(&["eval", PAPER_A, "--params", "a=1e308"]);
    run(&["eval", PAPER_A, "--params", "a=1e308", "--json"]);
    run(&["check", PAPER_A, "--params", "f=-1e308", "--json"]);
    run(&["check", PAPER_A, "--q", "phi1=1e308"]);
    run(&["check", PAPER_A, "--q", "x_o=-1e308", "--json"]);
}

proptest! {
    #![proptest_config(config())]

    #[test]
    fn eval_with_random_states_and_overrides(q in assignments(), qd in assignments(), params in assignments(), phase in prop::bool::ANY, json in prop::bool::ANY) {
        let mut args = vec!["eval", PAPER_A, "--q", &q, "--qd", &qd, "--params", &params];
        if phase {
            args.extend(["--phase", "stance"]);
        }
        if json {
            args.push("--json");
        }
        run(&args);
    }

    #[test]
    fn check_with_random_poses_and_overrides(q in assignments(), params in assignments(), biped in prop::bool::ANY) {
        let model = if biped { PAPER_B } else { PAPER_A };
        run(&["check", model, "--q", &q, "--params", &params, "--json"]);
        run(&["check", model, "--q", &q, "--params", &params]);
    }

    #[test]
    fn feasibility_with_random_scenarios(text in scenario(), json in prop::bool::ANY) {
        let scratch = Scratch::new("fuzz-scenario");
        let file = scratch.0.join("scenario.yaml");
        std::fs::write(&file, &text).expect("written");
        let (file, out) = (file.display().to_string(), scratch.0.join("out").display().to_string());
        let mut args = vec!["feasibility", PAPER_A, "--scenario", &file, "--out", &out];
        if json {
            args.push("--json");
        }
        run(&args);
    }

    #[test]
    fn sweep_and_walk_with_random_flags(rates in number(), count in prop_oneof![Just("1"), Just("3"), Just("0"), Just("100000"), Just("x")], h in number(), json in prop::bool::ANY) {
        let scratch = Scratch::new("fuzz-flags");
        let out = scratch.0.display().to_string();
        let grid = format!("{rates}:2:{count}");
        let scenario = "tests/scenarios/short_paper_a.yaml";
        let mut sweep = vec!["sweep", PAPER_A, "--scenario", scenario, "--rates", &grid, "--deviations", "1:1:1", "--out", &out];
        let mut walk = vec!["walk", PAPER_B, "--h", &h, "--out", &out];
        if json {
            sweep.push("--json");
            walk.push("--json");
        }
        run(&sweep);
        run(&walk);
    }
}

#[test]
fn work_past_the_limits_is_refused_before_it_starts() {
    let scratch = Scratch::new("fuzz-limits");
    let out = scratch.0.display().to_string();
    let start = Instant::now();
    let output = exo(&[
        "sweep",
        PAPER_A,
        "--rates",
        "0.1:2:1000",
        "--deviations",
        "0.1:2:1000",
        "--out",
        &out,
        "--json",
    ]);
    assert!(start.elapsed() < Duration::from_secs(5));
    assert_eq!(output.status.code(), Some(1));
    let error = &json(&output)["errors"][0];
    assert_eq!(error["code"], "limit");
    // 10⁶ motions of 20,001 instants each.
    assert!(error["message"].as_str().unwrap().contains("2.000e10 instants"), "{error}");
    assert!(error["hint"].as_str().unwrap().contains("--max-instants"), "{error}");
    // A 60-link chain in joint angles: its equations in those angles have
    // Σ_b (b(b+1)/2 + 2)² ≈ 4.2·10⁷ predicted terms, which took minutes and aborted at 5.3 GB
    // when it was simply started. Printing them is refused at once; evaluating the chain
    // derives its absolute-angle form only (`chain_forms.rs` checks that on 40 links).
    let chain = scratch.0.join("chain60.yaml");
    let text = exo_model_spec::chain::chain_model(60, exo_model_spec::chain::AngleStyle::Relative);
    std::fs::write(&chain, text).expect("written");
    let chain = chain.display().to_string();
    for format in ["text", "latex"] {
        let start = Instant::now();
        let output = exo(&["derive", &chain, "--format", format]);
        assert!(start.elapsed() < Duration::from_secs(5), "{format}");
        assert_eq!(output.status.code(), Some(1), "{format}");
        let text = String::from_utf8_lossy(&output.stderr).into_owned();
        assert!(text.contains("4.24e7 terms") && text.contains("--max-terms"), "{text}");
    }
}
