//! `exo step MODEL.yaml [--cases FILE] [--out DIR] [--json] [--backend …]`: paper B's full
//! step (double support to τ, then single support to T) for the six settings its text
//! reports, in parallel: ρ at the paper's β₀ and at the β₀ that minimises it, the torso's
//! range, each foot's smallest vertical reaction and the friction it needs; how far each
//! reading of what the paper leaves open moves them; the paper's Figs. 5 and 6 (the front
//! foot's reactions, ψ under both laws) and ρ against β₀ for every case.

use crate::backend::Backend;
use crate::failure::{Failure, Problem};
use crate::plot::{Panel, Reference, Series, line_chart, panels};
use crate::report::Findings;
use exo_interface::ModelInfo;
use exo_papers::paper_b::cases::{CASES, CaseResult, Cases, LOADED_SHARE, Watched};
use exo_papers::paper_b::cases_study::{CasesStudy, CasesStudyError, OWN_READING, study_cases};
use serde_json::{Value, json};
use std::fmt::Write;
use std::path::{Path, PathBuf};

/// `exo step`'s arguments.
#[derive(clap::Args)]
pub struct Args {
    /// The model file (YAML) of a biped laid out as paper B's, with a double-support phase.
    model: PathBuf,
    /// The settings to run (default: the paper's, model-spec/scenarios/lavrovsky2014_full_step.yaml).
    #[arg(long)]
    cases: Option<PathBuf>,
    /// Where to write the figures (default `out/step/<model>`).
    #[arg(long)]
    out: Option<PathBuf>,
    #[command(flatten)]
    backend: Backend,
    /// Refuse a cases file of more cases than this (default 100).
    #[arg(long, value_name = "N", default_value_t = crate::limits::CASES, allow_hyphen_values = true)]
    max_cases: u64,
}

pub fn run(args: &Args) -> Result<Findings, Failure> {
    let model = crate::limits::load_model(&args.model)?;
    let cases = super::read_input(args.cases.as_deref(), "--cases", CASES, Cases::parse)?;
    let count = cases.cases.len() as f64;
    crate::limits::within(count, args.max_cases, "the cases file", "cases", "--max-cases")?;
    let folder = super::output_folder(args.out.as_deref(), "step", &model.name);
    analyse(&model, &cases, &folder, args.backend)
}

/// Runs every case with the file's reading and with each other one, writes the figures into
/// `folder`, and reports.
pub fn analyse(
    file: &exo_model_spec::Model,
    cases: &Cases,
    folder: &Path,
    backend: Backend,
) -> Result<Findings, Failure> {
    let model = crate::backend::open(file, backend)?;
    cases.check_model(model.info())?;
    let study =
        study_cases(model.as_ref(), cases, &super::ProgressBars::default()).map_err(|error| {
            match &error {
                // A case that cannot be run is the cases file's: point at the case.
                CasesStudyError::Case { case, .. } => {
                    let place = cases.cases.get(case - 1).map(|c| cases.place(c));
                    Problem::input(cases.input.file(), place, error.to_string())
                }
                _ => Problem::request(error),
            }
        })?;
    let files = write_figures(folder, cases, &study.own, &study.rho_curves)?;
    let report = Report { cases, study: &study, info: model.info() };
    Ok(Findings::with_files(report.text(), report.json(), model.backend().name(), files))
}

fn case_label(cases: &Cases, index: usize) -> String {
    let case = &cases.cases[index];
    format!("law {}, c = {} (case {})", case.law, case.c_nm, index + 1)
}

fn write_figures(
    folder: &Path,
    cases: &Cases,
    own: &[CaseResult],
    curves: &[Vec<(f64, f64)>],
) -> Result<Vec<String>, crate::failure::Problem> {
    // Figs. 5 and 6 for each law's first case, at the paper's β₀.
    let firsts: Vec<usize> =
        [1, 2].iter().filter_map(|law| own.iter().position(|r| r.case.law == *law)).collect();
    let labels: Vec<String> = firsts
        .iter()
        .map(|&k| format!("{}, beta0 = {}", case_label(cases, k), own[k].case.beta0_rad))
        .collect();
    let series = |column: usize| -> Vec<Series<'_>> {
        firsts
            .iter()
            .zip(&labels)
            .map(|(&k, name)| Series {
                name,
                points: own[k].at_paper.samples.iter().map(|s| (s[0], s[column])).collect(),
            })
            .collect()
    };
    let range = own.iter().find_map(|r| r.case.psi_range_rad);
    let range_labels = range.map(|[low, high]| {
        [format!("paper, law 1: {low} rad"), format!("paper, law 1: {high} rad")]
    });
    let references: Vec<Reference<'_>> = match (&range, &range_labels) {
        (Some(values), Some(labels)) => {
            values.iter().zip(labels).map(|(&value, label)| Reference { label, value }).collect()
        }
        _ => Vec::new(),
    };
    let torso = Panel { y_label: "psi, rad", series: series(1), references };
    let reactions = [
        Panel { y_label: "R_1x, N", series: series(2), references: Vec::new() },
        Panel { y_label: "R_1y, N", series: series(3), references: Vec::new() },
    ];
    let curve_labels: Vec<String> = (0..own.len()).map(|k| case_label(cases, k)).collect();
    let curve_series: Vec<Series<'_>> = curves
        .iter()
        .zip(&curve_labels)
        .map(|(points, name)| Series { name, points: points.clone() })
        .collect();
    let figures = [
        (
            "fig6_torso.svg",
            panels("Fig. 6: the torso angle over the full step, both laws", "t, s", &[torso]),
        ),
        (
            "fig5_front_reactions.svg",
            panels("Fig. 5: the front foot's reactions over the full step", "t, s", &reactions),
        ),
        (
            "rho_against_beta0.svg",
            line_chart("rho against beta0 for each case", "beta0, rad", "rho, cm", &curve_series),
        ),
    ];
    crate::files::write_files(folder, figures)
}

/// The results, for the text and JSON reports.
struct Report<'a> {
    cases: &'a Cases,
    study: &'a CasesStudy,
    info: &'a ModelInfo,
}

fn friction(value: Option<f64>) -> Value {
    value.map_or(Value::Null, |f| json!(f))
}

impl Report<'_> {
    fn case_json(&self, r: &CaseResult) -> Value {
        let at = &r.at_paper;
        json!({
            "actuators": crate::sizing::json(self.info, &at.actuators),
            "law": r.case.law,
            "c_nm": r.case.c_nm,
            "beta0_rad": r.case.beta0_rad,
            "paper_rho_cm": r.case.rho_cm,
            "rho_cm": at.rho * 100.0,
            "tuned_beta0_rad": r.tuned.neutral_angle,
            "rho_at_tuned_cm": r.tuned.rho * 100.0,
            "psi_min_rad": at.psi_range[0],
            "psi_max_rad": at.psi_range[1],
            "min_normal_force_front_n": at.front.min_normal_force + 0.0,
            "min_normal_force_rear_n": at.rear.min_normal_force + 0.0,
            "paper_psi_range_rad": r.case.psi_range_rad,
            "heel_off_s": at.heel_off,
            "required_friction_front": friction(at.front.required_friction),
            "required_friction_rear": friction(at.rear.required_friction),
            "psi_range_at_tuned_rad": r.at_tuned.psi_range,
            "spring_torque_difference_nm": r.spring_torque_difference(),
        })
    }

    fn json(&self) -> Value {
        let cases: Vec<Value> = self.study.own.iter().map(|r| self.case_json(r)).collect();
        let readings: Vec<Value> = self
            .study
            .others
            .iter()
            .map(|reading| {
                let cases: Vec<Value> = reading
                    .results
                    .iter()
                    .map(|r| {
                        json!({
                            "law": r.case.law,
                            "c_nm": r.case.c_nm,
                            "rho_cm": r.at_paper.rho * 100.0,
                            "tuned_beta0_rad": r.tuned.neutral_angle,
                            "rho_at_tuned_cm": r.tuned.rho * 100.0,
                        })
                    })
                    .collect();
                json!({"reading": reading.name, "cases": cases})
            })
            .collect();
        let units: Vec<Value> = self
            .study
            .gain_units
            .iter()
            .map(|u| {
                json!({
                    "units": u.units.name(),
                    "psi_min_rad": u.psi_range[0],
                    "psi_max_rad": u.psi_range[1],
                    "rho_cm": u.rho.as_ref().ok().map(|rho| rho * 100.0),
                    "error": u.rho.as_ref().err().map(ToString::to_string),
                })
            })
            .collect();
        json!({
            "model": self.cases.model,
            "loaded_share": LOADED_SHARE,
            "cases": cases,
            "readings": readings,
            "gain_units": units,
        })
    }

    fn text(&self) -> String {
        let mut out = String::new();
        let g = self.cases.gait;
        let _ = writeln!(
            out,
            "paper B, the full step (written for model {}): h = {} cm, L = {} cm, T = {} s, load {} kg, double support {} s with chi2 = {}·chi1; ρ in cm, angles in rad\n",
            self.cases.model,
            g.h_cm,
            g.L_cm,
            g.T_s,
            self.cases.load_kg,
            self.cases.double_support_s,
            self.cases.horizontal_share
        );
        let _ = writeln!(
            out,
            "| case | law | c | paper β₀ | paper ρ | ρ at paper's β₀ | tuned β₀ | ρ at tuned | paper ψ range | ψ range | min R_1y, N | min R_2y, N | friction front / rear |"
        );
        let _ = writeln!(
            out,
            "| ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: | :---: | :---: | ---: | ---: | :---: |"
        );
        let show = |f: Option<f64>| f.map_or("—".to_string(), |f| format!("{f:.3}"));
        for (k, r) in self.study.own.iter().enumerate() {
            let at: &Watched = &r.at_paper;
            let paper_range =
                r.case.psi_range_rad.map_or("—".to_string(), |[l, h]| format!("[{l}, {h}]"));
            let _ = writeln!(
                out,
                "| {} | {} | {} | {} | {} | {:.3} | {:.4} | {:.5} | {paper_range} | [{:.4}, {:.4}] | {:.1} | {:.1} | {} / {} |",
                k + 1,
                r.case.law,
                r.case.c_nm,
                r.case.beta0_rad,
                r.case.rho_cm,
                at.rho * 100.0,
                r.tuned.neutral_angle,
                r.tuned.rho * 100.0,
                at.psi_range[0],
                at.psi_range[1],
                // Adding zero prints an exact −0 (a foot unloaded at touchdown) as 0.
                at.front.min_normal_force + 0.0,
                at.rear.min_normal_force + 0.0,
                show(at.front.required_friction),
                show(at.rear.required_friction),
            );
        }
        let _ = writeln!(
            out,
            "\nthe friction a foot needs, max abs(R_x)/R_y, is taken where it carries at least {} % of the weight: at touchdown the front foot's vertical reaction is zero while its horizontal one is not, and the ratio is unbounded there; the rear foot's is over double support",
            LOADED_SHARE * 100.0
        );
        let differences: Vec<String> = self
            .study
            .own
            .iter()
            .enumerate()
            .map(|(k, r)| {
                format!("case {} (law {}): {:+.1}", k + 1, r.case.law, r.spring_torque_difference())
            })
            .collect();
        let _ = writeln!(
            out,
            "the springs at the paper's β₀ exert c·(tuned β₀ − paper's β₀) more torque than at the tuned β₀, at every β, N·m: {}",
            differences.join(", ")
        );
        if let Some(first) = self.study.own.first() {
            let _ = writeln!(
                out,
                "the rear heel lifts at t = {:.4} s with the hip on its desired path",
                first.at_paper.heel_off
            );
        }
        let _ = writeln!(
            out,
            "\nthe actuators at the paper's β₀, peak / RMS torque in N·m (peak power in W; every figure in the JSON):\n"
        );
        let names: Vec<&str> = self.info.actuators.iter().map(|name| &**name).collect();
        let _ = writeln!(out, "| case | {} |", names.join(" | "));
        let _ = writeln!(out, "| ---: |{}", " ---: |".repeat(names.len()));
        for (k, r) in self.study.own.iter().enumerate() {
            let cells: Vec<String> = r
                .at_paper
                .actuators
                .iter()
                .map(|a| {
                    format!(
                        "{:.1} / {:.1} ({:.0})",
                        a.peak_torque.value.abs(),
                        a.rms_torque,
                        a.peak_power.value.abs()
                    )
                })
                .collect();
            let _ = writeln!(out, "| {} | {} |", k + 1, cells.join(" | "));
        }
        let _ =
            writeln!(out, "\nthe other readings, case by case (ρ at the paper's β₀ / tuned β₀):\n");
        let mut header = String::from("| reading |");
        let mut rule = String::from("| --- |");
        for k in 0..self.study.own.len() {
            let _ = write!(header, " case {} |", k + 1);
            rule.push_str(" :---: |");
        }
        let _ = writeln!(out, "{header}\n{rule}");
        let row = |name: &str, results: &[CaseResult]| {
            let cells: Vec<String> = results
                .iter()
                .map(|r| format!("{:.3} / {:.4}", r.at_paper.rho * 100.0, r.tuned.neutral_angle))
                .collect();
            format!("| {name} | {} |", cells.join(" | "))
        };
        let _ = writeln!(out, "{}", row(OWN_READING, &self.study.own));
        for reading in &self.study.others {
            let _ = writeln!(out, "{}", row(&reading.name, &reading.results));
        }
        if !self.study.gain_units.is_empty() {
            let _ = writeln!(
                out,
                "\nthe first law's gains ξ, η read three ways (the first law-1 case at the paper's β₀):\n"
            );
            let _ = writeln!(out, "| units | ψ* range, rad | ρ, cm |\n| --- | :---: | ---: |");
            for u in &self.study.gain_units {
                let rho = match &u.rho {
                    Ok(rho) => format!("{:.3}", rho * 100.0),
                    Err(error) => format!("no step: {error}"),
                };
                let _ = writeln!(
                    out,
                    "| {} | [{:.4}, {:.4}] | {rho} |",
                    u.units.name(),
                    u.psi_range[0],
                    u.psi_range[1]
                );
            }
        }
        out
    }
}
