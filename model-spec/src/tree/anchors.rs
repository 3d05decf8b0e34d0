//! Anchors and aliases. An anchored node is kept with what it counted; an alias is a copy of
//! it placed at the alias, charged to the budgets as serde-saphyr charged its replay of the
//! anchor's events, before anything is copied, so that an alias bomb is refused at the alias
//! that would pass a budget without being expanded. The events serde-saphyr recorded into
//! every open anchor, and the bytes it copied into them, are counted here too, and so are
//! the nodes the aliases copy in all, which the tree limits to [`MAX_ALIAS_NODES`].

use super::builder::{Builder, Slot, span_of};
use super::merge::{MERGE_VALUE, unmergeable};
use super::resolve::Scalar;
use super::tally::{Tally, charge};
use super::{Key, Node, Value};
use crate::diagnostic::{Diagnostic, Span};
use granit_parser::{Span as Place, Tag};
use serde_saphyr::budget::BudgetBreach;
use std::fmt;

/// The most nodes the aliases of a document may copy in all, each alias counting the nodes
/// of the node it copies as the node budget counts them (a mapping's keys among them).
///
/// A small file must not expand into a tree far larger than a file of the size limit
/// ([`crate::load::MAX_FILE_BYTES`]) written out would be. The node budget alone bounds the
/// copies only by what such a file could hold (some 8.4 million nodes), so that a file of a
/// few hundred bytes could make a tree of 8 million nodes, about 660 MB. A million nodes,
/// some 80 MB, is far more than a model repeats through aliases, and is where serde-saphyr
/// stopped (a million replayed events).
pub(super) const MAX_ALIAS_NODES: usize = 1_000_000;

/// The breach of [`MAX_ALIAS_NODES`], named in the style of serde-saphyr's budget breaches:
/// the nodes the aliases would copy in all with the one refused.
struct AliasNodes {
    alias_nodes: usize,
}

impl fmt::Debug for AliasNodes {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.debug_struct("AliasNodes").field("alias_nodes", &self.alias_nodes).finish()
    }
}

/// An anchored node, kept for its aliases.
pub(super) struct Anchor {
    pub(super) node: Node,
    /// The node as a key: its name, and what it is when not a string.
    pub(super) key: (String, Option<&'static str>),
    /// Whether the node is a merge key (`<<`) when an alias puts it in a key's place.
    pub(super) merge_key: bool,
    /// What an alias of it adds to the counts and the depth.
    pub(super) copy: Tally,
    pub(super) height: usize,
}

/// The bytes of a tag serde-saphyr copied when it recorded an event for an anchor: its
/// resolved spelling, and the one written when that differs.
pub(super) fn recorded_tag_bytes(tag: Option<&Tag>) -> usize {
    tag.map_or(0, |tag| {
        let (resolved, written) = (tag.to_string(), tag.original());
        resolved.len() + if written == resolved { 0 } else { written.len() }
    })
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

impl Builder<'_> {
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
    pub(super) fn record(
        &mut self,
        copies: usize,
        bytes: usize,
        place: &Place,
    ) -> Result<(), Diagnostic> {
        if copies > 0 {
            (self.recorded_events, self.recorded_bytes) =
                self.recorded(copies, 1, bytes).map_err(|b| self.breach(&place.start, b))?;
        }
        Ok(())
    }

    pub(super) fn keep(&mut self, anchor: usize, kept: Anchor) {
        if self.anchors.len() <= anchor {
            self.anchors.resize_with(anchor + 1, || None);
        }
        self.anchors[anchor] = Some(kept);
    }

    pub(super) fn alias(&mut self, anchor: usize, place: &Place) -> Result<(), Diagnostic> {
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
        let breach = |b: BudgetBreach| self.alias_breach(None, &kept.node, &place.start, b);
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
        // The tree's own limit, after serde-saphyr's budgets so that a copy breaking one of
        // those is reported as it reported it.
        let alias_nodes = self.alias_nodes.saturating_add(kept.copy.nodes);
        if alias_nodes > MAX_ALIAS_NODES {
            let breach = AliasNodes { alias_nodes };
            return Err(self.alias_breach(None, &kept.node, &place.start, breach));
        }
        let span = span_of(place);
        let height = kept.height;
        if self.slot() == Slot::Key {
            let (name, not_a_name) = kept.key.clone();
            let merge_key = kept.merge_key;
            self.copied(tally, recorded, alias_nodes, height);
            self.set_key(Key { name, span, not_a_name }, merge_key);
            return Ok(());
        }
        let unmergeable = (self.slot() == Slot::Merge)
            .then(|| unmergeable(&kept.node).map(|node| self.error_at_node(node, MERGE_VALUE)))
            .flatten();
        let node = placed_at(&kept.node, span);
        self.copied(tally, recorded, alias_nodes, height);
        if let Some(error) = unmergeable {
            self.fail(error)?;
        }
        self.deliver(node);
        Ok(())
    }

    /// Takes an alias's copy into the counts and its parent's height.
    fn copied(
        &mut self,
        tally: Tally,
        recorded: (usize, usize),
        alias_nodes: usize,
        height: usize,
    ) {
        self.tally = tally;
        (self.recorded_events, self.recorded_bytes) = recorded;
        self.alias_nodes = alias_nodes;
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
}

#[cfg(test)]
mod tests {
    use crate::diagnostic::{ErrorKind, Span};
    use crate::tree::builder::Builder;
    use crate::tree::testing::{entries, message, text};
    use crate::tree::{Node, Value, budget, parse_document};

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
    fn aliases_copy_a_million_nodes_at_most() {
        // `&s` is one node and `&a` 1,000 (the list and its 999 items); the 1,000 aliases of
        // `&a` copy 1,000 × 1,000 = 1,000,000 nodes, the limit, and the file is read.
        let items = ["x"; 999].join(", ");
        let at_limit = format!("s: &s x\na: &a [{items}]\nb: [{}]\n", ["*a"; 1_000].join(", "));
        let node = parse_document(&at_limit).unwrap();
        let Value::Map(entries) = node.value else { panic!("expected a map") };
        let Value::List(copies) = &entries[2].1.value else { panic!("expected a list") };
        assert_eq!(copies.len(), 1_000);
        assert!(copies.iter().all(|copy| matches!(&copy.value, Value::List(l) if l.len() == 999)));
        // One alias more, of `&s`, would copy 1,000,001: refused at it (line 4, column 4),
        // before it is copied, naming where `&s` is defined (line 1, column 7).
        let over = format!("{at_limit}c: *s\n");
        let error = parse_document(&over).unwrap_err();
        assert_eq!(error.kind, ErrorKind::YamlSyntax);
        assert_eq!(
            error.message,
            "invalid YAML: budget breached: AliasNodes { alias_nodes: 1000001 } (defined at \
             line 1, column 7) (used at line 4, column 4)"
        );
        assert_eq!(error.span, Span::new(over.rfind("*s").unwrap(), 0));
        // 329 bytes (lines of 39, 4 × 59 and 54) of nested anchors, which the node budget alone
        // let expand into 1,234,550 copied nodes, are refused with 901,217 copied: `&a0` is 11
        // nodes and each `&aN` 1 + 10 × the one before (111, 1,111, 11,111, and 111,111 for
        // `&a4`), their aliases copying 110 + 1,110 + 11,110 + 111,110 = 123,440; the aliases
        // of `&a4` add 111,111 each, the 8th passing the limit (123,440 + 8 × 111,111 =
        // 1,012,328) at line 6, column 5 + 5 × 7.
        let mut bomb = String::from("a0: &a0 [x, x, x, x, x, x, x, x, x, x]\n");
        for level in 1..5 {
            let aliases = vec![format!("*a{}", level - 1); 10].join(", ");
            bomb.push_str(&format!("a{level}: &a{level} [{aliases}]\n"));
        }
        bomb.push_str(&format!("b: [{}]\n", ["*a4"; 10].join(", ")));
        assert_eq!(bomb.len(), 329);
        assert_eq!(
            message(&bomb),
            "invalid YAML: budget breached: AliasNodes { alias_nodes: 1012328 } (defined at \
             line 5, column 9) (used at line 6, column 40)"
        );
    }
}
