//! Closing a model's loops: given the prescribed (independent) coordinates, the dependent
//! ones that make every loop's gap zero, and their rates and accelerations.
//!
//! With g(q) the loops' gaps (2 per loop) and J = ∂g/∂q (the loops' rows of a phase's
//! constraint Jacobian), split into the dependent columns J_d (square) and the others J_i:
//! - positions: Newton on g(q_d) = 0 from the previous instant's solution (or the first
//!   guess), halving a step that does not shrink the gap;
//! - rates: J_d·q̇_d = −J_i·q̇_i, since ġ = J·q̇ = 0;
//! - accelerations: J_d·q̈_d = −(J_i·q̈_i + J̇·q̇), since g̈ = J·q̈ + J̇·q̇ = 0.
//!
//! [`dependent_choice`] picks coordinates a scenario can leave to the loops: the first, in a
//! caller's order of preference, whose columns of J stay well independent of each other.

use crate::inverse_dynamics::at;
use exo_interface::motion::ProgrammeMotion;
use exo_interface::{CoordinateId, Model, ModelError, PhaseId};
use nalgebra::{DMatrix, DVector, Dyn, LU};
use thiserror::Error;

/// Newton stops when the gap is below this (m): a thousandth of a micrometre.
pub const GAP_TOLERANCE: f64 = 1e-12;
/// Newton's iterations before it gives up.
const ITERATIONS: usize = 60;

#[derive(Debug, Clone, PartialEq, Error)]
pub enum ClosureError {
    #[error(transparent)]
    Model(#[from] ModelError),
    #[error(
        "the loops leave {given} coordinates to be solved, but they close {needed} constraints: leave exactly {needed} coordinates to the loops"
    )]
    WrongCount { given: usize, needed: usize },
    #[error(
        "the loops cannot close {}: {gap:e} m apart after {ITERATIONS} Newton steps (the prescribed coordinates put the mechanism where it cannot assemble)",
        at(*t)
    )]
    DoesNotClose { t: Option<f64>, gap: f64 },
    #[error(
        "the loops' Jacobian in the coordinates left to them ({dependent}) is singular {}: they do not determine those coordinates there (a dead point of the linkage, or another choice of coordinates is needed)",
        at(*t)
    )]
    Singular { t: Option<f64>, dependent: String },
    #[error("the loops' solution is not finite {}", at(*t))]
    NotFinite { t: Option<f64> },
    #[error(
        "the loops' constraints are dependent at this pose: no choice of coordinates can be solved from them"
    )]
    DependentConstraints,
}

/// The loops of a model closed in one phase, for one choice of dependent coordinates, with
/// buffers reused from instant to instant.
pub struct LoopClosure<'d> {
    d: &'d dyn Model,
    phase: PhaseId,
    /// The loops' rows among the phase's constraints.
    rows: Vec<usize>,
    dependent: Vec<usize>,
    independent: Vec<usize>,
    /// The dependent coordinates' values at the last instant solved.
    last: Option<Vec<f64>>,
    jacobian: Vec<f64>,
    bias: Vec<f64>,
    gaps: Vec<f64>,
}

impl<'d> LoopClosure<'d> {
    /// The closure of `d`'s loops in `phase` with `dependent` solved: as many coordinates as
    /// the loops have constraints (2 per loop).
    pub fn new(
        d: &'d dyn Model,
        phase: PhaseId,
        dependent: &[CoordinateId],
    ) -> Result<Self, ClosureError> {
        let info = d.info();
        let phase_info = info.phase_info(phase)?;
        let rows = phase_info.loop_rows();
        if dependent.len() != rows.len() {
            return Err(ClosureError::WrongCount { given: dependent.len(), needed: rows.len() });
        }
        let n = info.coordinates.len();
        for &c in dependent {
            info.coordinate_info(c)?;
        }
        let dependent: Vec<usize> = dependent.iter().map(|c| c.index()).collect();
        let independent = (0..n).filter(|k| !dependent.contains(k)).collect();
        Ok(LoopClosure {
            d,
            phase,
            rows,
            dependent,
            independent,
            last: None,
            jacobian: vec![0.0; phase_info.constraints.len() * n],
            bias: vec![0.0; phase_info.constraints.len()],
            gaps: vec![0.0; 2 * info.loops.len()],
        })
    }

    /// A closure for the coordinates `motion` leaves to the loops, if it leaves any.
    pub fn of_motion(
        d: &'d dyn Model,
        phase: PhaseId,
        motion: &ProgrammeMotion,
    ) -> Result<Option<Self>, ClosureError> {
        let dependent = motion.closed_by_loops();
        if dependent.is_empty() {
            return Ok(None);
        }
        LoopClosure::new(d, phase, &dependent).map(Some)
    }

    /// Completes (q, q̇, q̈) whose independent entries are prescribed: the dependent
    /// positions by Newton (from the last instant's, or from `q`'s own entries the first
    /// time), then their rates and accelerations. `t` names the instant in errors.
    pub fn close(
        &mut self,
        t: Option<f64>,
        q: &mut [f64],
        qd: &mut [f64],
        qdd: &mut [f64],
    ) -> Result<(), ClosureError> {
        self.close_positions(t, q)?;
        if self.rows.is_empty() {
            return Ok(());
        }
        self.d.constraint_jacobian(self.phase, q, &mut self.jacobian)?;
        let lu = self.factor(t)?;
        let rate = -self.independent_product(qd);
        let rates = lu.solve(&rate).ok_or_else(|| self.singular(t))?;
        for (&k, &value) in self.dependent.iter().zip(rates.iter()) {
            qd[k] = value;
        }
        self.d.constraint_bias(self.phase, q, qd, &mut self.bias)?;
        let bias = DVector::from_iterator(self.rows.len(), self.rows.iter().map(|&r| self.bias[r]));
        let acceleration = -(self.independent_product(qdd) + bias);
        let accelerations = lu.solve(&acceleration).ok_or_else(|| self.singular(t))?;
        for (&k, &value) in self.dependent.iter().zip(accelerations.iter()) {
            qdd[k] = value;
        }
        let solved = self.dependent.iter().flat_map(|&k| [qd[k], qdd[k]]);
        if !solved.into_iter().all(f64::is_finite) {
            return Err(ClosureError::NotFinite { t });
        }
        Ok(())
    }

    /// The dependent positions of `q` by Newton on the loops' gaps.
    pub fn close_positions(&mut self, t: Option<f64>, q: &mut [f64]) -> Result<(), ClosureError> {
        if let Some(last) = &self.last {
            for (&k, &value) in self.dependent.iter().zip(last) {
                q[k] = value;
            }
        }
        let mut gap = self.gap(q)?;
        let mut iterations = 0;
        while gap > GAP_TOLERANCE {
            if iterations == ITERATIONS || !gap.is_finite() {
                return Err(ClosureError::DoesNotClose { t, gap });
            }
            iterations += 1;
            self.d.constraint_jacobian(self.phase, q, &mut self.jacobian)?;
            let gaps = DVector::from_column_slice(&self.gaps);
            let step = self.factor(t)?.solve(&gaps).ok_or_else(|| self.singular(t))?;
            let start: Vec<f64> = self.dependent.iter().map(|&k| q[k]).collect();
            // Halve a step that does not shrink the gap: far from the solution Newton's full
            // step can overshoot into another assembly of the linkage.
            let mut scale = 1.0;
            loop {
                for ((&k, &from), &delta) in self.dependent.iter().zip(&start).zip(step.iter()) {
                    q[k] = from - scale * delta;
                }
                let trial = self.gap(q)?;
                if trial < gap || scale < 1e-3 {
                    gap = trial;
                    break;
                }
                scale /= 2.0;
            }
        }
        if !self.dependent.iter().all(|&k| q[k].is_finite()) {
            return Err(ClosureError::NotFinite { t });
        }
        self.last = Some(self.dependent.iter().map(|&k| q[k]).collect());
        Ok(())
    }

    /// The largest of the loops' gaps at `q` (the gaps stay in `self.gaps`).
    fn gap(&mut self, q: &[f64]) -> Result<f64, ClosureError> {
        self.d.loop_gaps(q, &mut self.gaps)?;
        Ok(self.gaps.iter().fold(0.0f64, |m, g| m.max(g.abs())))
    }

    /// The LU factors of J_d from the Jacobian last evaluated; an error where J_d is
    /// singular to working precision (its pivots spread by more than 1e12), so that a dead
    /// point is reported, not stepped over with huge rates.
    fn factor(&self, t: Option<f64>) -> Result<LU<f64, Dyn, Dyn>, ClosureError> {
        let n = self.d.info().coordinates.len();
        let block = DMatrix::from_fn(self.rows.len(), self.dependent.len(), |i, j| {
            self.jacobian[self.rows[i] * n + self.dependent[j]]
        });
        let lu = block.lu();
        let pivots = lu.u().diagonal().map(f64::abs);
        if pivots.is_empty() || pivots.min() <= 1e-12 * pivots.max() || !pivots.max().is_finite() {
            return Err(self.singular(t));
        }
        Ok(lu)
    }

    /// J_i·v over the independent columns.
    fn independent_product(&self, v: &[f64]) -> DVector<f64> {
        let n = v.len();
        DVector::from_iterator(
            self.rows.len(),
            self.rows.iter().map(|&r| {
                self.independent.iter().map(|&k| self.jacobian[r * n + k] * v[k]).sum::<f64>()
            }),
        )
    }

    fn singular(&self, t: Option<f64>) -> ClosureError {
        let names = &self.d.info().coordinates;
        let dependent = self.dependent.iter().map(|&k| &*names[k].name).collect::<Vec<_>>();
        ClosureError::Singular { t, dependent: dependent.join(", ") }
    }
}

/// Coordinates a scenario can leave to the loops at `q`: as many as the loops close, the
/// first in `preference` (every coordinate, in the order the caller would rather leave them)
/// whose columns of the loops' Jacobian stay well independent of those taken before (each
/// keeps at least a thousandth of its length off their span), so that J_d is regular and
/// not nearly singular. An error if no such choice exists at `q` (the loops' rows are
/// dependent there).
pub fn dependent_choice(
    d: &dyn Model,
    phase: PhaseId,
    q: &[f64],
    preference: &[CoordinateId],
) -> Result<Vec<CoordinateId>, ClosureError> {
    let info = d.info();
    let phase_info = info.phase_info(phase)?;
    let n = info.coordinates.len();
    let rows = phase_info.loop_rows();
    let mut jacobian = vec![0.0; phase_info.constraints.len() * n];
    d.constraint_jacobian(phase, q, &mut jacobian)?;
    // An orthonormal basis of the chosen columns' span (Gram–Schmidt, twice for accuracy).
    let mut basis: Vec<DVector<f64>> = Vec::with_capacity(rows.len());
    let mut chosen = Vec::with_capacity(rows.len());
    for &coordinate in preference {
        if chosen.len() == rows.len() {
            break;
        }
        let k = info.coordinate_info(coordinate).map(|_| coordinate.index())?;
        let column = DVector::from_iterator(rows.len(), rows.iter().map(|&r| jacobian[r * n + k]));
        let length = column.norm();
        let mut rest = column;
        for _ in 0..2 {
            for unit in &basis {
                rest -= unit * unit.dot(&rest);
            }
        }
        if length > 0.0 && rest.norm() > 1e-3 * length {
            basis.push(rest.normalize());
            chosen.push(coordinate);
        }
    }
    if chosen.len() < rows.len() {
        return Err(ClosureError::DependentConstraints);
    }
    chosen.sort_unstable();
    Ok(chosen)
}
