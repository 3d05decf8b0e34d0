//! Force elements between points of two bodies (a cuff strapping a device to a limb): the
//! force each exerts and how it enters the equations, in every phase beside the springs.
//!
//! A bushing with Δ = p₂ − p₁ (the second point minus the first, world frame) and Δ̇ its rate,
//! resolved along the axes of its frame by the frame's rotation R, exerts
//! F = R·(K·Rᵀ·Δ + D·Rᵀ·Δ̇) on the first body at p₁ and −F on the second at p₂ (K, D
//! diagonal). Its generalized force is the virtual power of the pair,
//! Q_i = F·∂p₁/∂q_i − F·∂p₂/∂q_i = −F·∂Δ/∂q_i, where ∂Δ/∂q_i = ∂Δ̇/∂q̇_i because a point's
//! velocity is linear in the rates. Everything stays in the polynomial core: R holds the
//! frame body's cosine and sine.
//!
//! A spring with ℓ = |Δ| pulls the first body towards the second with k·(ℓ − ℓ₀) + d·ℓ̇
//! (ℓ̇ = Δ·Δ̇/ℓ), F = (k·(ℓ − ℓ₀) + d·ℓ̇)·Δ/ℓ, and the same Q. The square root stays outside the
//! polynomial core: ℓ and 1/ℓ are symbols of their own (`lower::Length`).

use super::kinematics::{BodyMotion, Point2, at, gap, velocity};
use super::lower::ModelSymbols;
use crate::symbolic::Expr;
use exo_model_spec::Diagnostic;
use exo_model_spec::model::{Attachment, ForceKind, Model};

/// One element's force on its first body (world axes) and its generalized force.
#[derive(Debug, Clone)]
pub struct ElementForce {
    pub world: Point2,
    pub generalized: Vec<Expr>,
}

/// Every force element of `model`, in model order.
pub fn element_forces(
    model: &Model,
    s: &ModelSymbols,
    motions: &[BodyMotion],
) -> Result<Vec<ElementForce>, Diagnostic> {
    let mut forces = Vec::with_capacity(model.forces.len());
    for (index, element) in model.forces.iter().enumerate() {
        let gap = gap(s, motions, element.between, &element.at)?;
        let rate = velocity(&gap, s).map_err(|e| at(e, element.span))?;
        let world = match &element.kind {
            ForceKind::Bushing { stiffness, damping, frame } => {
                bushing(s, motions, [stiffness, damping], *frame, &gap, &rate)?
            }
            ForceKind::Spring { stiffness, damping, rest_length } => {
                let length = s.length_of(index).ok_or_else(|| {
                    Diagnostic::new(
                        exo_model_spec::ErrorKind::InvalidValue,
                        element.span,
                        format!("spring `{}` has no length symbol", element.name),
                    )
                })?;
                // With w = 1/ℓ and ℓ̇ = Δ·Δ̇·w, the pull k·(ℓ − ℓ₀) + d·ℓ̇ along Δ·w is
                // (k − k·ℓ₀·w + d·(Δ·Δ̇)·w²)·Δ: only 1/ℓ is read (ℓ·(1/ℓ) never appears).
                let w = Expr::symbol(length.inverse);
                let (k, d, rest) = (s.expr(stiffness)?, s.expr(damping)?, s.expr(rest_length)?);
                let dot = &(&gap[0] * &rate[0]) + &(&gap[1] * &rate[1]);
                let per_length = &(&k - &(&(&k * &rest) * &w)) + &(&(&d * &dot) * &(&w * &w));
                [&per_length * &gap[0], &per_length * &gap[1]]
            }
        };
        let generalized = s
            .velocities
            .iter()
            .map(|&v| -(&(&world[0] * &rate[0].diff(v)) + &(&world[1] * &rate[1].diff(v))))
            .collect();
        forces.push(ElementForce { world, generalized });
    }
    Ok(forces)
}

/// A bushing's force on its first body, world axes: Rᵀ·v along the frame's axes, then
/// K·Rᵀ·Δ + D·Rᵀ·Δ̇ there, then back to the world by R.
fn bushing(
    s: &ModelSymbols,
    motions: &[BodyMotion],
    [stiffness, damping]: [&[exo_model_spec::expr::Expr; 2]; 2],
    frame: Attachment,
    gap: &Point2,
    rate: &Point2,
) -> Result<Point2, Diagnostic> {
    let (cos, sin) = match frame {
        Attachment::Ground => (Expr::one(), Expr::zero()),
        Attachment::Body(id) => (motions[id.0].cos.clone(), motions[id.0].sin.clone()),
    };
    let along = |v: &Point2| [&(&cos * &v[0]) + &(&sin * &v[1]), &(&cos * &v[1]) - &(&sin * &v[0])];
    let (gap_local, rate_local) = (along(gap), along(rate));
    let mut local: Vec<Expr> = Vec::with_capacity(2);
    for axis in 0..2 {
        let k = s.expr(&stiffness[axis])?;
        let d = s.expr(&damping[axis])?;
        local.push(&(&k * &gap_local[axis]) + &(&d * &rate_local[axis]));
    }
    Ok([&(&cos * &local[0]) - &(&sin * &local[1]), &(&sin * &local[0]) + &(&cos * &local[1])])
}
