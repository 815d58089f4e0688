//! Cascades: per location that a cascade may leave, the method that takes
//! its first enabled transition and goes on from the target (`leave_…`,
//! `step_…`, `finish_…`); the values a step keeps for `finish()`; the edges
//! that close a cycle of committed locations.

use super::*;

/// The edges of `template` that close a cycle of internal edges between
/// committed locations: the back edges of a depth-first search over them.
pub(super) fn cycle_edges(template: &Template) -> Vec<usize> {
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

impl Printer<'_> {
    /// The function that leaves `l` of `a` in `phase`'s cascade:
    /// `leave_…` (either broadcast's), `step_…`, `finish_…`.
    pub(super) fn leave_name(&self, a: &Automaton, l: usize, phase: Phase) -> Ident {
        let prefix = match phase {
            Phase::Any => "leave",
            Phase::Step => "step",
            Phase::Finish => "finish",
        };
        format_ident!("{prefix}_{}_{}", a.name, self.nta().templates[a.index].locations[l].name)
    }

    /// The statements that take edge `edge` of `a` and go on after it with
    /// `go_on`, in `phase`'s cascade: inline for an edge without events; for
    /// an edge that starts or decides a node, which is taken once per run of
    /// that node, a call of a function that does both, out of line, pushed
    /// to `hand_overs` (so that the code taken at every observation stays
    /// small and together, and the hand-overs, each run once in a while,
    /// stay out of its way).
    pub(super) fn take_and_go_on(
        &self,
        a: &Automaton,
        edge: usize,
        phase: Phase,
        go_on: TokenStream,
        hand_overs: &mut Vec<TokenStream>,
    ) -> (TokenStream, TokenStream) {
        let take = self.take_name(a, edge);
        if self.net.events[a.index][edge].is_empty() {
            return (quote!(self.#take(now, k);), go_on);
        }
        let hand_over = self.hand_over_name(a, edge, phase);
        let state_param = self.state_param(phase);
        let state_arg = self.state_arg(phase);
        let doc = format!(
            "Takes edge {edge} of `{}` and goes on from its target: a hand-over between nodes, taken once \
             per run of a node (out of line, away from the code of every step).",
            a.name
        );
        hand_overs.push(quote! {
            #[doc = #doc]
            #[cold]
            #[inline(never)]
            fn #hand_over(&mut self, now: f64, k: usize #state_param) {
                self.#take(now, k);
                #go_on
            }
        });
        (quote!(), quote!(self.#hand_over(now, k #state_arg);))
    }

    /// The function that takes edge `edge` of `a` and goes on in `phase`'s
    /// cascade, out of line ([`Printer::leave`]).
    pub(super) fn hand_over_name(&self, a: &Automaton, edge: usize, phase: Phase) -> Ident {
        let prefix = match phase {
            Phase::Any => "hand_over",
            Phase::Step => "step_hand_over",
            Phase::Finish => "finish_hand_over",
        };
        format_ident!("{prefix}_{}_{}", a.name, edge)
    }

    /// Whether a cascade of `phase` may move `a` on from its location `l`:
    /// `l` has a leaving function ([`Printer::leave`]).
    pub(super) fn leaves(&self, a: &Automaton, l: usize, phase: Phase) -> bool {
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
    pub(super) fn go_on(&self, a: &Automaton, edge: usize, phase: Phase) -> TokenStream {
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
    pub(super) fn leave(&self, a: &Automaton, l: usize, phase: Phase) -> Option<TokenStream> {
        if !self.leaves(a, l, phase) {
            return None;
        }
        let template = &self.nta().templates[a.index];
        let committed = self.committed(a, l);
        let mut tries = Vec::new();
        let mut hand_overs = Vec::new();
        let mut exhaustive = false;
        let mut read: Vec<usize> = Vec::new();
        let mut clocks: Vec<(usize, usize)> = Vec::new();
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
            for c in self.clocks_read(&e.guard) {
                if !clocks.contains(&c) {
                    clocks.push(c);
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
                    let (take, go_on) = self.take_and_go_on(a, i, phase, go_on, &mut hand_overs);
                    if guard.to_string() == "true" {
                        // Taken whenever it is tried: the edges after it never are.
                        tries.push(quote! {
                            #keep
                            #take
                            #go_on
                        });
                        exhaustive = true;
                        break;
                    }
                    tries.push(quote! {
                        if #guard {
                            #keep
                            #take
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
        let compares = clocks.iter().map(|&(c, b)| self.clock_let(c, b));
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
        let inline = if phase == Phase::Step { quote!(#[inline(always)]) } else { quote!(#[inline]) };
        Some(quote! {
            #[doc = #doc]
            #inline
            fn #name(&mut self, now: f64, k: usize #state) -> bool {
                #(#reads)*
                #(#compares)*
                #(#tries)*
                #taken
            }

            #(#hand_overs)*
        })
    }

    /// The arm of `cascade` for `a` in its location `l`.
    pub(super) fn cascade_arm(&self, a: &Automaton, l: usize, phase: Phase) -> Option<TokenStream> {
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
    pub(super) fn split(&self) -> bool {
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
    pub(super) fn closing(&self, a: &Automaton, l: usize) -> (Vec<usize>, Vec<usize>) {
        let template = &self.nta().templates[a.index];
        let close = self.nta().interface.close;
        let mut read = Vec::new();
        let mut reached: Vec<usize> = Vec::new();
        let mut todo = Vec::new();
        let mut internal: Vec<Vec<&Edge>> = vec![Vec::new(); template.locations.len()];
        for e in template.edges.iter().filter(|e| e.sync.is_none()) {
            internal[e.source.index()].push(e);
        }
        let mut edges: Vec<&Edge> =
            self.receiving(a, close.index()).map(|(_, e)| e).filter(|e| e.source.index() == l).collect();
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
    pub(super) fn kept(&self) -> Vec<(usize, usize, Vec<usize>)> {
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
    pub(super) fn always_leaves(&self, a: &Automaton, l: usize) -> bool {
        let observe = self.nta().interface.observe.index();
        self.receiving(a, observe).any(|(_, e)| {
            e.source.index() == l
                && self.guard_in(&e.guard, Phase::Step, PropRead::Call).is_some_and(|g| g.to_string() == "true")
        })
    }

    /// What `step`'s cascade keeps for `finish` when it takes `edge` of `a`
    /// into a location where it may come to rest ([`Printer::kept`]): the
    /// propositions read there, from the locals in `locals` or from the
    /// state.
    pub(super) fn keep_on_entry(&self, a: &Automaton, edge: usize, phase: Phase, locals: &[usize]) -> TokenStream {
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
    pub(super) fn finish_reaches(&self, a: &Automaton, l: usize) -> bool {
        self.finish_reach.iter().any(|(b, reached)| *b == a.index && reached[l])
    }

    /// Per automaton, the locations that `finish`'s cascade may leave.
    pub(super) fn finish_reach(&self) -> Vec<(usize, Vec<bool>)> {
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
