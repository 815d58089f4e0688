//! A Parallel with `N >= 2` children (Algorithm 2): the counters `m` and `k`
//! (Fig. 3c) in its parent's template, one template per child, and the
//! channels between them.
//!
//! The Parallel starts its children with the broadcast `run_P!` and asks
//! them, in child order, to process every observation: `tick_c!`, answered
//! by `success_c!`, `failure_c!` or `running_c!`. Once decided at child `i`,
//! it still asks children `i+1..N` (the `drain` locations) and leaves by the
//! exit its counters tell. When its template is being closed, a second pass
//! with `closing_P` set closes the children (SEMANTICS.md 4.2).

use super::Builder;
use super::continuation::{Arrival, Continuation, Exits};
use super::template::TemplateBuilder;
use crate::automata::AutomataError;
use crate::automata::model::*;
use crate::tree::NodeId;

/// The channels between a Parallel and one child template.
#[derive(Clone, Copy, Debug)]
pub(super) struct ChildChannels {
    /// The Parallel asks the child to process the observation.
    pub tick: ChannelId,
    /// The child answers: it succeeded.
    pub success: ChannelId,
    /// The child answers: it failed.
    pub failure: ChannelId,
    /// The child answers: no new decision.
    pub running: ChannelId,
}

/// The locations, counters and channels of a multi-child Parallel.
#[derive(Clone, Debug)]
pub(super) struct ParallelLocations {
    /// The committed entry.
    pub entry: LocationId,
    /// Per child: ask it, take its answer.
    pub calls: Vec<(LocationId, LocationId)>,
    /// Children `1..N` asked once the Parallel has decided.
    pub drains: Vec<(LocationId, LocationId)>,
    /// Waiting for the next observation.
    pub wait: LocationId,
    /// Successes counted.
    pub successes: VarId,
    /// Failures counted.
    pub failures: VarId,
    /// `true` during the pass that closes the children.
    pub closing: VarId,
    /// The broadcast that (re)starts the children.
    pub run: ChannelId,
    /// Per child.
    pub children: Vec<ChildChannels>,
}

/// `var op constant`.
fn compare(var: VarId, op: CmpOp, constant: i64) -> Constraint {
    Constraint::Int { var, op, rhs: IntTerm::Const(constant) }
}

/// `var += 1`.
fn increment(var: VarId) -> Update {
    Update::Int { var, op: AssignOp::Add, value: 1 }
}

/// Receives on `channel`.
fn receive(channel: ChannelId) -> Option<Sync> {
    Some(Sync::receive(channel))
}

impl Builder<'_> {
    /// Allocates Parallel `id` (with thresholds `success` and `failure`) in
    /// `template`, and the channels of its children.
    pub(super) fn allocate_parallel(
        &mut self,
        template: &mut TemplateBuilder,
        id: NodeId,
        success: usize,
        failure: usize,
    ) -> ParallelLocations {
        let base = self.node_name(id);
        let children = self.tree.node(id).children();
        let entry = template.location(&format!("{base}_entry"), LocationKind::Committed, Some(id), LocationRole::Entry);
        // A committed location pair per child: ask it, take its answer.
        let mut step_pair = |ask: &str, answer: &str, i: usize| {
            let mut step =
                |name: String| template.location(&name, LocationKind::Committed, Some(id), LocationRole::Step);
            let call = step(format!("{base}_{ask}{i}"));
            (call, step(format!("{base}_{answer}{i}")))
        };
        let calls = (0..children.len()).map(|i| step_pair("call", "ret", i)).collect();
        let drains = (1..children.len()).map(|i| step_pair("drain", "dret", i)).collect();
        let wait = template.location(&format!("{base}_wait"), LocationKind::Normal, Some(id), LocationRole::Wait);
        let successes = self.var(&format!("m_{base}"), VarKind::Int { min: 0, max: success as i64, init: 0 });
        let failures = self.var(&format!("k_{base}"), VarKind::Int { min: 0, max: failure as i64, init: 0 });
        let closing = self.var(&format!("closing_{base}"), VarKind::Bool { init: false });
        let run = self.channel(&format!("run_{base}"), ChannelKind::Broadcast);
        let children = children
            .iter()
            .map(|&child| {
                let child_base = self.node_name(child);
                ChildChannels {
                    tick: self.channel(&format!("tick_{child_base}"), ChannelKind::Binary),
                    success: self.channel(&format!("success_{child_base}"), ChannelKind::Binary),
                    failure: self.channel(&format!("failure_{child_base}"), ChannelKind::Binary),
                    running: self.channel(&format!("running_{child_base}"), ChannelKind::Binary),
                }
            })
            .collect();
        ParallelLocations { entry, calls, drains, wait, successes, failures, closing, run, children }
    }

    /// The edges of Parallel `id` with `thresholds = (M, K)`, and the
    /// templates of its children.
    pub(super) fn wire_parallel(
        &mut self,
        template: &mut TemplateBuilder,
        id: NodeId,
        thresholds: (usize, usize),
        parallel: &ParallelLocations,
        exits: &Exits,
    ) -> Result<(), AutomataError> {
        let p = parallel;
        let set_zero = |var| Update::Int { var, op: AssignOp::Set, value: 0 };
        let flag = |value| Update::Bool { var: p.closing, value };
        template.edge(
            p.entry,
            p.calls[0].0,
            Guard::always(),
            Some(Sync::send(p.run)),
            vec![set_zero(p.successes), set_zero(p.failures), flag(false)],
        );
        let own = exits.deciding(id, self.records_events);
        let closing_now = Constraint::Bool { var: template.closing, value: true };
        // A pass asks every child, in order, to process the observation;
        // when the template is being closed, a second pass (with `closing`
        // set) closes them (SEMANTICS.md 4.2: the closing decisions count
        // after those at the last observation).
        let closing_pass = Continuation::go(p.calls[0].0, vec![flag(true)]);
        let end_of_pass = Continuation::split(closing_now, closing_pass.clone(), exits.wait(p.wait, vec![]));
        Self::wire_calls(template, p, thresholds, &own, &end_of_pass);
        Self::wire_drains(template, p, thresholds.0 as i64, &own);
        match template.closer {
            Some(close) => {
                let trigger = template.trigger;
                template.edge(p.wait, p.calls[0].0, Guard::always(), receive(trigger), vec![]);
                template.edge(p.wait, p.calls[0].0, Guard::always(), receive(close), vec![flag(true)]);
            }
            None => {
                let pass = Continuation::split(closing_now, closing_pass, Continuation::go(p.calls[0].0, vec![]));
                template.emit(p.wait, Guard::always(), receive(template.trigger), vec![], &pass);
            }
        }
        for (i, &child) in self.tree.node(id).children().iter().enumerate() {
            self.child_template(child, p.run, p.closing, p.children[i])?;
        }
        Ok(())
    }

    /// The pass over the children: ask child `i`, count its answer (Fig. 3c:
    /// below the threshold a result is counted; at `M - 1` (resp. `K - 1`)
    /// the next one decides), go on with child `i + 1`, and after the last
    /// to `end_of_pass`.
    fn wire_calls(
        template: &mut TemplateBuilder,
        p: &ParallelLocations,
        (success, failure): (usize, usize),
        own: &Exits,
        end_of_pass: &Continuation,
    ) {
        let count = p.calls.len();
        // Once decided at child `i`, the remaining children are drained.
        let decided_at = |i: usize, exit: &Continuation| {
            if i + 1 < count { Continuation::go(p.drains[i].0, vec![]) } else { exit.clone() }
        };
        for (i, &(call, answer)) in p.calls.iter().enumerate() {
            let channels = p.children[i];
            let next = if i + 1 < count { Continuation::go(p.calls[i + 1].0, vec![]) } else { end_of_pass.clone() };
            template.edge(call, answer, Guard::always(), Some(Sync::send(channels.tick)), vec![]);
            let counted = [
                (p.successes, success as i64, channels.success, &own.success),
                (p.failures, failure as i64, channels.failure, &own.failure),
            ];
            for (var, threshold, channel, exit) in counted {
                let decided = decided_at(i, exit);
                if threshold > 1 {
                    let below = Guard::new([compare(var, CmpOp::Lt, threshold - 1)]);
                    template.emit(answer, below, receive(channel), vec![increment(var)], &next);
                    let reached = Guard::new([compare(var, CmpOp::Ge, threshold - 1)]);
                    template.emit(answer, reached, receive(channel), vec![increment(var)], &decided);
                } else {
                    template.emit(answer, Guard::always(), receive(channel), vec![increment(var)], &decided);
                }
            }
            template.emit(answer, Guard::always(), receive(channels.running), vec![], &next);
        }
    }

    /// Once decided (`m == M` or `k == K`), the Parallel still asks the
    /// remaining children, in order, to process the observation
    /// (SEMANTICS.md 4: they may decide there by their own run), ignoring
    /// their answers, and then leaves by the exit its counters tell. (A guard
    /// reads the counters before the edge's updates: the decision at the last
    /// child leaves at once by the exit of its value.)
    fn wire_drains(template: &mut TemplateBuilder, p: &ParallelLocations, success: i64, own: &Exits) {
        let exit =
            Continuation::split(compare(p.successes, CmpOp::Ge, success), own.success.clone(), own.failure.clone());
        for (j, &(call, answer)) in p.drains.iter().enumerate() {
            let channels = p.children[j + 1];
            template.edge(call, answer, Guard::always(), Some(Sync::send(channels.tick)), vec![]);
            let next = match p.drains.get(j + 1) {
                Some(&(following, _)) => Continuation::go(following, vec![]),
                None => exit.clone(),
            };
            for channel in [channels.success, channels.failure, channels.running] {
                template.emit(answer, Guard::always(), receive(channel), vec![], &next);
            }
        }
    }

    /// The template of one child of a multi-child Parallel.
    fn child_template(
        &mut self,
        child: NodeId,
        run: ChannelId,
        closing: VarId,
        channels: ChildChannels,
    ) -> Result<(), AutomataError> {
        let id = self.reserve();
        let base = self.node_name(child);
        let mut template = self.new_template(&base, child, channels.tick, closing);
        let idle = template.location("idle", LocationKind::Normal, None, LocationRole::Idle);
        self.allocate(&mut template, child)?;
        let done = template.location("done", LocationKind::Normal, None, LocationRole::Done);
        let done_ack = template.location("done_ack", LocationKind::Committed, None, LocationRole::Step);
        let exits = Exits {
            success: Continuation::Go(Arrival {
                location: done,
                updates: vec![],
                reply: Some(channels.success),
                events: vec![],
            }),
            failure: Continuation::Go(Arrival {
                location: done,
                updates: vec![],
                reply: Some(channels.failure),
                events: vec![],
            }),
            expiries: vec![],
            running: Some(channels.running),
        };
        let (entry, updates, events) = self.start(child);
        template.edge_with(idle, entry, Guard::always(), receive(channels.tick), updates, events);
        self.wire(&mut template, child, &exits)?;
        template.edge(done, done_ack, Guard::always(), receive(channels.tick), vec![]);
        template.edge(done_ack, done, Guard::always(), Some(Sync::send(channels.running)), vec![]);
        // A restart of the Parallel finds the child anywhere but in the middle of
        // an observation: back to idle.
        for i in 0..template.locations.len() {
            let location = LocationId(i as u32);
            if location != idle && template.locations[i].kind == LocationKind::Normal {
                template.edge(location, idle, Guard::always(), receive(run), vec![]);
            }
        }
        self.finish_template(id, template, idle);
        Ok(())
    }
}
