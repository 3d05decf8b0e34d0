//! Many motions of one phase, in parallel (rayon): for each, the contact's feasibility
//! (`feasibility::Assessor`) streamed along the motion, so that a sweep of thousands of
//! scenarios stores nothing per instant.

use crate::feasibility::{Assessor, ContactSample, Feasibility, FeasibilityError};
use crate::inverse_dynamics::{InverseDynamicsError, Outputs, for_each_instant};
use exo_interface::motion::ProgrammeMotion;
use exo_interface::{ContactReactions, Model, PhaseId};
use rayon::prelude::*;
use thiserror::Error;

/// What every motion of a study shares: the phase, the time span and the contact watched.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Study {
    pub phase: PhaseId,
    pub duration: f64,
    /// Instants are `steps + 1`, from 0 to `duration`.
    pub steps: usize,
    /// Where the watched contact's reactions are among the phase's.
    pub contact: ContactReactions,
    /// The friction coefficient and half-length the motions are checked against (slipping and
    /// tipping are unchecked without them; the required values are computed either way).
    pub friction: Option<f64>,
    pub half_length: Option<f64>,
}

#[derive(Debug, Clone, PartialEq, Error)]
pub enum SweepError {
    #[error(transparent)]
    InverseDynamics(#[from] InverseDynamicsError),
    #[error(transparent)]
    Feasibility(#[from] FeasibilityError),
    #[error("motion {index}: {source}")]
    Motion { index: usize, source: Box<SweepError> },
}

/// The contact's feasibility along one motion.
pub fn assess_motion(
    d: &dyn Model,
    study: &Study,
    motion: &ProgrammeMotion,
) -> Result<Feasibility, SweepError> {
    let contact = study.contact;
    let mut assessor = Assessor::new(study.friction, study.half_length);
    let mut failure = None;
    for_each_instant(
        d,
        study.phase,
        motion,
        study.duration,
        study.steps,
        Outputs::ReactionsOnly,
        |t, _, _, reactions| {
            if failure.is_none()
                && let Err(error) =
                    ContactSample::of(contact, t, reactions).and_then(|s| assessor.push(&s))
            {
                failure = Some(error);
            }
        },
    )?;
    if let Some(error) = failure {
        return Err(error.into());
    }
    Ok(assessor.finish()?)
}

/// [`assess_motion`] for `count` motions built by `motion_of(index)`, in parallel; results in
/// index order. `done` is called once per finished motion (a progress bar). Where motions
/// fail, the error is the first one's in index order, whichever thread finished first (a
/// parallel collect into a `Result` keeps whichever error it meets first).
pub fn sweep(
    d: &dyn Model,
    study: &Study,
    count: usize,
    motion_of: &(dyn Fn(usize) -> ProgrammeMotion + Sync),
    done: &(dyn Fn() + Sync),
) -> Result<Vec<Feasibility>, SweepError> {
    let results: Vec<Result<Feasibility, SweepError>> = (0..count)
        .into_par_iter()
        .map(|index| {
            let result = assess_motion(d, study, &motion_of(index))
                .map_err(|source| SweepError::Motion { index, source: Box::new(source) });
            done();
            result
        })
        .collect();
    results.into_iter().collect()
}
