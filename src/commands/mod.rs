//! One module per `exo` command.

pub mod check;
pub mod derive;
pub mod draw;
pub mod eval;
pub mod feasibility;
pub mod reproduce;
pub mod step;
pub mod sweep;
pub mod tune;
pub mod walk;
