//! Is paper B's gait periodic, and stable? For every setting of the cases file, at the
//! paper's β₀ and at the β₀ tuned for the most accurate single step, the periodic gait
//! ([`crate::paper_b::periodic_gait`]), which may climb or descend, and the periodic gait on
//! level ground with β₀ chosen for it, each with its Floquet multipliers and whether its step
//! can be walked, the cases in parallel. A setting whose fixed point Newton's method does not find from
//! the desired start is reported with why, not dropped.

use crate::paper_b::cases::{Cases, Reading, SEARCH};
use crate::paper_b::full_step::tune_full_step;
use crate::paper_b::periodic_gait::{PeriodicGait, PeriodicGaitError, Unknowns, periodic_gait};
use crate::paper_b::step::{Biped, BipedNames, WalkError};
use crate::paper_b::walking::WalkSettings;
use crate::parallel::in_order;
use crate::progress::Progress;
use exo_interface::{Model, ModelError};
use rayon::prelude::*;
use thiserror::Error;

#[derive(Debug, Clone, PartialEq, Error)]
pub enum PeriodicStudyError {
    #[error(transparent)]
    Walk(#[from] WalkError),
    #[error("the cases' load: {0}")]
    Load(ModelError),
    /// A case's β₀ could not be tuned; `case` counts from 1.
    #[error("case {case}: tuning β₀: {source}")]
    Tuning { case: usize, source: Box<WalkError> },
}

/// Where a row's β₀ comes from.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Beta0 {
    /// The paper's, the gait free to climb or descend.
    Paper,
    /// Tuned for the most accurate single step, the gait free to climb or descend.
    Tuned,
    /// Chosen by Newton's method with the start, from the tuned one, so that the gait repeats
    /// on level ground.
    LevelGround,
}

/// One setting's periodic gait.
#[derive(Debug, Clone, PartialEq)]
pub struct PeriodicRow {
    /// From 0, in the cases file.
    pub case: usize,
    pub beta0: Beta0,
    /// β₀ the search started from.
    pub neutral_angle: f64,
    pub gait: Result<PeriodicGait, PeriodicGaitError>,
}

/// Every case at the paper's and at the tuned β₀, and on level ground, in that order case by
/// case, on a floor of `friction` (if known) with touchdowns of `touchdown_duration`; the cases
/// are one pass of `progress`.
pub fn study_periodic_gaits(
    model: &dyn Model,
    cases: &Cases,
    friction: Option<f64>,
    touchdown_duration: f64,
    progress: &dyn Progress,
) -> Result<Vec<PeriodicRow>, PeriodicStudyError> {
    let biped = Biped::new(model, &BipedNames::default())?;
    let load = model.info().parameter(&cases.load_parameter).map_err(PeriodicStudyError::Load)?;
    progress.begin(cases.cases.len(), "cases' periodic gaits");
    let rows = in_order((0..cases.cases.len()).into_par_iter().map(|index| {
        let mut copy = model.clone_box();
        copy.set_parameter(load, cases.load_kg).map_err(PeriodicStudyError::Load)?;
        let case = &cases.cases[index];
        let paper = cases.settings(case, case.beta0_rad, &Reading::default());
        let tuned = tune_full_step(copy.as_mut(), &biped, &paper, &SEARCH).map_err(|source| {
            PeriodicStudyError::Tuning { case: index + 1, source: Box::new(source) }
        })?;
        let tuned = cases.settings(case, tuned.neutral_angle, &Reading::default());
        let runs = [
            (Beta0::Paper, paper, Unknowns::Start),
            (Beta0::Tuned, tuned, Unknowns::Start),
            (Beta0::LevelGround, tuned, Unknowns::LevelGround),
        ];
        let rows: Vec<PeriodicRow> = runs
            .into_iter()
            .map(|(beta0, step, unknowns)| {
                let settings = WalkSettings { step, steps: 1, friction, touchdown_duration };
                PeriodicRow {
                    case: index,
                    beta0,
                    neutral_angle: step.step.neutral_angle,
                    gait: periodic_gait(copy.as_mut(), &biped, &settings, unknowns),
                }
            })
            .collect();
        progress.advance();
        Ok::<_, PeriodicStudyError>(rows)
    }));
    progress.end();
    Ok(rows?.into_iter().flatten().collect())
}
