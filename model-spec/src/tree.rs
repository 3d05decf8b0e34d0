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
//! kept: the node budget bounds the copies to what a file within the size limit could hold
//! written out.

use crate::diagnostic::{Diagnostic, ErrorKind, Span};
use granit_parser::{Event, Marker, Parser, ScalarStyle, Span as Place, Tag};
use serde_saphyr::Options;
use serde_saphyr::budget::{Budget, BudgetBreach};
use std::borrow::Cow;
use std::collections::HashSet;
use std::fmt;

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

const HINT: &str = "check indentation, colons after keys, and matching brackets";

/// What the tags serde-saphyr tells apart mean for a node (its `SfTag`).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum TagKind {
    /// No tag.
    None,
    Null,
    Bool,
    Int,
    Float,
    Str,
    /// The bare `!`, which keeps a scalar's text.
    NonSpecific,
    Seq,
    Map,
    Binary,
    Timestamp,
    /// serde-saphyr's unit tags (`!degrees`, `!radians`, `!time`), which it refuses here
    /// since its angle conversions are off.
    Unit,
    Include,
    /// `!!merge`, which makes a `<<` key a merge key whatever its style.
    Merge,
    /// `!!value`, a YAML 1.1 key tag with no meaning here.
    YamlValue,
    /// Any other tag, which leaves the node as if it had none.
    Other,
}

/// The kind of node a tag is for.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Shape {
    Scalar,
    Sequence,
    Mapping,
}

const YAML_TAGS: &str = "tag:yaml.org,2002:";

impl TagKind {
    /// A tag's meaning as serde-saphyr reads it: `!include` first, then the core schema's
    /// seven, then YAML's other tags and the local ones it knows.
    fn of(tag: Option<&Tag>) -> TagKind {
        let Some(tag) = tag else { return TagKind::None };
        let include = ["!include", "tag:yaml.org,2002:include", "tag:yaml.org,2002:!include"];
        if include.iter().any(|prefix| {
            tag.suffix_in_namespace(prefix)
                .is_some_and(|rest| rest.is_empty() || rest.starts_with('#'))
        }) {
            return TagKind::Include;
        }
        match tag.core_suffix() {
            Some("null") => return TagKind::Null,
            Some("bool") => return TagKind::Bool,
            Some("int") => return TagKind::Int,
            Some("float") => return TagKind::Float,
            Some("str") => return TagKind::Str,
            Some("seq") => return TagKind::Seq,
            Some("map") => return TagKind::Map,
            _ => {}
        }
        if let Some(suffix) = tag.suffix_in_namespace(YAML_TAGS) {
            return match suffix.as_ref() {
                "merge" => TagKind::Merge,
                "value" => TagKind::YamlValue,
                "timestamp" => TagKind::Timestamp,
                "binary" => TagKind::Binary,
                "time" | "!time" | "degrees" | "!degrees" | "radians" | "!radians" => TagKind::Unit,
                _ => TagKind::Other,
            };
        }
        match tag.suffix_in_namespace("!").as_deref() {
            Some("") => TagKind::NonSpecific,
            Some("time" | "degrees" | "radians") => TagKind::Unit,
            _ => TagKind::Other,
        }
    }

    /// The one kind of node the tag can be on, if it is for one only.
    fn shape(self) -> Option<Shape> {
        match self {
            TagKind::None | TagKind::NonSpecific | TagKind::Other => None,
            TagKind::Seq => Some(Shape::Sequence),
            TagKind::Map => Some(Shape::Mapping),
            _ => Some(Shape::Scalar),
        }
    }

    /// Whether a plain scalar with this tag has its type read from its text.
    fn is_untyped(self) -> bool {
        matches!(
            self,
            TagKind::None | TagKind::Merge | TagKind::YamlValue | TagKind::Include | TagKind::Other
        )
    }
}

/// A scalar read as the type its tag and text give it, before it becomes a value or a key:
/// a key keeps an integer's exact digits, which a value's `f64` may not.
#[derive(Clone)]
enum Scalar {
    Null,
    Bool(bool),
    Signed(i128),
    Unsigned(u128),
    Float(f64),
    Text(String),
}

impl Scalar {
    fn into_value(self) -> Value {
        match self {
            Scalar::Null => Value::Null,
            Scalar::Bool(b) => Value::Bool(b),
            Scalar::Signed(n) => Value::Number(n as f64),
            Scalar::Unsigned(n) => Value::Number(n as f64),
            Scalar::Float(x) => Value::Number(x),
            Scalar::Text(text) => Value::String(text),
        }
    }

    /// The key's name and what it is when not a string, as serde handed a key's value to the
    /// old key visitor (`v.to_string()` of the integer, float or boolean).
    fn key_name(&self) -> (String, Option<&'static str>) {
        match self {
            Scalar::Null => ("null".to_string(), Some(Value::Null.describe())),
            Scalar::Bool(b) => (b.to_string(), Some(Value::Bool(*b).describe())),
            Scalar::Signed(n) => (n.to_string(), Some(Value::Number(0.0).describe())),
            Scalar::Unsigned(n) => (n.to_string(), Some(Value::Number(0.0).describe())),
            Scalar::Float(x) => (x.to_string(), Some(Value::Number(0.0).describe())),
            Scalar::Text(text) => (text.clone(), None),
        }
    }
}

/// The padding serde-saphyr trims before reading a number or a boolean.
fn yaml_trim(text: &str) -> &str {
    // ASCII bytes, so that the cuts fall between characters.
    let padding = |b: &u8| matches!(b, b' ' | b'\t' | b'\r' | b'\n');
    let bytes = text.as_bytes();
    let start = bytes.iter().position(|b| !padding(b)).unwrap_or(bytes.len());
    let end = bytes.iter().rposition(|b| !padding(b)).map_or(start, |last| last + 1);
    &text[start..end]
}

/// The YAML 1.2 core schema's spellings of null.
fn is_null_spelling(text: &str) -> bool {
    matches!(text, "" | "~" | "null" | "Null" | "NULL")
}

/// Whether a scalar is null: a null spelling, plain and untyped, or in any style under
/// `!!null`.
fn is_null(kind: TagKind, text: &str, style: ScalarStyle) -> bool {
    is_null_spelling(text) && (kind == TagKind::Null || (kind.is_untyped() && style.is_plain()))
}

/// The YAML 1.2 booleans, the only ones with `strict_booleans` (`yes`, `on`, `y` stay text).
fn yaml12_bool(trimmed: &str) -> Option<bool> {
    match trimmed {
        "true" | "True" | "TRUE" => Some(true),
        "false" | "False" | "FALSE" => Some(false),
        _ => None,
    }
}

/// `+.nan` and `-.nan`, which YAML's core schema leaves a string.
fn is_signed_nan(trimmed: &str) -> bool {
    trimmed.strip_prefix(['+', '-']).is_some_and(|rest| matches!(rest, ".nan" | ".NaN" | ".NAN"))
}

/// The radix an integer's prefix gives, and its digits.
fn radix_and_digits(unsigned: &str) -> (u32, &str) {
    for (prefixes, radix) in [(["0x", "0X"], 16), (["0o", "0O"], 8), (["0b", "0B"], 2)] {
        if let Some(digits) = prefixes.iter().find_map(|prefix| unsigned.strip_prefix(prefix)) {
            return (radix, digits);
        }
    }
    (10, unsigned)
}

/// The digits' value, with `_` allowed between two digits; `None` when empty, invalid or
/// past 128 bits.
fn digits_value(digits: &str, radix: u32) -> Option<u128> {
    let bytes = digits.as_bytes();
    let mut value: u128 = 0;
    let mut any = false;
    for (i, &b) in bytes.iter().enumerate() {
        if b == b'_' {
            let between =
                i > 0 && bytes[i - 1] != b'_' && bytes.get(i + 1).is_some_and(|&n| n != b'_');
            if !between {
                return None;
            }
            continue;
        }
        let digit = (b as char).to_digit(16).filter(|&d| d < radix)?;
        value = value.checked_mul(u128::from(radix))?.checked_add(u128::from(digit))?;
        any = true;
    }
    any.then_some(value)
}

/// The magnitude of an integer without its sign, decimal ones refused with a leading zero.
fn magnitude(unsigned: &str) -> Option<u128> {
    match radix_and_digits(unsigned) {
        (10, digits) if digits.starts_with('0') && digits != "0" => None,
        (radix, digits) => digits_value(digits, radix),
    }
}

/// A trimmed scalar as an integer: signed when written with `-`, as serde-saphyr reads it
/// into `i128` or `u128`.
fn integer(trimmed: &str) -> Option<Scalar> {
    if let Some(unsigned) = trimmed.strip_prefix('-') {
        let magnitude = magnitude(unsigned)?;
        let value = if magnitude == i128::MIN.unsigned_abs() {
            i128::MIN
        } else {
            -i128::try_from(magnitude).ok()?
        };
        Some(Scalar::Signed(value))
    } else {
        magnitude(trimmed.strip_prefix('+').unwrap_or(trimmed)).map(Scalar::Unsigned)
    }
}

/// Whether a trimmed scalar that is no integer must stay text rather than be read as a
/// float: a radix prefix, or decimal digits with `_`, would otherwise lose their meaning.
fn keeps_integer_spelling(trimmed: &str) -> bool {
    let unsigned = trimmed.strip_prefix(['+', '-']).unwrap_or(trimmed);
    radix_and_digits(unsigned).0 != 10
        || (!unsigned.starts_with('0')
            && unsigned.contains('_')
            && unsigned.bytes().all(|b| b.is_ascii_digit() || b == b'_'))
}

/// A `!!float` scalar's value: a trimmed float's, or an integer's, so that `0x10` is 16 and
/// `-0` is -0.0, or for `-.nan` a NaN with its sign.
fn tagged_float(text: &str) -> Option<f64> {
    let t = yaml_trim(text);
    if is_signed_nan(t) {
        return Some(f64::NAN.copysign(if t.starts_with('-') { -1.0 } else { 1.0 }));
    }
    if let Some(value) = non_finite(t) {
        return Some(value);
    }
    match integer(t) {
        Some(Scalar::Signed(0)) => Some(-0.0),
        Some(Scalar::Signed(n)) => Some(n as f64),
        Some(Scalar::Unsigned(n)) => Some(n as f64),
        _ => decimal(t),
    }
}

/// `.inf`, `-.inf` and `.nan` (signs allowed, three cases each).
fn non_finite(trimmed: &str) -> Option<f64> {
    let (negative, unsigned) = match trimmed.strip_prefix('-') {
        Some(rest) => (true, rest),
        None => (false, trimmed.strip_prefix('+').unwrap_or(trimmed)),
    };
    match unsigned {
        ".nan" | ".NaN" | ".NAN" => Some(f64::NAN),
        ".inf" | ".Inf" | ".INF" if negative => Some(f64::NEG_INFINITY),
        ".inf" | ".Inf" | ".INF" => Some(f64::INFINITY),
        _ => None,
    }
}

/// Rust's reading of a trimmed decimal float: finite, or infinite for a numeral too large
/// for `f64` (`1e999`), but not for `inf` or `nan`.
fn decimal(trimmed: &str) -> Option<f64> {
    let parsed = trimmed.parse::<f64>().ok()?;
    let unsigned = trimmed.strip_prefix(['+', '-']).unwrap_or(trimmed);
    (parsed.is_finite()
        || (parsed.is_infinite() && unsigned.as_bytes().first().is_some_and(u8::is_ascii_digit)))
    .then_some(parsed)
}

/// The bytes of a `!!binary` scalar (base64, with ASCII whitespace anywhere).
fn base64(text: &str) -> Option<Vec<u8>> {
    let clean: Vec<u8> = text.bytes().filter(|b| !b.is_ascii_whitespace()).collect();
    if !clean.len().is_multiple_of(4) {
        return None;
    }
    let mut bytes = Vec::with_capacity(clean.len() / 4 * 3);
    let chunks = clean.len() / 4;
    for (index, chunk) in clean.chunks(4).enumerate() {
        let pad = chunk.iter().rev().take_while(|&&b| b == b'=').count();
        if pad > 2 || (pad > 0 && index + 1 != chunks) {
            return None;
        }
        let mut triple = 0u32;
        for &b in &chunk[..4 - pad] {
            let sextet = match b {
                b'A'..=b'Z' => b - b'A',
                b'a'..=b'z' => b - b'a' + 26,
                b'0'..=b'9' => b - b'0' + 52,
                b'+' => 62,
                b'/' => 63,
                _ => return None,
            };
            triple = (triple << 6) | u32::from(sextet);
        }
        triple <<= 6 * pad;
        // Padding must not hide set bits.
        if triple & ((1 << (8 * pad)) - 1) != 0 {
            return None;
        }
        bytes.extend_from_slice(&triple.to_be_bytes()[1..4 - pad]);
    }
    Some(bytes)
}

/// A node's place, which the innermost open collection decides.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Slot {
    /// A mapping's key.
    Key,
    /// A merge key's value, or an item of a list under one: a mapping, a list of mappings
    /// (lists of them nest) or null.
    Merge,
    /// The document's node, a list's item or a mapping's value.
    Value,
}

/// What comes next in an open mapping.
enum Next {
    Key,
    Value(Key),
    /// The value of a merge key, whose entries join the mapping when it ends.
    Merge,
}

enum Open {
    /// `merge`: the list is a merge key's value (or in one), its items the entries to add.
    List { items: Vec<Node>, merge: bool },
    /// `merged`: the entries of the merge keys' values, added at the end to those explicit.
    Map { entries: Vec<(Key, Node)>, next: Next, merged: Vec<(Key, Node)> },
}

/// Counts of what the budget limits, for the document so far or for an anchored node, which
/// each alias of it adds again.
#[derive(Debug, Clone, Copy, Default)]
struct Tally {
    events: usize,
    nodes: usize,
    containers: usize,
    scalar_bytes: usize,
    /// The bytes serde-saphyr copied (its owned strings) when it recorded an event for an
    /// anchor.
    owned_bytes: usize,
}

/// `count` with `amount` added, or the budget breach `breach` past `limit`.
fn charge(
    count: usize,
    amount: usize,
    limit: usize,
    breach: fn(usize) -> BudgetBreach,
) -> Result<usize, BudgetBreach> {
    let total = count.saturating_add(amount);
    if total > limit { Err(breach(total)) } else { Ok(total) }
}

impl Tally {
    /// The counts with `more` added, or the first budget they break.
    fn plus(self, more: Tally, budget: &Budget) -> Result<Tally, BudgetBreach> {
        Ok(Tally {
            events: charge(self.events, more.events, budget.max_events, |events| {
                BudgetBreach::Events { events }
            })?,
            nodes: charge(self.nodes, more.nodes, budget.max_nodes, |nodes| BudgetBreach::Nodes {
                nodes,
            })?,
            containers: self.containers + more.containers,
            scalar_bytes: charge(
                self.scalar_bytes,
                more.scalar_bytes,
                budget.max_total_scalar_bytes,
                |total_scalar_bytes| BudgetBreach::ScalarBytes { total_scalar_bytes },
            )?,
            owned_bytes: self.owned_bytes.saturating_add(more.owned_bytes),
        })
    }

    /// What was counted since `start`, as the events an alias replays: every node, and the
    /// end of every collection.
    fn since(self, start: Tally) -> Tally {
        let nodes = self.nodes - start.nodes;
        let containers = self.containers - start.containers;
        Tally {
            events: nodes + containers,
            nodes,
            containers,
            scalar_bytes: self.scalar_bytes - start.scalar_bytes,
            owned_bytes: self.owned_bytes - start.owned_bytes,
        }
    }
}

/// An open list or mapping.
struct Frame {
    open: Open,
    span: Span,
    /// The anchor the collection defines, `0` for none.
    anchor: usize,
    /// Inside a merge key's value, every node is placed where that value (or its item in a
    /// list) is written, as serde-saphyr placed the entries it merged.
    region: Option<Span>,
    /// The counts when the collection started, for its anchor's share of them.
    start: Tally,
    /// The levels of collections nested in this one.
    height: usize,
    /// Whether the collection is a mapping's key or inside one.
    in_key: bool,
}

/// An anchored node, kept for its aliases.
struct Anchor {
    node: Node,
    /// The node as a key: its name, and what it is when not a string.
    key: (String, Option<&'static str>),
    /// Whether the node is a merge key (`<<`) when an alias puts it in a key's place.
    merge_key: bool,
    /// What an alias of it adds to the counts and the depth.
    copy: Tally,
    height: usize,
}

/// The stack machine: parser events in, the document's tree out.
struct Builder<'s> {
    source: &'s str,
    keep_non_finite: bool,
    budget: Budget,
    stack: Vec<Frame>,
    root: Option<Node>,
    /// Indexed by the parser's anchor ids; `None` for an anchor whose node is still open.
    anchors: Vec<Option<Anchor>>,
    tally: Tally,
    /// The anchored collections open, into each of which serde-saphyr recorded every event.
    open_anchors: usize,
    /// Those recorded events, and their copied bytes.
    recorded_events: usize,
    recorded_bytes: usize,
    /// The first error in reading the nodes of a list or mapping that is a key, which
    /// serde-saphyr met when it read the key it had recorded whole, after its end.
    in_key_error: Option<Diagnostic>,
}

/// The byte range of a parser span, whose markers count characters and, for a string's
/// parser, bytes too.
fn span_of(place: &Place) -> Span {
    let start = place.start.byte_offset().unwrap_or(0);
    Span::new(start, place.end.byte_offset().unwrap_or(start).saturating_sub(start))
}

/// The length serde-saphyr charges for a tag against the scalar bytes.
fn tag_bytes(tag: Option<&Tag>) -> usize {
    tag.map_or(0, |tag| {
        let (handle, suffix) = tag.parts();
        handle.len() + suffix.len()
    })
}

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

/// A copy of `node` with every span in it, its keys' included, set to `span`.
fn placed_at(node: &Node, span: Span) -> Node {
    let mut copy = node.clone();
    let mut todo = vec![&mut copy];
    while let Some(node) = todo.pop() {
        node.span = span;
        match &mut node.value {
            Value::List(items) => todo.extend(items.iter_mut()),
            Value::Map(entries) => {
                for (key, value) in entries {
                    key.span = span;
                    todo.push(value);
                }
            }
            _ => {}
        }
    }
    copy
}

/// The entries a merge key's value adds: a mapping's, each of a list's mappings' in order,
/// none for null.
fn merge_entries(value: Node, merged: &mut Vec<(Key, Node)>) {
    let mut todo = vec![value];
    while let Some(node) = todo.pop() {
        match node.value {
            Value::Map(entries) => merged.extend(entries),
            Value::List(items) => todo.extend(items.into_iter().rev()),
            _ => {}
        }
    }
}

/// The first node of a merge key's value that cannot be merged from: a scalar but null.
fn unmergeable(value: &Node) -> Option<&Node> {
    let mut todo = vec![value];
    while let Some(node) = todo.pop() {
        match &node.value {
            Value::Null | Value::Map(_) => {}
            Value::List(items) => todo.extend(items.iter().rev()),
            _ => return Some(node),
        }
    }
    None
}

/// The first collection (in the order written) at `level` in `node`, which is level 1.
fn nested(node: &Node, level: usize) -> Option<&Node> {
    let mut todo = vec![(node, 1)];
    while let Some((node, at)) = todo.pop() {
        let below = at + 1;
        match &node.value {
            Value::List(_) | Value::Map(_) if at == level => return Some(node),
            Value::List(items) => todo.extend(items.iter().rev().map(|item| (item, below))),
            Value::Map(entries) => {
                todo.extend(entries.iter().rev().map(|(_, value)| (value, below)))
            }
            _ => {}
        }
    }
    None
}

/// The mapping's entries: those written, then those of its merge keys' values whose keys it
/// does not have yet, the first of a key winning.
fn with_merged(mut entries: Vec<(Key, Node)>, merged: Vec<(Key, Node)>) -> Vec<(Key, Node)> {
    if merged.is_empty() {
        return entries;
    }
    let mut seen: HashSet<(String, Option<&str>)> =
        entries.iter().map(|(key, _)| (key.name.clone(), key.not_a_name)).collect();
    for (key, value) in merged {
        if seen.insert((key.name.clone(), key.not_a_name)) {
            entries.push((key, value));
        }
    }
    entries
}

const MERGE_VALUE: &str = "YAML merge value must be mapping or sequence of mappings";

/// The bytes of a tag serde-saphyr copied when it recorded an event for an anchor: its
/// resolved spelling, and the one written when that differs.
fn recorded_tag_bytes(tag: Option<&Tag>) -> usize {
    tag.map_or(0, |tag| {
        let (resolved, written) = (tag.to_string(), tag.original());
        resolved.len() + if written == resolved { 0 } else { written.len() }
    })
}

impl<'s> Builder<'s> {
    fn new(source: &'s str, keep_non_finite: bool, budget: Budget) -> Builder<'s> {
        Builder {
            source,
            keep_non_finite,
            budget,
            stack: Vec::new(),
            root: None,
            anchors: Vec::new(),
            tally: Tally::default(),
            open_anchors: 0,
            recorded_events: 0,
            recorded_bytes: 0,
            in_key_error: None,
        }
    }

    /// A YAML error with its whole text and its place (1-based line, column in characters).
    fn diagnostic(&self, line: usize, column: usize, text: String) -> Diagnostic {
        let span = Span::new(offset_of(self.source, line, column), 0);
        Diagnostic::new(ErrorKind::YamlSyntax, span, format!("invalid YAML: {}", escaped(text)))
            .with_hint(HINT)
    }

    /// A YAML error at a parser position, in serde-saphyr's words.
    fn error(&self, marker: &Marker, message: impl fmt::Display) -> Diagnostic {
        let (line, column) = (marker.line(), marker.col() + 1);
        self.diagnostic(line, column, format!("{message} at line {line}, column {column}"))
    }

    /// The line and column of a byte offset, for a node of the tree.
    fn line_column(&self, offset: usize) -> (usize, usize) {
        let before = &self.source[..offset.min(self.source.len())];
        let line_start = before.rfind('\n').map_or(0, |i| i + 1);
        (before.matches('\n').count() + 1, before[line_start..].chars().count() + 1)
    }

    fn error_at_node(&self, node: &Node, message: &str) -> Diagnostic {
        let (line, column) = self.line_column(node.span.offset);
        self.diagnostic(line, column, format!("{message} at line {line}, column {column}"))
    }

    fn breach(&self, marker: &Marker, breach: BudgetBreach) -> Diagnostic {
        self.error(marker, format_args!("budget breached: {breach:?}"))
    }

    /// A budget an alias's copy breaks, in serde-saphyr's words for a breach met while it
    /// replayed an alias: the node it stopped at when that is not the anchored node (`inner`),
    /// where the anchored node is defined, and where the alias is used.
    fn alias_breach(
        &self,
        inner: Option<&Node>,
        defined: &Node,
        alias: &Marker,
        breach: BudgetBreach,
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

    fn build(mut self) -> Result<Node, Diagnostic> {
        let options = granit_parser::options! {
            simple_key_max_lookahead: self.budget.simple_key_max_lookahead,
            flow_nesting_limit: self.budget.flow_nesting_limit,
            block_nesting_limit: granit_parser::Options::default()
                .block_nesting_limit
                .max(self.budget.max_depth.saturating_add(1)),
            emit_comments: false,
        };
        let mut parser = Parser::new_from_str_with_options(self.source, options);
        let mut last = Span::default();
        while let Some(item) = parser.next_event() {
            let (event, place) = item.map_err(|error| {
                let message = match error.kind() {
                    granit_parser::ErrorKind::UnknownAnchor => {
                        "alias references unknown anchor".to_string()
                    }
                    _ => error.info(),
                };
                self.error(error.marker(), message)
            })?;
            let one = Tally { events: 1, ..Tally::default() };
            self.tally =
                self.tally.plus(one, &self.budget).map_err(|b| self.breach(&place.start, b))?;
            last = span_of(&place);
            let is_node = matches!(
                event,
                Event::Scalar { .. }
                    | Event::SequenceStart { .. }
                    | Event::MappingStart { .. }
                    | Event::Alias { .. }
            );
            if is_node && self.root.is_some() {
                return Err(self.error(
                    &place.start,
                    "multiple YAML documents detected; use from_str_multiple or \
                     from_str_multiple_with_options",
                ));
            }
            match event {
                Event::Scalar { value, style, anchor_id, tag, .. } => {
                    self.scalar(value, style, anchor_id, tag.as_deref(), &place)?;
                }
                Event::SequenceStart { anchor_id, tag, .. } => {
                    self.start(false, anchor_id, tag.as_deref(), &place)?;
                }
                Event::MappingStart { anchor_id, tag, .. } => {
                    self.start(true, anchor_id, tag.as_deref(), &place)?;
                }
                Event::SequenceEnd { .. } | Event::MappingEnd { .. } => self.end(&place)?,
                Event::Alias { anchor_id, .. } => self.alias(anchor_id, &place)?,
                _ => {}
            }
        }
        // A stream without a document (empty, or comments only) is null, where it ends.
        Ok(self.root.take().unwrap_or(Node { value: Value::Null, span: last }))
    }

    /// The recorded events and bytes with `copies` recordings of `events` events and
    /// `bytes` copied bytes added, as serde-saphyr recorded each event into every open
    /// anchor, or the budget they break.
    fn recorded(
        &self,
        copies: usize,
        events: usize,
        bytes: usize,
    ) -> Result<(usize, usize), BudgetBreach> {
        let budget = &self.budget;
        let events = charge(
            self.recorded_events,
            copies.saturating_mul(events),
            budget.max_recorded_anchor_events,
            |recorded_anchor_events| BudgetBreach::RecordedAnchorEvents { recorded_anchor_events },
        )?;
        let bytes = charge(
            self.recorded_bytes,
            copies.saturating_mul(bytes),
            budget.max_recorded_anchor_bytes,
            |recorded_anchor_bytes| BudgetBreach::RecordedAnchorBytes { recorded_anchor_bytes },
        )?;
        Ok((events, bytes))
    }

    /// Charges one event into `copies` open anchors.
    fn record(&mut self, copies: usize, bytes: usize, place: &Place) -> Result<(), Diagnostic> {
        if copies > 0 {
            (self.recorded_events, self.recorded_bytes) =
                self.recorded(copies, 1, bytes).map_err(|b| self.breach(&place.start, b))?;
        }
        Ok(())
    }

    fn slot(&self) -> Slot {
        match self.stack.last() {
            Some(Frame { open: Open::List { merge: true, .. }, .. })
            | Some(Frame { open: Open::Map { next: Next::Merge, .. }, .. }) => Slot::Merge,
            Some(Frame { open: Open::Map { next: Next::Key, .. }, .. }) => Slot::Key,
            _ => Slot::Value,
        }
    }

    /// Where a node written at `place` is placed: there, or at its merge value's place.
    fn span_at(&self, place: &Place) -> Span {
        self.stack.last().and_then(|frame| frame.region).unwrap_or_else(|| span_of(place))
    }

    /// Refuses a tag on a node of a kind it is not for (`!!str [1]`, `!!seq x`).
    fn check_tag(
        &self,
        kind: TagKind,
        tag: Option<&Tag>,
        shape: Shape,
        place: &Place,
    ) -> Result<(), Diagnostic> {
        match (kind.shape(), tag) {
            (Some(wanted), Some(tag)) if wanted != shape => Err(if kind == TagKind::Include {
                self.error(
                    &place.start,
                    "!include currently only supports the scalar form: !include <path>",
                )
            } else {
                self.error(&place.start, format_args!("unsupported tag `{}`", tag.original()))
            }),
            _ => Ok(()),
        }
    }

    fn scalar(
        &mut self,
        text: Cow<'_, str>,
        style: ScalarStyle,
        anchor: usize,
        tag: Option<&Tag>,
        place: &Place,
    ) -> Result<(), Diagnostic> {
        let bytes = text.len() + tag_bytes(tag);
        // A text borrowed from the file was not copied; one unescaped or folded was.
        let copied = if matches!(text, Cow::Owned(_)) { text.len() } else { 0 };
        let owned = copied + recorded_tag_bytes(tag);
        let node = Tally { nodes: 1, scalar_bytes: bytes, owned_bytes: owned, ..Tally::default() };
        self.tally =
            self.tally.plus(node, &self.budget).map_err(|b| self.breach(&place.start, b))?;
        let kind = TagKind::of(tag);
        self.check_tag(kind, tag, Shape::Scalar, place)?;
        self.record(self.open_anchors + usize::from(anchor != 0), owned, place)?;
        let span = self.span_at(place);
        let slot = self.slot();
        let merge_key =
            text == "<<" && (kind == TagKind::Merge || kind == TagKind::None && style.is_plain());
        // A merge key's value is not read as a value: only null passes among scalars.
        let scalar = if slot == Slot::Merge {
            if !is_null(kind, &text, style) {
                self.fail(self.error(&place.start, MERGE_VALUE))?;
            }
            Scalar::Null
        } else {
            match self.resolve(text, style, kind, place) {
                Ok(scalar) => scalar,
                Err(error) => {
                    self.fail(error)?;
                    Scalar::Null
                }
            }
        };
        if anchor != 0 {
            let copy = Tally {
                events: 1,
                nodes: 1,
                containers: 0,
                scalar_bytes: bytes,
                owned_bytes: owned,
            };
            let node = Node { value: scalar.clone().into_value(), span };
            self.keep(anchor, Anchor { node, key: scalar.key_name(), merge_key, copy, height: 0 });
        }
        if slot == Slot::Key {
            let (name, not_a_name) = match scalar {
                Scalar::Text(text) => (text, None),
                other => other.key_name(),
            };
            self.set_key(Key { name, span, not_a_name }, merge_key);
        } else {
            self.deliver(Node { value: scalar.into_value(), span });
        }
        Ok(())
    }

    /// A scalar as serde-saphyr's `deserialize_any` read it: tags first, then for a plain
    /// untyped scalar null, boolean, integer, float and string in that order.
    fn resolve(
        &self,
        text: Cow<'_, str>,
        style: ScalarStyle,
        kind: TagKind,
        place: &Place,
    ) -> Result<Scalar, Diagnostic> {
        let error = |message: &str| self.error(&place.start, message);
        if is_null(kind, &text, style) {
            return Ok(Scalar::Null);
        }
        match kind {
            TagKind::Null => return Err(error("unexpected value for unit")),
            TagKind::Bool => {
                return yaml12_bool(yaml_trim(&text))
                    .map(Scalar::Bool)
                    .ok_or_else(|| error("invalid boolean (strict mode expects true/false)"));
            }
            TagKind::Int => {
                let trimmed = yaml_trim(&text);
                let ty = if trimmed.starts_with('-') { "invalid i128" } else { "invalid u128" };
                return integer(trimmed).ok_or_else(|| error(ty));
            }
            TagKind::Float => {
                let value = tagged_float(&text).ok_or_else(|| error("invalid floating point"))?;
                return self.finite(value, &text, place);
            }
            TagKind::Unit => return Err(error("invalid floating point")),
            _ => {}
        }
        if !style.is_plain() || !kind.is_untyped() {
            return match kind {
                TagKind::Binary => {
                    let bytes = base64(&text).ok_or_else(|| error("invalid !!binary base64"))?;
                    String::from_utf8(bytes).map(Scalar::Text).map_err(|_| {
                        error(
                            "!!binary scalar is not valid UTF-8 so cannot be stored into string. \
                             If you just use !!binary for documentation/annotation, set \
                             ignore_binary_tag_for_string in Options",
                        )
                    })
                }
                TagKind::Timestamp => Err(error("cannot deserialize tagged scalar into string")),
                _ => Ok(Scalar::Text(text.into_owned())),
            };
        }
        let trimmed = yaml_trim(&text);
        if let Some(b) = yaml12_bool(trimmed) {
            return Ok(Scalar::Bool(b));
        }
        // Every number starts so (`inf` and `nan` stay text); most names do not, and skip
        // the readings below.
        let numeric = |b: &u8| b.is_ascii_digit() || matches!(b, b'+' | b'-' | b'.');
        if !trimmed.as_bytes().first().is_some_and(numeric) || is_signed_nan(trimmed) {
            return Ok(Scalar::Text(text.into_owned()));
        }
        if let Some(integer) = integer(trimmed) {
            return Ok(integer);
        }
        if !keeps_integer_spelling(trimmed)
            && let Some(value) = non_finite(trimmed).or_else(|| decimal(trimmed))
        {
            return self.finite(value, &text, place);
        }
        Ok(Scalar::Text(text.into_owned()))
    }

    /// A float, refused when not finite unless the caller keeps those.
    fn finite(&self, value: f64, text: &str, place: &Place) -> Result<Scalar, Diagnostic> {
        if value.is_finite() || self.keep_non_finite {
            Ok(Scalar::Float(value))
        } else {
            Err(self.error(
                &place.start,
                format_args!("non-finite float `{text}` rejected by the configured policy"),
            ))
        }
    }

    fn start(
        &mut self,
        mapping: bool,
        anchor: usize,
        tag: Option<&Tag>,
        place: &Place,
    ) -> Result<(), Diagnostic> {
        let start = self.tally;
        let breach = |b| self.breach(&place.start, b);
        let node = Tally { nodes: 1, containers: 1, ..Tally::default() };
        let tally = self.tally.plus(node, &self.budget).map_err(breach)?;
        if self.stack.len() + 1 > self.budget.max_depth {
            return Err(breach(BudgetBreach::Depth { depth: self.stack.len() + 1 }));
        }
        let bytes = tag_bytes(tag);
        let tagged = Tally { scalar_bytes: bytes, owned_bytes: bytes, ..Tally::default() };
        self.tally = tally.plus(tagged, &self.budget).map_err(breach)?;
        let kind = TagKind::of(tag);
        let shape = if mapping { Shape::Mapping } else { Shape::Sequence };
        self.check_tag(kind, tag, shape, place)?;
        self.record(self.open_anchors + usize::from(anchor != 0), bytes, place)?;
        self.open_anchors += usize::from(anchor != 0);
        let slot = self.slot();
        let parent = self.stack.last();
        let in_list = matches!(parent, Some(Frame { open: Open::List { .. }, .. }));
        // A merge key's mapping, and each item of its list, place what they hold where they
        // are written.
        let region = parent
            .and_then(|frame| frame.region)
            .or_else(|| (slot == Slot::Merge && (mapping || in_list)).then(|| span_of(place)));
        let open = if mapping {
            Open::Map { entries: Vec::new(), next: Next::Key, merged: Vec::new() }
        } else {
            Open::List { items: Vec::new(), merge: slot == Slot::Merge }
        };
        let span = self.span_at(place);
        let in_key = slot == Slot::Key || self.stack.last().is_some_and(|frame| frame.in_key);
        self.stack.push(Frame { open, span, anchor, region, start, height: 0, in_key });
        Ok(())
    }

    /// Refuses the document for `error`, or inside a key keeps the first error for the
    /// key's end, where serde-saphyr read the key.
    fn fail(&mut self, error: Diagnostic) -> Result<(), Diagnostic> {
        if self.stack.last().is_some_and(|frame| frame.in_key) {
            self.in_key_error.get_or_insert(error);
            Ok(())
        } else {
            Err(error)
        }
    }

    fn end(&mut self, place: &Place) -> Result<(), Diagnostic> {
        self.record(self.open_anchors, 0, place)?;
        let Some(frame) = self.stack.pop() else { return Ok(()) };
        let value = match frame.open {
            Open::List { items, .. } => Value::List(items),
            Open::Map { entries, merged, .. } => Value::Map(with_merged(entries, merged)),
        };
        let node = Node { value, span: frame.span };
        let height = frame.height + 1;
        if let Some(parent) = self.stack.last_mut() {
            parent.height = parent.height.max(height);
        }
        if frame.anchor != 0 {
            self.open_anchors -= 1;
            let what = node.value.describe();
            let copy = self.tally.since(frame.start);
            let kept = Anchor {
                node: node.clone(),
                key: (what.to_string(), Some(what)),
                merge_key: false,
                copy,
                height,
            };
            self.keep(frame.anchor, kept);
        }
        self.deliver(node);
        if frame.in_key && !self.stack.last().is_some_and(|parent| parent.in_key) {
            self.in_key_error.take().map_or(Ok(()), Err)
        } else {
            Ok(())
        }
    }

    fn keep(&mut self, anchor: usize, kept: Anchor) {
        if self.anchors.len() <= anchor {
            self.anchors.resize_with(anchor + 1, || None);
        }
        self.anchors[anchor] = Some(kept);
    }

    fn alias(&mut self, anchor: usize, place: &Place) -> Result<(), Diagnostic> {
        let Some(Some(kept)) = self.anchors.get(anchor) else {
            // The parser refuses an alias of no anchor; one whose node is open is inside it.
            let error =
                self.error(&place.start, "recursive references require weak recursion types");
            self.fail(error)?;
            let span = span_of(place);
            if self.slot() == Slot::Key {
                let (name, not_a_name) = Scalar::Null.key_name();
                self.set_key(Key { name, span, not_a_name }, false);
            } else {
                self.deliver(Node { value: Value::Null, span });
            }
            return Ok(());
        };
        // The copy counts as the events serde-saphyr replayed, before anything is copied, so
        // that an alias bomb is refused without being expanded. serde-saphyr counted them one
        // by one, and so refused a count one past its limit.
        let budget = &self.budget;
        let breach = |b| self.alias_breach(None, &kept.node, &place.start, b);
        let tally = self.tally.plus(kept.copy, budget).map_err(|b| {
            breach(match b {
                BudgetBreach::Events { .. } => {
                    BudgetBreach::Events { events: budget.max_events + 1 }
                }
                BudgetBreach::Nodes { .. } => BudgetBreach::Nodes { nodes: budget.max_nodes + 1 },
                other => other,
            })
        })?;
        let room = budget.max_depth.saturating_sub(self.stack.len());
        if kept.height > room {
            return Err(self.too_deep(kept, room, place));
        }
        let recorded = self
            .recorded(self.open_anchors, kept.copy.events, kept.copy.owned_bytes)
            .map_err(|b| {
                breach(match b {
                    BudgetBreach::RecordedAnchorEvents { .. } => {
                        BudgetBreach::RecordedAnchorEvents {
                            recorded_anchor_events: budget.max_recorded_anchor_events + 1,
                        }
                    }
                    other => other,
                })
            })?;
        let span = span_of(place);
        let height = kept.height;
        if self.slot() == Slot::Key {
            let (name, not_a_name) = kept.key.clone();
            let merge_key = kept.merge_key;
            self.copied(tally, recorded, height);
            self.set_key(Key { name, span, not_a_name }, merge_key);
            return Ok(());
        }
        let unmergeable = (self.slot() == Slot::Merge)
            .then(|| unmergeable(&kept.node).map(|node| self.error_at_node(node, MERGE_VALUE)))
            .flatten();
        let node = placed_at(&kept.node, span);
        self.copied(tally, recorded, height);
        if let Some(error) = unmergeable {
            self.fail(error)?;
        }
        self.deliver(node);
        Ok(())
    }

    /// Takes an alias's copy into the counts and its parent's height.
    fn copied(&mut self, tally: Tally, recorded: (usize, usize), height: usize) {
        self.tally = tally;
        (self.recorded_events, self.recorded_bytes) = recorded;
        if let Some(parent) = self.stack.last_mut() {
            parent.height = parent.height.max(height);
        }
    }

    /// An alias whose copy would nest deeper than the budget, `room` levels left: named at
    /// the copied collection that goes one level too deep, as serde-saphyr named it, which
    /// inside a key was where the node is defined.
    fn too_deep(&self, kept: &Anchor, room: usize, place: &Place) -> Diagnostic {
        let breach = BudgetBreach::Depth { depth: self.budget.max_depth + 1 };
        let deep = nested(&kept.node, room + 1).unwrap_or(&kept.node);
        if self.slot() == Slot::Key || self.stack.last().is_some_and(|frame| frame.in_key) {
            self.alias_breach(None, deep, &place.start, breach)
        } else {
            let inner = (deep.span != kept.node.span).then_some(deep);
            self.alias_breach(inner, &kept.node, &place.start, breach)
        }
    }

    fn set_key(&mut self, key: Key, merge_key: bool) {
        if let Some(Frame { open: Open::Map { next, .. }, .. }) = self.stack.last_mut() {
            *next = if merge_key { Next::Merge } else { Next::Value(key) };
        }
    }

    /// Puts a finished node in its place: the document's, a list's, a mapping's key (a list
    /// or mapping as a key is named for what it is) or value, or a merge key's value.
    fn deliver(&mut self, node: Node) {
        match self.stack.last_mut() {
            None => self.root = Some(node),
            Some(Frame { open: Open::List { items, .. }, .. }) => items.push(node),
            Some(Frame { open: Open::Map { entries, next, merged }, .. }) => {
                match std::mem::replace(next, Next::Key) {
                    Next::Key => {
                        let what = node.value.describe();
                        *next = Next::Value(Key {
                            name: what.to_string(),
                            span: node.span,
                            not_a_name: Some(what),
                        });
                    }
                    Next::Value(key) => entries.push((key, node)),
                    Next::Merge => merge_entries(node, merged),
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn entries(source: &str) -> Vec<(Key, Node)> {
        match parse_document(source).unwrap().value {
            Value::Map(entries) => entries,
            other => panic!("expected a mapping, got {other:?}"),
        }
    }

    fn items(source: &str) -> Vec<Value> {
        match parse_document(source).unwrap().value {
            Value::List(items) => items.into_iter().map(|node| node.value).collect(),
            other => panic!("expected a list, got {other:?}"),
        }
    }

    fn message(source: &str) -> String {
        let error = parse_document(source).unwrap_err();
        assert_eq!(error.kind, ErrorKind::YamlSyntax);
        error.message
    }

    fn text(value: &str) -> Value {
        Value::String(value.to_string())
    }

    #[test]
    fn nodes_know_their_byte_ranges() {
        let source = "name: foo\nlist: [1, 2.5]\n";
        let node = parse_document(source).unwrap();
        let Value::Map(entries) = node.value else { panic!("expected a map") };
        assert_eq!(entries[0].0.name, "name");
        assert_eq!(entries[0].0.span, Span::new(0, 4));
        assert_eq!(entries[0].1.span, Span::new(6, 3));
        let Value::List(items) = &entries[1].1.value else { panic!("expected a list") };
        assert_eq!(items[1].value, Value::Number(2.5));
        assert_eq!(&source[items[1].span.offset..][..items[1].span.len], "2.5");
    }

    #[test]
    fn spans_count_bytes_after_text_that_is_not_ascii() {
        // "# φ₁ угол\n" is 17 bytes: φ, у, г, о, л take two each and ₁ three.
        let source = "# φ₁ угол\nname: φ\nlist: [α, 2]\n";
        let entries = entries(source);
        assert_eq!(entries[0].0.span, Span::new(17, 4));
        assert_eq!(entries[0].1.span, Span::new(23, 2));
        let Value::List(items) = &entries[1].1.value else { panic!("expected a list") };
        // "list: [" starts at 26, so α is at 33 and, after ", ", 2 at 37.
        assert_eq!(items[0].span, Span::new(33, 2));
        assert_eq!(items[1].span, Span::new(37, 1));
        assert_eq!(&source[37..38], "2");
    }

    #[test]
    fn one_letter_names_are_not_yaml_1_1_booleans() {
        let node = parse_document("normal: N\nat: [x, y]\nflag: true\n").unwrap();
        let Value::Map(entries) = node.value else { panic!("expected a map") };
        assert_eq!(entries[0].1.value, Value::String("N".into()));
        let Value::List(items) = &entries[1].1.value else { panic!("expected a list") };
        assert_eq!(items[1].value, Value::String("y".into()));
        assert_eq!(entries[2].1.value, Value::Bool(true));
    }

    #[test]
    fn null_is_empty_a_tilde_or_null_in_three_cases_when_plain() {
        let values = items("[~, null, Null, NULL, nULL, '', \"~\", !!null ~, !!str ~, !!str]");
        let expected = [
            Value::Null,
            Value::Null,
            Value::Null,
            Value::Null,
            text("nULL"),
            text(""),
            text("~"),
            Value::Null,
            text("~"),
            text(""),
        ];
        assert_eq!(values, expected);
        // A key without a value has an empty one, placed at the colon.
        let entries = entries("a:\nb: 1\n");
        assert_eq!(entries[0].1.value, Value::Null);
        assert_eq!(entries[0].1.span, Span::new(1, 0));
        assert_eq!(
            message("a: !!null x"),
            "invalid YAML: unexpected value for unit at line 1, column 11"
        );
    }

    #[test]
    fn booleans_are_yaml_1_2_only() {
        let values = items("[true, True, TRUE, false, False, FALSE, tRUE, yes, no, on, off, y, n]");
        assert_eq!(values[..6], [true, true, true, false, false, false].map(Value::Bool));
        let spelled = ["tRUE", "yes", "no", "on", "off", "y", "n"];
        assert_eq!(values[6..], spelled.map(text));
        assert_eq!(
            message("a: !!bool yes"),
            "invalid YAML: invalid boolean (strict mode expects true/false) at line 1, column 11"
        );
    }

    #[test]
    fn integers_take_signs_radix_prefixes_and_underscores() {
        let values =
            items("[0, +7, -7, 0x1F, 0X1f, -0x10, 0o17, 0b101, 1_000, 0x, 0x_1, 1__0, _1, 1_]");
        let numbers = [0.0, 7.0, -7.0, 31.0, 31.0, -16.0, 15.0, 5.0, 1000.0];
        assert_eq!(values[..9], numbers.map(Value::Number));
        assert_eq!(values[9..], ["0x", "0x_1", "1__0", "_1", "1_"].map(text));
        // `-0` is the integer 0, positive; `-0.0` is the float, negative.
        let zeros = items("[-0, -0.0]");
        let [Value::Number(integer), Value::Number(float)] = zeros[..] else { panic!("{zeros:?}") };
        assert!(integer.is_sign_positive() && float.is_sign_negative());
    }

    #[test]
    fn a_leading_zero_or_more_than_128_bits_make_a_decimal_a_float() {
        // 41 nines, past u128 (39 digits): the nearest f64 is 1e41.
        let zeros = "0".repeat(41);
        let values = items(&format!("[010, -010, {}, 1_{zeros}]", "9".repeat(41)));
        assert_eq!(values[..3], [10.0, -10.0, 1e41].map(Value::Number));
        // With `_` it stays text rather than lose digits.
        assert_eq!(values[3], text(&format!("1_{zeros}")));
        // A key keeps an integer's digits, which the f64 of a value would round.
        let keys = entries(
            "340282366920938463463374607431768211455: a\n\
             -170141183460469231731687303715884105728: b\n",
        );
        assert_eq!(keys[0].0.name, "340282366920938463463374607431768211455");
        assert_eq!(keys[1].0.name, "-170141183460469231731687303715884105728");
        assert_eq!(keys[0].0.not_a_name, Some("a number"));
    }

    #[test]
    fn floats_are_read_as_yaml_1_2_spells_them() {
        let values = items(
            "[1e3, 1E3, .5, -.5, +.5, 5., 1.5e-3, 1e-999, inf, nan, infinity, -.nan, +.NaN, 1.2.3, e5]",
        );
        let numbers = [1000.0, 1000.0, 0.5, -0.5, 0.5, 5.0, 0.0015, 0.0];
        assert_eq!(values[..8], numbers.map(Value::Number));
        let spelled = ["inf", "nan", "infinity", "-.nan", "+.NaN", "1.2.3", "e5"];
        assert_eq!(values[8..], spelled.map(text));
    }

    #[test]
    fn non_finite_floats_are_refused_unless_kept() {
        for (source, spelled, column) in [
            ("a: .inf", ".inf", 4),
            ("a: [1, -.INF]", "-.INF", 8),
            ("a: 1e999", "1e999", 4),
            ("a: !!float .nan", ".nan", 12),
        ] {
            assert_eq!(
                message(source),
                format!(
                    "invalid YAML: non-finite float `{spelled}` rejected by the configured \
                     policy at line 1, column {column}"
                )
            );
        }
        let kept =
            parse_with_non_finite_numbers("[.inf, -.Inf, .NaN, 1e999, -1e999, !!float -.nan]");
        let Value::List(items) = kept.unwrap().value else { panic!("expected a list") };
        let numbers: Vec<f64> = items
            .iter()
            .map(|node| match node.value {
                Value::Number(x) => x,
                ref other => panic!("{other:?}"),
            })
            .collect();
        assert_eq!(numbers[..2], [f64::INFINITY, f64::NEG_INFINITY]);
        assert!(numbers[2].is_nan());
        assert_eq!(numbers[3..5], [f64::INFINITY, f64::NEG_INFINITY]);
        assert!(numbers[5].is_nan() && numbers[5].is_sign_negative());
    }

    #[test]
    fn quoted_and_block_scalars_are_strings() {
        let source = "a: \"1\"\nb: 'true'\nc: |\n  3\nd: >-\n  1e3\n   x\ne: \"tab\\there\"\n";
        let values: Vec<Value> = entries(source).into_iter().map(|(_, node)| node.value).collect();
        assert_eq!(values, ["1", "true", "3\n", "1e3\n x", "tab\there"].map(text));
    }

    #[test]
    fn core_tags_decide_a_scalars_type() {
        let values = items(
            "[!!str 1, !!str true, !!int \"12\", !!int -0x10, !!float 3, !!float \"2.5\", \
             !!bool \"false\", ! 12, !foo 12, !foo '12', !!binary aGVsbG8=]",
        );
        let expected = [
            text("1"),
            text("true"),
            Value::Number(12.0),
            Value::Number(-16.0),
            Value::Number(3.0),
            Value::Number(2.5),
            Value::Bool(false),
            text("12"),
            Value::Number(12.0),
            text("12"),
            text("hello"),
        ];
        assert_eq!(values, expected);
        for (source, error) in [
            ("a: !!int 1.5", "invalid u128 at line 1, column 10"),
            ("a: !!int -x", "invalid i128 at line 1, column 10"),
            ("a: !!float x", "invalid floating point at line 1, column 12"),
            ("a: !!binary aGVsbG8", "invalid !!binary base64 at line 1, column 13"),
            ("a: !!str [x]", "unsupported tag `!!str` at line 1, column 10"),
            ("a: !!seq {b: 1}", "unsupported tag `!!seq` at line 1, column 10"),
        ] {
            assert_eq!(message(source), format!("invalid YAML: {error}"));
        }
    }

    #[test]
    fn keys_that_are_not_strings_are_kept_with_their_type() {
        let node = parse_document("1: a\ntrue: b\n~: c\n[x, y]: d\n{k: v}: e\nname: f\n").unwrap();
        let Value::Map(entries) = node.value else { panic!("expected a map") };
        let types: Vec<Option<&str>> = entries.iter().map(|(key, _)| key.not_a_name).collect();
        assert_eq!(
            types,
            [
                Some("a number"),
                Some("a boolean"),
                Some("nothing (null)"),
                Some("a list"),
                Some("a mapping"),
                None
            ]
        );
        assert_eq!(entries[0].0.name, "1");
    }

    #[test]
    fn number_keys_are_named_by_their_value() {
        let source = "0x10: a\n1.50: b\n1e3: c\n\"0x10\": d\nTrue: e\n";
        let names: Vec<String> = entries(source).into_iter().map(|(key, _)| key.name).collect();
        assert_eq!(names, ["16", "1.5", "1000", "0x10", "true"]);
    }

    #[test]
    fn duplicate_keys_are_kept_for_the_reader() {
        let node = parse_document("a: 1\na: 2\n").unwrap();
        let Value::Map(entries) = node.value else { panic!("expected a map") };
        assert_eq!(entries.len(), 2);
    }

    #[test]
    fn an_alias_is_a_copy_of_its_anchor_placed_at_the_alias() {
        let entries = entries("a: &x {k: [v]}\nb: *x\n");
        assert_eq!(entries[0].1.span, Span::new(6, 1));
        // "*x" is at 18, two bytes: every node of the copy, and its keys, are placed there.
        let at = Span::new(18, 2);
        let copy = &entries[1].1;
        assert_eq!(copy.span, at);
        let Value::Map(copied) = &copy.value else { panic!("expected a map") };
        assert_eq!((copied[0].0.name.as_str(), copied[0].0.span), ("k", at));
        assert_eq!(copied[0].1.span, at);
        let Value::List(list) = &copied[0].1.value else { panic!("expected a list") };
        assert_eq!(list[0], Node { value: text("v"), span: at });
        // An alias as a key keeps the anchored key's name and type.
        let keys = self::entries("&k 16: a\n*k : b\n");
        assert_eq!((keys[1].0.name.as_str(), keys[1].0.not_a_name), ("16", Some("a number")));
        assert_eq!(keys[1].0.span, Span::new(9, 2));
    }

    #[test]
    fn an_alias_inside_its_own_anchor_is_refused() {
        assert_eq!(
            message("a: &r [1, *r]"),
            "invalid YAML: recursive references require weak recursion types at line 1, column 11"
        );
        assert_eq!(
            message("a: *nope"),
            "invalid YAML: alias references unknown anchor at line 1, column 4"
        );
    }

    #[test]
    fn an_alias_bomb_is_refused_at_the_alias_that_passes_the_node_budget() {
        // With a budget of 2,000 nodes: the anchored list is 11 nodes and the document before
        // the aliases 15 (the mapping, two keys, two lists, 10 items), so the 181st alias
        // passes the budget (15 + 181 × 11 = 2,006), at column 5 + 4 × 180, before it is copied.
        let mut budget = budget();
        budget.max_nodes = 2_000;
        let source = format!("a: &a [{}]\nb: [{}]\n", ["x"; 10].join(", "), ["*a"; 300].join(", "));
        let error = Builder::new(&source, false, budget).build().unwrap_err();
        assert_eq!(
            error.message,
            "invalid YAML: budget breached: Nodes { nodes: 2001 } (defined at line 1, column 7) \
             (used at line 2, column 725)"
        );
        assert_eq!(error.span, Span::new(source.find('\n').unwrap() + 725, 0));
        // Nested anchors are refused by the budget for the copies kept of anchored nodes,
        // before a billion nodes are built.
        let mut laughs = String::from("a0: &a0 [x, x, x, x, x, x, x, x, x, x]\n");
        for level in 1..10 {
            let aliases = vec![format!("*a{}", level - 1); 10].join(", ");
            laughs.push_str(&format!("a{level}: &a{level} [{aliases}]\n"));
        }
        let refused = message(&laughs);
        assert!(refused.starts_with("invalid YAML: budget breached: RecordedAnchorEvents"));
    }

    #[test]
    fn nesting_is_limited_to_64_levels_without_recursion() {
        let nested = |levels: usize| format!("{}1{}", "[".repeat(levels), "]".repeat(levels));
        assert!(parse_document(&nested(64)).is_ok());
        assert_eq!(
            message(&nested(65)),
            "invalid YAML: budget breached: Depth { depth: 65 } at line 1, column 65"
        );
        // Unclosed, the parser's own limit of 255 open brackets is met first.
        assert_eq!(
            message(&"[".repeat(100_000)),
            "invalid YAML: recursion limit exceeded at line 1, column 256"
        );
        // An alias is as deep as the copy it places: 60 levels under the mapping and 4 lists
        // go one level too deep at the 60th, the anchored list's 60th `[` (column 66).
        let source = format!("a: &d {}\nb: [[[[*d]]]]\n", nested(60));
        assert_eq!(
            message(&source),
            "invalid YAML: budget breached: Depth { depth: 65 } at line 1, column 66 \
             (defined at line 1, column 7) (used at line 2, column 8)"
        );
    }

    #[test]
    fn merge_keys_add_the_entries_the_mapping_does_not_have() {
        let source = "base: &b {x: 1, y: 2}\nd:\n  <<: *b\n  y: 3\ne:\n  <<: [{z: 0}, *b]\n";
        let entries = entries(source);
        let Value::Map(d) = &entries[1].1.value else { panic!("expected a map") };
        let read: Vec<(&str, &Value)> =
            d.iter().map(|(key, node)| (key.name.as_str(), &node.value)).collect();
        assert_eq!(read, [("y", &Value::Number(3.0)), ("x", &Value::Number(1.0))]);
        // The merged entry is placed at the alias ("*b" at 31).
        assert_eq!((d[1].0.span, d[1].1.span), (Span::new(31, 2), Span::new(31, 2)));
        let Value::Map(e) = &entries[2].1.value else { panic!("expected a map") };
        let names: Vec<&str> = e.iter().map(|(key, _)| key.name.as_str()).collect();
        assert_eq!(names, ["z", "x", "y"]);
        // An inline mapping's entries are placed at the mapping ("{" at 51).
        assert_eq!((e[0].0.span, e[0].1.span), (Span::new(51, 1), Span::new(51, 1)));
        assert_eq!(
            message("d:\n  <<: [1]\n"),
            "invalid YAML: YAML merge value must be mapping or sequence of mappings at line 2, \
             column 8"
        );
        // A quoted "<<" is an ordinary key.
        let quoted = self::entries("d: {\"<<\": {a: 1}}\n");
        let Value::Map(d) = &quoted[0].1.value else { panic!("expected a map") };
        assert_eq!(d[0].0.name, "<<");
    }

    #[test]
    fn a_document_without_content_is_null_where_it_ends() {
        assert_eq!(parse_document("").unwrap(), Node { value: Value::Null, span: Span::new(0, 0) });
        let comment = "# only a comment";
        assert_eq!(parse_document(comment).unwrap().span, Span::new(comment.len(), 0));
        let explicit = parse_document("---").unwrap();
        assert_eq!(explicit, Node { value: Value::Null, span: Span::new(3, 0) });
    }

    #[test]
    fn a_second_document_is_refused() {
        let error = parse_document("a: 1\n---\nb: 2\n").unwrap_err();
        assert_eq!(
            error.message,
            "invalid YAML: multiple YAML documents detected; use from_str_multiple or \
             from_str_multiple_with_options at line 3, column 1"
        );
        assert_eq!(error.span, Span::new(9, 0));
        assert!(parse_document("a: 1\n...\n").is_ok());
    }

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
