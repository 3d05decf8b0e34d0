//! Variational equations of a tracked simulation: how the state at the end of a run of
//! [`simulate`] moves with the run's initial state, the model's given parameters and the
//! parameters of the desired motion, integrated beside the run itself.
//!
//! Along the run the state y = (q, q̇) obeys ẏ = (q̇, q̈(t, q, q̇, p)): the tracked coordinates'
//! accelerations are commanded by the error dynamics, the others solved from the phase's
//! system with the tracked columns known. A direction θ (a parameter, a change of the start,
//! a parameter of the desired motion) has the sensitivity S = ∂y/∂θ, which obeys
//! Ṡ = (S_q̇, ∂q̈/∂θ) from S(t₀) = ∂y(t₀)/∂θ, where
//! - for a tracked coordinate k, ∂q̈_k/∂θ = ∂q̈*_k/∂θ + (λ₁ + λ₂)(S_q̇,k − ∂q̇*_k/∂θ) −
//!   λ₁λ₂(S_q,k − ∂q*_k/∂θ);
//! - for the others, the response's exact derivatives ([`response_derivatives`]) by q and q̇
//!   (times S), by the tracked accelerations (times the ∂q̈_k/∂θ just found) and by the
//!   parameter θ changes, if it is one.
//!
//! With fixed steps the sensitivities are integrated by the same Runge–Kutta stages as the
//! state, so they are the exact derivatives of the computed end state; with adaptive steps
//! they ride on the steps the state's own error chooses ([`dormand_prince_controlled_by`]),
//! so that the state is exactly that of [`simulate`] with the same tolerances.
//!
//! Derived for a controller without reaction relations whose constraints hold their points
//! still (a single support); others are refused.

#[cfg(doc)]
use crate::control::simulate;
use crate::control::{
    ControlError, DesiredMotion, SimulationError, Stepping, TrackingController, integration_failure,
};
use crate::derivatives::response_derivatives;
use crate::integrate::{dormand_prince_controlled_by, rk4};

/// The derivatives of the desired motion along the directions: writes ∂(q*, q̇*, q̈*)/∂θ of
/// every tracked coordinate at t (in the controller's order), direction after direction.
pub type DesiredDerivatives<'a, E> = dyn FnMut(f64, &mut [[f64; 3]]) -> Result<(), E> + 'a;

/// What the variations are taken along, one direction θ each.
pub struct Directions<'a, E> {
    /// ∂(q, q̇)(t₀)/∂θ: 2n entries per direction (q's then q̇'s), direction after direction.
    pub initial: Vec<f64>,
    /// The given parameter each direction changes (its place among the given parameters), or
    /// `None` where it changes only the start or the desired motion.
    pub parameters: Vec<Option<usize>>,
    pub desired: &'a mut DesiredDerivatives<'a, E>,
}

/// The end of a run and its sensitivities.
#[derive(Debug, Clone, PartialEq)]
pub struct Variations {
    pub q: Vec<f64>,
    pub qd: Vec<f64>,
    /// ∂(q, q̇)(t_end)/∂θ: 2n entries per direction, direction after direction.
    pub sensitivities: Vec<f64>,
}

impl Variations {
    /// ∂(q, q̇)(t_end)/∂θ_j: q's then q̇'s.
    pub fn direction(&self, j: usize) -> &[f64] {
        let width = 2 * self.q.len();
        &self.sensitivities[j * width..(j + 1) * width]
    }
}

/// Simulates as [`simulate`] does (without observing the steps) and integrates the
/// sensitivities along `directions` beside the state.
pub fn simulate_with_variations<E>(
    controller: &mut TrackingController<'_>,
    desired: &mut DesiredMotion<'_, E>,
    [t0, t_end]: [f64; 2],
    [q0, qd0]: [&[f64]; 2],
    stepping: Stepping,
    directions: Directions<'_, E>,
) -> Result<Variations, SimulationError<E>> {
    let n = q0.len();
    let model = controller.model();
    let phase = controller.phase();
    let count = directions.parameters.len();
    let given = model.info().given_parameters();
    if controller.relations() > 0 {
        return Err(ControlError::VariationsNeedFixedConstraints.into());
    }
    if directions.initial.len() != 2 * n * count {
        let found = directions.initial.len();
        let what = "initial sensitivities";
        return Err(ControlError::GoalsShape { what, expected: 2 * n * count, found }.into());
    }
    if let Some(place) = directions.parameters.iter().flatten().find(|&&p| p >= given) {
        return Err(ControlError::DirectionParameter { place: *place, given }.into());
    }
    let tracked: Vec<(usize, [f64; 2])> =
        controller.tracked().iter().map(|t| (t.coordinate.index(), t.roots)).collect();
    let inputs: Vec<usize> = tracked.iter().map(|&(coordinate, _)| coordinate).collect();
    let mut goals = controller.goals();
    let mut desired_derivatives = vec![[0.0; 3]; count * tracked.len()];
    let mut commanded = vec![0.0; tracked.len()];
    let mut tracked_derivatives = vec![0.0; tracked.len()];
    let Directions { initial, parameters, desired: desired_along } = directions;
    let mut rhs = |t: f64, y: &[f64], dy: &mut [f64]| -> Result<(), SimulationError<E>> {
        let (state, sensitivities) = y.split_at(2 * n);
        let (q, qd) = state.split_at(n);
        desired(t, q, qd, &mut goals).map_err(|cause| SimulationError::Desired { t, cause })?;
        let moving = goals.constraint_accelerations.iter().chain(&goals.constraint_gradients);
        if moving.into_iter().any(|&value| value != 0.0) {
            return Err(ControlError::VariationsNeedFixedConstraints.into());
        }
        let loads = controller.solve(t, q, qd, &goals)?;
        dy[..n].copy_from_slice(qd);
        dy[n..2 * n].copy_from_slice(&loads.accelerations);
        for (value, &coordinate) in commanded.iter_mut().zip(&inputs) {
            *value = loads.accelerations[coordinate];
        }
        let response = response_derivatives(model, phase, [q, qd], &inputs, &commanded)
            .map_err(|cause| ControlError::Derivative { t, cause })?;
        desired_along(t, &mut desired_derivatives)
            .map_err(|cause| SimulationError::Desired { t, cause })?;
        let columns = response.columns;
        let first_parameter = 2 * n + inputs.len();
        let outputs = dy[2 * n..].chunks_exact_mut(2 * n);
        for (j, (s, out)) in sensitivities.chunks_exact(2 * n).zip(outputs).enumerate() {
            let (s_q, s_qd) = s.split_at(n);
            let (out_q, out_qd) = out.split_at_mut(n);
            out_q.copy_from_slice(s_qd);
            let along = &desired_derivatives[j * tracked.len()..(j + 1) * tracked.len()];
            for (c, (&(k, [l1, l2]), [target, rate, acceleration])) in
                tracked.iter().zip(along).enumerate()
            {
                let value =
                    acceleration + (l1 + l2) * (s_qd[k] - rate) - l1 * l2 * (s_q[k] - target);
                tracked_derivatives[c] = value;
                out_qd[k] = value;
            }
            // The untracked accelerations; the torques and reactions are not part of the state.
            for (row, &column) in response.unknowns.iter().enumerate().filter(|(_, c)| **c < n) {
                let d = &response.derivatives[row * columns..(row + 1) * columns];
                let dot = |a: &[f64], b: &[f64]| a.iter().zip(b).map(|(x, y)| x * y).sum::<f64>();
                let mut value = dot(&d[..n], s_q)
                    + dot(&d[n..2 * n], s_qd)
                    + dot(&d[2 * n..first_parameter], &tracked_derivatives);
                if let Some(p) = parameters[j] {
                    value += d[first_parameter + p];
                }
                out_qd[column] = value;
            }
        }
        Ok(())
    };
    let mut y0 = q0.to_vec();
    y0.extend_from_slice(qd0);
    y0.extend_from_slice(&initial);
    let end = match stepping {
        Stepping::Fixed { step } => {
            let steps = ((t_end - t0) / step).floor().max(0.0) as usize;
            rk4(&mut rhs, t0, &y0, step, steps, |_, _| {})
        }
        Stepping::Adaptive(tolerances) => {
            dormand_prince_controlled_by(&mut rhs, t0, t_end, &y0, 2 * n, tolerances, |_, _| {})
        }
    }
    .map_err(integration_failure)?;
    let (state, sensitivities) = end.split_at(2 * n);
    Ok(Variations {
        q: state[..n].to_vec(),
        qd: state[n..].to_vec(),
        sensitivities: sensitivities.to_vec(),
    })
}
