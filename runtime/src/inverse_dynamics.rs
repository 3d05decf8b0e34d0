//! Inverse dynamics in a phase: the torques and reactions that produce given accelerations,
//! from the closed form where the phase has one, otherwise from the phase's mixed system with
//! every acceleration known (least squares, with the residual saying how well the motion can
//! be produced); the same at many states, the phase's functions evaluated for all of them
//! in one batched call; and along a programme motion, whose coordinates left to the loops are
//! solved at every instant ([`crate::closure`]), its instants taken a batch at a time.

use crate::closure::{ClosureError, LoopClosure};
use exo_interface::motion::ProgrammeMotion;
use exo_interface::{Function, Model, ModelError, PhaseFunction, PhaseId};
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
    let mut loads = Loads {
        torques: vec![0.0; solver.actuators],
        reactions: vec![0.0; solver.reactions],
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
    actuators: usize,
    reactions: usize,
    /// The mixed system, row by row, and its right-hand side.
    system: Vec<f64>,
    rhs: Vec<f64>,
    columns: usize,
    /// The mixed systems of a batch of states, each as `system` and `rhs` one after another.
    systems: Vec<f64>,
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
            actuators: info.actuators.len(),
            reactions: phase_info.reactions.len(),
            system: vec![0.0; rows * columns],
            rhs: vec![0.0; rows],
            columns,
            systems: Vec::new(),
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
            let system = MixedSystem {
                matrix: &self.system,
                rhs: &self.rhs,
                columns: self.columns,
                actuators: self.actuators,
            };
            system.solve(t, qdd, reactions, torques)?
        };
        finite(t, reactions, torques)?;
        Ok(residual)
    }

    /// [`PhaseSolver::loads_into`] at many states, the phase's functions evaluated for all of
    /// them in one batched call ([`Model::evaluate_batch`]): the interpreter dispatches each
    /// instruction once for several states, and compiled code runs its lanes versions where
    /// it has them. For one state `loads_into` is cheaper: a batch of one fills its other
    /// lanes with zeros and costs a whole run. `states` holds q, q̇ and q̈ state after state, and each state's reactions,
    /// torques (or none: reactions only, where the closed form allows) and residual go state
    /// after state into the caller's slices, `residuals` one per state. `times`, each state's
    /// t along a motion, name the instant in errors. An error says at which state it
    /// stopped; the states before it are solved.
    pub fn loads_of_states(
        &mut self,
        times: Option<&[f64]>,
        states: [&[f64]; 3],
        reactions: &mut [f64],
        torques: &mut [f64],
        residuals: &mut [f64],
    ) -> Result<(), Unsolved> {
        let count = residuals.len();
        let (reaction_count, torque_count) =
            (self.reactions, if torques.is_empty() { 0 } else { self.actuators });
        let n = self.d.info().coordinates.len();
        let at_first = |error: ModelError| Unsolved { state: 0, error: error.into() };
        let [q, qd, qdd] = states;
        let lengths = [
            ("the positions", q.len(), count * n),
            ("the rates", qd.len(), count * n),
            ("the accelerations", qdd.len(), count * n),
            ("the reactions", reactions.len(), count * reaction_count),
            ("the torques", torques.len(), count * torque_count),
            ("the times", times.map_or(count, <[f64]>::len), count),
        ];
        if let Some(&(what, found, expected)) =
            lengths.iter().find(|(_, found, expected)| found != expected)
        {
            let model = self.d.info().name.to_string();
            return Err(at_first(ModelError::WrongLength { model, what, expected, found }));
        }
        let t = |k: usize| times.map(|times| times[k]);
        if self.closed {
            let function = |f| Function::Phase(self.phase, f);
            batch(self.d, function(PhaseFunction::Reactions), states, reactions)
                .map_err(at_first)?;
            batch(self.d, function(PhaseFunction::Torques), states, torques).map_err(at_first)?;
            residuals.fill(0.0);
        } else {
            let size = self.system.len() + self.rhs.len();
            // Grown to the largest batch seen, then reused.
            if self.systems.len() < count * size {
                self.systems.resize(count * size, 0.0);
            }
            let systems = &mut self.systems[..count * size];
            batch(
                self.d,
                Function::Phase(self.phase, PhaseFunction::MixedSystem),
                [q, qd, &[]],
                systems,
            )
            .map_err(at_first)?;
            for (k, residual) in residuals.iter_mut().enumerate() {
                let (matrix, rhs) = systems[k * size..(k + 1) * size].split_at(self.system.len());
                let system =
                    MixedSystem { matrix, rhs, columns: self.columns, actuators: self.actuators };
                *residual = system
                    .solve(
                        t(k),
                        &qdd[k * n..(k + 1) * n],
                        &mut reactions[k * reaction_count..(k + 1) * reaction_count],
                        &mut torques[k * torque_count..(k + 1) * torque_count],
                    )
                    .map_err(|error| Unsolved { state: k, error })?;
            }
        }
        for k in 0..count {
            finite(
                t(k),
                &reactions[k * reaction_count..(k + 1) * reaction_count],
                &torques[k * torque_count..(k + 1) * torque_count],
            )
            .map_err(|error| Unsolved { state: k, error })?;
        }
        Ok(())
    }

    /// Whether the phase has closed-form reactions.
    pub fn closed_form(&self) -> bool {
        self.closed
    }
}

/// [`Model::evaluate_batch`], skipped where the output has no entries (a phase without
/// reactions, or the torques not asked for): the batch counts its states by its output.
fn batch(
    d: &dyn Model,
    function: Function,
    states: [&[f64]; 3],
    out: &mut [f64],
) -> Result<(), ModelError> {
    if out.is_empty() { Ok(()) } else { d.evaluate_batch(function, states, out) }
}

/// A phase's mixed system at one state: `matrix` row by row, `columns` wide (the
/// accelerations, then the torques and reactions), and its right-hand side.
struct MixedSystem<'a> {
    matrix: &'a [f64],
    rhs: &'a [f64],
    columns: usize,
    actuators: usize,
}

impl MixedSystem<'_> {
    /// The torques and reactions that give the accelerations `qdd`, in the least-squares
    /// sense, and the residual |A·x − b|.
    fn solve(
        &self,
        t: Option<f64>,
        qdd: &[f64],
        reactions: &mut [f64],
        torques: &mut [f64],
    ) -> Result<f64, InverseDynamicsError> {
        let n = qdd.len();
        let matrix = DMatrix::from_row_slice(self.rhs.len(), self.columns, self.matrix);
        let rhs = DVector::from_column_slice(self.rhs)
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
        let solution = svd
            .solve(&rhs, 1e-12)
            .map_err(|reason| InverseDynamicsError::Unsolvable { t, reason: reason.to_string() })?;
        let residual = (&unknowns * &solution - &rhs).norm();
        for (slot, value) in torques.iter_mut().zip(solution.iter().take(self.actuators)) {
            *slot = *value;
        }
        for (slot, value) in reactions.iter_mut().zip(solution.iter().skip(self.actuators)) {
            *slot = *value;
        }
        Ok(residual)
    }
}

/// What stopped [`PhaseSolver::loads_of_states`], and at which state: the states before it
/// are solved.
#[derive(Debug, Clone, PartialEq, Error)]
#[error("state {state}: {error}")]
pub struct Unsolved {
    pub state: usize,
    pub error: InverseDynamicsError,
}

/// An error unless every torque and reaction is finite.
fn finite(t: Option<f64>, reactions: &[f64], torques: &[f64]) -> Result<(), InverseDynamicsError> {
    if torques.iter().chain(reactions).all(|v| v.is_finite()) {
        Ok(())
    } else {
        Err(InverseDynamicsError::NotFinite { t })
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

/// Instants evaluated per batched call along a motion: enough that the interpreter pays its
/// dispatch once for many states, few enough that a chunk's states, systems and loads stay in
/// the processor's caches.
const CHUNK: usize = 64;

/// Buffers for [`CHUNK`] instants of one phase along a motion: their times and states,
/// instant after instant, filled in order, and their loads.
struct Chunk {
    n: usize,
    times: Vec<f64>,
    q: Vec<f64>,
    qd: Vec<f64>,
    qdd: Vec<f64>,
    reactions: Vec<f64>,
    torques: Vec<f64>,
    residuals: Vec<f64>,
}

impl Chunk {
    fn new(solver: &PhaseSolver<'_>, n: usize, torque_count: usize) -> Chunk {
        Chunk {
            n,
            times: vec![0.0; CHUNK],
            q: vec![0.0; CHUNK * n],
            qd: vec![0.0; CHUNK * n],
            qdd: vec![0.0; CHUNK * n],
            reactions: vec![0.0; CHUNK * solver.reactions],
            torques: vec![0.0; CHUNK * torque_count],
            residuals: vec![0.0; CHUNK],
        }
    }

    fn state_mut(&mut self, k: usize) -> [&mut [f64]; 3] {
        let span = k * self.n..(k + 1) * self.n;
        [&mut self.q[span.clone()], &mut self.qd[span.clone()], &mut self.qdd[span]]
    }

    fn instant(&self, k: usize) -> Instant<'_> {
        Instant {
            t: self.times[k],
            q: part(&self.q, k),
            qd: part(&self.qd, k),
            qdd: part(&self.qdd, k),
            torques: part(&self.torques, k),
            reactions: part(&self.reactions, k),
            residual: self.residuals[k],
        }
    }
}

/// The `k`-th instant's entries of a chunk's buffer, which holds [`CHUNK`] instants'.
fn part(values: &[f64], k: usize) -> &[f64] {
    let width = values.len() / CHUNK;
    &values[k * width..(k + 1) * width]
}

/// One instant along a motion with its loads.
struct Instant<'a> {
    t: f64,
    q: &'a [f64],
    qd: &'a [f64],
    qdd: &'a [f64],
    torques: &'a [f64],
    reactions: &'a [f64],
    residual: f64,
}

/// Hands `visit` each of `steps + 1` instants from 0 to `duration` with its loads, in order.
/// The instants are taken [`CHUNK`] at a time: their states (the loops closed instant after
/// instant, each from the last), then their loads from one batched evaluation. An error
/// stops the walk at its instant, every instant before it visited, as one instant at a time
/// would.
fn each_instant(
    d: &dyn Model,
    phase: PhaseId,
    motion: &ProgrammeMotion,
    (duration, steps): (f64, usize),
    outputs: Outputs,
    mut visit: impl FnMut(Instant<'_>),
) -> Result<(), InverseDynamicsError> {
    let mut solver = PhaseSolver::new(d, phase)?;
    let reactions_only = solver.closed_form() && outputs == Outputs::ReactionsOnly;
    let torque_count = if reactions_only { 0 } else { solver.actuators };
    let mut chunk = Chunk::new(&solver, motion.laws.len(), torque_count);
    let mut closure = LoopClosure::of_motion(d, phase, motion)?;
    for first in (0..=steps).step_by(CHUNK) {
        let count = CHUNK.min(steps + 1 - first);
        let mut filled = Ok(());
        let mut ready = 0;
        while ready < count {
            let t = duration * (first + ready) as f64 / steps.max(1) as f64;
            chunk.times[ready] = t;
            let [q, qd, qdd] = chunk.state_mut(ready);
            motion.at_into(t, q, qd, qdd);
            if let Some(closure) = &mut closure
                && let Err(error) = closure.close(Some(t), q, qd, qdd)
            {
                filled = Err(error);
                break;
            }
            ready += 1;
        }
        let span = ..ready * chunk.n;
        let solved = solver.loads_of_states(
            Some(&chunk.times[..ready]),
            [&chunk.q[span], &chunk.qd[span], &chunk.qdd[span]],
            &mut chunk.reactions[..ready * solver.reactions],
            &mut chunk.torques[..ready * torque_count],
            &mut chunk.residuals[..ready],
        );
        let done = solved.as_ref().map_or_else(|unsolved| unsolved.state, |()| ready);
        for k in 0..done {
            visit(chunk.instant(k));
        }
        solved.map_err(|unsolved| unsolved.error)?;
        filled?;
    }
    Ok(())
}

/// Calls `visit(t, q, torques, reactions)` at `steps + 1` instants from 0 to `duration`, with
/// buffers reused from one chunk of instants to the next: nothing is stored, nothing allocated
/// per instant (the loop of a sweep over many motions). With [`Outputs::ReactionsOnly`] on a
/// closed-form phase, `torques` is empty.
pub fn for_each_instant(
    d: &dyn Model,
    phase: PhaseId,
    motion: &ProgrammeMotion,
    duration: f64,
    steps: usize,
    outputs: Outputs,
    mut visit: impl FnMut(f64, &[f64], &[f64], &[f64]),
) -> Result<(), InverseDynamicsError> {
    each_instant(d, phase, motion, (duration, steps), outputs, |instant| {
        visit(instant.t, instant.q, instant.torques, instant.reactions)
    })
}

/// Inverse dynamics at `steps + 1` instants from 0 to `duration`, stored.
pub fn along_motion(
    d: &dyn Model,
    phase: PhaseId,
    motion: &ProgrammeMotion,
    duration: f64,
    steps: usize,
) -> Result<Trajectory, InverseDynamicsError> {
    let info = d.info();
    let (n, actuators) = (motion.laws.len(), info.actuators.len());
    let reaction_count = info.phase_info(phase)?.reactions.len();
    let count = steps + 1;
    let mut trajectory = Trajectory {
        times: Vec::with_capacity(count),
        coordinates: n,
        actuators,
        reaction_count,
        positions: Vec::with_capacity(n * count),
        rates: Vec::with_capacity(n * count),
        accelerations: Vec::with_capacity(n * count),
        torque_values: Vec::with_capacity(actuators * count),
        reaction_values: Vec::with_capacity(reaction_count * count),
        residuals: Vec::with_capacity(count),
    };
    each_instant(d, phase, motion, (duration, steps), Outputs::ReactionsAndTorques, |instant| {
        trajectory.times.push(instant.t);
        trajectory.positions.extend_from_slice(instant.q);
        trajectory.rates.extend_from_slice(instant.qd);
        trajectory.accelerations.extend_from_slice(instant.qdd);
        trajectory.torque_values.extend_from_slice(instant.torques);
        trajectory.reaction_values.extend_from_slice(instant.reactions);
        trajectory.residuals.push(instant.residual);
    })?;
    Ok(trajectory)
}
