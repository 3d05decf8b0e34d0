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
//! must be as many tracked coordinates and relations together as actuators. The relations
//! are solved for as many reactions, which then ride on the other reactions' columns, so the
//! system solved stays the size of the phase's (11 × 11 rather than 13 × 13 for paper B's
//! double support). A constraint
//! need not hold its point still: it may follow g(t, q), a target that moves in time or with
//! the coordinates (a heel that lifts as the hip moves away), φ = g; its row of the system
//! then reads (J − ∇g)·q̈ = −J̇·q̇ + a with a the rest of g̈ (its part that no q̈ multiplies),
//! both given per instant. Integrating q̈ with the adaptive
//! Dormand–Prince integrator ([`simulate`]) is then a simulation of the true nonlinear
//! dynamics under the torques the controller commands.

use nalgebra::DVector;
use thiserror::Error;

use crate::derivatives::DerivativeError;
use crate::integrate::{IntegrationError, Tolerances, dormand_prince, rk4};
use exo_interface::{CoordinateId, Function, Model, ModelError, PhaseFunction, PhaseId};
use std::convert::Infallible;

/// A coordinate the controller tracks and the two roots of its error dynamics (negative).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Tracking {
    pub coordinate: CoordinateId,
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
    #[error(
        "the reaction relations are dependent at t = {t} s: they do not fix as many reactions as there are relations"
    )]
    DependentRelations { t: f64 },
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
    #[error(transparent)]
    Integration(IntegrationError<Infallible>),
    #[error("the derivatives of the phase's solution failed at t = {t} s: {cause}")]
    Derivative { t: f64, cause: DerivativeError },
    #[error("a direction changes given parameter {place}, but the model has {given}")]
    DirectionParameter { place: usize, given: usize },
}

/// Why a simulation stopped: the controller, or the desired motion (whose error is `E`).
#[derive(Debug, Clone, PartialEq, Error)]
pub enum SimulationError<E> {
    #[error(transparent)]
    Control(#[from] ControlError),
    #[error("the desired motion failed at t = {t} s: {cause}")]
    Desired { t: f64, cause: E },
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
    /// The columns of the mixed system solved for besides reactions: the untracked
    /// accelerations and the torques, in column order.
    unknowns: Vec<usize>,
    /// The reactions solved for, and those the relations then give: λ_bound = map·λ_free
    /// (`map` row by row, one row per bound reaction).
    free: Vec<usize>,
    bound: Vec<usize>,
    map: Vec<f64>,
    /// The relations' weights brought to reduced row echelon form.
    echelon: Vec<f64>,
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
        let phase_info = info.phase_info(phase)?;
        let (n, actuators) = (info.coordinates.len(), info.actuators.len());
        if tracked.len() + relations != actuators {
            return Err(ControlError::NotSquare { tracked: tracked.len(), relations, actuators });
        }
        if relations > 0 && phase_info.reactions.is_empty() {
            return Err(ControlError::NoReactions {
                phase: phase_info.name.to_string(),
                relations,
            });
        }
        for (k, tracking) in tracked.iter().enumerate() {
            let repeated = tracked[..k].iter().any(|t| t.coordinate == tracking.coordinate);
            if tracking.coordinate.index() >= n || repeated {
                return Err(ControlError::BadCoordinate {
                    coordinate: tracking.coordinate.index(),
                    count: n,
                });
            }
            if !tracking.roots.iter().all(|root| *root < 0.0) {
                return Err(ControlError::Unstable { roots: tracking.roots });
            }
        }
        let columns = phase_info.columns.len();
        let first_reaction = n + actuators;
        let unknowns: Vec<usize> = (0..first_reaction)
            .filter(|c| !tracked.iter().any(|t| t.coordinate.index() == *c))
            .collect();
        let reactions = phase_info.reactions.len();
        let rows = n + phase_info.constraints.len();
        Ok(TrackingController {
            model,
            phase,
            tracked,
            relations,
            unknowns,
            free: (0..reactions).collect(),
            bound: Vec::with_capacity(relations),
            map: vec![0.0; relations * reactions],
            echelon: vec![0.0; relations * reactions],
            system: vec![0.0; rows * columns + rows],
            rhs: DVector::zeros(rows),
            reduced: vec![0.0; rows * rows],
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

    pub fn phase(&self) -> PhaseId {
        self.phase
    }

    /// How many reaction relations the goals give.
    pub fn relations(&self) -> usize {
        self.relations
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
                    model: info.name.to_string(),
                    what,
                    expected: n,
                    found,
                }
                .into());
            }
        }
        // The system row by row, then its right-hand side: rows are read contiguously below.
        let function = Function::Phase(self.phase, PhaseFunction::MixedSystem);
        self.model.evaluate_into(function, [q, qd, &[]], &mut self.system)?;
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
        self.rhs.as_mut_slice().copy_from_slice(rhs);
        for (value, acceleration) in
            self.rhs.as_mut_slice()[n..].iter_mut().zip(&goals.constraint_accelerations)
        {
            *value += acceleration;
        }
        for (tracking, [target, rate, acceleration]) in self.tracked.iter().zip(&goals.motion) {
            let k = tracking.coordinate.index();
            let [l1, l2] = tracking.roots;
            let commanded = acceleration + (l1 + l2) * (qd[k] - rate) - l1 * l2 * (q[k] - target);
            self.loads.accelerations[k] = commanded;
            // The tracked acceleration is known: its column moves to the right-hand side.
            for (value, row) in self.rhs.iter_mut().zip(matrix.chunks_exact(columns)) {
                *value -= row[k] * commanded;
            }
        }
        if self.relations > 0 {
            reaction_map(
                &goals.relations,
                self.relations,
                &mut self.echelon,
                [&mut self.bound, &mut self.free],
                &mut self.map,
            )
            .ok_or(ControlError::DependentRelations { t })?;
        }
        // The reactions the relations bind ride on the free ones' columns.
        let first_reaction = columns - reactions;
        let free_count = self.free.len();
        for (reduced, row) in self.reduced.chunks_exact_mut(rows).zip(matrix.chunks_exact(columns))
        {
            let (fixed, reaction_entries) = reduced.split_at_mut(self.unknowns.len());
            for (entry, &column) in fixed.iter_mut().zip(&self.unknowns) {
                *entry = row[column];
            }
            for (j, (entry, &f)) in reaction_entries.iter_mut().zip(&self.free).enumerate() {
                let mut value = row[first_reaction + f];
                for (k, &b) in self.bound.iter().enumerate() {
                    value += row[first_reaction + b] * self.map[k * free_count + j];
                }
                *entry = value;
            }
        }
        solve_in_place(&mut self.reduced, self.rhs.as_mut_slice())
            .ok_or(ControlError::Singular { t })?;
        let actuators = self.loads.torques.len();
        let (fixed, free) = self.rhs.as_slice().split_at(self.unknowns.len());
        for (&column, value) in self.unknowns.iter().zip(fixed) {
            if column < n {
                self.loads.accelerations[column] = *value;
            } else {
                self.loads.torques[column - n] = *value;
            }
        }
        debug_assert_eq!(n + actuators, first_reaction);
        for (&f, value) in self.free.iter().zip(free) {
            self.loads.reactions[f] = *value;
        }
        for (k, &b) in self.bound.iter().enumerate() {
            let weights = &self.map[k * free_count..(k + 1) * free_count];
            self.loads.reactions[b] = weights.iter().zip(free).map(|(w, v)| w * v).sum();
        }
        Ok(&self.loads)
    }
}

/// The relations W·λ = 0 (`weights`, r rows over the m reactions) solved for r of the
/// reactions: Gauss–Jordan elimination with complete pivoting into `echelon` picks the
/// `bound` reactions, the others are `free`, and `map` (r rows of m − r) gives
/// λ_bound = map·λ_free. `None` if the relations are dependent to working precision.
fn reaction_map(
    weights: &[f64],
    r: usize,
    echelon: &mut [f64],
    [bound, free]: [&mut Vec<usize>; 2],
    map: &mut [f64],
) -> Option<()> {
    let m = weights.len() / r.max(1);
    echelon.copy_from_slice(weights);
    let size = weights.iter().fold(0.0f64, |s, w| s.max(w.abs()));
    bound.clear();
    for k in 0..r {
        let mut best = (0.0f64, k, 0);
        for row in k..r {
            for column in (0..m).filter(|c| !bound.contains(c)) {
                let value = echelon[row * m + column].abs();
                if value > best.0 {
                    best = (value, row, column);
                }
            }
        }
        let (value, row, column) = best;
        // (NaN weights make `size` NaN; the comparison below would pass them.)
        if value <= size * 1e-12 || !size.is_finite() {
            return None;
        }
        if row != k {
            for c in 0..m {
                echelon.swap(row * m + c, k * m + c);
            }
        }
        let inverse = 1.0 / echelon[k * m + column];
        for c in 0..m {
            echelon[k * m + c] *= inverse;
        }
        for other in (0..r).filter(|&o| o != k) {
            let factor = echelon[other * m + column];
            if factor != 0.0 {
                for c in 0..m {
                    echelon[other * m + c] -= factor * echelon[k * m + c];
                }
            }
        }
        bound.push(column);
    }
    free.clear();
    free.extend((0..m).filter(|c| !bound.contains(c)));
    // Row k reads λ_bound[k] + Σ_f echelon[k][f]·λ_f = 0.
    for (k, row) in map.chunks_exact_mut((m - r).max(1)).take(r).enumerate() {
        for (entry, &f) in row.iter_mut().zip(free.iter()) {
            *entry = -echelon[k * m + f];
        }
    }
    Some(())
}

/// Solves the square system A·x = b in place: `rows` holds A row by row (and is
/// overwritten), `x` holds b and receives x. Gaussian elimination with partial pivoting;
/// `None` if a pivot is negligible against the matrix's size (singular to working
/// precision) or x is not finite. Written out rather than nalgebra's LU, which needs an owned
/// copy of the matrix and an allocation per solve: this runs at every stage of every
/// integration step, several times faster for the controllers' 9 × 9 systems, rows
/// contiguous so that the elimination's inner loop vectorizes.
pub(crate) fn solve_in_place(rows: &mut [f64], x: &mut [f64]) -> Option<()> {
    // The sizes small models meet get a copy each with the size a constant, which the
    // compiler unrolls (three times faster at 9 × 9, paper B's single support; its double
    // support is 11 × 11); larger ones run the same code looped.
    match x.len() {
        1 => eliminate(rows, x, 1, 1),
        2 => eliminate(rows, x, 2, 1),
        3 => eliminate(rows, x, 3, 1),
        4 => eliminate(rows, x, 4, 1),
        5 => eliminate(rows, x, 5, 1),
        6 => eliminate(rows, x, 6, 1),
        7 => eliminate(rows, x, 7, 1),
        8 => eliminate(rows, x, 8, 1),
        9 => eliminate(rows, x, 9, 1),
        10 => eliminate(rows, x, 10, 1),
        11 => eliminate(rows, x, 11, 1),
        12 => eliminate(rows, x, 12, 1),
        n => eliminate(rows, x, n, 1),
    }
}

/// [`solve_in_place`] for `count` right-hand sides at once: `x` holds B (n × count, row by
/// row) and receives X; the elimination is done once for all of them. A has n² entries;
/// with no right-hand sides there is nothing to solve.
pub(crate) fn solve_many_in_place(rows: &mut [f64], x: &mut [f64], count: usize) -> Option<()> {
    if count == 0 {
        return x.is_empty().then_some(());
    }
    eliminate(rows, x, rows.len().isqrt(), count)
}

#[inline(always)]
fn eliminate(rows: &mut [f64], x: &mut [f64], n: usize, count: usize) -> Option<()> {
    if x.len() != n * count {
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
            let (upper, lower) = x.split_at_mut(pivot * count);
            upper[column * count..(column + 1) * count].swap_with_slice(&mut lower[..count]);
        }
        let (upper, lower) = rows.split_at_mut((column + 1) * n);
        let pivot_row = &upper[column * n + column..(column + 1) * n];
        let inverse = 1.0 / pivot_row[0];
        let (above, below) = x.split_at_mut((column + 1) * count);
        let pivot_values = &above[column * count..];
        for (row, values) in lower.chunks_exact_mut(n).zip(below.chunks_exact_mut(count.max(1))) {
            let row = &mut row[column..];
            let factor = row[0] * inverse;
            if factor == 0.0 {
                continue;
            }
            for (entry, above) in row[1..].iter_mut().zip(&pivot_row[1..]) {
                *entry -= factor * above;
            }
            for (value, pivot_value) in values.iter_mut().zip(pivot_values) {
                *value -= factor * pivot_value;
            }
        }
    }
    for row in (0..n).rev() {
        let entries = &rows[row * n..(row + 1) * n];
        if count == 1 {
            let sum: f64 = entries[row + 1..].iter().zip(&x[row + 1..]).map(|(a, b)| a * b).sum();
            x[row] = (x[row] - sum) / entries[row];
            continue;
        }
        // Several right-hand sides: the rows below, whole, off this one (contiguous runs).
        let (this, below) = x[row * count..].split_at_mut(count);
        for (a, solved) in entries[row + 1..].iter().zip(below.chunks_exact(count)) {
            for (value, known) in this.iter_mut().zip(solved) {
                *value -= a * known;
            }
        }
        let inverse = 1.0 / entries[row];
        this.iter_mut().for_each(|value| *value *= inverse);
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
pub type DesiredMotion<'a, E> = dyn FnMut(f64, &[f64], &[f64], &mut Goals) -> Result<(), E> + 'a;

/// How a simulation integrates.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Stepping {
    /// Classical Runge–Kutta with steps of this size (s); the last step ends at `t_end` or
    /// before it by less than a step.
    Fixed { step: f64 },
    /// Dormand–Prince with these tolerances.
    Adaptive(Tolerances),
}

/// Simulates from (q₀, q̇₀) at t₀ to `t_end` under the controller, the tracked coordinates
/// following `desired`; `observe` sees every accepted step with its loads (solved again
/// there, so it may be left out at no extra cost but that). Returns (q, q̇) at the end.
pub fn simulate<E>(
    controller: &mut TrackingController<'_>,
    desired: &mut DesiredMotion<'_, E>,
    [t0, t_end]: [f64; 2],
    [q0, qd0]: [&[f64]; 2],
    stepping: Stepping,
    observe: Option<&mut dyn FnMut(Sample<'_>)>,
) -> Result<(Vec<f64>, Vec<f64>), SimulationError<E>> {
    let n = q0.len();
    let mut goals = controller.goals();
    let mut rhs = |t: f64, y: &[f64], dy: &mut [f64]| -> Result<(), SimulationError<E>> {
        let (q, qd) = y.split_at(n);
        desired(t, q, qd, &mut goals).map_err(|cause| SimulationError::Desired { t, cause })?;
        let loads = controller.solve(t, q, qd, &goals)?;
        dy[..n].copy_from_slice(qd);
        dy[n..].copy_from_slice(&loads.accelerations);
        Ok(())
    };
    let mut y0 = q0.to_vec();
    y0.extend_from_slice(qd0);
    let mut accepted: Vec<(f64, Vec<f64>)> = Vec::new();
    let keep = |t: f64, y: &[f64]| {
        if observe.is_some() {
            accepted.push((t, y.to_vec()));
        }
    };
    let end = match stepping {
        Stepping::Fixed { step } => {
            let steps = ((t_end - t0) / step).floor().max(0.0) as usize;
            rk4(&mut rhs, t0, &y0, step, steps, keep)
        }
        Stepping::Adaptive(tolerances) => {
            dormand_prince(&mut rhs, t0, t_end, &y0, tolerances, keep)
        }
    };
    let end = end.map_err(integration_failure)?;
    if let Some(observe) = observe {
        let mut goals = controller.goals();
        for (t, y) in &accepted {
            let (q, qd) = y.split_at(n);
            desired(*t, q, qd, &mut goals)
                .map_err(|cause| SimulationError::Desired { t: *t, cause })?;
            let loads = controller.solve(*t, q, qd, &goals)?;
            observe(Sample { t: *t, q, qd, loads });
        }
    }
    let (q, qd) = end.split_at(n);
    Ok((q.to_vec(), qd.to_vec()))
}

/// A simulation's integration failure as the simulation's: the right-hand side's own cause,
/// a state that is not finite as a singular system there, else the integrator's.
pub(crate) fn integration_failure<E>(
    error: IntegrationError<SimulationError<E>>,
) -> SimulationError<E> {
    match error.split() {
        Err((_, cause)) => cause,
        Ok(IntegrationError::NotFinite { t }) => ControlError::Singular { t }.into(),
        Ok(other) => ControlError::Integration(other).into(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn several_right_hand_sides_are_solved_as_each_alone_and_none_is_no_error() {
        let matrix = [4.0, 1.0, -2.0, 1.0, 3.0, 0.5, -2.0, 0.5, 5.0];
        let columns = [[1.0, -2.0, 0.5], [0.0, 3.0, -1.0]];
        let mut together: Vec<f64> = (0..3).flat_map(|row| columns.map(|c| c[row])).collect();
        solve_many_in_place(&mut matrix.clone(), &mut together, 2).expect("regular");
        for (j, column) in columns.iter().enumerate() {
            let mut alone = column.to_vec();
            solve_in_place(&mut matrix.clone(), &mut alone).expect("regular");
            for (row, value) in alone.iter().enumerate() {
                assert!((together[row * 2 + j] - value).abs() < 1e-14, "{together:?} {alone:?}");
            }
            // A·x = b, checked by multiplying back.
            for (row, &b) in column.iter().enumerate() {
                let ax: f64 = (0..3).map(|k| matrix[row * 3 + k] * alone[k]).sum();
                assert!((ax - b).abs() < 1e-13);
            }
        }
        assert_eq!(solve_many_in_place(&mut matrix.clone(), &mut [], 0), Some(()));
    }

    #[test]
    fn the_reaction_map_satisfies_the_relations_and_dependent_ones_are_refused() {
        // Two relations over four reactions: −0.6·λ₀ + 0.4·λ₂ = 0 and −0.5·λ₁ + 0.5·λ₃ = 0
        // (a load sharing), and one with no zero pattern.
        for weights in
            [[-0.6, 0.0, 0.4, 0.0, 0.0, -0.5, 0.0, 0.5], [1.0, 2.0, -1.0, 3.0, 0.5, -1.0, 2.0, 1.0]]
        {
            let (mut echelon, mut map) = ([0.0; 8], [0.0; 4]);
            let (mut bound, mut free) = (Vec::new(), Vec::new());
            reaction_map(&weights, 2, &mut echelon, [&mut bound, &mut free], &mut map)
                .expect("independent");
            let mut reactions = [0.0; 4];
            for (&f, value) in free.iter().zip([3.0, -7.0]) {
                reactions[f] = value;
            }
            for (k, &b) in bound.iter().enumerate() {
                reactions[b] =
                    map[2 * k] * reactions[free[0]] + map[2 * k + 1] * reactions[free[1]];
            }
            for row in weights.chunks(4) {
                let residual: f64 = row.iter().zip(&reactions).map(|(w, r)| w * r).sum();
                assert!(residual.abs() < 1e-14, "{row:?}: {residual}");
            }
        }
        let dependent = [1.0, 2.0, 0.0, 0.0, 2.0, 4.0, 0.0, 0.0];
        let (mut echelon, mut map) = ([0.0; 8], [0.0; 4]);
        let (mut bound, mut free) = (Vec::new(), Vec::new());
        assert!(
            reaction_map(&dependent, 2, &mut echelon, [&mut bound, &mut free], &mut map).is_none()
        );
    }
}
