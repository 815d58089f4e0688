//! The environment's broadcasts (`observe`, `close`): to every receiving
//! automaton, or straight into the cascade of the only one.

use super::*;

/// The most edges of an automaton whose broadcast of an observation is
/// inlined into `step` always (the mission's automaton has 36, the tree
/// workload's 1,239; a large one is left to the compiler, which keeps it
/// out of line).
const SMALL: usize = 64;

impl Printer<'_> {
    /// The environment's broadcast on `channel`: every automaton that can
    /// receive does, the guards read before any edge is taken.
    pub(super) fn broadcast(&self, name: &Ident, channel: usize, doc: &str, phase: Phase) -> TokenStream {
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
    pub(super) fn straight(&self) -> bool {
        self.alone() && self.cycle_edges.is_empty()
    }

    /// Whether the network is one automaton whose only synchronisations are
    /// the environment's broadcasts (with cycles of committed locations or
    /// not): the cascade needs another round only after an edge that closes
    /// a cycle, which says so in the field `again`.
    pub(super) fn alone(&self) -> bool {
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
    pub(super) fn verdict_on_edges(&self) -> bool {
        let interface = &self.nta().interface;
        self.nta().templates[interface.root.index()]
            .edges
            .iter()
            .all(|e| e.source != interface.success && e.source != interface.failure)
    }

    /// Whether `channel` is the environment's and one automaton receives it:
    /// its broadcast is then one `match` ([`Printer::broadcast_to_one`]).
    pub(super) fn fused(&self, channel: usize) -> bool {
        let interface = &self.nta().interface;
        (channel == interface.observe.index() || channel == interface.close.index())
            && self.automata.iter().filter(|a| self.receives(a, channel)).count() == 1
    }

    /// The environment's broadcast on `channel` when one automaton, `a`,
    /// receives it: the move is that automaton's edge alone, so its target
    /// goes on with the cascade at once ([`Printer::go_on`]).
    pub(super) fn broadcast_to_one(
        &self,
        name: &Ident,
        channel: usize,
        a: &Automaton,
        doc: &str,
        phase: Phase,
    ) -> TokenStream {
        let mut hand_overs = Vec::new();
        let arms: Vec<TokenStream> = self
            .receiving(a, channel)
            .filter_map(|(i, e)| {
                let source = self.location(a, e.source.index());
                let guard = match self.guard_in(&e.guard, phase, PropRead::Call)? {
                    g if g.to_string() == "true" => quote!(),
                    g => quote!(if #g),
                };
                let keep = self.keep_on_entry(a, i, phase, &[]);
                let go_on = self.go_on(a, i, phase);
                let (take, go_on) = self.take_and_go_on(a, i, phase, go_on, &mut hand_overs);
                Some(quote! {
                    #source #guard => {
                        #keep
                        #take
                        #go_on
                    }
                })
            })
            .collect();
        let field = &a.field;
        let state = self.state_param(phase);
        // A small automaton's broadcast of an observation goes into `step`
        // itself: there a call per observation is a good part of the work.
        let small = self.nta().templates[a.index].edges.len() <= SMALL;
        let inline = match phase {
            Phase::Step if small => quote!(#[inline(always)]),
            Phase::Step => quote!(#[inline]),
            _ => quote!(),
        };
        quote! {
            #[doc = #doc]
            #inline
            fn #name(&mut self, now: f64, k: usize #state) {
                match self.#field {
                    #(#arms)*
                    _ => {}
                }
            }

            #(#hand_overs)*
        }
    }

    /// The parameter of the observed state, for the functions of `step`'s
    /// cascade.
    pub(super) fn state_param(&self, phase: Phase) -> TokenStream {
        let state = &self.state;
        if phase == Phase::Step { quote!(, state: &#state) } else { quote!() }
    }

    /// The argument of the observed state, for the functions of `step`'s
    /// cascade.
    pub(super) fn state_arg(&self, phase: Phase) -> TokenStream {
        if phase == Phase::Step { quote!(, state) } else { quote!() }
    }
}
