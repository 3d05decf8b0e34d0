//! How far paper B's gait holds: walks ([`crate::paper_b::walking`]) from a step's start
//! perturbed in the torso's angle and rate, over a grid, and in the passive ankle's angle, along
//! a line, each walked until it fails or has walked the settings' steps, in parallel. What each
//! start walked is counted in completed steps, with the failure that stopped it.
//!
//! The ankle's perturbation turns the front shin about the front foot with the thigh's angle
//! kept, so the hip moves with it (the foot stays at the origin, both feet stay still); the
//! torso's turns the torso alone.

use crate::paper_b::leg::Reach;
use crate::paper_b::periodic_gait::StepStart;
use crate::paper_b::step::{Biped, WalkError};
use crate::paper_b::walking::{WalkFailureReason, WalkSettings, walk_from};
use crate::parallel::in_order;
use crate::progress::Progress;
use exo_interface::Model;
use rayon::prelude::*;

/// A change of a step's start.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Perturbation {
    /// Of ψ, rad.
    pub torso: f64,
    /// Of ψ̇, rad/s.
    pub torso_rate: f64,
    /// Of the front shin's angle β₁, rad.
    pub ankle: f64,
}

impl Perturbation {
    /// `start` changed by this, for `biped` as measured; an error if the front leg cannot
    /// reach its foot from the start's hip.
    pub fn applied(&self, biped: &Biped, start: &StepStart) -> Result<StepStart, WalkError> {
        let mut moved = *start;
        moved.torso = [start.torso[0] + self.torso, start.torso[1] + self.torso_rate];
        let leg = biped.legs[0];
        // The front leg's angles at the start (its foot at the origin), then the shin turned
        // with the thigh kept: the hip is where that leg puts it.
        let reach = Reach {
            vector: [-start.hip[0], -start.hip[1]],
            rate: [0.0; 2],
            acceleration: [0.0; 2],
        };
        let (thigh, shin) =
            leg.solve(&reach).map_err(|error| WalkError::Reach { leg: "front", t: 0.0, error })?;
        let [dx, dy] = leg.reach(thigh.value, shin.value + self.ankle);
        moved.hip = [-dx, -dy];
        Ok(moved)
    }
}

/// What one start walked.
#[derive(Debug, Clone, PartialEq)]
pub struct Outcome {
    pub perturbation: Perturbation,
    /// Completed steps.
    pub steps: usize,
    /// Why it stopped short, if it did.
    pub failure: Option<WalkFailureReason>,
}

/// The grid and the line walked.
#[derive(Debug, Clone, PartialEq)]
pub struct Region {
    pub torso: Vec<f64>,
    pub torso_rate: Vec<f64>,
    /// `grid[row][column]` at ψ̇ change `torso_rate[row]`, ψ change `torso[column]`.
    pub grid: Vec<Vec<Outcome>>,
    /// Along the ankle's changes, in their order.
    pub ankle: Vec<Outcome>,
}

/// Walks `settings` from `start` changed by every (`torso`, `torso_rate`) pair and by every
/// change of the ankle in `ankle`; the walks are one pass of `progress`.
pub fn walk_region(
    model: &dyn Model,
    biped: &Biped,
    settings: &WalkSettings,
    start: &StepStart,
    [torso, torso_rate, ankle]: [&[f64]; 3],
    progress: &dyn Progress,
) -> Result<Region, WalkError> {
    let biped = &biped.measured(model)?;
    let mut changes: Vec<Perturbation> = torso_rate
        .iter()
        .flat_map(|&rate| {
            torso.iter().map(move |&angle| Perturbation {
                torso: angle,
                torso_rate: rate,
                ankle: 0.0,
            })
        })
        .collect();
    changes.extend(ankle.iter().map(|&ankle| Perturbation { ankle, ..Perturbation::default() }));
    progress.begin(changes.len(), "perturbed walks");
    let n = model.info().coordinates.len();
    let outcomes = in_order(changes.par_iter().map(|&perturbation| {
        let mut copy = model.clone_box();
        let state = perturbation.applied(biped, start).and_then(|moved| moved.state(biped, n));
        let outcome = match state {
            Ok([q, qd]) => {
                let walked = walk_from(copy.as_mut(), biped, settings, Some([&q, &qd]), None)?;
                Outcome {
                    perturbation,
                    steps: walked.steps.len(),
                    failure: walked.failure.map(|f| f.reason),
                }
            }
            // A start whose legs cannot reach their feet is a start that cannot walk.
            Err(error) => {
                Outcome { perturbation, steps: 0, failure: Some(WalkFailureReason::Step(error)) }
            }
        };
        progress.advance();
        Ok::<_, WalkError>(outcome)
    }));
    progress.end();
    let mut outcomes = outcomes?;
    let line = outcomes.split_off(torso.len() * torso_rate.len());
    let grid = outcomes.chunks(torso.len().max(1)).map(<[Outcome]>::to_vec).collect();
    Ok(Region { torso: torso.to_vec(), torso_rate: torso_rate.to_vec(), grid, ankle: line })
}
