//! Prints a spec's typed network (tbt-core's `__private::TypedNetwork`) as
//! Rust: the allocation-free monitor `NAMEAutomaton`.
//!
//! A printer only: the network, its clock constants and the events of its
//! edges come from tbt-core, built at compile time exactly as the simulator
//! of tbt-core builds them; this file turns each part into the item that
//! holds it, and takes the edges in the simulator's order:
//!
//! * one `enum` of locations per automaton; the current location of every
//!   automaton, every clock (the time stamp of its last reset), every
//!   variable and every node's status are fields of one `Copy` struct;
//! * one method per edge (`take_…`): its events, its updates, its target;
//! * one method per automaton and channel (`receive_…`): the number of the
//!   edge that receives on the channel in the current location, if its guard
//!   holds, and one per automaton (`take_AUTOMATON`) that takes it;
//! * `leave_AUTOMATON_LOCATION`, per location that a cascade may leave: the
//!   transitions from there (internal edges of a committed location, binary
//!   and broadcast synchronisations), tried in edge order; after an edge of
//!   the automaton alone it goes on at once from the target, when that is
//!   committed, so a hand-over is straight-line calls from edge to edge;
//! * for a network of one automaton alone ([`Printer::split`]), the cascade
//!   twice: `step_AUTOMATON_LOCATION` for `step` (reads the propositions its
//!   guards need from the observed state) and `finish_…` for `finish` (on
//!   the values that the step kept, [`Printer::closing`]), each with the
//!   value of `finished` known, so that no guard tests it;
//! * `observe` / `close`, the environment's broadcasts: with one receiving
//!   automaton, one `match` on its location that takes the edge and goes on
//!   with the cascade; with several, every receiver's edge is chosen before
//!   any is taken; `cascade`, one transition while an automaton is in a
//!   committed location (in the order of the automata, the first whose
//!   current location has an enabled one); `settle`, the cascade to rest.
//!
//! Going on from the target at once takes the same edges as the simulator:
//! the network is deterministic (the simulator refuses a network where two
//! moves are enabled at once while an automaton is committed), so a move
//! found enabled is the one the simulator takes, whichever automaton is
//! asked first.

use proc_macro2::{Ident, Literal, Span, TokenStream};
use quote::{format_ident, quote};
use tbt_core::__private::network::{
    AssignOp, ChannelKind, CmpOp, Constraint, Edge, EdgeEvent, Guard, IntTerm, LocationKind, Nta, SyncDir, Template,
    Update, VarKind,
};
use tbt_core::__private::{SpecAst, TypedNetwork, variant_name};

/// The printer's view of one automaton.
struct Automaton {
    /// Its index in the network.
    index: usize,
    /// Its name in the network.
    name: String,
    /// The field of its current location.
    field: Ident,
    /// Its enum of locations.
    enum_name: Ident,
    /// The variant of every location.
    variants: Vec<Ident>,
}

/// Which cascade a generated function runs in.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Phase {
    /// Either broadcast's: the guards read the propositions and `finished`
    /// from their fields (a network of several automata).
    Any,
    /// `step`'s: `finished` is false, the propositions are read from the
    /// observed state where a guard needs them.
    Step,
    /// `finish`'s: `finished` is true, the propositions are the values kept
    /// from the last observation.
    Finish,
}

/// How a guard of `step`'s cascade reads a proposition (elsewhere it reads
/// its field).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum PropRead {
    /// From the local that the function set at its start (`prop_NAME`).
    Local,
    /// By calling its function on the state.
    Call,
}

/// Everything the printer needs to name.
struct Printer<'a> {
    net: &'a TypedNetwork,
    automata: Vec<Automaton>,
    /// The type of the observed state.
    state: TokenStream,
    /// Per proposition: its Boolean variable, the path of its function and
    /// its name.
    props: Vec<(usize, (TokenStream, String))>,
    /// The variable `finished`.
    finished: usize,
    /// Whether `step` and `finish` get cascades of their own
    /// ([`Printer::split`]).
    split: bool,
    /// Per automaton, the locations that `finish`'s cascade may leave
    /// ([`Printer::finish_reach`]; with `split` only).
    finish_reach: Vec<(usize, Vec<bool>)>,
    /// `(automaton, location, propositions)`: the propositions that
    /// `finish`'s cascade reads when it starts in that location, kept by
    /// `step` (with `split` only; [`Printer::kept`]).
    kept: Vec<(usize, usize, Vec<usize>)>,
    /// `(automaton, edge)`: the internal edges between committed locations
    /// that close a cycle of them (a `repeat` or `retry` whose child decides
    /// at once); the cascade does not go on through them by a direct call,
    /// so that the calls nest no deeper than the automaton has locations
    /// (the loop of `settle` takes the next round).
    cycle_edges: Vec<(usize, usize)>,
}

/// The edges of `template` that close a cycle of internal edges between
/// committed locations: the back edges of a depth-first search over them.
fn cycle_edges(template: &Template) -> Vec<usize> {
    let committed = |l: usize| template.locations[l].kind == LocationKind::Committed;
    let out = |l: usize| {
        template
            .edges
            .iter()
            .enumerate()
            .filter(move |(_, e)| e.source.index() == l && e.sync.is_none() && committed(e.target.index()))
            .map(|(i, e)| (i, e.target.index()))
    };
    // 0: not seen, 1: on the path, 2: done.
    let mut state = vec![0u8; template.locations.len()];
    let mut back = Vec::new();
    for root in (0..template.locations.len()).filter(|&l| committed(l)) {
        if state[root] != 0 {
            continue;
        }
        state[root] = 1;
        let mut path: Vec<(usize, Vec<(usize, usize)>)> = vec![(root, out(root).collect())];
        while let Some((l, next)) = path.last_mut() {
            let l = *l;
            match next.pop() {
                Some((edge, target)) => match state[target] {
                    0 => {
                        state[target] = 1;
                        path.push((target, out(target).collect()));
                    }
                    1 => back.push(edge),
                    _ => {}
                },
                None => {
                    state[l] = 2;
                    path.pop();
                }
            }
        }
    }
    back
}

fn ident(s: &str) -> Ident {
    Ident::new(s, Span::call_site())
}

impl Printer<'_> {
    fn nta(&self) -> &Nta {
        &self.net.nta
    }

    fn automaton(&self, index: usize) -> Option<&Automaton> {
        self.automata.iter().find(|a| a.index == index)
    }

    fn clock(&self, c: usize) -> Ident {
        format_ident!("clock_{}", self.nta().clocks[c].name)
    }

    fn variable(&self, v: usize) -> Ident {
        format_ident!("variable_{}", self.nta().vars[v].name)
    }

    fn location(&self, a: &Automaton, l: usize) -> TokenStream {
        let (e, v) = (&a.enum_name, &a.variants[l]);
        quote!(#e::#v)
    }

    fn committed(&self, a: &Automaton, l: usize) -> bool {
        self.nta().templates[a.index].locations[l].kind == LocationKind::Committed
    }

    /// The proposition that the Boolean variable `v` holds, if it holds one:
    /// the path of its function (`NAME::prop`) and its name.
    fn prop(&self, v: usize) -> Option<&(TokenStream, String)> {
        self.props.iter().find(|(w, _)| *w == v).map(|(_, p)| p)
    }

    /// The local of a `step_…` function that holds the proposition `name`.
    fn prop_local(&self, name: &str) -> Ident {
        format_ident!("prop_{}", name)
    }

    /// The propositions that `g` reads in `phase` (variable numbers).
    fn props_read(&self, g: &Guard, phase: Phase) -> Vec<usize> {
        g.0.iter()
            .filter_map(|c| match *c {
                Constraint::Bool { var, .. }
                    if self.prop(var.index()).is_some() && !(phase != Phase::Any && var.index() == self.finished) =>
                {
                    Some(var.index())
                }
                _ => None,
            })
            .collect()
    }

    /// Whether `g` can hold in `phase`: in the cascades of `step` and
    /// `finish`, `finished` is known (false, true).
    fn live(&self, g: &Guard, phase: Phase) -> bool {
        self.guard_in(g, phase, PropRead::Call).is_some()
    }

    /// The guard `g` as a Boolean expression (`true` when it has no
    /// constraint).
    fn guard(&self, g: &Guard) -> TokenStream {
        self.guard_in(g, Phase::Any, PropRead::Call).expect("every guard can hold in either cascade")
    }

    /// The guard `g` in `phase`, its propositions read as `read` says;
    /// `None` if it cannot hold there (it asks `finished` for the value
    /// that `phase` excludes), and the test of `finished` left out where it
    /// is known to hold.
    fn guard_in(&self, g: &Guard, phase: Phase, read: PropRead) -> Option<TokenStream> {
        let mut parts: Vec<TokenStream> = Vec::new();
        for c in &g.0 {
            parts.push(match *c {
                Constraint::Clock(cc) => {
                    let clock = self.clock(cc.clock.index());
                    let bound = Literal::f64_suffixed(self.net.constants[cc.bound as usize]);
                    let test = match cc.op {
                        CmpOp::Lt => quote!(is_lt),
                        CmpOp::Le => quote!(is_le),
                        CmpOp::Eq => quote!(is_eq),
                        CmpOp::Ne => quote!(is_ne),
                        CmpOp::Ge => quote!(is_ge),
                        CmpOp::Gt => quote!(is_gt),
                    };
                    quote!(::tbt::time::cmp_diff(now, self.#clock, #bound).#test())
                }
                Constraint::Int { var, op, rhs } => {
                    let lhs = self.variable(var.index());
                    let rhs = match rhs {
                        IntTerm::Const(z) => {
                            let z = Literal::i64_unsuffixed(z);
                            quote!(#z)
                        }
                        IntTerm::Var(w) => {
                            let w = self.variable(w.index());
                            quote!(self.#w)
                        }
                    };
                    let op = match op {
                        CmpOp::Lt => quote!(<),
                        CmpOp::Le => quote!(<=),
                        CmpOp::Eq => quote!(==),
                        CmpOp::Ne => quote!(!=),
                        CmpOp::Ge => quote!(>=),
                        CmpOp::Gt => quote!(>),
                    };
                    quote!(self.#lhs #op #rhs)
                }
                Constraint::Bool { var, value } => {
                    let v = var.index();
                    if phase != Phase::Any && v == self.finished {
                        if value == (phase == Phase::Finish) {
                            continue;
                        }
                        return None;
                    }
                    let read = match (phase, self.prop(v)) {
                        (Phase::Step, Some((path, name))) => match read {
                            PropRead::Local => {
                                let local = self.prop_local(name);
                                quote!(#local)
                            }
                            PropRead::Call => quote!(#path(state)),
                        },
                        _ => {
                            let f = self.variable(v);
                            quote!(self.#f)
                        }
                    };
                    if value { read } else { quote!(!#read) }
                }
            });
        }
        Some(if parts.is_empty() { quote!(true) } else { quote!(#(#parts)&&*) })
    }

    fn take_name(&self, a: &Automaton, e: usize) -> Ident {
        format_ident!("take_{}_{}", a.name, e)
    }

    fn receive_name(&self, channel: usize, a: &Automaton) -> Ident {
        format_ident!("receive_{}_{}", self.nta().channels[channel].name, a.name)
    }

    fn dispatch_name(&self, a: &Automaton) -> Ident {
        format_ident!("take_{}", a.name)
    }

    /// `take_AUTOMATON`: takes the receiving edge of `a` numbered `edge`.
    fn dispatch(&self, a: &Automaton) -> TokenStream {
        let template = &self.nta().templates[a.index];
        let arms =
            template.edges.iter().enumerate().filter(|(_, e)| e.sync.is_some_and(|s| s.dir == SyncDir::Receive)).map(
                |(i, _)| {
                    let take = self.take_name(a, i);
                    quote!(#i => self.#take(now, k),)
                },
            );
        let name = self.dispatch_name(a);
        let doc = format!("Takes the receiving edge number `edge` of `{}`.", a.name);
        quote! {
            #[doc = #doc]
            fn #name(&mut self, edge: usize, now: f64, k: usize) {
                match edge {
                    #(#arms)*
                    _ => {}
                }
            }
        }
    }

    fn committed_name(&self, a: &Automaton) -> Ident {
        format_ident!("committed_{}", a.name)
    }

    /// Whether automaton `a` has an edge receiving on `channel`.
    fn receives(&self, a: &Automaton, channel: usize) -> bool {
        self.nta().templates[a.index]
            .edges
            .iter()
            .any(|e| e.sync.is_some_and(|s| s.channel.index() == channel && s.dir == SyncDir::Receive))
    }

    /// `take_…`: one edge's events, updates and target.
    fn take(&self, a: &Automaton, index: usize) -> TokenStream {
        let template = &self.nta().templates[a.index];
        let edge = &template.edges[index];
        let tree = &self.net.tree;
        let mut said = Vec::new();
        let events = self.net.events[a.index][index].iter().map(|ev| match *ev {
            EdgeEvent::Start(id) => {
                said.push(format!("starts {}", node_name(tree, id)));
                let (i, end) = (id.index(), tree.node(id).subtree_end().index());
                quote!(::tbt::typed::start(&mut self.statuses, #i, #end, k);)
            }
            EdgeEvent::Decide(id, value) => {
                said.push(format!("decides {} {value}", node_name(tree, id)));
                let (i, end) = (id.index(), tree.node(id).subtree_end().index());
                let value = match value {
                    tbt_core::Ternary::Success => quote!(Success),
                    tbt_core::Ternary::Failure => quote!(Failure),
                    tbt_core::Ternary::Running => quote!(Running),
                };
                quote!(::tbt::typed::decide(&mut self.statuses, #i, #end, ::tbt::Ternary::#value, k);)
            }
            _ => quote!(),
        });
        let events: Vec<TokenStream> = events.collect();
        let updates = edge.updates.iter().map(|u| match *u {
            Update::ResetClock(c) => {
                let c = self.clock(c.index());
                quote!(self.#c = now;)
            }
            Update::Bool { var, value } => {
                let v = self.variable(var.index());
                quote!(self.#v = #value;)
            }
            Update::Int { var, op, value } => {
                let v = self.variable(var.index());
                let value = Literal::i64_unsuffixed(value);
                match op {
                    AssignOp::Set => quote!(self.#v = #value;),
                    AssignOp::Add => quote!(self.#v += #value;),
                    AssignOp::Sub => quote!(self.#v -= #value;),
                }
            }
        });
        let interface = &self.nta().interface;
        let decided = [(interface.success, quote!(Success)), (interface.failure, quote!(Failure))]
            .into_iter()
            .find(|(l, _)| a.index == interface.root.index() && edge.target == *l && self.verdict_on_edges());
        let verdict = decided.map(|(_, value)| {
            said.push("sets the root's verdict".to_string());
            quote! {
                if self.verdict.at.is_none() {
                    self.verdict = ::tbt::Verdict { value: ::tbt::Ternary::#value, at: ::core::option::Option::Some(k) };
                }
            }
        });
        let target = self.location(a, edge.target.index());
        let name = self.take_name(a, index);
        let field = &a.field;
        let mut doc = format!(
            "Edge {index} of `{}`: `{}` to `{}`",
            a.name,
            template.locations[edge.source.index()].name,
            template.locations[edge.target.index()].name
        );
        if !said.is_empty() {
            doc.push_str(&format!("; {}", said.join(", ")));
        }
        doc.push('.');
        quote! {
            #[doc = #doc]
            fn #name(&mut self, now: f64, k: usize) {
                #(#events)*
                #(#updates)*
                #verdict
                self.#field = #target;
            }
        }
    }

    /// `receive_CHANNEL_AUTOMATON`: the edge of `a` that receives on
    /// `channel` now, if any (the first in edge order whose guard holds).
    fn receive(&self, channel: usize, a: &Automaton) -> TokenStream {
        let template = &self.nta().templates[a.index];
        let arms = template.edges.iter().enumerate().filter_map(|(i, e)| {
            let s = e.sync?;
            if s.channel.index() != channel || s.dir != SyncDir::Receive {
                return None;
            }
            let source = self.location(a, e.source.index());
            let guard = self.guard(&e.guard);
            Some(quote!(#source if #guard => ::core::option::Option::Some(#i),))
        });
        let name = self.receive_name(channel, a);
        let field = &a.field;
        let doc = format!(
            "The edge of `{}` that receives on `{}` now, if any (its number; [`Self::{}`] takes it).",
            a.name,
            self.nta().channels[channel].name,
            self.dispatch_name(a)
        );
        quote! {
            #[doc = #doc]
            fn #name(&self, now: f64) -> ::core::option::Option<usize> {
                match self.#field {
                    #(#arms)*
                    _ => ::core::option::Option::None,
                }
            }
        }
    }

    /// `committed_AUTOMATON`: whether `a` is in a committed location.
    fn committed_fn(&self, a: &Automaton) -> TokenStream {
        let template = &self.nta().templates[a.index];
        let committed: Vec<TokenStream> =
            (0..template.locations.len()).filter(|&l| self.committed(a, l)).map(|l| self.location(a, l)).collect();
        let name = self.committed_name(a);
        let field = &a.field;
        let body = if committed.is_empty() { quote!(false) } else { quote!(matches!(self.#field, #(#committed)|*)) };
        let doc = format!("Whether `{}` is in a committed location.", a.name);
        quote! {
            #[doc = #doc]
            fn #name(&self) -> bool {
                #body
            }
        }
    }

    /// The environment's broadcast on `channel`: every automaton that can
    /// receive does, the guards read before any edge is taken.
    fn broadcast(&self, name: &Ident, channel: usize, doc: &str, phase: Phase) -> TokenStream {
        let receivers: Vec<&Automaton> = self.automata.iter().filter(|a| self.receives(a, channel)).collect();
        if let [a] = receivers[..] {
            return self.broadcast_to_one(name, channel, a, doc, phase);
        }
        let state = self.state_param(phase);
        let lets = receivers.iter().map(|a| {
            let f = self.receive_name(channel, a);
            let v = format_ident!("edge_{}", a.name);
            quote!(let #v = self.#f(now);)
        });
        let takes = receivers.iter().map(|a| {
            let v = format_ident!("edge_{}", a.name);
            let d = self.dispatch_name(a);
            quote!(if let ::core::option::Option::Some(edge) = #v { self.#d(edge, now, k); })
        });
        quote! {
            #[doc = #doc]
            fn #name(&mut self, now: f64, k: usize #state) {
                #(#lets)*
                #(#takes)*
            }
        }
    }

    /// Whether the network is one automaton whose only synchronisations are
    /// the environment's broadcasts: every move of a cascade is then an edge
    /// of that automaton alone, taken by the `leave_…` functions from edge to
    /// edge, so the cascade is at rest when the broadcast returns.
    fn straight(&self) -> bool {
        self.alone() && self.cycle_edges.is_empty()
    }

    /// Whether the network is one automaton whose only synchronisations are
    /// the environment's broadcasts (with cycles of committed locations or
    /// not): the cascade needs another round only after an edge that closes
    /// a cycle, which says so in the field `again`.
    fn alone(&self) -> bool {
        let interface = &self.nta().interface;
        self.automata.len() == 1
            && self.automata.iter().all(|a| {
                self.nta().templates[a.index].edges.iter().all(|e| {
                    e.sync.is_none_or(|s| {
                        s.dir == SyncDir::Receive && (s.channel == interface.observe || s.channel == interface.close)
                    })
                })
            })
    }

    /// Whether the root's success and failure locations have no edge out:
    /// the verdict is then decided by the edges into them.
    fn verdict_on_edges(&self) -> bool {
        let interface = &self.nta().interface;
        self.nta().templates[interface.root.index()]
            .edges
            .iter()
            .all(|e| e.source != interface.success && e.source != interface.failure)
    }

    /// Whether `channel` is the environment's and one automaton receives it:
    /// its broadcast is then one `match` ([`Printer::broadcast_to_one`]).
    fn fused(&self, channel: usize) -> bool {
        let interface = &self.nta().interface;
        (channel == interface.observe.index() || channel == interface.close.index())
            && self.automata.iter().filter(|a| self.receives(a, channel)).count() == 1
    }

    /// The environment's broadcast on `channel` when one automaton, `a`,
    /// receives it: the move is that automaton's edge alone, so its target
    /// goes on with the cascade at once ([`Printer::go_on`]).
    fn broadcast_to_one(&self, name: &Ident, channel: usize, a: &Automaton, doc: &str, phase: Phase) -> TokenStream {
        let template = &self.nta().templates[a.index];
        let arms = template.edges.iter().enumerate().filter_map(|(i, e)| {
            let s = e.sync?;
            if s.channel.index() != channel || s.dir != SyncDir::Receive {
                return None;
            }
            let source = self.location(a, e.source.index());
            let guard = match self.guard_in(&e.guard, phase, PropRead::Call)? {
                g if g.to_string() == "true" => quote!(),
                g => quote!(if #g),
            };
            let take = self.take_name(a, i);
            let keep = self.keep_on_entry(a, i, phase, &[]);
            let go_on = self.go_on(a, i, phase);
            Some(quote! {
                #source #guard => {
                    self.#take(now, k);
                    #keep
                    #go_on
                }
            })
        });
        let field = &a.field;
        let state = self.state_param(phase);
        quote! {
            #[doc = #doc]
            fn #name(&mut self, now: f64, k: usize #state) {
                match self.#field {
                    #(#arms)*
                    _ => {}
                }
            }
        }
    }

    /// The parameter of the observed state, for the functions of `step`'s
    /// cascade.
    fn state_param(&self, phase: Phase) -> TokenStream {
        let state = &self.state;
        if phase == Phase::Step { quote!(, state: &#state) } else { quote!() }
    }

    /// The argument of the observed state, for the functions of `step`'s
    /// cascade.
    fn state_arg(&self, phase: Phase) -> TokenStream {
        if phase == Phase::Step { quote!(, state) } else { quote!() }
    }

    /// The function that leaves `l` of `a` in `phase`'s cascade:
    /// `leave_…` (either broadcast's), `step_…`, `finish_…`.
    fn leave_name(&self, a: &Automaton, l: usize, phase: Phase) -> Ident {
        let prefix = match phase {
            Phase::Any => "leave",
            Phase::Step => "step",
            Phase::Finish => "finish",
        };
        format_ident!("{prefix}_{}_{}", a.name, self.nta().templates[a.index].locations[l].name)
    }

    /// Whether a cascade of `phase` may move `a` on from its location `l`:
    /// `l` has a leaving function ([`Printer::leave`]).
    fn leaves(&self, a: &Automaton, l: usize, phase: Phase) -> bool {
        let committed = self.committed(a, l);
        if phase == Phase::Finish && !self.finish_reaches(a, l) {
            return false;
        }
        self.nta().templates[a.index].edges.iter().any(|e| {
            e.source.index() == l
                && self.live(&e.guard, phase)
                && match e.sync {
                    None => committed,
                    Some(s) => s.dir == SyncDir::Send,
                }
        })
    }

    /// What follows a move that took `a` to its location `target`: if the
    /// target is committed, the cascade goes on from there at once (the
    /// network is deterministic: a move enabled now is the only one).
    fn go_on(&self, a: &Automaton, edge: usize, phase: Phase) -> TokenStream {
        let target = self.nta().templates[a.index].edges[edge].target.index();
        if self.committed(a, target) && self.leaves(a, target, phase) && !self.cycle_edges.contains(&(a.index, edge)) {
            let leave = self.leave_name(a, target, phase);
            let state = self.state_arg(phase);
            quote!(self.#leave(now, k #state);)
        } else {
            quote!()
        }
    }

    /// `leave_AUTOMATON_LOCATION` (and, with [`Printer::split`],
    /// `step_…` and `finish_…`): the transitions of `a` from its location
    /// `l` that a committed cascade of `phase` may take, tried in edge
    /// order; takes the first enabled one (and, after an edge of `a` alone,
    /// goes on from its target). `false` if none is enabled. In `step`'s
    /// cascade it first reads the propositions that its guards need.
    fn leave(&self, a: &Automaton, l: usize, phase: Phase) -> Option<TokenStream> {
        if !self.leaves(a, l, phase) {
            return None;
        }
        let template = &self.nta().templates[a.index];
        let committed = self.committed(a, l);
        let mut tries = Vec::new();
        let mut exhaustive = false;
        let mut read: Vec<usize> = Vec::new();
        for (i, e) in template.edges.iter().enumerate() {
            if e.source.index() != l {
                continue;
            }
            let Some(guard) = self.guard_in(&e.guard, phase, PropRead::Local) else { continue };
            for v in self.props_read(&e.guard, phase) {
                if !read.contains(&v) {
                    read.push(v);
                }
            }
            let take = self.take_name(a, i);
            match e.sync {
                None if committed => {
                    let mut go_on = self.go_on(a, i, phase);
                    if self.alone() && self.cycle_edges.contains(&(a.index, i)) {
                        go_on = quote!(self.again = true;);
                    }
                    let keep = self.keep_on_entry(a, i, phase, &read);
                    if guard.to_string() == "true" {
                        // Taken whenever it is tried: the edges after it never are.
                        tries.push(quote! {
                            self.#take(now, k);
                            #keep
                            #go_on
                        });
                        exhaustive = true;
                        break;
                    }
                    tries.push(quote! {
                        if #guard {
                            self.#take(now, k);
                            #keep
                            #go_on
                            return true;
                        }
                    })
                }
                None => {}
                Some(s) if s.dir == SyncDir::Send => {
                    let channel = s.channel.index();
                    let others: Vec<&Automaton> =
                        self.automata.iter().filter(|b| b.index != a.index && self.receives(b, channel)).collect();
                    match self.nta().channels[channel].kind {
                        ChannelKind::Binary => {
                            let pairs = others.iter().map(|b| {
                                let receive = self.receive_name(channel, b);
                                let d = self.dispatch_name(b);
                                let condition = if committed {
                                    quote!(true)
                                } else {
                                    let c = self.committed_name(b);
                                    quote!(self.#c())
                                };
                                quote! {
                                    if let ::core::option::Option::Some(answer) = self.#receive(now) {
                                        if #condition {
                                            self.#take(now, k);
                                            self.#d(answer, now, k);
                                            return true;
                                        }
                                    }
                                }
                            });
                            tries.push(quote! {
                                if #guard {
                                    #(#pairs)*
                                }
                            });
                        }
                        ChannelKind::Broadcast => {
                            let lets = others.iter().map(|b| {
                                let receive = self.receive_name(channel, b);
                                let v = format_ident!("edge_{}", b.name);
                                quote!(let #v = self.#receive(now);)
                            });
                            let mut any = vec![if committed { quote!(true) } else { quote!(false) }];
                            any.extend(others.iter().map(|b| {
                                let v = format_ident!("edge_{}", b.name);
                                let c = self.committed_name(b);
                                quote!((#v.is_some() && self.#c()))
                            }));
                            let takes = others.iter().map(|b| {
                                let v = format_ident!("edge_{}", b.name);
                                let d = self.dispatch_name(b);
                                quote!(if let ::core::option::Option::Some(edge) = #v { self.#d(edge, now, k); })
                            });
                            tries.push(quote! {
                                if #guard {
                                    #(#lets)*
                                    if #(#any)||* {
                                        self.#take(now, k);
                                        #(#takes)*
                                        return true;
                                    }
                                }
                            });
                        }
                    }
                }
                Some(_) => {}
            }
        }
        let reads = read.iter().filter(|_| phase == Phase::Step).map(|&v| {
            let (path, name) = self.prop(v).expect("a proposition");
            let local = self.prop_local(name);
            quote!(let #local = #path(state);)
        });
        let name = self.leave_name(a, l, phase);
        let location = &template.locations[l];
        let doc = format!(
            "Leaves `{}` of `{}`{}{}: the first enabled transition, in edge order; `false` if none is.",
            location.name,
            a.name,
            if committed { " (committed)" } else { "" },
            match phase {
                Phase::Any => "",
                Phase::Step => " in the cascade of `step`",
                Phase::Finish => " in the cascade of `finish`",
            }
        );
        let state = self.state_param(phase);
        let taken = if exhaustive { quote!(true) } else { quote!(false) };
        Some(quote! {
            #[doc = #doc]
            #[inline]
            fn #name(&mut self, now: f64, k: usize #state) -> bool {
                #(#reads)*
                #(#tries)*
                #taken
            }
        })
    }

    /// The arm of `cascade` for `a` in its location `l`.
    fn cascade_arm(&self, a: &Automaton, l: usize, phase: Phase) -> Option<TokenStream> {
        if !self.leaves(a, l, phase) {
            return None;
        }
        let location = self.location(a, l);
        let leave = self.leave_name(a, l, phase);
        let state = self.state_arg(phase);
        Some(quote! {
            #location => {
                if self.#leave(now, k #state) {
                    return true;
                }
            }
        })
    }

    /// Whether `step` and `finish` get cascades of their own: the network
    /// is one automaton alone ([`Printer::alone`]) and no edge sets a
    /// proposition or `finished`. `step`'s cascade then reads each
    /// proposition from the observed state in the function whose guards
    /// need it, and keeps for `finish` only the values that `finish`'s
    /// cascade reads ([`Printer::closing`]), stored by the edges into the
    /// location where the step comes to rest (so `typed` keeps the shared
    /// cascade when a step may stay in such a location without an edge);
    /// `finished` is known in each cascade, so no guard tests it.
    fn split(&self) -> bool {
        self.alone()
            && self.automata.iter().all(|a| {
                self.nta().templates[a.index].edges.iter().all(|e| {
                    e.updates.iter().all(|u| match *u {
                        Update::Bool { var, .. } => var.index() != self.finished && self.prop(var.index()).is_none(),
                        _ => true,
                    })
                })
            })
    }

    /// What `finish`'s cascade meets when it starts in the location `l` of
    /// `a`: the propositions that its guards read (variable numbers) and the
    /// committed locations it may leave, on every path of live edges from
    /// `l`, the broadcast's edge first.
    fn closing(&self, a: &Automaton, l: usize) -> (Vec<usize>, Vec<usize>) {
        let template = &self.nta().templates[a.index];
        let close = self.nta().interface.close;
        let mut read = Vec::new();
        let mut reached: Vec<usize> = Vec::new();
        let mut todo = Vec::new();
        let mut internal: Vec<Vec<&Edge>> = vec![Vec::new(); template.locations.len()];
        for e in template.edges.iter().filter(|e| e.sync.is_none()) {
            internal[e.source.index()].push(e);
        }
        let mut edges: Vec<&Edge> = template
            .edges
            .iter()
            .filter(|e| {
                e.source.index() == l && e.sync.is_some_and(|s| s.channel == close && s.dir == SyncDir::Receive)
            })
            .collect();
        loop {
            for e in edges.drain(..).filter(|e| self.live(&e.guard, Phase::Finish)) {
                for v in self.props_read(&e.guard, Phase::Finish) {
                    if !read.contains(&v) {
                        read.push(v);
                    }
                }
                let t = e.target.index();
                if self.committed(a, t) && !reached.contains(&t) {
                    reached.push(t);
                    todo.push(t);
                }
            }
            let Some(c) = todo.pop() else { break };
            edges.extend(internal[c].iter().copied());
        }
        read.sort_unstable();
        (read, reached)
    }

    /// Per location where a step may come to rest (not committed), the
    /// propositions that `finish`'s cascade reads from there, if any
    /// ([`Printer::keep_on_entry`] keeps them).
    fn kept(&self) -> Vec<(usize, usize, Vec<usize>)> {
        self.automata
            .iter()
            .flat_map(|a| {
                (0..self.nta().templates[a.index].locations.len())
                    .filter(|&l| !self.committed(a, l))
                    .map(|l| (a.index, l, self.closing(a, l).0))
                    .filter(|(_, _, read)| !read.is_empty())
            })
            .collect()
    }

    /// Whether every step that starts in the location `l` of `a` takes an
    /// edge: an edge receives the observation there unguarded (then the
    /// values kept for `finish` are always the last observation's).
    fn always_leaves(&self, a: &Automaton, l: usize) -> bool {
        let observe = self.nta().interface.observe;
        self.nta().templates[a.index].edges.iter().any(|e| {
            e.source.index() == l
                && e.sync.is_some_and(|s| s.channel == observe && s.dir == SyncDir::Receive)
                && self.guard_in(&e.guard, Phase::Step, PropRead::Call).is_some_and(|g| g.to_string() == "true")
        })
    }

    /// What `step`'s cascade keeps for `finish` when it takes `edge` of `a`
    /// into a location where it may come to rest ([`Printer::kept`]): the
    /// propositions read there, from the locals in `locals` or from the
    /// state.
    fn keep_on_entry(&self, a: &Automaton, edge: usize, phase: Phase, locals: &[usize]) -> TokenStream {
        let target = self.nta().templates[a.index].edges[edge].target.index();
        if phase != Phase::Step || self.committed(a, target) {
            return quote!();
        }
        let Some((_, _, read)) = self.kept.iter().find(|(b, l, _)| *b == a.index && *l == target) else {
            return quote!();
        };
        let sets = read.iter().map(|&v| {
            let f = self.variable(v);
            let (path, name) = self.prop(v).expect("a proposition");
            if locals.contains(&v) {
                let local = self.prop_local(name);
                quote!(self.#f = #local;)
            } else {
                quote!(self.#f = #path(state);)
            }
        });
        quote!(#(#sets)*)
    }

    /// Whether `finish`'s cascade may leave the location `l` of `a`, from
    /// wherever it starts ([`Printer::closing`]).
    fn finish_reaches(&self, a: &Automaton, l: usize) -> bool {
        self.finish_reach.iter().any(|(b, reached)| *b == a.index && reached[l])
    }

    /// Per automaton, the locations that `finish`'s cascade may leave.
    fn finish_reach(&self) -> Vec<(usize, Vec<bool>)> {
        self.automata
            .iter()
            .map(|a| {
                let n = self.nta().templates[a.index].locations.len();
                let mut reached = vec![false; n];
                for r in (0..n).filter(|&r| !self.committed(a, r)) {
                    for c in self.closing(a, r).1 {
                        reached[c] = true;
                    }
                }
                (a.index, reached)
            })
            .collect()
    }
}

fn node_name(tree: &tbt_core::Tree, id: tbt_core::NodeId) -> String {
    match tree.node(id).label() {
        Some(l) => format!("`{l}` (node {})", id.index()),
        None => format!("node {}", id.index()),
    }
}

/// The typed network of `spec`: its location enums, the `NAMEAutomaton`
/// struct and its methods, and `NAME::automaton_monitor()`.
pub(crate) fn typed(spec: &SpecAst, net: &TypedNetwork) -> TokenStream {
    let name = &spec.name;
    let vis = &spec.vis;
    let state = crate::expand::state_type(spec);
    let ty = format_ident!("{}Automaton", name);
    let nta = &net.nta;
    let automata: Vec<Automaton> = nta
        .templates
        .iter()
        .enumerate()
        .filter(|(i, _)| nta.interface.environment.is_none_or(|e| e.index() != *i))
        .map(|(index, t)| {
            let short = t.name.strip_prefix("T_").unwrap_or(&t.name).to_string();
            let mut variants: Vec<Ident> = Vec::new();
            for (i, l) in t.locations.iter().enumerate() {
                let mut v = variant_name(&l.name);
                if variants.iter().any(|w| *w == v) {
                    v = format!("{v}{i}");
                }
                variants.push(ident(&v));
            }
            Automaton {
                index,
                field: format_ident!("location_{}", short),
                enum_name: format_ident!("{}{}Location", name, variant_name(&short)),
                name: short,
                variants,
            }
        })
        .collect();
    let cycle_edges =
        automata.iter().flat_map(|a| cycle_edges(&nta.templates[a.index]).into_iter().map(|e| (a.index, e))).collect();
    let props = nta
        .interface
        .props
        .iter()
        .zip(net.tree.props())
        .map(|(v, prop)| {
            let function = spec.props.iter().find(|d| d.name == prop).map_or_else(|| ident(prop), |d| d.name.clone());
            (v.index(), (quote!(#name::#function), prop.to_string()))
        })
        .collect();
    let mut printer = Printer {
        net,
        automata,
        state: state.clone(),
        props,
        finished: nta.interface.finished.index(),
        split: false,
        finish_reach: Vec::new(),
        kept: Vec::new(),
        cycle_edges,
    };
    printer.split = printer.split();
    if printer.split {
        printer.finish_reach = printer.finish_reach();
        printer.kept = printer.kept();
        // What `finish` reads is kept by the edges into the location where
        // the step comes to rest: every step must take one.
        if printer.kept.iter().any(|&(a, l, _)| {
            let a = printer.automaton(a).expect("a printed automaton");
            !printer.always_leaves(a, l)
        }) {
            printer.split = false;
            printer.finish_reach.clear();
            printer.kept.clear();
        }
    }
    let p = &printer;
    let (step_phase, finish_phase) = if p.split { (Phase::Step, Phase::Finish) } else { (Phase::Any, Phase::Any) };

    let enums = p.automata.iter().map(|a| {
        let template = &nta.templates[a.index];
        let variants = template.locations.iter().zip(&a.variants).map(|(l, v)| {
            let kind = match l.kind {
                LocationKind::Committed => " (committed)",
                LocationKind::Urgent => " (urgent)",
                LocationKind::Normal => "",
            };
            let doc = format!("`{}`{kind}.", l.name);
            quote!(#[doc = #doc] #v,)
        });
        let e = &a.enum_name;
        let doc = format!("The locations of the automaton `{}` of [`{ty}`].", a.name);
        quote! {
            #[doc = #doc]
            #[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
            #vis enum #e {
                #(#variants)*
            }
        }
    });

    // With `split`, `finish` reads only the propositions it keeps; the
    // others and `finished` have no field.
    let has_field = |v: usize| {
        !p.split || (v != p.finished && p.prop(v).is_none()) || p.kept.iter().any(|(_, _, read)| read.contains(&v))
    };

    let location_fields = p.automata.iter().map(|a| {
        let (f, e) = (&a.field, &a.enum_name);
        let doc = format!("The current location of `{}`.", a.name);
        quote!(#[doc = #doc] #f: #e,)
    });
    let clock_fields = nta.clocks.iter().enumerate().map(|(i, c)| {
        let f = p.clock(i);
        let doc = format!("The clock `{}`: the time stamp of its last reset.", c.name);
        quote!(#[doc = #doc] #f: f64,)
    });
    let var_fields = nta.vars.iter().enumerate().filter(|&(i, _)| has_field(i)).map(|(i, v)| {
        let f = p.variable(i);
        let (ty, doc) = match v.kind {
            VarKind::Int { min, max, .. } => (quote!(i64), format!("The counter `{}` (`{min}..={max}`).", v.name)),
            VarKind::Bool { .. } if p.split && p.prop(i).is_some() => {
                (quote!(bool), format!("The Boolean `{}`, as the last observation set it.", v.name))
            }
            VarKind::Bool { .. } => (quote!(bool), format!("The Boolean `{}`.", v.name)),
        };
        quote!(#[doc = #doc] #f: #ty,)
    });
    let location_inits = p.automata.iter().map(|a| {
        let f = &a.field;
        let l = p.location(a, nta.templates[a.index].initial.index());
        quote!(#f: #l,)
    });
    let clock_inits = (0..nta.clocks.len()).map(|i| {
        let f = p.clock(i);
        quote!(#f: 0.0,)
    });
    let var_inits = nta.vars.iter().enumerate().filter(|&(i, _)| has_field(i)).map(|(i, v)| {
        let f = p.variable(i);
        match v.kind {
            VarKind::Int { init, .. } => {
                let init = Literal::i64_unsuffixed(init);
                quote!(#f: #init,)
            }
            VarKind::Bool { init } => quote!(#f: #init,),
        }
    });
    let first_resets = (0..nta.clocks.len()).map(|i| {
        let f = p.clock(i);
        quote!(self.#f = t;)
    });
    // Without `split`, every proposition is set before the broadcast.
    let valuation = p.props.iter().filter(|_| !p.split).map(|(v, (path, _))| {
        let f = p.variable(*v);
        quote!(self.#f = #path(state);)
    });
    let set_finished = (!p.split).then(|| {
        let finished = p.variable(p.finished);
        quote!(self.#finished = true;)
    });

    let takes = p.automata.iter().flat_map(|a| (0..nta.templates[a.index].edges.len()).map(move |e| p.take(a, e)));
    let receives = p.automata.iter().flat_map(|a| {
        (0..nta.channels.len()).filter(move |&c| p.receives(a, c) && !p.fused(c)).map(move |c| p.receive(c, a))
    });
    let committed_fns: Vec<TokenStream> = p.automata.iter().map(|a| p.committed_fn(a)).collect();
    let dispatches = p.automata.iter().map(|a| p.dispatch(a));
    let committed_calls: Vec<TokenStream> = p
        .automata
        .iter()
        .map(|a| {
            let c = p.committed_name(a);
            quote!(self.#c())
        })
        .collect();
    let phases: &[Phase] = if p.split { &[Phase::Step, Phase::Finish] } else { &[Phase::Any] };
    let leave_fns = phases.iter().flat_map(|&phase| {
        p.automata
            .iter()
            .flat_map(move |a| (0..nta.templates[a.index].locations.len()).filter_map(move |l| p.leave(a, l, phase)))
    });
    let cascade_matches = |phase: Phase| -> Vec<TokenStream> {
        p.automata
            .iter()
            .filter_map(|a| {
                let arms: Vec<TokenStream> =
                    (0..nta.templates[a.index].locations.len()).filter_map(|l| p.cascade_arm(a, l, phase)).collect();
                if arms.is_empty() {
                    return None;
                }
                let f = &a.field;
                Some(quote! {
                    match self.#f {
                        #(#arms)*
                        _ => {}
                    }
                })
            })
            .collect()
    };
    let observe_doc = if p.split {
        "The environment's broadcast of an observation (each function of the cascade reads the propositions that \
         its guards need from `state`)."
    } else {
        "The environment's broadcast of an observation (the propositions are set)."
    };
    let observe = p.broadcast(&ident("observe"), nta.interface.observe.index(), observe_doc, step_phase);
    let close = p.broadcast(
        &ident("close"),
        nta.interface.close.index(),
        "The environment's broadcast of the end of the trace.",
        finish_phase,
    );
    let root = p.automaton(nta.interface.root.index()).expect("the root automaton runs");
    let root_field = &root.field;
    let success = p.location(root, nta.interface.success.index());
    let failure = p.location(root, nta.interface.failure.index());
    let nodes = net.tree.len();

    let (again_field, again_init) = if p.alone() && !p.straight() {
        (
            quote! {
                /// The cascade went through an edge that closes a cycle of
                /// committed locations: `settle` takes another round.
                again: bool,
            },
            quote!(again: false,),
        )
    } else {
        (quote!(), quote!())
    };
    let settle_verdict = (!p.verdict_on_edges()).then(|| {
        quote! {
            if self.verdict.at.is_none() {
                if self.#root_field == #success {
                    self.verdict = ::tbt::Verdict { value: ::tbt::Ternary::Success, at: ::core::option::Option::Some(k) };
                } else if self.#root_field == #failure {
                    self.verdict = ::tbt::Verdict { value: ::tbt::Ternary::Failure, at: ::core::option::Option::Some(k) };
                }
            }
        }
    });
    // `settle` (and `cascade`) per phase: `settle`, or `settle_step` and
    // `settle_finish`.
    let settle_names = |phase: Phase| match phase {
        Phase::Any => (ident("settle"), ident("cascade")),
        Phase::Step => (ident("settle_step"), ident("cascade_step")),
        Phase::Finish => (ident("settle_finish"), ident("cascade_finish")),
    };
    let settle_needed = !p.straight() || settle_verdict.is_some();
    let settle_fn = |phase: Phase| -> TokenStream {
        let (settle, cascade) = settle_names(phase);
        let state_param = p.state_param(phase);
        let state_arg = p.state_arg(phase);
        let settle_loop = if p.straight() {
            None
        } else if p.alone() {
            Some(quote! {
                while self.again {
                    self.again = false;
                    self.#cascade(now, k #state_arg);
                }
            })
        } else {
            Some(quote!(while self.committed() && self.#cascade(now, k #state_arg) {}))
        };
        let settle_doc = match (settle_loop.is_some(), settle_verdict.is_some()) {
            (true, true) => "Runs the committed cascade to rest, then reads the root's verdict.",
            (true, false) => {
                "Runs the committed cascade to rest (the edges into the root's success and failure decide the \
                 verdict)."
            }
            (false, _) => "Reads the root's verdict (the broadcast has brought the cascade to rest).",
        };
        let matches = cascade_matches(phase);
        let committed = (phase == Phase::Any && settle_loop.is_some()).then(|| {
            quote! {
                /// Whether some automaton is in a committed location.
                fn committed(&self) -> bool {
                    #(#committed_calls)||*
                }
            }
        });
        let cascade_fn = settle_loop.is_some().then(|| {
            quote! {
                /// Takes the one transition enabled while an automaton is committed;
                /// `false` if there is none. Out of line: the broadcast's
                /// direct calls take most cascades.
                #[inline(never)]
                fn #cascade(&mut self, now: f64, k: usize #state_param) -> bool {
                    #(#matches)*
                    false
                }
            }
        });
        let committed_fns = (phase == Phase::Any && settle_loop.is_some()).then(|| quote!(#(#committed_fns)*));
        quote! {
            #[doc = #settle_doc]
            #[inline]
            fn #settle(&mut self, now: f64, k: usize #state_param) {
                #settle_loop
                #settle_verdict
            }

            #committed
            #cascade_fn
            #committed_fns
        }
    };
    let (settle_step, settle_finish) = if settle_needed {
        let (s, _) = settle_names(step_phase);
        let (f, _) = settle_names(finish_phase);
        let state_arg = p.state_arg(step_phase);
        (quote!(self.#s(t, k #state_arg);), quote!(self.#f(t, n);))
    } else {
        (quote!(), quote!())
    };
    let settles = settle_needed.then(|| {
        let fns = phases.iter().map(|&phase| settle_fn(phase));
        quote!(#(#fns)*)
    });

    let doc = format!(
        "The typed network of timed automata of [`{name}`]: an online monitor whose whole state is this \
         `Copy` value ([`{ty}::STATE_SIZE`] bytes, whatever the trace's length), which never allocates \
         and needs only `core`. It answers as [`{name}::monitor()`](::tbt::Monitor) does: the same \
         verdicts, decision positions and node statuses after every observation and after `finish()`."
    );
    let make_doc = format!("A fresh typed monitor of [`{name}`] (see [`{ty}`]).");
    let observe_arg = p.state_arg(step_phase);
    quote! {
        #(#enums)*

        #[doc = #doc]
        #[derive(Clone, Copy, Debug, PartialEq)]
        #[allow(non_snake_case)]
        #vis struct #ty {
            #(#location_fields)*
            #(#clock_fields)*
            #(#var_fields)*
            /// Every node's status, in pre-order.
            statuses: [::tbt::NodeStatus; #nodes],
            /// The time stamp of the last observation (`-inf` before the first).
            last: f64,
            /// The number of observations.
            next: usize,
            /// The root's verdict.
            verdict: ::tbt::Verdict,
            /// `finish()` was called.
            finished: bool,
            #again_field
        }

        impl ::core::default::Default for #ty {
            fn default() -> #ty {
                #ty::new()
            }
        }

        #[allow(non_snake_case, unused_variables, dead_code)]
        impl #ty {
            /// The size of the whole state in bytes: a constant, whatever the
            /// trace's length.
            pub const STATE_SIZE: usize = ::core::mem::size_of::<#ty>();

            /// A fresh monitor: every automaton in its initial location.
            pub const fn new() -> #ty {
                #ty {
                    #(#location_inits)*
                    #(#clock_inits)*
                    #(#var_inits)*
                    statuses: [::tbt::NodeStatus::Idle; #nodes],
                    last: f64::NEG_INFINITY,
                    next: 0,
                    verdict: ::tbt::Verdict::RUNNING,
                    finished: false,
                    #again_init
                }
            }

            /// Observes `state` at time `t` and returns the root's verdict
            /// (as [`Monitor::step`](::tbt::Monitor::step)). A refused
            /// observation leaves the monitor as it was.
            #[inline]
            pub fn step(&mut self, t: f64, state: &#state) -> ::core::result::Result<::tbt::Verdict, ::tbt::ObservationError> {
                if !::tbt::typed::accepts(t, self.last, self.finished) {
                    return ::core::result::Result::Err(::tbt::typed::refusal(self.next, t, self.last_time(), self.finished));
                }
                let k = self.next;
                if k == 0 {
                    self.start_clocks(t);
                }
                self.last = t;
                self.next = k + 1;
                #(#valuation)*
                self.observe(t, k #observe_arg);
                #settle_step
                ::core::result::Result::Ok(self.verdict)
            }

            /// The first observation, at `t`: every clock starts there.
            #[cold]
            fn start_clocks(&mut self, t: f64) {
                #(#first_resets)*
            }

            /// Declares that no observation follows (as
            /// [`Monitor::finish`](::tbt::Monitor::finish)): every running
            /// node is decided at the last position. Idempotent.
            pub fn finish(&mut self) -> ::tbt::Verdict {
                if self.finished {
                    return self.verdict;
                }
                self.finished = true;
                if self.next == 0 {
                    return self.verdict;
                }
                let (t, n) = (self.last, self.next - 1);
                #set_finished
                self.close(t, n);
                #settle_finish
                self.verdict
            }

            /// The root's verdict now.
            pub fn verdict(&self) -> ::tbt::Verdict {
                self.verdict
            }

            /// The status of `node` (a labelled node of the spec, or any [`NodeId`](::tbt::NodeId)).
            ///
            /// # Panics
            /// If `node` is not a node of the tree.
            pub fn status(&self, node: impl ::core::convert::Into<::tbt::NodeId>) -> ::tbt::NodeStatus {
                self.statuses[node.into().index()]
            }

            /// Every node's status, in pre-order.
            pub fn statuses(&self) -> [::tbt::NodeStatus; #nodes] {
                self.statuses
            }

            /// Number of observations accepted.
            pub fn len(&self) -> usize {
                self.next
            }

            /// `true` before the first observation.
            pub fn is_empty(&self) -> bool {
                self.next == 0
            }

            /// `true` after `finish()`.
            pub fn is_finished(&self) -> bool {
                self.finished
            }

            /// The time stamp of the last accepted observation.
            pub fn last_time(&self) -> ::core::option::Option<f64> {
                if self.next == 0 { ::core::option::Option::None } else { ::core::option::Option::Some(self.last) }
            }

            #settles

            #observe
            #close
            #(#leave_fns)*
            #(#receives)*
            #(#dispatches)*
            #(#takes)*
        }

        impl #name {
            #[doc = #make_doc]
            pub const fn automaton_monitor() -> #ty {
                #ty::new()
            }
        }
    }
}
