//! Energies, generalized forces and the Lagrange equations of the free (unconstrained)
//! mechanism: M(q)·q̈ + h_v(q, q̇) + h_g(q) = B·u + Q_springs(q, q̇).

use super::kinematics::{BodyMotion, Point2, at, vector, velocity};
use super::lower::ModelSymbols;
use crate::symbolic::Expr;
use model_spec::Diagnostic;
use model_spec::model::{Attachment, Model};

/// T and V.
#[derive(Debug, Clone)]
pub struct Energies {
    pub kinetic: Expr,
    pub potential: Expr,
}

/// T = Σ ½m|v_c|² + ½Iω² (+ ½m|v|² for point masses); V = −Σ m g·r_c.
pub fn energies(
    model: &Model,
    s: &ModelSymbols,
    motions: &[BodyMotion],
) -> Result<Energies, Diagnostic> {
    let half = Expr::rational(1, 2).map_err(|e| at(e, model_spec::Span::default()))?;
    let gravity = vector(s, &model.gravity)?;
    let mut kinetic = Expr::zero();
    let mut potential = Expr::zero();
    let mut add_mass = |kinetic: &mut Expr, mass: &Expr, position: &Point2, speed: &Point2| {
        *kinetic += &half * mass * (&speed[0] * &speed[0] + &speed[1] * &speed[1]);
        potential -= mass * (&gravity[0] * &position[0] + &gravity[1] * &position[1]);
    };
    for (body, motion) in model.bodies.iter().zip(motions) {
        let mass = s.expr(&body.mass)?;
        add_mass(&mut kinetic, &mass, &motion.center_of_mass, &motion.center_of_mass_velocity);
        kinetic +=
            &half * s.expr(&body.inertia)? * (&motion.angular_velocity * &motion.angular_velocity);
    }
    for point in &model.point_masses {
        let position = motions[point.body.0].world(&vector(s, &point.position)?);
        let speed = velocity(&position, s).map_err(|e| at(e, point.span))?;
        add_mass(&mut kinetic, &s.expr(&point.mass)?, &position, &speed);
    }
    Ok(Energies { kinetic, potential })
}

/// The coefficients g with which a torque τ between `pair` enters the generalized forces,
/// Q = g·τ: the power τ·(ω_second − ω_first) on virtual velocities.
pub fn torque_direction(
    pair: &[Attachment; 2],
    s: &ModelSymbols,
    motions: &[BodyMotion],
) -> Vec<Expr> {
    let omega = |a: Attachment| match a {
        Attachment::Ground => Expr::zero(),
        Attachment::Body(id) => motions[id.0].angular_velocity.clone(),
    };
    let relative = omega(pair[1]) - omega(pair[0]);
    s.velocities.iter().map(|&rate| relative.diff(rate)).collect()
}

/// The parts of the free Lagrange equations.
#[derive(Debug, Clone)]
pub struct FreeEquations {
    pub mass_matrix: Vec<Vec<Expr>>,
    /// Terms quadratic in the rates (Coriolis and centrifugal).
    pub velocity_bias: Vec<Expr>,
    /// ∂V/∂q.
    pub gravity_bias: Vec<Expr>,
    /// B, n rows by one column per actuator: how the torques enter the equations.
    pub input_map: Vec<Vec<Expr>>,
}

/// d/dt ∂T/∂q̇ − ∂T/∂q + ∂V/∂q, split into M·q̈ + h_v + h_g.
pub fn free_equations(
    model: &Model,
    s: &ModelSymbols,
    motions: &[BodyMotion],
    energies: &Energies,
) -> Result<FreeEquations, Diagnostic> {
    let n = s.coordinates.len();
    let mut mass_matrix = Vec::with_capacity(n);
    let mut velocity_bias = Vec::with_capacity(n);
    let mut gravity_bias = Vec::with_capacity(n);
    for i in 0..n {
        let momentum = energies.kinetic.diff(s.velocities[i]);
        mass_matrix.push(s.velocities.iter().map(|&rate| momentum.diff(rate)).collect::<Vec<_>>());
        let rate_of_momentum =
            momentum.time_derivative(&s.symbols).map_err(|e| at(e, model.bodies[0].span))?;
        let row = rate_of_momentum - energies.kinetic.diff(s.coordinates[i]);
        velocity_bias.push(row.constant_in(&s.accelerations));
        gravity_bias.push(energies.potential.diff(s.coordinates[i]));
    }
    let columns: Vec<Vec<Expr>> =
        model.actuators.iter().map(|a| torque_direction(&a.between, s, motions)).collect();
    let input_map =
        (0..n).map(|i| columns.iter().map(|column| column[i].clone()).collect()).collect();
    Ok(FreeEquations { mass_matrix, velocity_bias, gravity_bias, input_map })
}
