//! The interface every generated model implements (the `generated` crate implements it for
//! each model file), so that controllers, checks and the CLI work for any model, not only the
//! papers'. The generated functions work on fixed-size arrays; this interface takes slices,
//! checks their lengths, and returns nalgebra matrices.

use nalgebra::{DMatrix, DVector};
use thiserror::Error;

/// What a phase of a model has.
#[derive(Debug, Clone, PartialEq)]
pub struct PhaseInfo {
    pub name: &'static str,
    /// The constraints of its contacts (`floor.x`, …) and the reactions that hold them.
    pub constraints: &'static [&'static str],
    pub reactions: &'static [&'static str],
    /// What each column of the mixed system multiplies (`phi1_ddot`, `M1`, `N`, …).
    pub columns: &'static [&'static str],
    /// Whether the reactions and torques exist in closed form.
    pub closed_form: bool,
}

#[derive(Debug, Clone, PartialEq, Error)]
pub enum DynamicsError {
    #[error("{what} has {found} values; model `{model}` needs {expected}")]
    WrongLength { model: &'static str, what: &'static str, expected: usize, found: usize },
    #[error("model `{model}` has no phase `{phase}`; its phases are: {known}")]
    UnknownPhase { model: &'static str, phase: String, known: String },
    #[error("model `{model}` has no parameter `{name}`")]
    UnknownParameter { model: &'static str, name: String },
    #[error(
        "phase `{phase}` of model `{model}` has no closed-form reactions; solve its mixed system instead"
    )]
    NoClosedForm { model: &'static str, phase: String },
    #[error(
        "the parameters of model `{model}` give a non-finite value (check divisions and square roots in derived parameters)"
    )]
    NotFinite { model: &'static str },
    #[error("parameter `{name}` of model `{model}` is a mass or a length and must be positive")]
    NonPositive { model: &'static str, name: &'static str },
}

/// A model's equations of motion: M(q)·q̈ + h(q, q̇) = B(q)·u + Q_springs + Jᵀλ per phase.
pub trait Dynamics: Send + Sync {
    fn name(&self) -> &'static str;
    /// SHA-256 of the model file the code was generated from.
    fn source_sha256(&self) -> &'static str;
    fn coordinates(&self) -> &'static [&'static str];
    fn actuators(&self) -> &'static [&'static str];
    /// The given parameters (those with a value in the model file).
    fn parameters(&self) -> &'static [&'static str];
    fn phases(&self) -> Vec<PhaseInfo>;
    /// A given or derived parameter's current value.
    fn parameter(&self, name: &str) -> Option<f64>;
    /// Sets a given parameter; derived parameters and coefficients are recomputed. A value
    /// that makes a mass or a length (given or derived) non-positive, or any value
    /// non-finite, is refused and the model is left as it was.
    fn set_parameter(&mut self, name: &str, value: f64) -> Result<(), DynamicsError>;
    fn mass_matrix(&self, q: &[f64]) -> Result<DMatrix<f64>, DynamicsError>;
    /// h = h_v + h_g.
    fn bias(&self, q: &[f64], qd: &[f64]) -> Result<DVector<f64>, DynamicsError>;
    /// (M(q), h(q, q̇)) from one generated call that shares the sines, cosines and products of
    /// the state: what a forward-dynamics step needs.
    fn mass_matrix_and_bias(
        &self,
        q: &[f64],
        qd: &[f64],
    ) -> Result<(DMatrix<f64>, DVector<f64>), DynamicsError>;
    fn velocity_bias(&self, q: &[f64], qd: &[f64]) -> Result<DVector<f64>, DynamicsError>;
    fn gravity_bias(&self, q: &[f64]) -> Result<DVector<f64>, DynamicsError>;
    fn input_map(&self, q: &[f64]) -> Result<DMatrix<f64>, DynamicsError>;
    fn kinetic_energy(&self, q: &[f64], qd: &[f64]) -> Result<f64, DynamicsError>;
    fn potential_energy(&self, q: &[f64]) -> Result<f64, DynamicsError>;
    /// The phase's mixed inverse-dynamics system A(q)·x = b(q, q̇), columns as in
    /// [`PhaseInfo::columns`].
    fn mixed_system(
        &self,
        phase: &str,
        q: &[f64],
        qd: &[f64],
    ) -> Result<(DMatrix<f64>, DVector<f64>), DynamicsError>;
    /// (reactions, torques) in closed form, where the phase has them.
    fn closed_form(
        &self,
        phase: &str,
        q: &[f64],
        qd: &[f64],
        qdd: &[f64],
    ) -> Result<(DVector<f64>, DVector<f64>), DynamicsError>;
    /// [`Dynamics::closed_form`] into caller-owned slices (no allocation: the hot loop of a
    /// motion study). An empty `torques` asks for the reactions only.
    fn closed_form_into(
        &self,
        phase: &str,
        q: &[f64],
        qd: &[f64],
        qdd: &[f64],
        reactions: &mut [f64],
        torques: &mut [f64],
    ) -> Result<(), DynamicsError>;
}

/// A slice as a fixed-size array, or the error that names what was wrong.
pub fn fixed<'a, const N: usize>(
    model: &'static str,
    what: &'static str,
    values: &'a [f64],
) -> Result<&'a [f64; N], DynamicsError> {
    values.try_into().map_err(|_| DynamicsError::WrongLength {
        model,
        what,
        expected: N,
        found: values.len(),
    })
}

/// A row-major array of rows as a matrix.
pub fn matrix<const R: usize, const C: usize>(rows: &[[f64; C]; R]) -> DMatrix<f64> {
    DMatrix::from_fn(R, C, |i, j| rows[i][j])
}
