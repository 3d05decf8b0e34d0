//! What `exo tune --sensitivity` adds to the tables: for every row, ∂ρ/∂p at the tuned β₁⁰
//! and dβ₁⁰/dp of the tuned angle for every given parameter (JSON, in the row), a table of the
//! parameters that move each row's tuned angle most per +1 % of their value (and how far ρ's
//! own derivatives hold), and a bar chart of the first row's.

use crate::bars::{Bar, BarGroup, bar_chart};
use exo_papers::paper_b::tables::RowResult;
use exo_papers::paper_b::tables_study::TablesSensitivity;
use exo_papers::paper_b::tuning::TunedSensitivity;
use serde_json::{Map, Value, json};
use std::fmt::Write;

/// How many parameters the text names per row, and the chart shows per group.
const NAMED: usize = 3;
const SHOWN: usize = 10;

/// The keys `--sensitivity` adds to a row's JSON: `d_rho_cm_dparams` and
/// `d_beta0_rad_dparams` ({parameter: number}; β₁⁰ itself has no entry in the second, as
/// tuning sets it), the curvature of ρ at the optimum and how far the tuned angle is from the
/// stationary point by the derivatives.
pub fn row_json(parameters: &[String], row: &TunedSensitivity) -> Map<String, Value> {
    let rho: Map<String, Value> =
        parameters.iter().zip(&row.rho).map(|(name, d)| (name.clone(), json!(d * 100.0))).collect();
    let angle: Map<String, Value> = parameters
        .iter()
        .zip(&row.neutral_angle)
        .filter_map(|(name, d)| d.map(|d| (name.clone(), json!(d))))
        .collect();
    let mut keys = Map::new();
    keys.insert("d_rho_cm_dparams".into(), Value::Object(rho));
    keys.insert("d_beta0_rad_dparams".into(), Value::Object(angle));
    keys.insert("rho_curvature_cm_per_rad2".into(), json!(row.curvature * 100.0));
    keys.insert("beta0_to_stationary_rad".into(), json!(row.to_stationary));
    keys
}

/// The effects of +1 % of each parameter on the tuned β₁⁰, mrad, largest first (β₁⁰ itself,
/// which tuning sets, and parameters at zero have none).
fn per_percent(parameters: &[String], row: &TunedSensitivity) -> Vec<(String, f64)> {
    let mut effects: Vec<(String, f64)> = (0..parameters.len())
        .filter_map(|j| {
            let effect = row.neutral_angle[j]? * row.values[j] * 0.01 * 1e3;
            (effect != 0.0 && effect.is_finite()).then(|| (parameters[j].clone(), effect))
        })
        .collect();
    effects.sort_by(|a, b| b.1.abs().total_cmp(&a.1.abs()).then_with(|| a.0.cmp(&b.0)));
    effects
}

/// The parameter (not β₁⁰) that moves ρ at the optimum fastest relative to its own value, and
/// the relative change of it, %, over which ρ's derivative holds: ρ/|∂ρ/∂p·p|.
fn fastest_on_rho<'a>(
    parameters: &'a [String],
    rho: f64,
    row: &TunedSensitivity,
) -> Option<(&'a str, f64)> {
    (0..parameters.len())
        .filter(|&j| row.neutral_angle[j].is_some())
        .map(|j| (parameters[j].as_str(), (row.rho[j] * row.values[j]).abs()))
        .filter(|(_, speed)| *speed > 0.0 && speed.is_finite())
        .max_by(|a, b| a.1.total_cmp(&b.1).then_with(|| b.0.cmp(a.0)))
        .map(|(name, speed)| (name, 100.0 * rho / speed))
}

/// The text section: per row, the parameters that move β₁⁰ most, and how far ρ's derivatives
/// hold; then how far the first row's band of β₁⁰ holds against its strongest parameter.
pub fn text(rows: &[RowResult], sensitivity: &TablesSensitivity, band_width: f64) -> String {
    let mut out = String::from(
        "
how each row's tuning moves with the model's parameters (dβ₁⁰/dp by the implicit function theorem, ∂ρ/∂p at the tuned β₁⁰, both from the step's variational equations; every parameter's in the JSON). ρ at the optimum is the distance from the origin of the curve the step's four misses trace as β₁⁰ varies: a few micrometres in most rows, it changes V-like with every parameter, so its derivative holds only over the small change the last column gives.

",
    );
    let _ = writeln!(
        out,
        "| table | row | β₁⁰ moves most with, mrad per +1 % | ρ moves fastest with | ρ's derivative holds over |"
    );
    let _ = writeln!(out, "| ---: | ---: | --- | --- | ---: |");
    for (result, row) in rows.iter().zip(&sensitivity.rows) {
        let shown: Vec<String> = per_percent(&sensitivity.parameters, row)
            .iter()
            .take(NAMED)
            .map(|(name, e)| format!("{name} {e:+.3}"))
            .collect();
        let (name, range) = fastest_on_rho(&sensitivity.parameters, result.tuned.rho, row)
            .map_or(("none".to_string(), "-".to_string()), |(name, range)| {
                (name.to_string(), format!("±{range:.2e} %"))
            });
        let _ = writeln!(
            out,
            "| {} | {} | {} | {name} | {range} |",
            result.row.table,
            result.row.row,
            shown.join(", "),
        );
    }
    if let (Some(first), Some(row)) = (rows.first(), sensitivity.rows.first())
        && let Some((name, effect)) = per_percent(&sensitivity.parameters, row).first()
    {
        let _ = writeln!(
            out,
            "
row 1's band of β₁⁰ (ρ under the barrier, {:.4} rad wide) is left once the tuned β₁⁰ moves by half its width: about ±{:.1} % of {name} (table {} row {}, {effect:+.3} mrad per +1 %)",
            band_width,
            0.5 * band_width * 1e3 / effect.abs(),
            first.row.table,
            first.row.row,
        );
    }
    out
}

/// The first row's effects on the tuned β₁⁰ as a bar chart.
pub fn chart(first: &RowResult, parameters: &[String], row: &TunedSensitivity) -> String {
    let effects = per_percent(parameters, row);
    let bars = effects.iter().take(SHOWN).map(|(label, value)| Bar { label, value: *value });
    let groups =
        [BarGroup { title: "tuned beta0, mrad per +1 % of the parameter", bars: bars.collect() }];
    bar_chart(
        &format!(
            "Table {} row {}: what +1 % of each parameter does to the tuned beta0",
            first.row.table, first.row.row
        ),
        "the implicit function theorem on the step's variational equations",
        &groups,
    )
}
