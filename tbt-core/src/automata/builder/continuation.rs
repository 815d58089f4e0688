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

    /// The same continuation, with `events` happening first on every branch.
    pub(super) fn tagged(&self, events: &[EdgeEvent]) -> Continuation {
        match self {
            Continuation::Go(Arrival { location, updates, reply, events: more }) => Continuation::Go(Arrival {
                location: *location,
                updates: updates.clone(),
                reply: *reply,
                events: events.iter().chain(more).copied().collect(),
            }),
            Continuation::Split { condition, yes, no } => Continuation::Split {
                condition: *condition,
                yes: Rc::new(yes.tagged(events)),
                no: Rc::new(no.tagged(events)),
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

    /// The exits of a child whose decision `v` makes `id` decide `v` too.
    pub(super) fn deciding(&self, id: NodeId) -> Exits {
        Exits {
            success: self.success.tagged(&[EdgeEvent::Decide(id, Ternary::Success)]),
            failure: self.failure.tagged(&[EdgeEvent::Decide(id, Ternary::Failure)]),
            expiries: self.expiries.clone(),
            running: self.running,
        }
    }

    /// The exits of the child of `Not` node `id`.
    pub(super) fn swapped(&self, id: NodeId) -> Exits {
        Exits {
            success: self.failure.tagged(&[EdgeEvent::Decide(id, Ternary::Failure)]),
            failure: self.success.tagged(&[EdgeEvent::Decide(id, Ternary::Success)]),
            expiries: self.expiries.clone(),
            running: self.running,
        }
    }
}
