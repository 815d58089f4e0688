//! Sequence, Selector and Not: composed inside their template by wiring
//! exits (Algorithm 1). They have no locations of their own.

use super::Builder;
use super::continuation::Exits;
use super::template::TemplateBuilder;
use crate::automata::AutomataError;
use crate::tree::{NodeId, NodeKind};

impl Builder<'_> {
    /// A Sequence: the success of child `i` starts child `i + 1`, the success
    /// of the last child is the Sequence's; every failure is the Sequence's.
    /// A Selector is the same with the exits swapped.
    pub(super) fn wire_sequence_or_selector(
        &mut self,
        template: &mut TemplateBuilder,
        id: NodeId,
        exits: &Exits,
    ) -> Result<(), AutomataError> {
        let node = self.tree.node(id);
        let sequence = matches!(node.kind(), NodeKind::Sequence);
        let children = node.children();
        let own = exits.deciding(id, self.records_events);
        for (i, &child) in children.iter().enumerate() {
            let next = if let Some(&following) = children.get(i + 1) {
                self.start_continuation(following)
            } else if sequence {
                own.success.clone()
            } else {
                own.failure.clone()
            };
            // The child's exits are `own` with one of them replaced (built
            // field by field: cloning `own` whole would copy the replaced
            // continuation only to drop it).
            let (success, failure) = if sequence { (next, own.failure.clone()) } else { (own.success.clone(), next) };
            let child_exits = Exits { success, failure, expiries: own.expiries.clone(), running: own.running };
            self.wire(template, child, &child_exits)?;
        }
        Ok(())
    }

    /// A Not: its child's exits swapped.
    pub(super) fn wire_not(
        &mut self,
        template: &mut TemplateBuilder,
        id: NodeId,
        exits: &Exits,
    ) -> Result<(), AutomataError> {
        let child = self.tree.node(id).children()[0];
        self.wire(template, child, &exits.swapped(id, self.records_events))
    }

    /// A node that is its only child (a single-child Parallel, a one-attempt
    /// Retry or Repeat): the child's decision is the node's.
    pub(super) fn wire_pass_through(
        &mut self,
        template: &mut TemplateBuilder,
        id: NodeId,
        exits: &Exits,
    ) -> Result<(), AutomataError> {
        let child = self.tree.node(id).children()[0];
        self.wire(template, child, &exits.deciding(id, self.records_events))
    }
}
