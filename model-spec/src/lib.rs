//! Model files for planar mechanisms (exoskeletons, bipeds): the YAML schema, the
//! expression language used inside it, and validation with clear, located errors.
//!
//! The flow is one function, [`load_file`] (or [`load_str`]): YAML text → node tree with
//! positions ([`tree`]) → schema reading ([`load`]) → semantic checks
//! ([`checks`], with the rule for names in [`names`] and what the exact derivation can
//! represent in [`exact`]) → a [`Model`] whose names are resolved to typed handles. Every mistake found
//! on the way is collected; a file that has any comes back as a [`LoadError`] listing them
//! all with file, line, column and a hint. Numeric helpers for summaries (parameter values,
//! kinematics at a pose, total mass) are in [`values`] and [`kinematics`].
//!
//! The format is documented in `model-spec/README.md`.

pub mod chain;
pub mod checks;
pub mod degenerate;
pub mod diagnostic;
pub mod eigen;
pub mod exact;
pub mod expr;
pub mod input;
pub mod kinematics;
pub mod load;
pub mod model;
pub mod names;
mod reader;
pub mod report;
pub mod scalar;
pub mod scenario;
pub mod scene;
pub mod tree;
pub mod values;

pub use diagnostic::{Diagnostic, ErrorKind, LoadError, Span};
pub use load::{FileError, load_file, load_file_within, load_str};
pub use model::Model;
pub use values::ParameterValues;
