//! A general tracking controller for any model and phase: some coordinates follow desired
//! motions q*(t) with second-order error dynamics, the others (and the passive springs the
//! model declares) move as the true dynamics make them, and the phase's contacts hold.
//!
//! Each instant the tracked accelerations are commanded,
//! q̈ = q̈* + (λ₁ + λ₂)(q̇ − q̇*) − λ₁λ₂(q − q*) (paper B's eq. (9), λ < 0), which moves their
//! columns of the phase's mixed system A·x = b to the right-hand side; the square system left
//! gives the torques, the accelerations of the untracked coordinates and the reactions
//! together. There must be as many tracked coordinates as actuators. Integrating q̈ with the
//! adaptive Dormand–Prince integrator ([`simulate`]) is then a simulation of the true
//! nonlinear dynamics under the torques the controller commands.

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
        "{tracked} tracked coordinates for {actuators} actuators: the phase's system is square only with as many tracked coordinates as actuators"
    )]
    NotSquare { tracked: usize, actuators: usize },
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
    pub fn new(
        model: &'m dyn Model,
        phase: PhaseId,
        tracked: Vec<Tracking>,
    ) -> Result<TrackingController<'m>, ControlError> {
        let info = model.info();
        let phase_info = info.checked_phase(phase)?;
        let (n, actuators) = (info.coordinates.len(), info.actuators.len());
        if tracked.len() != actuators {
            return Err(ControlError::NotSquare { tracked: tracked.len(), actuators });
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
        Ok(TrackingController {
            model,
            phase,
            tracked,
            unknowns,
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

    /// The loads at (t, q, q̇) with the tracked coordinates following `desired` (q*, q̇*, q̈*
    /// for each, in the order of [`TrackingController::tracked`]).
    pub fn solve(
        &mut self,
        t: f64,
        q: &[f64],
        qd: &[f64],
        desired: &[[f64; 3]],
    ) -> Result<&Loads, ControlError> {
        let n = self.loads.accelerations.len();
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
        let rows = self.rhs.len();
        let columns = self.system.len() / rows - 1;
        let (matrix, rhs) = self.system.split_at(rows * columns);
        self.rhs.as_mut_slice().copy_from_slice(rhs);
        for (tracking, [target, rate, acceleration]) in self.tracked.iter().zip(desired) {
            let k = tracking.coordinate;
            let [l1, l2] = tracking.roots;
            let commanded = acceleration + (l1 + l2) * (qd[k] - rate) - l1 * l2 * (q[k] - target);
            self.loads.accelerations[k] = commanded;
            // The tracked acceleration is known: its column moves to the right-hand side.
            for (value, row) in self.rhs.iter_mut().zip(matrix.chunks_exact(columns)) {
                *value -= row[k] * commanded;
            }
        }
        for (reduced, row) in self.reduced.chunks_exact_mut(rows).zip(matrix.chunks_exact(columns))
        {
            for (entry, &column) in reduced.iter_mut().zip(&self.unknowns) {
                *entry = row[column];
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

/// The desired motion of the tracked coordinates: writes (q*, q̇*, q̈*) of each at t, in the
/// order of [`TrackingController::tracked`], or says why it cannot.
pub type DesiredMotion<'a> = dyn FnMut(f64, &mut [[f64; 3]]) -> Result<(), String> + 'a;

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
    let mut targets = vec![[0.0; 3]; controller.tracked.len()];
    let mut failure: Option<ControlError> = None;
    let mut rhs = |t: f64, y: &[f64], dy: &mut [f64]| -> Result<(), String> {
        let (q, qd) = y.split_at(n);
        let solved = match desired(t, &mut targets) {
            Ok(()) => controller.solve(t, q, qd, &targets),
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
        Err(other) => {
            return Err(ControlError::Desired { t: t_end, message: other.to_string() });
        }
    };
    if let Some(observe) = observe {
        for (t, y) in &accepted {
            let (q, qd) = y.split_at(n);
            desired(*t, &mut targets)
                .map_err(|message| ControlError::Desired { t: *t, message })?;
            let loads = controller.solve(*t, q, qd, &targets)?;
            observe(Sample { t: *t, q, qd, loads });
        }
    }
    let (q, qd) = end.split_at(n);
    Ok((q.to_vec(), qd.to_vec()))
}
