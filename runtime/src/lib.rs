//! The runtime: what controllers and feasibility checks need on top of a model's generated
//! equations. [`integrate`] has fixed-step and adaptive integrators, [`motion`] the programme
//! motions (paper A's exponential approach law and any user law), [`feasibility`] the contact
//! conditions along a motion (no lift-off, no slipping, no tipping).

pub mod compiled;
pub mod feasibility;
pub mod integrate;
pub mod inverse_dynamics;
pub mod kernel;
pub mod linear_response;
pub mod model;
pub mod motion;
pub mod simulate;
pub mod sweep;

/// Re-exported so that generated code names the same nalgebra types.
pub use nalgebra;
