//! A general tracking controller for any model and phase: some coordinates follow desired
//! motions q*(t) with second-order error dynamics, the others (and the passive springs the
//! model declares) move as the true dynamics make them, and the phase's contacts hold.
//!
//! Each instant the tracked accelerations are commanded,
//! q̈ = q̈* + (λ₁ + λ₂)(q̇ − q̇*) − λ₁λ₂(q − q*) (paper B's eq. (9), λ < 0), which moves their
//! columns of the phase's mixed system A·x = b to the right-hand side; the square system left
//! gives the torques, the accelerations of the untracked coordinates and the reactions
//! together. Where the contacts leave the reactions undetermined (two feet on the floor),
//! linear relations among the reactions close the system (paper B's load sharing (20)): there
//! must be as many tracked coordinates and relations together as actuators. A constraint
//! need not hold its point still: it may follow g(t, q), a target that moves in time or with
//! the coordinates (a heel that lifts as the hip moves away), φ = g; its row of the system
//! then reads (J − ∇g)·q̈ = −J̇·q̇ + a with a the rest of g̈ (its part that no q̈ multiplies),
//! both given per instant. Integrating q̈ with the adaptive
//! Dormand–Prince integrator ([`simulate`]) is then a simulation of the true nonlinear
//! dynamics under the torques the controller commands.

use nalgebra::DVector;
use thiserror::Error;

use crate::integrate::{IntegrationError, Tolerances, dormand_prince};
use crate::model::{Function, Model, ModelError, Out, PhaseFunction, PhaseId};

/// A coordinate the controller tracks and the two roots of its error dynamics (negative).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Tracking {
    pub coordinate: usize,
    pub roots: [f64; 2],
}

#[derive(Debug, Clone, PartialEq, Error)]
pub enum ControlError {
    #[error(transparent)]
    Model(#[from] ModelError),
    #[error(
        "{tracked} tracked coordinates and {relations} reaction relations for {actuators} actuators: the phase's system is square only with as many of them together as actuators"
    )]
    NotSquare { tracked: usize, relations: usize, actuators: usize },
    #[error("phase `{phase}` has no reactions for {relations} reaction relations to weigh")]
    NoReactions { phase: String, relations: usize },
    #[error("the goals give {found} {what}, where the controller needs {expected}")]
    GoalsShape { what: &'static str, expected: usize, found: usize },
    #[error("coordinate {coordinate} is tracked twice or does not exist (the model has {count})")]
    BadCoordinate { coordinate: usize, count: usize },
    #[error("the error dynamics need negative roots, not {roots:?}")]
    Unstable { roots: [f64; 2] },
    #[error(
        "the phase's system is singular at t = {t} s: the torques and the untracked accelerations are not determined there (a straight leg, or dependent contacts)"
    )]
    Singular { t: f64 },
    #[error("the desired motion failed at t = {t} s: {message}")]
    Desired { t: f64, message: String },
    #[error(transparent)]
    Integration(IntegrationError),
}

/// What the controller is asked for at one instant, written by the desired motion
/// ([`DesiredMotion`]); [`TrackingController::goals`] makes one of the right shape.
#[derive(Debug, Clone, PartialEq)]
pub struct Goals {
    /// (q*, q̇*, q̈*) of each tracked coordinate, in the order of
    /// [`TrackingController::tracked`].
    pub motion: Vec<[f64; 3]>,
    /// The reaction relations Σₖ wₖ·λₖ = 0, one row of weights over the phase's reactions
    /// each, row after row.
    pub relations: Vec<f64>,
    /// For each of the phase's constraints φ = g(t, q), the part of g̈ no q̈ multiplies:
    /// ∂²g/∂t² + 2·∂(∇g)/∂t·q̇ + q̇ᵀ·∇²g·q̇. 0 with a zero gradient (the default) holds the
    /// contact's point still. The motion starts on the target, φ = g and φ̇ = ġ.
    pub constraint_accelerations: Vec<f64>,
    /// ∇g of each constraint's target, one row of the coordinates' count each, row after row.
    pub constraint_gradients: Vec<f64>,
}

/// The solution at one instant: every acceleration, the torques and the reactions.
#[derive(Debug, Clone, PartialEq)]
pub struct Loads {
    pub accelerations: Vec<f64>,
    pub torques: Vec<f64>,
    pub reactions: Vec<f64>,
}

/// The controller of one phase, with its buffers (reused every instant).
pub struct TrackingController<'m> {
    model: &'m dyn Model,
    phase: PhaseId,
    tracked: Vec<Tracking>,
    relations: usize,
    /// The columns of the mixed system solved for: untracked accelerations, torques,
    /// reactions, in column order.
    unknowns: Vec<usize>,
    /// The phase's mixed system row by row, then its right-hand side.
    system: Vec<f64>,
    rhs: DVector<f64>,
    /// The square system of the unknowns, row by row.
    reduced: Vec<f64>,
    loads: Loads,
}

impl<'m> TrackingController<'m> {
    /// The controller of `phase` with the `tracked` coordinates and `relations` reaction
    /// relations, which the goals give at every instant.
    pub fn new(
        model: &'m dyn Model,
        phase: PhaseId,
        tracked: Vec<Tracking>,
        relations: usize,
    ) -> Result<TrackingController<'m>, ControlError> {
        let info = model.info();
        let phase_info = info.checked_phase(phase)?;
        let (n, actuators) = (info.coordinates.len(), info.actuators.len());
        if tracked.len() + relations != actuators {
            return Err(ControlError::NotSquare { tracked: tracked.len(), relations, actuators });
        }
        if relations > 0 && phase_info.reactions.is_empty() {
            return Err(ControlError::NoReactions { phase: phase_info.name.clone(), relations });
        }
        for (k, tracking) in tracked.iter().enumerate() {
            let repeated = tracked[..k].iter().any(|t| t.coordinate == tracking.coordinate);
            if tracking.coordinate >= n || repeated {
                return Err(ControlError::BadCoordinate {
                    coordinate: tracking.coordinate,
                    count: n,
                });
            }
            if !tracking.roots.iter().all(|root| *root < 0.0) {
                return Err(ControlError::Unstable { roots: tracking.roots });
            }
        }
        let columns = phase_info.columns.len();
        let unknowns: Vec<usize> =
            (0..columns).filter(|c| !tracked.iter().any(|t| t.coordinate == *c)).collect();
        let rows = n + phase_info.constraints.len();
        let size = rows + relations;
        Ok(TrackingController {
            model,
            phase,
            tracked,
            relations,
            unknowns,
            system: vec![0.0; rows * columns + rows],
            rhs: DVector::zeros(size),
            reduced: vec![0.0; size * size],
            loads: Loads {
                accelerations: vec![0.0; n],
                torques: vec![0.0; actuators],
                reactions: vec![0.0; phase_info.reactions.len()],
            },
        })
    }

    pub fn model(&self) -> &'m dyn Model {
        self.model
    }

    pub fn tracked(&self) -> &[Tracking] {
        &self.tracked
    }

    /// Goals of this controller's shape: every target, weight and constraint acceleration 0.
    pub fn goals(&self) -> Goals {
        let reactions = self.loads.reactions.len();
        Goals {
            motion: vec![[0.0; 3]; self.tracked.len()],
            relations: vec![0.0; self.relations * reactions],
            constraint_accelerations: vec![0.0; reactions],
            constraint_gradients: vec![0.0; reactions * self.loads.accelerations.len()],
        }
    }

    /// The loads at (t, q, q̇) with the tracked coordinates following the goals' motion, the
    /// reactions keeping their relations and the constraints their accelerations.
    pub fn solve(
        &mut self,
        t: f64,
        q: &[f64],
        qd: &[f64],
        goals: &Goals,
    ) -> Result<&Loads, ControlError> {
        let n = self.loads.accelerations.len();
        let reactions = self.loads.reactions.len();
        for (what, expected, found) in [
            ("tracked motions", self.tracked.len(), goals.motion.len()),
            ("relation weights", self.relations * reactions, goals.relations.len()),
            ("constraint accelerations", reactions, goals.constraint_accelerations.len()),
            ("constraint gradients", reactions * n, goals.constraint_gradients.len()),
        ] {
            if expected != found {
                return Err(ControlError::GoalsShape { what, expected, found });
            }
        }
        let info = self.model.info();
        for (what, values) in [("q", q), ("qd", qd)] {
            if values.len() != n {
                let found = values.len();
                return Err(ModelError::WrongLength {
                    model: info.name.clone(),
                    what,
                    expected: n,
                    found,
                }
                .into());
            }
        }
        // The system row by row, then its right-hand side: rows are read contiguously below.
        let function = Function::Phase(self.phase, PhaseFunction::MixedSystem);
        self.model.evaluate(function, q, qd, &[], Out::Vector(&mut self.system));
        let size = self.rhs.len();
        let rows = n + reactions;
        let columns = self.system.len() / rows - 1;
        // The constraint rows read J·q̈ = −J̇·q̇; a moving target g takes ∇g off the
        // acceleration columns and adds the rest of g̈ to the right-hand side.
        let constraint_rows = self.system[n * columns..rows * columns].chunks_exact_mut(columns);
        for (row, gradient) in
            constraint_rows.zip(goals.constraint_gradients.chunks_exact(n.max(1)))
        {
            for (entry, slope) in row.iter_mut().zip(gradient) {
                *entry -= slope;
            }
        }
        let (matrix, rhs) = self.system.split_at(rows * columns);
        let (dynamics, relations) = self.rhs.as_mut_slice().split_at_mut(rows);
        dynamics.copy_from_slice(rhs);
        relations.fill(0.0);
        for (value, acceleration) in dynamics[n..].iter_mut().zip(&goals.constraint_accelerations) {
            *value += acceleration;
        }
        for (tracking, [target, rate, acceleration]) in self.tracked.iter().zip(&goals.motion) {
            let k = tracking.coordinate;
            let [l1, l2] = tracking.roots;
            let commanded = acceleration + (l1 + l2) * (qd[k] - rate) - l1 * l2 * (q[k] - target);
            self.loads.accelerations[k] = commanded;
            // The tracked acceleration is known: its column moves to the right-hand side.
            for (value, row) in self.rhs.iter_mut().zip(matrix.chunks_exact(columns)) {
                *value -= row[k] * commanded;
            }
        }
        let (upper, lower) = self.reduced.split_at_mut(rows * size);
        for (reduced, row) in upper.chunks_exact_mut(size).zip(matrix.chunks_exact(columns)) {
            for (entry, &column) in reduced.iter_mut().zip(&self.unknowns) {
                *entry = row[column];
            }
        }
        // A relation weighs the reaction columns only (and a phase with relations has
        // reactions: the count was checked against the weights above).
        let first_reaction = columns - reactions;
        for (reduced, weights) in
            lower.chunks_exact_mut(size).zip(goals.relations.chunks_exact(reactions.max(1)))
        {
            for (entry, &column) in reduced.iter_mut().zip(&self.unknowns) {
                *entry = column.checked_sub(first_reaction).map_or(0.0, |k| weights[k]);
            }
        }
        solve_in_place(&mut self.reduced, self.rhs.as_mut_slice())
            .ok_or(ControlError::Singular { t })?;
        let actuators = self.loads.torques.len();
        for (&column, value) in self.unknowns.iter().zip(self.rhs.iter()) {
            match column {
                c if c < n => self.loads.accelerations[c] = *value,
                c if c < n + actuators => self.loads.torques[c - n] = *value,
                c => self.loads.reactions[c - n - actuators] = *value,
            }
        }
        Ok(&self.loads)
    }
}

/// Solves the square system A·x = b in place: `rows` holds A row by row (and is
/// overwritten), `x` holds b and receives x. Gaussian elimination with partial pivoting;
/// `None` if a pivot is negligible against the matrix's size (singular to working
/// precision) or x is not finite. Written out rather than nalgebra's LU, which needs an owned
/// copy of the matrix and an allocation per solve: this runs at every stage of every
/// integration step, several times faster for the controllers' 9 × 9 systems, rows
/// contiguous so that the elimination's inner loop vectorizes.
fn solve_in_place(rows: &mut [f64], x: &mut [f64]) -> Option<()> {
    // The sizes small models meet get a copy each with the size a constant, which the
    // compiler unrolls (three times faster at 9 × 9); larger ones run the same code looped.
    match x.len() {
        1 => eliminate(rows, x, 1),
        2 => eliminate(rows, x, 2),
        3 => eliminate(rows, x, 3),
        4 => eliminate(rows, x, 4),
        5 => eliminate(rows, x, 5),
        6 => eliminate(rows, x, 6),
        7 => eliminate(rows, x, 7),
        8 => eliminate(rows, x, 8),
        9 => eliminate(rows, x, 9),
        10 => eliminate(rows, x, 10),
        11 => eliminate(rows, x, 11),
        12 => eliminate(rows, x, 12),
        n => eliminate(rows, x, n),
    }
}

#[inline(always)]
fn eliminate(rows: &mut [f64], x: &mut [f64], n: usize) -> Option<()> {
    if x.len() != n {
        return None;
    }
    if rows.len() != n * n {
        return None;
    }
    // The largest entry, with four running maxima (one would be a chain of dependent
    // comparisons, a third of the whole solve).
    let mut maxima = [0.0f64; 4];
    let chunks = rows.chunks_exact(4);
    let rest = chunks.remainder();
    for chunk in chunks {
        for (maximum, value) in maxima.iter_mut().zip(chunk) {
            *maximum = maximum.max(value.abs());
        }
    }
    let size = rest.iter().chain(&maxima).fold(0.0f64, |m, v| m.max(v.abs()));
    let negligible = size * f64::EPSILON * n as f64;
    for column in 0..n {
        let mut pivot = column;
        for row in column + 1..n {
            if rows[row * n + column].abs() > rows[pivot * n + column].abs() {
                pivot = row;
            }
        }
        let pivot_size = rows[pivot * n + column].abs();
        if pivot_size.is_nan() || pivot_size <= negligible {
            return None;
        }
        if pivot != column {
            let (upper, lower) = rows.split_at_mut(pivot * n);
            upper[column * n..(column + 1) * n].swap_with_slice(&mut lower[..n]);
            x.swap(pivot, column);
        }
        let (upper, lower) = rows.split_at_mut((column + 1) * n);
        let pivot_row = &upper[column * n + column..(column + 1) * n];
        let inverse = 1.0 / pivot_row[0];
        let pivot_value = x[column];
        for (row, value) in lower.chunks_exact_mut(n).zip(x[column + 1..].iter_mut()) {
            let row = &mut row[column..];
            let factor = row[0] * inverse;
            if factor == 0.0 {
                continue;
            }
            for (entry, above) in row[1..].iter_mut().zip(&pivot_row[1..]) {
                *entry -= factor * above;
            }
            *value -= factor * pivot_value;
        }
    }
    for row in (0..n).rev() {
        let entries = &rows[row * n..(row + 1) * n];
        let sum: f64 = entries[row + 1..].iter().zip(&x[row + 1..]).map(|(a, b)| a * b).sum();
        x[row] = (x[row] - sum) / entries[row];
    }
    x.iter().all(|v| v.is_finite()).then_some(())
}

/// What a simulation reports at every accepted step: t, q, q̇ and the loads there.
pub struct Sample<'a> {
    pub t: f64,
    pub q: &'a [f64],
    pub qd: &'a [f64],
    pub loads: &'a Loads,
}

/// The desired motion: writes the goals at t and the state (q, q̇) (the tracked coordinates'
/// q*, q̇*, q̈*, the reaction relations' weights, the constraints' moving targets), or says why
/// it cannot.
pub type DesiredMotion<'a> = dyn FnMut(f64, &[f64], &[f64], &mut Goals) -> Result<(), String> + 'a;

/// Simulates from (q₀, q̇₀) at t₀ to `t_end` under the controller, the tracked coordinates
/// following `desired`; `observe` sees every accepted step with its loads (solved again
/// there, so it may be left out at no extra cost but that). Returns (q, q̇) at `t_end`.
pub fn simulate(
    controller: &mut TrackingController<'_>,
    desired: &mut DesiredMotion<'_>,
    [t0, t_end]: [f64; 2],
    [q0, qd0]: [&[f64]; 2],
    tolerances: Tolerances,
    observe: Option<&mut dyn FnMut(Sample<'_>)>,
) -> Result<(Vec<f64>, Vec<f64>), ControlError> {
    let n = q0.len();
    let mut goals = controller.goals();
    let mut failure: Option<ControlError> = None;
    let mut rhs = |t: f64, y: &[f64], dy: &mut [f64]| -> Result<(), String> {
        let (q, qd) = y.split_at(n);
        let solved = match desired(t, q, qd, &mut goals) {
            Ok(()) => controller.solve(t, q, qd, &goals),
            Err(message) => Err(ControlError::Desired { t, message }),
        };
        match solved {
            Ok(loads) => {
                dy[..n].copy_from_slice(qd);
                dy[n..].copy_from_slice(&loads.accelerations);
                Ok(())
            }
            Err(error) => {
                let message = error.to_string();
                failure = Some(error);
                Err(message)
            }
        }
    };
    let mut y0 = q0.to_vec();
    y0.extend_from_slice(qd0);
    let mut accepted: Vec<(f64, Vec<f64>)> = Vec::new();
    let end = dormand_prince(&mut rhs, t0, t_end, &y0, tolerances, |t, y| {
        if observe.is_some() {
            accepted.push((t, y.to_vec()));
        }
    });
    let end = match end {
        Ok(end) => end,
        Err(IntegrationError::RightHandSide { t, message }) => {
            return Err(failure.unwrap_or(ControlError::Desired { t, message }));
        }
        Err(IntegrationError::NotFinite { t }) => return Err(ControlError::Singular { t }),
        Err(other) => return Err(ControlError::Integration(other)),
    };
    if let Some(observe) = observe {
        for (t, y) in &accepted {
            let (q, qd) = y.split_at(n);
            desired(*t, q, qd, &mut goals)
                .map_err(|message| ControlError::Desired { t: *t, message })?;
            let loads = controller.solve(*t, q, qd, &goals)?;
            observe(Sample { t: *t, q, qd, loads });
        }
    }
    let (q, qd) = end.split_at(n);
    Ok((q.to_vec(), qd.to_vec()))
}
