//! Cuffs through the command line, on the wearer and exoskeleton of
//! model-spec/models/cuffed_exoskeleton.yaml squatting (model-spec/scenarios/cuffed_squat.yaml).
//!
//! By hand: the exoskeleton follows the wearer's angles, its knee axis δ above the wearer's
//! along the thigh, its hip on the wearer's. The thigh cuffs then stay together, and the
//! shank cuff's points, at rest when the leg is straight, part by δ·(u_thigh − u_shank), of
//! size 2·δ·sin(θ/2) with θ the knee's bend: the cuff pulls with k times that gap plus d
//! times its rate. Without damping the limit of 150 N is first exceeded where the bend
//! reaches 60°; and `max_force` in the scenario, or a smaller misalignment, lets the squat
//! through.

mod support;

use serde_json::Value;
use support::cli::{Scratch, exo, json};

const MODEL: &str = "model-spec/models/cuffed_exoskeleton.yaml";
const SCENARIO: &str = "model-spec/scenarios/cuffed_squat.yaml";
/// The model file's cuff stiffness and damping, misalignment and cuff limit.
const K: f64 = 15000.0;
const D: f64 = 200.0;
const DELTA: f64 = 0.01;
const LIMIT: f64 = 150.0;

fn feasibility(scratch: &Scratch, scenario: &str, more: &[&str]) -> Value {
    let out = scratch.0.display().to_string();
    let mut args = vec!["feasibility", MODEL, "--scenario", scenario, "--json", "--out", &out];
    args.extend_from_slice(more);
    let output = exo(&args);
    assert!(output.status.success(), "{}", String::from_utf8_lossy(&output.stderr));
    json(&output)
}

/// The undamped shank cuff's push at t: k·2·δ·sin(θ/2), θ the knee's bend (shanks 90° → 70°,
/// thighs 90° → 140°, both at 1.5 1/s).
fn shank_cuff_by_hand(t: f64) -> f64 {
    let bend = (70.0f64).to_radians() * (1.0 - (-1.5 * t).exp());
    K * 2.0 * DELTA * (bend / 2.0).sin()
}

/// The shank cuff's force on the wearer's shank at t, by hand: with u(φ) = (cos φ, sin φ),
/// the gap is δ·(u(φ_thigh) − u(φ_shank)) and the force k·gap + d·gap' (both isotropic, so
/// the cuff's frame does not matter).
fn shank_cuff_force(t: f64) -> [f64; 2] {
    let decay = (-1.5 * t).exp();
    let law = |to: f64| {
        let span = (to - 90.0f64).to_radians();
        (std::f64::consts::FRAC_PI_2 + span * (1.0 - decay), span * 1.5 * decay)
    };
    let ((shank, shank_rate), (thigh, thigh_rate)) = (law(70.0), law(140.0));
    let gap = [DELTA * (thigh.cos() - shank.cos()), DELTA * (thigh.sin() - shank.sin())];
    let rate = [
        DELTA * (-thigh.sin() * thigh_rate + shank.sin() * shank_rate),
        DELTA * (thigh.cos() * thigh_rate - shank.cos() * shank_rate),
    ];
    [K * gap[0] + D * rate[0], K * gap[1] + D * rate[1]]
}

#[test]
fn the_shank_cuff_pushes_as_the_misaligned_knee_axes_part_its_points() {
    let scratch = Scratch::new("cuffs_squat");
    let report = feasibility(&scratch, SCENARIO, &[]);
    let csv = std::fs::read_to_string(scratch.0.join("motion.csv")).unwrap();
    let header: Vec<&str> = csv.lines().next().unwrap().split(',').collect();
    let column = |name: &str| header.iter().position(|h| *h == name).expect(name);
    let [shank_x, shank_y, thigh_x, thigh_y] =
        ["shank_cuff_fx_n", "shank_cuff_fy_n", "thigh_cuff_fx_n", "thigh_cuff_fy_n"].map(column);
    let (mut worst, mut peak) = (0.0f64, 0.0f64);
    for line in csv.lines().skip(1) {
        let cells: Vec<f64> = line.split(',').map(|c| c.parse().unwrap()).collect();
        let t = cells[0];
        let by_hand = shank_cuff_force(t);
        worst =
            worst.max((cells[shank_x] - by_hand[0]).abs()).max((cells[shank_y] - by_hand[1]).abs());
        peak = peak.max(by_hand[0].hypot(by_hand[1]));
        assert!(cells[thigh_x].hypot(cells[thigh_y]) < 1e-9, "the thigh cuff at {t}");
    }
    assert!(worst < 1e-8, "the shank cuff differs from the hand formula by {worst:e} N");
    let shank = &report["forces"]["shank_cuff"];
    let reported = shank["peak_force_n"].as_f64().unwrap();
    assert!((reported - peak).abs() < 1e-8, "{reported} against {peak}");
    assert_eq!(shank["max_force_n"], LIMIT);
    assert_eq!(shank["within_limit"], false);
    assert_eq!(report["forces"]["thigh_cuff"]["within_limit"], true);
    assert_eq!(report["feasible"], false);
    let violation = &report["first_violation"];
    assert!(violation["condition"].as_str().unwrap().contains("shank_cuff"), "{violation}");
}

#[test]
fn without_damping_the_limit_is_first_exceeded_where_the_bend_reaches_sixty_degrees() {
    // k·2·δ·sin(θ/2) = 150 N at θ = 60°, which the knee reaches where 70°·(1 − e^(−1.5·t))
    // = 60°: t = ln 7 / 1.5 = 1.2973 s; the report's instant is the first 1 ms sample past it.
    let scratch = Scratch::new("cuffs_undamped");
    let report = feasibility(&scratch, SCENARIO, &["--params", "d_cuff=0"]);
    let t = report["first_violation"]["t_s"].as_f64().unwrap();
    let crossing = 7f64.ln() / 1.5;
    assert!(t > crossing && t - crossing <= 0.001 + 1e-9, "{t} against {crossing}");
    assert!(shank_cuff_by_hand(t) > LIMIT && shank_cuff_by_hand(t - 0.001) <= LIMIT);
}

#[test]
fn a_scenarios_force_limit_or_a_smaller_misalignment_lets_the_squat_through() {
    let scratch = Scratch::new("cuffs_limits");
    let text = std::fs::read_to_string(SCENARIO).unwrap();
    let path = scratch.0.join("lenient.yaml");
    std::fs::write(
        &path,
        text.replace("coordinates:", "max_force: {shank_cuff: 200}\ncoordinates:"),
    )
    .unwrap();
    let lenient = feasibility(&scratch, &path.display().to_string(), &[]);
    assert_eq!(lenient["forces"]["shank_cuff"]["max_force_n"], 200.0);
    assert_eq!(lenient["feasible"], true, "{}", lenient["first_violation"]);
    // Half the misalignment, half the force: the peak (at the end) is under the limit.
    let aligned = feasibility(&scratch, SCENARIO, &["--params", "knee_misalignment=0.005"]);
    let peak = aligned["forces"]["shank_cuff"]["peak_force_n"].as_f64().unwrap();
    let full = feasibility(&scratch, SCENARIO, &[]);
    let full_peak = full["forces"]["shank_cuff"]["peak_force_n"].as_f64().unwrap();
    assert!((peak - full_peak / 2.0).abs() < 1e-6 * full_peak, "{peak} against {full_peak}");
    assert_eq!(aligned["feasible"], true);
    // A limit for a force element the model does not have is refused at its line.
    std::fs::write(&path, text.replace("coordinates:", "max_force: {hip_cuff: 200}\ncoordinates:"))
        .unwrap();
    let output = exo(&["feasibility", MODEL, "--scenario", &path.display().to_string(), "--json"]);
    assert_eq!(output.status.code(), Some(1));
    let error = &json(&output)["errors"][0];
    assert!(error["message"].as_str().unwrap().contains("hip_cuff"), "{error}");
}

#[test]
fn exo_eval_gives_each_cuffs_force_on_the_limb() {
    // The knee bent by 60° (shanks at 70°, thighs at 130°) and at rest: the shank cuff's gap is
    // δ·(u_thigh − u_shank), and the cuff pulls the wearer's shank towards the exoskeleton's
    // point with k times it, in world axes (its frame only turns K, which is isotropic).
    let (shank, thigh) = (70f64.to_radians(), 130f64.to_radians());
    let q = format!(
        "y_o=0.08,phi1={shank},phi2={thigh},phi3=pi/2,phi_exo_shank={shank},phi_exo_thigh={thigh}"
    );
    let output = exo(&["eval", MODEL, "--q", &q, "--json"]);
    assert!(output.status.success(), "{}", String::from_utf8_lossy(&output.stderr));
    let forces = &json(&output)["forces"];
    let gap = [DELTA * (thigh.cos() - shank.cos()), DELTA * (thigh.sin() - shank.sin())];
    for axis in 0..2 {
        let got = forces["shank_cuff"][axis].as_f64().unwrap();
        assert!((got - K * gap[axis]).abs() < 1e-9, "{axis}: {got} against {}", K * gap[axis]);
        assert!(forces["thigh_cuff"][axis].as_f64().unwrap().abs() < 1e-9);
    }
}
