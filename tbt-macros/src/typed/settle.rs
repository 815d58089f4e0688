//! Settling: `settle` runs the committed cascade to rest and reads the
//! root's verdict; `cascade` takes one transition while an automaton is
//! committed; `committed` says whether one is. With `split`, one of each per
//! phase (`settle_step`, `settle_finish`, ...).

use super::*;

impl Printer<'_> {
    /// The names of `settle` and `cascade` in `phase`.
    fn settle_names(phase: Phase) -> (Ident, Ident) {
        match phase {
            Phase::Any => (ident("settle"), ident("cascade")),
            Phase::Step => (ident("settle_step"), ident("cascade_step")),
            Phase::Finish => (ident("settle_finish"), ident("cascade_finish")),
        }
    }

    /// Reading the root's verdict off its location, where the edges into
    /// its success and failure do not set it.
    fn settle_verdict(&self) -> Option<TokenStream> {
        let root = self.automaton(self.nta().interface.root.index()).expect("the root automaton runs");
        let root_field = &root.field;
        let success = self.location(root, self.nta().interface.success.index());
        let failure = self.location(root, self.nta().interface.failure.index());
        (!self.verdict_on_edges()).then(|| {
            quote! {
                if self.verdict.at.is_none() {
                    if self.#root_field == #success {
                        self.verdict = ::tbt::Verdict { value: ::tbt::Ternary::Success, at: ::core::option::Option::Some(k) };
                    } else if self.#root_field == #failure {
                        self.verdict = ::tbt::Verdict { value: ::tbt::Ternary::Failure, at: ::core::option::Option::Some(k) };
                    }
                }
            }
        })
    }

    /// Whether `step` and `finish` call a `settle` (a cascade that a
    /// broadcast's direct calls do not bring to rest, or a verdict to read).
    fn settle_needed(&self) -> bool {
        !self.straight() || !self.verdict_on_edges()
    }

    /// The calls of `settle` at the end of `step` and of `finish`, if any.
    pub(super) fn settle_calls(&self) -> (TokenStream, TokenStream) {
        if !self.settle_needed() {
            return (quote!(), quote!());
        }
        let (s, _) = Self::settle_names(self.step_phase());
        let (f, _) = Self::settle_names(self.finish_phase());
        let state_arg = self.state_arg(self.step_phase());
        (quote!(self.#s(t, k #state_arg);), quote!(self.#f(t, n);))
    }

    /// Per automaton with a committed location that the cascade of `phase`
    /// may leave, the `match` on its location that takes the transition.
    fn cascade_matches(&self, phase: Phase) -> Vec<TokenStream> {
        self.automata
            .iter()
            .filter_map(|a| {
                let arms: Vec<TokenStream> = (0..self.nta().templates[a.index].locations.len())
                    .filter_map(|l| self.cascade_arm(a, l, phase))
                    .collect();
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
    }

    /// `settle` of `phase`, with the `cascade` and `committed` it calls.
    fn settle_fn(&self, phase: Phase) -> TokenStream {
        let (settle, cascade) = Self::settle_names(phase);
        let state_param = self.state_param(phase);
        let state_arg = self.state_arg(phase);
        let settle_verdict = self.settle_verdict();
        // The rounds after an edge that closed a cycle of committed locations.
        let rounds = quote! {
            while self.again {
                self.again = false;
                self.#cascade(now, k #state_arg);
            }
        };
        // In `step` they are rare (a restart at once), so out of line: the
        // step keeps no values live across its broadcast for them.
        let rounds_out_of_line = !self.straight() && self.alone() && phase == Phase::Step;
        let settle_loop = if self.straight() {
            None
        } else if rounds_out_of_line {
            Some(quote! {
                if self.again {
                    self.settle_again(state);
                }
            })
        } else if self.alone() {
            Some(rounds.clone())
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
        let matches = self.cascade_matches(phase);
        let with_committed = phase == Phase::Any && settle_loop.is_some();
        let committed = with_committed.then(|| {
            let calls = self.automata.iter().map(|a| {
                let c = self.committed_name(a);
                quote!(self.#c())
            });
            quote! {
                /// Whether some automaton is in a committed location.
                fn committed(&self) -> bool {
                    #(#calls)||*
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
        let settle_again = rounds_out_of_line.then(|| {
            let state_type = &self.state;
            quote! {
                /// The rounds of `step`'s cascade after an edge that closed a
                /// cycle of committed locations (`again`), at the observation
                /// just taken, whose time stamp and number it reads back:
                /// out of line, as such a restart is rare.
                #[cold]
                #[inline(never)]
                fn settle_again(&mut self, state: &#state_type) {
                    let (now, k) = (self.after, self.next - 1);
                    #rounds
                }
            }
        });
        let committed_fns = with_committed.then(|| {
            let fns = self.automata.iter().map(|a| self.committed_fn(a));
            quote!(#(#fns)*)
        });
        quote! {
            #[doc = #settle_doc]
            #[inline]
            fn #settle(&mut self, now: f64, k: usize #state_param) {
                #settle_loop
                #settle_verdict
            }

            #committed
            #cascade_fn
            #settle_again
            #committed_fns
        }
    }

    /// Every phase's `settle`, if `step` and `finish` call one.
    pub(super) fn settles(&self) -> TokenStream {
        if !self.settle_needed() {
            return quote!();
        }
        let fns = self.phases().iter().map(|&phase| self.settle_fn(phase));
        quote!(#(#fns)*)
    }
}
