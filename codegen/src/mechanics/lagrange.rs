//! Energies, generalized forces and the Lagrange equations of the free (unconstrained)
//! mechanism: M(q)·q̈ + h_v(q, q̇) + h_g(q) = B·u + Q_springs(q, q̇).

use super::kinematics::{BodyMotion, Point2, at, vector, velocity};
use super::lower::ModelSymbols;
use crate::symbolic::{Expr, SymbolicError};
use exo_model_spec::Diagnostic;
use exo_model_spec::model::{Attachment, Model};
use rayon::prelude::*;

/// T and V.
#[derive(Debug, Clone)]
pub struct Energies {
    pub kinetic: Expr,
    pub potential: Expr,
}

/// T = Σ ½m|v_c|² + ½Iω² (+ ½m|v|² for point masses, + ½I_r·ω_r² for the rotors of geared
/// drives, ω_r = ω_first + G·(ω_second − ω_first)); V = −Σ m g·r_c.
///
/// Each mass's share is computed on its own (in parallel) and the shares are added in model
/// order; exact arithmetic makes the sum independent of the order anyway. Body angles are
/// affine in the coordinates, so a rotor's rate is a constant combination of the rates: its
/// share is a constant block of M and adds nothing to h.
pub fn energies(
    model: &Model,
    s: &ModelSymbols,
    motions: &[BodyMotion],
) -> Result<Energies, Diagnostic> {
    let half = Expr::rational(1, 2).map_err(|e| at(e, exo_model_spec::Span::default()))?;
    let gravity = vector(s, &model.gravity)?;
    let share = |mass: &Expr, position: &Point2, speed: &Point2| Energies {
        kinetic: &half * mass * (&speed[0] * &speed[0] + &speed[1] * &speed[1]),
        potential: -(mass * (&gravity[0] * &position[0] + &gravity[1] * &position[1])),
    };
    let bodies: Vec<Energies> = model
        .bodies
        .par_iter()
        .zip(motions)
        .map(|(body, motion)| {
            let mass = s.expr(&body.mass)?;
            let mut energies =
                share(&mass, &motion.center_of_mass, &motion.center_of_mass_velocity);
            energies.kinetic += &half
                * s.expr(&body.inertia)?
                * (&motion.angular_velocity * &motion.angular_velocity);
            Ok(energies)
        })
        .collect::<Result<_, Diagnostic>>()?;
    let points: Vec<Energies> = model
        .point_masses
        .par_iter()
        .map(|point| {
            let position = motions[point.body.0].world(&vector(s, &point.position)?);
            let speed = velocity(&position, s).map_err(|e| at(e, point.span))?;
            Ok(share(&s.expr(&point.mass)?, &position, &speed))
        })
        .collect::<Result<_, Diagnostic>>()?;
    let mut total = Energies { kinetic: Expr::zero(), potential: Expr::zero() };
    for part in bodies.iter().chain(&points) {
        total.kinetic += &part.kinetic;
        total.potential += &part.potential;
    }
    for (inertia, rate) in rotors(model, s, motions)? {
        total.kinetic += &half * inertia * (&rate * &rate);
    }
    Ok(total)
}

/// The inertia I_r and angular rate ω_r = ω_first + G·(ω_second − ω_first) of the rotor of
/// each geared drive that has one, in the order of the actuators.
pub(crate) fn rotors(
    model: &Model,
    s: &ModelSymbols,
    motions: &[BodyMotion],
) -> Result<Vec<(Expr, Expr)>, Diagnostic> {
    let mut rotors = Vec::new();
    for actuator in &model.actuators {
        let Some(drive) = &actuator.drive else { continue };
        let Some(inertia) = &drive.rotor_inertia else { continue };
        let [first, second] = actuator.between.map(|a| angular_velocity_of(a, motions));
        let rate = &first + &(s.expr(&drive.gear_ratio)? * (&second - &first));
        rotors.push((s.expr(inertia)?, rate));
    }
    Ok(rotors)
}

/// The angular velocity of a body, or zero for the ground.
fn angular_velocity_of(attachment: Attachment, motions: &[BodyMotion]) -> Expr {
    match attachment {
        Attachment::Ground => Expr::zero(),
        Attachment::Body(id) => motions[id.0].angular_velocity.clone(),
    }
}

/// The coefficients g with which a torque τ between `pair` enters the generalized forces,
/// Q = g·τ: the power τ·(ω_second − ω_first) on virtual velocities.
pub fn torque_direction(
    pair: &[Attachment; 2],
    s: &ModelSymbols,
    motions: &[BodyMotion],
) -> Vec<Expr> {
    let relative = angular_velocity_of(pair[1], motions) - angular_velocity_of(pair[0], motions);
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

impl FreeEquations {
    /// h = h_v + h_g.
    pub fn bias(&self) -> Vec<Expr> {
        total_bias(&self.velocity_bias, &self.gravity_bias)
    }
}

impl LagrangeRows {
    /// h = h_v + h_g.
    pub fn bias(&self) -> Vec<Expr> {
        total_bias(&self.velocity_bias, &self.gravity_bias)
    }
}

/// h = h_v + h_g, entry by entry.
pub(crate) fn total_bias(velocity_bias: &[Expr], gravity_bias: &[Expr]) -> Vec<Expr> {
    velocity_bias.iter().zip(gravity_bias).map(|(v, g)| v + g).collect()
}

/// d/dt ∂T/∂q̇ − ∂T/∂q + ∂V/∂q, split into M·q̈ + h_v + h_g.
pub fn free_equations(
    model: &Model,
    s: &ModelSymbols,
    motions: &[BodyMotion],
    energies: &Energies,
) -> Result<FreeEquations, Diagnostic> {
    let rows = lagrange_rows(s, energies).map_err(|e| at(e, model.bodies[0].span))?;
    Ok(FreeEquations {
        mass_matrix: rows.mass_matrix,
        velocity_bias: rows.velocity_bias,
        gravity_bias: rows.gravity_bias,
        input_map: input_map(model, s, motions),
    })
}

/// B(q): column k is how actuator k's torque enters the equations (its direction in the
/// coordinates). It needs no energies, so every form of the equations has it at once.
pub fn input_map(model: &Model, s: &ModelSymbols, motions: &[BodyMotion]) -> Vec<Vec<Expr>> {
    let columns: Vec<Vec<Expr>> =
        model.actuators.iter().map(|a| torque_direction(&a.between, s, motions)).collect();
    (0..s.coordinates.len())
        .map(|i| columns.iter().map(|column| column[i].clone()).collect())
        .collect()
}

/// The left-hand side of the Lagrange equations in the coordinates of `s`:
/// M·q̈ + h_v + h_g = d/dt ∂T/∂q̇ − ∂T/∂q + ∂V/∂q.
#[derive(Debug, Clone)]
pub struct LagrangeRows {
    pub mass_matrix: Vec<Vec<Expr>>,
    pub velocity_bias: Vec<Expr>,
    pub gravity_bias: Vec<Expr>,
}

/// [`LagrangeRows`] of the energies in the coordinates, rates and accelerations of `s`.
pub fn lagrange_rows(s: &ModelSymbols, energies: &Energies) -> Result<LagrangeRows, SymbolicError> {
    let n = s.coordinates.len();
    // One row per coordinate, each on its own (in parallel), collected in coordinate order.
    let rows: Vec<(Vec<Expr>, Expr, Expr)> = (0..n)
        .into_par_iter()
        .map(|i| {
            let momentum = energies.kinetic.diff(s.velocities[i]);
            let masses: Vec<Expr> = s.velocities.iter().map(|&rate| momentum.diff(rate)).collect();
            let rate_of_momentum = momentum.time_derivative(&s.symbols)?;
            // The q̈ terms of d/dt ∂T/∂q̇ are M·q̈; what is left, less ∂T/∂q, is h_v.
            let velocity_bias = rate_of_momentum.constant_in(&s.accelerations)
                - energies.kinetic.diff(s.coordinates[i]);
            Ok((masses, velocity_bias, energies.potential.diff(s.coordinates[i])))
        })
        .collect::<Result<_, SymbolicError>>()?;
    let mut equations = LagrangeRows {
        mass_matrix: Vec::with_capacity(n),
        velocity_bias: Vec::with_capacity(n),
        gravity_bias: Vec::with_capacity(n),
    };
    for (masses, velocity, gravity) in rows {
        equations.mass_matrix.push(masses);
        equations.velocity_bias.push(velocity);
        equations.gravity_bias.push(gravity);
    }
    Ok(equations)
}
