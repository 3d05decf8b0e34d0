//! The YAML document as a tree of nodes that remember where they are in the file.
//!
//! The tree is generic (maps, lists, scalars) so that the schema reader can report every
//! unknown key, missing field and wrong type of a file at once; a derived `Deserialize` for
//! the model types would stop at the first one.
//!
//! It is built straight from the events of `granit-parser`, the parser under serde-saphyr,
//! by a small stack machine: a frame per open list or mapping and no recursion, so that no
//! nesting can overflow the stack. It does not go through serde because that was most of a
//! load: for a model of 100,000 parameters, serde-saphyr's deserializing into the tree took
//! 4.93 G of the 5.82 G instructions of a load and check, where its event parser takes
//! 1.58 G; the rest was its replay of the events to serde, its recording and hashing of
//! every key and its guessing of each scalar's type. Built from the events, the tree takes
//! 2.09 G (0.52 G past the parser) and the load and check 2.94 G.
//!
//! The tree is the one serde-saphyr gave with [`yaml_options`] (the typed input files of
//! [`crate::input`] are still read with those), rule for rule: a plain scalar is null (empty,
//! `~`, `null`), a YAML 1.2 boolean, an integer (signs, `0x`, `0o`, `0b`, `_` between
//! digits; a decimal past 128 bits becomes a float), a float (`1e3`, `.5`, `.inf`, `.nan`)
//! or else a string; a quoted or block scalar is a string; the core tags (`!!str 1`,
//! `!!float 1`, `!!binary …`) decide a scalar's type; an alias is a copy of its anchor's
//! node, placed at the alias; a merge key `<<` adds the entries of its mappings whose keys
//! the mapping does not have, after its own; duplicate keys are kept for the reader to
//! report; a non-finite float is refused unless `parse_with_non_finite_numbers` keeps it;
//! the messages are serde-saphyr's, the scanner's among them. Its budgets hold as it applied
//! them, an alias counting as the node it copies: nodes, events and bytes of text, nesting
//! depth, and the copies kept of anchored nodes, so that an alias bomb is refused at the
//! alias that would pass one, before it is copied.
//!
//! Where the tree differs, merge keys are concerned. The entries of a merge key's value are
//! read where they are written, so a mistake in one (`!!int x`, a non-finite float) is
//! reported even when the mapping's own key overrides it, and before a syntax error later
//! in the mapping; serde-saphyr read merged entries only when it used them. And the keys a
//! mapping has are compared by name and type (as the reader sees them), where serde-saphyr
//! compared their spelling and tag: `1.0` and `1` are one key here, `!foo x` and `x` too.
//! serde-saphyr's own limits on aliases and merge keys (a million replayed events, 50,000
//! aliases or anchors, ten aliases an anchor past a hundred, 10,000 merge keys) are not
//! kept; in their place the nodes the aliases copy are limited to a million in all, so that
//! a file of a few hundred bytes cannot expand into the 8 million nodes the node budget
//! allows a file of the size limit written out: a file whose aliases would copy more is
//! refused at the alias that passes the limit, before it is copied (a budget breach
//! `AliasNodes`).
//!
//! The stack machine is `builder`; beside it, one concept a file: `tags` (what a tag means
//! for a node), `resolve` (a scalar's type from its tag and text), `anchors` (anchored nodes,
//! aliases and the budgets on their copies), `merge` (merge keys), `tally` (the counts the
//! budgets limit) and `messages` (the errors, in serde-saphyr's words).

mod anchors;
mod builder;
mod merge;
mod messages;
mod resolve;
mod tags;
mod tally;
#[cfg(test)]
mod testing;

use crate::diagnostic::{Diagnostic, Span};
use builder::Builder;
use serde_saphyr::Options;
use serde_saphyr::budget::Budget;

/// A YAML node and where it is written.
#[derive(Debug, Clone, PartialEq)]
pub struct Node {
    pub value: Value,
    pub span: Span,
}

#[derive(Debug, Clone, PartialEq)]
pub enum Value {
    Null,
    Bool(bool),
    /// A number; its text is read back from the file so that `0.45` stays `0.45`.
    Number(f64),
    String(String),
    List(Vec<Node>),
    /// Entries in file order; duplicate keys are kept so that they can be reported.
    Map(Vec<(Key, Node)>),
}

#[derive(Debug, Clone, PartialEq)]
pub struct Key {
    /// The key's text; for a key that is not a string, its text as written (`1`, `true`)
    /// or, for a list or mapping, what it is.
    pub name: String,
    pub span: Span,
    /// `None` for a string; otherwise what the key is ("a number", …), and the schema
    /// reader reports it, since every key of the format is a name.
    pub not_a_name: Option<&'static str>,
}

impl Value {
    /// How a node of this type is named in a "wrong type" message.
    pub fn describe(&self) -> &'static str {
        match self {
            Value::Null => "nothing (null)",
            Value::Bool(_) => "a boolean",
            Value::Number(_) => "a number",
            Value::String(_) => "a string",
            Value::List(_) => "a list",
            Value::Map(_) => "a mapping",
        }
    }
}

/// The options every YAML file of the project is read with (model files, and the CLI's
/// scenarios and tables): YAML 1.2 booleans only, so that a normal force `N` or a coordinate
/// `y` stays a name instead of becoming the YAML 1.1 boolean `false`/`true`; the parser's
/// budgets against alias bombs and deep nesting, with room for every file within the size
/// limit.
pub fn yaml_options() -> Options {
    let mut options = Options::default();
    options.strict_booleans = true;
    // The parser's default budget (250,000 nodes, 10⁶ events) refuses a model of 100,000
    // parameters, a few nodes each; the file's size is capped before parsing
    // ([`crate::load::MAX_FILE_BYTES`], 16 MiB), and a node takes at least two bytes, so
    // these caps bound nothing a file within it can hold while keeping the alias, anchor
    // and depth limits that stop expansion bombs.
    let bytes = crate::load::MAX_FILE_BYTES as usize;
    let mut budget = serde_saphyr::budget::Budget::default();
    budget.max_nodes = bytes / 2;
    budget.max_events = bytes;
    options.budget = Some(budget);
    options
}

/// A YAML error's first line, without the parser's source snippet (the caller shows its own).
pub fn yaml_error_message(error: &serde_saphyr::Error) -> String {
    let message = error.without_snippet().to_string();
    message.lines().next().unwrap_or("invalid YAML").to_string()
}

/// Parses a YAML document into a [`Node`] tree.
pub fn parse_document(source: &str) -> Result<Node, Diagnostic> {
    Builder::new(source, false, budget()).build()
}

/// [`parse_document`] keeping `.nan` and `.inf` as numbers, for a reader that reports each
/// at its place ([`crate::input::InputFile`]) rather than the parser stopping at the first.
pub(crate) fn parse_with_non_finite_numbers(source: &str) -> Result<Node, Diagnostic> {
    Builder::new(source, true, budget()).build()
}

/// The budget [`yaml_options`] gives serde-saphyr, which the tree keeps to as it did.
fn budget() -> Budget {
    yaml_options().budget.unwrap_or_default()
}

/// Byte offset of a 1-based line and character column (clamped to the text).
pub(crate) fn offset_of(source: &str, line: usize, column: usize) -> usize {
    let line_start =
        source.split_inclusive('\n').take(line.saturating_sub(1)).map(str::len).sum::<usize>();
    let rest = &source[line_start.min(source.len())..];
    line_start + rest.chars().take(column.saturating_sub(1)).map(char::len_utf8).sum::<usize>()
}
