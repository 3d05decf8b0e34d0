//! The [`Model`] trait: a model's equations of motion for whoever uses them.
//!
//! A backend implements a small core: its description, its parameters, and
//! [`Model::evaluate`], one function into a checked [`Call`]. Everything else is provided on
//! top, the same for every backend: the methods check the lengths of the state arrays and the
//! buffers (the caller owns them: `&mut [f64]`, matrices row by row) and say what was wrong,
//! and every accessor returns a `Result`; nothing panics or returns NaN for a bad handle.

use crate::call::Call;
use crate::error::ModelError;
use crate::function::{Backend, Function, PhaseFunction};
use crate::handle::{ActuatorId, ContactId, ForceId, ParameterId, PhaseId};
use crate::info::{ContactLimits, Drive, ModelInfo};

/// A model's equations of motion, M(q)·q̈ + h(q, q̇) = B(q)·u + Q_springs + Jᵀλ per phase.
pub trait Model: Send + Sync {
    fn info(&self) -> &ModelInfo;

    fn backend(&self) -> Backend;

    /// A copy with the same parameters (for work in parallel, one model per thread).
    fn clone_box(&self) -> Box<dyn Model>;

    /// The value of every parameter, given and derived, in model order.
    fn parameter_values(&self) -> &[f64];

    /// The value of every quantity of [`ModelInfo::quantities`].
    fn quantities(&self) -> &[f64];

    /// Sets given parameters (derived ones and the quantities are recomputed). The change is
    /// refused, and the model left as it was, if a value is not finite or makes a mass, a
    /// length or a quantity unphysical ([`validate`](crate::parameters::validate)).
    fn set_parameters(&mut self, changes: &[(ParameterId, f64)]) -> Result<(), ModelError>;

    /// Evaluates the call's function into its buffers; an error only if the backend has no
    /// code for it.
    fn evaluate(&self, call: Call<'_>) -> Result<(), ModelError>;

    /// Evaluates `function` at `count` states whose lengths [`Model::evaluate_batch`] has
    /// checked: `states` holds each array's states one after another, `out` each state's
    /// output. The provided version goes state by state; a backend with code for several
    /// states at once overrides it.
    #[doc(hidden)]
    fn evaluate_states(
        &self,
        function: Function,
        count: usize,
        states: [&[f64]; 3],
        out: &mut [f64],
    ) -> Result<(), ModelError> {
        state_by_state(self, function, count, states, out)
    }

    fn parameter(&self, parameter: ParameterId) -> Result<f64, ModelError> {
        self.info().parameter_info(parameter)?;
        Ok(self.parameter_values()[parameter.index()])
    }

    fn set_parameter(&mut self, parameter: ParameterId, value: f64) -> Result<(), ModelError> {
        self.set_parameters(&[(parameter, value)])
    }

    fn contact_limits(&self, contact: ContactId) -> Result<ContactLimits, ModelError> {
        let info = self.info().contact_info(contact)?;
        let quantities = self.quantities();
        let value = |place: Option<usize>| place.and_then(|k| quantities.get(k).copied());
        Ok(ContactLimits { friction: value(info.friction), half_length: value(info.half_length) })
    }

    /// The numbers of the geared motor behind `actuator` with the current parameters, or
    /// `None` if the model file gives it none.
    fn drive(&self, actuator: ActuatorId) -> Result<Option<Drive>, ModelError> {
        let info = self.info();
        info.actuator_name(actuator)?;
        let Some(drive) = info.drives.iter().find(|d| d.actuator == actuator) else {
            return Ok(None);
        };
        let quantities = self.quantities();
        let value = |place: usize| quantities.get(place).copied();
        Ok(Some(Drive {
            gear_ratio: value(drive.gear_ratio).unwrap_or(1.0),
            rotor_inertia: drive.rotor_inertia.and_then(value),
            max_torque: drive.max_torque.and_then(value),
            max_speed: drive.max_speed.and_then(value),
        }))
    }

    /// Evaluates any `function` at `state` (q, q̇, q̈; an array the function does not read may
    /// be empty) into `out`, which holds its [`output_len`](ModelInfo::output_len) entries.
    fn evaluate_into(
        &self,
        function: Function,
        state: [&[f64]; 3],
        out: &mut [f64],
    ) -> Result<(), ModelError> {
        self.evaluate_split(function, state, out, &mut [], "the output")
    }

    /// [`Model::evaluate_into`] with the output in two buffers, filled in order (a system's
    /// matrix and right-hand side), named `what` in a message about their lengths.
    #[doc(hidden)]
    fn evaluate_split(
        &self,
        function: Function,
        state: [&[f64]; 3],
        first: &mut [f64],
        second: &mut [f64],
        what: &'static str,
    ) -> Result<(), ModelError> {
        let info = self.info();
        check_states(info, function, state, 1)?;
        let expected = info.output_len(function)?;
        if first.len() + second.len() != expected {
            return Err(wrong_length(info, what, expected, first.len() + second.len()));
        }
        self.evaluate(Call::new(function, state, [first, second]))
    }

    /// [`Model::evaluate_split`] for an output of two parts, the first of a length of its
    /// own: each is named in a message about its length.
    #[doc(hidden)]
    fn evaluate_pair(
        &self,
        function: Function,
        state: [&[f64]; 3],
        (first, expected, what): (&mut [f64], usize, &'static str),
        (second, second_what): (&mut [f64], &'static str),
    ) -> Result<(), ModelError> {
        if first.len() != expected {
            return Err(wrong_length(self.info(), what, expected, first.len()));
        }
        self.evaluate_split(function, state, first, second, second_what)
    }

    /// Evaluates `function` at many states in one call: `states` holds q, q̇ and q̈ of every
    /// state one after another (`count · n` entries each; an array the function does not read
    /// may be empty), and `out` receives every state's output one after another
    /// ([`output_len`](ModelInfo::output_len) entries each, laid out as
    /// [`Model::evaluate_into`] lays out one). Compiled code evaluates several states per
    /// call where it has lanes versions of the function (`exo_interface::lanes`), which the
    /// compiler vectorizes across states; each state's result is what a call for it alone
    /// gives.
    fn evaluate_batch(
        &self,
        function: Function,
        states: [&[f64]; 3],
        out: &mut [f64],
    ) -> Result<(), ModelError> {
        let info = self.info();
        let size = info.output_len(function)?;
        let count = out.len() / size.max(1);
        if out.len() != count * size {
            return Err(wrong_length(info, "the batch's outputs", (count + 1) * size, out.len()));
        }
        check_states(info, function, states, count)?;
        self.evaluate_states(function, count, states, out)
    }

    /// [`Model::mass_matrix_and_bias`] at many states: `q` and `qd` hold the states one after
    /// another (n entries each), and `out` receives, for each state in turn, M row by row and
    /// then h (n² + n entries).
    fn mass_matrix_and_bias_batch(
        &self,
        q: &[f64],
        qd: &[f64],
        out: &mut [f64],
    ) -> Result<(), ModelError> {
        self.evaluate_batch(Function::MassMatrixAndBias, [q, qd, &[]], out)
    }

    /// M(q), n × n, row by row.
    fn mass_matrix(&self, q: &[f64], out: &mut [f64]) -> Result<(), ModelError> {
        self.evaluate_split(Function::MassMatrix, [q, &[], &[]], out, &mut [], "the mass matrix")
    }

    fn velocity_bias(&self, q: &[f64], qd: &[f64], out: &mut [f64]) -> Result<(), ModelError> {
        self.evaluate_split(Function::VelocityBias, [q, qd, &[]], out, &mut [], "the velocity bias")
    }

    fn gravity_bias(&self, q: &[f64], out: &mut [f64]) -> Result<(), ModelError> {
        self.evaluate_split(Function::GravityBias, [q, &[], &[]], out, &mut [], "the gravity bias")
    }

    /// h = h_v + h_g.
    fn bias(&self, q: &[f64], qd: &[f64], out: &mut [f64]) -> Result<(), ModelError> {
        self.evaluate_split(Function::Bias, [q, qd, &[]], out, &mut [], "the bias")
    }

    /// M(q) (row by row) and h(q, q̇) from one call that shares the sines, cosines and
    /// products of the state: what a forward-dynamics step needs.
    fn mass_matrix_and_bias(
        &self,
        q: &[f64],
        qd: &[f64],
        mass: &mut [f64],
        bias: &mut [f64],
    ) -> Result<(), ModelError> {
        let n = self.info().coordinates.len();
        let first = (mass, n * n, "the mass matrix");
        self.evaluate_pair(Function::MassMatrixAndBias, [q, qd, &[]], first, (bias, "the bias"))
    }

    /// B(q), n × actuators, row by row.
    fn input_map(&self, q: &[f64], out: &mut [f64]) -> Result<(), ModelError> {
        self.evaluate_split(Function::InputMap, [q, &[], &[]], out, &mut [], "the input map")
    }

    fn kinetic_energy(&self, q: &[f64], qd: &[f64]) -> Result<f64, ModelError> {
        let mut value = [0.0];
        let what = "the kinetic energy";
        self.evaluate_split(Function::KineticEnergy, [q, qd, &[]], &mut value, &mut [], what)?;
        Ok(value[0])
    }

    fn potential_energy(&self, q: &[f64]) -> Result<f64, ModelError> {
        let mut value = [0.0];
        let what = "the potential energy";
        self.evaluate_split(Function::PotentialEnergy, [q, &[], &[]], &mut value, &mut [], what)?;
        Ok(value[0])
    }

    /// [x, y] of every point of [`ModelInfo::points`], point by point (2 per point).
    fn point_positions(&self, q: &[f64], out: &mut [f64]) -> Result<(), ModelError> {
        let what = "the point positions";
        self.evaluate_split(Function::PointPositions, [q, &[], &[]], out, &mut [], what)
    }

    fn point_velocities(&self, q: &[f64], qd: &[f64], out: &mut [f64]) -> Result<(), ModelError> {
        let what = "the point velocities";
        self.evaluate_split(Function::PointVelocities, [q, qd, &[]], out, &mut [], what)
    }

    fn spring_torques(&self, q: &[f64], qd: &[f64], out: &mut [f64]) -> Result<(), ModelError> {
        let what = "the spring torques";
        self.evaluate_split(Function::SpringTorques, [q, qd, &[]], out, &mut [], what)
    }

    /// Every loop's gap, second point minus first, world [x, y] (2 per loop of
    /// [`ModelInfo::loops`]): zero where the loops close.
    fn loop_gaps(&self, q: &[f64], out: &mut [f64]) -> Result<(), ModelError> {
        self.evaluate_split(Function::LoopGaps, [q, &[], &[]], out, &mut [], "the loop gaps")
    }

    /// Every force element's force on its first body, world [x, y] (2 per element of
    /// [`ModelInfo::forces`]); the second body takes the opposite.
    fn element_forces(&self, q: &[f64], qd: &[f64], out: &mut [f64]) -> Result<(), ModelError> {
        let what = "the element forces";
        self.evaluate_split(Function::ElementForces, [q, qd, &[]], out, &mut [], what)
    }

    /// The largest force `force` may carry (its size, N), if the model gives one.
    fn force_limit(&self, force: ForceId) -> Result<Option<f64>, ModelError> {
        let place = self.info().force_info(force)?.max_force;
        Ok(place.and_then(|k| self.quantities().get(k).copied()))
    }

    /// τ = M(q)·q̈ + h(q, q̇), the generalized forces the motion (q, q̇, q̈) needs.
    fn inverse_dynamics(
        &self,
        q: &[f64],
        qd: &[f64],
        qdd: &[f64],
        out: &mut [f64],
    ) -> Result<(), ModelError> {
        let function = Function::InverseDynamics;
        self.evaluate_split(function, [q, qd, qdd], out, &mut [], "the inverse dynamics")
    }

    /// ∂τ/∂q into `dq` and ∂τ/∂q̇ into `dqd`, each n × n row by row (row i, column j:
    /// ∂τ_i/∂q_j), exactly, from one call that shares their subexpressions; ∂τ/∂q̈ is M.
    fn inverse_dynamics_state_derivatives(
        &self,
        state: [&[f64]; 3],
        dq: &mut [f64],
        dqd: &mut [f64],
    ) -> Result<(), ModelError> {
        let n = self.info().coordinates.len();
        let function = Function::InverseDynamicsStateDerivatives;
        self.evaluate_pair(function, state, (dq, n * n, "∂τ/∂q"), (dqd, "∂τ/∂q̇"))
    }

    /// ∂τ/∂p, n × given parameters row by row (row i, column k: ∂τ_i/∂ of the k-th given
    /// parameter, in the order of [`ModelInfo::given_parameter_names`]), exactly; a derived
    /// parameter acts through its definition.
    fn inverse_dynamics_parameter_derivatives(
        &self,
        state: [&[f64]; 3],
        out: &mut [f64],
    ) -> Result<(), ModelError> {
        let function = Function::InverseDynamicsParameterDerivatives;
        self.evaluate_split(function, state, out, &mut [], "∂τ/∂p")
    }

    /// The derivatives of B(q): a row per entry of B (row by row), by q, q̇ (zero) and the
    /// given parameters, 2n + given columns.
    fn input_map_derivatives(&self, q: &[f64], out: &mut [f64]) -> Result<(), ModelError> {
        let what = "the input map's derivatives";
        self.evaluate_split(Function::InputMapDerivatives, [q, &[], &[]], out, &mut [], what)
    }

    /// J(q), constraints × n, row by row.
    fn constraint_jacobian(
        &self,
        phase: PhaseId,
        q: &[f64],
        out: &mut [f64],
    ) -> Result<(), ModelError> {
        let function = Function::Phase(phase, PhaseFunction::ConstraintJacobian);
        self.evaluate_split(function, [q, &[], &[]], out, &mut [], "the constraint Jacobian")
    }

    fn constraint_bias(
        &self,
        phase: PhaseId,
        q: &[f64],
        qd: &[f64],
        out: &mut [f64],
    ) -> Result<(), ModelError> {
        let function = Function::Phase(phase, PhaseFunction::ConstraintBias);
        self.evaluate_split(function, [q, qd, &[]], out, &mut [], "the constraint bias")
    }

    /// The generalized forces of the springs active in `phase`.
    fn spring_forces(
        &self,
        phase: PhaseId,
        q: &[f64],
        qd: &[f64],
        out: &mut [f64],
    ) -> Result<(), ModelError> {
        let function = Function::Phase(phase, PhaseFunction::SpringForces);
        self.evaluate_split(function, [q, qd, &[]], out, &mut [], "the spring forces")
    }

    /// The phase's mixed inverse-dynamics system A(q)·x = b(q, q̇): A row by row into
    /// `matrix` ((n + constraints) × columns, columns as in
    /// [`PhaseInfo::columns`](crate::PhaseInfo::columns)), b into `rhs`.
    fn mixed_system(
        &self,
        phase: PhaseId,
        q: &[f64],
        qd: &[f64],
        matrix: &mut [f64],
        rhs: &mut [f64],
    ) -> Result<(), ModelError> {
        let info = self.info();
        let phase_info = info.phase_info(phase)?;
        let rows = info.coordinates.len() + phase_info.constraints.len();
        let first = (matrix, rows * phase_info.columns.len(), "the mixed system");
        let function = Function::Phase(phase, PhaseFunction::MixedSystem);
        let second = (rhs, "the mixed system's right-hand side");
        self.evaluate_pair(function, [q, qd, &[]], first, second)
    }

    /// The derivatives, by q, q̇ and the given parameters (2n + given columns), of the phase's
    /// J(q) (a row per entry, row by row), J̇·q̇ (a row per constraint) and spring forces (a row
    /// per coordinate), one row after the other.
    fn constraint_and_spring_derivatives(
        &self,
        phase: PhaseId,
        q: &[f64],
        qd: &[f64],
        out: &mut [f64],
    ) -> Result<(), ModelError> {
        let function = Function::Phase(phase, PhaseFunction::ConstraintAndSpringDerivatives);
        let what = "the constraints' and springs' derivatives";
        self.evaluate_split(function, [q, qd, &[]], out, &mut [], what)
    }

    /// The derivatives of the closed-form reactions, then torques, a row each, by q, q̇, q̈
    /// and the given parameters (3n + given columns), where the phase has a closed form.
    fn closed_form_derivatives(
        &self,
        phase: PhaseId,
        state: [&[f64]; 3],
        out: &mut [f64],
    ) -> Result<(), ModelError> {
        let function = Function::Phase(phase, PhaseFunction::ClosedFormDerivatives);
        self.evaluate_split(function, state, out, &mut [], "the closed form's derivatives")
    }

    /// The closed-form reactions (in the order of the phase's reactions) and torques, where
    /// the phase has them. An empty `torques` asks for the reactions only.
    fn closed_form(
        &self,
        phase: PhaseId,
        state: [&[f64]; 3],
        reactions: &mut [f64],
        torques: &mut [f64],
    ) -> Result<(), ModelError> {
        let function = Function::Phase(phase, PhaseFunction::Reactions);
        self.evaluate_split(function, state, reactions, &mut [], "the reactions")?;
        if torques.is_empty() {
            return Ok(());
        }
        let function = Function::Phase(phase, PhaseFunction::Torques);
        self.evaluate_split(function, state, torques, &mut [], "the torques")
    }
}

/// [`Model::evaluate_states`] one state at a time.
pub(crate) fn state_by_state<M: Model + ?Sized>(
    model: &M,
    function: Function,
    count: usize,
    states: [&[f64]; 3],
    out: &mut [f64],
) -> Result<(), ModelError> {
    let size = out.len() / count.max(1);
    let n = model.info().coordinates.len();
    for (index, out) in out.chunks_exact_mut(size.max(1)).take(count).enumerate() {
        let state = states_in(states, index * n, (index + 1) * n);
        model.evaluate(Call::new(function, state, [out, &mut []]))?;
    }
    Ok(())
}

/// Checks that each array of `states` that `function` reads holds `count` states of the
/// model's coordinates, and that one it does not read holds as many or is empty.
fn check_states(
    info: &ModelInfo,
    function: Function,
    states: [&[f64]; 3],
    count: usize,
) -> Result<(), ModelError> {
    let expected = count * info.coordinates.len();
    let reads = function.reads();
    for ((name, values), read) in
        ["q", "qd", "qdd"].into_iter().zip(states).zip([reads.q, reads.qd, reads.qdd])
    {
        if values.len() != expected && (read || !values.is_empty()) {
            return Err(wrong_length(info, name, expected, values.len()));
        }
    }
    Ok(())
}

/// The entries `from..to` of each array of `states`; an empty one (not read) stays empty.
pub(crate) fn states_in(states: [&[f64]; 3], from: usize, to: usize) -> [&[f64]; 3] {
    states.map(|values| values.get(from..to).unwrap_or(&[]))
}

fn wrong_length(info: &ModelInfo, what: &'static str, expected: usize, found: usize) -> ModelError {
    ModelError::WrongLength { model: info.name.to_string(), what, expected, found }
}
