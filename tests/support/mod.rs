//! Shared by the workspace tests: an independent numerical route to a model's dynamics.

pub mod cli;
pub mod papers;
pub mod recursive;
pub mod reference;
