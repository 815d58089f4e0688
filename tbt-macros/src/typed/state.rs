//! The state: one `enum` of locations per automaton, and the `Copy` struct
//! of the current locations, the clocks, the variables, the node statuses
//! and the step's bookkeeping, with its initial value.

use super::*;

impl Printer<'_> {
    /// One `enum` of locations per automaton.
    pub(super) fn location_enums(&self) -> TokenStream {
        let (vis, ty) = (&self.spec.vis, &self.ty);
        let enums = self.automata.iter().map(|a| {
            let template = &self.nta().templates[a.index];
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
        quote!(#(#enums)*)
    }

    /// Whether the variable `v` has a field: with `split`, `finish` reads
    /// only the propositions it keeps; the others and `finished` have none.
    fn has_field(&self, v: usize) -> bool {
        !self.split
            || (v != self.finished && self.prop(v).is_none())
            || self.kept.iter().any(|(_, _, read)| read.contains(&v))
    }

    /// Whether the cascade needs the field `again` (one automaton alone with
    /// edges that close a cycle of committed locations).
    fn has_again(&self) -> bool {
        self.alone() && !self.straight()
    }

    /// The struct `NAMEAutomaton` and its `Default`.
    pub(super) fn state_struct(&self) -> TokenStream {
        let (vis, ty, name) = (&self.spec.vis, &self.ty, &self.spec.name);
        let nta = self.nta();
        let location_fields = self.automata.iter().map(|a| {
            let (f, e) = (&a.field, &a.enum_name);
            let doc = format!("The current location of `{}`.", a.name);
            quote!(#[doc = #doc] #f: #e,)
        });
        let clock_fields = nta.clocks.iter().enumerate().map(|(i, c)| {
            let f = self.clock(i);
            let doc = format!("The clock `{}`: the time stamp of its last reset.", c.name);
            quote!(#[doc = #doc] #f: f64,)
        });
        let var_fields = nta.vars.iter().enumerate().filter(|&(i, _)| self.has_field(i)).map(|(i, v)| {
            let f = self.variable(i);
            let (ty, doc) = match v.kind {
                VarKind::Int { min, max, .. } => (quote!(i64), format!("The counter `{}` (`{min}..={max}`).", v.name)),
                VarKind::Bool { .. } if self.split && self.prop(i).is_some() => {
                    (quote!(bool), format!("The Boolean `{}`, as the last observation set it.", v.name))
                }
                VarKind::Bool { .. } => (quote!(bool), format!("The Boolean `{}`.", v.name)),
            };
            quote!(#[doc = #doc] #f: #ty,)
        });
        let again_field = self.has_again().then(|| {
            quote! {
                /// The cascade went through an edge that closes a cycle of
                /// committed locations: `settle` takes another round.
                again: bool,
            }
        });
        let nodes = self.net.tree.len();
        let doc = format!(
            "The typed network of timed automata of [`{name}`]: an online monitor whose whole state is this \
             `Copy` value ([`{ty}::STATE_SIZE`] bytes, whatever the trace's length), which never allocates \
             and needs only `core`. It answers as [`{name}::monitor()`](::tbt::Monitor) does: the same \
             verdicts, decision positions and node statuses after every observation and after `finish()`."
        );
        quote! {
            #[doc = #doc]
            #[derive(Clone, Copy, Debug, PartialEq)]
            #[allow(non_snake_case)]
            #vis struct #ty {
                #(#location_fields)*
                #(#clock_fields)*
                #(#var_fields)*
                /// Every node's status, in pre-order.
                statuses: [::tbt::NodeStatus; #nodes],
                /// The time stamp that the next observation must come after:
                /// the last one's; `+inf` before the first observation and
                /// after `finish()`, which `step` handles out of line.
                after: f64,
                /// The time stamp of the last observation, kept by `finish()`.
                finished_at: f64,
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
        }
    }

    /// The initial state: every automaton in its initial location, every
    /// variable at its initial value, every node idle.
    pub(super) fn initial_state(&self) -> TokenStream {
        let (ty, nta) = (&self.ty, self.nta());
        let location_inits = self.automata.iter().map(|a| {
            let f = &a.field;
            let l = self.location(a, nta.templates[a.index].initial.index());
            quote!(#f: #l,)
        });
        let clock_inits = (0..nta.clocks.len()).map(|i| {
            let f = self.clock(i);
            quote!(#f: 0.0,)
        });
        let var_inits = nta.vars.iter().enumerate().filter(|&(i, _)| self.has_field(i)).map(|(i, v)| {
            let f = self.variable(i);
            match v.kind {
                VarKind::Int { init, .. } => {
                    let init = Literal::i64_unsuffixed(init);
                    quote!(#f: #init,)
                }
                VarKind::Bool { init } => quote!(#f: #init,),
            }
        });
        let again_init = self.has_again().then(|| quote!(again: false,));
        let nodes = self.net.tree.len();
        quote! {
            #ty {
                #(#location_inits)*
                #(#clock_inits)*
                #(#var_inits)*
                statuses: [::tbt::NodeStatus::Idle; #nodes],
                after: f64::INFINITY,
                finished_at: f64::NEG_INFINITY,
                next: 0,
                verdict: ::tbt::Verdict::RUNNING,
                finished: false,
                #again_init
            }
        }
    }

    /// What `first_or_refused` does at the first observation: every clock
    /// reset at its time stamp `t`.
    pub(super) fn first_resets(&self) -> TokenStream {
        let resets = (0..self.nta().clocks.len()).map(|i| {
            let f = self.clock(i);
            quote!(self.#f = t;)
        });
        quote!(#(#resets)*)
    }
}
