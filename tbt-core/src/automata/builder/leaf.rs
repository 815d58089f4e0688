//! A leaf in its template: the locations of its automaton (see the `leaf`
//! module of `automata`) and their edges.
//!
//! The entry is committed: the leaf processes the observation at which it
//! starts. Every waiting state of the leaf automaton is a pair of locations,
//! a normal `wait` location and a committed `step` location, woken by the
//! template's trigger; the step location reads the valuation and the clocks.

use std::borrow::Cow;
use std::rc::Rc;

use super::Builder;
use super::continuation::{Continuation, Exits, decision};
use super::template::TemplateBuilder;
use crate::automata::AutomataError;
use crate::automata::guards::negate;
use crate::automata::leaf::{ClockBound, LeafMachine, Outcome};
use crate::automata::model::*;
use crate::ternary::Ternary;
use crate::tree::NodeId;

/// The locations and clocks of one leaf. They are made one after the
/// other, so a few numbers say where they all are: the entry, then a
/// waiting location and its step location per waiting state; the hold
/// clocks in a row.
#[derive(Clone, Copy, Debug)]
pub(super) struct LeafLocations {
    /// The committed entry; waiting state `j` waits in `entry + 1 + 2j` and
    /// steps in the location after it.
    pub entry: LocationId,
    /// The leaf clock, reset at the start (if some atom is temporal).
    pub clock: Option<ClockId>,
    /// The clock of the first hold atom of the leaf (the others follow).
    first_hold: ClockId,
}

impl LeafLocations {
    /// The waiting location of waiting state `j` and its step location.
    fn wait(&self, j: usize) -> (LocationId, LocationId) {
        wait_after(self.entry, j)
    }

    /// The clock of hold atom `h`.
    fn hold(&self, h: usize) -> ClockId {
        ClockId(self.first_hold.0 + h as u32)
    }
}

/// The waiting and step locations of waiting state `j` of the leaf whose
/// entry is `entry`.
fn wait_after(entry: LocationId, j: usize) -> (LocationId, LocationId) {
    let wait = entry.0 + 1 + 2 * j as u32;
    (LocationId(wait), LocationId(wait + 1))
}

impl Builder<'_> {
    /// Allocates the locations and clocks of leaf `id`.
    pub(super) fn allocate_leaf(&mut self, template: &mut TemplateBuilder, id: NodeId) -> LeafLocations {
        let base = self.node_name(id);
        let (machine, _) = self.leaves[id.index()].as_ref().expect("leaves are compiled first");
        let states = machine.states.len();
        let timed = machine.timed;
        let holds = if states > 0 { machine.holds } else { 0 };
        let entry = template.location_joined(&base, "_entry", LocationKind::Committed, Some(id), LocationRole::Entry);
        for j in 0..states {
            let (wait, step): (Cow<str>, Cow<str>) = if states == 1 {
                ("_wait".into(), "_step".into())
            } else {
                (format!("_wait{j}").into(), format!("_step{j}").into())
            };
            let wait = template.location_joined(&base, &wait, LocationKind::Normal, Some(id), LocationRole::Wait);
            let step = template.location_joined(&base, &step, LocationKind::Committed, Some(id), LocationRole::Step);
            debug_assert_eq!((wait, step), wait_after(entry, j));
        }
        let clock = if timed && states > 0 { Some(self.clock("x_", &base)) } else { None };
        let first_hold = ClockId(self.clocks.len() as u32);
        for _ in 0..holds {
            self.clock("y_", &base);
        }
        LeafLocations { entry, clock, first_hold }
    }

    /// The edges of leaf `id`: from its entry, and from the step location of
    /// every waiting state.
    pub(super) fn wire_leaf(
        &mut self,
        template: &mut TemplateBuilder,
        id: NodeId,
        leaf: &LeafLocations,
        exits: &Exits,
    ) -> Result<(), AutomataError> {
        let (machine, props) = self.leaves[id.index()].as_ref().expect("compiled");
        let machine = Rc::clone(machine);
        let vars = props.iter().map(|p| self.prop_vars[p]).collect();
        let closing_now = closing_now(template);
        let success = Rc::new(exits.success.tagged(decision(id, Ternary::Success, self.records_events)));
        let failure = Rc::new(exits.failure.tagged(decision(id, Ternary::Failure, self.records_events)));
        let wiring =
            LeafWiring { builder: self, id, leaf, exits, machine: &machine, vars, closing_now, success, failure };
        for edge in &machine.entry {
            let next = wiring.target(edge.outcome, &edge.resets, true);
            template.emit(leaf.entry, Guard::new(wiring.literals(&edge.cube)), None, vec![], &next);
        }
        for (j, edges) in machine.states.iter().enumerate() {
            let (wait, step) = leaf.wait(j);
            template.wake(wait, step);
            // The end of the trace: decide with `open` false.
            template.emit(step, Guard::new([wiring.closing_now]), None, vec![], wiring.decided(machine.closed[j]));
            for edge in edges {
                let clock = leaf.clock.expect("a leaf with states has a clock");
                let mut guard = Guard::new([negate(wiring.closing_now)]);
                for &bound in &edge.clock {
                    guard.push(wiring.on(clock, bound)?);
                }
                for &(hold, bound) in &edge.holds {
                    guard.push(wiring.on(leaf.hold(hold), bound)?);
                }
                for literal in wiring.literals(&edge.cube) {
                    guard.push(literal);
                }
                template.emit(step, guard, None, vec![], &wiring.target(edge.outcome, &edge.resets, false));
            }
        }
        Ok(())
    }
}

/// The template's closing flag is set: the trace has ended.
fn closing_now(template: &TemplateBuilder) -> Constraint {
    Constraint::Bool { var: template.closing, value: true }
}

/// What the edges of one leaf need to know.
struct LeafWiring<'b, 'a> {
    builder: &'b Builder<'a>,
    id: NodeId,
    leaf: &'b LeafLocations,
    exits: &'b Exits,
    machine: &'b LeafMachine,
    /// The variable of every proposition of the leaf, in the order of its
    /// automaton's propositions.
    vars: Vec<VarId>,
    closing_now: Constraint,
    /// Where the leaf goes when it succeeds, with its decision recorded
    /// (made once per leaf: most of its edges decide).
    success: Rc<Continuation>,
    /// Where the leaf goes when it fails.
    failure: Rc<Continuation>,
}

impl LeafWiring<'_, '_> {
    /// The constraints of a cube of literals over the leaf's propositions.
    fn literals<'c>(&'c self, cube: &'c [(usize, bool)]) -> impl Iterator<Item = Constraint> + 'c {
        cube.iter().map(|&(i, value)| Constraint::Bool { var: self.vars[i], value })
    }

    /// The clock constraint `clock op bound`, the bound in ticks.
    fn on(&self, clock: ClockId, bound: ClockBound) -> Result<Constraint, AutomataError> {
        let id = self.id;
        let ticks = self.builder.ticks(bound.bound, || format!("{id}: interval bound"))?;
        Ok(Constraint::Clock(ClockConstraint { clock, op: bound.op, bound: ticks }))
    }

    /// Where the leaf goes when it decides `outcome`.
    fn decided(&self, outcome: Outcome) -> &Rc<Continuation> {
        match outcome {
            Outcome::Success => &self.success,
            Outcome::Failure => &self.failure,
            Outcome::Stay(_) => unreachable!("a closed leaf decides"),
        }
    }

    /// Where an edge of the leaf automaton leads. At the entry, a leaf that
    /// keeps running waits for the next observation, or, when the trace has
    /// ended (a start during `finish()`), is closed at once.
    fn target(&self, outcome: Outcome, resets: &[usize], at_entry: bool) -> Cow<'_, Continuation> {
        let Outcome::Stay(j) = outcome else { return Cow::Borrowed(self.decided(outcome)) };
        let mut updates = match (at_entry, self.leaf.clock) {
            (true, Some(clock)) => vec![Update::ResetClock(clock)],
            _ => vec![],
        };
        // The hold clocks of the counted starts made here.
        updates.extend(resets.iter().map(|&h| Update::ResetClock(self.leaf.hold(h))));
        let wait = self.exits.wait(self.leaf.wait(j).0, updates);
        if at_entry {
            let closed = Rc::clone(self.decided(self.machine.closed[j]));
            Cow::Owned(Continuation::Split { condition: self.closing_now, yes: closed, no: Rc::new(wait) })
        } else {
            Cow::Owned(wait)
        }
    }
}
