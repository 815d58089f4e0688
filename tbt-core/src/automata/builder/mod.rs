//! From a tree to a network of timed automata (Sec. 6.1 of the paper).
//!
//! The builder works in two passes over the tree: it allocates every node's
//! locations and declarations in its template, then wires their edges, each
//! node with the exits its parent gives it. One file per concern:
//! `template` (a template under construction, and how a continuation becomes
//! edges), `continuation` (where edges lead, a node's exits), `leaf`,
//! `control` (Sequence, Selector, Not), `decorators` (Timeout, Retry,
//! Repeat) and `parallel` (Algorithm 2 and the child templates).
//!
//! # Shape of the network
//!
//! * One **root template** runs the tree. Sequence, Selector, Not, Timeout,
//!   Retry and Repeat nodes are composed inside one template by wiring exits
//!   (Algorithm 1): the success exit of `T_i` leads straight to the entry of
//!   `T_{i+1}` in a Sequence, every failure to the Sequence's failure; a
//!   Selector is the same with the exits swapped, `Not` swaps its child's exits.
//! * A **Parallel** node with `N >= 2` children (Algorithm 2) puts each child in
//!   a template of its own; the Parallel keeps the counters `m` and `k` (Fig. 3c)
//!   in its parent's template, starts the children with a broadcast `run_P!`,
//!   and has each child process every observation through the binary channels
//!   `tick_c!`, answered by `success_c!`, `failure_c!` or `running_c!` (no new
//!   decision). The children are asked **in child order**, one at a time, so the
//!   counting order of SEMANTICS.md 4 is the automaton's order too. A Parallel
//!   with one child is that child (Algorithm 2, line 1).
//! * Observations arrive on the broadcast channel `obs`, after the environment
//!   has set the proposition variables (one Boolean per proposition). A node
//!   that starts processes the observation at which it starts: its entry is a
//!   **committed** location, so hand-over at the same observation takes no time
//!   and no other process can interleave.
//! * A leaf waits for the next observation in a normal location `W`; on `obs?`
//!   (or `tick_c?` in a child template) it moves to a committed location whose
//!   edges read the new valuation and the leaf clock (receiving edges of a
//!   broadcast carry no clock guard, as UPPAAL requires).
//! * `Timeout[b]` resets a clock `to` at its start; its child's success counts
//!   only if `to <= b`, and whenever the child ends processing an observation
//!   still running with `to > b`, the Timeout fails. `Retry[n]` / `Repeat[n]`
//!   (`n >= 2`) count finished attempts in `r` and restart the child at the same
//!   observation; a clock `z`, reset at every attempt, tells whether the
//!   failing attempt started at this very observation (`z == 0`: time stamps
//!   strictly increase), in which case a fresh attempt would decide the same and
//!   the node decides at once (as the monitor does).
//! * Once a Parallel has decided at child `i`, it still asks children
//!   `i+1..N` (locations `drain`/`dret`) to process the observation, ignoring
//!   their answers, and leaves by the exit its counters tell (`m == M`: success)
//!   only then: every started node processes each observation completely
//!   (SEMANTICS.md 4), so a child that decides there by its own run is `Done`,
//!   one still running is `Halted`.
//!
//! # The end of the trace (`finish()`, SEMANTICS.md 4.2)
//!
//! The environment ends the trace right after the last observation, before any
//! time passes ([`add_trace_environment_with_finish`](crate::automata::add_trace_environment_with_finish)): it sets the Boolean
//! `finished` and broadcasts `close!`. Every template has a *closing flag*:
//! `finished` in the root template, and in the template of a child of a
//! Parallel `P` the Boolean `closing_P`, which `P` clears when it starts and
//! sets for its closing pass.
//!
//! * A leaf waiting in `W` moves on `close?` (root template) or on its `tick`
//!   (child template) to its committed step location, as for an observation;
//!   there, if the closing flag is set, one edge takes the leaf's **closing
//!   decision**, the ternary value with `open` false: each temporal atom still
//!   `R` becomes `F` (`eventually`, `until`: no observed position of the window
//!   satisfied it) or `S` (`always`: none violated it), and the leaf's Boolean
//!   combination of its atoms is then decided. It depends on the waiting
//!   location only (no clock, no valuation), so the leaf stays deterministic:
//!   every other edge of the step location requires the flag to be clear.
//! * A node started while its template's closing flag is set (a hand-over or a
//!   restart during `finish()`) starts at the last position and processes the
//!   last observation (the valuation variables still hold it, and no time has
//!   passed); a leaf that would then wait takes its closing decision instead,
//!   at once. Decisions propagate up through the same exits as during an
//!   observation, so Sequence, Selector, Not, Timeout (its clock still reads
//!   `t_n - t_s <= b`), Retry and Repeat close by their own rules in committed
//!   locations.
//! * A Parallel `P` woken by `close?` (or by a `tick` while its own template's
//!   flag is set) makes a **closing pass**: it sets `closing_P` and asks its
//!   children in child order, so their closing decisions are counted in child
//!   order. A Parallel *started* during `finish()` first makes an ordinary pass
//!   with `closing_P` clear (every child processes the last observation, and the
//!   decisions there are counted first), and then, still undecided, a closing
//!   pass. After a closing pass every child has decided, so `P` has decided.
//!
//! Names come from node labels (or `n<pre-order index>` for unlabelled nodes),
//! propositions keep their names when they are identifiers, and every name
//! is made an identifier unique in its scope (letters, digits and `_`). Which
//! words a model checker reserves is left to its printer (`tbt-uppaal`),
//! which renames what its target cannot read.

use rustc_hash::FxHashMap;
use std::rc::Rc;

mod continuation;
mod control;
mod decorators;
mod leaf;
mod parallel;
mod template;

use super::events::{EdgeEvent, EdgeEvents};
use super::leaf::{LeafError, LeafLimit, LeafMachine, MAX_LEAF_HOLDS, MAX_LEAF_PROPS, MAX_LEAF_STATES, Shapes};
use super::model::*;
use super::names::Names;
use super::units::ClockScale;
use super::{AutomataError, Limit};
use crate::tree::{NodeId, NodeKind, Tree};
use continuation::{Arrival, Continuation, Exits};
use decorators::{AttemptCounter, TimeoutClock};
use leaf::LeafLocations;
use parallel::ParallelLocations;
use template::TemplateBuilder;

/// The locations and declarations allocated for one node in its template.
#[derive(Clone, Debug)]
enum Allocation {
    /// Nothing of its own (Sequence, Selector, Not, single-child Parallel,
    /// one-attempt Retry/Repeat).
    Nothing,
    /// A leaf's entry, waiting and step locations and clocks.
    Leaf(LeafLocations),
    /// A Timeout's clock.
    Timeout(TimeoutClock),
    /// The attempt counter of a Retry or Repeat.
    Attempts(AttemptCounter),
    /// A multi-child Parallel's locations, counters and channels.
    Parallel(ParallelLocations),
}

/// The network under construction.
struct Builder<'a> {
    tree: &'a Tree,
    /// How time bounds become clock constants.
    scale: ClockScale,
    /// The global names.
    names: Names,
    clocks: Vec<Clock>,
    vars: Vec<Var>,
    channels: Vec<Channel>,
    /// The templates, reserved in order and filled in when built.
    templates: Vec<Option<(Template, Vec<Vec<EdgeEvent>>)>>,
    /// The variable of every proposition, in the order of [`Tree::props`].
    props: Vec<VarId>,
    /// The variable of every proposition, by name.
    prop_vars: FxHashMap<&'a str, VarId>,
    /// The automaton of every leaf and the leaf's own propositions, in the
    /// order of the automaton's (by node index).
    leaves: Vec<Option<(Rc<LeafMachine>, Vec<&'a str>)>>,
    /// What every node was allocated (by node index).
    allocations: Vec<Allocation>,
    /// The base of every node's names: its label, else `n<index>`.
    node_names: Vec<Rc<str>>,
    /// The Boolean `finished`: set by the environment when the trace ends.
    finished: VarId,
    /// The broadcast channel on which the environment ends the trace.
    close: ChannelId,
    /// `false` when the caller only wants the network ([`build`]): the
    /// events of the edges are then not recorded (they are an allocation
    /// per edge).
    records_events: bool,
}

impl Builder<'_> {
    /// A clock named `prefix` followed by `base` (a node's name).
    fn clock(&mut self, prefix: &str, base: &str) -> ClockId {
        let name = self.names.fresh_joined(prefix, base);
        self.clocks.push(Clock { name });
        ClockId(self.clocks.len() as u32 - 1)
    }

    fn var(&mut self, base: &str, kind: VarKind) -> VarId {
        let name = self.names.fresh(base);
        self.vars.push(Var { name, kind });
        VarId(self.vars.len() as u32 - 1)
    }

    fn channel(&mut self, base: &str, kind: ChannelKind) -> ChannelId {
        let name = self.names.fresh(base);
        self.channels.push(Channel { name, kind });
        ChannelId(self.channels.len() as u32 - 1)
    }

    /// The clock constant of a time bound.
    fn ticks(&self, bound: f64, what: impl FnOnce() -> String) -> Result<i64, AutomataError> {
        self.scale.constant(bound, what)
    }

    /// The base of the names of `id`'s locations and declarations.
    fn node_name(&self, id: NodeId) -> Rc<str> {
        Rc::clone(&self.node_names[id.index()])
    }

    /// Pass 1: allocates the locations and declarations of `id`'s subtree in
    /// `template`, in pre-order (children of a multi-child Parallel get their
    /// own templates later).
    fn allocate(&mut self, template: &mut TemplateBuilder, id: NodeId) -> Result<(), AutomataError> {
        let tree = self.tree;
        let node = tree.node(id);
        let allocation = match node.kind() {
            NodeKind::Action(_) | NodeKind::Condition(_) => Allocation::Leaf(self.allocate_leaf(template, id)),
            NodeKind::Timeout(bound) => Allocation::Timeout(self.allocate_timeout(id, *bound)?),
            NodeKind::Retry(n) | NodeKind::Repeat(n) if *n >= 2 => {
                Allocation::Attempts(self.allocate_attempts(id, *n)?)
            }
            NodeKind::Parallel { success, failure } if node.children().len() >= 2 => {
                // The children run in templates of their own.
                let locations = self.allocate_parallel(template, id, *success, *failure);
                self.allocations[id.index()] = Allocation::Parallel(locations);
                return Ok(());
            }
            _ => Allocation::Nothing,
        };
        self.allocations[id.index()] = allocation;
        for &child in node.children() {
            self.allocate(template, child)?;
        }
        Ok(())
    }

    /// Where `id` starts: its entry location, the updates of its start, and
    /// the nodes started in this template (in pre-order; the children of a
    /// multi-child Parallel start in their own templates).
    fn start(&self, id: NodeId) -> (LocationId, Vec<Update>, Vec<EdgeEvent>) {
        let node = self.tree.node(id);
        let (location, updates, mut events) = match &self.allocations[id.index()] {
            Allocation::Leaf(leaf) => (leaf.entry, vec![], vec![]),
            Allocation::Parallel(parallel) => (parallel.entry, vec![], vec![]),
            Allocation::Timeout(timeout) => {
                let (location, mut updates, events) = self.start(node.children()[0]);
                updates.insert(0, Update::ResetClock(timeout.clock));
                (location, updates, events)
            }
            Allocation::Attempts(attempts) => {
                let (location, mut updates, events) = self.start(node.children()[0]);
                updates.splice(0..0, attempts.first_attempt());
                (location, updates, events)
            }
            Allocation::Nothing => self.start(node.children()[0]),
        };
        if self.records_events {
            events.insert(0, EdgeEvent::Start(id));
        }
        (location, updates, events)
    }

    /// [`Builder::start`] as a continuation.
    fn start_continuation(&self, id: NodeId) -> Continuation {
        let (location, updates, events) = self.start(id);
        Continuation::Go(Arrival { location, updates, reply: None, events })
    }

    /// Pass 2: the edges of `id`'s subtree, with exits `exits`.
    fn wire(&mut self, template: &mut TemplateBuilder, id: NodeId, exits: &Exits) -> Result<(), AutomataError> {
        let kind = self.tree.node(id).kind();
        match (kind, self.allocations[id.index()].clone()) {
            (NodeKind::Action(_) | NodeKind::Condition(_), Allocation::Leaf(leaf)) => {
                self.wire_leaf(template, id, &leaf, exits)
            }
            (NodeKind::Sequence | NodeKind::Selector, _) => self.wire_sequence_or_selector(template, id, exits),
            (NodeKind::Not, _) => self.wire_not(template, id, exits),
            (NodeKind::Timeout(_), Allocation::Timeout(timeout)) => self.wire_timeout(template, id, timeout, exits),
            (NodeKind::Retry(_) | NodeKind::Repeat(_), Allocation::Attempts(attempts)) => {
                self.wire_attempts(template, id, attempts, exits)
            }
            (NodeKind::Parallel { success, failure }, Allocation::Parallel(parallel)) => {
                self.wire_parallel(template, id, (*success, *failure), &parallel, exits)
            }
            (NodeKind::Parallel { .. } | NodeKind::Retry(_) | NodeKind::Repeat(_), Allocation::Nothing) => {
                self.wire_pass_through(template, id, exits)
            }
            (kind, allocation) => unreachable!("allocation {allocation:?} does not fit {}", kind.keyword()),
        }
    }

    /// Reserves the next template id (templates are numbered in the order
    /// they are started, parents before their children's templates).
    fn reserve(&mut self) -> TemplateId {
        self.templates.push(None);
        TemplateId(self.templates.len() as u32 - 1)
    }

    /// A new template for node `node`, named after `base`.
    fn new_template(&mut self, base: &str, node: NodeId, trigger: ChannelId, closing: VarId) -> TemplateBuilder {
        TemplateBuilder::new(self.names.fresh_joined("T_", base), node, trigger, closing, self.records_events)
    }

    /// Stores the built template `template` as `id`.
    fn finish_template(&mut self, id: TemplateId, template: TemplateBuilder, initial: LocationId) {
        self.templates[id.index()] = Some(template.finish(initial));
    }
}

/// Builds the network of `tree` with clock constants in ticks of `time_unit`
/// (every time bound must be an integer multiple of it, SEMANTICS.md 5), without
/// an environment (add one with [`add_trace_environment`] or
/// [`add_free_environment`]).
///
/// Fails if a leaf is outside the supported fragment (see the `leaf` module
/// documentation in [`crate::automata`]) or a bound is not a multiple of the unit.
///
/// [`add_trace_environment`]: crate::automata::add_trace_environment
/// [`add_free_environment`]: crate::automata::add_free_environment
pub fn build(tree: &Tree, time_unit: f64) -> Result<Nta, AutomataError> {
    check_unit(time_unit)?;
    build_scaled(tree, ClockScale::Ticks(time_unit), false).map(|(nta, _)| nta)
}

fn check_unit(time_unit: f64) -> Result<(), AutomataError> {
    if time_unit > 0.0 && time_unit.is_finite() { Ok(()) } else { Err(AutomataError::BadUnit(time_unit)) }
}

/// [`build`], and the events of every edge: which nodes an edge starts and
/// decides (for the statuses a simulation reports, and for checks that ask
/// about single nodes).
pub fn build_with_events(tree: &Tree, time_unit: f64) -> Result<(Nta, EdgeEvents), AutomataError> {
    check_unit(time_unit)?;
    build_scaled(tree, ClockScale::Ticks(time_unit), true)
}

/// The network of `tree` whose clock constants are ranks among the tree's
/// time constants (sorted, distinct, `0` first: see [`super::units`]), the
/// events of its edges, and the constant of every rank. Only a simulation
/// reads such a network: it compares clocks with the constants themselves,
/// so any finite bounds fit.
pub(crate) fn build_ranked(tree: &Tree) -> Result<(Nta, EdgeEvents, Vec<f64>), AutomataError> {
    let scale = ClockScale::ranks(tree);
    let ClockScale::Ranks(constants) = &scale else { unreachable!("ranks") };
    let constants = constants.clone();
    let (nta, events) = build_scaled(tree, scale, true)?;
    Ok((nta, events, constants))
}

/// The network of `tree` and, if `records_events`, the events of its edges
/// (else no events).
fn build_scaled(tree: &Tree, scale: ClockScale, records_events: bool) -> Result<(Nta, EdgeEvents), AutomataError> {
    let time_unit = scale.unit();
    let mut builder = Builder::new(tree, scale, records_events)?;
    let observe = builder.channel("obs", ChannelKind::Broadcast);
    builder.close = builder.channel("close", ChannelKind::Broadcast);
    let (success, failure) = builder.root_template(observe)?;
    let (templates, events): (Vec<Template>, EdgeEvents) =
        builder.templates.into_iter().map(|t| t.expect("every reserved template is built")).unzip();
    let mut names = builder.names;
    let system = templates
        .iter()
        .enumerate()
        .map(|(i, t)| Process {
            name: names.fresh(t.name.strip_prefix("T_").unwrap_or(&t.name)),
            template: TemplateId(i as u32),
        })
        .collect();
    let nta = Nta {
        time_unit,
        clocks: builder.clocks,
        vars: builder.vars,
        channels: builder.channels,
        templates,
        system,
        interface: Interface {
            observe,
            props: builder.props,
            root: TemplateId(0),
            success,
            failure,
            environment: None,
            close: builder.close,
            finished: builder.finished,
        },
    };
    debug_assert_eq!(nta.validate(), Ok(()));
    Ok((nta, events))
}

/// The limit a leaf exceeds, as the error says it.
fn leaf_limit(node: NodeId, leaf: String, limit: LeafLimit) -> Limit {
    match limit {
        LeafLimit::Propositions(count) => Limit::LeafPropositions { node, leaf, count, max: MAX_LEAF_PROPS },
        LeafLimit::NestedOperators(count) => Limit::LeafNestedOperators { node, leaf, count, max: MAX_LEAF_HOLDS },
        LeafLimit::Locations => Limit::LeafLocations { node, leaf, max: MAX_LEAF_STATES },
    }
}

impl<'a> Builder<'a> {
    /// A builder with the leaves of `tree` compiled, the proposition
    /// variables and `finished` declared, and the nodes named.
    fn new(tree: &'a Tree, scale: ClockScale, records_events: bool) -> Result<Builder<'a>, AutomataError> {
        let mut leaves = Vec::with_capacity(tree.len());
        let mut shapes = Shapes::default();
        for (id, n) in tree.iter() {
            leaves.push(match n.kind() {
                NodeKind::Action(f) | NodeKind::Condition(f) => {
                    let leaf = shapes.machine(f).map_err(|e| match e {
                        LeafError::Unsupported(subformula) => AutomataError::Unsupported { node: id, subformula },
                        LeafError::TooLarge(limit) => AutomataError::TooLarge(leaf_limit(id, f.to_string(), limit)),
                    })?;
                    Some(leaf)
                }
                _ => None,
            });
        }
        // Every node may declare a clock or two; every prop is a variable.
        let mut names = Names::with_capacity(2 * tree.len() + tree.props().len() + 8);
        let mut vars = Vec::new();
        let mut props = Vec::new();
        let mut prop_vars = FxHashMap::default();
        for p in tree.props() {
            vars.push(Var { name: names.fresh(p), kind: VarKind::Bool { init: false } });
            props.push(VarId(vars.len() as u32 - 1));
            prop_vars.insert(p.as_str(), VarId(vars.len() as u32 - 1));
        }
        // Node names: the label, else `n<index>`; unique among node names.
        let mut unique = Names::with_capacity(tree.len());
        let node_names = tree
            .iter()
            .map(|(id, n)| match n.label() {
                Some(label) => unique.fresh(label).into(),
                None => unique.fresh(&format!("n{}", id.0)).into(),
            })
            .collect();
        let mut builder = Builder {
            tree,
            scale,
            names,
            clocks: vec![],
            vars,
            channels: vec![],
            templates: vec![],
            props,
            prop_vars,
            leaves,
            allocations: vec![Allocation::Nothing; tree.len()],
            node_names,
            finished: VarId(0),
            close: ChannelId(0),
            records_events,
        };
        builder.finished = builder.var("finished", VarKind::Bool { init: false });
        Ok(builder)
    }

    /// About how many locations and edges the network's templates have in
    /// all, from the leaves' automata (most of a network), so that the root
    /// template, which holds all but the children of parallel nodes, grows
    /// its vectors once: an entry and two locations per waiting state; the
    /// entry's edges twice (a start splits on the end of the trace), and
    /// per waiting state its edges and the three that wake and close it.
    fn estimated_size(&self) -> (usize, usize) {
        let (mut locations, mut edges) = (3, 1);
        for (machine, _) in self.leaves.iter().flatten() {
            let waits = machine.states.len();
            locations += 1 + 2 * waits;
            edges += 2 * machine.entry.len() + machine.states.iter().map(|e| 3 + e.len()).sum::<usize>();
        }
        (locations, edges)
    }

    /// The root template, which runs the tree on `observe`: its success and
    /// failure locations.
    fn root_template(&mut self, observe: ChannelId) -> Result<(LocationId, LocationId), AutomataError> {
        let root = NodeId::ROOT;
        let id = self.reserve();
        let base = self.node_name(root);
        let mut template = self.new_template(&base, root, observe, self.finished);
        template.closer = Some(self.close);
        let (locations, edges) = self.estimated_size();
        template.reserve(locations, edges);
        let idle = template.location("idle", LocationKind::Normal, None, LocationRole::Idle);
        self.allocate(&mut template, root)?;
        let success = template.location("success", LocationKind::Normal, None, LocationRole::Success);
        let failure = template.location("failure", LocationKind::Normal, None, LocationRole::Failure);
        let (entry, updates, events) = self.start(root);
        template.edge_with(idle, entry, Guard::always(), Some(Sync::receive(observe)), updates, events);
        let exits = Exits {
            success: Continuation::go(success, vec![]),
            failure: Continuation::go(failure, vec![]),
            expiries: vec![],
            running: None,
        };
        self.wire(&mut template, root, &exits)?;
        self.finish_template(id, template, idle);
        Ok((success, failure))
    }
}
