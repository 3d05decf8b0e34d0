//! The interface of exo-dynamics: what a model is to the code that uses it, whether it was
//! compiled from generated Rust or is interpreted from a model file at run time.
//!
//! - [`ModelInfo`] describes a model: coordinates, points, actuators, springs, parameters,
//!   contacts and phases, in the order of every buffer. Names are looked up once into typed
//!   handles ([`CoordinateId`], [`PointId`], [`ActuatorId`], [`SpringId`], [`ContactId`],
//!   [`ReactionId`], [`PhaseId`], [`ParameterId`]), checked there.
//! - [`Model`] is the trait: a small core a backend implements and checked methods on top.
//!   **Buffers:** the caller owns them. Every input and output is a slice of `f64`; a matrix
//!   is written row by row (row-major, `rows × columns` entries); lengths are checked against
//!   the model before anything is written, and a wrong one is a [`ModelError`]. No method
//!   panics or returns NaN for a bad handle.
//! - [`compiled`] is the one adapter for generated modules, [`registry`] the list of them a
//!   crate of generated models offers, [`owned`] allocating conveniences for one-off calls.
//! - [`kernel`] is the sine–cosine kernel every backend calls, [`names`] the one message for
//!   a name a model lacks, [`motion`] programme motions (a prescribed q(t)), the vocabulary
//!   the scenario format and the runtime share.
//!
//! It depends on `thiserror` only, so that a crate of generated models pulls in nothing else.

mod call;
pub mod compiled;
mod error;
mod function;
mod handle;
mod info;
pub mod kernel;
pub mod lanes;
mod model;
pub mod motion;
pub mod names;
pub mod number;
pub mod owned;
pub mod parameters;
pub mod registry;

pub use call::Call;
pub use error::ModelError;
pub use function::{Backend, FREE_FUNCTIONS, Function, PHASE_FUNCTIONS, PhaseFunction, Reads};
pub use handle::{
    ActuatorId, ContactId, CoordinateId, ForceId, LoopId, ParameterId, PhaseId, PointId,
    ReactionId, SpringId,
};
pub use info::{
    ClosedFormInfo, ContactInfo, ContactKind, ContactLimits, ContactReactions, CoordinateInfo,
    Drive, DriveInfo, ForceInfo, List, LoopInfo, LoopReactions, ModelInfo, ParameterInfo,
    ParameterSource, PhaseContact, PhaseInfo, QuantityInfo, Rule, Text,
};
pub use model::Model;
