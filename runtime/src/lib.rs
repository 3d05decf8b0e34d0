//! The runtime: what controllers and feasibility checks need on top of a model's equations,
//! for any model behind `exo_interface::Model` (compiled or interpreted), naming nothing of a
//! particular paper. [`closure`] solves the coordinates a model's loops determine,
//! [`integrate`] has fixed-step and adaptive integrators, [`forward`] the
//! forward dynamics of a phase, [`control`] the tracking controller and its simulation,
//! [`inverse_dynamics`] the torques and reactions along a programme motion,
//! [`feasibility`] the contact conditions along it (no lift-off, no slipping, no tipping),
//! [`linear_response`] the reactions as affine functions of the torques (and the torques that
//! keep the contacts feasible), [`sweep`] many motions in parallel, [`derivatives`] the exact
//! derivatives of a phase's torques and reactions and its linearised forward dynamics,
//! [`impact`] the rates and impulses of a rigid inelastic impact at a phase switch,
//! [`variational`] the sensitivities of a tracked simulation's end state, [`sizing`] the
//! actuators' peak and RMS torques, speeds, powers and work along a motion, with their motors.

pub mod closure;
pub mod control;
pub mod derivatives;
pub mod feasibility;
pub mod forward;
pub mod impact;
pub mod integrate;
pub mod inverse_dynamics;
pub mod linear_response;
pub mod sizing;
pub mod sweep;
pub mod variational;
