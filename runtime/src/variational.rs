//! Variational equations of a tracked simulation: how the state at the end of a run of
//! [`simulate`] moves with the run's initial state, the model's given parameters and the
//! parameters of the goals (the desired motion, the reaction relations, the constraints'
//! moving targets), integrated beside the run itself.
//!
//! Along the run the state y = (q, q̇) obeys ẏ = (q̇, q̈(t, q, q̇, p)), q̈ part of the solution
//! z = (q̈, u, λ) of the controller's square system G(z; y, θ) = 0:
//! - the phase's dynamics, M·q̈ + h − B·u − Jᵀ·λ − Q_springs = 0 (n rows);
//! - its constraints with their moving targets g, (J − ∇g)·q̈ + J̇·q̇ − c = 0 (m rows);
//! - the tracked coordinates, q̈_k = q̈*_k + (λ₁ + λ₂)(q̇_k − q̇*_k) − λ₁λ₂(q_k − q*_k);
//! - the reaction relations, W·λ = 0.
//!
//! A direction θ (a parameter, a change of the start, a parameter of the goals) has the
//! sensitivity S = ∂y/∂θ, which obeys Ṡ = (S_q̇, ∂q̈/∂θ) from S(t₀) = ∂y(t₀)/∂θ. The implicit
//! function theorem gives ∂z/∂θ from G_z·∂z/∂θ = −dG/dθ at fixed z, where dG/dθ is G's
//! derivative by the state along S and by θ itself: the model's parts exactly, from the
//! phase's generated derivatives, and the goals' parts from their derivatives along the
//! direction (q*, ∇g, c and W moved by S and by θ), which the caller gives
//! ([`GoalDerivatives`]).
//!
//! With fixed steps the sensitivities are integrated by the same Runge–Kutta stages as the
//! state, so they are the exact derivatives of the computed end state. With adaptive steps
//! ([`StepControl`]) they either ride on the steps the state's own error chooses
//! ([`dormand_prince_controlled_by`]), so that the state is exactly that of [`simulate`] with
//! the same tolerances, or their error chooses the steps too. The second is for goals whose
//! derivatives are less smooth than the state's motion: paper B's heel-off lifts the rear
//! ankle by a law whose second derivative has a kink, which the state hardly feels and its
//! sensitivities do, as a jump in their right-hand side.

#[cfg(doc)]
use crate::control::simulate;
use crate::control::solve_many_in_place;
use crate::control::{
    ControlError, DesiredMotion, Goals, SimulationError, Stepping, TrackingController,
    integration_failure,
};
use crate::derivatives::{DerivativeError, Pieces};
use crate::integrate::{dormand_prince_controlled_by, rk4};

/// The goals' derivatives along the directions: at t and the state (q, q̇), with the
/// directions' sensitivities S = (S_q, S_q̇) (2n entries per direction, direction after
/// direction), writes each direction's dG/dθ = ∂G/∂(q, q̇)·S + ∂G/∂θ into its own [`Goals`]
/// (the motion's ∂(q*, q̇*, q̈*), the relations' weights', the constraint accelerations' and
/// gradients'). The buffers come zeroed only once; every entry is the writer's.
pub type GoalDerivatives<'a, E> =
    dyn FnMut(f64, [&[f64]; 2], &[f64], &mut [Goals]) -> Result<(), E> + 'a;

/// What the variations are taken along, one direction θ each.
pub struct Directions<'a, E> {
    /// ∂(q, q̇)(t₀)/∂θ: 2n entries per direction (q's then q̇'s), direction after direction.
    pub initial: Vec<f64>,
    /// The given parameter each direction changes (its place among the given parameters), or
    /// `None` where it changes only the start or the goals.
    pub parameters: Vec<Option<usize>>,
    pub goals: &'a mut GoalDerivatives<'a, E>,
    /// Whose error chooses adaptive steps.
    pub step_control: StepControl,
}

/// Whose error chooses the steps of an adaptive integration with variations.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum StepControl {
    /// The state's alone: the state is exactly that of [`simulate`].
    State,
    /// The state's and the sensitivities'.
    StateAndSensitivities,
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
    let mut goals = controller.goals();
    let mut goal_derivatives = vec![controller.goals(); count];
    let Directions { initial, parameters, goals: goals_along, step_control } = directions;
    // The residual's columns the directions need: the state's, then each parameter's once.
    let mut columns: Vec<usize> = (0..2 * n).collect();
    let parameter_columns: Vec<Option<usize>> = parameters
        .iter()
        .map(|p| {
            p.map(|p| {
                let column = 3 * n + p;
                columns.iter().position(|&c| c == column).unwrap_or_else(|| {
                    columns.push(column);
                    columns.len() - 1
                })
            })
        })
        .collect();
    let mut b = Vec::new();
    let mut rhs = |t: f64, y: &[f64], dy: &mut [f64]| -> Result<(), SimulationError<E>> {
        let (state, sensitivities) = y.split_at(2 * n);
        let (q, qd) = state.split_at(n);
        desired(t, q, qd, &mut goals).map_err(|cause| SimulationError::Desired { t, cause })?;
        let loads = controller.solve(t, q, qd, &goals)?;
        dy[..n].copy_from_slice(qd);
        dy[n..2 * n].copy_from_slice(&loads.accelerations);
        let derivative = |cause| ControlError::Derivative { t, cause };
        let pieces = Pieces::at(model, phase, [q, qd, &loads.accelerations])
            .map_err(|cause| derivative(cause.into()))?;
        let residual = pieces.residual_derivatives_in(&loads.torques, &loads.reactions, &columns);
        let mut system = SquareSystem::new(&pieces, &goals, &tracked);
        goals_along(t, [q, qd], sensitivities, &mut goal_derivatives)
            .map_err(|cause| SimulationError::Desired { t, cause })?;
        // Every direction's right-hand side −dG/dθ is a column of B, and all are solved
        // together; B is stored row by row, entry (row, j) at row·count + j.
        b.resize(system.size * count, 0.0);
        let per_direction = sensitivities.chunks_exact(2 * n).zip(&goal_derivatives);
        for (j, (s, along)) in per_direction.enumerate() {
            let (s_q, s_qd) = s.split_at(n);
            // The phase's rows moved by the state along S and by the parameter.
            for row in 0..system.phase_rows {
                let by_state: f64 = (0..n)
                    .map(|c| residual[(row, c)] * s_q[c] + residual[(row, n + c)] * s_qd[c])
                    .sum();
                let by_parameter = parameter_columns[j].map_or(0.0, |c| residual[(row, c)]);
                b[row * count + j] = -(by_state + by_parameter);
            }
            // The moving targets: −∇g·q̈ − c in each constraint row.
            let gradients = along.constraint_gradients.chunks_exact(n.max(1));
            for (r, (gradient, acceleration)) in
                gradients.zip(&along.constraint_accelerations).enumerate()
            {
                let moved: f64 =
                    gradient.iter().zip(&loads.accelerations).map(|(g, a)| g * a).sum();
                b[(n + r) * count + j] += moved + acceleration;
            }
            for (c, (&(k, [l1, l2]), [target, rate, acceleration])) in
                tracked.iter().zip(&along.motion).enumerate()
            {
                b[(system.first_tracked + c) * count + j] =
                    acceleration + (l1 + l2) * (s_qd[k] - rate) - l1 * l2 * (s_q[k] - target);
            }
            let reactions = loads.reactions.len();
            for (row, weights) in along.relations.chunks_exact(reactions.max(1)).enumerate() {
                let moved: f64 = weights.iter().zip(&loads.reactions).map(|(w, l)| w * l).sum();
                b[(system.first_relation + row) * count + j] = -moved;
            }
        }
        solve_many_in_place(&mut system.matrix, &mut b, count)
            .ok_or_else(|| derivative(DerivativeError::Singular))?;
        let outputs = dy[2 * n..].chunks_exact_mut(2 * n);
        for (j, (out, s)) in outputs.zip(sensitivities.chunks_exact(2 * n)).enumerate() {
            let (out_q, out_qd) = out.split_at_mut(n);
            out_q.copy_from_slice(&s[n..]);
            for (row, value) in out_qd.iter_mut().enumerate() {
                *value = b[row * count + j];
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
            let controlled = match step_control {
                StepControl::State => 2 * n,
                StepControl::StateAndSensitivities => y0.len(),
            };
            dormand_prince_controlled_by(
                &mut rhs,
                t0,
                t_end,
                &y0,
                controlled,
                tolerances,
                |_, _| {},
            )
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

/// G_z, the controller's square system in z = (q̈, u, λ): the phase's dynamics and constraint
/// rows, then a row per tracked coordinate, then one per reaction relation.
struct SquareSystem {
    /// Row by row.
    matrix: Vec<f64>,
    size: usize,
    /// The dynamics and the constraint rows.
    phase_rows: usize,
    first_tracked: usize,
    first_relation: usize,
}

impl SquareSystem {
    fn new(pieces: &Pieces, goals: &Goals, tracked: &[(usize, [f64; 2])]) -> SquareSystem {
        let (coordinates, actuators, reactions) = (pieces.n, pieces.actuators, pieces.constraints);
        let size = coordinates + actuators + reactions;
        let mut matrix = vec![0.0; size * size];
        let first_reaction = coordinates + actuators;
        for i in 0..coordinates {
            for c in 0..coordinates {
                matrix[i * size + c] = pieces.mass_matrix[i * coordinates + c];
            }
            for a in 0..actuators {
                matrix[i * size + coordinates + a] = -pieces.input_map[i * actuators + a];
            }
            for r in 0..reactions {
                matrix[i * size + first_reaction + r] = -pieces.jacobian[r * coordinates + i];
            }
        }
        for r in 0..reactions {
            for c in 0..coordinates {
                matrix[(coordinates + r) * size + c] = pieces.jacobian[r * coordinates + c]
                    - goals.constraint_gradients[r * coordinates + c];
            }
        }
        let first_tracked = coordinates + reactions;
        for (row, &(k, _)) in tracked.iter().enumerate() {
            matrix[(first_tracked + row) * size + k] = 1.0;
        }
        let first_relation = first_tracked + tracked.len();
        for (row, weights) in goals.relations.chunks_exact(reactions.max(1)).enumerate() {
            for (r, &w) in weights.iter().enumerate() {
                matrix[(first_relation + row) * size + first_reaction + r] = w;
            }
        }
        SquareSystem {
            matrix,
            size,
            phase_rows: coordinates + reactions,
            first_tracked,
            first_relation,
        }
    }
}
