//! The functions a model evaluates, named by an enum: a backend maps each to its code, so a
//! function it lacks is an error, never empty code.

use crate::handle::PhaseId;

/// Which backend evaluates a model.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Backend {
    /// Rust generated from the model and compiled into the program.
    Compiled,
    /// The same flat instruction lists, evaluated by the interpreter.
    Interpreted,
}

impl Backend {
    pub fn name(self) -> &'static str {
        match self {
            Backend::Compiled => "compiled",
            Backend::Interpreted => "interpreted",
        }
    }
}

/// One function of a model.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum Function {
    /// M(q), n × n.
    MassMatrix,
    /// h_v(q, q̇), n.
    VelocityBias,
    /// h_g(q), n.
    GravityBias,
    /// h = h_v + h_g, n.
    Bias,
    /// M and h in one call.
    MassMatrixAndBias,
    /// B(q), n × actuators.
    InputMap,
    KineticEnergy,
    PotentialEnergy,
    /// [x, y] of every point, points × 2.
    PointPositions,
    PointVelocities,
    /// The torque of every spring by its law.
    SpringTorques,
    /// Every loop's gap: its second point minus its first, world [x, y] (zero where the loop
    /// closes), loops × 2.
    LoopGaps,
    /// Every force element's force on its first body, world [x, y], forces × 2.
    ElementForces,
    /// τ(q, q̇, q̈) = M(q)·q̈ + h(q, q̇), n: the generalized forces the motion needs (springs
    /// act per phase, so they are in the phase's functions, not here).
    InverseDynamics,
    /// ∂τ/∂q and then ∂τ/∂q̇, each n × n (row i, column j: ∂τ_i/∂q_j); ∂τ/∂q̈ is M.
    InverseDynamicsStateDerivatives,
    /// ∂τ/∂p, n × given parameters (row i, column k: ∂τ_i/∂ of the k-th given parameter),
    /// derived parameters acting through their definitions.
    InverseDynamicsParameterDerivatives,
    /// The derivatives of B(q): a row per entry of B (row by row), columns ∂/∂q, ∂/∂q̇
    /// (zero) and d/dp of the given parameters, 2n + given columns.
    InputMapDerivatives,
    /// A phase's function.
    Phase(PhaseId, PhaseFunction),
}

/// The functions of a model without its phases, in the order of a generated module.
pub const FREE_FUNCTIONS: [Function; 17] = [
    Function::MassMatrix,
    Function::VelocityBias,
    Function::GravityBias,
    Function::Bias,
    Function::MassMatrixAndBias,
    Function::InputMap,
    Function::KineticEnergy,
    Function::PotentialEnergy,
    Function::PointPositions,
    Function::PointVelocities,
    Function::SpringTorques,
    Function::LoopGaps,
    Function::ElementForces,
    Function::InverseDynamics,
    Function::InverseDynamicsStateDerivatives,
    Function::InverseDynamicsParameterDerivatives,
    Function::InputMapDerivatives,
];

#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum PhaseFunction {
    /// J(q), constraints × n.
    ConstraintJacobian,
    /// J̇·q̇, constraints.
    ConstraintBias,
    /// The generalized forces of the active springs and of the force elements, n.
    SpringForces,
    /// A·x = b over all accelerations, torques and reactions.
    MixedSystem,
    /// The closed-form reactions, from q, q̇ and q̈ of the free coordinates.
    Reactions,
    /// The closed-form torques.
    Torques,
    /// The derivatives of J(q) (a row per entry, row by row), of J̇·q̇ (a row per
    /// constraint) and of the spring forces (a row per coordinate): columns ∂/∂q, ∂/∂q̇ and
    /// d/dp of the given parameters, 2n + given columns.
    ConstraintAndSpringDerivatives,
    /// The derivatives of the closed-form reactions, then torques: a row each, columns
    /// ∂/∂q, ∂/∂q̇, ∂/∂q̈ and d/dp of the given parameters, 3n + given columns.
    ClosedFormDerivatives,
}

/// Every phase function, in the order of a generated phase module; `Reactions`, `Torques`
/// and `ClosedFormDerivatives` exist only where the phase has a closed form.
pub const PHASE_FUNCTIONS: [PhaseFunction; 8] = [
    PhaseFunction::ConstraintJacobian,
    PhaseFunction::ConstraintBias,
    PhaseFunction::SpringForces,
    PhaseFunction::MixedSystem,
    PhaseFunction::Reactions,
    PhaseFunction::Torques,
    PhaseFunction::ConstraintAndSpringDerivatives,
    PhaseFunction::ClosedFormDerivatives,
];

/// Which of q, q̇ and q̈ a function reads.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Reads {
    pub q: bool,
    pub qd: bool,
    pub qdd: bool,
}

impl Function {
    /// The name of the generated function (`mass_matrix`; a phase's `reactions`).
    pub fn name(self) -> &'static str {
        match self {
            Function::MassMatrix => "mass_matrix",
            Function::VelocityBias => "velocity_bias",
            Function::GravityBias => "gravity_bias",
            Function::Bias => "bias",
            Function::MassMatrixAndBias => "mass_matrix_and_bias",
            Function::InputMap => "input_map",
            Function::KineticEnergy => "kinetic_energy",
            Function::PotentialEnergy => "potential_energy",
            Function::PointPositions => "point_positions",
            Function::PointVelocities => "point_velocities",
            Function::SpringTorques => "spring_torques",
            Function::LoopGaps => "loop_gaps",
            Function::ElementForces => "element_forces",
            Function::InverseDynamics => "inverse_dynamics",
            Function::InverseDynamicsStateDerivatives => "inverse_dynamics_state_derivatives",
            Function::InverseDynamicsParameterDerivatives => {
                "inverse_dynamics_parameter_derivatives"
            }
            Function::InputMapDerivatives => "input_map_derivatives",
            Function::Phase(_, function) => function.name(),
        }
    }

    /// Which state arrays the function reads.
    pub fn reads(self) -> Reads {
        let (q, qd, qdd) = match self {
            Function::MassMatrix
            | Function::GravityBias
            | Function::InputMap
            | Function::PotentialEnergy
            | Function::PointPositions
            | Function::LoopGaps
            | Function::InputMapDerivatives => (true, false, false),
            Function::VelocityBias
            | Function::Bias
            | Function::MassMatrixAndBias
            | Function::KineticEnergy
            | Function::PointVelocities
            | Function::SpringTorques
            | Function::ElementForces => (true, true, false),
            Function::InverseDynamics
            | Function::InverseDynamicsStateDerivatives
            | Function::InverseDynamicsParameterDerivatives => (true, true, true),
            Function::Phase(_, function) => match function {
                PhaseFunction::ConstraintJacobian => (true, false, false),
                PhaseFunction::ConstraintBias
                | PhaseFunction::SpringForces
                | PhaseFunction::MixedSystem
                | PhaseFunction::ConstraintAndSpringDerivatives => (true, true, false),
                PhaseFunction::Reactions
                | PhaseFunction::Torques
                | PhaseFunction::ClosedFormDerivatives => (true, true, true),
            },
        };
        Reads { q, qd, qdd }
    }
}

impl PhaseFunction {
    pub fn name(self) -> &'static str {
        match self {
            PhaseFunction::ConstraintJacobian => "constraint_jacobian",
            PhaseFunction::ConstraintBias => "constraint_bias",
            PhaseFunction::SpringForces => "spring_forces",
            PhaseFunction::MixedSystem => "mixed_system",
            PhaseFunction::Reactions => "reactions",
            PhaseFunction::Torques => "torques",
            PhaseFunction::ConstraintAndSpringDerivatives => "constraint_and_spring_derivatives",
            PhaseFunction::ClosedFormDerivatives => "closed_form_derivatives",
        }
    }

    /// Whether the function exists only for a phase with a closed form.
    pub fn needs_closed_form(self) -> bool {
        matches!(
            self,
            PhaseFunction::Reactions
                | PhaseFunction::Torques
                | PhaseFunction::ClosedFormDerivatives
        )
    }
}
