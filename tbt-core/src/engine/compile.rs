//! The compiler: a formula becomes a post-order array of nodes (operands
//! before their operator, the root last), each node classified by the
//! algorithm that will evaluate it (see the engine's module docs).

use super::node::{Algorithm, EvalNode, FromNow, JunctionOperand, Operator};
use super::proposition::PropExpr;
use super::ring::{Queue, Ring};
use crate::formula::Formula;
use crate::ternary::Ternary::{Failure, Running, Success};

/// Appends the nodes of `f` to `nodes` (operands first) and returns the
/// index of its root. With `single`, the root evaluates only the start
/// position.
pub(super) fn compile(
    f: &Formula,
    prop_index: &dyn Fn(&str) -> usize,
    single: bool,
    nodes: &mut Vec<EvalNode>,
) -> usize {
    let (operator, algorithm, ordered) = if f.is_propositional() {
        (Operator::Immediate(PropExpr::compile(f, prop_index)), Algorithm::Immediate, true)
    } else {
        let operator = operator(f, prop_index, single, nodes);
        let (algorithm, ordered) = classify(&operator, nodes);
        (operator, algorithm, ordered)
    };
    let from_now = match &operator {
        Operator::EventuallyOf(interval, expr) => from_now_window(interval.hi(), expr, true),
        Operator::AlwaysOf(interval, expr) => from_now_window(interval.hi(), expr, false),
        _ => FromNow { prop: None, b: 0.0, hit: Success },
    };
    nodes.push(EvalNode {
        from_now,
        operator,
        algorithm,
        ordered,
        single,
        keeps_values: false,
        emits: true,
        values: Ring::default(),
        start_value: Running,
        events: Vec::new(),
        pending: 0,
        window_start: 0,
        witnesses: Queue::default(),
        phi_failures: Queue::default(),
        counts: Ring::default(),
        start_count: 0,
    });
    nodes.len() - 1
}

/// The operator of the non-propositional formula `f`, its operands compiled
/// into `nodes` first (except the propositional operands that the operator
/// evaluates in place).
fn operator(f: &Formula, prop_index: &dyn Fn(&str) -> usize, single: bool, nodes: &mut Vec<EvalNode>) -> Operator {
    // Operands of temporal operators run in full mode; operands of
    // pointwise operators inherit the mode.
    let temporal = matches!(f, Formula::Eventually(..) | Formula::Always(..) | Formula::Until(..));
    let operand_single = single && !temporal;
    let operand = |g: &Formula, nodes: &mut Vec<EvalNode>| compile(g, prop_index, operand_single, nodes);
    let expr = |g: &Formula| PropExpr::compile(g, prop_index);
    let junction = match f {
        Formula::And(gs) | Formula::Or(gs) if !gs.is_empty() => {
            gs.iter().map(|g| junction_operand(g, prop_index)).collect::<Option<Vec<JunctionOperand>>>()
        }
        _ => None,
    };
    if let Some(operands) = junction {
        return Operator::JunctionOf { and: matches!(f, Formula::And(_)), operands };
    }
    match f {
        Formula::Eventually(interval, g) if g.is_propositional() => Operator::EventuallyOf(*interval, expr(g)),
        Formula::Always(interval, g) if g.is_propositional() => Operator::AlwaysOf(*interval, expr(g)),
        Formula::Until(interval, phi, psi) if phi.is_propositional() && psi.is_propositional() => {
            Operator::UntilOf(*interval, expr(phi), expr(psi))
        }
        Formula::Not(g) => Operator::Not(operand(g, nodes)),
        Formula::And(gs) => Operator::And(gs.iter().map(|g| operand(g, nodes)).collect()),
        Formula::Or(gs) => Operator::Or(gs.iter().map(|g| operand(g, nodes)).collect()),
        Formula::Implies(phi, psi) => {
            let phi = operand(phi, nodes);
            Operator::Implies(phi, operand(psi, nodes))
        }
        Formula::Eventually(interval, g) => Operator::Eventually(*interval, operand(g, nodes)),
        Formula::Always(interval, g) => Operator::Always(*interval, operand(g, nodes)),
        Formula::Until(interval, phi, psi) => {
            let phi = operand(phi, nodes);
            Operator::Until(*interval, phi, operand(psi, nodes))
        }
        _ => unreachable!("atoms are propositional"),
    }
}

/// `g` as an operand of a junction, if it is `eventually[0, b]` or
/// `always[0, b]` over a propositional formula.
fn junction_operand(g: &Formula, prop_index: &dyn Fn(&str) -> usize) -> Option<JunctionOperand> {
    match g {
        Formula::Eventually(interval, h) | Formula::Always(interval, h)
            if interval.lo() == 0.0 && h.is_propositional() =>
        {
            let expr = PropExpr::compile(h, prop_index);
            let window = from_now_window(interval.hi(), &expr, matches!(g, Formula::Eventually(..)));
            Some(JunctionOperand { window, expr, pending: 0 })
        }
        _ => None,
    }
}

/// The parameters of `eventually[0, b]` (or, not `eventually`, of
/// `always[0, b]`) over `expr`.
fn from_now_window(b: f64, expr: &PropExpr, eventually: bool) -> FromNow {
    FromNow {
        prop: if let PropExpr::Prop(p) = expr { Some(*p) } else { None },
        b,
        hit: if eventually { Success } else { Failure },
    }
}

/// The algorithm of a node with `operator`, and whether its decisions come
/// in position order; its operands are in `nodes` already.
fn classify(operator: &Operator, nodes: &[EvalNode]) -> (Algorithm, bool) {
    match operator {
        Operator::Immediate(_) => (Algorithm::Immediate, true),
        Operator::JunctionOf { .. } => (Algorithm::Junction, false),
        Operator::EventuallyOf(interval, _) | Operator::AlwaysOf(interval, _) if interval.lo() == 0.0 => {
            (Algorithm::FromNow, true)
        }
        Operator::EventuallyOf(..) | Operator::AlwaysOf(..) | Operator::UntilOf(..) => (Algorithm::Fast, true),
        // Over an ordered (non-propositional) operand, decisions stay in
        // order only if no window is empty, i.e. with a = 0: an empty
        // window closes without waiting for the operand.
        Operator::Eventually(interval, operand) | Operator::Always(interval, operand)
            if nodes[*operand].ordered && interval.lo() == 0.0 =>
        {
            (Algorithm::Fast, true)
        }
        Operator::Eventually(..) | Operator::Always(..) | Operator::Until(..) => (Algorithm::General, false),
        Operator::Not(operand) => (Algorithm::Pointwise, nodes[*operand].ordered),
        Operator::And(_) | Operator::Or(_) | Operator::Implies(..) => (Algorithm::Pointwise, false),
    }
}
