//! The bias h(q, q̇) = h_v + h_g as a Newton–Euler sweep over the body tree, for the
//! generated code.
//!
//! The Lagrange form of h has a term for every pair of bodies. Regrouped along the tree,
//! h = Σ m·Jᵀ(J̇·q̇ − g) costs O(n) (the recursive Newton–Euler algorithm):
//!
//! - forward, in body order: the acceleration each body's origin has when q̈ = 0 (its
//!   parent's plus that of the joint vector between them), and the force m·(a − g) of each
//!   mass, its body's origin acceleration plus that of its offset from the origin;
//! - backward: the force each joint carries, its body's masses' plus its children's joints';
//! - h_k = Σ over segments of (∂segment/∂q_k)·(the force it carries), where a body's joint
//!   vector carries its joint's force, and a centre-of-mass or point-mass offset its own
//!   mass's force.
//!
//! Body angles are affine in q, so ω̇ = const·q̈ belongs to M and the inertias add no term.
//! The intermediate values are [`Sweep::steps`]: new symbols, each defined by an expression
//! of the coordinates, rates and earlier steps, which the emitter writes as `let`s.

use super::kinematics::{BodyMotion, Point2, at, difference, vector, velocity};
use super::lower::ModelSymbols;
use super::steps::Steps;
use crate::symbolic::{Expr, SymbolId, SymbolicError};
use exo_model_spec::model::{Attachment, Model};
use exo_model_spec::{Diagnostic, Span};

/// The bias as a sequence of named intermediate values and the outputs that read them.
#[derive(Debug, Clone)]
pub struct Sweep {
    /// The coordinates' symbols, plus one input symbol per step.
    pub symbols: ModelSymbols,
    /// `(symbol, value)` in evaluation order.
    pub steps: Vec<(SymbolId, Expr)>,
    /// h_v + h_g, one entry per coordinate.
    pub bias: Vec<Expr>,
}

/// The sweep of a model whose bodies move as `motions` and whose point masses are at
/// `point_positions` (world positions, in the order of the model's point masses), both in
/// the coordinates of `s`.
pub fn sweep(
    model: &Model,
    s: &ModelSymbols,
    motions: &[BodyMotion],
    point_positions: &[Point2],
) -> Result<Sweep, Diagnostic> {
    let gravity = vector(s, &model.gravity)?;
    let mut builder = Steps::new(s.clone());
    // Segments and the force each carries, as symbols of steps.
    let mut segments: Vec<(Point2, Point2)> = Vec::new();
    let mut origin_accelerations: Vec<Point2> = Vec::with_capacity(motions.len());
    let mut own_forces: Vec<Point2> = Vec::with_capacity(motions.len());
    for (body, motion) in model.bodies.iter().zip(motions) {
        let on = |error| at(error, body.span);
        let (joint, parent_acceleration) = match body.parent {
            Attachment::Ground => (motion.origin.clone(), [Expr::zero(), Expr::zero()]),
            Attachment::Body(parent) => (
                difference(&motion.origin, &motions[parent.0].origin),
                origin_accelerations[parent.0].clone(),
            ),
        };
        let joint_acceleration = bias_acceleration(&joint, s).map_err(on)?;
        let origin_acceleration = builder.point(
            &format!("a_{}", body.name),
            [
                &parent_acceleration[0] + &joint_acceleration[0],
                &parent_acceleration[1] + &joint_acceleration[1],
            ],
            body.span,
        )?;
        let offset = difference(&motion.center_of_mass, &motion.origin);
        let force = mass_force(
            &mut builder,
            &format!("f_{}", body.name),
            &s.expr(&body.mass)?,
            &origin_acceleration,
            &offset,
            &gravity,
            body.span,
        )?;
        own_forces.push(force.clone());
        segments.push((offset, force));
        segments.push((joint, [Expr::zero(), Expr::zero()]));
        origin_accelerations.push(origin_acceleration);
    }
    for (point, position) in model.point_masses.iter().zip(point_positions) {
        let body = point.body.0;
        let offset = difference(position, &motions[body].origin);
        let force = mass_force(
            &mut builder,
            &format!("f_{}", point.name),
            &s.expr(&point.mass)?,
            &origin_accelerations[body],
            &offset,
            &gravity,
            point.span,
        )?;
        own_forces[body] = [&own_forces[body][0] + &force[0], &own_forces[body][1] + &force[1]];
        segments.push((offset, force));
    }
    // Backward: each joint carries its body's forces and its children's joints' (children
    // come after their parents in body order).
    let mut totals = own_forces;
    for (index, body) in model.bodies.iter().enumerate().rev() {
        let carried =
            builder.point(&format!("joint_{}", body.name), totals[index].clone(), body.span)?;
        if let Attachment::Body(parent) = body.parent {
            totals[parent.0] =
                [&totals[parent.0][0] + &carried[0], &totals[parent.0][1] + &carried[1]];
        }
        // The joint segment of body `index` is the second one pushed for it.
        segments[2 * index + 1].1 = carried;
    }
    let bias: Vec<Expr> = s
        .coordinates
        .iter()
        .map(|&q| {
            segments
                .iter()
                .map(|(segment, force)| {
                    segment[0].diff(q) * &force[0] + segment[1].diff(q) * &force[1]
                })
                .sum()
        })
        .collect();
    let (symbols, steps) = builder.live(&bias.iter().collect::<Vec<_>>());
    Ok(Sweep { symbols, steps, bias })
}

/// m·(a_origin + a_offset − g) as a step: the force of a mass at `offset` from a body
/// origin whose acceleration (with q̈ = 0) is `origin_acceleration`.
fn mass_force(
    builder: &mut Steps,
    name: &str,
    mass: &Expr,
    origin_acceleration: &Point2,
    offset: &Point2,
    gravity: &Point2,
    span: Span,
) -> Result<Point2, Diagnostic> {
    let offset_acceleration =
        bias_acceleration(offset, &builder.symbols).map_err(|e| at(e, span))?;
    let component = |axis: usize| {
        mass * (&origin_acceleration[axis] + &offset_acceleration[axis] - &gravity[axis])
    };
    builder.point(name, [component(0), component(1)], span)
}

/// J̇·q̇ of a position: its second time derivative with the accelerations set to zero.
fn bias_acceleration(position: &Point2, s: &ModelSymbols) -> Result<Point2, SymbolicError> {
    let rate = velocity(position, s)?;
    let second = velocity(&rate, s)?;
    Ok([second[0].constant_in(&s.accelerations), second[1].constant_in(&s.accelerations)])
}

#[cfg(test)]
mod tests {
    use crate::mechanics::{Derivation, derive};
    use crate::symbolic::Expr;
    use exo_model_spec::chain::{AngleStyle, chain_model};

    fn derivation(text: &str) -> Derivation {
        let model = exo_model_spec::load_str(text, "model.yaml").expect("the model loads");
        derive(&model).expect("the model derives")
    }

    /// The steps substituted back into the outputs give `lagrange` (h_v + h_g), exactly.
    fn assert_sweep_is(sweep: &super::Sweep, lagrange: Vec<Expr>) {
        assert!(!sweep.steps.is_empty());
        for (i, (output, expected)) in sweep.bias.iter().zip(lagrange).enumerate() {
            let mut expanded = output.clone();
            for (symbol, value) in sweep.steps.iter().rev() {
                expanded = expanded.substitute(*symbol, value, &sweep.symbols.symbols).unwrap();
            }
            assert!((expanded - expected).is_zero(), "h[{i}]");
        }
    }

    fn assert_sweep_is_the_lagrange_bias(text: &str) {
        let derivation = derivation(text);
        let form = derivation.in_coordinates().expect("in coordinates");
        assert_sweep_is(&form.sweep, form.free.bias());
    }

    #[test]
    fn sweep_of_an_absolute_angle_chain_is_the_lagrange_bias() {
        assert_sweep_is_the_lagrange_bias(&chain_model(4, AngleStyle::Absolute));
    }

    #[test]
    fn sweep_of_paper_b_with_its_point_load_is_the_lagrange_bias() {
        assert_sweep_is_the_lagrange_bias(include_str!(
            "../../../model-spec/models/lavrovsky2014_biped.yaml"
        ));
    }

    #[test]
    fn sweep_of_paper_a_is_the_lagrange_bias() {
        assert_sweep_is_the_lagrange_bias(include_str!(
            "../../../model-spec/models/garcia2023_exoskeleton.yaml"
        ));
    }

    #[test]
    fn sweep_in_absolute_angles_is_the_lagrange_bias_in_absolute_angles() {
        let derivation =
            derivation(include_str!("../../../model-spec/models/knee_ankle_orthosis.yaml"));
        let absolute = derivation.absolute.expect("the orthosis has relative angles");
        assert_sweep_is(&absolute.sweep, absolute.equations.bias());
    }
}
