//! The figures `exo feasibility` writes, read back as SVG: paper A's Fig. 3 in two panels (F/N,
//! and M/N in metres) over one time axis, with round tick labels and the paper's claims as
//! reference lines; no NaN or infinity in any figure or in the CSV, for a flat foot and for a
//! point contact (which has no moment, so no M columns).

mod support;

use std::path::Path;
use support::cli::{Scratch, exo};

/// A `<text>` element: its position, anchor and content.
struct Text {
    x: f64,
    y: f64,
    anchor: String,
    content: String,
}

/// A plot frame's left side, top and bottom.
struct Frame {
    left: f64,
    top: f64,
    bottom: f64,
}

fn attribute(tag: &str, name: &str) -> Option<String> {
    let tag = format!(" {tag}");
    let start = tag.find(&format!(" {name}=\""))? + name.len() + 3;
    let length = tag[start..].find('"')?;
    Some(tag[start..start + length].to_string())
}

fn number(tag: &str, name: &str) -> f64 {
    attribute(tag, name)
        .and_then(|value| value.parse().ok())
        .unwrap_or_else(|| panic!("no number `{name}` in {tag}"))
}

/// The pieces of `svg` that follow each `<name`: a tag's attributes up to its `>`, and what
/// follows up to the next tag.
fn elements<'s>(svg: &'s str, name: &str) -> Vec<(&'s str, &'s str)> {
    let opening = format!("<{name} ");
    svg.split(opening.as_str())
        .skip(1)
        .map(|rest| {
            let tag_end = rest.find('>').expect("a closed tag");
            let content = &rest[tag_end + 1..];
            (&rest[..tag_end], &content[..content.find('<').unwrap_or(content.len())])
        })
        .collect()
}

fn texts(svg: &str) -> Vec<Text> {
    elements(svg, "text")
        .into_iter()
        .map(|(tag, content)| Text {
            x: number(tag, "x"),
            y: number(tag, "y"),
            anchor: attribute(tag, "text-anchor").unwrap_or_default(),
            content: content.to_string(),
        })
        .collect()
}

/// The plot frames: the rectangles with no fill (the other is the white background).
fn frames(svg: &str) -> Vec<Frame> {
    elements(svg, "rect")
        .into_iter()
        .filter(|(tag, _)| tag.contains(r#"fill="none""#))
        .map(|(tag, _)| {
            let top = number(tag, "y");
            Frame { left: number(tag, "x"), top, bottom: top + number(tag, "height") }
        })
        .collect()
}

/// Tick labels must be 4 to 8 round numbers: evenly spaced by 1, 2 or 5 × 10^k, with the
/// decimals that step needs and no more.
fn assert_round_ticks(labels: &[&str]) {
    assert!((4..=8).contains(&labels.len()), "{labels:?}");
    let values: Vec<f64> =
        labels.iter().map(|l| l.parse().unwrap_or_else(|_| panic!("{l} in {labels:?}"))).collect();
    let step = values[1] - values[0];
    // (A step of 0.001 read back may be 0.00099999…: the small lift keeps it in 10^-3.)
    let exponent = (step.log10() + 1e-6).floor();
    let mantissa = step / 10f64.powf(exponent);
    assert!(
        [1.0, 2.0, 5.0, 10.0].iter().any(|m| (mantissa - m).abs() < 1e-6),
        "step {step}: {labels:?}"
    );
    let decimals = (-exponent).max(0.0) as usize;
    for (label, value) in labels.iter().zip(&values) {
        assert_eq!(*label, format!("{value:.decimals$}"), "{labels:?}");
        assert!(!(label.starts_with('-') && *value == 0.0), "-0 in {labels:?}");
    }
    for pair in values.windows(2) {
        assert!(((pair[1] - pair[0]) - step).abs() < 1e-9 * step, "uneven: {labels:?}");
    }
}

/// The y tick labels (right-aligned left of a frame) of every panel of `svg` are round.
fn assert_every_panel_has_round_ticks(svg: &str) {
    let texts = texts(svg);
    for frame in frames(svg) {
        let labels: Vec<&str> = texts
            .iter()
            .filter(|t| t.anchor == "end" && t.x < frame.left)
            .filter(|t| t.y >= frame.top && t.y <= frame.bottom + 5.0)
            .map(|t| t.content.as_str())
            .collect();
        assert_round_ticks(&labels);
    }
}

/// No NaN or infinity in the document, and every number in its attributes finite.
fn assert_finite(name: &str, svg: &str) {
    assert!(!svg.contains("NaN") && !svg.contains("inf"), "{name}: {svg}");
    for value in svg.split('"').skip(1).step_by(2) {
        for word in value.split([' ', ',', '(', ')']) {
            if let Ok(number) = word.parse::<f64>() {
                assert!(number.is_finite(), "{name}: {word}");
            }
        }
    }
}

fn read(folder: &Path, name: &str) -> String {
    std::fs::read_to_string(folder.join(name)).unwrap_or_else(|e| panic!("{name}: {e}"))
}

fn feasibility(model: &str, scenario: Option<&Path>, out: &Path) {
    let out = out.display().to_string();
    let mut args = vec!["feasibility", model, "--out", out.as_str()];
    let scenario = scenario.map(|s| s.display().to_string());
    if let Some(file) = &scenario {
        args.extend(["--scenario", file.as_str()]);
    }
    let output = exo(&args);
    assert!(output.status.success(), "{}", String::from_utf8_lossy(&output.stderr));
}

#[test]
fn fig3_has_a_panel_per_unit_with_round_ticks_and_the_papers_claims() {
    let scratch = Scratch::new("plots-paper-a");
    feasibility("model-spec/models/garcia2023_exoskeleton.yaml", None, &scratch.0);
    let svg = read(&scratch.0, "fig3_ratios.svg");
    let frames = frames(&svg);
    assert_eq!(frames.len(), 2, "F/N and M/N panels: {svg}");
    let texts = texts(&svg);
    for unit in ["F/N", "M/N, m"] {
        assert!(texts.iter().any(|t| t.content == unit), "no axis label {unit}");
    }
    // F/N is about 0.005 at most: its own axis shows thousandths, not M/N's tenths.
    assert!(svg.contains(">0.005</text>") && svg.contains(">0.20</text>"), "{svg}");
    let bottom = frames[1].bottom;
    let x_ticks: Vec<&str> = texts
        .iter()
        .filter(|t| t.anchor == "middle" && t.y > bottom && t.content.parse::<f64>().is_ok())
        .map(|t| t.content.as_str())
        .collect();
    assert_eq!(x_ticks, ["0", "5", "10", "15", "20"], "one time axis, under the bottom panel");
    assert!(
        !texts.iter().any(|t| t.anchor == "middle" && t.y < bottom && t.content == "5"),
        "x tick labels only under the bottom panel"
    );
    assert!(svg.contains("paper: f &gt; 0.005"), "{svg}");
    assert!(svg.contains("paper: a &gt; 16.5 cm"), "{svg}");
    assert_eq!(svg.matches("stroke-dasharray").count(), 2, "one reference line per panel");
    for name in ["fig2_angles.svg", "fig2_normal_force.svg", "fig3_ratios.svg"] {
        let svg = read(&scratch.0, name);
        assert_finite(name, &svg);
        assert_every_panel_has_round_ticks(&svg);
    }
    let csv = read(&scratch.0, "motion.csv");
    assert!(csv.starts_with("t_s,phi1_deg,phi2_deg,phi3_deg,N,F,M,F_over_N,M_over_N,"), "{csv}");
    assert!(!csv.contains("NaN") && !csv.contains("inf"));
}

#[test]
fn a_point_contact_has_no_moment_columns_and_no_moment_panel() {
    let scratch = Scratch::new("plots-point-contact");
    // Any motion on the front foot's point contact will do: the test is about the files.
    let scenario = scratch.0.join("stance.yaml");
    std::fs::write(
        &scenario,
        "phase: single_support\ncontact: foot1\nduration_s: 0.5\nstep_s: 0.01\ncoordinates:\n  \
         alpha1: {approach: {from: 0.3, to: 0.1, rate: 1}}\n",
    )
    .expect("writes the scenario");
    feasibility("model-spec/models/lavrovsky2014_biped.yaml", Some(&scenario), &scratch.0);
    let csv = read(&scratch.0, "motion.csv");
    let header = csv.lines().next().expect("a header");
    assert!(header.contains(",N,F,F_over_N,") && !header.contains(",M,"), "{header}");
    assert!(!csv.contains("NaN") && !csv.contains("inf"), "{csv}");
    let svg = read(&scratch.0, "fig3_ratios.svg");
    assert_eq!(frames(&svg).len(), 1, "F/N only: {svg}");
    assert!(!svg.contains("stroke-dasharray"), "no claims, no reference lines");
    for name in ["fig2_angles.svg", "fig2_normal_force.svg", "fig3_ratios.svg"] {
        let svg = read(&scratch.0, name);
        assert_finite(name, &svg);
        assert_every_panel_has_round_ticks(&svg);
    }
}

#[test]
fn paper_b_step_figures_have_round_ticks_and_every_text_inside_the_figure() {
    let scratch = Scratch::new("plots-paper-b");
    let out = scratch.0.display().to_string();
    let output = exo(&["walk", "model-spec/models/lavrovsky2014_biped.yaml", "--out", &out]);
    assert!(output.status.success(), "{}", String::from_utf8_lossy(&output.stderr));
    for name in ["fig2_ankle_torque.svg", "fig3_torso.svg", "fig4_swing_foot.svg", "torques.svg"] {
        let svg = read(&scratch.0, name);
        assert_finite(name, &svg);
        assert_every_panel_has_round_ticks(&svg);
    }
    // Fig. 2's legend names were cut at the right edge; 7 px bounds a character at 12 px and
    // 7.5 px at the stick figure's 14 px title.
    for (name, character) in [("fig2_ankle_torque.svg", 7.0), ("stick_figure.svg", 7.5)] {
        let svg = read(&scratch.0, name);
        assert_finite(name, &svg);
        let width = number(elements(&svg, "svg")[0].0, "width");
        for text in texts(&svg).iter().filter(|t| t.anchor.is_empty()) {
            let end = text.x + character * text.content.chars().count() as f64;
            assert!(end <= width, "{name}: `{}` ends at {end} > {width}", text.content);
        }
    }
}
