//! `exo draw` as a user runs it: every model file becomes an SVG that parses as XML, names
//! every body, reaction and angle coordinate, and writes only finite numbers; `--q` moves
//! the drawing; bad flags and poses out of reach of `f64` are errors that write nothing; and
//! paper A's geometry, read back from the SVG alone, is what the paper's lengths give.

mod support;

use exo_model_spec::model::{ContactKind, CoordinateKind};
use std::path::{Path, PathBuf};
use support::cli::{Scratch, exo, exo_in};

const PAPER_A: &str = "model-spec/models/garcia2023_exoskeleton.yaml";
const KNEE_ASSIST: &str = "examples/own_crate/models/knee_assist.yaml";

/// Every model file of model-spec and the example crate's, relative to the workspace root.
fn model_files() -> Vec<String> {
    let mut files: Vec<String> = exo_model_spec::load::model_files(Path::new("model-spec/models"))
        .expect("model-spec/models")
        .iter()
        .map(|path| path.display().to_string())
        .collect();
    assert!(files.len() >= 3, "the papers' models and the orthosis: {files:?}");
    files.push(KNEE_ASSIST.to_string());
    files
}

fn stderr(output: &std::process::Output) -> String {
    String::from_utf8_lossy(&output.stderr).into_owned()
}

/// Runs `exo draw MODEL --out SCRATCH/FILE.svg ARGS…` and returns the SVG it wrote.
fn draw(scratch: &Scratch, model: &str, file: &str, args: &[&str]) -> String {
    let out = scratch.0.join(file);
    let out_text = out.display().to_string();
    let mut all = vec!["draw", model, "--out", out_text.as_str()];
    all.extend(args);
    let output = exo(&all);
    assert!(output.status.success(), "exo draw {model}: {}", stderr(&output));
    let printed = String::from_utf8_lossy(&output.stdout);
    assert!(printed.contains(&out_text), "prints the path written: {printed}");
    std::fs::read_to_string(&out).expect("the SVG was written")
}

/// The text of every `<text>` element, trimmed.
fn texts(document: &roxmltree::Document<'_>) -> Vec<String> {
    document
        .descendants()
        .filter(|node| node.has_tag_name("text"))
        .map(|node| node.text().unwrap_or_default().trim().to_string())
        .collect()
}

/// Attributes that hold nothing but numbers; everything else may hold numbers among words.
const NUMERIC: [&str; 20] = [
    "x",
    "y",
    "x1",
    "y1",
    "x2",
    "y2",
    "cx",
    "cy",
    "r",
    "width",
    "height",
    "viewBox",
    "points",
    "stroke-width",
    "font-size",
    "data-x",
    "data-y",
    "data-mass",
    "data-metres",
    "fill-opacity",
];

/// Every number written into an attribute is finite. Rust writes a non-finite `f64` as `NaN`,
/// `inf` or `-inf`, all of which parse as `f64`, so each token of every attribute (split at
/// spaces and commas; path commands are letters) that parses is checked; the attributes in
/// [`NUMERIC`] must consist of numbers only.
fn assert_finite_numbers(document: &roxmltree::Document<'_>, model: &str) {
    let mut numbers = 0;
    for node in document.descendants().filter(|node| node.is_element()) {
        for attribute in node.attributes() {
            let tokens = attribute.value().split(|c: char| c.is_whitespace() || c == ',');
            for token in tokens.filter(|t| !t.is_empty()) {
                let parsed = token.parse::<f64>();
                if let Ok(value) = parsed {
                    assert!(
                        value.is_finite(),
                        "{model}: {}=\"{}\" on <{}>",
                        attribute.name(),
                        attribute.value(),
                        node.tag_name().name()
                    );
                    numbers += 1;
                }
                let whole_percent = attribute.value() == "100%";
                if NUMERIC.contains(&attribute.name()) && !whole_percent {
                    assert!(
                        parsed.is_ok(),
                        "{model}: `{token}` in {}=\"{}\" is not a number",
                        attribute.name(),
                        attribute.value()
                    );
                }
            }
        }
    }
    assert!(numbers > 100, "{model}: only {numbers} numbers");
}

/// The number in an attribute of an element.
fn number(node: roxmltree::Node<'_, '_>, attribute: &str) -> f64 {
    let text = node.attribute(attribute).unwrap_or_else(|| panic!("no {attribute}"));
    text.parse().unwrap_or_else(|e| panic!("{attribute}=\"{text}\": {e}"))
}

/// The joint circle of a body.
fn joint<'a, 'i>(document: &'a roxmltree::Document<'i>, body: &str) -> roxmltree::Node<'a, 'i> {
    document
        .descendants()
        .find(|n| n.attribute("class") == Some("joint") && n.attribute("data-body") == Some(body))
        .unwrap_or_else(|| panic!("no joint circle for {body}"))
}

/// Pixels per metre, from the scale bar: its length in pixels over its `data-metres`.
fn pixels_per_metre(document: &roxmltree::Document<'_>) -> f64 {
    let bar = document
        .descendants()
        .find(|n| n.attribute("class") == Some("scale-bar"))
        .expect("a scale bar");
    (number(bar, "x2") - number(bar, "x1")) / number(bar, "data-metres")
}

#[test]
fn every_model_is_drawn_with_its_names_and_only_finite_numbers() {
    let scratch = Scratch::new("draw-all");
    for file in model_files() {
        let model = exo_model_spec::load_file(Path::new(&file)).expect("the model loads");
        let svg = draw(&scratch, &file, &format!("{}.svg", model.name), &[]);
        let document = roxmltree::Document::parse(&svg)
            .unwrap_or_else(|e| panic!("{file}: not XML ({e}):\n{svg}"));
        assert_eq!(document.root_element().tag_name().name(), "svg");
        let texts = texts(&document);
        let mut expected: Vec<&str> = model.bodies.iter().map(|b| b.name.as_str()).collect();
        for contact in &model.contacts {
            expected.extend([contact.tangential.as_str(), contact.normal.as_str()]);
            if let ContactKind::Flat { moment, .. } = &contact.kind {
                expected.push(moment);
            }
        }
        expected.extend(
            model
                .coordinates
                .iter()
                .filter(|c| matches!(c.kind, CoordinateKind::Angle(_)))
                .map(|c| c.name.as_str()),
        );
        for name in expected {
            assert!(texts.iter().any(|t| t == name), "{file}: no text `{name}` in {texts:?}");
        }
        assert!(texts[0].contains(&model.name), "{file}: the title names the model: {texts:?}");
        assert_finite_numbers(&document, &file);
        let joints =
            document.descendants().filter(|n| n.attribute("class") == Some("joint")).count();
        assert_eq!(joints, model.bodies.len(), "{file}: one joint circle per body");
    }
}

/// Paper A at its reference pose, by hand: every link vertical (φ = π/2) and l = 0.5 m, so
/// the hip (the upper body's joint) is 2l = 1.0 m straight above the ankle O (the shin's
/// joint), in the model metres the joint circles carry and in the pixels they are drawn at.
#[test]
fn paper_a_hip_is_one_metre_above_the_ankle() {
    let scratch = Scratch::new("draw-paper-a");
    let svg = draw(&scratch, PAPER_A, "reference.svg", &[]);
    let document = roxmltree::Document::parse(&svg).expect("XML");
    let (ankle, hip) = (joint(&document, "shin"), joint(&document, "upper_body"));
    assert!((number(hip, "data-y") - number(ankle, "data-y") - 1.0).abs() < 1e-12);
    assert!((number(hip, "data-x") - number(ankle, "data-x")).abs() < 1e-12);
    // y is up: the hip is drawn higher, that is with a smaller cy.
    let drawn = (number(ankle, "cy") - number(hip, "cy")) / pixels_per_metre(&document);
    assert!((drawn - 1.0).abs() < 1e-3, "drawn {drawn} m apart");
    assert!((number(hip, "cx") - number(ankle, "cx")).abs() < 0.01);
}

/// `--q phi1=1.2` turns the shin, so the knee (the thigh's joint) moves to
/// l·(cos 1.2, sin 1.2) from the ankle, and the other coordinates keep their reference.
#[test]
fn q_moves_the_drawing() {
    let scratch = Scratch::new("draw-q");
    let reference = draw(&scratch, PAPER_A, "reference.svg", &[]);
    let turned = draw(&scratch, PAPER_A, "turned.svg", &["--q", "phi1=1.2"]);
    assert_ne!(reference, turned);
    let document = roxmltree::Document::parse(&turned).expect("XML");
    let knee = joint(&document, "thigh");
    assert!((number(knee, "data-x") - 0.5 * 1.2f64.cos()).abs() < 1e-12);
    assert!((number(knee, "data-y") - 0.5 * 1.2f64.sin()).abs() < 1e-12);
    // The thigh stays vertical (φ2 = π/2): the hip is l straight above the knee.
    let hip = joint(&document, "upper_body");
    assert!((number(hip, "data-x") - number(knee, "data-x")).abs() < 1e-12);
    assert!((number(hip, "data-y") - number(knee, "data-y") - 0.5).abs() < 1e-12);
    assert!(texts(&document)[0].contains("phi1=1.2"), "the title shows the pose");
}

#[test]
fn bad_flags_and_unreachable_poses_are_errors_that_write_nothing() {
    let scratch = Scratch::new("draw-errors");
    let out = scratch.0.join("never.svg");
    let out_text = out.display().to_string();
    let output = exo(&["draw", PAPER_A, "--q", "phi9=1", "--out", &out_text]);
    assert_eq!(output.status.code(), Some(2));
    let message = stderr(&output);
    assert!(message.contains("--q") && message.contains("phi9"), "{message}");
    // Two angles of 1.7e308 add up past f64 in the thigh's angle, phi + pi/2 + ankle + knee.
    let output =
        exo(&["draw", KNEE_ASSIST, "--q", "ankle=1.7e308,knee=1.7e308", "--out", &out_text]);
    assert_eq!(output.status.code(), Some(1));
    let message = stderr(&output);
    assert!(message.contains("body `thigh`"), "{message}");
    let output = exo(&["draw", "tests/models/fail/unknown_key.yaml", "--out", &out_text]);
    assert_eq!(output.status.code(), Some(1));
    assert!(stderr(&output).contains("unknown key"), "{}", stderr(&output));
    assert!(!out.exists(), "no file is written on an error");
}

#[test]
fn the_default_output_is_out_draw_model_svg() {
    let scratch = Scratch::new("draw-default");
    let model: PathBuf = Path::new(env!("CARGO_MANIFEST_DIR")).join(PAPER_A);
    let output = exo_in(&scratch.0, &["draw", &model.display().to_string()]);
    assert!(output.status.success(), "{}", stderr(&output));
    let written = Path::new("out/draw/garcia2023_exoskeleton.svg");
    assert!(String::from_utf8_lossy(&output.stdout).contains(&written.display().to_string()));
    assert!(scratch.0.join(written).is_file());
}

#[test]
fn a_cuff_is_drawn_between_its_two_points() {
    // A bar pinned at the origin, turned 0.5 rad, cuffed at its tip (0.6 m out) to the ground
    // point (0.6, 0): the zigzag runs from 0.6·(cos 0.5, sin 0.5) to (0.6, 0).
    let scratch = Scratch::new("draw-cuff");
    let model = scratch.0.join("cuffed_bar.yaml");
    std::fs::write(
        &model,
        r#"
name: cuffed_bar
gravity: [0, -9.81]
parameters:
  l: {value: 0.6, unit: m}
coordinates:
  theta: {kind: angle, measured_from: horizontal, positive: counterclockwise}
bodies:
  bar: {parent: ground, at: [0, 0], angle: theta, mass: 2, inertia: 0.06, com: [l/2, 0], points: {tip: [l, 0]}}
forces:
  cuff: {between: [bar, ground], at: [tip, [l, 0]], kind: bushing, stiffness: [300, 300]}
phases:
  free: []
"#,
    )
    .unwrap();
    let svg = scratch.0.join("cuff.svg");
    let output = exo(&[
        "draw",
        &model.display().to_string(),
        "--q",
        "theta=0.5",
        "--out",
        &svg.display().to_string(),
    ]);
    assert!(output.status.success(), "{}", stderr(&output));
    let text = std::fs::read_to_string(&svg).unwrap();
    let document = roxmltree::Document::parse(&text).expect("the SVG parses");
    let force = document
        .descendants()
        .find(|node| node.attribute("class") == Some("force"))
        .expect("the cuff is drawn");
    assert_eq!(force.attribute("data-name"), Some("cuff"));
    let expected = [0.6 * 0.5f64.cos(), 0.6 * 0.5f64.sin(), 0.6, 0.0];
    for (attribute, want) in ["data-x1", "data-y1", "data-x2", "data-y2"].into_iter().zip(expected)
    {
        assert!((number(force, attribute) - want).abs() < 1e-12, "{attribute}");
    }
    assert!(texts(&document).iter().any(|t| t == "cuff"));
    assert_finite_numbers(&document, "cuffed_bar");
}
