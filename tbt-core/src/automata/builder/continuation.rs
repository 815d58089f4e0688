//! Where the edges of a node lead: continuations, and the exits of a node.

use std::rc::Rc;

use crate::automata::events::EdgeEvent;
use crate::automata::model::{ChannelId, Constraint, LocationId, Update};
use crate::ternary::Ternary;
use crate::tree::NodeId;

/// Where an edge goes: a location (with updates applied on the way, and a reply
/// a child template owes its parallel parent when it ends processing there), or
/// a test that chooses between two continuations.
#[derive(Clone, Debug)]
pub(super) enum Continuation {
    /// To a location.
    Go(Arrival),
    /// To `yes` if `condition` holds, else to `no`.
    Split { condition: Constraint, yes: Rc<Continuation>, no: Rc<Continuation> },
}

/// Where a [`Continuation::Go`] arrives, and what happens on the way.
#[derive(Clone, Debug)]
pub(super) struct Arrival {
    /// The target location.
    pub location: LocationId,
    /// Updates applied on the way (after the edge's own).
    pub updates: Vec<Update>,
    /// The reply owed to a parallel parent on arrival.
    pub reply: Option<ChannelId>,
    /// What the edge means for the tree.
    pub events: Vec<EdgeEvent>,
}

impl Continuation {
    /// To `location`, with `updates` on the way.
    pub(super) fn go(location: LocationId, updates: Vec<Update>) -> Continuation {
        Continuation::Go(Arrival { location, updates, reply: None, events: vec![] })
    }

    /// To `yes` if `condition` holds, else to `no`.
    pub(super) fn split(condition: Constraint, yes: Continuation, no: Continuation) -> Continuation {
        Continuation::Split { condition, yes: Rc::new(yes), no: Rc::new(no) }
    }

    /// The same continuation, with `event` (if any) happening first on every
    /// branch; without an event (a builder that records none), the same
    /// continuation.
    pub(super) fn tagged(&self, event: Option<EdgeEvent>) -> Continuation {
        let Some(event) = event else { return self.clone() };
        match self {
            Continuation::Go(Arrival { location, updates, reply, events: more }) => Continuation::Go(Arrival {
                location: *location,
                updates: updates.clone(),
                reply: *reply,
                events: std::iter::once(event).chain(more.iter().copied()).collect(),
            }),
            Continuation::Split { condition, yes, no } => Continuation::Split {
                condition: *condition,
                yes: Rc::new(yes.tagged(Some(event))),
                no: Rc::new(no.tagged(Some(event))),
            },
        }
    }
}

/// The exits of a node being wired, and the checks that apply whenever it
/// ends processing an observation still running.
#[derive(Clone)]
pub(super) struct Exits {
    /// Where the node's success leads.
    pub success: Continuation,
    /// Where the node's failure leads.
    pub failure: Continuation,
    /// Enclosing timeouts (outermost first): if the condition holds when a
    /// node ends an observation still running, go to the continuation.
    pub expiries: Vec<(Constraint, Continuation)>,
    /// The reply owed when ending an observation still running (child templates).
    pub running: Option<ChannelId>,
}

impl Exits {
    /// Where a node that keeps running goes to wait in `location`: there,
    /// unless an enclosing timeout has expired.
    pub(super) fn wait(&self, location: LocationId, updates: Vec<Update>) -> Continuation {
        let mut next = Continuation::Go(Arrival { location, updates, reply: self.running, events: vec![] });
        for (condition, expired) in &self.expiries {
            next = Continuation::Split { condition: *condition, yes: Rc::new(expired.clone()), no: Rc::new(next) };
        }
        next
    }

    /// The exits of a child whose decision `v` makes `id` decide `v` too
    /// (recorded as events if `records`).
    pub(super) fn deciding(&self, id: NodeId, records: bool) -> Exits {
        Exits {
            success: self.success.tagged(decision(id, Ternary::Success, records)),
            failure: self.failure.tagged(decision(id, Ternary::Failure, records)),
            expiries: self.expiries.clone(),
            running: self.running,
        }
    }

    /// The exits of the child of `Not` node `id`.
    pub(super) fn swapped(&self, id: NodeId, records: bool) -> Exits {
        Exits {
            success: self.failure.tagged(decision(id, Ternary::Failure, records)),
            failure: self.success.tagged(decision(id, Ternary::Success, records)),
            expiries: self.expiries.clone(),
            running: self.running,
        }
    }
}

/// The event of `id` deciding `v`, if events are recorded.
pub(super) fn decision(id: NodeId, v: Ternary, records: bool) -> Option<EdgeEvent> {
    records.then_some(EdgeEvent::Decide(id, v))
}
