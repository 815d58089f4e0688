//! Prints a spec's typed network (tbt-core's `__private::TypedNetwork`) as
//! Rust: the allocation-free monitor `NAMEAutomaton`.
//!
//! A printer only: the network, its clock constants and the events of its
//! edges come from tbt-core, built at compile time exactly as the simulator
//! of tbt-core builds them; this module turns each part into the item that
//! holds it (the public methods here, the rest by part: [`state`],
//! [`guards`], [`edges`], [`broadcast`], [`cascade`], [`settle`]), and takes
//! the edges in the simulator's order:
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
//! * per edge that starts or decides a node, taken from a cascade: a
//!   `…hand_over_AUTOMATON_EDGE` function, `#[cold]` and out of line, that
//!   takes it and goes on from its target. Such an edge is taken once per
//!   run of its node, while an edge without events (a leaf that keeps
//!   waiting) may be taken at every observation: so the code that every
//!   observation runs is a few lines per leaf, and the hand-overs, run once
//!   in a while, are kept apart from it; the `step_…` methods are inlined
//!   (always) where they are called, so that those lines are the arms of
//!   `observe`'s one `match`, side by side;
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

use cascade::cycle_edges;

mod broadcast;
mod cascade;
mod edges;
mod guards;
mod settle;
mod state;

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
    /// The spec (its name, visibility and propositions).
    spec: &'a SpecAst,
    /// The name of the generated type, `NAMEAutomaton`.
    ty: Ident,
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
}

fn node_name(tree: &tbt_core::Tree, id: tbt_core::NodeId) -> String {
    match tree.node(id).label() {
        Some(l) => format!("`{l}` (node {})", id.index()),
        None => format!("node {}", id.index()),
    }
}

impl<'a> Printer<'a> {
    /// The printer of `net`, the network of `spec`: every automaton but the
    /// environment named, the propositions' functions found, and whether
    /// `step` and `finish` get cascades of their own decided.
    fn new(spec: &'a SpecAst, net: &'a TypedNetwork) -> Printer<'a> {
        let name = &spec.name;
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
        let cycle_edges = automata
            .iter()
            .flat_map(|a| cycle_edges(&nta.templates[a.index]).into_iter().map(|e| (a.index, e)))
            .collect();
        let props = nta
            .interface
            .props
            .iter()
            .zip(net.tree.props())
            .map(|(v, prop)| {
                let function =
                    spec.props.iter().find(|d| d.name == prop).map_or_else(|| ident(prop), |d| d.name.clone());
                (v.index(), (quote!(#name::#function), prop.to_string()))
            })
            .collect();
        let mut printer = Printer {
            spec,
            ty: format_ident!("{}Automaton", name),
            net,
            automata,
            state: crate::expand::state_type(spec),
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
        printer
    }

    /// The phase of `step`'s cascade: its own with `split`, else either
    /// broadcast's.
    fn step_phase(&self) -> Phase {
        if self.split { Phase::Step } else { Phase::Any }
    }

    /// The phase of `finish`'s cascade.
    fn finish_phase(&self) -> Phase {
        if self.split { Phase::Finish } else { Phase::Any }
    }

    /// Every phase that has a cascade of its own.
    fn phases(&self) -> &'static [Phase] {
        if self.split { &[Phase::Step, Phase::Finish] } else { &[Phase::Any] }
    }
}

/// The typed network of `spec`: its location enums, the `NAMEAutomaton`
/// struct and its methods, and `NAME::automaton_monitor()`.
pub(crate) fn typed(spec: &SpecAst, net: &TypedNetwork) -> TokenStream {
    let p = Printer::new(spec, net);
    let (name, ty, state, nta) = (&spec.name, &p.ty, &p.state, &net.nta);
    let (step_phase, finish_phase) = (p.step_phase(), p.finish_phase());
    let enums = p.location_enums();
    let state_struct = p.state_struct();
    let initial = p.initial_state();
    let first_resets = p.first_resets();
    // Without `split`, every proposition is set before the broadcast.
    let valuation = p.props.iter().filter(|_| !p.split).map(|(v, (path, _))| {
        let f = p.variable(*v);
        quote!(self.#f = #path(state);)
    });
    let set_finished = (!p.split).then(|| {
        let finished = p.variable(p.finished);
        quote!(self.#finished = true;)
    });

    let takes = p.automata.iter().flat_map(|a| (0..nta.templates[a.index].edges.len()).map(|e| p.take(a, e)));
    let receives = p
        .automata
        .iter()
        .flat_map(|a| (0..nta.channels.len()).filter(|&c| p.receives(a, c) && !p.fused(c)).map(|c| p.receive(c, a)));
    let dispatches = p.automata.iter().map(|a| p.dispatch(a));
    let leave_fns = p.phases().iter().flat_map(|&phase| {
        let p = &p;
        p.automata
            .iter()
            .flat_map(move |a| (0..nta.templates[a.index].locations.len()).filter_map(move |l| p.leave(a, l, phase)))
    });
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
    let nodes = net.tree.len();
    let (settle_step, settle_finish) = p.settle_calls();
    let settles = p.settles();

    let make_doc = format!("A fresh typed monitor of [`{name}`] (see [`{ty}`]).");
    let observe_arg = p.state_arg(step_phase);
    quote! {
        #enums

        #state_struct

        #[allow(non_snake_case, unused_variables, dead_code)]
        impl #ty {
            /// The size of the whole state in bytes: a constant, whatever the
            /// trace's length.
            pub const STATE_SIZE: usize = ::core::mem::size_of::<#ty>();

            /// A fresh monitor: every automaton in its initial location.
            pub const fn new() -> #ty {
                #initial
            }

            /// Observes `state` at time `t` and returns the root's verdict
            /// (as [`Monitor::step`](::tbt::Monitor::step)). A refused
            /// observation leaves the monitor as it was.
            #[inline(always)]
            pub fn step(&mut self, t: f64, state: &#state) -> ::core::result::Result<::tbt::Verdict, ::tbt::ObservationError> {
                // One test for the usual observation (`after` is `+inf` before
                // the first one and after `finish()`, so `finished` needs no
                // test of its own); the first one, one after `finish()` and a
                // bad time stamp go out of line.
                if !::tbt::typed::accepts(t, self.after, false) {
                    self.first_or_refused(t)?;
                }
                let k = self.next;
                self.after = t;
                self.next = k + 1;
                #(#valuation)*
                self.observe(t, k #observe_arg);
                #settle_step
                ::core::result::Result::Ok(self.verdict)
            }

            /// An observation at `t` that is not after the last one, or the
            /// first: the first (every clock starts at `t`), or the error of
            /// a refused one (which changes nothing).
            #[cold]
            #[inline(never)]
            fn first_or_refused(&mut self, t: f64) -> ::core::result::Result<(), ::tbt::ObservationError> {
                if self.next != 0 || !::tbt::typed::accepts(t, f64::NEG_INFINITY, self.finished) {
                    return ::core::result::Result::Err(::tbt::typed::refusal(self.next, t, self.last_time(), self.finished));
                }
                #first_resets
                ::core::result::Result::Ok(())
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
                let (t, n) = (self.after, self.next - 1);
                self.finished_at = t;
                self.after = f64::INFINITY;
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
                match (self.next, self.finished) {
                    (0, _) => ::core::option::Option::None,
                    (_, true) => ::core::option::Option::Some(self.finished_at),
                    (_, false) => ::core::option::Option::Some(self.after),
                }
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
