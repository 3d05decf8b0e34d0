//! Positions and velocities of every body frame, centre of mass and named point, and the
//! angular velocity of every body, as exact expressions of the coordinates.

use super::lower::ModelSymbols;
use crate::symbolic::{Expr, LinearForm, SymbolicError};
use exo_model_spec::Diagnostic;
use exo_model_spec::model::{Attachment, Model, Vector};

/// A point in the plane as two expressions.
pub type Point2 = [Expr; 2];

/// Where one body is and how it moves.
#[derive(Debug, Clone)]
pub struct BodyMotion {
    /// Absolute angle of the body's x axis.
    pub angle: LinearForm,
    /// Its cosine and sine, the columns of the body's rotation.
    pub cos: Expr,
    pub sin: Expr,
    /// The body frame's origin (the joint to its parent), in the world.
    pub origin: Point2,
    pub center_of_mass: Point2,
    pub center_of_mass_velocity: Point2,
    pub angular_velocity: Expr,
}

impl BodyMotion {
    /// World position of a point given in the body frame.
    pub fn world(&self, local: &Point2) -> Point2 {
        [
            &self.origin[0] + &(&self.cos * &local[0]) - &self.sin * &local[1],
            &self.origin[1] + &(&self.sin * &local[0]) + &self.cos * &local[1],
        ]
    }
}

/// Every body's motion, in body order.
pub fn body_motions(model: &Model, s: &ModelSymbols) -> Result<Vec<BodyMotion>, Diagnostic> {
    let mut motions: Vec<BodyMotion> = Vec::with_capacity(model.bodies.len());
    for body in &model.bodies {
        let angle = s.angle(&body.angle)?;
        let joint = vector(s, &body.joint)?;
        let origin = match body.parent {
            Attachment::Ground => joint,
            Attachment::Body(parent) => motions[parent.0].world(&joint),
        };
        let mut motion = BodyMotion {
            cos: Expr::cos_of(&angle),
            sin: Expr::sin_of(&angle),
            angular_velocity: angular_velocity(&angle, s),
            angle,
            origin,
            center_of_mass: [Expr::zero(), Expr::zero()],
            center_of_mass_velocity: [Expr::zero(), Expr::zero()],
        };
        motion.center_of_mass = motion.world(&vector(s, &body.com)?);
        motion.center_of_mass_velocity =
            velocity(&motion.center_of_mass, s).map_err(|e| at(e, body.span))?;
        motions.push(motion);
    }
    Ok(motions)
}

/// The world position of every point mass, in the model's order.
pub fn point_positions(
    model: &Model,
    s: &ModelSymbols,
    motions: &[BodyMotion],
) -> Result<Vec<Point2>, Diagnostic> {
    model
        .point_masses
        .iter()
        .map(|point| Ok(motions[point.body.0].world(&vector(s, &point.position)?)))
        .collect()
}

/// The gap between a point of one body and a point of another (a force element's, a
/// loop's): the second point minus the first, world axes; each point in its body's frame,
/// the world's for the ground.
pub fn gap(
    s: &ModelSymbols,
    motions: &[BodyMotion],
    bodies: [Attachment; 2],
    points: &[Vector; 2],
) -> Result<Point2, Diagnostic> {
    let place = |attachment: Attachment, local: &Vector| -> Result<Point2, Diagnostic> {
        let local = vector(s, local)?;
        Ok(match attachment {
            Attachment::Ground => local,
            Attachment::Body(id) => motions[id.0].world(&local),
        })
    };
    let (first, second) = (place(bodies[0], &points[0])?, place(bodies[1], &points[1])?);
    Ok(difference(&second, &first))
}

/// `a − b`, component by component.
pub fn difference(a: &Point2, b: &Point2) -> Point2 {
    [&a[0] - &b[0], &a[1] - &b[1]]
}

/// A model 2-vector lowered to expressions.
pub fn vector(s: &ModelSymbols, v: &Vector) -> Result<Point2, Diagnostic> {
    Ok([s.expr(&v[0])?, s.expr(&v[1])?])
}

/// d/dt of a position.
pub fn velocity(position: &Point2, s: &ModelSymbols) -> Result<Point2, SymbolicError> {
    Ok([position[0].time_derivative(&s.symbols)?, position[1].time_derivative(&s.symbols)?])
}

/// d/dt of an angle: its coordinates' rates with the same coefficients (parameters are constant).
pub fn angular_velocity(angle: &LinearForm, s: &ModelSymbols) -> Expr {
    s.coordinates
        .iter()
        .zip(&s.velocities)
        .map(|(&q, &rate)| Expr::constant(angle.coefficient_of(q)) * Expr::symbol(rate))
        .sum()
}

pub fn at(error: SymbolicError, span: exo_model_spec::Span) -> Diagnostic {
    Diagnostic::new(exo_model_spec::ErrorKind::UnsupportedExpression, span, error.to_string())
}
