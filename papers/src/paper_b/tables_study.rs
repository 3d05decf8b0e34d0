//! Paper B's Tables 1 and 2 studied on a model: every row tuned in parallel
//! ([`crate::paper_b::tables::run_row`]), the band of β₁⁰ about the first row's optimum where
//! ρ stays under the paper's barrier and ρ over it, ρ with no spring (c = 0) for every row,
//! and every row tuned again under each of the model file's variants that leave the load
//! alone (the other readings of what the paper leaves unstated), with how far each moves the
//! tuned β₁⁰; and, if asked, how every row's tuning moves with each given parameter
//! ([`crate::paper_b::tuning::tuned_sensitivity`]).

use crate::paper_b::step::{Biped, BipedNames, StepSettings, WalkError, single_support_step};
use crate::paper_b::tables::{Row, RowResult, Tables, run_row};
use crate::paper_b::tuning::{TunedSensitivity, band, tuned_sensitivity};
use crate::parallel::in_order;
use crate::progress::Progress;
use exo_interface::{Model, ModelError, ParameterId};
use exo_model_spec::model::Variant;
use rayon::prelude::*;
use thiserror::Error;

/// Why the tables could not be studied.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum TablesStudyError {
    #[error(transparent)]
    Walk(#[from] WalkError),
    /// The model lacks the load parameter the tables name.
    #[error("the tables' load: {0}")]
    Load(ModelError),
    #[error("the tables have no rows")]
    NoRows,
    /// A row could not be run (a pose out of reach, no neutral angle that finishes a step).
    #[error("table {} row {}: {source}", row.table, row.row)]
    Row { row: Row, source: Box<WalkError> },
}

/// The rows tuned under one of the model file's variants.
#[derive(Debug, Clone, PartialEq)]
pub struct VariantRows {
    pub name: String,
    /// In the tables' order.
    pub rows: Vec<RowResult>,
    pub shift: VariantShift,
}

/// How far a variant moves the tuning from the model file's own.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct VariantShift {
    /// The mean shift of the tuned β₁⁰, and the largest absolute one, rad.
    pub mean: f64,
    pub largest: f64,
    /// The largest ρ at the variant's optimum, cm.
    pub largest_rho_cm: f64,
}

/// What the tables gave.
#[derive(Debug, Clone, PartialEq)]
pub struct TablesStudy {
    /// Every row tuned with the model file's values, in the tables' order.
    pub rows: Vec<RowResult>,
    /// The ends of the band of β₁⁰ about the first row's optimum where ρ stays under the
    /// barrier, rad.
    pub band: [f64; 2],
    /// ρ against β₁⁰ about the first row's optimum: (β₁⁰, ρ in cm) at 81 points over ±0.04 rad.
    pub rho_curve: Vec<(f64, f64)>,
    /// The lowest and highest ρ with no spring across the rows, cm.
    pub no_spring_rho_cm: [f64; 2],
    /// Empty unless variants were asked for.
    pub variants: Vec<VariantRows>,
    /// Each row's tuning differentiated by the given parameters, if asked for.
    pub sensitivity: Option<TablesSensitivity>,
}

/// Every row's tuning differentiated.
#[derive(Debug, Clone, PartialEq)]
pub struct TablesSensitivity {
    /// The given parameters, in the order of the derivatives.
    pub parameters: Vec<String>,
    /// In the tables' order.
    pub rows: Vec<TunedSensitivity>,
}

/// Studies `tables` on `model` (a biped laid out as paper B's), with each of `variants` that
/// leave the load alone, and with every row's tuning differentiated if `sensitivity`.
pub fn study_tables(
    model: &dyn Model,
    tables: &Tables,
    variants: &[Variant],
    sensitivity: bool,
    progress: &dyn Progress,
) -> Result<TablesStudy, TablesStudyError> {
    let biped = Biped::new(model, &BipedNames::default())?;
    let load = model.info().parameter(&tables.load_parameter).map_err(TablesStudyError::Load)?;
    let rows = tune_rows(model, &biped, tables, load, &[], "rows", progress)?;
    let first = rows.first().ok_or(TablesStudyError::NoRows)?;
    let mut first_model = model.clone_box();
    first_model.set_parameter(load, first.row.load_kg).map_err(WalkError::from)?;
    let settings = StepSettings::paper(
        first.row.gait(tables.swing_height_cm),
        tables.stiffness_nm,
        first.tuned.neutral_angle,
    );
    let barrier = tables.barrier_cm / 100.0;
    let band = band(first_model.as_mut(), &biped, &settings, &first.tuned, barrier)?;
    let rho_curve = rho_curve(first_model.as_mut(), &biped, &settings, first)?;
    let no_spring_rho_cm = no_spring_rho_cm(model, &biped, tables, load)?;
    let mut variant_rows = Vec::new();
    for variant in variants.iter().filter(|v| v.values.iter().all(|(id, _)| id.0 != load.index())) {
        let values: Vec<(ParameterId, f64)> =
            variant.values.iter().map(|(id, value)| (ParameterId::new(id.0), *value)).collect();
        let results = tune_rows(model, &biped, tables, load, &values, &variant.name, progress)?;
        let shift = shift(&rows, &results);
        variant_rows.push(VariantRows { name: variant.name.clone(), rows: results, shift });
    }
    let sensitivity =
        sensitivity.then(|| differentiate_rows(model, &biped, tables, load, &rows, progress));
    Ok(TablesStudy {
        rows,
        band,
        rho_curve,
        no_spring_rho_cm,
        variants: variant_rows,
        sensitivity: sensitivity.transpose()?,
    })
}

/// Every tuned row differentiated, in parallel; one pass of `progress`.
fn differentiate_rows(
    model: &dyn Model,
    biped: &Biped,
    tables: &Tables,
    load: ParameterId,
    rows: &[RowResult],
    progress: &dyn Progress,
) -> Result<TablesSensitivity, TablesStudyError> {
    let parameters = model.info().given_parameter_names().iter().map(|s| s.to_string()).collect();
    progress.begin(rows.len(), "rows differentiated");
    let results = in_order(rows.par_iter().map(|result| {
        let mut copy = model.clone_box();
        let row = &result.row;
        let settings = StepSettings::paper(
            row.gait(tables.swing_height_cm),
            tables.stiffness_nm,
            result.tuned.neutral_angle,
        );
        let differentiated = copy
            .set_parameter(load, row.load_kg)
            .map_err(WalkError::from)
            .and_then(|()| tuned_sensitivity(copy.as_mut(), biped, &settings, &result.tuned))
            .map_err(|source| TablesStudyError::Row { row: *row, source: Box::new(source) });
        progress.advance();
        differentiated
    }));
    progress.end();
    Ok(TablesSensitivity { parameters, rows: results? })
}

/// Every row tuned, in parallel (one model copy per row), with `values` set first; one pass
/// of `progress`, of "`what` tuned".
fn tune_rows(
    model: &dyn Model,
    biped: &Biped,
    tables: &Tables,
    load: ParameterId,
    values: &[(ParameterId, f64)],
    what: &str,
    progress: &dyn Progress,
) -> Result<Vec<RowResult>, TablesStudyError> {
    progress.begin(tables.rows.len(), &format!("{what} tuned"));
    let results = in_order(tables.rows.par_iter().map(|row| {
        let mut copy = model.clone_box();
        let result = copy
            .set_parameters(values)
            .map_err(WalkError::from)
            .and_then(|()| run_row(copy.as_mut(), biped, tables, load, row))
            .map_err(|source| TablesStudyError::Row { row: *row, source: Box::new(source) });
        progress.advance();
        result
    }));
    progress.end();
    results
}

/// ρ(β₁⁰) about the first row's optimum: (β₁⁰, ρ in cm) at 81 points over ±0.04 rad.
fn rho_curve(
    model: &mut dyn Model,
    biped: &Biped,
    settings: &StepSettings,
    first: &RowResult,
) -> Result<Vec<(f64, f64)>, WalkError> {
    let centre = first.tuned.neutral_angle;
    (0..81)
        .map(|k| {
            let angle = centre - 0.04 + 0.001 * k as f64;
            let settings = StepSettings { neutral_angle: angle, ..*settings };
            Ok((angle, 100.0 * single_support_step(model, biped, &settings, false, None)?.rho))
        })
        .collect()
}

/// The range of ρ (cm) across the rows with no spring (c = 0, so β₁⁰ does not matter), the
/// rows in parallel.
fn no_spring_rho_cm(
    model: &dyn Model,
    biped: &Biped,
    tables: &Tables,
    load: ParameterId,
) -> Result<[f64; 2], TablesStudyError> {
    let rho = in_order(tables.rows.par_iter().map(|row| {
        let mut model = model.clone_box();
        let settings = StepSettings::paper(row.gait(tables.swing_height_cm), 0.0, 0.0);
        model
            .set_parameter(load, row.load_kg)
            .map_err(WalkError::from)
            .and_then(|()| single_support_step(model.as_mut(), biped, &settings, false, None))
            .map(|end| end.rho)
            .map_err(|source| TablesStudyError::Row { row: *row, source: Box::new(source) })
    }))?;
    let lowest = rho.iter().copied().fold(f64::INFINITY, f64::min);
    let highest = rho.iter().copied().fold(0.0, f64::max);
    Ok([lowest * 100.0, highest * 100.0])
}

/// How far the variant's `results` move the tuned β₁⁰ from the model file's own `rows`.
fn shift(rows: &[RowResult], results: &[RowResult]) -> VariantShift {
    let shifts: Vec<f64> = results
        .iter()
        .zip(rows)
        .map(|(variant, own)| variant.tuned.neutral_angle - own.tuned.neutral_angle)
        .collect();
    VariantShift {
        mean: shifts.iter().sum::<f64>() / shifts.len().max(1) as f64,
        largest: shifts.iter().fold(0.0f64, |m, s| m.max(s.abs())),
        largest_rho_cm: results.iter().fold(0.0f64, |m, r| m.max(r.tuned.rho * 100.0)),
    }
}
