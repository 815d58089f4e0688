//! Guards: the propositions a guard reads in each phase, and its test as
//! a Rust expression.

use super::*;

impl Printer<'_> {
    /// The propositions that `g` reads in `phase` (variable numbers).
    pub(super) fn props_read(&self, g: &Guard, phase: Phase) -> Vec<usize> {
        g.iter()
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

    /// The clock comparisons that `g` reads: `(clock, constant)` numbers.
    pub(super) fn clocks_read(&self, g: &Guard) -> Vec<(usize, usize)> {
        g.iter()
            .filter_map(|c| match *c {
                Constraint::Clock(cc) => Some((cc.clock.index(), cc.bound as usize)),
                _ => None,
            })
            .collect()
    }

    /// The local of a `leave_…` method that holds the order of clock
    /// `clock`'s value against constant `constant` (`x_reach_a_vs_30`).
    pub(super) fn clock_local(&self, clock: usize, constant: usize) -> Ident {
        let bound = format!("{}", self.net.constants[constant]).replace('.', "_").replace('-', "minus_");
        format_ident!("{}_vs_{}", self.nta().clocks[clock].name, bound)
    }

    /// `let LOCAL = ...;`: the exact order of a clock's value against a
    /// constant, computed once for the guards of a method that test it.
    pub(super) fn clock_let(&self, clock: usize, constant: usize) -> TokenStream {
        let local = self.clock_local(clock, constant);
        let field = self.clock(clock);
        let bound = Literal::f64_suffixed(self.net.constants[constant]);
        quote!(let #local = ::tbt::time::cmp_diff(now, self.#field, #bound);)
    }

    /// Whether `g` can hold in `phase`: in the cascades of `step` and
    /// `finish`, `finished` is known (false, true).
    pub(super) fn live(&self, g: &Guard, phase: Phase) -> bool {
        self.guard_in(g, phase, PropRead::Call).is_some()
    }

    /// The guard `g` as a Boolean expression (`true` when it has no
    /// constraint).
    pub(super) fn guard(&self, g: &Guard) -> TokenStream {
        self.guard_in(g, Phase::Any, PropRead::Call).expect("every guard can hold in either cascade")
    }

    /// The guard `g` in `phase`, its propositions (and with
    /// [`PropRead::Local`] its clock comparisons) read as `read` says;
    /// `None` if it cannot hold there (it asks `finished` for the value
    /// that `phase` excludes), and the test of `finished` left out where it
    /// is known to hold.
    pub(super) fn guard_in(&self, g: &Guard, phase: Phase, read: PropRead) -> Option<TokenStream> {
        let mut parts: Vec<TokenStream> = Vec::new();
        for c in g.constraints() {
            parts.push(match *c {
                Constraint::Clock(cc) => {
                    let test = match cc.op {
                        CmpOp::Lt => quote!(is_lt),
                        CmpOp::Le => quote!(is_le),
                        CmpOp::Eq => quote!(is_eq),
                        CmpOp::Ne => quote!(is_ne),
                        CmpOp::Ge => quote!(is_ge),
                        CmpOp::Gt => quote!(is_gt),
                    };
                    if read == PropRead::Local {
                        let local = self.clock_local(cc.clock.index(), cc.bound as usize);
                        quote!(#local.#test())
                    } else {
                        let clock = self.clock(cc.clock.index());
                        let bound = Literal::f64_suffixed(self.net.constants[cc.bound as usize]);
                        quote!(::tbt::time::cmp_diff(now, self.#clock, #bound).#test())
                    }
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
}
