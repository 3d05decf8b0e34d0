//! Closed loops through the command line, on the four-bar knee orthosis: `exo check` names
//! the coordinates a scenario leaves to the loops and refuses a pose where a loop is open,
//! with the values that close it; the squat's scenario runs with the links' angles solved at
//! every instant, which a hand computation of the four-bar's pivots from the CSV confirms; the
//! pin forces reported are those of the CSV; a scenario that leaves the wrong number of
//! coordinates is refused at its `coordinates`; `exo draw` marks the pin.

mod support;

use support::cli::{Scratch, exo, json};

const MODEL: &str = "model-spec/models/four_bar_knee_orthosis.yaml";
const SCENARIO: &str = "model-spec/scenarios/four_bar_squat.yaml";

#[test]
fn exo_check_names_the_coordinates_left_to_the_loop_and_the_values_that_close_it() {
    let output = exo(&["check", MODEL, "--json"]);
    assert!(output.status.success(), "{}", String::from_utf8_lossy(&output.stderr));
    let summary = json(&output);
    assert_eq!(summary["loops"], serde_json::json!(["four_bar"]));
    assert_eq!(summary["coordinates_left_to_loops"], serde_json::json!(["phi_front", "phi_rear"]));
    let gap = &summary["loop_details"][0]["gap_m"];
    assert!(gap[0].as_f64().unwrap().abs() < 1e-15 && gap[1].as_f64().unwrap().abs() < 1e-15);
    // The stance phase: 8 coordinates, the flat foot's 3 constraints and the loop's 2.
    assert_eq!(summary["phase_details"][0]["constraints"], 5);
    assert_eq!(summary["phase_details"][0]["degrees_of_freedom"], 3);

    // The rear link turned by 0.03 rad opens the loop by 1.2 mm.
    let open = exo(&["check", MODEL, "--q", "phi_rear=pi/2+0.03", "--json"]);
    assert_eq!(open.status.code(), Some(1));
    let error = &json(&open)["errors"][0];
    assert_eq!(error["code"], "loop_not_closed", "{error}");
    assert_eq!(error["line"], 154, "at the loop's key");
    let hint = error["hint"].as_str().unwrap();
    // The hint's values close the loop again: given back, the check passes.
    let values: Vec<String> = ["phi_front", "phi_rear"]
        .iter()
        .map(|name| {
            let after = hint.split(&format!("{name} = ")).nth(1).expect("the name in the hint");
            let number = after.split(' ').next().unwrap();
            format!("{name}={number}")
        })
        .collect();
    let closed = exo(&["check", MODEL, "--q", &values.join(","), "--json"]);
    assert!(closed.status.success(), "{}", String::from_utf8_lossy(&closed.stdout));
    let gap = &json(&closed)["loop_details"][0]["gap_m"];
    assert!(gap[0].as_f64().unwrap().hypot(gap[1].as_f64().unwrap()) < 1e-9, "{gap}");
}

/// The gap of the four-bar, by hand from the model file's numbers (height 1.75 m, so the
/// shank is 0.4305 m): the rear link's tip and the thighs' rear pivot in the world.
fn gap_by_hand(phi1: f64, front: f64, rear: f64, phi2: f64) -> f64 {
    let rotate = |angle: f64, [x, y]: [f64; 2]| {
        [angle.cos() * x - angle.sin() * y, angle.sin() * x + angle.cos() * y]
    };
    let add = |a: [f64; 2], b: [f64; 2]| [a[0] + b[0], a[1] + b[1]];
    let shank = 0.246 * 1.75;
    let front_pivot = rotate(phi1, [shank, -0.015]);
    let rear_pivot = rotate(phi1, [shank, 0.015]);
    let front_tip = add(front_pivot, rotate(front, [0.045, 0.010]));
    let rear_tip = add(rear_pivot, rotate(rear, [0.040, -0.010]));
    let thigh_pivot = add(front_tip, rotate(phi2, [-0.005, 0.010]));
    (thigh_pivot[0] - rear_tip[0]).hypot(thigh_pivot[1] - rear_tip[1])
}

#[test]
fn the_squat_solves_the_links_at_every_instant_and_reports_the_pin_forces_of_its_csv() {
    let scratch = Scratch::new("loops_squat");
    let out = scratch.0.display().to_string();
    let output = exo(&["feasibility", MODEL, "--scenario", SCENARIO, "--json", "--out", &out]);
    assert!(output.status.success(), "{}", String::from_utf8_lossy(&output.stderr));
    let report = json(&output);
    let csv = std::fs::read_to_string(scratch.0.join("motion.csv")).unwrap();
    let header: Vec<&str> = csv.lines().next().unwrap().split(',').collect();
    let column = |name: &str| header.iter().position(|h| *h == name).expect(name);
    let [phi1, front, rear, phi2, r_x, r_y] =
        ["phi1_deg", "phi_front_deg", "phi_rear_deg", "phi2_deg", "R_x_n", "R_y_n"].map(column);
    assert_eq!(header[column("y_o_m")], "y_o_m", "a length in metres");
    let (mut worst_gap, mut largest_force, mut rows) = (0.0f64, 0.0f64, 0);
    let mut link_range = (f64::INFINITY, f64::NEG_INFINITY);
    for line in csv.lines().skip(1) {
        let cells: Vec<f64> = line.split(',').map(|c| c.parse().unwrap()).collect();
        let angle = |k: usize| cells[k].to_radians();
        worst_gap = worst_gap.max(gap_by_hand(angle(phi1), angle(front), angle(rear), angle(phi2)));
        largest_force = largest_force.max(cells[r_x].hypot(cells[r_y]));
        link_range = (link_range.0.min(cells[rear]), link_range.1.max(cells[rear]));
        rows += 1;
    }
    assert_eq!(rows, 4001);
    // Newton stops within 1e-12 m on each axis; the CSV's degrees round-trip the angles.
    assert!(worst_gap < 2e-12, "the loop is {worst_gap:e} m open somewhere");
    // The rear link turns as the knee bends (the links are solved, not held).
    assert!(link_range.1 - link_range.0 > 10.0, "{link_range:?}");
    let pin = &report["loops"]["four_bar"];
    let peak = pin["peak_force_n"].as_f64().unwrap();
    assert!(
        (peak - largest_force).abs() <= 1e-9 * peak,
        "{peak} against the CSV's {largest_force}"
    );
    assert!(pin["rms_force_n"].as_f64().unwrap() <= peak);
    assert!(scratch.0.join("loop_forces.svg").exists());
}

#[test]
fn a_scenario_that_prescribes_a_coordinate_the_loop_determines_is_refused_at_its_coordinates() {
    let scratch = Scratch::new("loops_scenario");
    let text = std::fs::read_to_string(SCENARIO).unwrap();
    let over = text.replace("  phi3:", "  phi_rear: {held: pi/2}\n  phi3:");
    let path = scratch.0.join("over.yaml");
    std::fs::write(&path, &over).unwrap();
    let output = exo(&["feasibility", MODEL, "--scenario", &path.display().to_string(), "--json"]);
    assert_eq!(output.status.code(), Some(1));
    let error = &json(&output)["errors"][0];
    // At the block's first law, the line after `coordinates:`.
    let line = over.lines().position(|l| l.starts_with("coordinates:")).unwrap() + 2;
    assert_eq!(error["line"], line, "{error}");
    let message = error["message"].as_str().unwrap();
    assert!(message.contains("leaves 1 (phi_front)"), "{message}");
    assert!(error["hint"].as_str().unwrap().contains("exo check"), "{error}");
}

#[test]
fn exo_draw_marks_the_pin_at_both_of_its_points() {
    let scratch = Scratch::new("loops_draw");
    let file = scratch.0.join("knee.svg");
    let output = exo(&["draw", MODEL, "--out", &file.display().to_string()]);
    assert!(output.status.success(), "{}", String::from_utf8_lossy(&output.stderr));
    let svg = std::fs::read_to_string(&file).unwrap();
    let mark = svg.split(r#"<g class="loop" data-name="four_bar""#).nth(1).expect("a loop mark");
    let number = |key: &str| -> f64 {
        let rest = mark.split(&format!(r#"{key}=""#)).nth(1).unwrap();
        rest.split('"').next().unwrap().parse().unwrap()
    };
    // At the reference pose (standing) the pin is the rear link's tip, 5 mm behind the shank's
    // axis and 4 cm above the rear pivot, 8 cm + 0.4305 m above the floor.
    let (x, y) = (number("data-x1"), number("data-y1"));
    assert!((x + 0.005).abs() < 1e-12 && (y - (0.08 + 0.246 * 1.75 + 0.040)).abs() < 1e-12);
    assert!((number("data-x2") - x).abs() < 1e-12 && (number("data-y2") - y).abs() < 1e-12);
}

/// `exo check --json` of a small model: a gravity `g` and a length `l`, then `rest` (the
/// coordinates, bodies, loops and phases); it must pass.
fn check_small_model(name: &str, rest: &str) -> serde_json::Value {
    let scratch = Scratch::new(&format!("loops_{name}"));
    let path = scratch.0.join(format!("{name}.yaml"));
    let head = "gravity: [0, -g]\nparameters:\n  g: {value: 9.81, unit: m/s^2}\n  l: {value: 0.5, unit: m}\n";
    std::fs::write(&path, format!("name: {name}\n{head}{rest}")).unwrap();
    let output = exo(&["check", &path.display().to_string(), "--json"]);
    assert!(output.status.success(), "{}", String::from_utf8_lossy(&output.stdout));
    json(&output)
}

#[test]
fn exo_check_warns_when_a_loop_leaves_a_phase_without_freedom() {
    // Two bars pinned at the origin and to each other, the second's tip pinned to the
    // ground: a triangle, rigid, at the reference pose (60° and −60°: an equilateral one).
    let summary = check_small_model(
        "triangle",
        r#"coordinates:
  a: {kind: angle, measured_from: horizontal, positive: counterclockwise, reference: pi/3}
  b: {kind: angle, measured_from: horizontal, positive: counterclockwise, reference: -pi/3}
bodies:
  first: {parent: ground, at: [0, 0], angle: a, mass: 1, inertia: 0.02, com: [l/2, 0], points: {tip: [l, 0]}}
  second: {parent: first, at: tip, angle: b, mass: 1, inertia: 0.02, com: [l/2, 0], points: {tip: [l, 0]}}
loops:
  base: {bodies: [ground, second], at: [[l, 0], tip], reactions: {x: P_x, y: P_y}}
phases:
  free: []
"#,
    );
    assert_eq!(summary["phase_details"][0]["degrees_of_freedom"], 0);
    let warning = summary["warnings"]
        .as_array()
        .unwrap()
        .iter()
        .find(|w| w["code"] == "no_degrees_of_freedom")
        .expect("a warning");
    assert!(warning["message"].as_str().unwrap().contains("and the loops"), "{warning}");
    assert_eq!(summary["coordinates_left_to_loops"], serde_json::json!(["a", "b"]));
}

#[test]
fn a_loop_on_a_joint_the_tree_already_has_is_a_warning_not_an_error() {
    // A bar pinned at the origin, and a loop pinning it there again: both of the loop's rows
    // are zero, so no coordinate can be left to it.
    let summary = check_small_model(
        "redundant",
        r#"coordinates:
  a: {kind: angle, measured_from: horizontal, positive: counterclockwise}
bodies:
  bar: {parent: ground, at: [0, 0], angle: a, mass: 1, inertia: 0.02, com: [l/2, 0], points: {tip: [l, 0]}}
loops:
  again: {bodies: [ground, bar], at: [[0, 0], [0, 0]], reactions: {x: P_x, y: P_y}}
phases:
  free: []
"#,
    );
    let codes: Vec<&str> = summary["warnings"]
        .as_array()
        .unwrap()
        .iter()
        .map(|w| w["code"].as_str().unwrap())
        .collect();
    assert!(
        codes.contains(&"dependent_loops") && codes.contains(&"dependent_contacts"),
        "{codes:?}"
    );
    assert_eq!(summary["coordinates_left_to_loops"], serde_json::json!([]));
}

#[test]
fn a_scenario_that_drives_the_linkage_apart_is_an_error_at_its_coordinates() {
    // Prescribing the front link and turning it forward by 1.8 rad takes its tip beyond
    // what the rear link and the thighs' two pivots can reach together.
    let scratch = Scratch::new("loops_apart");
    let path = scratch.0.join("apart.yaml");
    std::fs::write(
        &path,
        "model: four_bar_knee_orthosis\nphase: stance\ncontact: floor\nduration_s: 2\nstep_s: 0.01\ncoordinates:\n  x_o: {held: 0}\n  y_o: {held: 0.08}\n  phi0: {held: 0}\n  phi1: {held: pi/2}\n  phi_front: {approach: {from: pi/2, to: pi/2 - 1.8, rate: 2}}\n  phi3: {held: pi/2}\n",
    )
    .unwrap();
    let output = exo(&["feasibility", MODEL, "--scenario", &path.display().to_string(), "--json"]);
    assert_eq!(output.status.code(), Some(1));
    let error = &json(&output)["errors"][0];
    assert_eq!(error["line"], 7, "{error}");
    let message = error["message"].as_str().unwrap();
    assert!(message.contains("cannot close at t = "), "{message}");
    assert!(error["hint"].as_str().unwrap().contains("exo check"), "{error}");
}
