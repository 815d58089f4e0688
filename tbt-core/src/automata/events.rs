//! What the edges of a network mean for the statuses of the tree's nodes.
//!
//! The builder records, beside the network, which nodes every edge starts
//! and decides ([`EdgeEvent`]); the network's semantics never reads them. A
//! simulation replays them to report node statuses as the monitor does, and
//! a check can ask about single nodes with them.

use crate::ternary::Ternary;
use crate::tree::NodeId;

/// What taking an edge means for the statuses of the tree's nodes
/// (SEMANTICS.md 4): kept beside the network, never read by its semantics.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[non_exhaustive]
pub enum EdgeEvent {
    /// The node starts (its subtree is reset to idle first: a restart reports
    /// the current attempt).
    Start(NodeId),
    /// The node decides; its descendants still running are halted.
    Decide(NodeId, Ternary),
}

/// The events of every edge: `events[template][edge]` lists, in order, what
/// taking edge `edge` of [`Nta::templates`](super::Nta::templates)`[template]`
/// means for the tree.
pub type EdgeEvents = Vec<Vec<Vec<EdgeEvent>>>;
