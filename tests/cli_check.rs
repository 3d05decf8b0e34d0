//! `exo check` as a user runs it: summaries, `--json` keys, and errors with exit code 1.

mod support;

use support::cli::{exo, json};

#[test]
fn check_json_has_the_public_keys() {
    let output = exo(&["check", "model-spec/models/garcia2023_exoskeleton.yaml", "--json"]);
    assert!(output.status.success());
    let summary = json(&output);
    assert_eq!(summary["name"], "garcia2023_exoskeleton");
    assert_eq!(
        summary["coordinates"],
        serde_json::json!(["x_o", "y_o", "phi0", "phi1", "phi2", "phi3"])
    );
    assert_eq!(summary["bodies"], serde_json::json!(["foot", "shin", "thigh", "upper_body"]));
    assert_eq!(summary["phases"]["stance"], 3);
    assert_eq!(summary["phases"]["flight"], 6);
    assert_eq!(summary["total_mass_kg"], 56.0);
}

#[test]
fn check_reports_paper_b_mass_per_load_and_takes_parameter_overrides() {
    let output = exo(&["check", "model-spec/models/lavrovsky2014_biped.yaml", "--json"]);
    let summary = json(&output);
    let mass = |variant: &str| summary["variants"][variant]["total_mass_kg"].as_f64().unwrap();
    assert!((mass("load_100kg") - 186.4).abs() < 1e-9);
    assert!((mass("load_75kg") - 161.4).abs() < 1e-9);
    assert!((mass("load_50kg") - 136.4).abs() < 1e-9);
    let output = exo(&[
        "check",
        "model-spec/models/lavrovsky2014_biped.yaml",
        "--json",
        "--params",
        "m_load=60",
    ]);
    assert!((json(&output)["total_mass_kg"].as_f64().unwrap() - 146.4).abs() < 1e-9);
}

#[test]
fn check_text_summary_names_what_a_user_looks_for() {
    let output = exo(&[
        "check",
        "model-spec/models/garcia2023_exoskeleton.yaml",
        "--q",
        "phi1=0,phi2=0,phi3=0",
    ]);
    let text = String::from_utf8_lossy(&output.stdout);
    assert!(text.contains("total mass 56.000 kg"), "{text}");
    // All links horizontal: the centre of mass is 63/56 = 1.125 m ahead of the ankle, at its height.
    assert!(text.contains("x = 1.1250 m, y = 0.0000 m"), "{text}");
    assert!(text.contains("stance") && text.contains("3 degrees of freedom"), "{text}");
}

#[test]
fn check_json_errors_have_message_line_column_and_hint() {
    let output = exo(&["check", "tests/models/fail/many_errors.yaml", "--json"]);
    assert_eq!(output.status.code(), Some(1));
    let report = json(&output);
    let errors = report["errors"].as_array().expect("an errors list");
    assert_eq!(errors.len(), 4);
    let first = &errors[0];
    assert_eq!((first["line"].as_u64(), first["column"].as_u64()), (Some(25), Some(21)));
    assert!(first["message"].as_str().unwrap().contains("`offset`"));
    assert!(first["hint"].is_string());
}

#[test]
fn check_shows_the_offending_line_to_a_person() {
    let output = exo(&["check", "tests/models/fail/unknown_key.yaml"]);
    assert_eq!(output.status.code(), Some(1));
    let text = String::from_utf8_lossy(&output.stderr);
    assert!(text.contains("inertai: I_shank"), "{text}");
    assert!(text.contains("did you mean `inertia`?"), "{text}");
    assert!(text.contains("1 error in tests/models/fail/unknown_key.yaml"), "{text}");
}

#[test]
fn bad_flags_and_missing_files_are_errors_not_panics() {
    let output = exo(&["check", "model-spec/models/garcia2023_exoskeleton.yaml", "--q", "phi9=1"]);
    assert_eq!(output.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&output.stderr).contains("`phi9` is not a coordinate"));
    let output = exo(&["check", "no/such/model.yaml", "--json"]);
    assert_eq!(output.status.code(), Some(1));
    let error = &json(&output)["errors"][0];
    assert_eq!(
        (error["code"].as_str(), json(&output)["file"].as_str()),
        (Some("io"), Some("no/such/model.yaml"))
    );
    assert!(error["message"].as_str().unwrap().contains("cannot be read"), "{error}");
}

#[test]
fn check_warns_about_a_singular_mass_matrix_and_names_the_coordinates() {
    // `psi` turns a massless frame that carries nothing: its row of M is zero.
    let output = exo(&["check", "generated/tests/models/massless_frame.yaml", "--json"]);
    assert!(output.status.success(), "a warning does not fail the check");
    let warnings = json(&output)["warnings"].as_array().expect("warnings").clone();
    assert_eq!(warnings.len(), 1, "{warnings:?}");
    assert_eq!(warnings[0]["code"], "singular_mass_matrix");
    let message = warnings[0]["message"].as_str().expect("a message");
    assert!(message.contains("`psi`") && !message.contains("`theta`"), "{message}");
    // Two coordinates that move the same mass the same way: M = m·[[1, 1], [1, 1]] is
    // singular along x − s although neither row is zero.
    let scratch = support::cli::Scratch::new("check-singular");
    let file = scratch.0.join("sliders.yaml");
    std::fs::write(
        &file,
        "name: sliders\ngravity: [0, -9.81]\ncoordinates:\n  x: {kind: length}\n  s: {kind: length}\n\
         bodies:\n  block: {parent: ground, at: [x + s, 0], angle: 0, mass: 2, inertia: 0.1}\n",
    )
    .expect("writes the model");
    let output = exo(&["check", &file.display().to_string()]);
    let text = String::from_utf8_lossy(&output.stdout);
    assert!(output.status.success(), "{}", String::from_utf8_lossy(&output.stderr));
    assert!(text.contains("warning[singular_mass_matrix]"), "{text}");
    assert!(text.contains("·x") && text.contains("·s"), "{text}");
    // The papers' models have regular mass matrices at their reference poses.
    for model in ["garcia2023_exoskeleton", "lavrovsky2014_biped", "knee_ankle_orthosis"] {
        let output = exo(&["check", &format!("model-spec/models/{model}.yaml"), "--json"]);
        assert_eq!(json(&output)["warnings"], serde_json::json!([]), "{model}");
    }
}

#[test]
fn setting_a_derived_parameter_is_refused_by_check_and_eval() {
    // `a` is derived (thigh_length/2): setting it would be silently overwritten, so both
    // commands refuse it and point at what to set instead.
    let model = "model-spec/models/lavrovsky2014_biped.yaml";
    let output = exo(&["check", model, "--params", "a=0.3"]);
    assert_eq!(output.status.code(), Some(2));
    let text = String::from_utf8_lossy(&output.stderr);
    assert!(text.contains("`a` is a derived parameter and cannot be set"), "{text}");
    let output = exo(&["eval", model, "--params", "a=0.3"]);
    assert_eq!(output.status.code(), Some(2));
    let text = String::from_utf8_lossy(&output.stderr);
    assert!(text.contains("`a` is not a given parameter of this model"), "{text}");
    assert!(text.contains("the given parameters are: g, thigh_length"), "{text}");
}

#[test]
fn a_parameter_override_obeys_the_rules_of_the_files_own_values() {
    // J = -100 kg·m² would print a mass matrix with a negative diagonal entry.
    let model = "model-spec/models/garcia2023_exoskeleton.yaml";
    for command in ["check", "eval"] {
        let output = exo(&[command, model, "--params", "J=-100", "--json"]);
        assert_eq!(output.status.code(), Some(2), "{command}");
        let error = &json(&output)["errors"][0];
        assert_eq!(
            (error["code"].as_str(), error["flag"].as_str()),
            (Some("flag"), Some("--params"))
        );
        let message = error["message"].as_str().unwrap();
        assert!(
            message.contains("inertia of body `upper_body`") && message.contains("-100"),
            "{message}"
        );
    }
}

#[test]
fn check_warns_about_dependent_coincident_and_immobilising_contacts() {
    // Two point contacts at the foot hold it twice (4 constraints, rank 2); a flat clamp on
    // the thigh and the foot's point leave nothing free (5 constraints, rank 4 = 4
    // coordinates).
    let base = std::fs::read_to_string("tests/models/fixture_base.yaml").expect("the fixture");
    let contacts = "contacts:\n  sole: {body: shank, point: foot, kind: point, reactions: {tangential: F, normal: N}}\n\
        \x20 sole2: {body: shank, point: foot, kind: point, reactions: {tangential: F2, normal: N2}}\n\
        \x20 clamp: {body: thigh, point: [0, 0], kind: flat, half_length: l, reactions: {tangential: F3, normal: N3, moment: M3}}\n\
        phases:\n  twice: [sole, sole2]\n  held: [clamp, sole]\n  stance: [sole]\n";
    let model = base[..base.find("contacts:").expect("a contacts section")].to_string() + contacts;
    let scratch = support::cli::Scratch::new("check-contacts");
    let file = scratch.0.join("contacts.yaml");
    std::fs::write(&file, model).expect("writes the model");
    let output = exo(&["check", &file.display().to_string(), "--json"]);
    assert!(output.status.success(), "{}", String::from_utf8_lossy(&output.stdout));
    let warnings: Vec<(String, String)> = json(&output)["warnings"]
        .as_array()
        .expect("warnings")
        .iter()
        .map(|w| {
            (w["code"].as_str().unwrap().to_string(), w["message"].as_str().unwrap().to_string())
        })
        .collect();
    let codes: Vec<&str> = warnings.iter().map(|(code, _)| code.as_str()).collect();
    assert_eq!(
        codes,
        [
            "dependent_contacts",
            "coincident_contacts",
            "dependent_contacts",
            "no_degrees_of_freedom"
        ],
        "{warnings:?}"
    );
    assert!(
        warnings[0].1.contains("phase `twice`")
            && warnings[0].1.contains("4 constraints")
            && warnings[0].1.contains("only 2")
    );
    assert!(warnings[1].1.contains("`sole` and `sole2`"));
    assert!(
        warnings[2].1.contains("phase `held`")
            && warnings[2].1.contains("5 constraints")
            && warnings[2].1.contains("only 4")
    );
    assert!(warnings[3].1.contains("phase `held`"));
}
