//! Synthesis (paper Problem 1, SEMANTICS.md 7): the shortest run of a
//! [`World`] whose timed word makes the root of a tree decide a goal.
//!
//! # What is searched
//!
//! A run of the world is a path `s_0 → s_1 → …` from [`World::initial`];
//! its timed word observes `s_k` at its arrival time `t_k` (the sum of the
//! durations so far, `t_0 = 0`). The run is a solution when the root
//! decides the goal ([`Goal::Success`] by default, [`Goal::Failure`] to
//! falsify) **on a prefix**: at the observation of some `s_k`, as the
//! monitor's `step` reports it. Among solutions the search returns one of
//! least total duration, then of fewest steps (transitions); ties are broken
//! by the order in which the world lists successors, so the answer is
//! deterministic.
//!
//! # `finish()` does not count
//!
//! SEMANTICS.md 4.2 closes a trace with `finish()`: every running node then
//! decides as if no observation could follow, so an open `always` window
//! succeeds and an open `eventually` window fails. A world run that ends is
//! a robot that stops moving, not a world in which time stops: the robot is
//! still in its last state while the windows it leaves open run out. Letting
//! `finish()` decide would make "stop at time 0" a run that satisfies
//! `always[0, 10] safe`, a success that no physical continuation of the run
//! gives. So the root must decide on the observations themselves; a world in
//! which the robot may wait must say so with a waiting transition (a
//! self-loop with a duration). A run written with `-o` and monitored with
//! `tbt monitor --finish` therefore has the same verdict with and without
//! the `finish()` (the root has decided before it).
//!
//! # How: a product explored completely, with exact time
//!
//! The tree's network of timed automata ([`tbt_core::automata::build`], the
//! network `check` explores, without an environment) is run concretely as
//! the simulator of tbt-core runs it: at each observation the proposition
//! variables are set from the world state, the observation broadcast is
//! received, and the committed cascade runs to rest (it must be
//! deterministic, which the construction guarantees). A **product state** is
//! the world state, every process's location and every variable's value
//! (the network at rest after an observation), and the value of every clock
//! that is *active* there (read before being reset on some path; the others
//! cannot matter, see the network module).
//!
//! Time is exact. Every duration and every clock constant is an integer
//! number of ticks of `2^-80` (a duration that is not, such as `1e-30`, is an
//! error naming it), held in an `i128`; sums and comparisons are integer
//! operations, so a window edge is decided as SEMANTICS.md 1 decides it on
//! exact real values. A clock is capped one tick above the largest constant
//! it is compared with: every comparison gives the same answer for all
//! values above the largest constant, and clocks only grow between resets.
//! Locations, bounded variables and capped clocks take finitely many values,
//! so for a finite (reachable part of the) world the product is finite, and
//! a search that exhausts it without reaching the goal proves that no run
//! does: that "no" is a proof, never a bounded search's failure.
//!
//! # How product states are stored
//!
//! The network's part of a product state (locations, variables, active
//! clocks) takes few values compared with the world's: on a grid, every
//! cell the robot can be in while the same leaf waits with the same clock
//! value shares it. Network states are therefore numbered once, and a
//! product state is the world state and that number (the world state and
//! four bytes in the table, no allocation per state). And the network's run
//! is deterministic: the network state after an observation depends only on
//! the one before, the valuation observed and the time elapsed, so each such
//! triple is computed once (the committed cascade, the clock updates) and
//! looked up after; expanding a product state is then the world's
//! successors, their valuations and two table look-ups each. A hand-written
//! table rather than a crate: the tables are `indexmap`'s, the numbering is
//! the index of an entry.
//!
//! The search is uniform-cost (Dijkstra) on the key (arrival time in ticks,
//! steps, order of discovery): the first goal state taken from the queue is a
//! solution of least duration, then fewest steps. States in which the root
//! decided the other value are dropped (a decision is final).
//!
//! # Checked by the monitor
//!
//! The run found is replayed through [`tbt_core::Monitor`] with the
//! props given (the same functions of the world states): the root must
//! decide the goal at the last observation and run before it; the node
//! decisions reported ([`SynthRun::decisions`]) are read from that replay.
//! A disagreement is an [`Error::Internal`], never a wrong answer. Arrival
//! times are sums of durations; when such a sum is not a double (durations
//! such as `0.1`), the run's time stamps are the nearest doubles, and the
//! replay on them must still agree, else [`Error::InexactTime`].
//!
//! # Outside the automata fragment
//!
//! A tree with a leaf the automata do not cover (nested windows, see
//! [`tbt_core::automata`]) is refused with [`Error::Automata`] (its
//! `Unsupported` names the leaf): the monitor's state cannot be made finite
//! in general, so no proof of "no" would be available.
//!
//! # Limits
//!
//! [`SynthOptions::max_states`] and [`SynthOptions::time_limit`] stop the
//! search with [`Error::Limit`] (neither "yes" nor "no": the JSON contract of
//! `tbt synth` has only those two answers), which says how much was explored.
//!
//! # Example
//!
//! ```
//! use tbt_core::{Formula, Node, Props, Tree};
//! use tbt_verify::{SynthAnswer, SynthOptions, World, synthesize};
//!
//! /// A corridor of cells 0..=5; each move takes 1 time unit, waiting 2.
//! struct Corridor;
//! impl World for Corridor {
//!     type State = i32;
//!     fn initial(&self) -> i32 { 0 }
//!     fn successors(&self, x: &i32, out: &mut Vec<(i32, f64)>) {
//!         out.push((*x, 2.0));
//!         if *x < 5 { out.push((x + 1, 1.0)); }
//!         if *x > 0 { out.push((x - 1, 1.0)); }
//!     }
//! }
//! let reach = |p: &str, b| Node::action(Formula::eventually(0.0, b, Formula::prop(p)).unwrap());
//! let tree = Tree::new(Node::sequence([reach("at_end", 10.0), reach("at_start", 10.0)])).unwrap();
//! let props = Props::new().with("at_end", |x: &i32| *x == 5).with("at_start", |x: &i32| *x == 0);
//! let found = synthesize(&tree, &props, &Corridor, &SynthOptions::default()).unwrap();
//! assert_eq!(found.answer, SynthAnswer::Yes);
//! let run = found.run.unwrap();
//! assert_eq!(run.duration, 10.0);
//! assert_eq!(run.steps.len(), 11); // 0, 1, …, 5, 4, …, 0
//! assert_eq!(run.steps[5], (5.0, 5));
//!
//! // Within 4 time units the end is out of reach: a proof.
//! let tree = Tree::new(reach("at_end", 4.0)).unwrap();
//! let none = synthesize(&tree, &props, &Corridor, &SynthOptions::default()).unwrap();
//! assert_eq!((none.answer, none.run.is_none()), (SynthAnswer::No, true));
//! ```
//!
//! The search and its tables are here; what a synthesis answers (the
//! goal, the options, the run and their text and JSON) is in
//! `synth/answer.rs`.

use std::cmp::Reverse;
use std::collections::BinaryHeap;
use std::hash::BuildHasherDefault;
use std::time::Instant;

use indexmap::IndexMap;
use indexmap::map::Entry as MapEntry;
use tbt_core::automata::{self, exact_time_unit};
use tbt_core::{Props, Ternary, Tree};

use crate::network::{Discrete, FastHasher, Network, Part};
use crate::questions::replay_states;
use crate::report::Explored;
use crate::world::World;
use crate::{Error, Progress};

mod answer;

pub use answer::{Goal, SynthAnswer, SynthOptions, SynthRun, Synthesis};

/// The exponent of a tick: times are integers of `2^TICK_EXPONENT`.
const TICK_EXPONENT: i32 = -80;

/// `x` in ticks, if it is a finite non-negative whole number of ticks that
/// an `i128` holds.
fn ticks(x: f64) -> Option<i128> {
    if !(x.is_finite() && x >= 0.0) {
        return None;
    }
    if x == 0.0 {
        return Some(0);
    }
    let bits = x.to_bits();
    let exponent = ((bits >> 52) & 0x7ff) as i32;
    let fraction = bits & ((1u64 << 52) - 1);
    let (mantissa, e) = if exponent == 0 { (fraction, -1074) } else { (fraction | (1u64 << 52), exponent - 1075) };
    let shift = e - TICK_EXPONENT;
    if shift >= 0 {
        let m = i128::from(mantissa);
        (shift < 127 - 53).then(|| m << shift)
    } else {
        let low = (-shift) as u32;
        (low < 64 && mantissa.trailing_zeros() >= low).then(|| i128::from(mantissa >> low))
    }
}

/// Ticks as the nearest double, and whether it is exact.
fn seconds_of(t: i128) -> (f64, bool) {
    let x = t as f64 * 2f64.powi(TICK_EXPONENT);
    (x, ticks(x) == Some(t))
}

/// The network's part of a product state: the network at rest (locations
/// and variables) and the values of the clocks active there, in ticks.
/// Stored once in [`Networks`]; a product state holds its number.
#[derive(Clone, PartialEq, Eq, Hash)]
struct NetworkState {
    discrete: Discrete,
    clocks: Box<[i128]>,
}

/// A product state: the world state and the number of its network state.
/// Many world states share a network state (every cell the robot can be in
/// while the same leaf waits with the same clock value), so the network's
/// locations, variables and clocks are kept once and a product state is
/// the world state and four bytes.
#[derive(Clone, PartialEq, Eq, Hash)]
struct Key<S> {
    world: S,
    network: u32,
}

type FastMap<K, V> = IndexMap<K, V, BuildHasherDefault<FastHasher>>;

/// Every network state met, numbered, with the root's decision in it, and
/// every observation computed: the network's run is deterministic, so the
/// network state after an observation depends only on the state before, the
/// valuation observed and the time elapsed; it is computed once and looked
/// up after (the world supplies many transitions with the same valuation
/// and duration from states with the same network state).
#[derive(Default)]
struct Networks {
    states: FastMap<NetworkState, Ternary>,
    valuations: FastMap<Box<[bool]>, ()>,
    /// `(network state, valuation, elapsed ticks)` → the network state after.
    observed: std::collections::HashMap<(u32, u32, i128), u32, BuildHasherDefault<FastHasher>>,
}

impl Networks {
    /// The number of `state`, stored if new.
    fn intern(&mut self, product: &Product, state: NetworkState) -> Result<u32, Error> {
        let n = self.states.len();
        let entry = self.states.entry(state);
        let i = entry.index();
        if i == n {
            if i >= NO_PARENT as usize {
                return Err(Error::Model("more than 2^32 network states".into()));
            }
            let root = product.root(&entry.key().discrete);
            entry.or_insert(root);
        }
        Ok(i as u32)
    }

    /// The number of `valuation`, stored if new (no allocation when known).
    fn valuation(&mut self, valuation: &[bool]) -> u32 {
        match self.valuations.get_index_of(valuation) {
            Some(i) => i as u32,
            None => self.valuations.insert_full(valuation.into(), ()).0 as u32,
        }
    }

    fn get(&self, i: u32) -> &NetworkState {
        self.states.get_index(i as usize).expect("interned network states are stored").0
    }

    fn root(&self, i: u32) -> Ternary {
        *self.states.get_index(i as usize).expect("interned network states are stored").1
    }

    /// The network state after an observation of `valuation` (numbered
    /// `number`) when `dt` ticks have passed in `from`.
    fn observe(
        &mut self,
        product: &Product,
        from: u32,
        valuation: &[bool],
        number: u32,
        dt: i128,
    ) -> Result<u32, Error> {
        if let Some(&next) = self.observed.get(&(from, number, dt)) {
            return Ok(next);
        }
        let state = self.get(from);
        let mut clocks = product.clocks(&state.discrete, &state.clocks);
        product.elapse(&mut clocks, dt);
        let d = product.observe(&state.discrete, valuation, &mut clocks)?;
        let key = product.key(d, &clocks);
        let next = self.intern(product, key)?;
        self.observed.insert((from, number, dt), next);
        Ok(next)
    }

    /// Bytes held by the network states and the observations.
    fn bytes(&self) -> usize {
        let states: usize = self
            .states
            .keys()
            .map(|k| {
                std::mem::size_of::<(NetworkState, Ternary, u64)>()
                    + std::mem::size_of_val(&k.discrete[..])
                    + std::mem::size_of_val(&k.clocks[..])
            })
            .sum();
        let observed = self.observed.len() * std::mem::size_of::<((u32, u32, i128), u32, u64)>();
        let valuations: usize = self.valuations.keys().map(|v| v.len() + 32).sum();
        states + observed + valuations
    }
}

/// How a product state was reached.
struct Entry {
    time: i128,
    steps: u32,
    parent: u32,
    done: bool,
}

const NO_PARENT: u32 = u32::MAX;

/// The tree's network run concretely, one observation at a time.
struct Product {
    net: Network,
    observe: usize,
    props: Vec<usize>,
    /// The ticks of the network's time unit.
    unit: i128,
    /// Per clock: one tick above its largest constant.
    caps: Vec<i128>,
    root: usize,
    success: i64,
    failure: i64,
}

impl Product {
    fn new(tree: &Tree) -> Result<Product, Error> {
        let unit = exact_time_unit(tree)?;
        let nta = automata::build(tree, unit)?;
        let unit_ticks = ticks(unit).filter(|&u| u > 0).ok_or_else(|| {
            Error::Model(format!("the time unit {unit} of the tree's bounds is finer than 2^{TICK_EXPONENT}"))
        })?;
        let net = Network::new(nta)?;
        let base = net.len();
        let caps = (0..net.nta.clocks.len())
            .map(|c| {
                let largest = net.lower[c].max(net.upper[c]);
                i128::from(largest)
                    .checked_mul(unit_ticks)
                    .and_then(|x| x.checked_add(1))
                    .ok_or_else(|| Error::Model(format!("a clock constant of {largest} × {unit} is too large")))
            })
            .collect::<Result<Vec<_>, _>>()?;
        let i = &net.nta.interface;
        Ok(Product {
            observe: i.observe.index(),
            props: i.props.iter().map(|v| base + v.index()).collect(),
            unit: unit_ticks,
            caps,
            root: i.root.index(),
            success: i64::from(i.success.0),
            failure: i64::from(i.failure.0),
            net,
        })
    }

    /// The root's decision in `d`.
    fn root(&self, d: &[i64]) -> Ternary {
        let l = d[self.root];
        if l == self.success {
            Ternary::Success
        } else if l == self.failure {
            Ternary::Failure
        } else {
            Ternary::Running
        }
    }

    fn clocks_hold(&self, d: &[i64], parts: &[Part], clocks: &[i128]) -> bool {
        parts.iter().all(|&part| {
            self.net.edge(d, part).clocks.iter().all(|c| {
                let bound = i128::from(c.bound) * self.unit;
                c.op.holds(clocks[c.clock.index()].cmp(&bound))
            })
        })
    }

    fn apply(&self, d: &[i64], parts: &[Part], clocks: &mut [i128]) -> Result<Discrete, Error> {
        let (next, reset) = self.net.apply(d, parts)?;
        for c in reset {
            clocks[c as usize] = 0;
        }
        Ok(next)
    }

    /// One observation with `valuation` (in the order of the tree's props):
    /// the broadcast, then the committed cascade to rest.
    fn observe(&self, d: &[i64], valuation: &[bool], clocks: &mut [i128]) -> Result<Discrete, Error> {
        let mut d = d.to_vec();
        for (&v, &b) in self.props.iter().zip(valuation) {
            d[v] = i64::from(b);
        }
        let mut parts = Vec::new();
        for p in 0..self.net.len() {
            let mut edges = self.net.receivers(&d, p, self.observe);
            if let Some(first) = edges.next() {
                if edges.next().is_some() {
                    return Err(self.choice(&d, p));
                }
                parts.push(first);
            }
        }
        let mut d = self.apply(&d, &parts, clocks)?;
        let mut steps = 0;
        while self.net.any_committed(&d) {
            let mut moves = self.net.transitions(&d).into_iter().filter(|m| self.clocks_hold(&d, m, clocks));
            let Some(m) = moves.next() else {
                return Err(Error::Internal("the network is stuck in a committed location".into()));
            };
            if moves.next().is_some() {
                return Err(self.choice(&d, m[0].0 as usize));
            }
            d = self.apply(&d, &m, clocks)?;
            steps += 1;
            if steps > automata::MAX_CASCADE {
                return Err(Error::Internal("the network does not come to rest".into()));
            }
        }
        Ok(d)
    }

    fn choice(&self, d: &[i64], p: usize) -> Error {
        let t = &self.net.nta.templates[p];
        let l = t.location(tbt_core::automata::LocationId(d[p] as u32));
        Error::Internal(format!("the network has a choice in `{}` at `{}`", t.name, l.name))
    }

    /// The clocks of a product state as a full vector (inactive ones 0).
    fn clocks(&self, d: &[i64], active: &[i128]) -> Vec<i128> {
        let mut clocks = vec![0i128; self.caps.len()];
        for (c, &v) in self.net.active(d).iter().zip(active) {
            clocks[*c as usize] = v;
        }
        clocks
    }

    fn key(&self, discrete: Discrete, clocks: &[i128]) -> NetworkState {
        let active = self.net.active(&discrete).iter().map(|&c| clocks[c as usize]).collect();
        NetworkState { discrete, clocks: active }
    }

    fn elapse(&self, clocks: &mut [i128], dt: i128) {
        for (v, cap) in clocks.iter_mut().zip(&self.caps) {
            *v = v.saturating_add(dt).min(*cap);
        }
    }
}

/// The valuation of `state` in the order of `names`.
fn valuation<S>(props: &Props<S>, names: &[String], state: &S, out: &mut Vec<bool>) {
    out.clear();
    out.extend(names.iter().map(|n| props.holds(n, state).unwrap_or(false)));
}

/// Synthesizes the shortest run of `world` (least total duration, then
/// fewest steps) whose timed word makes the root of `tree` decide
/// `options.goal` on a prefix, with the propositions `props` evaluated on
/// the world's states. See the [module documentation](self) for the
/// semantics and the algorithm.
///
/// # Errors
/// [`Error::Props`] if `props` lacks a proposition of the tree;
/// [`Error::Automata`] for a tree outside the automata fragment (or bounds
/// the automata cannot hold); [`Error::Duration`] for a transition whose
/// duration is not a finite number `> 0` (or is finer than `2^-80`);
/// [`Error::Limit`] when a limit of `options` is hit; [`Error::InexactTime`]
/// when the run's arrival times are not doubles and the monitor decides
/// otherwise on the nearest ones; [`Error::Internal`] for a disagreement
/// with the monitor (a bug).
pub fn synthesize<W: World>(
    tree: &Tree,
    props: &Props<W::State>,
    world: &W,
    options: &SynthOptions,
) -> Result<Synthesis<W::State>, Error> {
    let start = Instant::now();
    let names = tree.props();
    for n in names {
        if !props.names().any(|m| m == n) {
            return Err(Error::Props(tbt_core::MissingProp(n.clone())));
        }
    }
    let product = Product::new(tree)?;
    let goal = options.goal.value();
    let report = |states: usize| {
        if let Some(p) = &options.progress {
            p.call(Progress { states, seconds: start.elapsed().as_secs_f64() });
        }
    };
    let mut stored: FastMap<Key<W::State>, Entry> = IndexMap::default();
    let mut networks = Networks::default();
    let mut heap: BinaryHeap<Reverse<(i128, u32, u32)>> = BinaryHeap::new();
    let mut val = Vec::with_capacity(names.len());
    let mut successors = Vec::new();

    let initial = world.initial();
    valuation(props, names, &initial, &mut val);
    let mut clocks = vec![0i128; product.caps.len()];
    let d = product.observe(&product.net.initial_discrete(), &val, &mut clocks)?;
    let first = networks.intern(&product, product.key(d, &clocks))?;
    let decided = networks.root(first);
    let mut found = None;
    if decided == Ternary::Running || decided == goal {
        stored.insert(
            Key { world: initial, network: first },
            Entry { time: 0, steps: 0, parent: NO_PARENT, done: false },
        );
        heap.push(Reverse((0, 0, 0)));
    }
    let mut expanded = 0usize;
    while let Some(Reverse((time, steps, i))) = heap.pop() {
        let (key, entry) = stored.get_index_mut(i as usize).expect("queued states are stored");
        if entry.done || (entry.time, entry.steps) != (time, steps) {
            continue;
        }
        entry.done = true;
        if networks.root(key.network) == goal {
            found = Some(i);
            break;
        }
        let network = key.network;
        successors.clear();
        world.successors(&key.world, &mut successors);
        expanded += 1;
        if expanded.is_multiple_of(256) {
            if let Some(limit) = options.time_limit
                && start.elapsed() > limit
            {
                report(stored.len());
                return Err(limit_error(
                    format!("the time limit of {} s was reached", limit.as_secs_f64()),
                    &stored,
                    &networks,
                    start,
                ));
            }
            if expanded.is_multiple_of(4096) {
                report(stored.len());
            }
        }
        for (next, duration) in successors.drain(..) {
            let dt = ticks(duration).filter(|&d| d > 0).ok_or_else(|| {
                Error::Duration(format!(
                    "a transition from the state reached at time {} after {steps} steps has duration {duration}: \
                     durations must be finite numbers > 0, whole multiples of 2^{TICK_EXPONENT}",
                    seconds_of(time).0
                ))
            })?;
            let arrival = time
                .checked_add(dt)
                .ok_or_else(|| Error::Duration("the arrival time overflows (more than 2^46 time units)".into()))?;
            valuation(props, names, &next, &mut val);
            let number = networks.valuation(&val);
            let after = networks.observe(&product, network, &val, number, dt)?;
            let decided = networks.root(after);
            if decided != Ternary::Running && decided != goal {
                continue;
            }
            let cost = (arrival, steps + 1);
            match stored.entry(Key { world: next, network: after }) {
                MapEntry::Occupied(mut o) => {
                    let e = o.get_mut();
                    if !e.done && cost < (e.time, e.steps) {
                        (e.time, e.steps, e.parent) = (cost.0, cost.1, i);
                        heap.push(Reverse((cost.0, cost.1, o.index() as u32)));
                    }
                }
                MapEntry::Vacant(v) => {
                    let j = v.index();
                    if options.max_states.is_some_and(|m| j >= m) || j >= NO_PARENT as usize {
                        report(j);
                        let n = options.max_states.unwrap_or(j);
                        return Err(limit_error(
                            format!("the limit of {n} product states was reached"),
                            &stored,
                            &networks,
                            start,
                        ));
                    }
                    v.insert(Entry { time: cost.0, steps: cost.1, parent: i, done: false });
                    heap.push(Reverse((cost.0, cost.1, j as u32)));
                }
            }
        }
    }
    report(stored.len());
    let explored = explored(&stored, &networks, start);
    let Some(goal_index) = found else {
        return Ok(Synthesis { goal: options.goal, answer: SynthAnswer::No, run: None, explored });
    };
    // The path, from the goal back to the initial state.
    let mut path = vec![];
    let mut i = goal_index;
    while i != NO_PARENT {
        let (key, entry) = stored.get_index(i as usize).expect("parents are stored");
        path.push((entry.time, key.world.clone()));
        i = entry.parent;
    }
    path.reverse();
    let mut exact = true;
    let steps: Vec<(f64, W::State)> = path
        .into_iter()
        .map(|(t, s)| {
            let (x, e) = seconds_of(t);
            exact &= e;
            (x, s)
        })
        .collect();
    let run = confirm(tree, props, steps, goal, exact)?;
    Ok(Synthesis { goal: options.goal, answer: SynthAnswer::Yes, run: Some(run), explored })
}

fn explored<S>(stored: &FastMap<Key<S>, Entry>, networks: &Networks, start: Instant) -> Explored {
    // Each stored product state: its key, its entry and the hash and index
    // of the table.
    let per_state = std::mem::size_of::<(Key<S>, Entry, u64, usize)>();
    let bytes = stored.len() * per_state + networks.bytes();
    Explored { states: stored.len(), seconds: start.elapsed().as_secs_f64(), bytes }
}

fn limit_error<S>(reason: String, stored: &FastMap<Key<S>, Entry>, networks: &Networks, start: Instant) -> Error {
    let e = explored(stored, networks, start);
    Error::Limit { reason, states: e.states, seconds: e.seconds }
}

/// Replays the run through the monitor: the root must decide `goal` at the
/// last observation and not before.
fn confirm<S: Clone>(
    tree: &Tree,
    props: &Props<S>,
    steps: Vec<(f64, S)>,
    goal: Ternary,
    exact: bool,
) -> Result<SynthRun<S>, Error> {
    let last = steps.len() - 1;
    let (_, verdicts, decisions) = replay_states(tree, props.clone(), steps.iter().map(|(t, s)| (*t, s)), false)?;
    let agrees = verdicts[last].value == goal
        && verdicts[last].at == Some(last)
        && verdicts[..last].iter().all(|v| v.value == Ternary::Running);
    if !agrees {
        let what = format!(
            "the monitor decides {} at observation {} of the synthesized run (the search: {goal} at {last})",
            verdicts[last].value,
            verdicts.iter().position(|v| v.is_decided()).map_or("none".into(), |k| k.to_string())
        );
        return Err(if exact {
            Error::Internal(what)
        } else {
            Error::InexactTime(format!(
                "{what}: the arrival times are not doubles (durations such as 0.1), and on the nearest doubles the \
                 decision moves; use durations that are whole numbers of a time unit"
            ))
        });
    }
    let mut monitor = tbt_core::Monitor::new(std::sync::Arc::new(tree.clone()), props.clone())
        .map_err(|e| Error::Internal(e.to_string()))?;
    for (t, s) in &steps {
        monitor.step(*t, s).map_err(|e| Error::Internal(e.to_string()))?;
    }
    let duration = steps[last].0;
    Ok(SynthRun { steps, duration, decisions, statuses: monitor.statuses() })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::Options;
    use crate::explore::{Control, explore};
    use tbt_core::{Formula, Node};

    /// A world given as lists: valuations of `p`, `q` and edges.
    struct Listed {
        valuations: Vec<[bool; 2]>,
        transitions: Vec<(usize, usize, f64)>,
    }

    impl World for Listed {
        type State = usize;
        fn initial(&self) -> usize {
            0
        }
        fn successors(&self, s: &usize, out: &mut Vec<(usize, f64)>) {
            out.extend(self.transitions.iter().filter(|t| t.0 == *s).map(|t| (t.1, t.2)));
        }
    }

    /// Whether the root's success (or failure) location is reachable in the
    /// zone graph of the tree's network with the world as its environment
    /// (the model `tbt export --world` writes).
    fn zone_reachable(tree: &Tree, world: &Listed, goal: Goal) -> bool {
        let mut nta = automata::build(tree, 1.0).unwrap();
        let valuations: Vec<Vec<bool>> = world
            .valuations
            .iter()
            .map(|v| tree.props().iter().map(|n| if n == "p" { v[0] } else { v[1] }).collect())
            .collect();
        automata::add_world_environment(&mut nta, 0, &valuations, &world.transitions).unwrap();
        let i = &nta.interface;
        let (root, target) = (i.root.index(), if goal == Goal::Success { i.success.0 } else { i.failure.0 });
        let net = Network::new(nta).unwrap();
        let mut found = false;
        explore(
            &net,
            &Options::default(),
            |_| Ok(Control::Continue),
            |_, _, succ| {
                found |= succ.state.discrete[root] == i64::from(target);
                Ok(if found { Control::Stop } else { Control::Continue })
            },
        )
        .unwrap();
        found
    }

    /// A deterministic stream of numbers (a linear congruential generator).
    struct Numbers(u64);

    impl Numbers {
        fn below(&mut self, n: u64) -> u64 {
            self.0 = self.0.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
            (self.0 >> 33) % n
        }
    }

    #[test]
    fn the_exported_world_model_reaches_the_goal_exactly_when_synthesis_finds_a_run() {
        let ev = |a, b, p: &str| Node::action(Formula::eventually(a, b, Formula::prop(p)).unwrap());
        let al = |a, b, p: &str| Node::action(Formula::always(a, b, Formula::prop(p)).unwrap());
        let trees = [
            Node::sequence([ev(0.0, 3.0, "p"), ev(0.0, 2.0, "q")]),
            Node::selector([Node::condition(Formula::prop("q")), ev(1.0, 3.0, "p")]),
            Node::parallel(1, 1, [al(0.0, 2.0, "p"), ev(0.0, 4.0, "q")]),
            Node::timeout(2.0, ev(0.0, 5.0, "p")),
            Node::retry(2, Node::sequence([ev(0.0, 2.0, "p"), Node::invert(ev(0.0, 1.0, "q"))])),
        ];
        let mut numbers = Numbers(7);
        let mut answers = [0usize; 2];
        for node in trees {
            let tree = Tree::new(node).unwrap();
            for _ in 0..30 {
                let n = 2 + numbers.below(3) as usize;
                let valuations = (0..n).map(|_| [numbers.below(2) == 1, numbers.below(2) == 1]).collect();
                let mut transitions = vec![];
                for s in 0..n {
                    for _ in 0..numbers.below(3) {
                        let d = [1.0, 1.0, 2.0][numbers.below(3) as usize];
                        transitions.push((s, numbers.below(n as u64) as usize, d));
                    }
                }
                let world = Listed { valuations, transitions };
                let props = {
                    let (a, b) = (world.valuations.clone(), world.valuations.clone());
                    Props::new().with("p", move |s: &usize| a[*s][0]).with("q", move |s: &usize| b[*s][1])
                };
                for goal in [Goal::Success, Goal::Failure] {
                    let options = SynthOptions { goal, ..SynthOptions::default() };
                    let ours = synthesize(&tree, &props, &world, &options).unwrap().answer == SynthAnswer::Yes;
                    assert_eq!(ours, zone_reachable(&tree, &world, goal), "{tree}, goal {goal}");
                    answers[usize::from(ours)] += 1;
                }
            }
        }
        assert!(answers[0] > 20 && answers[1] > 20, "both answers are exercised: {answers:?}");
    }

    #[test]
    fn ticks_are_exact() {
        assert_eq!(ticks(1.0), Some(1i128 << 80));
        assert_eq!(ticks(0.5), Some(1i128 << 79));
        assert_eq!(ticks(0.0), Some(0));
        assert_eq!(ticks(-1.0), None);
        assert_eq!(ticks(f64::NAN), None);
        assert_eq!(ticks(1e-30), None);
        assert!(ticks(0.1).is_some());
        assert_eq!(ticks(2f64.powi(-80)), Some(1));
        assert_eq!(ticks(1e40), None);
        for x in [1.0, 3.0, 0.25, 1e6, 0.1] {
            assert_eq!(seconds_of(ticks(x).unwrap()), (x, true));
        }
        // 3 × 0.1 as an exact sum is not a double.
        let (x, exact) = seconds_of(3 * ticks(0.1).unwrap());
        assert!(!exact && (x - 0.3).abs() < 1e-15);
    }
}
