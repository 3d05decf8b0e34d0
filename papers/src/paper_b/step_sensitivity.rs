//! The derivatives of a single-support step's accuracy ρ (16) with respect to every given
//! parameter of the model, from the variational equations of the step
//! ([`exo_runtime::variational`]) integrated beside it.
//!
//! A parameter acts on the step three ways:
//! - on the dynamics, exactly, through the phase's generated derivatives;
//! - on the desired motion and the start, through what the gait is computed from: the legs'
//!   lengths ([`Biped::measure_legs`]) and the torso's mass moments ([`Biped::torso`]);
//! - on the swing foot's position at the end, through the model's points.
//!
//! The last two are closed forms of the parameters (point positions, the mass matrix, the
//! inverse kinematics and the torso law), differenced centrally with a step of 1e-5 of the
//! parameter's size (1e-7 for a parameter of size under 0.01), or one-sided into the side a
//! parameter at a bound may move to (a mass switched off at 0): their truncation error is
//! then about 1e-10 of the derivative. A parameter that moves neither the legs nor the torso
//! (the spring) leaves the desired motion alone, with no difference taken along it. The swing
//! foot's motion with the end state is exact: the points' velocities are linear in the rates,
//! so J_point·S_q is the point velocity at the rates S_q.

use crate::paper_b::gait::Torso;
use crate::paper_b::leg::Angle;
use crate::paper_b::step::{
    Biped, Desired, StepEnd, StepSettings, WalkError, misses, tracked, tracking_goals, walk_error,
};
use exo_interface::{Model, ParameterId, owned};
use exo_runtime::control::{Goals, Stepping, TrackingController};
use exo_runtime::variational::{Directions, StepControl, simulate_with_variations};

/// A step's end and how its ρ moves.
#[derive(Debug, Clone, PartialEq)]
pub struct StepSensitivity {
    pub end: StepEnd,
    /// The four misses ρ is the length of, metres: r = (x − L/2, y − h, x₂ₚ − L, y₂ₚ) at T.
    pub misses: [f64; 4],
    /// ∂r/∂p per given parameter, in their order (`ModelInfo::given_parameter_names`).
    pub d_misses: Vec<[f64; 4]>,
    /// ∂ρ/∂p = r·∂r/∂p / ρ, metres per unit of each given parameter.
    pub rho: Vec<f64>,
}

/// A difference formula across one parameter: d/dp ≈ Σ weightₖ·f(p + offsetₖ) + weight₀·f(p).
#[derive(Debug, Clone, Copy, PartialEq)]
struct Stencil {
    offsets: [f64; 2],
    /// Of f at the two offsets, then of f at p.
    weights: [f64; 3],
}

impl Stencil {
    /// Central differences with a step of 1e-5 of the parameter's size (1e-7 under 0.01),
    /// or the one-sided three-point formula into the side the parameter may move to where
    /// the other would make a mass or length negative (`allowed` says whether p + offset is).
    fn for_parameter(value: f64, mut allowed: impl FnMut(f64) -> bool) -> Stencil {
        let h = 1e-5 * value.abs().max(1e-2);
        let (up, down) = (allowed(value + h), allowed(value - h));
        let side = match (up, down) {
            (true, true) | (false, false) => {
                return Stencil { offsets: [h, -h], weights: [0.5 / h, -0.5 / h, 0.0] };
            }
            (true, false) => 1.0,
            (false, true) => -1.0,
        };
        let h = side * h;
        Stencil { offsets: [h, 2.0 * h], weights: [2.0 / h, -0.5 / h, -1.5 / h] }
    }

    /// The derivative from f at the two offsets and at p.
    fn apply(&self, [first, second]: [f64; 2], nominal: f64) -> f64 {
        let [a, b, c] = self.weights;
        a * first + b * second + c * nominal
    }
}

/// The desired motion with one parameter moved to its stencil's offsets.
struct Moved {
    bipeds: [Biped; 2],
    torsos: [Torso; 2],
}

/// One single-support step with `settings` (as [`single_support_step`] runs it, to the same
/// bits) and the derivatives of its ρ by every given parameter of `model`.
///
/// [`single_support_step`]: crate::paper_b::step::single_support_step
pub fn single_support_step_sensitivity(
    model: &mut dyn Model,
    biped: &Biped,
    settings: &StepSettings,
) -> Result<StepSensitivity, WalkError> {
    model.set_parameters(&[
        (biped.stiffness, settings.stiffness),
        (biped.neutral_angle, settings.neutral_angle),
    ])?;
    let info = model.info();
    let n = info.coordinates.len();
    let given: Vec<ParameterId> = info
        .given_parameter_names()
        .iter()
        .map(|name| info.parameter(name))
        .collect::<Result<_, _>>()?;
    let values: Vec<f64> = given.iter().map(|&id| model.parameter(id)).collect::<Result<_, _>>()?;
    let biped = &biped.measured(model)?;
    let torso = biped.torso(model)?;
    let mut stencils = Vec::with_capacity(given.len());
    let mut moved = Vec::with_capacity(given.len());
    for (&id, &value) in given.iter().zip(&values) {
        let stencil = Stencil::for_parameter(value, |v| model.set_parameters(&[(id, v)]).is_ok());
        let mut at = |offset: f64| -> Result<(Biped, Torso), WalkError> {
            model.set_parameters(&[(id, value + offset)])?;
            let remeasured = biped.measured(model)?;
            let torso = remeasured.torso(model)?;
            Ok((remeasured, torso))
        };
        let [first, second] = stencil.offsets.map(&mut at);
        model.set_parameters(&[(id, value)])?;
        let ((first, first_torso), (second, second_torso)) = (first?, second?);
        let still = [&first, &second].iter().all(|b| b.legs == biped.legs)
            && first_torso == torso
            && second_torso == torso;
        stencils.push(stencil);
        moved.push(
            (!still)
                .then_some(Moved { bipeds: [first, second], torsos: [first_torso, second_torso] }),
        );
    }
    let model: &dyn Model = model;
    let gait = settings.gait;
    let desired = Desired::new(biped, gait, torso);
    let moved_desired: Vec<Option<(Stencil, [Desired<'_>; 2])>> = moved
        .iter()
        .zip(&stencils)
        .map(|(m, &stencil)| {
            m.as_ref().map(|m| {
                let pair = [0, 1].map(|s| Desired::new(&m.bipeds[s], gait, m.torsos[s]));
                (stencil, pair)
            })
        })
        .collect();
    let start = desired.at(0.0, n)?;
    let q0: Vec<f64> = start.iter().map(|a| a.value).collect();
    let qd0: Vec<f64> = start.iter().map(|a| a.rate).collect();
    // The start's derivatives: the desired state at t = 0 moves with the legs and the torso.
    let mut initial = vec![0.0; 2 * n * given.len()];
    let mut buffers = [vec![Angle::default(); n], vec![Angle::default(); n]];
    for (column, entry) in initial.chunks_exact_mut(2 * n).zip(&moved_desired) {
        if let Some((stencil, pair)) = entry {
            for (buffer, desired) in buffers.iter_mut().zip(pair) {
                desired.at_into(0.0, buffer)?;
            }
            for k in 0..n {
                let [first, second] = [&buffers[0][k], &buffers[1][k]];
                column[k] = stencil.apply([first.value, second.value], start[k].value);
                column[n + k] = stencil.apply([first.rate, second.rate], start[k].rate);
            }
        }
    }
    let tracked = tracked(biped, settings, false);
    let coordinates: Vec<usize> = tracked.iter().map(|t| t.coordinate.index()).collect();
    let mut nominal = vec![Angle::default(); n];
    // The desired motion does not depend on the state: only the legs and the torso move it.
    let mut along = |t: f64, _: [&[f64]; 2], _: &[f64], out: &mut [Goals]| {
        desired.at_into(t, &mut nominal)?;
        for (along, entry) in out.iter_mut().zip(&moved_desired) {
            let Some((stencil, pair)) = entry else { continue };
            for (buffer, desired) in buffers.iter_mut().zip(pair) {
                desired.at_into(t, buffer)?;
            }
            for (slot, &k) in along.motion.iter_mut().zip(&coordinates) {
                let [first, second, at] = [&buffers[0][k], &buffers[1][k], &nominal[k]];
                *slot = [
                    stencil.apply([first.value, second.value], at.value),
                    stencil.apply([first.rate, second.rate], at.rate),
                    stencil.apply([first.acceleration, second.acceleration], at.acceleration),
                ];
            }
        }
        Ok::<(), WalkError>(())
    };
    let parameters = (0..given.len()).map(Some).collect();
    let step_control = StepControl::State;
    let directions = Directions { initial, parameters, goals: &mut along, step_control };
    let mut controller = TrackingController::new(model, biped.single_support, tracked, 0)?;
    let mut no_more = |_: f64, _: &[f64], _: &[f64], _: &mut Goals| {};
    let mut goals = tracking_goals(controller.tracked(), n, &desired, &mut no_more);
    let variations = simulate_with_variations(
        &mut controller,
        &mut goals,
        [0.0, gait.period],
        [&q0, &qd0],
        Stepping::Adaptive(settings.tolerances),
        directions,
    )
    .map_err(walk_error)?;
    let end = StepEnd::at(model, biped, gait, variations.q.clone(), variations.qd.clone())?;
    let misses = misses(biped, gait, &end.q, end.swing_foot);
    let d_misses = miss_derivatives(model, biped, &end, (&given, &values, &stencils), |j| {
        variations.direction(j)
    })?;
    if end.rho == 0.0 {
        return Err(WalkError::ExactStep);
    }
    let rho = d_misses
        .iter()
        .map(|d| misses.iter().zip(d).map(|(r, d)| r * d).sum::<f64>() / end.rho)
        .collect();
    Ok(StepSensitivity { end, misses, d_misses, rho })
}

/// ∂r/∂p_j from the end state's sensitivities (`direction(j)`: q's then q̇'s) and the swing
/// ankle's own motion with the parameter at a fixed pose.
fn miss_derivatives<'v>(
    model: &dyn Model,
    biped: &Biped,
    end: &StepEnd,
    (given, values, stencils): (&[ParameterId], &[f64], &[Stencil]),
    direction: impl Fn(usize) -> &'v [f64],
) -> Result<Vec<[f64; 4]>, WalkError> {
    let n = end.q.len();
    let ankle = biped.ankles[1].index();
    let (x, y) = (biped.x.index(), biped.y.index());
    let mut velocities = vec![0.0; 2 * model.info().points.len()];
    let mut copy = model.clone_box();
    let mut derivatives = Vec::with_capacity(given.len());
    for (j, ((&id, &value), stencil)) in given.iter().zip(values).zip(stencils).enumerate() {
        let s_q = &direction(j)[..n];
        model.point_velocities(&end.q, s_q, &mut velocities)?;
        let mut ankle_at = |offset: f64| -> Result<[f64; 2], WalkError> {
            copy.set_parameters(&[(id, value + offset)])?;
            Ok(owned::point_positions(copy.as_ref(), &end.q)?[ankle])
        };
        let [first, second] = [ankle_at(stencil.offsets[0])?, ankle_at(stencil.offsets[1])?];
        copy.set_parameters(&[(id, value)])?;
        let own = |axis: usize| stencil.apply([first[axis], second[axis]], end.swing_foot[axis]);
        derivatives.push([
            s_q[x],
            s_q[y],
            velocities[2 * ankle] + own(0),
            velocities[2 * ankle + 1] + own(1),
        ]);
    }
    Ok(derivatives)
}
