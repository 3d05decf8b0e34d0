//! Paper B's Tables 1 and 2 against the project's tuning, pinned where the comparison is
//! understood: Table 1's first row on the model file's reading (massless feet, as the paper's
//! model says) and on the reading that counts the 1 kg feet of Appendix 1 at the ankles; the
//! paper's text claim that the tuned β₁⁰ hardly depends on the load; and the CLI's reports.

mod support;

use exo_interface::Model;
use exo_papers::paper_b::gait::Gait;
use exo_papers::paper_b::step::{Biped, BipedNames, StepSettings, single_support_step};
use exo_papers::paper_b::tuning::{Search, band, tune};
use support::cli::{Scratch, exo, json};

/// Table 1, row 1: h = 86.5 cm, L = 50 cm, T = 0.7 s, 100 kg; the paper's β₁⁰ = −0.177.
const ROW_1: Gait = Gait { height: 0.865, length: 0.5, period: 0.7, swing_height: 0.02 };
const PAPER_BETA0: f64 = -0.177;

fn model() -> (Box<dyn Model>, Biped) {
    let model: Box<dyn Model> = Box::new(exo_generated::lavrovsky2014_biped::Model::default());
    let biped = Biped::new(model.as_ref(), &BipedNames::default()).expect("paper B's layout");
    (model, biped)
}

#[test]
fn table_1_row_1_is_reproduced_best_with_the_feet_counted() {
    let (mut model, biped) = model();
    let settings = StepSettings::paper(ROW_1, -100.0, PAPER_BETA0);
    let own = tune(model.as_mut(), &biped, &settings, &Search::default()).expect("tuned");
    // One parameter closes the step: ρ at the optimum is far below the paper's 0.0015 cm.
    assert!(own.rho < 1e-7, "ρ = {:e} m", own.rho);
    // Massless feet (the model file's reading) put the optimum 0.005 rad above the paper's …
    let shift = own.neutral_angle - PAPER_BETA0;
    assert!((0.002..0.008).contains(&shift), "β₁⁰ = {}", own.neutral_angle);
    // … and counting the 1 kg feet of Appendix 1 as ankle masses brings it within 0.0015.
    let feet = model.info().parameter("feet").expect("the feet switch");
    model.set_parameter(feet, 1.0).expect("feet counted");
    let counted = tune(model.as_mut(), &biped, &settings, &Search::default()).expect("tuned");
    assert!(
        (counted.neutral_angle - PAPER_BETA0).abs() < 0.0015,
        "β₁⁰ = {}",
        counted.neutral_angle
    );
    // The band under the paper's 0.25 cm barrier holds the optimum, and ρ is at the barrier
    // at its ends.
    let ends = band(model.as_mut(), &biped, &settings, &counted, 0.0025).expect("a band");
    assert!(ends[0] < counted.neutral_angle && counted.neutral_angle < ends[1]);
    for end in ends {
        let at = StepSettings { neutral_angle: end, ..settings };
        let rho =
            single_support_step(model.as_mut(), &biped, &at, false, None).expect("a step").rho;
        assert!((rho - 0.0025).abs() < 1e-6, "ρ({end}) = {rho}");
    }
}

#[test]
fn the_tuned_neutral_angle_hardly_depends_on_the_load() {
    // The paper's text: "at loads from 100 to 50 kg the β₁⁰ that give small ρ are practically
    // unchanged".
    let (mut model, biped) = model();
    let load = model.info().parameter("m_load").expect("m_load");
    let settings = StepSettings::paper(ROW_1, -100.0, PAPER_BETA0);
    let mut angles = Vec::new();
    for kg in [100.0, 75.0, 50.0] {
        model.set_parameter(load, kg).expect("a load");
        angles.push(
            tune(model.as_mut(), &biped, &settings, &Search::default())
                .expect("tuned")
                .neutral_angle,
        );
    }
    let spread = angles.iter().fold(0.0f64, |m, a| m.max((a - angles[0]).abs()));
    assert!(spread < 0.001, "{angles:?}");
}

#[test]
fn exo_tune_and_exo_walk_report_the_public_keys() {
    let scratch = Scratch::new("paper-b-cli");
    let tables = scratch.0.join("two_rows.yaml");
    let text = include_str!("../model-spec/scenarios/lavrovsky2014_tables.yaml");
    let kept: Vec<&str> = text
        .lines()
        .filter(|line| !line.trim_start().starts_with("- {table:") || line.contains("row: 1,"))
        .collect();
    std::fs::write(&tables, kept.join("\n")).expect("writes the tables");
    let model = "model-spec/models/lavrovsky2014_biped.yaml";
    let out = scratch.0.join("tune").display().to_string();
    let output =
        exo(&["tune", model, "--tables", &tables.display().to_string(), "--json", "--out", &out]);
    assert!(output.status.success(), "{}", String::from_utf8_lossy(&output.stderr));
    let result = json(&output);
    let rows = result["rows"].as_array().expect("rows");
    assert_eq!(rows.len(), 2, "row 1 of each table");
    for key in [
        "table",
        "h_cm",
        "L_cm",
        "T_s",
        "c_nm",
        "load_kg",
        "paper_beta0_rad",
        "paper_rho_cm",
        "beta0_rad",
        "rho_cm",
        "rho_at_rounded_beta0_cm",
        "rho_at_paper_beta0_cm",
    ] {
        assert!(rows.iter().all(|row| row[key].is_number()), "`{key}` in {rows:?}");
    }
    assert_eq!(rows[1]["load_kg"], 75.0);
    let out = scratch.0.join("walk").display().to_string();
    let output = exo(&["walk", model, "--json", "--out", &out]);
    assert!(output.status.success(), "{}", String::from_utf8_lossy(&output.stderr));
    let step = json(&output);
    assert!(step["rho_cm"].as_f64().is_some_and(|rho| rho > 0.0 && rho < 1.0), "{step}");
    assert!(step["min_normal_force_n"].as_f64().is_some_and(|n| n > 0.0));
    for figure in
        ["fig2_ankle_torque.svg", "fig3_torso.svg", "fig4_swing_foot.svg", "stick_figure.svg"]
    {
        assert!(scratch.0.join("walk").join(figure).exists(), "{figure}");
    }
    // A hip above the straight legs: an error naming the leg and the instant, blamed on --h
    // (a flag's value: exit 2).
    let output = exo(&["walk", model, "--h", "0.93", "--out", &out]);
    assert_eq!(output.status.code(), Some(2));
    let message = String::from_utf8_lossy(&output.stderr);
    assert!(message.contains("front leg") && message.contains("t = 0.0000 s"), "{message}");
    assert!(message.contains("--h: ") && message.contains("--h at its default"), "{message}");
}
