//! Prints a spec's typed network (tbt-core's `__private::TypedNetwork`) as
//! Rust: the allocation-free monitor `NAMEAutomaton`.
//!
//! A printer only: the network, its clock constants and the events of its
//! edges come from tbt-core, built at compile time exactly as the simulator
//! of tbt-core builds them; this module turns each part into the item that
//! holds it (the state and the public methods here, the rest by part:
//! [`guards`], [`edges`], [`broadcast`], [`cascade`]), and takes the edges in
//! the simulator's order:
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

use cascade::cycle_edges;

mod broadcast;
mod cascade;
mod edges;
mod guards;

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
