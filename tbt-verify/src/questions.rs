//! The questions of a check, answered from one exploration of the zone graph
//! (or, outside the automata fragment, from a bounded search).
//!
//! The network is the tree's automata with the free environment that may
//! also end the trace ([`add_free_environment_with_finish`]): what it reaches
//! is what the monitor reports on some trace, on a prefix or in `finish()`.
//! One breadth-first exploration sees every edge of the zone graph; on each
//! transition taken the visitor notes
//!
//! * the root's template entering its success or failure location (`E<>
//!   success`, `E<> failure`), separately before and after the environment
//!   closed the trace (a prefix witness is preferred: `during_finish` is true
//!   only if no prefix witness exists);
//! * the events the edges stand for ([`EdgeEvent`]): a node starts, succeeds,
//!   fails — the per-node questions;
//! * with [`crate::Options::deadlock`], whether the target state (its exact
//!   zone) has valuations that can take no transition ever, before the end of
//!   the trace.
//!
//! The exploration stops early once everything asked is answered "yes"
//! (unless [`crate::Options::stop_early`] is off).
//! Every witness is turned into a concrete trace ([`crate::witness`]) and
//! replayed through [`tbt_core::Monitor`]; a disagreement is an
//! [`Error::Internal`], never a wrong answer.

use std::collections::BTreeMap;
use std::sync::Arc;

use tbt_core::automata::{
    AutomataError, EdgeEvent, EdgeEvents, Nta, SyncDir, TemplateId, add_free_environment_with_finish,
    build_with_events, exact_time_unit,
};
use tbt_core::{Monitor, NodeId, NodeStatus, Props, Ternary, Tree};

use crate::explore::{Control, Limit, explore};
use crate::network::{Network, Part};
use crate::report::{
    Answer, Change, Deadlock, Event, Explored, NodeAnswer, NodeQuestion, NodeWitness, Observation, Report, RootAnswer,
    Witness,
};
use crate::search::{SearchBounds, search};
use crate::witness::concretize;
use crate::{Error, Extrapolation, Options};

/// A transition that reaches a goal: from a stored state, by these parts.
type Goal = (usize, Vec<Part>);

/// A short description of a node for printing.
pub(crate) fn describe(tree: &Tree, id: NodeId) -> String {
    let n = tree.node(id);
    match n.kind() {
        tbt_core::NodeKind::Action(f) => format!("{f}"),
        tbt_core::NodeKind::Condition(f) => format!("condition {f}"),
        k => k.keyword().to_string(),
    }
}

fn node_answers(tree: &Tree, flags: &[[Option<bool>; 3]]) -> Vec<NodeAnswer> {
    tree.iter()
        .map(|(id, n)| NodeAnswer {
            node: id.index(),
            label: n.label().map(str::to_string),
            can_start: flags[id.index()][0],
            can_succeed: flags[id.index()][1],
            can_fail: flags[id.index()][2],
            description: describe(tree, id),
        })
        .collect()
}

/// The time unit of a bounded search: the first of 1, 0.1, 0.01, 0.001 in
/// which every bound is a whole number of units, else the exact power of two.
fn search_unit(tree: &Tree) -> f64 {
    for u in [1.0, 0.1, 0.01, 0.001] {
        let ok = tree.iter().all(|(_, n)| match n.kind() {
            tbt_core::NodeKind::Timeout(b) => whole(*b, u),
            tbt_core::NodeKind::Action(f) | tbt_core::NodeKind::Condition(f) => bounds(f).iter().all(|b| whole(*b, u)),
            _ => true,
        });
        if ok {
            return u;
        }
    }
    exact_time_unit(tree).unwrap_or(1.0)
}

fn whole(b: f64, u: f64) -> bool {
    let n = (b / u).round();
    (b - n * u).abs() <= 1e-9 * b.abs().max(u)
}

fn bounds(f: &tbt_core::Formula) -> Vec<f64> {
    use tbt_core::Formula as F;
    let mut out = vec![];
    match f {
        F::Eventually(i, _) | F::Always(i, _) | F::Until(i, _, _) => out.extend([i.lo(), i.hi()]),
        _ => {}
    }
    for c in f.children() {
        out.extend(bounds(c));
    }
    out
}

/// Replays a trace through the monitor: the verdict (after `finish()` if
/// `close`) and the timeline of node changes.
pub(crate) fn replay(
    tree: &Tree,
    trace: &[(f64, Vec<bool>)],
    close: bool,
) -> Result<(tbt_core::Verdict, Vec<Event>), Error> {
    let props = Props::indexed(tree.props());
    replay_states(tree, props, trace.iter().map(|(t, v)| (*t, &v[..])), close).map(|(v, _, timeline)| (v, timeline))
}

/// Replays a trace of states through the monitor built with `props`: the
/// verdict (after `finish()` if `close`), the verdict after each observation
/// and the timeline of node changes.
pub(crate) fn replay_states<'a, S: ?Sized + 'a>(
    tree: &Tree,
    props: Props<S>,
    trace: impl IntoIterator<Item = (f64, &'a S)>,
    close: bool,
) -> Result<(tbt_core::Verdict, Vec<tbt_core::Verdict>, Vec<Event>), Error> {
    let mut m: Monitor<S> = Monitor::new(Arc::new(tree.clone()), props).map_err(|e| Error::Internal(e.to_string()))?;
    let mut prev = vec![NodeStatus::Idle; tree.len()];
    let mut timeline = vec![];
    let mut verdicts = vec![];
    for (k, (t, v)) in trace.into_iter().enumerate() {
        verdicts
            .push(m.step(t, v).map_err(|e| Error::Internal(format!("the witness is refused by the monitor: {e}")))?);
        let now = m.statuses();
        changes(&prev, &now, k, false, &mut timeline);
        prev = now;
    }
    if close {
        m.finish();
        let now = m.statuses();
        changes(&prev, &now, verdicts.len().saturating_sub(1), true, &mut timeline);
    }
    // Within one observation, the order of the cascade: a depth-first walk of
    // the tree, a node's start when it is entered, its decision (or halt) when
    // it is left, so a child's decision comes before the hand-over to its next
    // sibling and before its parent's decision.
    let mut enter = vec![0usize; tree.len()];
    let mut leave = vec![0usize; tree.len()];
    let mut clock = 0;
    let mut stack = vec![(NodeId::ROOT, false)];
    while let Some((id, done)) = stack.pop() {
        clock += 1;
        if done {
            leave[id.index()] = clock;
            continue;
        }
        enter[id.index()] = clock;
        stack.push((id, true));
        stack.extend(tree.node(id).children().iter().rev().map(|&c| (c, false)));
    }
    let rank = |e: &Event| {
        let at = match e.change {
            Change::Started => enter[e.node.index()],
            Change::Decided(_) | Change::Halted => leave[e.node.index()],
        };
        (e.position, e.during_finish, at)
    };
    timeline.sort_by_key(rank);
    Ok((m.verdict(), verdicts, timeline))
}

fn changes(prev: &[NodeStatus], now: &[NodeStatus], k: usize, fin: bool, out: &mut Vec<Event>) {
    let start_of = |s: &NodeStatus| match *s {
        NodeStatus::Idle => None,
        NodeStatus::Running { since } => Some((since, None)),
        NodeStatus::Done { start, at, .. } | NodeStatus::Halted { start, at } => Some((start, Some(at))),
    };
    for (i, (p, n)) in prev.iter().zip(now).enumerate() {
        if p == n {
            continue;
        }
        let node = NodeId(i as u32);
        let mut push = |change| out.push(Event { position: k, during_finish: fin, node, change });
        let started_before = matches!(start_of(p), Some((s, None)) if Some(s) == start_of(n).map(|x| x.0));
        if !started_before && start_of(n).is_some() {
            push(Change::Started);
        }
        match *n {
            NodeStatus::Done { value, .. } => push(Change::Decided(value)),
            NodeStatus::Halted { .. } => push(Change::Halted),
            _ => {}
        }
    }
}

/// Checks `tree` as the spec named `spec`.
pub(crate) fn check(spec: &str, tree: &Tree, options: &Options) -> Result<Report, Error> {
    let unit = exact_time_unit(tree)?;
    match build_with_events(tree, unit) {
        Ok((nta, events)) => zones(spec, tree, nta, events, options),
        Err(AutomataError::Unsupported { node, subformula }) => {
            let why = format!("{node}: `{subformula}` is outside the automata fragment");
            Ok(bounded(spec, tree, &options.search, options.deadlock, &why))
        }
        Err(e) => Err(e.into()),
    }
}

/// The answers of a bounded search: a witness is a yes, anything else unknown.
pub(crate) fn bounded(spec: &str, tree: &Tree, bounds: &SearchBounds, options_deadlock: bool, why: &str) -> Report {
    let start = std::time::Instant::now();
    let unit = search_unit(tree);
    let out = search(tree, unit, bounds);
    let answer = |found: &Option<crate::search::Found>| match found {
        None => RootAnswer::unknown(),
        Some(f) => {
            let trace: Vec<(f64, Vec<bool>)> = f.times.iter().copied().zip(f.valuations.iter().cloned()).collect();
            let timeline = replay(tree, &trace, f.during_finish).map(|(_, t)| t).unwrap_or_default();
            RootAnswer {
                answer: Answer::Yes,
                witness: Some(Witness {
                    trace: observations(tree, &trace),
                    exact_times: vec![],
                    time_unit: unit,
                    timeline,
                }),
                at: Some(f.at),
                during_finish: f.during_finish,
            }
        }
    };
    let succeed = answer(&out.succeed);
    let fail = answer(&out.fail);
    let flags: Vec<[Option<bool>; 3]> =
        out.nodes.iter().map(|f| f.map(|b| if b { Some(true) } else { None })).collect();
    let open =
        succeed.answer == Answer::Unknown || fail.answer == Answer::Unknown || flags.iter().any(|f| f.contains(&None));
    let reason = open.then(|| {
        format!(
            "{why}; no witness among the traces of at most {} observations with time stamps on a grid of {} up to {}{}",
            bounds.max_observations,
            bounds.grid * unit,
            out.horizon,
            if out.complete { String::new() } else { format!(" (stopped after {} monitor steps)", out.steps) }
        )
    });
    Report {
        spec: spec.to_string(),
        succeed,
        fail,
        nodes: node_answers(tree, &flags),
        explored: Explored {
            states: usize::try_from(out.steps).unwrap_or(usize::MAX),
            seconds: start.elapsed().as_secs_f64(),
            bytes: 0,
        },
        deadlock: if options_deadlock {
            Deadlock::Unknown(format!("{why}: only the zone graph can tell"))
        } else {
            Deadlock::NotChecked
        },
        reason,
        exhaustive: false,
        node_witnesses: vec![],
    }
}

fn observations(tree: &Tree, trace: &[(f64, Vec<bool>)]) -> Vec<Observation> {
    trace
        .iter()
        .map(|(t, v)| Observation {
            t: *t,
            props: tree.props().iter().cloned().zip(v.iter().copied()).collect::<BTreeMap<_, _>>(),
        })
        .collect()
}

/// What the explorer's visitor collects.
#[derive(Default)]
struct Goals {
    succeed: Option<Goal>,
    succeed_finish: Option<Goal>,
    fail: Option<Goal>,
    fail_finish: Option<Goal>,
    nodes: Vec<[bool; 3]>,
    /// Where each entry of `nodes` became true (kept only when node
    /// witnesses are asked for).
    node_goals: Vec<[Option<Goal>; 3]>,
    /// How many entries of `nodes` are still false.
    open_nodes: usize,
    deadlock: Option<Goal>,
}

impl Goals {
    fn all_found(&self, deadlock: bool) -> bool {
        self.succeed.is_some() && self.fail.is_some() && self.open_nodes == 0 && (!deadlock || self.deadlock.is_some())
    }
}

/// A witness run of the network turned into observations.
struct Run {
    trace: Vec<(f64, Vec<bool>)>,
    exact: Vec<(i64, i64)>,
    closed: bool,
}

fn run_of(net: &Network, env: TemplateId, path: &[Vec<Part>], unit: f64) -> Result<Run, Error> {
    let timed = concretize(net, path)?;
    let i = &net.nta.interface;
    let base = net.len();
    let mut run = Run { trace: vec![], exact: vec![], closed: false };
    for (k, parts) in path.iter().enumerate() {
        let d = &timed.discrete[k];
        for &part in parts.iter().filter(|p| p.0 as usize == env.index()) {
            let e = net.edge(d, part);
            if e.sync == Some((i.observe.index(), SyncDir::Send)) {
                let t = timed.times[k];
                let valuation = i.props.iter().map(|v| d[base + v.index()] != 0).collect();
                run.trace.push((t as f64 / timed.scale as f64 * unit, valuation));
                let g = gcd(t.abs(), timed.scale).max(1);
                run.exact.push((t / g, timed.scale / g));
            } else if e.sync == Some((i.close.index(), SyncDir::Send)) {
                run.closed = true;
            }
        }
    }
    Ok(run)
}

fn gcd(a: i64, b: i64) -> i64 {
    if b == 0 { a } else { gcd(b, a % b) }
}

fn zones(spec: &str, tree: &Tree, mut nta: Nta, events: EdgeEvents, options: &Options) -> Result<Report, Error> {
    let env = add_free_environment_with_finish(&mut nta);
    let finished = nta
        .template(env)
        .find("finished")
        .ok_or_else(|| Error::Model("the free environment has no `finished` location".into()))?
        .0 as i64;
    let unit = nta.time_unit;
    let (root, success, failure) =
        (nta.interface.root.index(), nta.interface.success.0 as i64, nta.interface.failure.0 as i64);
    let mut net = Network::new(nta)?;
    if options.extrapolation == Extrapolation::MaxBounds {
        net.use_max_bounds();
    }
    let mut goals = Goals {
        nodes: vec![[false; 3]; tree.len()],
        node_goals: vec![[None, None, None]; tree.len()],
        open_nodes: 3 * tree.len(),
        ..Goals::default()
    };
    let ask_deadlock = options.deadlock;
    let goals_initial_deadlock = std::cell::Cell::new(false);
    let exploration = {
        let goals = &mut goals;
        let net = &net;
        let initial = |s: &crate::network::State| -> Result<Control, Error> {
            // The initial state: stuck only in a broken network.
            let exact = net.initial_exact()?;
            if ask_deadlock && net.has_deadlock(&s.discrete, &exact.active, &exact.zone)? {
                goals_initial_deadlock.set(true);
            }
            Ok(Control::Continue)
        };
        explore(net, options, initial, |i, source, succ| {
            for &(p, e) in &succ.parts {
                for ev in events.get(p as usize).and_then(|t| t.get(e as usize)).map_or(&[][..], |v| &v[..]) {
                    let (n, k) = match *ev {
                        EdgeEvent::Start(n) => (n, 0),
                        EdgeEvent::Decide(n, Ternary::Success) => (n, 1),
                        EdgeEvent::Decide(n, Ternary::Failure) => (n, 2),
                        _ => continue,
                    };
                    if !std::mem::replace(&mut goals.nodes[n.index()][k], true) {
                        goals.open_nodes -= 1;
                        if options.node_witnesses {
                            goals.node_goals[n.index()][k] = Some((i, succ.parts.clone()));
                        }
                    }
                }
            }
            let d = &succ.state.discrete;
            let closed = d[env.index()] == finished;
            let entered = |loc: i64| d[root] == loc && source.discrete[root] != loc;
            let goal = || Some((i, succ.parts.clone()));
            if entered(success) {
                let slot = if closed { &mut goals.succeed_finish } else { &mut goals.succeed };
                if slot.is_none() {
                    *slot = goal();
                }
            }
            if entered(failure) {
                let slot = if closed { &mut goals.fail_finish } else { &mut goals.fail };
                if slot.is_none() {
                    *slot = goal();
                }
            }
            if ask_deadlock
                && goals.deadlock.is_none()
                && !closed
                && net.has_deadlock(d, &succ.state.active, &succ.exact)?
            {
                goals.deadlock = goal();
            }
            Ok(if options.stop_early && goals.all_found(ask_deadlock) { Control::Stop } else { Control::Continue })
        })?
    };
    let complete = exploration.limit.is_none();
    let witness = |goal: &Goal| -> Result<RootAnswer, Error> {
        let mut path = exploration.path(goal.0);
        path.push(goal.1.clone());
        let run = run_of(&net, env, &path, unit)?;
        let at =
            run.trace.len().checked_sub(1).ok_or_else(|| Error::Internal("a witness without observations".into()))?;
        Ok(RootAnswer {
            answer: Answer::Yes,
            witness: Some(Witness {
                trace: observations(tree, &run.trace),
                exact_times: run.exact,
                time_unit: unit,
                timeline: vec![],
            }),
            at: Some(at),
            during_finish: run.closed,
        })
    };
    let answer = |prefix: &Option<Goal>, finish: &Option<Goal>, value: Ternary| -> Result<RootAnswer, Error> {
        let Some(goal) = prefix.as_ref().or(finish.as_ref()) else {
            return Ok(if complete { RootAnswer::no() } else { RootAnswer::unknown() });
        };
        let mut a = witness(goal)?;
        let w = a.witness.as_mut().expect("a yes has a witness");
        let trace: Vec<(f64, Vec<bool>)> =
            w.trace.iter().map(|o| (o.t, tree.props().iter().map(|p| o.props[p]).collect())).collect();
        let (verdict, timeline) = replay(tree, &trace, a.during_finish)?;
        if verdict.value != value || verdict.at != a.at {
            return Err(Error::Internal(format!(
                "the monitor refutes a witness: it says {verdict} where the automata say {value} at {:?}{}",
                a.at,
                if a.during_finish { " in finish()" } else { "" }
            )));
        }
        w.timeline = timeline;
        Ok(a)
    };
    let succeed = answer(&goals.succeed, &goals.succeed_finish, Ternary::Success)?;
    let fail = answer(&goals.fail, &goals.fail_finish, Ternary::Failure)?;
    let flags: Vec<[Option<bool>; 3]> = goals
        .nodes
        .iter()
        .map(|f| {
            f.map(|b| {
                if b {
                    Some(true)
                } else if complete {
                    Some(false)
                } else {
                    None
                }
            })
        })
        .collect();
    let mut node_witnesses = vec![];
    for (n, node_goals) in goals.node_goals.iter().enumerate() {
        for (goal, question) in node_goals.iter().zip(NodeQuestion::ALL) {
            let Some(goal) = goal else { continue };
            let mut path = exploration.path(goal.0);
            path.push(goal.1.clone());
            node_witnesses.extend(node_witness(tree, &net, env, &path, unit, n, question)?);
        }
    }
    let limit = exploration.limit.as_ref().map(|l| match l {
        Limit::States(n) => format!("the limit of {n} symbolic states was reached"),
        Limit::Time(s) => format!("the time limit of {s} s was reached"),
    });
    let deadlock = match &goals.deadlock {
        _ if !ask_deadlock => Deadlock::NotChecked,
        _ if goals_initial_deadlock.get() => Deadlock::Found(vec![]),
        Some(goal) => {
            let mut path = exploration.path(goal.0);
            path.push(goal.1.clone());
            Deadlock::Found(observations(tree, &run_of(&net, env, &path, unit)?.trace))
        }
        None => match &limit {
            None if exploration.stopped => Deadlock::Unknown("the exploration stopped before the end".into()),
            None => Deadlock::Free,
            Some(why) => Deadlock::Unknown(why.clone()),
        },
    };
    let open = succeed.answer == Answer::Unknown
        || fail.answer == Answer::Unknown
        || flags.iter().any(|f| f.contains(&None))
        || matches!(deadlock, Deadlock::Unknown(_));
    let reason = limit.filter(|_| open);
    Ok(Report {
        spec: spec.to_string(),
        succeed,
        fail,
        nodes: node_answers(tree, &flags),
        explored: Explored {
            states: exploration.stored.len(),
            seconds: exploration.seconds,
            bytes: exploration.bytes(),
        },
        reason,
        deadlock,
        exhaustive: true,
        node_witnesses,
    })
}

/// `true` if a Retry or Repeat is above `node` (it may restart it).
fn below_a_loop(tree: &Tree, node: NodeId) -> bool {
    let mut at = tree.node(node).parent();
    while let Some(p) = at {
        if matches!(tree.node(p).kind(), tbt_core::NodeKind::Retry(_) | tbt_core::NodeKind::Repeat(_)) {
            return true;
        }
        at = tree.node(p).parent();
    }
    false
}

/// The witness of node `n` doing `question` on the transition that ends
/// `path`, confirmed by the monitor: the node does it at the last
/// observation (in `finish()` if the run was closed).
fn node_witness(
    tree: &Tree,
    net: &Network,
    env: TemplateId,
    path: &[Vec<Part>],
    unit: f64,
    n: usize,
    question: NodeQuestion,
) -> Result<Option<NodeWitness>, Error> {
    let run = run_of(net, env, path, unit)?;
    let at = run.trace.len().checked_sub(1).ok_or_else(|| Error::Internal("a witness without observations".into()))?;
    let (_, timeline) = replay(tree, &run.trace, run.closed)?;
    let node = NodeId(n as u32);
    let matches = |e: &&Event| {
        e.node == node
            && e.position == at
            && match question {
                NodeQuestion::Start => e.change == Change::Started,
                NodeQuestion::Succeed => e.change == Change::Decided(Ternary::Success),
                NodeQuestion::Fail => e.change == Change::Decided(Ternary::Failure),
            }
    };
    // A decision that a Retry or Repeat above the node answers with a restart
    // at the same observation leaves no trace in the statuses the timeline is
    // read from: such a witness cannot be confirmed, and is not given.
    let Some(event) = timeline.iter().find(matches) else {
        if below_a_loop(tree, node) {
            return Ok(None);
        }
        return Err(Error::Internal(format!(
            "the monitor refutes a witness: node {n} does not {} at observation #{at}{}",
            question.verb(),
            if run.closed { " or in finish()" } else { "" }
        )));
    };
    let during_finish = event.during_finish;
    Ok(Some(NodeWitness {
        node: n,
        question,
        witness: Witness { trace: observations(tree, &run.trace), exact_times: run.exact, time_unit: unit, timeline },
        at,
        during_finish,
    }))
}
