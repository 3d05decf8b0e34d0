//! Inverse dynamics in a phase: the torques and reactions that produce given accelerations,
//! from the closed form where the phase has one, otherwise from the phase's mixed system with
//! every acceleration known (least squares, with the residual saying how well the motion can
//! be produced); and the same along a programme motion, whose coordinates left to the loops
//! are solved at every instant ([`crate::closure`]).

use crate::closure::{ClosureError, LoopClosure};
use exo_interface::motion::ProgrammeMotion;
use exo_interface::{Model, ModelError, PhaseId};
use nalgebra::{DMatrix, DVector};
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
    Model(#[from] ModelError),
    #[error("the phase's system cannot be solved {}: {reason}", at(*t))]
    Unsolvable { t: Option<f64>, reason: String },
    #[error("the torques or reactions are not finite {} (a singular pose?)", at(*t))]
    NotFinite { t: Option<f64> },
    #[error(transparent)]
    Closure(#[from] ClosureError),
}

/// "at t = 0.5 s" along a motion; "at this state" for one state.
pub(crate) fn at(t: Option<f64>) -> String {
    t.map_or_else(|| "at this state".to_string(), |t| format!("at t = {t} s"))
}

/// Torques and reactions of `phase` at (q, q̇, q̈).
pub fn loads(
    d: &dyn Model,
    phase: PhaseId,
    q: &[f64],
    qd: &[f64],
    qdd: &[f64],
) -> Result<Loads, InverseDynamicsError> {
    let mut solver = PhaseSolver::new(d, phase)?;
    let info = d.info();
    let reactions = info.phase_info(phase)?.reactions.len();
    let mut loads = Loads {
        torques: vec![0.0; info.actuators.len()],
        reactions: vec![0.0; reactions],
        residual: 0.0,
    };
    loads.residual =
        solver.loads_into(None, [q, qd, qdd], &mut loads.reactions, &mut loads.torques)?;
    Ok(loads)
}

/// Inverse dynamics of one phase, instant after instant: closed form where the phase has
/// one (nothing allocated per instant), else the phase's mixed system with every
/// acceleration known, solved in the least-squares sense, in buffers reused across instants.
pub struct PhaseSolver<'d> {
    d: &'d dyn Model,
    phase: PhaseId,
    closed: bool,
    /// The mixed system, row by row, and its right-hand side.
    system: Vec<f64>,
    rhs: Vec<f64>,
    columns: usize,
}

impl<'d> PhaseSolver<'d> {
    pub fn new(d: &'d dyn Model, phase: PhaseId) -> Result<Self, InverseDynamicsError> {
        let info = d.info();
        let phase_info = info.phase_info(phase)?;
        let closed = phase_info.closed_form.is_some();
        let rows = if closed { 0 } else { info.coordinates.len() + phase_info.constraints.len() };
        let columns = if closed { 0 } else { phase_info.columns.len() };
        Ok(PhaseSolver {
            d,
            phase,
            closed,
            system: vec![0.0; rows * columns],
            rhs: vec![0.0; rows],
            columns,
        })
    }

    /// The reactions and torques at (q, q̇, q̈) into caller-owned slices (`torques` empty:
    /// reactions only, where the closed form allows), and the residual of the solve (zero
    /// in closed form); errors name the time `t` along a motion (`None`: one state).
    pub fn loads_into(
        &mut self,
        t: Option<f64>,
        [q, qd, qdd]: [&[f64]; 3],
        reactions: &mut [f64],
        torques: &mut [f64],
    ) -> Result<f64, InverseDynamicsError> {
        let residual = if self.closed {
            self.d.closed_form(self.phase, [q, qd, qdd], reactions, torques)?;
            0.0
        } else {
            self.d.mixed_system(self.phase, q, qd, &mut self.system, &mut self.rhs)?;
            let n = q.len();
            let matrix = DMatrix::from_row_slice(self.rhs.len(), self.columns, &self.system);
            let rhs = DVector::from_column_slice(&self.rhs)
                - matrix.columns(0, n) * DVector::from_row_slice(qdd);
            let unknowns = matrix.columns(n, self.columns - n).into_owned();
            let svd = unknowns.clone().svd(true, true);
            // Dependent columns (a straight leg in double support, two actuators on one joint)
            // leave some torques and reactions undetermined: a least-squares pick among them
            // would be printed as if it were the answer.
            let largest = svd.singular_values.max();
            let rank = svd.singular_values.iter().filter(|&&sigma| sigma > 1e-10 * largest).count();
            if rank < unknowns.ncols() || largest == 0.0 {
                return Err(InverseDynamicsError::Unsolvable {
                    t,
                    reason: format!(
                        "the dynamics do not determine its {} torques and reactions (rank \
                         {rank}): the pose is singular, or the phase needs more relations, as \
                         double support needs a load-sharing law",
                        unknowns.ncols()
                    ),
                });
            }
            let solution = svd.solve(&rhs, 1e-12).map_err(|reason| {
                InverseDynamicsError::Unsolvable { t, reason: reason.to_string() }
            })?;
            let residual = (&unknowns * &solution - &rhs).norm();
            let actuators = self.d.info().actuators.len();
            for (slot, value) in torques.iter_mut().zip(solution.iter().take(actuators)) {
                *slot = *value;
            }
            for (slot, value) in reactions.iter_mut().zip(solution.iter().skip(actuators)) {
                *slot = *value;
            }
            residual
        };
        if !torques.iter().chain(reactions.iter()).all(|v| v.is_finite()) {
            return Err(InverseDynamicsError::NotFinite { t });
        }
        Ok(residual)
    }

    /// Whether the phase has closed-form reactions.
    pub fn closed_form(&self) -> bool {
        self.closed
    }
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
    d: &dyn Model,
    phase: PhaseId,
    motion: &ProgrammeMotion,
    duration: f64,
    steps: usize,
    outputs: Outputs,
    mut visit: impl FnMut(f64, &[f64], &[f64], &[f64]),
) -> Result<(), InverseDynamicsError> {
    let mut solver = PhaseSolver::new(d, phase)?;
    let info = d.info();
    let (n, actuators) = (motion.laws.len(), info.actuators.len());
    let reaction_count = info.phase_info(phase)?.reactions.len();
    let (mut q, mut qd, mut qdd) = (vec![0.0; n], vec![0.0; n], vec![0.0; n]);
    let reactions_only = solver.closed_form() && outputs == Outputs::ReactionsOnly;
    let torque_count = if reactions_only { 0 } else { actuators };
    let (mut torques, mut reactions) = (vec![0.0; torque_count], vec![0.0; reaction_count]);
    let mut closure = LoopClosure::of_motion(d, phase, motion)?;
    for k in 0..=steps {
        let t = duration * k as f64 / steps.max(1) as f64;
        motion.at_into(t, &mut q, &mut qd, &mut qdd);
        if let Some(closure) = &mut closure {
            closure.close(Some(t), &mut q, &mut qd, &mut qdd)?;
        }
        solver.loads_into(Some(t), [&q, &qd, &qdd], &mut reactions, &mut torques)?;
        visit(t, &q, &torques, &reactions);
    }
    Ok(())
}

/// Inverse dynamics at `steps + 1` instants from 0 to `duration`. A phase with closed-form
/// reactions runs without allocating per instant.
pub fn along_motion(
    d: &dyn Model,
    phase: PhaseId,
    motion: &ProgrammeMotion,
    duration: f64,
    steps: usize,
) -> Result<Trajectory, InverseDynamicsError> {
    let mut solver = PhaseSolver::new(d, phase)?;
    let info = d.info();
    let (n, actuators) = (motion.laws.len(), info.actuators.len());
    let reaction_count = info.phase_info(phase)?.reactions.len();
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
    let mut closure = LoopClosure::of_motion(d, phase, motion)?;
    for k in 0..count {
        let t = duration * k as f64 / steps.max(1) as f64;
        trajectory.times.push(t);
        let span = k * n..(k + 1) * n;
        let (q, qd, qdd) = (
            &mut trajectory.positions[span.clone()],
            &mut trajectory.rates[span.clone()],
            &mut trajectory.accelerations[span.clone()],
        );
        motion.at_into(t, q, qd, qdd);
        if let Some(closure) = &mut closure {
            closure.close(Some(t), q, qd, qdd)?;
        }
        let (q, qd, qdd) = (
            &trajectory.positions[span.clone()],
            &trajectory.rates[span.clone()],
            &trajectory.accelerations[span],
        );
        let torques = &mut trajectory.torque_values[k * actuators..(k + 1) * actuators];
        let reactions =
            &mut trajectory.reaction_values[k * reaction_count..(k + 1) * reaction_count];
        trajectory.residuals[k] = solver.loads_into(Some(t), [q, qd, qdd], reactions, torques)?;
    }
    Ok(trajectory)
}
