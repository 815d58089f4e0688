//! Environments: the template that makes the observations of a network.
//!
//! A network built from a tree waits for observations on
//! [`Interface::observe`]; an environment sets the proposition variables and
//! broadcasts. [`add_free_environment`] may make any observation at any time
//! (for checking a spec on its own), [`add_trace_environment`] plays one
//! concrete trace; their `_with_finish` forms also end the trace
//! (SEMANTICS.md 4.2) by setting [`Interface::finished`] and broadcasting
//! [`Interface::close`]. A network has at most one environment: adding one
//! replaces the previous.

use super::model::*;
use super::names::Names;
use super::units::to_ticks;
use super::{AutomataError, TraceProblem};

/// Adds an environment that may make any observation at any time (strictly
/// after the previous one), with any valuation of the propositions: for
/// checking a spec on its own (can it succeed, can it fail).
///
/// The environment sets the propositions one by one in committed locations,
/// then broadcasts `obs!`. It never ends the trace: what it reaches is what
/// the monitor reports before `finish()`.
pub fn add_free_environment(nta: &mut Nta) -> TemplateId {
    free_environment(nta, false)
}

/// [`add_free_environment`], and the environment may also end the trace at any
/// time after the first observation (without letting time pass after the last
/// one): it sets [`Interface::finished`] and broadcasts [`Interface::close`]
/// from a location `finish`, then stays in `finished`. What it reaches is then
/// also what the monitor reports after `finish()` (SEMANTICS.md 4.2).
pub fn add_free_environment_with_finish(nta: &mut Nta) -> TemplateId {
    free_environment(nta, true)
}

/// The free environment, with or without the end of the trace.
fn free_environment(nta: &mut Nta, finish: bool) -> TemplateId {
    let mut names = environment_scope(nta);
    let clock = ClockId(nta.clocks.len() as u32);
    nta.clocks.push(Clock { name: names.fresh("t_env") });
    let props = nta.interface.props.len();
    let mut locations = Vec::with_capacity(props + 5);
    let mut location = |name: String, kind| {
        locations.push(environment_location(name, kind));
        LocationId(locations.len() as u32 - 1)
    };
    let init = location("init".into(), LocationKind::Normal);
    let ready = location("ready".into(), LocationKind::Normal);
    let chain: Vec<LocationId> = nta
        .interface
        .props
        .iter()
        .map(|&p| {
            let var = &nta.vars[p.index()].name;
            let mut name = String::with_capacity(4 + var.len());
            name.push_str("set_");
            name.push_str(var);
            location(name, LocationKind::Committed)
        })
        .collect();
    let send = location("send".into(), LocationKind::Committed);
    let first = chain.first().copied().unwrap_or(send);
    let mut edges = Vec::with_capacity(2 * props + 5);
    edges.extend([
        Edge { source: init, target: first, guard: Guard::always(), sync: None, updates: vec![] },
        Edge {
            source: ready,
            target: first,
            guard: Guard::new([Constraint::Clock(ClockConstraint { clock, op: CmpOp::Gt, bound: 0 })]),
            sync: None,
            updates: vec![],
        },
    ]);
    for (i, &p) in nta.interface.props.iter().enumerate() {
        let next = chain.get(i + 1).copied().unwrap_or(send);
        for value in [true, false] {
            edges.push(Edge {
                source: chain[i],
                target: next,
                guard: Guard::always(),
                sync: None,
                updates: vec![Update::Bool { var: p, value }],
            });
        }
    }
    edges.push(Edge {
        source: send,
        target: ready,
        guard: Guard::always(),
        sync: Some(Sync::send(nta.interface.observe)),
        updates: vec![Update::ResetClock(clock)],
    });
    if finish {
        // `ready` may be left for `finish` at any time; `finish` is urgent, and
        // is entered only while no time has passed since the last observation.
        let urgent = environment_location("finish", LocationKind::Urgent);
        locations.push(urgent);
        let finish_location = LocationId(locations.len() as u32 - 1);
        locations.push(environment_location("finished", LocationKind::Normal));
        let done = LocationId(locations.len() as u32 - 1);
        edges.push(Edge {
            source: ready,
            target: finish_location,
            guard: Guard::new([Constraint::Clock(ClockConstraint { clock, op: CmpOp::Eq, bound: 0 })]),
            sync: None,
            updates: vec![],
        });
        edges.push(closing_edge(nta, finish_location, done));
    }
    push_environment(nta, &mut names, locations, init, edges)
}

/// Adds an environment that plays the trace `times`, `valuations` (one
/// valuation per observation, in the order of [`crate::Tree::props`]; missing entries
/// read `false`): observation `k` happens at `t_k - t_0` after the start, and
/// every time stamp must be an integer multiple of the network's time unit.
pub fn add_trace_environment(
    nta: &mut Nta,
    times: &[f64],
    valuations: &[Vec<bool>],
) -> Result<TemplateId, AutomataError> {
    trace_environment(nta, times, valuations, false)
}

/// [`add_trace_environment`], and then the end of the trace (`finish()`,
/// SEMANTICS.md 4.2): the location after the last observation is urgent, and
/// its edge to the final location `finished` sets [`Interface::finished`] and
/// broadcasts [`Interface::close`], once the network has come to rest and
/// before any time passes.
pub fn add_trace_environment_with_finish(
    nta: &mut Nta,
    times: &[f64],
    valuations: &[Vec<bool>],
) -> Result<TemplateId, AutomataError> {
    trace_environment(nta, times, valuations, true)
}

/// The edge that ends the trace.
fn closing_edge(nta: &Nta, source: LocationId, target: LocationId) -> Edge {
    Edge {
        source,
        target,
        guard: Guard::always(),
        sync: Some(Sync::send(nta.interface.close)),
        updates: vec![Update::Bool { var: nta.interface.finished, value: true }],
    }
}

/// The environment that plays one trace, with or without its end.
fn trace_environment(
    nta: &mut Nta,
    times: &[f64],
    valuations: &[Vec<bool>],
    finish: bool,
) -> Result<TemplateId, AutomataError> {
    check_trace(times, valuations)?;
    let ticks: Vec<i64> = times
        .iter()
        .enumerate()
        .map(|(k, &t)| to_ticks(t, nta.time_unit, &format!("observation {k}: time stamp")))
        .collect::<Result<_, _>>()?;
    let mut names = environment_scope(nta);
    let clock = ClockId(nta.clocks.len() as u32);
    nta.clocks.push(Clock { name: names.fresh("t_env") });
    let mut locations = Vec::new();
    let mut edges = Vec::new();
    let at = |k: usize| ticks[k] - ticks[0];
    for k in 0..=times.len() {
        let invariant =
            if k < times.len() { vec![ClockConstraint { clock, op: CmpOp::Le, bound: at(k) }] } else { vec![] };
        locations.push(Location {
            name: format!("before{k}"),
            kind: LocationKind::Normal,
            invariant,
            node: None,
            role: LocationRole::Other,
        });
    }
    for (k, val) in valuations.iter().enumerate() {
        locations.push(environment_location(format!("obs{k}"), LocationKind::Committed));
        let observed = LocationId(locations.len() as u32 - 1);
        let updates = nta
            .interface
            .props
            .iter()
            .enumerate()
            .map(|(i, &p)| Update::Bool { var: p, value: val.get(i).copied().unwrap_or(false) })
            .collect();
        edges.push(Edge {
            source: LocationId(k as u32),
            target: observed,
            guard: Guard::new([Constraint::Clock(ClockConstraint { clock, op: CmpOp::Eq, bound: at(k) })]),
            sync: None,
            updates,
        });
        edges.push(Edge {
            source: observed,
            target: LocationId(k as u32 + 1),
            guard: Guard::always(),
            sync: Some(Sync::send(nta.interface.observe)),
            updates: vec![],
        });
    }
    if finish {
        let last = LocationId(times.len() as u32);
        locations[last.index()].kind = LocationKind::Urgent;
        locations.push(environment_location("finished", LocationKind::Normal));
        let done = LocationId(locations.len() as u32 - 1);
        edges.push(closing_edge(nta, last, done));
    }
    Ok(push_environment(nta, &mut names, locations, LocationId(0), edges))
}

/// Adds an environment that plays the runs of a world: a labelled
/// transition system whose state `i` gives the propositions the valuation
/// `valuations[i]` (in the order of [`crate::Tree::props`]; missing entries
/// read `false`), starting in `initial`, with transitions `(from, to,
/// duration)` (SEMANTICS.md 7, Problem 1 of the paper). With it, a model
/// checker's `E<> success` asks whether some run of the world makes the root
/// succeed, the question `tbt synth` answers.
///
/// The world's state is a bounded integer variable (`world_state`, from 0 to
/// the last state), and the states are shared out, in blocks of consecutive
/// indices, among a few groups: group `g` has a location `ready{g}` (the
/// robot in one of the group's states, time passing) and a committed
/// `arrived{g}`. From `init` at time 0, and from `ready{g}` by the edge of a
/// transition out of one of its states (guarded by `world_state == from` and
/// by its clock having run exactly `duration`; every duration must be a whole
/// number of ticks of the time unit), an edge sets `world_state` to the
/// target, the propositions to its valuation, resets the clock and goes to
/// the target's `arrived{h}`, which broadcasts the observation and moves on
/// to `ready{h}`. The product is the same as with a location per state
/// (`(ready{g}, world_state = i)` is "in state `i`"); the groups only keep a
/// model checker fast. A location per state makes a static clock-bound
/// analysis that closes a constraint graph over every (location, clock) pair
/// (TChecker's local LU bounds, cubic in their number) run out of memory on
/// a grid of a few thousand states; a single location makes every successor
/// computation try every transition of the world. About `sqrt(states)`
/// groups, at most [`WORLD_GROUP_BUDGET`] locations × clocks of groups,
/// balance the two. The environment never ends the trace: what it reaches is
/// decided on the observations (a world run that ends is a robot that stops,
/// not the end of time).
///
/// ```
/// use tbt_core::automata::{add_world_environment, build};
/// use tbt_core::{Formula, Node, Tree};
/// let tree = Tree::new(Node::action(Formula::eventually(0.0, 3.0, Formula::prop("p")).unwrap())).unwrap();
/// let mut nta = build(&tree, 1.0).unwrap();
/// let env = add_world_environment(&mut nta, 0, &[vec![false], vec![true]], &[(0, 1, 2.0), (1, 0, 1.0)]).unwrap();
/// // Two states in two groups: init, ready0, arrived0, ready1, arrived1;
/// // the first observation, one per group, and one edge per transition.
/// assert_eq!(nta.template(env).locations.len(), 5);
/// assert_eq!(nta.template(env).edges.len(), 5);
/// assert!(nta.vars.iter().any(|v| v.name == "world_state"));
/// // A duration that is not a whole number of ticks is refused, named.
/// let e = add_world_environment(&mut nta, 0, &[vec![false]], &[(0, 0, 0.5)]).unwrap_err();
/// assert!(e.to_string().contains("transition 0"), "{e}");
/// ```
///
/// # Errors
/// A state index out of range ([`TraceProblem::UnknownState`], at the
/// position of the transition), a duration that is not a finite number `> 0`
/// or not a whole number of ticks of [`Nta::time_unit`].
pub fn add_world_environment(
    nta: &mut Nta,
    initial: usize,
    valuations: &[Vec<bool>],
    transitions: &[(usize, usize, f64)],
) -> Result<TemplateId, AutomataError> {
    let n = valuations.len();
    let bad_state = |position: usize, index: usize| AutomataError::Trace {
        position,
        problem: TraceProblem::UnknownState { index, states: n },
    };
    if initial >= n {
        return Err(bad_state(0, initial));
    }
    let mut durations = Vec::with_capacity(transitions.len());
    for (k, &(from, to, d)) in transitions.iter().enumerate() {
        if from >= n || to >= n {
            return Err(bad_state(k, from.max(to)));
        }
        let what = format!("transition {k} ({from} -> {to}): duration");
        if !(d.is_finite() && d > 0.0) {
            return Err(AutomataError::TimeUnit { what, bound: d, unit: nta.time_unit });
        }
        durations.push(to_ticks(d, nta.time_unit, &what)?);
    }
    let mut names = environment_scope(nta);
    let clock = ClockId(nta.clocks.len() as u32);
    nta.clocks.push(Clock { name: names.fresh("t_env") });
    let state = VarId(nta.vars.len() as u32);
    let index = |i: usize| i64::try_from(i).unwrap_or(i64::MAX);
    nta.vars.push(Var {
        name: names.fresh("world_state"),
        kind: VarKind::Int { min: 0, max: index(n - 1), init: index(initial) },
    });
    let groups = world_groups(n, nta.clocks.len());
    let per_group = n.div_ceil(groups);
    let group = |i: usize| i / per_group;
    let mut locations = vec![Location {
        name: "init".into(),
        kind: LocationKind::Normal,
        invariant: vec![ClockConstraint { clock, op: CmpOp::Le, bound: 0 }],
        node: None,
        role: LocationRole::Other,
    }];
    for g in 0..groups {
        locations.push(environment_location(format!("ready{g}"), LocationKind::Normal));
        locations.push(environment_location(format!("arrived{g}"), LocationKind::Committed));
    }
    let init = LocationId(0);
    let ready = |i: usize| LocationId(1 + 2 * group(i) as u32);
    let arrived = |i: usize| LocationId(2 + 2 * group(i) as u32);
    let arrive = |to: usize| -> Vec<Update> {
        let mut updates = vec![Update::Int { var: state, op: AssignOp::Set, value: index(to) }];
        updates.extend(
            nta.interface
                .props
                .iter()
                .enumerate()
                .map(|(j, &p)| Update::Bool { var: p, value: valuations[to].get(j).copied().unwrap_or(false) }),
        );
        updates.push(Update::ResetClock(clock));
        updates
    };
    let at = |ticks: i64| Constraint::Clock(ClockConstraint { clock, op: CmpOp::Eq, bound: ticks });
    let mut edges = vec![Edge {
        source: init,
        target: arrived(initial),
        guard: Guard::new([at(0)]),
        sync: None,
        updates: arrive(initial),
    }];
    for g in 0..groups {
        edges.push(Edge {
            source: LocationId(2 + 2 * g as u32),
            target: LocationId(1 + 2 * g as u32),
            guard: Guard::always(),
            sync: Some(Sync::send(nta.interface.observe)),
            updates: vec![],
        });
    }
    for (&(from, to, _), &ticks) in transitions.iter().zip(&durations) {
        let is_from = Constraint::Int { var: state, op: CmpOp::Eq, rhs: IntTerm::Const(index(from)) };
        edges.push(Edge {
            source: ready(from),
            target: arrived(to),
            guard: Guard::new([is_from, at(ticks)]),
            sync: None,
            updates: arrive(to),
        });
    }
    Ok(push_environment(nta, &mut names, locations, init, edges))
}

/// The most locations × clocks that the groups of a world environment take
/// (two locations per group; see [`add_world_environment`]).
pub const WORLD_GROUP_BUDGET: usize = 512;

/// The number of groups for a world of `states` states in a network of
/// `clocks` clocks: about the square root of `states`, within
/// [`WORLD_GROUP_BUDGET`], at least one.
fn world_groups(states: usize, clocks: usize) -> usize {
    let root = (1..).find(|k: &usize| k * k >= states).unwrap_or(states);
    root.min(WORLD_GROUP_BUDGET / (2 * clocks.max(1))).clamp(1, states.max(1))
}

/// Checks that a trace has one valuation per time stamp, and finite,
/// increasing time stamps.
fn check_trace(times: &[f64], valuations: &[Vec<bool>]) -> Result<(), AutomataError> {
    if times.len() != valuations.len() {
        return Err(AutomataError::Trace {
            position: times.len().min(valuations.len()),
            problem: TraceProblem::Lengths { times: times.len(), valuations: valuations.len() },
        });
    }
    for (k, &t) in times.iter().enumerate() {
        let prev = if k == 0 { None } else { Some(times[k - 1]) };
        crate::trace::check_time(k, t, prev)
            .map_err(|e| AutomataError::Trace { position: k, problem: TraceProblem::Time(e) })?;
    }
    Ok(())
}

/// The global names an environment declares, before a suffix makes them
/// free: the clock, the world's state, the template and the process.
const ENVIRONMENT_NAMES: [&str; 4] = ["t_env", "world_state", "Env", "env"];

/// The scope in which an environment's names are made: the global names of
/// the network that start with one of [`ENVIRONMENT_NAMES`]. A name made
/// from the base `b` is `b` or `b_<n>`, so only names that start with `b`
/// can take it, and the scope needs no other (a network of `n` leaves has
/// some `2n` global names, hashing them all would be most of the work of
/// adding the environment).
fn environment_scope(nta: &Nta) -> Names {
    let clocks = nta.clocks.iter().map(|c| c.name.as_str());
    let vars = nta.vars.iter().map(|v| v.name.as_str());
    let channels = nta.channels.iter().map(|c| c.name.as_str());
    let templates = nta.templates.iter().map(|t| t.name.as_str());
    let all = clocks.chain(vars).chain(channels).chain(templates).chain(nta.system.iter().map(|p| p.name.as_str()));
    Names::with_taken(all.filter(|name| ENVIRONMENT_NAMES.iter().any(|base| name.starts_with(base))))
}

/// Adds (or replaces) the environment template and its process.
fn push_environment(
    nta: &mut Nta,
    names: &mut Names,
    locations: Vec<Location>,
    initial: LocationId,
    edges: Vec<Edge>,
) -> TemplateId {
    // A network has at most one environment: a new one replaces the old in place.
    let id = nta.interface.environment.unwrap_or(TemplateId(nta.templates.len() as u32));
    let name = names.fresh("Env");
    let process_name = names.fresh("env");
    let template = Template { name, locations, initial, edges, node: None };
    let process = Process { name: process_name, template: id };
    if id.index() < nta.templates.len() {
        nta.templates[id.index()] = template;
        nta.system[id.index()] = process;
    } else {
        nta.templates.push(template);
        nta.system.push(process);
    }
    nta.interface.environment = Some(id);
    id
}

/// A location of an environment: no invariant, no node, no particular role.
fn environment_location(name: impl Into<String>, kind: LocationKind) -> Location {
    Location { name: name.into(), kind, invariant: vec![], node: None, role: LocationRole::Other }
}
