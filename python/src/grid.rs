//! A feasibility scenario over a grid: each row sets given parameters of the model and the
//! scenario's numbers (`rate`, every approach law's λ; `deviation`, the scale of its initial
//! deviation), runs the motion and assesses the contact (`exo_runtime::sweep`), rows in
//! parallel. `exo_dynamics.sweep` builds the grid and sends chunks of rows to an executor.

use crate::errors;
use crate::model::{PyModel, array};
use crate::states::Input;
use exo_interface::{Model, ParameterId};
use exo_model_spec::scenario::Scenario;
use exo_runtime::feasibility::FeasibilityError;
use exo_runtime::sweep::{Study, SweepError, assess_motion};
use numpy::PyUntypedArrayMethods;
use pyo3::prelude::*;
use pyo3::types::PyDict;
use rayon::prelude::*;
use std::path::PathBuf;

/// The scenario's numbers a grid may set, besides the model's given parameters.
const SCENARIO_NUMBERS: [&str; 2] = ["rate", "deviation"];

/// What one grid column sets.
#[derive(Clone, Copy)]
enum Column {
    Parameter(ParameterId),
    Rate,
    Deviation,
}

/// One row's results. A motion whose foot lifts off needs an infinite friction coefficient
/// and foot length (none makes it feasible), and its least normal force is the first one at
/// or below zero.
struct Row {
    friction: f64,
    half_length: Option<f64>,
    min_normal: f64,
    feasible: bool,
    lifts_off: bool,
}

/// `feasibility_grid(model, scenario, names, rows)`: for each row of `rows` (one column per
/// name), {"required_friction_coefficient", "min_normal_force_n", "feasible", "lifts_off",
/// "required_half_foot_length_m" (a contact with a moment reaction only)}, arrays over rows;
/// a row whose foot lifts off requires infinite ratios ([`Row`]).
#[pyfunction]
#[pyo3(signature = (model, scenario, names, rows))]
pub fn feasibility_grid<'py>(
    py: Python<'py>,
    model: &PyModel,
    scenario: Option<PathBuf>,
    names: Vec<String>,
    rows: Input<'py>,
) -> PyResult<Bound<'py, PyDict>> {
    let info = model.info();
    let scenario = exo_cli::read_scenario(info, scenario.as_deref())
        .map_err(|failure| errors::from_failure(py, &failure))?;
    let given = info.given_parameter_names();
    let columns = names
        .iter()
        .map(|name| match name.as_str() {
            "rate" => Ok(Column::Rate),
            "deviation" => Ok(Column::Deviation),
            _ if given.contains(&name.as_str()) => {
                info.parameter(name).map(Column::Parameter).map_err(|e| errors::argument("grid", e))
            }
            _ => {
                let allowed: Vec<&str> =
                    SCENARIO_NUMBERS.iter().copied().chain(given.iter().copied()).collect();
                Err(errors::argument(
                    "grid",
                    exo_interface::names::unknown_name(name, "grid name", &allowed),
                ))
            }
        })
        .collect::<PyResult<Vec<Column>>>()?;
    if rows.shape().len() != 2 || rows.shape()[1] != columns.len() {
        return Err(errors::argument(
            "rows",
            format!(
                "shape {:?}: give one row per grid point, {} columns",
                rows.shape(),
                columns.len()
            ),
        ));
    }
    let values = crate::states::values(&rows)?;
    if let Some(place) = values.iter().position(|v| !v.is_finite()) {
        let (row, column) = (place / columns.len(), place % columns.len());
        return Err(errors::argument(
            "grid",
            format!("row {row}: {} = {} is not finite", names[column], values[place]),
        ));
    }
    let base = model.model.as_ref();
    let results: Vec<Result<Row, String>> = crate::threads::detached(py, || {
        values
            .par_chunks(columns.len().max(1))
            .map(|row| assess_row(base, &scenario, &columns, row))
            .collect()
    });
    let count = results.len();
    let mut table = Vec::with_capacity(count);
    for (index, result) in results.into_iter().enumerate() {
        let row = result.map_err(|why| {
            let at = &values[index * columns.len()..(index + 1) * columns.len()];
            let point: Vec<String> =
                names.iter().zip(at).map(|(name, value)| format!("{name} = {value}")).collect();
            errors::model(format!("grid row {index} ({}): {why}", point.join(", ")))
        })?;
        table.push(row);
    }
    let dict = PyDict::new(py);
    let column = |f: fn(&Row) -> f64| table.iter().map(f).collect::<Vec<f64>>();
    dict.set_item(
        "required_friction_coefficient",
        array(py, vec![count], column(|r| r.friction))?,
    )?;
    dict.set_item("min_normal_force_n", array(py, vec![count], column(|r| r.min_normal))?)?;
    if scenario.reactions.moment.is_some() {
        let half = column(|r| r.half_length.unwrap_or_default());
        dict.set_item("required_half_foot_length_m", array(py, vec![count], half)?)?;
    }
    for (key, flag) in
        [("feasible", (|r: &Row| r.feasible) as fn(&Row) -> bool), ("lifts_off", |r| r.lifts_off)]
    {
        let flags: Vec<bool> = table.iter().map(flag).collect();
        dict.set_item(key, numpy::PyArray1::from_vec(py, flags))?;
    }
    Ok(dict)
}

/// One grid row: the model with its parameters, the scenario with its numbers, assessed.
fn assess_row(
    base: &dyn Model,
    scenario: &Scenario,
    columns: &[Column],
    row: &[f64],
) -> Result<Row, String> {
    let changes: Vec<(ParameterId, f64)> = columns
        .iter()
        .zip(row)
        .filter_map(|(column, &value)| match column {
            Column::Parameter(id) => Some((*id, value)),
            _ => None,
        })
        .collect();
    let owned;
    let model: &dyn Model = if changes.is_empty() {
        base
    } else {
        let mut copy = base.clone_box();
        copy.set_parameters(&changes).map_err(|e| e.to_string())?;
        owned = copy;
        owned.as_ref()
    };
    let pick = |wanted: fn(&Column) -> bool| {
        columns.iter().zip(row).find(|(column, _)| wanted(column)).map(|(_, &value)| value)
    };
    let rate = pick(|c| matches!(c, Column::Rate));
    let deviation = pick(|c| matches!(c, Column::Deviation)).unwrap_or(1.0);
    let contact = model.contact_limits(scenario.contact).map_err(|e| e.to_string())?;
    let limits = scenario.checked_limits(contact);
    let study = Study {
        phase: scenario.phase,
        duration: scenario.duration_s,
        steps: scenario.steps(),
        contact: scenario.reactions,
        friction: limits.friction,
        half_length: limits.half_length,
    };
    let motion = scenario.varied_motion(rate, deviation);
    match assess_motion(model, &study, &motion) {
        Ok(report) => Ok(Row {
            friction: report.required_friction.value,
            half_length: report.required_half_length.map(|a| a.value),
            min_normal: report.min_normal_force.value,
            feasible: report.feasible(),
            lifts_off: false,
        }),
        Err(SweepError::Feasibility(FeasibilityError::LiftOff { normal, .. })) => Ok(Row {
            friction: f64::INFINITY,
            half_length: scenario.reactions.moment.map(|_| f64::INFINITY),
            min_normal: normal,
            feasible: false,
            lifts_off: true,
        }),
        Err(error) => Err(error.to_string()),
    }
}
