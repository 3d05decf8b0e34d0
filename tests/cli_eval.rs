//! `exo eval` and `exo derive --format rust` as a user runs them.

mod support;

use support::cli::{exo, json};

#[test]
fn eval_upright_at_rest_gives_the_weight_as_normal_force() {
    // All links vertical (phi = 90°) and at rest: N = (m0 + 2m1 + m)·g = 56·9.81, no friction
    // force, no friction moment, no torques (gravity has no lever arm).
    let output = exo(&[
        "eval",
        "model-spec/models/garcia2023_exoskeleton.yaml",
        "--phase",
        "stance",
        "--q",
        "phi1=pi/2,phi2=pi/2,phi3=pi/2",
        "--json",
    ]);
    assert!(output.status.success(), "{}", String::from_utf8_lossy(&output.stderr));
    let result = json(&output);
    for key in ["coordinates", "mass_matrix", "bias", "input_map", "reactions"] {
        assert!(result.get(key).is_some(), "no `{key}`");
    }
    assert_eq!(result["coordinates"][3], "phi1");
    assert!((result["reactions"]["N"].as_f64().unwrap() - 56.0 * 9.81).abs() < 1e-9);
    assert!(result["reactions"]["F_TP"].as_f64().unwrap().abs() < 1e-9);
    assert!(result["reactions"]["M_TP"].as_f64().unwrap().abs() < 1e-9);
    // M[x_o][x_o] is the total mass.
    assert!((result["mass_matrix"][0][0].as_f64().unwrap() - 56.0).abs() < 1e-12);
}

#[test]
fn eval_takes_parameters_and_explains_bad_flags() {
    let output = exo(&[
        "eval",
        "model-spec/models/lavrovsky2014_biped.yaml",
        "--params",
        "m_load=50",
        "--json",
    ]);
    assert!((json(&output)["mass_matrix"][0][0].as_f64().unwrap() - 136.4).abs() < 1e-9);
    let output = exo(&["eval", "model-spec/models/lavrovsky2014_biped.yaml", "--phase", "hopping"]);
    assert_eq!(output.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&output.stderr).contains("single_support"));
    // A model file with no compiled code is interpreted, and says so.
    let output = exo(&["eval", "tests/models/fixture_base.yaml"]);
    assert!(output.status.success(), "{}", String::from_utf8_lossy(&output.stderr));
    assert!(String::from_utf8_lossy(&output.stderr).contains("interpreted"));
    let output = exo(&["eval", "tests/models/fixture_base.yaml", "--backend", "compiled"]);
    assert_eq!(output.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&output.stderr).contains("has no compiled code"));
}

#[test]
fn derive_prints_the_generated_module() {
    let output = exo(&["derive", "model-spec/models/knee_ankle_orthosis.yaml", "--format", "rust"]);
    let text = String::from_utf8_lossy(&output.stdout);
    assert!(
        text.starts_with("// Generated from model-spec/models/knee_ankle_orthosis.yaml (sha256 "),
        "{}",
        &text[..100.min(text.len())]
    );
    assert!(text.contains("pub fn mass_matrix("));
}

#[test]
fn torque_limits_upright_at_rest_bound_the_ankle_torque_by_the_foot() {
    // Upright and at rest with the foot held, the friction moment is the ankle torque
    // (M_TP = M1) and N is the weight whatever the torques: |M1| <= a·N = 0.1·56·9.81.
    let output = exo(&[
        "eval",
        "model-spec/models/garcia2023_exoskeleton.yaml",
        "--phase",
        "stance",
        "--q",
        "phi1=pi/2,phi2=pi/2,phi3=pi/2",
        "--torque-limits",
        "--json",
    ]);
    assert!(output.status.success(), "{}", String::from_utf8_lossy(&output.stderr));
    let limits = json(&output)["torque_limits"].as_array().expect("limits").clone();
    let find = |condition: &str| {
        limits
            .iter()
            .find(|l| l["condition"] == condition)
            .unwrap_or_else(|| panic!("no `{condition}`"))
            .clone()
    };
    let tipping = find("floor: M <= a*N");
    assert!((tipping["bound"].as_f64().unwrap() - 0.1 * 56.0 * 9.81).abs() < 1e-9);
    assert!((tipping["coefficients"]["M1"].as_f64().unwrap() - 1.0).abs() < 1e-12);
    assert!(tipping["coefficients"]["M2"].as_f64().unwrap().abs() < 1e-12);
    let lift_off = find("floor: N >= 0");
    assert!((lift_off["bound"].as_f64().unwrap() - 56.0 * 9.81).abs() < 1e-9);
    assert_eq!(limits.len(), 5);
}

/// τ at the state as `eval --json` prints it with `--derivatives`.
fn inverse_dynamics(model: &str, q: &str, qd: &str, qdd: &str, params: &str) -> serde_json::Value {
    let mut args =
        vec!["eval", model, "--q", q, "--qd", qd, "--qdd", qdd, "--derivatives", "--json"];
    if !params.is_empty() {
        args.extend(["--params", params]);
    }
    let output = exo(&args);
    assert!(output.status.success(), "{}", String::from_utf8_lossy(&output.stderr));
    json(&output)
}

fn numbers(value: &serde_json::Value) -> Vec<f64> {
    value.as_array().expect("a list").iter().map(|v| v.as_f64().expect("a number")).collect()
}

/// `eval --derivatives`: τ is M·q̈ + h from the same output, and its derivatives agree with
/// differences of τ from reruns: τ is quadratic in q̇, so a central difference in q̇ is exact
/// but for rounding; in q and in a parameter, Richardson's extrapolation of two central
/// differences is accurate to about 1e-9 here.
#[test]
fn eval_derivatives_agree_with_reruns_of_eval() {
    let model = "model-spec/models/garcia2023_exoskeleton.yaml";
    let (q, qdd) = ("phi1=1.2,phi2=1.7,phi3=1.4", "phi1=0.3,phi2=-0.4,phi3=0.2,x_o=0.1");
    let qd_at = |rate: f64| format!("phi1={rate},phi2=-0.8,phi3=0.5");
    let at = inverse_dynamics(model, q, &qd_at(0.6), qdd, "");
    let tau = numbers(&at["inverse_dynamics"]);
    let coordinates: Vec<&str> =
        at["coordinates"].as_array().unwrap().iter().map(|c| c.as_str().unwrap()).collect();
    let phi1 = coordinates.iter().position(|c| *c == "phi1").expect("phi1");
    // τ = M·q̈ + h.
    let accelerations = [("phi1", 0.3), ("phi2", -0.4), ("phi3", 0.2), ("x_o", 0.1)];
    let qdd_vector: Vec<f64> = coordinates
        .iter()
        .map(|c| accelerations.iter().find(|(name, _)| name == c).map_or(0.0, |(_, v)| *v))
        .collect();
    for (i, value) in tau.iter().enumerate() {
        let row = numbers(&at["mass_matrix"][i]);
        let expected: f64 = row.iter().zip(&qdd_vector).map(|(m, a)| m * a).sum::<f64>()
            + at["bias"][i].as_f64().unwrap();
        assert!((value - expected).abs() < 1e-9, "τ[{i}] = {value}, M·q̈ + h = {expected}");
    }
    // ∂τ/∂φ̇1 against a central difference.
    let (up, down) = (
        numbers(&inverse_dynamics(model, q, &qd_at(0.6 + 0.5), qdd, "")["inverse_dynamics"]),
        numbers(&inverse_dynamics(model, q, &qd_at(0.6 - 0.5), qdd, "")["inverse_dynamics"]),
    );
    for i in 0..tau.len() {
        let by_difference = (up[i] - down[i]) / 1.0;
        let ours = at["d_inverse_dynamics_dqd"][i][phi1].as_f64().unwrap();
        assert!((ours - by_difference).abs() < 1e-9, "∂τ{i}/∂φ̇1: {ours} against {by_difference}");
    }
    // dτ/dm (the upper body's mass, a given parameter that derived ones use) and ∂τ/∂φ1
    // against Richardson-extrapolated central differences.
    let richardson = |f: &dyn Fn(f64) -> Vec<f64>, step: f64| -> Vec<f64> {
        let central = |h: f64| -> Vec<f64> {
            f(h).iter().zip(f(-h)).map(|(a, b)| (a - b) / (2.0 * h)).collect()
        };
        let (coarse, fine) = (central(step), central(step / 2.0));
        coarse.iter().zip(fine).map(|(c, f)| (4.0 * f - c) / 3.0).collect()
    };
    let mass: f64 = 40.0;
    let by_mass = richardson(
        &|h| {
            let params = format!("m={}", mass + h);
            numbers(&inverse_dynamics(model, q, &qd_at(0.6), qdd, &params)["inverse_dynamics"])
        },
        0.01,
    );
    let ours = numbers(&at["d_inverse_dynamics_dparams"]["m"]);
    for i in 0..tau.len() {
        assert!(
            (ours[i] - by_mass[i]).abs() < 1e-7,
            "dτ{i}/dm: {} against {}",
            ours[i],
            by_mass[i]
        );
    }
    let by_angle = richardson(
        &|h| {
            let q = format!("phi1={},phi2=1.7,phi3=1.4", 1.2 + h);
            numbers(&inverse_dynamics(model, &q, &qd_at(0.6), qdd, "")["inverse_dynamics"])
        },
        1e-3,
    );
    for i in 0..tau.len() {
        let ours = at["d_inverse_dynamics_dq"][i][phi1].as_f64().unwrap();
        assert!((ours - by_angle[i]).abs() < 1e-7, "∂τ{i}/∂φ1: {ours} against {}", by_angle[i]);
    }
}

/// With `--phase`, the reactions' and torques' derivatives: paper A's stance has its loads in
/// closed form, linear in q̈, so a rerun with one acceleration changed moves each load by
/// exactly its `dqdd` entry times the change; the held foot's coordinates are not read.
/// With `--torques`, the linearisation: the rows of q are [0, I].
#[test]
fn eval_phase_derivatives_agree_with_a_rerun_and_the_linearisation_has_its_shape() {
    let model = "model-spec/models/garcia2023_exoskeleton.yaml";
    let run = |qdd: &str| {
        let output = exo(&[
            "eval",
            model,
            "--phase",
            "stance",
            "--q",
            "phi1=1.2,phi2=1.7,phi3=1.4",
            "--qd",
            "phi1=0.6,phi3=-0.3",
            "--qdd",
            qdd,
            "--derivatives",
            "--torques",
            "M1=10,M3=-2",
            "--json",
        ]);
        assert!(output.status.success(), "{}", String::from_utf8_lossy(&output.stderr));
        json(&output)
    };
    let (at, moved) = (run("phi2=-0.4"), run("phi2=0.6"));
    let coordinates: Vec<&str> =
        at["coordinates"].as_array().unwrap().iter().map(|c| c.as_str().unwrap()).collect();
    let phi2 = coordinates.iter().position(|c| *c == "phi2").unwrap();
    let phi0 = coordinates.iter().position(|c| *c == "phi0").unwrap();
    for (kind, values) in [("d_reactions", "reactions"), ("d_torques", "torques")] {
        let loads = at[values].as_object().unwrap();
        assert_eq!(at[kind].as_object().unwrap().len(), loads.len(), "a {kind} entry per load");
        for (name, value) in loads {
            let derivatives = &at[kind][name];
            let slope = derivatives["dqdd"][phi2].as_f64().unwrap();
            let change = moved[values][name].as_f64().unwrap() - value.as_f64().unwrap();
            assert!((change - slope * 1.0).abs() < 1e-9, "{name}: {change} against {slope}");
            assert_eq!(derivatives["dq"][phi0].as_f64(), Some(0.0), "{name}: the held foot");
            let parameters = derivatives["dparams"].as_object().unwrap();
            assert!(parameters.contains_key("m") && parameters.contains_key("l"), "{name}");
        }
    }
    let linear = &at["linearization"];
    let n = coordinates.len();
    assert_eq!(linear["A"].as_array().unwrap().len(), 2 * n);
    assert_eq!(linear["B"][0].as_array().unwrap().len(), 3);
    assert_eq!(linear["eigenvalues"].as_array().unwrap().len(), 2 * n);
    for i in 0..n {
        for j in 0..2 * n {
            let expected = if j == n + i { 1.0 } else { 0.0 };
            assert_eq!(linear["A"][i][j].as_f64(), Some(expected), "A[{i}][{j}]");
        }
    }
}

#[test]
fn eval_torques_need_a_phase_and_derivatives() {
    let output =
        exo(&["eval", "model-spec/models/garcia2023_exoskeleton.yaml", "--torques", "M1=1"]);
    assert_eq!(output.status.code(), Some(2));
    let stderr = String::from_utf8_lossy(&output.stderr);
    assert!(
        stderr.contains("--torques") && stderr.contains("--phase and --derivatives"),
        "{stderr}"
    );
}

#[test]
fn an_upright_exoskeleton_landing_flat_stops_with_its_momentum_as_the_impulse() {
    // Paper A's exoskeleton, every link vertical, falling at 0.5 m/s onto a flat foot: the
    // foot's constraints stop every point, so the whole 56 kg momentum, 28 N·s, is the normal
    // impulse, nothing is left moving and the whole ½·56·0.5² = 7 J is lost.
    let args = |qd: &'static str| {
        [
            "eval",
            "model-spec/models/garcia2023_exoskeleton.yaml",
            "--q",
            "phi1=pi/2,phi2=pi/2,phi3=pi/2",
            "--qd",
            qd,
            "--impact",
            "flight:stance",
            "--json",
        ]
    };
    let output = exo(&args("y_o=-0.5"));
    assert!(output.status.success(), "{}", String::from_utf8_lossy(&output.stderr));
    let impact = json(&output)["impact"].clone();
    assert!((impact["impulses"]["N"].as_f64().unwrap() - 28.0).abs() < 1e-10, "{impact}");
    assert!((impact["energy_loss_j"].as_f64().unwrap() - 7.0).abs() < 1e-10);
    assert!(numbers(&impact["qd_after"]).iter().all(|v| v.abs() < 1e-12));
    assert_eq!(impact["feasible"], serde_json::Value::Bool(true));
    // Rising off the floor, the foot would have to pull it: the switch fails.
    let output = exo(&args("y_o=0.5"));
    let impact = json(&output)["impact"].clone();
    assert_eq!(impact["feasible"], serde_json::Value::Bool(false));
    assert_eq!(impact["failures"][0]["contact"], "floor");
    // A switch not written FROM:TO, and rates that break the phase before, are errors.
    let mut bad = args("y_o=-0.5");
    bad[7] = "flight-stance";
    let said = |output: &std::process::Output| {
        format!(
            "{}{}",
            String::from_utf8_lossy(&output.stdout),
            String::from_utf8_lossy(&output.stderr)
        )
    };
    let output = exo(&bad);
    assert_eq!(output.status.code(), Some(2));
    assert!(said(&output).contains("FROM:TO"), "{}", said(&output));
    bad[7] = "stance:stance";
    let output = exo(&bad);
    assert!(!output.status.success());
    assert!(said(&output).contains("break phase `stance`"), "{}", said(&output));
}
