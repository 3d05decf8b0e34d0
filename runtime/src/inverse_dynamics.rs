//! Inverse dynamics in a phase: the torques and reactions that produce given accelerations,
//! from the closed form where the phase has one, otherwise from the phase's mixed system with
//! every acceleration known (least squares, with the residual saying how well the motion can
//! be produced); and the same along a programme motion.

use crate::dynamics::{Dynamics, DynamicsError};
use crate::motion::ProgrammeMotion;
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

/// A motion with its loads, instant by instant, stored as flat arrays (one allocation per
/// quantity rather than per instant).
#[derive(Debug, Clone, PartialEq)]
pub struct Trajectory {
    pub times: Vec<f64>,
    coordinates: usize,
    actuators: usize,
    reaction_count: usize,
    positions: Vec<f64>,
    rates: Vec<f64>,
    accelerations: Vec<f64>,
    torque_values: Vec<f64>,
    reaction_values: Vec<f64>,
    residuals: Vec<f64>,
}

impl Trajectory {
    pub fn len(&self) -> usize {
        self.times.len()
    }
    pub fn is_empty(&self) -> bool {
        self.times.is_empty()
    }
    pub fn q(&self, k: usize) -> &[f64] {
        &self.positions[k * self.coordinates..(k + 1) * self.coordinates]
    }
    pub fn qd(&self, k: usize) -> &[f64] {
        &self.rates[k * self.coordinates..(k + 1) * self.coordinates]
    }
    pub fn qdd(&self, k: usize) -> &[f64] {
        &self.accelerations[k * self.coordinates..(k + 1) * self.coordinates]
    }
    pub fn torques(&self, k: usize) -> &[f64] {
        &self.torque_values[k * self.actuators..(k + 1) * self.actuators]
    }
    pub fn reactions(&self, k: usize) -> &[f64] {
        &self.reaction_values[k * self.reaction_count..(k + 1) * self.reaction_count]
    }
    /// The largest least-squares residual along the motion (0 in closed form).
    pub fn worst_residual(&self) -> f64 {
        self.residuals.iter().copied().fold(0.0, f64::max)
    }
}

/// One instant of a motion in a phase, closed-form or not.
struct PhaseInstant<'d> {
    d: &'d dyn Dynamics,
    phase: &'d str,
    closed: bool,
    t: f64,
}

impl PhaseInstant<'_> {
    /// The reactions and torques at (q, q̇, q̈) into caller-owned slices (as many torques as
    /// `torques` holds), and the residual of the solve (zero in closed form); errors name `t`.
    fn loads_into(
        &self,
        [q, qd, qdd]: [&[f64]; 3],
        reactions: &mut [f64],
        torques: &mut [f64],
    ) -> Result<f64, InverseDynamicsError> {
        let PhaseInstant { d, phase, closed, t } = *self;
        let residual = if closed {
            d.closed_form_into(phase, q, qd, qdd, reactions, torques)?;
            0.0
        } else {
            let loads = loads_with(d, phase, false, q, qd, qdd).map_err(|e| match e {
                InverseDynamicsError::Unsolvable { reason, .. } => {
                    InverseDynamicsError::Unsolvable { t, reason }
                }
                other => other,
            })?;
            torques.copy_from_slice(&loads.torques[..torques.len().min(loads.torques.len())]);
            reactions
                .copy_from_slice(&loads.reactions[..reactions.len().min(loads.reactions.len())]);
            loads.residual
        };
        if !torques.iter().chain(reactions.iter()).all(|v| v.is_finite()) {
            return Err(InverseDynamicsError::NotFinite { t });
        }
        Ok(residual)
    }
}

/// What [`for_each_instant`] computes besides the reactions.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Outputs {
    ReactionsAndTorques,
    /// Skips the torques where the closed form allows (a sweep needs only the reactions).
    ReactionsOnly,
}

/// Calls `visit(t, q, torques, reactions)` at `steps + 1` instants from 0 to `duration`, with
/// buffers reused from one instant to the next: nothing is stored, nothing allocated per
/// instant in closed form (the loop of a sweep over many motions). With
/// [`Outputs::ReactionsOnly`] on a closed-form phase, `torques` is empty.
pub fn for_each_instant(
    d: &dyn Dynamics,
    phase: &str,
    motion: &ProgrammeMotion,
    duration: f64,
    steps: usize,
    outputs: Outputs,
    mut visit: impl FnMut(f64, &[f64], &[f64], &[f64]),
) -> Result<(), InverseDynamicsError> {
    let info = d.phases().into_iter().find(|p| p.name == phase);
    let closed = info.as_ref().is_some_and(|p| p.closed_form);
    let (n, actuators) = (motion.laws.len(), d.actuators().len());
    let reaction_count = info.as_ref().map_or(0, |p| p.reactions.len());
    let (mut q, mut qd, mut qdd) = (vec![0.0; n], vec![0.0; n], vec![0.0; n]);
    let torque_count = if closed && outputs == Outputs::ReactionsOnly { 0 } else { actuators };
    let (mut torques, mut reactions) = (vec![0.0; torque_count], vec![0.0; reaction_count]);
    for k in 0..=steps {
        let t = duration * k as f64 / steps.max(1) as f64;
        motion.at_into(t, &mut q, &mut qd, &mut qdd);
        let instant = PhaseInstant { d, phase, closed, t };
        instant.loads_into([&q, &qd, &qdd], &mut reactions, &mut torques)?;
        visit(t, &q, &torques, &reactions);
    }
    Ok(())
}

/// Inverse dynamics at `steps + 1` instants from 0 to `duration`. A phase with closed-form
/// reactions runs without allocating per instant.
pub fn along_motion(
    d: &dyn Dynamics,
    phase: &str,
    motion: &ProgrammeMotion,
    duration: f64,
    steps: usize,
) -> Result<Trajectory, InverseDynamicsError> {
    let info = d.phases().into_iter().find(|p| p.name == phase);
    let closed = info.as_ref().is_some_and(|p| p.closed_form);
    let (n, actuators) = (motion.laws.len(), d.actuators().len());
    let reaction_count = info.as_ref().map_or(0, |p| p.reactions.len());
    let count = steps + 1;
    let mut trajectory = Trajectory {
        times: Vec::with_capacity(count),
        coordinates: n,
        actuators,
        reaction_count,
        positions: vec![0.0; n * count],
        rates: vec![0.0; n * count],
        accelerations: vec![0.0; n * count],
        torque_values: vec![0.0; actuators * count],
        reaction_values: vec![0.0; reaction_count * count],
        residuals: vec![0.0; count],
    };
    for k in 0..count {
        let t = duration * k as f64 / steps.max(1) as f64;
        trajectory.times.push(t);
        let span = k * n..(k + 1) * n;
        motion.at_into(
            t,
            &mut trajectory.positions[span.clone()],
            &mut trajectory.rates[span.clone()],
            &mut trajectory.accelerations[span.clone()],
        );
        let (q, qd, qdd) = (
            &trajectory.positions[span.clone()],
            &trajectory.rates[span.clone()],
            &trajectory.accelerations[span],
        );
        let torques = &mut trajectory.torque_values[k * actuators..(k + 1) * actuators];
        let reactions =
            &mut trajectory.reaction_values[k * reaction_count..(k + 1) * reaction_count];
        let instant = PhaseInstant { d, phase, closed, t };
        trajectory.residuals[k] = instant.loads_into([q, qd, qdd], reactions, torques)?;
    }
    Ok(trajectory)
}
