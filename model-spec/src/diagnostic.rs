//! Diagnostics: what is wrong in a model file, where it is, and what to do about it.
//!
//! Every stage of loading (YAML, schema, expressions, name resolution, physical checks)
//! reports into one list of [`Diagnostic`]s instead of stopping at the first problem, so a
//! user sees all the mistakes of a file at once. Positions are byte ranges into the file;
//! line and column (1-based, counted in characters) are computed from them when a
//! diagnostic is shown.

use std::fmt;

/// The class of a mistake. Each class has a stable code (used in `--json` output and in the
/// test fixtures under `tests/models/fail/`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum ErrorKind {
    YamlSyntax,
    UnknownKey,
    MissingField,
    WrongType,
    InvalidValue,
    DuplicateName,
    UnknownParent,
    UnknownBody,
    UnknownPoint,
    UnknownSymbol,
    UnknownFunction,
    SymbolNotAllowed,
    TreeCycle,
    ParameterCycle,
    NonPositive,
    NegativeInertia,
    UnknownContact,
    UnknownPhase,
    ExpressionSyntax,
    NotANumber,
    ConventionMismatch,
    /// Valid in the language, but not something the symbolic derivation can represent
    /// exactly (a square root in a body's geometry, a constant angle offset that is not a
    /// multiple of π).
    UnsupportedExpression,
    /// A name that cannot become a symbol of the equations or an identifier of the
    /// generated code (`self`, `2a`, `φ`), or that the generated code gives another meaning
    /// (a phase `Model`, a point `com`).
    InvalidName,
    /// A loop's two points apart at the reference pose (`exo check`).
    LoopNotClosed,
}

impl ErrorKind {
    /// The stable, snake_case name of the class.
    pub fn code(self) -> &'static str {
        match self {
            ErrorKind::YamlSyntax => "yaml_syntax",
            ErrorKind::UnknownKey => "unknown_key",
            ErrorKind::MissingField => "missing_field",
            ErrorKind::WrongType => "wrong_type",
            ErrorKind::InvalidValue => "invalid_value",
            ErrorKind::DuplicateName => "duplicate_name",
            ErrorKind::UnknownParent => "unknown_parent",
            ErrorKind::UnknownBody => "unknown_body",
            ErrorKind::UnknownPoint => "unknown_point",
            ErrorKind::UnknownSymbol => "unknown_symbol",
            ErrorKind::UnknownFunction => "unknown_function",
            ErrorKind::SymbolNotAllowed => "symbol_not_allowed",
            ErrorKind::TreeCycle => "tree_cycle",
            ErrorKind::ParameterCycle => "parameter_cycle",
            ErrorKind::NonPositive => "non_positive",
            ErrorKind::NegativeInertia => "negative_inertia",
            ErrorKind::UnknownContact => "unknown_contact",
            ErrorKind::UnknownPhase => "unknown_phase",
            ErrorKind::ExpressionSyntax => "expression_syntax",
            ErrorKind::NotANumber => "not_a_number",
            ErrorKind::ConventionMismatch => "convention_mismatch",
            ErrorKind::UnsupportedExpression => "unsupported_expression",
            ErrorKind::InvalidName => "invalid_name",
            ErrorKind::LoopNotClosed => "loop_not_closed",
        }
    }
}

/// A byte range in the model file.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash, Default)]
pub struct Span {
    pub offset: usize,
    pub len: usize,
}

impl Span {
    pub fn new(offset: usize, len: usize) -> Span {
        Span { offset, len }
    }

    /// The part of this span starting `start` bytes in and `len` bytes long.
    pub fn sub(self, start: usize, len: usize) -> Span {
        Span::new(self.offset + start, len)
    }
}

/// One mistake in a model file.
#[derive(Debug, Clone, PartialEq)]
pub struct Diagnostic {
    pub kind: ErrorKind,
    /// What is wrong, in one sentence.
    pub message: String,
    /// Where it is.
    pub span: Span,
    /// What to do about it, when there is something useful to say.
    pub hint: Option<String>,
}

impl Diagnostic {
    pub fn new(kind: ErrorKind, span: Span, message: impl Into<String>) -> Diagnostic {
        Diagnostic { kind, message: message.into(), span, hint: None }
    }

    pub fn with_hint(mut self, hint: impl Into<String>) -> Diagnostic {
        self.hint = Some(hint.into());
        self
    }
}

/// Line and column (both 1-based; columns count characters) of byte offsets in a text.
#[derive(Debug, Clone)]
pub struct LineIndex {
    line_starts: Vec<usize>,
}

impl LineIndex {
    pub fn new(text: &str) -> LineIndex {
        let mut line_starts = vec![0];
        line_starts.extend(text.match_indices('\n').map(|(at, _)| at + 1));
        LineIndex { line_starts }
    }

    /// `(line, column)` of a byte offset; offsets past the end map to the end.
    pub fn line_column(&self, text: &str, offset: usize) -> (usize, usize) {
        let offset = offset.min(text.len());
        let line = self.line_starts.partition_point(|&start| start <= offset);
        let line_start = self.line_starts[line - 1];
        let column = text
            .get(line_start..offset)
            .map_or(offset - line_start, |prefix| prefix.chars().count());
        (line, column + 1)
    }
}

/// A model file that did not load: its name, its text, and everything wrong with it.
#[derive(Debug, Clone, PartialEq)]
pub struct LoadError {
    pub file: String,
    pub source: String,
    pub diagnostics: Vec<Diagnostic>,
}

impl fmt::Display for LoadError {
    /// Plain `file:line:column: message` lines, one per diagnostic, with hints indented.
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        for located in self.located() {
            let d = located.diagnostic;
            writeln!(
                f,
                "{}:{}:{}: error[{}]: {}",
                self.file,
                located.line,
                located.column,
                located.code(),
                d.message
            )?;
            if let Some(hint) = &d.hint {
                writeln!(f, "    hint: {hint}")?;
            }
        }
        Ok(())
    }
}

impl std::error::Error for LoadError {}

// The "did you mean" hints and the unknown-name message are the runtime's, so that a flag,
// a scenario, the runtime's name lookups and the parameters of generated modules word them
// alike.
pub use exo_interface::names::{closest, known_names, suggestion, unknown_name};

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn line_column_counts_characters_not_bytes() {
        let text = "a: 1\nφ: 2\n";
        let index = LineIndex::new(text);
        assert_eq!(index.line_column(text, 0), (1, 1));
        assert_eq!(index.line_column(text, 5), (2, 1));
        // "φ" is two bytes; the colon after it is the second character.
        assert_eq!(index.line_column(text, 7), (2, 2));
    }
}
