//! One module per `exo` command.

pub mod check;
