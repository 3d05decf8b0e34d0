//! Numeric kinematics of a model at one pose: where every body frame, point and centre of
//! mass is, the total mass and centre of mass, each loop's gap, and the number of degrees of
//! freedom each phase (its contacts and the loops) leaves. Used for summaries (`exo check`) and as an independent reference in tests;
//! the derived equations come from `codegen`, not from here.

use crate::diagnostic::{Diagnostic, ErrorKind};
use crate::model::{Attachment, ContactKind, Model, PhaseId, Vector};
use crate::scalar::{HyperDual, Scalar};
use crate::values::ParameterValues;

/// A pose: one value per coordinate, in model order.
pub type Pose = Vec<f64>;

/// Position and orientation of one body frame in the world.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Frame<T = f64> {
    pub origin: [T; 2],
    pub angle: T,
}

impl<T: Scalar> Frame<T> {
    /// World position of a point given in this frame.
    pub fn apply(&self, local: [T; 2]) -> [T; 2] {
        let (sin, cos) = (self.angle.sin(), self.angle.cos());
        [
            self.origin[0] + cos * local[0] - sin * local[1],
            self.origin[1] + sin * local[0] + cos * local[1],
        ]
    }
}

/// A mass of the mechanism at a pose: a body (with its rotational inertia and angle) or a
/// point mass (no inertia; the angle of the body that carries it).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MassElement<T = f64> {
    pub mass: f64,
    pub inertia: f64,
    pub position: [T; 2],
    pub angle: T,
}

/// What a name in an expression stands for at a pose.
#[derive(Debug, Clone, Copy)]
enum Symbol {
    Parameter(f64),
    Coordinate(usize),
}

/// A model with numeric parameter values, ready to be evaluated at poses.
pub struct Evaluator<'m> {
    model: &'m Model,
    parameters: ParameterValues,
    /// Every parameter and coordinate by name, looked up (never iterated) once per symbol
    /// of every expression evaluated: a scan of the model's lists instead made `exo check`
    /// cubic in the number of bodies.
    symbols: std::collections::HashMap<&'m str, Symbol>,
}

impl<'m> Evaluator<'m> {
    pub fn new(model: &'m Model, parameters: ParameterValues) -> Evaluator<'m> {
        let coordinates = model
            .coordinates
            .iter()
            .enumerate()
            .map(|(k, c)| (c.name.as_str(), Symbol::Coordinate(k)));
        // Parameters after coordinates, so that they win a clash, as `model.parameter` did
        // when it was asked first (the loader refuses clashes anyway).
        let parameters_by_name = model.parameters.iter().enumerate().map(|(k, p)| {
            (p.name.as_str(), Symbol::Parameter(parameters.get(crate::model::ParameterId(k))))
        });
        let symbols = coordinates.chain(parameters_by_name).collect();
        Evaluator { model, parameters, symbols }
    }

    pub fn parameters(&self) -> &ParameterValues {
        &self.parameters
    }

    /// The reference pose the model file declares (zeros where it declares none).
    pub fn reference_pose(&self) -> Result<Pose, Diagnostic> {
        let no_pose: &[f64] = &[];
        self.model.coordinates.iter().map(|c| self.value(&c.reference, no_pose)).collect()
    }

    fn value<T: Scalar>(&self, expr: &crate::expr::Expr, pose: &[T]) -> Result<T, Diagnostic> {
        let lookup = |name: &str| match self.symbols.get(name)? {
            Symbol::Parameter(value) => Some(T::constant(*value)),
            Symbol::Coordinate(k) => pose.get(*k).copied(),
        };
        expr.eval_as(&lookup)
    }

    fn vector<T: Scalar>(&self, vector: &Vector, pose: &[T]) -> Result<[T; 2], Diagnostic> {
        Ok([self.value(&vector[0], pose)?, self.value(&vector[1], pose)?])
    }

    /// The frame of every body at `pose`, in body order.
    pub fn frames(&self, pose: &[f64]) -> Result<Vec<Frame>, Diagnostic> {
        self.frames_as(pose)
    }

    /// [`Evaluator::frames`] on any [`Scalar`] (hyper-dual numbers give exact derivatives).
    pub fn frames_as<T: Scalar>(&self, pose: &[T]) -> Result<Vec<Frame<T>>, Diagnostic> {
        let mut frames: Vec<Frame<T>> = Vec::with_capacity(self.model.bodies.len());
        for body in &self.model.bodies {
            let joint = self.vector(&body.joint, pose)?;
            let origin = match body.parent {
                Attachment::Ground => joint,
                Attachment::Body(parent) => frames[parent.0].apply(joint),
            };
            frames.push(Frame { origin, angle: self.value(&body.angle, pose)? });
        }
        Ok(frames)
    }

    /// Total mass of bodies and point masses, kg; an error at the mass that makes the sum
    /// overflow, if one does.
    pub fn total_mass(&self) -> Result<f64, Diagnostic> {
        let no_pose: &[f64] = &[];
        let masses = self
            .model
            .bodies
            .iter()
            .map(|b| &b.mass)
            .chain(self.model.point_masses.iter().map(|p| &p.mass));
        let mut total = 0.0;
        for mass in masses {
            total += self.value(mass, no_pose)?;
            if !total.is_finite() {
                return Err(Diagnostic::new(
                    ErrorKind::NotANumber,
                    mass.span,
                    "with this mass the model's total mass overflows (is not a finite number)",
                )
                .with_hint("masses are in kg: check the magnitudes of the model's masses"));
            }
        }
        Ok(total)
    }

    /// Every body and point mass at `pose`: mass, central inertia, world position, angle; then
    /// the rotor of every geared drive with one, as an element of no mass at its first body's
    /// origin turning at θ_first + G·(θ_second − θ_first).
    pub fn mass_elements<T: Scalar>(&self, pose: &[T]) -> Result<Vec<MassElement<T>>, Diagnostic> {
        let frames = self.frames_as(pose)?;
        let mut elements = Vec::with_capacity(frames.len() + self.model.point_masses.len());
        let no_pose: &[f64] = &[];
        for (body, frame) in self.model.bodies.iter().zip(&frames) {
            elements.push(MassElement {
                mass: self.value(&body.mass, no_pose)?,
                inertia: self.value(&body.inertia, no_pose)?,
                position: frame.apply(self.vector(&body.com, pose)?),
                angle: frame.angle,
            });
        }
        for point in &self.model.point_masses {
            let frame = frames[point.body.0];
            elements.push(MassElement {
                mass: self.value(&point.mass, no_pose)?,
                inertia: 0.0,
                position: frame.apply(self.vector(&point.position, pose)?),
                angle: frame.angle,
            });
        }
        let frame_of = |attachment: Attachment| match attachment {
            Attachment::Ground => Frame { origin: [T::constant(0.0); 2], angle: T::constant(0.0) },
            Attachment::Body(id) => frames[id.0],
        };
        for actuator in &self.model.actuators {
            let Some(drive) = &actuator.drive else { continue };
            let Some(inertia) = &drive.rotor_inertia else { continue };
            let [first, second] = actuator.between.map(frame_of);
            let gear_ratio = self.value(&drive.gear_ratio, pose)?;
            elements.push(MassElement {
                mass: 0.0,
                inertia: self.value(inertia, no_pose)?,
                position: first.origin,
                angle: first.angle + gear_ratio * (second.angle - first.angle),
            });
        }
        Ok(elements)
    }

    /// The mass matrix M(pose) = Σ m·JᵀJ + I·jᵀj over the bodies and point masses, with the
    /// Jacobians J of their positions and j of their angles taken exactly (hyper-dual
    /// numbers, one coordinate at a time): no derivation needed.
    pub fn mass_matrix(&self, pose: &[f64]) -> Result<Vec<Vec<f64>>, Diagnostic> {
        let n = pose.len();
        let mut m = vec![vec![0.0; n]; n];
        for ((mass, inertia), jacobian) in self.jacobians(pose)? {
            for (i, a) in jacobian.iter().enumerate() {
                for (j, b) in jacobian.iter().enumerate() {
                    m[i][j] += mass * (a[0] * b[0] + a[1] * b[1]) + inertia * a[2] * b[2];
                }
            }
        }
        Ok(m)
    }

    /// The diagonal of [`Evaluator::mass_matrix`], in time quadratic in the size of the model
    /// rather than cubic: M_kk is zero exactly when coordinate k carries no inertia.
    pub fn mass_matrix_diagonal(&self, pose: &[f64]) -> Result<Vec<f64>, Diagnostic> {
        let mut diagonal = vec![0.0; pose.len()];
        for ((mass, inertia), jacobian) in self.jacobians(pose)? {
            for (entry, a) in diagonal.iter_mut().zip(&jacobian) {
                *entry += mass * (a[0] * a[0] + a[1] * a[1]) + inertia * a[2] * a[2];
            }
        }
        Ok(diagonal)
    }

    /// For every mass element, its (mass, inertia) and its Jacobian:
    /// `jacobian[coordinate] = ∂(x, y, angle)/∂q_coordinate`.
    #[allow(clippy::type_complexity)]
    fn jacobians(&self, pose: &[f64]) -> Result<Vec<((f64, f64), Vec<[f64; 3]>)>, Diagnostic> {
        let n = pose.len();
        let mut elements_jacobians: Vec<((f64, f64), Vec<[f64; 3]>)> = Vec::new();
        for i in 0..n {
            let dual: Vec<HyperDual> = (0..n)
                .map(|k| HyperDual::new(pose[k], if k == i { 1.0 } else { 0.0 }, 0.0))
                .collect();
            let elements = self.mass_elements(&dual)?;
            if i == 0 {
                elements_jacobians =
                    elements.iter().map(|e| ((e.mass, e.inertia), Vec::with_capacity(n))).collect();
            }
            for ((_, jacobian), e) in elements_jacobians.iter_mut().zip(&elements) {
                jacobian.push([e.position[0].e1, e.position[1].e1, e.angle.e1]);
            }
        }
        Ok(elements_jacobians)
    }

    /// Centre of mass of the whole mechanism at `pose`, in the world.
    pub fn center_of_mass(&self, pose: &[f64]) -> Result<[f64; 2], Diagnostic> {
        let elements = self.mass_elements(pose)?;
        let total: f64 = elements.iter().map(|e| e.mass).sum();
        let moment = |axis: usize| elements.iter().map(|e| e.mass * e.position[axis]).sum::<f64>();
        Ok([moment(0) / total, moment(1) / total])
    }

    /// The constraint functions of a phase at `pose`: for each active contact its point's
    /// world position, and for a flat contact also the body's angle; then each loop's gap.
    fn constraints(&self, phase: PhaseId, pose: &[f64]) -> Result<Vec<f64>, Diagnostic> {
        let frames = self.frames(pose)?;
        let mut values = Vec::new();
        for &id in &self.model.phases[phase.0].contacts {
            let contact = &self.model.contacts[id.0];
            values.extend(self.contact_point(&frames, id, pose)?);
            if let ContactKind::Flat { .. } = contact.kind {
                values.push(frames[contact.body.0].angle);
            }
        }
        for gap in self.loop_gaps_in(&frames, pose)? {
            values.extend(gap);
        }
        Ok(values)
    }

    /// Each loop's gap at `pose`, in model order: its second point minus its first, world
    /// axes (zero where the loop closes).
    pub fn loop_gaps(&self, pose: &[f64]) -> Result<Vec<[f64; 2]>, Diagnostic> {
        self.loop_gaps_in(&self.frames(pose)?, pose)
    }

    fn loop_gaps_in(&self, frames: &[Frame], pose: &[f64]) -> Result<Vec<[f64; 2]>, Diagnostic> {
        let world = |on: Attachment, local: &Vector| -> Result<[f64; 2], Diagnostic> {
            let local = self.vector(local, pose)?;
            Ok(match on {
                Attachment::Ground => local,
                Attachment::Body(body) => frames[body.0].apply(local),
            })
        };
        self.model
            .loops
            .iter()
            .map(|closing| {
                let first = world(closing.bodies[0], &closing.at[0])?;
                let second = world(closing.bodies[1], &closing.at[1])?;
                Ok([second[0] - first[0], second[1] - first[1]])
            })
            .collect()
    }

    /// Where every contact's point is at `pose`, in the world, in model order.
    pub fn contact_positions(&self, pose: &[f64]) -> Result<Vec<[f64; 2]>, Diagnostic> {
        let frames = self.frames(pose)?;
        (0..self.model.contacts.len())
            .map(|k| self.contact_point(&frames, crate::model::ContactId(k), pose))
            .collect()
    }

    fn contact_point(
        &self,
        frames: &[Frame],
        contact: crate::model::ContactId,
        pose: &[f64],
    ) -> Result<[f64; 2], Diagnostic> {
        let contact = &self.model.contacts[contact.0];
        Ok(frames[contact.body.0].apply(self.vector(&contact.point, pose)?))
    }

    /// Degrees of freedom a phase leaves at `pose`: coordinates less the rank of the
    /// constraint Jacobian (by central differences), so redundant contacts are not counted
    /// twice. Also returns the number of constraints, to show redundancy.
    pub fn degrees_of_freedom(
        &self,
        phase: PhaseId,
        pose: &[f64],
    ) -> Result<(usize, usize), Diagnostic> {
        const STEP: f64 = 1e-6;
        let count = self.constraints(phase, pose)?.len();
        let mut columns = Vec::with_capacity(pose.len());
        for k in 0..pose.len() {
            let mut plus = pose.to_vec();
            let mut minus = pose.to_vec();
            plus[k] += STEP;
            minus[k] -= STEP;
            let (f_plus, f_minus) =
                (self.constraints(phase, &plus)?, self.constraints(phase, &minus)?);
            columns.push(
                f_plus
                    .iter()
                    .zip(&f_minus)
                    .map(|(a, b)| (a - b) / (2.0 * STEP))
                    .collect::<Vec<f64>>(),
            );
        }
        let rank = numeric_rank(&columns, count);
        Ok((pose.len() - rank, count))
    }
}

/// Rank of a matrix given by columns of length `rows`, by Gaussian elimination with partial
/// pivoting and a tolerance relative to the largest entry.
fn numeric_rank(columns: &[Vec<f64>], rows: usize) -> usize {
    let mut matrix: Vec<Vec<f64>> =
        (0..rows).map(|r| columns.iter().map(|c| c[r]).collect()).collect();
    let largest = matrix.iter().flatten().fold(0.0f64, |m, v| m.max(v.abs()));
    let tolerance = 1e-7 * largest.max(1.0);
    let mut rank = 0;
    for column in 0..columns.len() {
        let Some(pivot) = (rank..rows)
            .max_by(|&a, &b| matrix[a][column].abs().total_cmp(&matrix[b][column].abs()))
        else {
            break;
        };
        if matrix[pivot][column].abs() <= tolerance {
            continue;
        }
        matrix.swap(rank, pivot);
        let (upper, lower) = matrix.split_at_mut(rank + 1);
        let pivot_row = &upper[rank];
        for row in lower {
            let factor = row[column] / pivot_row[column];
            for (entry, pivot_entry) in row.iter_mut().zip(pivot_row).skip(column) {
                *entry -= factor * pivot_entry;
            }
        }
        rank += 1;
    }
    rank
}

#[cfg(test)]
mod tests {
    use super::numeric_rank;

    #[test]
    fn rank_sees_dependent_rows() {
        // Rows (1, 2, 0), (2, 4, 0), (0, 0, 1): rank 2.
        let columns = vec![vec![1.0, 2.0, 0.0], vec![2.0, 4.0, 0.0], vec![0.0, 0.0, 1.0]];
        assert_eq!(numeric_rank(&columns, 3), 2);
        assert_eq!(numeric_rank(&[], 0), 0);
    }
}
