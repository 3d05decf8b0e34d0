//! What can go wrong when a model is used through the interface.

use thiserror::Error;

#[derive(Debug, Clone, PartialEq, Error)]
pub enum ModelError {
    #[error("{what} has {found} values; model `{model}` needs {expected}")]
    WrongLength { model: String, what: &'static str, expected: usize, found: usize },
    #[error("model `{model}`: {}", crate::names::unknown_name(.name, .what, &.known.iter().map(String::as_str).collect::<Vec<_>>()))]
    Unknown { model: String, what: &'static str, name: String, known: Vec<String> },
    #[error("a {what} handle from another model: model `{model}` has {count} {what}s")]
    ForeignHandle { model: String, what: &'static str, count: usize },
    #[error(
        "phase `{phase}` of model `{model}` has no closed-form reactions; solve its mixed system instead"
    )]
    NoClosedForm { model: String, phase: String },
    #[error("model `{model}` has no code for its function `{function}`")]
    NoFunction { model: String, function: &'static str },
    #[error("contact `{contact}` of model `{model}` is not active in phase `{phase}`")]
    InactiveContact { model: String, phase: String, contact: String },
    #[error(
        "parameter `{name}` of model `{model}` is derived from others; set the parameters it is computed from"
    )]
    Derived { model: String, name: String },
    /// Printed without the value: the message names what overflowed, never as `inf`.
    #[error(
        "{what} of model `{model}` would not be a finite number; give values that keep it finite"
    )]
    NotFinite { model: String, what: String },
    #[error("{what} of model `{model}` would be {}, but must be {rule}", crate::number::quoted(*.value))]
    OutOfRange { model: String, what: String, value: f64, rule: &'static str },
}
