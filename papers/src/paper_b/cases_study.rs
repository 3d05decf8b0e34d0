//! Paper B's full-step cases studied on a model: every case run, at the paper's β₀ and with
//! β₀ tuned ([`crate::paper_b::cases::run_case`]), with the cases file's reading and with each
//! other reading it lists of what the paper leaves open, all in parallel; the first law's
//! gains read in each of their possible units; and ρ against β₀ for every case.

use crate::paper_b::cases::{CaseResult, Cases, Reading, SEARCH, run_case, watch};
use crate::paper_b::full_step::full_step;
use crate::paper_b::step::{Biped, BipedNames, WalkError};
use crate::paper_b::torso::{GainUnits, TwoPhaseTorso};
use crate::parallel::in_order;
use crate::progress::Progress;
use exo_interface::{Model, ModelError, ParameterId};
use rayon::prelude::*;
use thiserror::Error;

/// Why the cases could not be studied.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum CasesStudyError {
    #[error(transparent)]
    Walk(#[from] WalkError),
    /// The model lacks the load parameter the cases name.
    #[error("the cases' load: {0}")]
    Load(ModelError),
    /// A case failed under a reading; `case` counts from 1, as the report does.
    #[error("case {case} with {reading} reading: {source}")]
    Case { case: usize, reading: String, source: Box<WalkError> },
}

/// A reading of what the paper leaves open, by name, and what it gave for every case.
#[derive(Debug, Clone)]
pub struct ReadingResults {
    pub name: String,
    /// In the cases' order.
    pub results: Vec<CaseResult>,
}

/// The first law's desired torso range for the first law-1 case under one reading of the
/// gains' units, and ρ of that case's step at the paper's β₀ (or why it could not run).
#[derive(Debug, Clone, PartialEq)]
pub struct UnitsResult {
    pub units: GainUnits,
    pub psi_range: [f64; 2],
    pub rho: Result<f64, WalkError>,
}

/// What the cases gave.
#[derive(Debug, Clone)]
pub struct CasesStudy {
    /// Every case with the cases file's own reading.
    pub own: Vec<CaseResult>,
    /// The cases file's other readings, in its order.
    pub others: Vec<ReadingResults>,
    /// One per [`GainUnits::ALL`]; empty if no case uses the first law.
    pub gain_units: Vec<UnitsResult>,
    /// ρ (cm) against β₀ for every case, at 41 points over the search range; a β₀ the
    /// controller cannot finish a step with is left out.
    pub rho_curves: Vec<Vec<(f64, f64)>>,
}

/// The name the report gives the cases file's own reading.
pub const OWN_READING: &str = "the file's";

/// Studies `cases` on `model` (a biped laid out as paper B's, with a double-support phase);
/// the runs of every case under every reading are one pass of `progress`.
pub fn study_cases(
    model: &dyn Model,
    cases: &Cases,
    progress: &dyn Progress,
) -> Result<CasesStudy, CasesStudyError> {
    let biped = Biped::new(model, &BipedNames::default())?;
    let load = model.info().parameter(&cases.load_parameter).map_err(CasesStudyError::Load)?;
    let mut readings = vec![(OWN_READING.to_string(), Reading::default())];
    for &share in &cases.other_horizontal_shares {
        readings.push((
            format!("chi2 = {share}·chi1"),
            Reading { horizontal_share: Some(share), ..Reading::default() },
        ));
    }
    for &start in &cases.other_heel_off_starts {
        readings.push((
            format!("heel off at {start} of the leg"),
            Reading { heel_off_start: Some(start), ..Reading::default() },
        ));
    }
    let jobs: Vec<(usize, usize)> =
        (0..readings.len()).flat_map(|r| (0..cases.cases.len()).map(move |c| (r, c))).collect();
    progress.begin(jobs.len(), "cases and readings tuned");
    let solved = in_order(jobs.par_iter().map(|&(r, c)| {
        let mut copy = model.clone_box();
        let result = run_case(copy.as_mut(), &biped, cases, load, &cases.cases[c], &readings[r].1);
        progress.advance();
        result.map(|result| (r, result)).map_err(|source| CasesStudyError::Case {
            case: c + 1,
            reading: readings[r].0.clone(),
            source: Box::new(source),
        })
    }));
    progress.end();
    let mut results: Vec<Vec<CaseResult>> = vec![Vec::new(); readings.len()];
    for (r, result) in solved? {
        results[r].push(result);
    }
    let mut by_reading = readings
        .into_iter()
        .zip(results)
        .map(|((name, _), results)| ReadingResults { name, results });
    let own = by_reading.next().map(|r| r.results).unwrap_or_default();
    let others = by_reading.collect();
    let gain_units = gain_readings(model, &biped, cases)?;
    let rho_curves = rho_curves(model, &biped, cases, load)?;
    Ok(CasesStudy { own, others, gain_units, rho_curves })
}

fn gain_readings(
    model: &dyn Model,
    biped: &Biped,
    cases: &Cases,
) -> Result<Vec<UnitsResult>, WalkError> {
    // The first law's case: the one with gains (the scenario file's check ties them to law 1).
    let Some((case, printed)) = cases.cases.iter().find_map(|c| Some((c, c.gains?))) else {
        return Ok(Vec::new());
    };
    let torso = biped.torso(model)?;
    let gait = cases.gait();
    in_order(GainUnits::ALL.par_iter().map(|&units| {
        let reading = Reading { units, ..Reading::default() };
        let settings = cases.settings(case, case.beta0_rad, &reading);
        let law =
            TwoPhaseTorso::new(gait, &torso, cases.double_support_s, &printed.in_units(units))
                .ok_or(WalkError::NoPeriodicTorsoLaw)?;
        let psi = (0..=700).map(|k| law.at(gait.period * f64::from(k) / 700.0).value);
        let psi_range =
            psi.fold([f64::INFINITY, f64::NEG_INFINITY], |[l, h], v| [l.min(v), h.max(v)]);
        let mut copy = model.clone_box();
        let rho = watch(copy.as_mut(), biped, &settings).map(|w| w.rho);
        Ok(UnitsResult { units, psi_range, rho })
    }))
}

fn rho_curves(
    model: &dyn Model,
    biped: &Biped,
    cases: &Cases,
    load: ParameterId,
) -> Result<Vec<Vec<(f64, f64)>>, WalkError> {
    let [low, high] = SEARCH.range;
    in_order(cases.cases.par_iter().map(|case| {
        let mut copy = model.clone_box();
        copy.set_parameter(load, cases.load_kg)?;
        (0..=40)
            .filter_map(|k| {
                let angle = low + (high - low) * f64::from(k) / 40.0;
                let settings = cases.settings(case, angle, &Reading::default());
                match full_step(copy.as_mut(), biped, &settings, None) {
                    Ok(end) => Some(Ok((angle, 100.0 * end.end.rho))),
                    Err(WalkError::Control(_)) => None,
                    Err(error) => Some(Err(error)),
                }
            })
            .collect()
    }))
}
