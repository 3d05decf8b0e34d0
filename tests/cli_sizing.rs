//! Actuator sizing through `exo feasibility`: the sit-to-stand of the geared exoskeleton
//! reports every actuator's figures under `actuators` (the keys), draws a torque–speed
//! plot per actuator, agrees with the torques of its own motion CSV, and turns infeasible,
//! with the instant and the actuator, when `--params` lowers the motors' torque below what the
//! knee needs; paper A's model, which has no drives, reports `motor: null`.

mod support;

use serde_json::Value;
use support::cli::{Scratch, exo, json};

const MODEL: &str = "model-spec/models/sit_to_stand_exoskeleton.yaml";
const SCENARIO: &str = "model-spec/scenarios/sit_to_stand.yaml";

fn feasibility(scratch: &Scratch, more: &[&str]) -> Value {
    let out = scratch.0.display().to_string();
    let mut args = vec!["feasibility", MODEL, "--scenario", SCENARIO, "--json", "--out", &out];
    args.extend_from_slice(more);
    let output = exo(&args);
    assert!(output.status.success(), "{}", String::from_utf8_lossy(&output.stderr));
    json(&output)
}

#[test]
fn the_sit_to_stand_sizes_every_drive_and_draws_its_torque_speed_plot() {
    let scratch = Scratch::new("sizing");
    let report = feasibility(&scratch, &[]);
    assert_eq!(report["feasible"], Value::Bool(true), "{report}");
    let csv = std::fs::read_to_string(scratch.0.join("motion.csv")).unwrap();
    let header: Vec<&str> = csv.lines().next().unwrap().split(',').collect();
    for actuator in ["ankle", "knee", "hip"] {
        let sizing = &report["actuators"][actuator];
        for key in [
            "peak_torque_nm",
            "rms_torque_nm",
            "peak_speed_rad_s",
            "peak_power_w",
            "positive_work_j",
            "negative_work_j",
        ] {
            assert!(sizing[key].is_number(), "{actuator}.{key}: {sizing}");
        }
        let motor = &sizing["motor"];
        assert_eq!(motor["within_limits"], Value::Bool(true));
        let ratio = motor["gear_ratio"].as_f64().unwrap();
        let (joint, at_motor) =
            (sizing["peak_torque_nm"].as_f64().unwrap(), motor["peak_torque_nm"].as_f64().unwrap());
        assert!((joint / ratio - at_motor).abs() < 1e-12 * joint, "{actuator}");
        // The peak is the largest torque of the motion's own CSV.
        let column = header.iter().position(|h| *h == format!("{actuator}_nm")).unwrap();
        let largest = csv
            .lines()
            .skip(1)
            .map(|line| line.split(',').nth(column).unwrap().parse::<f64>().unwrap().abs())
            .fold(0.0, f64::max);
        assert!((largest - joint).abs() <= 1e-9 * joint, "{actuator}: {largest} against {joint}");
        let plot = std::fs::read_to_string(scratch.0.join(format!("torque_speed_{actuator}.svg")));
        assert!(plot.unwrap().contains("the motor's limits"));
    }
    // Standing up takes work from the knee and hip drives and gives some to the ankle's.
    assert!(report["actuators"]["knee"]["positive_work_j"].as_f64().unwrap() > 50.0);
    assert!(report["actuators"]["ankle"]["negative_work_j"].as_f64().unwrap() < 0.0);
}

#[test]
fn a_motor_too_weak_for_the_knee_makes_the_motion_infeasible_at_the_instant() {
    let scratch = Scratch::new("sizing-weak");
    let strong = feasibility(&scratch, &[]);
    let needed = strong["actuators"]["knee"]["motor"]["peak_torque_nm"].as_f64().unwrap();
    let weak = format!("motor_peak_torque={}", 0.9 * needed);
    let report = feasibility(&scratch, &["--params", &weak]);
    assert_eq!(report["feasible"], Value::Bool(false));
    let violation = &report["first_violation"];
    let condition = violation["condition"].as_str().unwrap();
    assert!(condition.contains("motor torque of knee"), "{condition}");
    let exceeded = &report["actuators"]["knee"]["motor"]["exceeded"];
    assert_eq!(exceeded["t_s"], violation["t_s"]);
    assert!(exceeded["value"].as_f64().unwrap().abs() > 0.9 * needed);
}

#[test]
fn a_model_without_drives_reports_no_motor() {
    let scratch = Scratch::new("sizing-paper-a");
    let out = scratch.0.display().to_string();
    let output = exo(&[
        "feasibility",
        "model-spec/models/garcia2023_exoskeleton.yaml",
        "--json",
        "--out",
        &out,
    ]);
    assert!(output.status.success());
    let report = json(&output);
    for actuator in ["M1", "M2", "M3"] {
        assert_eq!(report["actuators"][actuator]["motor"], Value::Null, "{actuator}");
        assert!(report["actuators"][actuator]["rms_torque_nm"].as_f64().unwrap() > 0.0);
    }
}
