//! `exo sensitivity` against reruns of `exo feasibility`: each derivative of paper A's figures
//! with respect to a model parameter (by `--params`) and to a number of the scenario (by an
//! edited copy of the scenario file) equals the central difference of two reruns, to 1e-4
//! in elasticity (the relative change per relative change, which puts every figure and
//! number on one scale); and the chart and the JSON have what the issue names.

mod support;

use serde_json::Value;
use support::cli::{Scratch, exo, json};

const MODEL: &str = "model-spec/models/garcia2023_exoskeleton.yaml";
const SCENARIO: &str = "model-spec/scenarios/garcia2023_figs2_3.yaml";

/// A change of one number of the scenario file's text.
type Edit<'a> = dyn Fn(f64) -> String + 'a;

/// The figures a feasibility run prints, by the names `sensitivity` gives them.
fn figures(run: &Value) -> Vec<(String, f64)> {
    let mut figures: Vec<(String, f64)> =
        ["min_normal_force_n", "required_friction_coefficient", "required_half_foot_length_m"]
            .iter()
            .map(|name| (name.to_string(), run[name].as_f64().expect("a figure")))
            .collect();
    for (actuator, value) in run["torques_at_start_nm"].as_object().expect("torques") {
        figures.push((format!("torques_at_start_nm.{actuator}"), value.as_f64().unwrap()));
    }
    figures
}

fn feasibility(extra: &[&str], out: &std::path::Path) -> Value {
    let out = out.display().to_string();
    let mut args = vec!["feasibility", MODEL, "--json", "--out", &out];
    args.extend(extra);
    let output = exo(&args);
    assert!(output.status.success(), "{}", String::from_utf8_lossy(&output.stderr));
    json(&output)
}

/// The figure `name` of the sensitivity JSON (a torque under `torques_at_start_nm`).
fn entry<'a>(sensitivity: &'a Value, name: &str) -> &'a Value {
    match name.split_once('.') {
        Some((group, member)) => &sensitivity["figures"][group][member],
        None => &sensitivity["figures"][name],
    }
}

#[test]
fn derivatives_match_central_differences_of_feasibility_reruns() {
    let scratch = Scratch::new("sensitivity");
    let output = exo(&["sensitivity", MODEL, "--json", "--out", &scratch.0.display().to_string()]);
    assert!(output.status.success(), "{}", String::from_utf8_lossy(&output.stderr));
    let sensitivity = json(&output);
    assert!(scratch.0.join("elasticities.svg").exists(), "the chart is written");
    // Given parameters: the upper body's mass, the leg's link length, the trunk's height.
    for (parameter, value) in [("m", 40.0), ("l", 0.5), ("h", 0.4)] {
        let step = 1e-3 * value;
        let run = |v: f64| feasibility(&["--params", &format!("{parameter}={v}")], &scratch.0);
        let (up, down) = (figures(&run(value + step)), figures(&run(value - step)));
        for ((name, high), (_, low)) in up.iter().zip(&down) {
            let figure = entry(&sensitivity, name);
            let ours = figure["d_dparams"][parameter].as_f64().expect("a derivative");
            let by_difference = (high - low) / (2.0 * step);
            let scale = value / figure["value"].as_f64().unwrap();
            let (ours, theirs) = (ours * scale, by_difference * scale);
            assert!(
                (ours - theirs).abs() < 1e-4,
                "{name} by {parameter}: elasticity {ours} against {theirs} from reruns"
            );
            let printed = figure["elasticity"][parameter].as_f64().unwrap();
            assert!((printed - ours).abs() < 1e-12, "{name}: the elasticity is x/f·df/dx");
        }
    }
    // Scenario numbers: the shin's start angle and the trunk's approach rate.
    let text = std::fs::read_to_string(SCENARIO).expect("the scenario");
    let edits: [(&str, f64, &Edit); 2] = [
        ("phi1.from", 82f64.to_radians(), &|v| {
            text.replace(
                "phi1: {approach: {from: 82*pi/180,",
                &format!("phi1: {{approach: {{from: {v},"),
            )
        }),
        ("phi3.rate", 0.5, &|v| {
            text.replace(
                "to: 90*pi/180, rate: 0.5}}\n# The",
                &format!("to: 90*pi/180, rate: {v}}}}}\n# The"),
            )
        }),
    ];
    for (key, value, edit) in edits {
        let step = 1e-4 * value;
        let run = |v: f64| {
            let edited = edit(v);
            assert_ne!(edited, text, "{key}: the edit applies");
            let file = scratch.0.join("edited.yaml");
            std::fs::write(&file, edited).expect("a scenario copy");
            feasibility(&["--scenario", &file.display().to_string()], &scratch.0)
        };
        let (up, down) = (figures(&run(value + step)), figures(&run(value - step)));
        for ((name, high), (_, low)) in up.iter().zip(&down) {
            let figure = entry(&sensitivity, name);
            let ours = figure["d_dscenario"][key].as_f64().expect("a derivative");
            let by_difference = (high - low) / (2.0 * step);
            let scale = value / figure["value"].as_f64().unwrap();
            assert!(
                (ours * scale - by_difference * scale).abs() < 1e-4,
                "{name} by {key}: elasticity {} against {} from reruns",
                ours * scale,
                by_difference * scale
            );
        }
    }
}

#[test]
fn every_figure_has_its_instant_and_a_derivative_by_every_number() {
    let scratch = Scratch::new("sensitivity-keys");
    let output = exo(&["sensitivity", MODEL, "--json", "--out", &scratch.0.display().to_string()]);
    let sensitivity = json(&output);
    let given = ["g", "m0", "m1", "m", "l", "h", "I1", "J", "a", "f"];
    let scenario_keys: Vec<String> = ["phi1", "phi2", "phi3"]
        .iter()
        .flat_map(|c| ["from", "to", "rate"].map(|n| format!("{c}.{n}")))
        .collect();
    for name in [
        "min_normal_force_n",
        "required_friction_coefficient",
        "required_half_foot_length_m",
        "torques_at_start_nm.M1",
        "torques_at_start_nm.M2",
        "torques_at_start_nm.M3",
    ] {
        let figure = entry(&sensitivity, name);
        assert!(figure["value"].is_f64() && figure["at_s"].is_f64(), "{name}: {figure}");
        assert_eq!(figure["tied_at_s"].as_array().map(Vec::len), Some(0), "{name}: no ties");
        for parameter in given {
            assert!(figure["d_dparams"][parameter].is_f64(), "{name}: d/d{parameter}");
        }
        for key in &scenario_keys {
            assert!(figure["d_dscenario"][key].is_f64(), "{name}: d/d{key}");
        }
    }
    // The foot's half length `a` and friction `f` are limits checked against, not inputs of
    // the motion: no figure moves with them.
    assert_eq!(entry(&sensitivity, "min_normal_force_n")["d_dparams"]["a"].as_f64(), Some(0.0));
}
