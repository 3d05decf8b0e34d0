//! The counts the parser's budget limits (events, nodes, bytes of text), for the document so
//! far and for an anchored node, whose aliases each add its counts again.

use granit_parser::Tag;
use serde_saphyr::budget::{Budget, BudgetBreach};

/// Counts of what the budget limits, for the document so far or for an anchored node, which
/// each alias of it adds again.
#[derive(Debug, Clone, Copy, Default)]
pub(super) struct Tally {
    pub(super) events: usize,
    pub(super) nodes: usize,
    pub(super) containers: usize,
    pub(super) scalar_bytes: usize,
    /// The bytes serde-saphyr copied (its owned strings) when it recorded an event for an
    /// anchor.
    pub(super) owned_bytes: usize,
}

/// `count` with `amount` added, or the budget breach `breach` past `limit`.
pub(super) fn charge(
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
    pub(super) fn plus(self, more: Tally, budget: &Budget) -> Result<Tally, BudgetBreach> {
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
    pub(super) fn since(self, start: Tally) -> Tally {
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

/// The length serde-saphyr charges for a tag against the scalar bytes.
pub(super) fn tag_bytes(tag: Option<&Tag>) -> usize {
    tag.map_or(0, |tag| {
        let (handle, suffix) = tag.parts();
        handle.len() + suffix.len()
    })
}
