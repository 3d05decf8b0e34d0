//! Only finite numbers in what the commands print and write: every command that succeeds,
//! run as the README runs it and at settings where its quantities are at their edges (a
//! foot that lifts off, where the friction a motion needs is undefined; a step with no
//! spring), prints no `NaN` or `inf` on standard output or error, in text or JSON, and
//! writes none into any file of its output folder (CSV, SVG, reports).

mod support;

use std::path::Path;
use support::cli::{Scratch, exo, non_finite_words};

const BIPED: &str = "model-spec/models/lavrovsky2014_biped.yaml";
const EXOSKELETON: &str = "model-spec/models/garcia2023_exoskeleton.yaml";
const SCENARIO: &str = include_str!("../model-spec/scenarios/garcia2023_figs2_3.yaml");
const TABLES: &str = include_str!("../model-spec/scenarios/lavrovsky2014_tables.yaml");
const CASES: &str = include_str!("../model-spec/scenarios/lavrovsky2014_full_step.yaml");

/// Every non-finite word in the files under `folder`, with the file's path; `read` counts
/// the files read.
fn non_finite_in_files(folder: &Path, read: &mut usize) -> Vec<String> {
    let entries = std::fs::read_dir(folder).expect("the output folder");
    let mut found = Vec::new();
    for entry in entries {
        let path = entry.expect("an entry").path();
        if path.is_dir() {
            found.extend(non_finite_in_files(&path, read));
        } else if let Ok(text) = std::fs::read_to_string(&path) {
            *read += 1;
            found.extend(
                non_finite_words(&text).into_iter().map(|w| format!("{}: {w}", path.display())),
            );
        }
    }
    found
}

#[test]
fn no_command_prints_or_writes_a_non_finite_number() {
    let scratch = Scratch::new("finite-output");
    let file = |name: &str, text: String| {
        let path = scratch.0.join(name);
        std::fs::write(&path, text).expect("write");
        path.display().to_string()
    };
    // The exoskeleton starting 20° from upright: the foot lifts off at the start.
    let lifting = file("lifting.yaml", SCENARIO.replace("from: 82*pi/180", "from: 20*pi/180"));
    // Table 1's first row alone, and the full step's first case alone (no other readings).
    let first_row: Vec<&str> = TABLES
        .lines()
        .filter(|line| {
            !line.trim_start().starts_with("- {table:") || line.contains("table: 1, row: 1,")
        })
        .collect();
    let one_row = file("one_row.yaml", first_row.join("\n"));
    let first_case: Vec<String> = CASES
        .lines()
        .enumerate()
        .filter(|(_, line)| {
            !line.trim_start().starts_with("- {law:")
                || line.contains("c_nm: -100, beta0_rad: -0.21")
        })
        .map(|(_, line)| match line.split_once(':') {
            Some((key @ ("other_horizontal_shares" | "other_heel_off_starts"), _)) => {
                format!("{key}: []")
            }
            _ => line.to_string(),
        })
        .collect();
    let one_case = file("one_case.yaml", first_case.join("\n"));
    let out = |name: &str| scratch.0.join("out").join(name).display().to_string();
    let runs: Vec<Vec<String>> = [
        vec!["check", BIPED],
        vec!["check", EXOSKELETON, "--q", "phi1=3,phi2=-3"],
        vec!["eval", EXOSKELETON, "--phase", "stance", "--torque-limits"],
        vec!["derive", BIPED],
        vec!["draw", BIPED, "--out", &format!("{}/biped.svg", out("draw"))],
        vec!["walk", BIPED, "--out", &out("walk")],
        vec!["walk", BIPED, "--beta0", "3", "--out", &out("walk_lifting")],
        vec!["walk", BIPED, "--c", "0", "--out", &out("walk_no_spring")],
        vec!["feasibility", EXOSKELETON, "--out", &out("feasibility")],
        vec!["feasibility", EXOSKELETON, "--scenario", &lifting, "--out", &out("lifting")],
        vec!["sensitivity", EXOSKELETON, "--out", &out("sensitivity")],
        vec!["eval", EXOSKELETON, "--phase", "stance", "--derivatives", "--torques", "M1=5"],
        vec![
            "sweep",
            EXOSKELETON,
            "--rates",
            "0.2:1:3",
            "--deviations",
            "0.5:1.5:3",
            "--out",
            &out("sweep"),
        ],
        vec!["tune", BIPED, "--tables", &one_row, "--out", &out("tune")],
        vec!["step", BIPED, "--cases", &one_case, "--out", &out("step")],
        vec![
            "gait",
            BIPED,
            "--tuned",
            "--steps",
            "3",
            "--touchdown-s",
            "0.005",
            "--periodic",
            "--level-ground",
            "--region",
            "--region-points",
            "5",
            "--out",
            &out("gait"),
        ],
    ]
    .into_iter()
    .map(|args| args.into_iter().map(String::from).collect())
    .collect();
    let mut found = Vec::new();
    for args in runs {
        for json in [false, true] {
            let mut args: Vec<&str> = args.iter().map(String::as_str).collect();
            if json {
                args.push("--json");
            }
            let output = exo(&args);
            assert!(
                output.status.success(),
                "{args:?}: {}",
                String::from_utf8_lossy(&output.stderr)
            );
            for stream in [&output.stdout, &output.stderr] {
                let text = String::from_utf8_lossy(stream);
                found.extend(non_finite_words(&text).into_iter().map(|w| format!("{args:?}: {w}")));
            }
        }
    }
    let mut read = 0;
    found.extend(non_finite_in_files(&scratch.0.join("out"), &mut read));
    // The draw, three walks of seven files, two feasibility runs, the sensitivity chart, a
    // sweep, the tables, the step and the walk on: every folder was written.
    for folder in [
        "draw",
        "walk",
        "walk_lifting",
        "walk_no_spring",
        "feasibility",
        "lifting",
        "sensitivity",
        "sweep",
        "tune",
        "step",
        "gait",
    ] {
        let files =
            std::fs::read_dir(scratch.0.join("out").join(folder)).map_or(0, Iterator::count);
        assert!(files > 0, "{folder}: nothing written");
    }
    eprintln!("{read} files read");
    assert!(found.is_empty(), "non-finite numbers printed or written:\n{}", found.join("\n"));
}
