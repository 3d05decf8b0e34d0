//! Any model file, right away: which backend runs, and that it gives the same numbers.
//! A copy of a built model file with other numbers runs the compiled code with its own
//! values; one whose structure changed is interpreted, with a note on how to compile it;
//! paper A's feasibility study prints the same numbers through either backend; and the
//! commands work from any working directory.

mod support;

use exo_interface::{Model, owned};
use serde_json::Value;
use support::cli::{Scratch, exo, exo_in, json};

const BIPED: &str = include_str!("../model-spec/models/lavrovsky2014_biped.yaml");
const STATE: [&str; 4] =
    ["--q", "psi=0.05,alpha1=0.3,alpha2=-0.25,beta1=0.1,beta2=-0.35", "--qd", "x=0.5,alpha2=-1"];

fn stderr(output: &std::process::Output) -> String {
    String::from_utf8_lossy(&output.stderr).into_owned()
}

fn matrix(value: &Value) -> Vec<Vec<f64>> {
    value
        .as_array()
        .expect("rows")
        .iter()
        .map(|row| {
            row.as_array().expect("a row").iter().map(|v| v.as_f64().expect("a number")).collect()
        })
        .collect()
}

#[test]
fn a_copy_with_other_numbers_runs_compiled_with_its_own_values() {
    let scratch = Scratch::new("copy-numbers");
    let copy = scratch.0.join("my_biped.yaml");
    let text = BIPED.replace("m_load:      {value: 100,", "m_load:      {value: 75,");
    assert_ne!(text, BIPED, "the load changed");
    std::fs::write(&copy, format!("# my own copy\n{text}")).expect("writes the copy");
    let copy = copy.display().to_string();
    let mut args = vec!["eval", copy.as_str(), "--json"];
    args.extend(STATE);
    let output = exo(&args);
    assert!(output.status.success(), "{}", stderr(&output));
    assert!(stderr(&output).contains("compiled code"), "{}", stderr(&output));
    let result = json(&output);
    assert_eq!(result["backend"], "compiled");
    // The compiled model with the same parameter set through the API.
    let mut model = exo_generated::lavrovsky2014_biped::Model::default();
    let load = model.info().parameter("m_load").expect("m_load");
    model.set_parameter(load, 75.0).expect("75 kg");
    let q = [0.0, 0.0, 0.05, 0.3, -0.25, 0.1, -0.35];
    let qd = [0.5, 0.0, 0.0, 0.0, -1.0, 0.0, 0.0];
    let expected = owned::mass_matrix(&model, &q).expect("M");
    let bias = owned::bias(&model, &q, &qd).expect("h");
    let got = matrix(&result["mass_matrix"]);
    for (i, row) in got.iter().enumerate() {
        for (j, value) in row.iter().enumerate() {
            assert_eq!(*value, expected[(i, j)], "M[{i}][{j}]");
        }
    }
    for (i, value) in result["bias"].as_array().expect("h").iter().enumerate() {
        assert_eq!(value.as_f64(), Some(bias[i]), "h[{i}]");
    }
    // 75 kg, not the built file's 100 kg: M[x][x] is the total mass, 161.4 kg.
    assert!((got[0][0] - 161.4).abs() < 1e-9, "{}", got[0][0]);
}

#[test]
fn a_copy_with_a_new_structure_is_interpreted_and_says_how_to_compile_it() {
    let scratch = Scratch::new("copy-structure");
    let copy = scratch.0.join("my_biped.yaml");
    let text = BIPED.replace("com: [torso_com, 0]", "com: [torso_com/2, 0]");
    assert_ne!(text, BIPED, "the torso's centre of mass moved");
    std::fs::write(&copy, &text).expect("writes the copy");
    let copy = copy.display().to_string();
    let mut args = vec!["eval", copy.as_str(), "--json"];
    args.extend(STATE);
    let output = exo(&args);
    assert!(output.status.success(), "{}", stderr(&output));
    let note = stderr(&output);
    assert!(note.contains("interpreted") && note.contains("structure differs"), "{note}");
    assert!(note.contains("cargo build --release"), "{note}");
    assert_eq!(json(&output)["backend"], "interpreted");
    // The same file through the built-in copy is compiled; the torso moved, so M differs.
    let mut built = vec!["eval", "model-spec/models/lavrovsky2014_biped.yaml", "--json"];
    built.extend(STATE);
    let built = json(&exo(&built));
    assert_ne!(matrix(&built["mass_matrix"]), matrix(&json(&output)["mass_matrix"]));
    let mut compiled_only = vec!["eval", copy.as_str(), "--backend", "compiled"];
    compiled_only.extend(STATE);
    let refused = exo(&compiled_only);
    assert_eq!(refused.status.code(), Some(2));
    assert!(stderr(&refused).contains("has no compiled code"), "{}", stderr(&refused));
}

#[test]
fn paper_a_feasibility_gives_identical_numbers_through_both_backends() {
    let scratch = Scratch::new("backends-feasibility");
    let out = scratch.0.display().to_string();
    let run = |backend: &str| {
        let output = exo(&[
            "feasibility",
            "model-spec/models/garcia2023_exoskeleton.yaml",
            "--json",
            "--out",
            &out,
            "--backend",
            backend,
        ]);
        assert!(output.status.success(), "{}", stderr(&output));
        assert!(stderr(&output).contains(backend), "{}", stderr(&output));
        let mut result = json(&output);
        assert_eq!(result["backend"], backend);
        result.as_object_mut().expect("an object").remove("backend");
        result
    };
    let (compiled, interpreted) = (run("compiled"), run("interpreted"));
    assert_eq!(compiled, interpreted);
    assert!((compiled["min_normal_force_n"].as_f64().unwrap() - 548.44).abs() < 0.01);
}

#[test]
fn commands_work_from_any_working_directory() {
    let scratch = Scratch::new("elsewhere");
    let model =
        concat!(env!("CARGO_MANIFEST_DIR"), "/model-spec/models/garcia2023_exoskeleton.yaml");
    let output = exo_in(&scratch.0, &["feasibility", model, "--json", "--out", "figures"]);
    assert!(output.status.success(), "{}", stderr(&output));
    assert!(scratch.0.join("figures/motion.csv").exists());
    let output = exo_in(&scratch.0, &["reproduce", "--out", "report"]);
    assert!(output.status.success(), "{}", stderr(&output));
    let report = std::fs::read_to_string(scratch.0.join("report/report.md")).expect("a report");
    assert!(report.contains("548.4"), "{report}");
    // Paper B's walk on, its periodic gaits and the region, figures included.
    assert!(report.contains("### Walking on: does the gait repeat?"), "{report}");
    assert!(report.contains("(level ground)"), "{report}");
    for figure in ["walk.svg", "per_step.svg", "region.svg", "region_ankle.svg"] {
        assert!(scratch.0.join("report/paper_b/gait").join(figure).exists(), "{figure}");
    }
}
