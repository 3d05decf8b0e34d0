//! The tree's errors, in serde-saphyr's words and at its places: a YAML error with the line
//! and column in its text, control characters escaped, and a hint; and the budget breaches,
//! those met in an alias's copy naming where its anchor is defined and where it is used.

use super::builder::Builder;
use super::{Node, offset_of};
use crate::diagnostic::{Diagnostic, ErrorKind, Span};
use granit_parser::Marker;
use serde_saphyr::budget::BudgetBreach;
use std::fmt;

const HINT: &str = "check indentation, colons after keys, and matching brackets";

/// serde-saphyr's messages escape control characters.
fn escaped(text: String) -> String {
    if !text.chars().any(|c| c.is_control() || matches!(c, '\u{2028}' | '\u{2029}')) {
        return text;
    }
    let mut out = String::with_capacity(text.len() + 8);
    for c in text.chars() {
        if c.is_control() || matches!(c, '\u{2028}' | '\u{2029}') {
            out.extend(c.escape_debug());
        } else {
            out.push(c);
        }
    }
    out
}

impl Builder<'_> {
    /// A YAML error with its whole text and its place (1-based line, column in characters).
    fn diagnostic(&self, line: usize, column: usize, text: String) -> Diagnostic {
        let span = Span::new(offset_of(self.source, line, column), 0);
        Diagnostic::new(ErrorKind::YamlSyntax, span, format!("invalid YAML: {}", escaped(text)))
            .with_hint(HINT)
    }

    /// A YAML error at a parser position, in serde-saphyr's words.
    pub(super) fn error(&self, marker: &Marker, message: impl fmt::Display) -> Diagnostic {
        let (line, column) = (marker.line(), marker.col() + 1);
        self.diagnostic(line, column, format!("{message} at line {line}, column {column}"))
    }

    /// The line and column of a byte offset, for a node of the tree.
    fn line_column(&self, offset: usize) -> (usize, usize) {
        let before = &self.source[..offset.min(self.source.len())];
        let line_start = before.rfind('\n').map_or(0, |i| i + 1);
        (before.matches('\n').count() + 1, before[line_start..].chars().count() + 1)
    }

    pub(super) fn error_at_node(&self, node: &Node, message: &str) -> Diagnostic {
        let (line, column) = self.line_column(node.span.offset);
        self.diagnostic(line, column, format!("{message} at line {line}, column {column}"))
    }

    pub(super) fn breach(&self, marker: &Marker, breach: BudgetBreach) -> Diagnostic {
        self.error(marker, format_args!("budget breached: {breach:?}"))
    }

    /// A budget an alias's copy breaks, in serde-saphyr's words for a breach met while it
    /// replayed an alias: the node it stopped at when that is not the anchored node (`inner`),
    /// where the anchored node is defined, and where the alias is used. `breach` is one of
    /// serde-saphyr's budgets, or the tree's own limit on the nodes aliases copy, named alike.
    pub(super) fn alias_breach(
        &self,
        inner: Option<&Node>,
        defined: &Node,
        alias: &Marker,
        breach: impl fmt::Debug,
    ) -> Diagnostic {
        let (line, column) = (alias.line(), alias.col() + 1);
        let at = |node: &Node| self.line_column(node.span.offset);
        let inner = inner.map_or(String::new(), |node| {
            let (line, column) = at(node);
            format!(" at line {line}, column {column}")
        });
        let (defined_line, defined_column) = at(defined);
        self.diagnostic(
            line,
            column,
            format!(
                "budget breached: {breach:?}{inner} (defined at line {defined_line}, column \
                 {defined_column}) (used at line {line}, column {column})"
            ),
        )
    }
}

#[cfg(test)]
mod tests {
    use super::HINT;
    use crate::diagnostic::{ErrorKind, Span};
    use crate::tree::parse_document;
    use crate::tree::testing::message;

    #[test]
    fn syntax_errors_have_the_parsers_message_and_a_position() {
        let error = parse_document("a: [1, 2\nb: 3\n").unwrap_err();
        assert_eq!(error.kind, ErrorKind::YamlSyntax);
        let error = parse_document("a: b: c").unwrap_err();
        assert_eq!(
            error.message,
            "invalid YAML: mapping values are not allowed in this context at line 1, column 5"
        );
        assert_eq!(error.span, Span::new(4, 0));
        assert_eq!(error.hint.as_deref(), Some(HINT));
        // A key is read when it ends, so that a mistake after a bad value in it is the one
        // reported.
        assert_eq!(
            message("? [!!int x, 'open"),
            "invalid YAML: unclosed quote at line 1, column 13"
        );
        assert_eq!(message("[!!int x]: 1"), "invalid YAML: invalid u128 at line 1, column 8");
    }
}
