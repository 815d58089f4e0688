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
    AssignOp, ChannelKind, CmpOp, Constraint, EdgeEvent, Guard, IntTerm, LocationKind, Nta, SyncDir, Template, Update,
    VarKind,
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

/// Everything the printer needs to name.
struct Printer<'a> {
    net: &'a TypedNetwork,
    automata: Vec<Automaton>,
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

    fn guard(&self, g: &Guard) -> TokenStream {
        let parts: Vec<TokenStream> =
            g.0.iter()
                .map(|c| match *c {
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
                        let v = self.variable(var.index());
                        if value { quote!(self.#v) } else { quote!(!self.#v) }
                    }
                })
                .collect();
        if parts.is_empty() { quote!(true) } else { quote!(#(#parts)&&*) }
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
    fn broadcast(&self, name: &Ident, channel: usize, doc: &str) -> TokenStream {
        let receivers: Vec<&Automaton> = self.automata.iter().filter(|a| self.receives(a, channel)).collect();
        if let [a] = receivers[..] {
            return self.broadcast_to_one(name, channel, a, doc);
        }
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
            fn #name(&mut self, now: f64, k: usize) {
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
    fn broadcast_to_one(&self, name: &Ident, channel: usize, a: &Automaton, doc: &str) -> TokenStream {
        let template = &self.nta().templates[a.index];
        let arms = template.edges.iter().enumerate().filter_map(|(i, e)| {
            let s = e.sync?;
            if s.channel.index() != channel || s.dir != SyncDir::Receive {
                return None;
            }
            let source = self.location(a, e.source.index());
            let guard = match &e.guard.0[..] {
                [] => quote!(),
                _ => {
                    let g = self.guard(&e.guard);
                    quote!(if #g)
                }
            };
            let take = self.take_name(a, i);
            let go_on = self.go_on(a, i);
            Some(quote! {
                #source #guard => {
                    self.#take(now, k);
                    #go_on
                }
            })
        });
        let field = &a.field;
        quote! {
            #[doc = #doc]
            fn #name(&mut self, now: f64, k: usize) {
                match self.#field {
                    #(#arms)*
                    _ => {}
                }
            }
        }
    }

    fn leave_name(&self, a: &Automaton, l: usize) -> Ident {
        format_ident!("leave_{}_{}", a.name, self.nta().templates[a.index].locations[l].name)
    }

    /// Whether a cascade may move `a` on from its location `l`: `l` has a
    /// leaving function ([`Printer::leave`]).
    fn leaves(&self, a: &Automaton, l: usize) -> bool {
        let committed = self.committed(a, l);
        self.nta().templates[a.index].edges.iter().any(|e| {
            e.source.index() == l
                && match e.sync {
                    None => committed,
                    Some(s) => s.dir == SyncDir::Send,
                }
        })
    }

    /// What follows a move that took `a` to its location `target`: if the
    /// target is committed, the cascade goes on from there at once (the
    /// network is deterministic: a move enabled now is the only one).
    fn go_on(&self, a: &Automaton, edge: usize) -> TokenStream {
        let target = self.nta().templates[a.index].edges[edge].target.index();
        if self.committed(a, target) && self.leaves(a, target) && !self.cycle_edges.contains(&(a.index, edge)) {
            let leave = self.leave_name(a, target);
            quote!(self.#leave(now, k);)
        } else {
            quote!()
        }
    }

    /// `leave_AUTOMATON_LOCATION`: the transitions of `a` from its location
    /// `l` that a committed cascade may take, tried in edge order; takes the
    /// first enabled one (and, after an edge of `a` alone, goes on from its
    /// target). `false` if none is enabled.
    fn leave(&self, a: &Automaton, l: usize) -> Option<TokenStream> {
        if !self.leaves(a, l) {
            return None;
        }
        let template = &self.nta().templates[a.index];
        let committed = self.committed(a, l);
        let mut tries = Vec::new();
        for (i, e) in template.edges.iter().enumerate() {
            if e.source.index() != l {
                continue;
            }
            let guard = self.guard(&e.guard);
            let take = self.take_name(a, i);
            match e.sync {
                None if committed => {
                    let mut go_on = self.go_on(a, i);
                    if self.alone() && self.cycle_edges.contains(&(a.index, i)) {
                        go_on = quote!(self.again = true;);
                    }
                    tries.push(quote! {
                        if #guard {
                            self.#take(now, k);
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
        let name = self.leave_name(a, l);
        let location = &template.locations[l];
        let doc = format!(
            "Leaves `{}` of `{}`{}: the first enabled transition, in edge order; `false` if none is.",
            location.name,
            a.name,
            if committed { " (committed)" } else { "" }
        );
        Some(quote! {
            #[doc = #doc]
            #[inline]
            fn #name(&mut self, now: f64, k: usize) -> bool {
                #(#tries)*
                false
            }
        })
    }

    /// The arm of `cascade` for `a` in its location `l`.
    fn cascade_arm(&self, a: &Automaton, l: usize) -> Option<TokenStream> {
        if !self.leaves(a, l) {
            return None;
        }
        let location = self.location(a, l);
        let leave = self.leave_name(a, l);
        Some(quote! {
            #location => {
                if self.#leave(now, k) {
                    return true;
                }
            }
        })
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
    let printer = Printer { net, automata, cycle_edges };
    let p = &printer;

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
    let var_fields = nta.vars.iter().enumerate().map(|(i, v)| {
        let f = p.variable(i);
        let (ty, doc) = match v.kind {
            VarKind::Int { min, max, .. } => (quote!(i64), format!("The counter `{}` (`{min}..={max}`).", v.name)),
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
    let var_inits = nta.vars.iter().enumerate().map(|(i, v)| {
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
    let valuation = nta.interface.props.iter().zip(net.tree.props()).map(|(v, prop)| {
        let f = p.variable(v.index());
        let function = spec.props.iter().find(|d| d.name == prop).map_or_else(|| ident(prop), |d| d.name.clone());
        quote!(self.#f = #name::#function(state);)
    });
    let finished = p.variable(nta.interface.finished.index());

    let takes = p.automata.iter().flat_map(|a| (0..nta.templates[a.index].edges.len()).map(move |e| p.take(a, e)));
    let receives = p.automata.iter().flat_map(|a| {
        (0..nta.channels.len()).filter(move |&c| p.receives(a, c) && !p.fused(c)).map(move |c| p.receive(c, a))
    });
    let committed_fns = p.automata.iter().map(|a| p.committed_fn(a));
    let dispatches = p.automata.iter().map(|a| p.dispatch(a));
    let committed_calls = p.automata.iter().map(|a| {
        let c = p.committed_name(a);
        quote!(self.#c())
    });
    let leave_fns =
        p.automata.iter().flat_map(|a| (0..nta.templates[a.index].locations.len()).filter_map(move |l| p.leave(a, l)));
    let cascade_matches = p.automata.iter().filter_map(|a| {
        let arms: Vec<TokenStream> =
            (0..nta.templates[a.index].locations.len()).filter_map(|l| p.cascade_arm(a, l)).collect();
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
    });
    let observe = p.broadcast(
        &ident("observe"),
        nta.interface.observe.index(),
        "The environment's broadcast of an observation (the propositions are set).",
    );
    let close = p.broadcast(
        &ident("close"),
        nta.interface.close.index(),
        "The environment's broadcast of the end of the trace.",
    );
    let root = p.automaton(nta.interface.root.index()).expect("the root automaton runs");
    let root_field = &root.field;
    let success = p.location(root, nta.interface.success.index());
    let failure = p.location(root, nta.interface.failure.index());
    let nodes = net.tree.len();

    let settle_loop = if p.straight() {
        None
    } else if p.alone() {
        Some(quote! {
            while self.again {
                self.again = false;
                self.cascade(now, k);
            }
        })
    } else {
        Some(quote!(while self.committed() && self.cascade(now, k) {}))
    };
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
    let settle_doc = match (settle_loop.is_some(), settle_verdict.is_some()) {
        (true, true) => "Runs the committed cascade to rest, then reads the root's verdict.",
        (true, false) => {
            "Runs the committed cascade to rest (the edges into the root's success and failure decide the verdict)."
        }
        (false, true) => "Reads the root's verdict (the broadcast has brought the cascade to rest).",
        // The broadcast has brought the cascade to rest, and the edges into
        // the root's success and failure decide the verdict: no `settle`.
        (false, false) => "",
    };
    let cascade = settle_loop.is_some().then(|| {
        quote! {
            /// Whether some automaton is in a committed location.
            fn committed(&self) -> bool {
                #(#committed_calls)||*
            }

            /// Takes the one transition enabled while an automaton is committed;
            /// `false` if there is none.
            fn cascade(&mut self, now: f64, k: usize) -> bool {
                #(#cascade_matches)*
                false
            }

            #(#committed_fns)*
        }
    });
    let (settle_step, settle_finish) = if settle_doc.is_empty() {
        (quote!(), quote!())
    } else {
        (quote!(self.settle(t, k);), quote!(self.settle(t, n);))
    };
    let settle = (!settle_doc.is_empty()).then(|| {
        quote! {
            #[doc = #settle_doc]
            #[inline]
            fn settle(&mut self, now: f64, k: usize) {
                #settle_loop
                #settle_verdict
            }

            #cascade
        }
    });

    let doc = format!(
        "The typed network of timed automata of [`{name}`]: an online monitor whose whole state is this \
         `Copy` value ([`{ty}::STATE_SIZE`] bytes, whatever the trace's length), which never allocates \
         and needs only `core`. It answers as [`{name}::monitor()`](::tbt::Monitor) does: the same \
         verdicts, decision positions and node statuses after every observation and after `finish()`."
    );
    let make_doc = format!("A fresh typed monitor of [`{name}`] (see [`{ty}`]).");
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
            /// The time stamp of the last observation.
            last: ::core::option::Option<f64>,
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
                    last: ::core::option::Option::None,
                    next: 0,
                    verdict: ::tbt::Verdict::RUNNING,
                    finished: false,
                    #again_init
                }
            }

            /// Observes `state` at time `t` and returns the root's verdict
            /// (as [`Monitor::step`](::tbt::Monitor::step)). A refused
            /// observation leaves the monitor as it was.
            pub fn step(&mut self, t: f64, state: &#state) -> ::core::result::Result<::tbt::Verdict, ::tbt::ObservationError> {
                ::tbt::typed::check(self.next, t, self.last, self.finished)?;
                let k = self.next;
                if self.last.is_none() {
                    #(#first_resets)*
                }
                self.last = ::core::option::Option::Some(t);
                self.next += 1;
                #(#valuation)*
                self.observe(t, k);
                #settle_step
                ::core::result::Result::Ok(self.verdict)
            }

            /// Declares that no observation follows (as
            /// [`Monitor::finish`](::tbt::Monitor::finish)): every running
            /// node is decided at the last position. Idempotent.
            pub fn finish(&mut self) -> ::tbt::Verdict {
                if self.finished {
                    return self.verdict;
                }
                self.finished = true;
                let ::core::option::Option::Some(t) = self.last else { return self.verdict };
                let n = self.next - 1;
                self.#finished = true;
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
                self.last
            }

            #settle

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
