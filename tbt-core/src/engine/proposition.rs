//! Propositional subformulas compiled for evaluation on one observation's
//! valuation (the propositions' values, by index).

use crate::formula::Formula;

/// A propositional formula compiled for evaluation on one valuation.
#[derive(Clone, Debug)]
pub(super) enum PropExpr {
    /// `true` or `false`.
    Const(bool),
    /// The proposition of this index.
    Prop(usize),
    /// Negation.
    Not(Box<PropExpr>),
    /// Conjunction (`true` when empty).
    And(Vec<PropExpr>),
    /// Disjunction (`false` when empty).
    Or(Vec<PropExpr>),
    /// Implication.
    Implies(Box<PropExpr>, Box<PropExpr>),
}

impl PropExpr {
    /// Compiles the propositional formula `f`, whose propositions are
    /// resolved by `prop_index`.
    pub(super) fn compile(f: &Formula, prop_index: &dyn Fn(&str) -> usize) -> PropExpr {
        let compile = |g: &Formula| PropExpr::compile(g, prop_index);
        match f {
            Formula::True => PropExpr::Const(true),
            Formula::False => PropExpr::Const(false),
            Formula::Prop(p) => PropExpr::Prop(prop_index(p)),
            Formula::Not(g) => PropExpr::Not(Box::new(compile(g))),
            Formula::And(gs) => PropExpr::And(gs.iter().map(compile).collect()),
            Formula::Or(gs) => PropExpr::Or(gs.iter().map(compile).collect()),
            Formula::Implies(phi, psi) => PropExpr::Implies(Box::new(compile(phi)), Box::new(compile(psi))),
            _ => unreachable!("only propositional formulas are compiled to PropExpr"),
        }
    }

    /// The value on `valuation`. The common case, a single proposition, is
    /// read here so that it inlines into the callers' loops; compound
    /// expressions recurse in `eval_compound`.
    #[inline(always)]
    pub(super) fn eval(&self, valuation: &[bool]) -> bool {
        if let PropExpr::Prop(prop) = self {
            return valuation[*prop];
        }
        self.eval_compound(valuation)
    }

    fn eval_compound(&self, valuation: &[bool]) -> bool {
        match self {
            PropExpr::Prop(prop) => valuation[*prop],
            PropExpr::Const(value) => *value,
            PropExpr::Not(operand) => !operand.eval(valuation),
            PropExpr::And(operands) => operands.iter().all(|operand| operand.eval(valuation)),
            PropExpr::Or(operands) => operands.iter().any(|operand| operand.eval(valuation)),
            PropExpr::Implies(phi, psi) => !phi.eval(valuation) || psi.eval(valuation),
        }
    }
}
