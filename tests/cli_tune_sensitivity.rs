//! `exo tune --sensitivity` against tuning again: a one-row tables file (Table 1's first row)
//! tuned on paper B's model with the thigh 2 and 1 mm longer and shorter, whose tuned β₁⁰
//! differenced centrally and extrapolated (Richardson) must give the command's
//! `d_beta0_rad_dparams.thigh_length`; and the keys, the text's section and the chart.

mod support;

use serde_json::Value;
use support::cli::{Scratch, exo, json};

const BIPED: &str = "model-spec/models/lavrovsky2014_biped.yaml";
const THIGH: &str = "thigh_length: {value: 0.514,";
const ROW: &str = "  - {table: 1, row: 1, h_cm: 86.5, L_cm: 50, T_s: 0.7, load_kg: 100, beta0_rad: -0.177, rho_cm: 0.0015}\n";

/// The tables file with Table 1's first row alone.
fn one_row(scratch: &Scratch) -> String {
    let tables = std::fs::read_to_string("model-spec/scenarios/lavrovsky2014_tables.yaml").unwrap();
    let head = &tables[..tables.find("rows:").unwrap()];
    let path = scratch.0.join("one_row.yaml");
    std::fs::write(&path, format!("{head}rows:\n{ROW}")).unwrap();
    path.display().to_string()
}

/// The first row of `exo tune --json` on `model` with `more` flags.
fn tuned_row(model: &str, tables: &str, more: &[&str], scratch: &Scratch) -> Value {
    let out = scratch.0.join("figures").display().to_string();
    let mut args = vec!["tune", model, "--tables", tables, "--json", "--out", &out];
    args.extend_from_slice(more);
    let output = exo(&args);
    assert!(output.status.success(), "{}", String::from_utf8_lossy(&output.stderr));
    json(&output)["rows"][0].clone()
}

#[test]
fn the_tuned_angles_derivative_matches_tuning_again_with_the_thigh_moved() {
    let scratch = Scratch::new("tune-sensitivity");
    let tables = one_row(&scratch);
    let row = tuned_row(BIPED, &tables, &["--sensitivity"], &scratch);
    let by_thigh = row["d_beta0_rad_dparams"]["thigh_length"].as_f64().unwrap();
    let text = std::fs::read_to_string(BIPED).unwrap();
    assert!(text.contains(THIGH));
    let beta0 = |h: f64| -> f64 {
        let moved = text.replace(THIGH, &format!("thigh_length: {{value: {},", 0.514 + h));
        let path = scratch.0.join("moved.yaml");
        std::fs::write(&path, moved).unwrap();
        tuned_row(&path.display().to_string(), &tables, &[], &scratch)["beta0_rad"]
            .as_f64()
            .unwrap()
    };
    let central = |h: f64| (beta0(h) - beta0(-h)) / (2.0 * h);
    let retuned = (4.0 * central(0.001) - central(0.002)) / 3.0;
    assert!(
        (by_thigh - retuned).abs() <= 2e-3 * retuned.abs(),
        "dβ₁⁰/d thigh_length {by_thigh} rad/m, tuning again {retuned}"
    );
    // Every given parameter has its ∂ρ/∂p; β₁⁰, which tuning sets, has no dβ₁⁰/dp; the
    // tuned angle is stationary by the derivatives.
    let rho = row["d_rho_cm_dparams"].as_object().unwrap();
    let angle = row["d_beta0_rad_dparams"].as_object().unwrap();
    assert!(
        rho.contains_key("beta0") && rho.contains_key("m_load") && rho.len() == angle.len() + 1
    );
    assert!(!angle.contains_key("beta0"));
    assert!(row["beta0_to_stationary_rad"].as_f64().unwrap().abs() < 1e-5);
    assert!(row["rho_curvature_cm_per_rad2"].as_f64().unwrap() > 0.0);
}

#[test]
fn the_text_names_what_moves_the_tuning_and_the_chart_is_written() {
    let scratch = Scratch::new("tune-sensitivity-text");
    let tables = one_row(&scratch);
    let out = scratch.0.join("figures");
    let output = exo(&[
        "tune",
        BIPED,
        "--tables",
        &tables,
        "--sensitivity",
        "--out",
        &out.display().to_string(),
    ]);
    assert!(output.status.success(), "{}", String::from_utf8_lossy(&output.stderr));
    let text = String::from_utf8_lossy(&output.stdout);
    assert!(text.contains("how each row's tuning moves with the model's parameters"), "{text}");
    assert!(text.contains("| 1 | 1 | thigh_length -"), "{text}");
    let chart = std::fs::read_to_string(out.join("sensitivity_first_row.svg")).unwrap();
    assert!(chart.contains("thigh_length") && chart.starts_with("<svg"));
}
