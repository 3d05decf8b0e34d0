//! The stack machine that builds the tree from the parser's events: a frame per open list or
//! mapping and no recursion, every event and node charged to the budgets as it comes, and
//! each node put in its place when it ends (the document's, a list's item, a mapping's key
//! or value, or a merge key's value).

use super::anchors::{Anchor, recorded_tag_bytes};
use super::merge::{MERGE_VALUE, merge_entries, with_merged};
use super::resolve::{Scalar, is_null, resolve};
use super::tags::{Shape, TagKind};
use super::tally::{Tally, tag_bytes};
use super::{Key, Node, Value};
use crate::diagnostic::{Diagnostic, Span};
use granit_parser::{Event, Parser, ScalarStyle, Span as Place, Tag};
use serde_saphyr::budget::{Budget, BudgetBreach};
use std::borrow::Cow;

/// A node's place, which the innermost open collection decides.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(super) enum Slot {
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

/// An open list or mapping.
pub(super) struct Frame {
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
    pub(super) height: usize,
    /// Whether the collection is a mapping's key or inside one.
    pub(super) in_key: bool,
}

/// The stack machine: parser events in, the document's tree out.
pub(super) struct Builder<'s> {
    pub(super) source: &'s str,
    keep_non_finite: bool,
    pub(super) budget: Budget,
    pub(super) stack: Vec<Frame>,
    root: Option<Node>,
    /// Indexed by the parser's anchor ids; `None` for an anchor whose node is still open.
    pub(super) anchors: Vec<Option<Anchor>>,
    pub(super) tally: Tally,
    /// The anchored collections open, into each of which serde-saphyr recorded every event.
    pub(super) open_anchors: usize,
    /// Those recorded events, and their copied bytes.
    pub(super) recorded_events: usize,
    pub(super) recorded_bytes: usize,
    /// The nodes the aliases have copied, in all, against [`super::anchors::MAX_ALIAS_NODES`].
    pub(super) alias_nodes: usize,
    /// The first error in reading the nodes of a list or mapping that is a key, which
    /// serde-saphyr met when it read the key it had recorded whole, after its end.
    in_key_error: Option<Diagnostic>,
}

/// The byte range of a parser span, whose markers count characters and, for a string's
/// parser, bytes too.
pub(super) fn span_of(place: &Place) -> Span {
    let start = place.start.byte_offset().unwrap_or(0);
    Span::new(start, place.end.byte_offset().unwrap_or(start).saturating_sub(start))
}

impl<'s> Builder<'s> {
    pub(super) fn new(source: &'s str, keep_non_finite: bool, budget: Budget) -> Builder<'s> {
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
            alias_nodes: 0,
            in_key_error: None,
        }
    }

    pub(super) fn build(mut self) -> Result<Node, Diagnostic> {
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

    pub(super) fn slot(&self) -> Slot {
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
            match resolve(text, style, kind, self.keep_non_finite) {
                Ok(scalar) => scalar,
                Err(message) => {
                    self.fail(self.error(&place.start, message))?;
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
    pub(super) fn fail(&mut self, error: Diagnostic) -> Result<(), Diagnostic> {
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

    pub(super) fn set_key(&mut self, key: Key, merge_key: bool) {
        if let Some(Frame { open: Open::Map { next, .. }, .. }) = self.stack.last_mut() {
            *next = if merge_key { Next::Merge } else { Next::Value(key) };
        }
    }

    /// Puts a finished node in its place: the document's, a list's, a mapping's key (a list
    /// or mapping as a key is named for what it is) or value, or a merge key's value.
    pub(super) fn deliver(&mut self, node: Node) {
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
    use crate::diagnostic::Span;
    use crate::tree::testing::{entries, message};
    use crate::tree::{Node, Value, parse_document};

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
    fn duplicate_keys_are_kept_for_the_reader() {
        let node = parse_document("a: 1\na: 2\n").unwrap();
        let Value::Map(entries) = node.value else { panic!("expected a map") };
        assert_eq!(entries.len(), 2);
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
}
