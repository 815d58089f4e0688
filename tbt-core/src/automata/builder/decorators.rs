//! Timeout, Retry and Repeat: a clock or a counter in the template of their
//! child, and the child's exits rewired.
//!
//! `Timeout[b]` resets its clock at its start; the child's success counts
//! only within `b`, and the child ending an observation still running after
//! `b` fails the Timeout. `Retry[n]` / `Repeat[n]` (`n >= 2`) count finished
//! attempts and restart the child at the same observation, unless the
//! attempt started at this very observation (a fresh one would decide the
//! same), or it was the last.

use super::Builder;
use super::continuation::{Arrival, Continuation, Exits};
use super::template::TemplateBuilder;
use crate::automata::guards::negate;
use crate::automata::model::*;
use crate::automata::{AutomataError, Limit};
use crate::tree::{NodeId, NodeKind};

/// The clock of a Timeout and its bound in ticks.
#[derive(Clone, Copy, Debug)]
pub(super) struct TimeoutClock {
    /// Reset when the Timeout starts.
    pub clock: ClockId,
    /// The bound in ticks.
    pub bound: i64,
}

/// The attempt counter of a Retry or Repeat with `n >= 2` attempts.
#[derive(Clone, Copy, Debug)]
pub(super) struct AttemptCounter {
    /// Finished attempts, `0..=n-1`.
    pub count: VarId,
    /// Reset at every attempt: `0` while the attempt started at this observation.
    pub clock: ClockId,
    /// `n - 1`: the count at which the last attempt runs.
    pub last: i64,
}

impl AttemptCounter {
    /// The updates of the node's start: no attempt finished, the clock reset.
    pub(super) fn first_attempt(&self) -> [Update; 2] {
        [Update::Int { var: self.count, op: AssignOp::Set, value: 0 }, Update::ResetClock(self.clock)]
    }
}

impl Builder<'_> {
    /// The clock of Timeout `id` with bound `bound`.
    pub(super) fn allocate_timeout(&mut self, id: NodeId, bound: f64) -> Result<TimeoutClock, AutomataError> {
        let bound = self.ticks(bound, || format!("{id}: timeout bound"))?;
        let clock = self.clock("to_", &self.node_name(id));
        Ok(TimeoutClock { clock, bound })
    }

    /// The counter of Retry or Repeat `id` with `attempts >= 2`.
    pub(super) fn allocate_attempts(&mut self, id: NodeId, attempts: u64) -> Result<AttemptCounter, AutomataError> {
        let last = i64::try_from(attempts - 1)
            .map_err(|_| AutomataError::TooLarge(Limit::Count { node: id, count: attempts }))?;
        let base = self.node_name(id);
        let count = self.var(&format!("r_{base}"), VarKind::Int { min: 0, max: last, init: 0 });
        Ok(AttemptCounter { count, clock: self.clock("z_", &base), last })
    }

    /// A Timeout: the child's success counts within the bound, and an
    /// expiry check on every observation the child ends still running.
    pub(super) fn wire_timeout(
        &mut self,
        template: &mut TemplateBuilder,
        id: NodeId,
        timeout: TimeoutClock,
        exits: &Exits,
    ) -> Result<(), AutomataError> {
        let within = Constraint::Clock(ClockConstraint { clock: timeout.clock, op: CmpOp::Le, bound: timeout.bound });
        let own = exits.deciding(id, self.records_events);
        let mut child_exits = own.clone();
        child_exits.success = Continuation::split(within, own.success.clone(), own.failure.clone());
        child_exits.expiries.push((negate(within), own.failure.clone()));
        let child = self.tree.node(id).children()[0];
        self.wire(template, child, &child_exits)
    }

    /// A Retry (restart on failure) or Repeat (restart on success).
    pub(super) fn wire_attempts(
        &mut self,
        template: &mut TemplateBuilder,
        id: NodeId,
        attempts: AttemptCounter,
        exits: &Exits,
    ) -> Result<(), AutomataError> {
        let node = self.tree.node(id);
        let retry = matches!(node.kind(), NodeKind::Retry(_));
        let child = node.children()[0];
        let own = exits.deciding(id, self.records_events);
        let (location, mut updates, events) = self.start(child);
        updates.splice(
            0..0,
            [Update::Int { var: attempts.count, op: AssignOp::Add, value: 1 }, Update::ResetClock(attempts.clock)],
        );
        let again = Continuation::Go(Arrival { location, updates, reply: None, events });
        let give_up = if retry { own.failure.clone() } else { own.success.clone() };
        let was_last = Constraint::Int { var: attempts.count, op: CmpOp::Ge, rhs: IntTerm::Const(attempts.last) };
        let started_here = Constraint::Clock(ClockConstraint { clock: attempts.clock, op: CmpOp::Eq, bound: 0 });
        let counted = Continuation::split(was_last, give_up.clone(), again);
        let on_end = Continuation::split(started_here, give_up, counted);
        let child_exits =
            if retry { Exits { failure: on_end, ..own.clone() } } else { Exits { success: on_end, ..own.clone() } };
        self.wire(template, child, &child_exits)
    }
}
