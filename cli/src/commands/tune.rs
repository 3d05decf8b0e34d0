//! `exo tune MODEL.yaml [--tables FILE] [--variants] [--out DIR] [--json] [--backend …]`:
//! paper B's Tables 1 and 2 on the model, in parallel with a progress bar. For every row the
//! ankle spring's neutral angle β₁⁰ is tuned to minimise ρ (16) (a scan, then Brent's method),
//! and the row is printed next to the paper's: β₁⁰ and ρ as tuned, ρ at the tuned angle
//! rounded to three decimals (as the paper prints it) and at the paper's angle, and the stance
//! foot's smallest vertical reaction and the friction it needs. Then the band of β₁⁰ about the
//! first row's optimum where ρ stays under the paper's barrier, the range of ρ with no spring
//! (c = 0), and, with `--variants`, how far each of the model file's other readings of the paper
//! (its variants that leave the load alone) moves the tuned β₁⁰ and ρ; with `--sensitivity`,
//! how every row's tuning moves with each given parameter ([`super::tune_sensitivity`]).

use crate::backend::Backend;
use crate::failure::{Failure, Problem};
use crate::plot::{Panel, Reference, Series, line_chart, panels};
use crate::report::Findings;
use exo_papers::paper_b::tables::{Row, RowResult, TABLES, Tables};
use exo_papers::paper_b::tables_study::{TablesStudy, TablesStudyError, study_tables};
use serde_json::{Value, json};
use std::fmt::Write;
use std::path::{Path, PathBuf};

/// `exo tune`'s arguments.
#[derive(clap::Args)]
pub struct Args {
    /// The model file (YAML) of a biped laid out as paper B's.
    model: PathBuf,
    /// The rows to tune (default: the paper's tables, model-spec/scenarios/lavrovsky2014_tables.yaml).
    #[arg(long)]
    tables: Option<PathBuf>,
    /// Also tune every row with each of the model file's variants that leave the load
    /// alone (the other readings of what the paper leaves unstated).
    #[arg(long)]
    variants: bool,
    /// Also differentiate every row's tuning by each given parameter: ∂ρ/∂p at the tuned β₁⁰
    /// and dβ₁⁰/dp of the tuned angle (the implicit function theorem on the step's
    /// variational equations).
    #[arg(long)]
    sensitivity: bool,
    /// Where to write the figures (default `out/tune/<model>`).
    #[arg(long)]
    out: Option<PathBuf>,
    #[command(flatten)]
    backend: Backend,
    /// Refuse a tables file of more rows than this (default 1000).
    #[arg(long, value_name = "N", default_value_t = crate::limits::TABLE_ROWS, allow_hyphen_values = true)]
    max_rows: u64,
}

pub fn run(args: &Args) -> Result<Findings, Failure> {
    let model = crate::limits::load_model(&args.model)?;
    let tables = super::read_input(args.tables.as_deref(), "--tables", TABLES, Tables::parse)?;
    let rows = tables.rows.len() as f64;
    crate::limits::within(rows, args.max_rows, "the tables", "rows", "--max-rows")?;
    let folder = super::output_folder(args.out.as_deref(), "tune", &model.name);
    let asked = Asked { variants: args.variants, sensitivity: args.sensitivity };
    analyse(&model, &tables, asked, &folder, args.backend)
}

/// What a tuning is asked for beyond the tables.
#[derive(Debug, Clone, Copy, Default)]
pub struct Asked {
    /// Every row tuned again under each of the model file's variants that leave the load alone.
    pub variants: bool,
    /// Every row's tuning differentiated by the given parameters.
    pub sensitivity: bool,
}

pub fn analyse(
    file: &exo_model_spec::Model,
    tables: &Tables,
    asked: Asked,
    folder: &Path,
    backend: Backend,
) -> Result<Findings, Failure> {
    let model = crate::backend::open(file, backend)?;
    tables.check_model(model.info())?;
    let variants = if asked.variants { file.variants.as_slice() } else { &[] };
    let progress = super::ProgressBars::default();
    let study = study_tables(model.as_ref(), tables, variants, asked.sensitivity, &progress)
        .map_err(|error| match &error {
            // A row that cannot be run is the tables file's: point at the row.
            TablesStudyError::Row { row, .. } => {
                Problem::input(tables.input.file(), Some(tables.place(row)), error.to_string())
            }
            _ => Problem::request(error),
        })?;
    let files = write_figures(folder, &study, tables.barrier_cm / 100.0)?;
    let report = Report { tables, study: &study };
    Ok(Findings::with_files(report.text(), report.json(), model.backend().name(), files))
}

fn write_figures(
    folder: &Path,
    study: &TablesStudy,
    barrier: f64,
) -> Result<Vec<String>, crate::failure::Problem> {
    let (rows, curve) = (&study.rows, &study.rho_curve);
    let index = |r: &RowResult| f64::from(r.row.row) + if r.row.table == 2 { 25.0 } else { 0.0 };
    let angles = [
        Series {
            name: "paper",
            points: rows.iter().map(|r| (index(r), r.row.beta0_rad)).collect(),
        },
        Series {
            name: "this project",
            points: rows.iter().map(|r| (index(r), r.tuned.neutral_angle)).collect(),
        },
    ];
    let barrier_label = format!("the paper's barrier, {} cm", barrier * 100.0);
    let rho_panel = Panel {
        y_label: "rho, cm",
        series: vec![Series { name: "rho", points: curve.to_vec() }],
        references: vec![Reference { label: &barrier_label, value: barrier * 100.0 }],
    };
    let mut figures = vec![
        (
            "beta0_per_row.svg",
            line_chart(
                "Tuned neutral angle per row (Table 1 rows 1-25, Table 2 rows 26-31)",
                "row",
                "beta0, rad",
                &angles,
            ),
        ),
        (
            "rho_band_row1.svg",
            panels("rho against beta0 about Table 1 row 1's optimum", "beta0, rad", &[rho_panel]),
        ),
    ];
    if let (Some(sensitivity), Some(first)) = (&study.sensitivity, rows.first()) {
        let chart =
            super::tune_sensitivity::chart(first, &sensitivity.parameters, &sensitivity.rows[0]);
        figures.push(("sensitivity_first_row.svg", chart));
    }
    crate::files::write_files(folder, figures)
}

/// The results, for the text and JSON reports.
struct Report<'a> {
    tables: &'a Tables,
    study: &'a TablesStudy,
}

impl Report<'_> {
    fn json(&self) -> Value {
        let rows: Vec<Value> = self
            .study
            .rows
            .iter()
            .enumerate()
            .map(|(k, r)| {
                let mut row = json!({
                    "table": r.row.table,
                    "row": r.row.row,
                    "h_cm": r.row.h_cm,
                    "L_cm": r.row.L_cm,
                    "T_s": r.row.T_s,
                    "c_nm": self.tables.stiffness_nm,
                    "load_kg": r.row.load_kg,
                    "paper_beta0_rad": r.row.beta0_rad,
                    "paper_rho_cm": r.row.rho_cm,
                    "beta0_rad": r.tuned.neutral_angle,
                    "rho_cm": r.tuned.rho * 100.0,
                    "rho_at_rounded_beta0_cm": r.rho_at_rounded * 100.0,
                    "rho_at_paper_beta0_cm": r.rho_at_paper * 100.0,
                    "beta0_difference_rad": r.tuned.neutral_angle - r.row.beta0_rad,
                    "min_normal_force_n": r.stance.min_normal_force,
                    "required_friction": r.stance.required_friction,
                });
                if let (Some(sensitivity), Value::Object(row)) = (&self.study.sensitivity, &mut row)
                {
                    let keys = super::tune_sensitivity::row_json(
                        &sensitivity.parameters,
                        &sensitivity.rows[k],
                    );
                    row.extend(keys);
                }
                row
            })
            .collect();
        let variants: Vec<Value> = self
            .study
            .variants
            .iter()
            .map(|v| {
                json!({"name": v.name, "mean_beta0_shift_rad": v.shift.mean, "max_abs_beta0_shift_rad": v.shift.largest, "max_rho_cm": v.shift.largest_rho_cm})
            })
            .collect();
        let [low, high] = self.study.no_spring_rho_cm;
        json!({
            "rows": rows,
            "band": {
                "barrier_cm": self.tables.barrier_cm,
                "from_rad": self.study.band[0],
                "to_rad": self.study.band[1],
                "width_rad": self.study.band[1] - self.study.band[0],
                "paper_width_rad": self.tables.paper_band_rad,
            },
            "no_spring_rho_cm": {"from": low, "to": high, "paper_from": self.tables.paper_no_spring_rho_cm[0], "paper_to": self.tables.paper_no_spring_rho_cm[1]},
            "variants": variants,
        })
    }

    fn text(&self) -> String {
        let mut out = String::new();
        let _ = writeln!(
            out,
            "paper B, Tables 1 and 2 (written for model {}): c = {} N·m/rad, ρ in cm, β₁⁰ in rad; the project's β₁⁰ minimises ρ\n",
            self.tables.model, self.tables.stiffness_nm
        );
        let _ = writeln!(
            out,
            "| table | row | h | L | T | load | paper β₁⁰ | β₁⁰ | difference | paper ρ | ρ | ρ at β₁⁰ rounded | ρ at paper's β₁⁰ | min R_1y, N | max abs(R_1x)/R_1y |"
        );
        let _ = writeln!(
            out,
            "| ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: |"
        );
        for r in &self.study.rows {
            let friction =
                r.stance.required_friction.map_or("lifts off".into(), |f| format!("{f:.3}"));
            let _ = writeln!(
                out,
                "| {} | {} | {} | {} | {} | {} | {} | {:.4} | {:+.4} | {} | {:.5} | {:.4} | {:.3} | {:.0} | {friction} |",
                r.row.table,
                r.row.row,
                r.row.h_cm,
                r.row.L_cm,
                r.row.T_s,
                r.row.load_kg,
                r.row.beta0_rad,
                r.tuned.neutral_angle,
                r.tuned.neutral_angle - r.row.beta0_rad,
                r.row.rho_cm,
                r.tuned.rho * 100.0,
                r.rho_at_rounded * 100.0,
                r.rho_at_paper * 100.0,
                r.stance.min_normal_force,
            );
        }
        let _ = writeln!(
            out,
            "\nρ < {} cm for β₁⁰ in [{:.4}, {:.4}] about row 1's optimum: a band {:.4} rad wide (paper: about {} rad)",
            self.tables.barrier_cm,
            self.study.band[0],
            self.study.band[1],
            self.study.band[1] - self.study.band[0],
            self.tables.paper_band_rad
        );
        let [low, high] = self.study.no_spring_rho_cm;
        let [paper_low, paper_high] = self.tables.paper_no_spring_rho_cm;
        let _ = writeln!(
            out,
            "with no spring (c = 0), ρ ranges over {low:.3}–{high:.2} cm across the rows (paper: {paper_low}–{paper_high} cm)"
        );
        for variant in &self.study.variants {
            let (name, shift) = (&variant.name, variant.shift);
            let _ = writeln!(
                out,
                "variant {name}: tuned β₁⁰ moves by {:+.4} rad on average (up to {:.4}), ρ at the optimum up to {:.5} cm",
                shift.mean, shift.largest, shift.largest_rho_cm
            );
        }
        if !self.study.variants.is_empty() {
            let names: Vec<&str> = self.study.variants.iter().map(|v| v.name.as_str()).collect();
            let _ = writeln!(
                out,
                "\ntuned β₁⁰ per reading, rad:\n\n| table | row | paper | this model file | {} |",
                names.join(" | ")
            );
            let _ = writeln!(out, "| ---: | ---: | ---: | ---: |{}", " ---: |".repeat(names.len()));
            for (k, r) in self.study.rows.iter().enumerate() {
                let others: Vec<String> = self
                    .study
                    .variants
                    .iter()
                    .map(|v| format!("{:.4}", v.rows[k].tuned.neutral_angle))
                    .collect();
                let _ = writeln!(
                    out,
                    "| {} | {} | {} | {:.4} | {} |",
                    r.row.table,
                    r.row.row,
                    r.row.beta0_rad,
                    r.tuned.neutral_angle,
                    others.join(" | ")
                );
            }
        }
        if let Some(sensitivity) = &self.study.sensitivity {
            let width = self.study.band[1] - self.study.band[0];
            out.push_str(&super::tune_sensitivity::text(&self.study.rows, sensitivity, width));
        }
        out.push_str(&self.findings());
        out
    }

    /// What the comparison shows, with the evidence, computed from the rows: the typical
    /// difference to the paper's β₁⁰ (and with each variant), the rows that stand out, how
    /// the tuned β₁⁰ depends on the load, and whether Table 2's rows match Table 1's printed
    /// values at other heights (a shifted column).
    fn findings(&self) -> String {
        let mut out = String::from("\nfindings:\n");
        let rows = &self.study.rows;
        let table1: Vec<&RowResult> = rows.iter().filter(|r| r.row.table == 1).collect();
        let difference = |r: &RowResult| r.tuned.neutral_angle - r.row.beta0_rad;
        let mut sorted: Vec<f64> = table1.iter().map(|r| difference(r)).collect();
        sorted.sort_by(f64::total_cmp);
        let median = sorted.get(sorted.len() / 2).copied().unwrap_or(0.0);
        let (typical, odd): (Vec<&RowResult>, Vec<&RowResult>) =
            table1.iter().partition(|r| (difference(r) - median).abs() <= 0.01);
        let mean = |rows: &[&RowResult], of: &dyn Fn(&RowResult) -> f64| {
            rows.iter().map(|r| of(r)).sum::<f64>() / rows.len().max(1) as f64
        };
        let spread = typical.iter().fold(0.0f64, |m, r| m.max((difference(r) - median).abs()));
        let _ = writeln!(
            out,
            "- Table 1: the tuned β₁⁰ is {:+.4} rad from the paper's on average over {} rows (all within {:.4} of the median {median:+.4})",
            mean(&typical, &difference),
            typical.len(),
            spread
        );
        for variant in &self.study.variants {
            let shifted: Vec<f64> = rows
                .iter()
                .zip(&variant.rows)
                .filter(|(own, _)| own.row.table == 1 && (difference(own) - median).abs() <= 0.01)
                .map(|(own, variant)| variant.tuned.neutral_angle - own.row.beta0_rad)
                .collect();
            let worst = shifted.iter().fold(0.0f64, |m, d| m.max(d.abs()));
            let _ = writeln!(
                out,
                "  - with variant {}: {:+.4} rad on average, at most {worst:.4} from the paper's",
                variant.name,
                shifted.iter().sum::<f64>() / shifted.len().max(1) as f64
            );
        }
        for r in &odd {
            let twin = rows
                .iter()
                .filter(|o| o.row != r.row && (o.row.beta0_rad - r.row.beta0_rad).abs() <= 0.0015)
                .map(|o| format!("table {} row {} (h = {})", o.row.table, o.row.row, o.row.h_cm))
                .collect::<Vec<_>>();
            let _ = writeln!(
                out,
                "- Table 1 row {} stands out: paper {}, tuned {:.4} ({:+.4}); the printed value is within 0.0015 of {}",
                r.row.row,
                r.row.beta0_rad,
                r.tuned.neutral_angle,
                difference(r),
                if twin.is_empty() { "no other row".to_string() } else { twin.join(", ") }
            );
        }
        for r in rows.iter().filter(|r| r.row.rho_cm < 0.0) {
            let _ = writeln!(
                out,
                "- Table {} row {} prints ρ = {} cm: ρ (16) is a distance and never negative, so the sign is a misprint (the project's ρ there: {:.5} cm at its β₁⁰, {:.4} cm at the paper's)",
                r.row.table,
                r.row.row,
                r.row.rho_cm,
                100.0 * r.tuned.rho,
                100.0 * r.rho_at_paper
            );
        }
        // The load: rows of the same gait at every load.
        let same_gait = |a: &Row, b: &Row| a.h_cm == b.h_cm && a.L_cm == b.L_cm && a.T_s == b.T_s;
        let mut load_spread = 0.0f64;
        for r in rows.iter().filter(|r| r.row.table == 2) {
            for o in rows.iter().filter(|o| same_gait(&o.row, &r.row)) {
                load_spread =
                    load_spread.max((o.tuned.neutral_angle - r.tuned.neutral_angle).abs());
            }
        }
        let _ = writeln!(
            out,
            "- the load: at the same gait the tuned β₁⁰ differs by at most {load_spread:.4} rad between 100, 75 and 50 kg (the text: \"practically unchanged\")"
        );
        for r in rows.iter().filter(|r| r.row.table == 2) {
            let closest = table1
                .iter()
                .filter(|o| o.row.L_cm == r.row.L_cm && o.row.T_s == r.row.T_s)
                .min_by(|a, b| {
                    (a.row.beta0_rad - r.row.beta0_rad)
                        .abs()
                        .total_cmp(&(b.row.beta0_rad - r.row.beta0_rad).abs())
                });
            if let Some(o) = closest {
                let _ = writeln!(
                    out,
                    "- Table 2 row {} (h = {}, {} kg) prints β₁⁰ = {}; Table 1's printed value nearest to it is at h = {} ({}), and the project's tuned β₁⁰ at h = {} is {:.4}",
                    r.row.row,
                    r.row.h_cm,
                    r.row.load_kg,
                    r.row.beta0_rad,
                    o.row.h_cm,
                    o.row.beta0_rad,
                    r.row.h_cm,
                    r.tuned.neutral_angle
                );
            }
        }
        out
    }
}
