//! Inverse dynamics in a phase: the torques and reactions that produce given accelerations,
//! from the closed form where the phase has one, otherwise from the phase's mixed system with
//! every acceleration known (least squares, with the residual saying how well the motion can
//! be produced); and the same along a programme motion.

use crate::dynamics::{Dynamics, DynamicsError};
use crate::motion::{MotionState, ProgrammeMotion};
use nalgebra::DVector;
use thiserror::Error;

/// Torques and reactions at one state.
#[derive(Debug, Clone, PartialEq)]
pub struct Loads {
    pub torques: Vec<f64>,
    pub reactions: Vec<f64>,
    /// 0 in closed form; otherwise |A·x − b| of the least-squares solution: large when the
    /// accelerations break the phase's constraints or need forces no actuator gives.
    pub residual: f64,
}

#[derive(Debug, Clone, PartialEq, Error)]
pub enum InverseDynamicsError {
    #[error(transparent)]
    Model(#[from] DynamicsError),
    #[error("the phase's system cannot be solved at t = {t} s: {reason}")]
    Unsolvable { t: f64, reason: String },
    #[error("the torques or reactions are not finite at t = {t} s (a singular pose?)")]
    NotFinite { t: f64 },
}

/// Torques and reactions of `phase` at (q, q̇, q̈).
pub fn loads(
    d: &dyn Dynamics,
    phase: &str,
    q: &[f64],
    qd: &[f64],
    qdd: &[f64],
) -> Result<Loads, InverseDynamicsError> {
    loads_with(d, phase, has_closed_form(d, phase), q, qd, qdd)
}

fn has_closed_form(d: &dyn Dynamics, phase: &str) -> bool {
    d.phases().iter().any(|p| p.name == phase && p.closed_form)
}

/// [`loads`] with the phase's kind already known (looked up once per motion, not per instant).
fn loads_with(
    d: &dyn Dynamics,
    phase: &str,
    closed: bool,
    q: &[f64],
    qd: &[f64],
    qdd: &[f64],
) -> Result<Loads, InverseDynamicsError> {
    let result = if closed {
        let (reactions, torques) = d.closed_form(phase, q, qd, qdd)?;
        Loads {
            torques: torques.iter().copied().collect(),
            reactions: reactions.iter().copied().collect(),
            residual: 0.0,
        }
    } else {
        let (a, b) = d.mixed_system(phase, q, qd)?;
        let n = q.len();
        let rhs = b - a.columns(0, n) * DVector::from_row_slice(qdd);
        let unknowns = a.columns(n, a.ncols() - n).into_owned();
        let solution = unknowns.clone().svd(true, true).solve(&rhs, 1e-12).map_err(|reason| {
            InverseDynamicsError::Unsolvable { t: f64::NAN, reason: reason.to_string() }
        })?;
        let residual = (&unknowns * &solution - &rhs).norm();
        let actuators = d.actuators().len();
        Loads {
            torques: solution.iter().take(actuators).copied().collect(),
            reactions: solution.iter().skip(actuators).copied().collect(),
            residual,
        }
    };
    Ok(result)
}

/// The state and loads at one instant of a motion.
#[derive(Debug, Clone, PartialEq)]
pub struct Instant {
    pub t: f64,
    pub state: MotionState,
    pub loads: Loads,
}

/// Inverse dynamics at `steps + 1` instants from 0 to `duration`.
pub fn along_motion(
    d: &dyn Dynamics,
    phase: &str,
    motion: &ProgrammeMotion,
    duration: f64,
    steps: usize,
) -> Result<Vec<Instant>, InverseDynamicsError> {
    let mut instants = Vec::with_capacity(steps + 1);
    let closed = has_closed_form(d, phase);
    for k in 0..=steps {
        let t = duration * k as f64 / steps.max(1) as f64;
        let state = motion.at(t);
        let loads =
            loads_with(d, phase, closed, &state.q, &state.qd, &state.qdd).map_err(|e| match e {
                InverseDynamicsError::Unsolvable { reason, .. } => {
                    InverseDynamicsError::Unsolvable { t, reason }
                }
                other => other,
            })?;
        if !loads.torques.iter().chain(&loads.reactions).all(|v| v.is_finite()) {
            return Err(InverseDynamicsError::NotFinite { t });
        }
        instants.push(Instant { t, state, loads });
    }
    Ok(instants)
}
