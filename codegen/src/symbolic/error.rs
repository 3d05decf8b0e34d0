//! Errors of the symbolic engine.
//!
//! Every operation that can meet input outside the canonical form (a trig argument that is not
//! an angle, a division by something that is not a parameter, a malformed number or name)
//! returns a [`SymbolicError`] instead of panicking. Messages name the offending symbols and
//! say what would have been accepted, so they can be shown to the author of a model file.

use thiserror::Error;

use super::symbols::SymbolId;

/// What went wrong, and why it is not representable or not allowed.
#[derive(Debug, Clone, PartialEq, Eq, Error)]
pub enum SymbolicError {
    /// A trig function was applied to something that is not a linear form in angle atoms.
    #[error(
        "{context} needs an angle: a linear combination of angle coordinates and parameters \
         plus a multiple of π; got {argument}, {reason}"
    )]
    NotAnAngle {
        /// What needed the angle: `sin()`, `cos()`, or a substitution inside a trig argument.
        context: String,
        /// The offending argument, printed as text.
        argument: String,
        /// Why it is not an angle, e.g. "a length coordinate".
        reason: String,
    },

    /// Division by an exact zero.
    #[error("division by zero")]
    DivisionByZero,

    /// Division by an expression that has no inverse in the canonical form.
    #[error(
        "cannot divide by {divisor}: only a non-zero number times a product of parameters can be \
         a divisor, {reason}"
    )]
    NotInvertible {
        /// The divisor, printed as text.
        divisor: String,
        /// Why it cannot be inverted.
        reason: String,
    },

    /// A decimal literal could not be read exactly.
    #[error("{literal:?} is not a decimal number: {reason}")]
    InvalidNumber {
        /// The literal as given.
        literal: String,
        /// What is wrong with it.
        reason: &'static str,
    },

    /// A symbol name is already taken (names must be unique, including the generated
    /// `_dot`/`_ddot` names of velocities and accelerations).
    #[error("the symbol name {name:?} is already used")]
    DuplicateName {
        /// The name that is taken.
        name: String,
    },

    /// A symbol name does not have the form of an identifier.
    #[error("{name:?} is not a valid symbol name: {reason}")]
    InvalidName {
        /// The rejected name.
        name: String,
        /// What is wrong with it.
        reason: &'static str,
    },

    /// A symbol id that the registry did not create (for example from another registry).
    #[error("symbol #{id} is not in this registry")]
    UnknownSymbol {
        /// The raw id.
        id: u32,
    },

    /// An exponent left the supported range.
    #[error("the exponent of symbol {atom} would be {exponent}, beyond the supported ±{limit}")]
    ExponentOverflow {
        /// The symbol whose exponent overflowed.
        atom: SymbolId,
        /// The exponent that was requested.
        exponent: i64,
        /// The largest supported magnitude.
        limit: i64,
    },

    /// A power so large that the result would exhaust memory.
    #[error("the power {power} is larger than the supported {limit}")]
    PowerTooLarge {
        /// The requested power.
        power: u32,
        /// The largest supported power.
        limit: u32,
    },

    /// The time derivative of a symbol is not in the registry.
    #[error("{symbol} has no time derivative here: {reason}")]
    NoTimeDerivative {
        /// The symbol.
        symbol: String,
        /// Why its derivative is not representable.
        reason: &'static str,
    },

    /// A substitution that would put a non-angle into a trig argument, or π outside one.
    #[error("cannot substitute {replacement} for {atom}: {reason}")]
    InvalidSubstitution {
        /// The symbol being replaced.
        atom: String,
        /// The replacement, printed as text.
        replacement: String,
        /// Why the result is not representable.
        reason: String,
    },
}
