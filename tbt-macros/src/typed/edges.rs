//! Edges: one method per edge (`take_…`), the receiving edge per automaton
//! and channel (`receive_…`), the dispatch that takes it, and the test of
//! an automaton being in a committed location.

use super::*;

impl Printer<'_> {
    pub(super) fn take_name(&self, a: &Automaton, e: usize) -> Ident {
        format_ident!("take_{}_{}", a.name, e)
    }

    pub(super) fn receive_name(&self, channel: usize, a: &Automaton) -> Ident {
        format_ident!("receive_{}_{}", self.nta().channels[channel].name, a.name)
    }

    pub(super) fn dispatch_name(&self, a: &Automaton) -> Ident {
        format_ident!("take_{}", a.name)
    }

    /// `take_AUTOMATON`: takes the receiving edge of `a` numbered `edge`.
    pub(super) fn dispatch(&self, a: &Automaton) -> TokenStream {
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

    pub(super) fn committed_name(&self, a: &Automaton) -> Ident {
        format_ident!("committed_{}", a.name)
    }

    /// The edges of `a` that receive on `channel`, with their numbers, in
    /// edge order.
    pub(super) fn receiving(&self, a: &Automaton, channel: usize) -> impl Iterator<Item = (usize, &Edge)> {
        self.nta().templates[a.index]
            .edges
            .iter()
            .enumerate()
            .filter(move |(_, e)| e.sync.is_some_and(|s| s.channel.index() == channel && s.dir == SyncDir::Receive))
    }

    /// Whether automaton `a` has an edge receiving on `channel`.
    pub(super) fn receives(&self, a: &Automaton, channel: usize) -> bool {
        self.receiving(a, channel).next().is_some()
    }

    /// `take_…`: one edge's events, updates and target.
    pub(super) fn take(&self, a: &Automaton, index: usize) -> TokenStream {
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
        // The root's verdict is set once in a run: the edges that set it are
        // kept out of line and out of the way of the ones taken every step.
        let cold = verdict.as_ref().map(|_| quote!(#[cold]));
        quote! {
            #[doc = #doc]
            #cold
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
    pub(super) fn receive(&self, channel: usize, a: &Automaton) -> TokenStream {
        let arms = self.receiving(a, channel).map(|(i, e)| {
            let source = self.location(a, e.source.index());
            let guard = self.guard(&e.guard);
            quote!(#source if #guard => ::core::option::Option::Some(#i),)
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
    pub(super) fn committed_fn(&self, a: &Automaton) -> TokenStream {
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
}
