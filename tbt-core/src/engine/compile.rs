//! The compiler: a formula becomes a post-order array of nodes (operands
//! before their operator, the root last), each node classified by the
//! algorithm that will evaluate it (see the engine's module docs).

use super::node::{Algo, ENode, FromNow, Op, Part};
use super::proposition::PropExpr;
use super::ring::{Queue, Ring};
use crate::formula::Formula;
use crate::ternary::Ternary::{Failure, Running, Success};

/// Appends the nodes of `f` to `out` (operands first) and returns the index
/// of its root. With `single`, the root evaluates only the start position.
pub(super) fn compile(f: &Formula, prop_index: &dyn Fn(&str) -> usize, single: bool, out: &mut Vec<ENode>) -> usize {
    let (op, algo, ordered) = if f.is_propositional() {
        (Op::Immediate(PropExpr::compile(f, prop_index)), Algo::Immediate, true)
    } else {
        // Operands of temporal operators run in full mode; operands of
        // pointwise operators inherit the mode.
        let temporal = matches!(f, Formula::Eventually(..) | Formula::Always(..) | Formula::Until(..));
        let child_single = single && !temporal;
        let kids = |g: &Formula, out: &mut Vec<ENode>| compile(g, prop_index, child_single, out);
        let expr = |g: &Formula| PropExpr::compile(g, prop_index);
        let from_now_part = |g: &Formula| match g {
            Formula::Eventually(iv, h) | Formula::Always(iv, h) if iv.lo() == 0.0 && h.is_propositional() => {
                let e = expr(h);
                Some(Part {
                    params: FromNow {
                        prop: if let PropExpr::Prop(p) = e { Some(p) } else { None },
                        b: iv.hi(),
                        hit: if matches!(g, Formula::Eventually(..)) { Success } else { Failure },
                    },
                    expr: e,
                    pending: 0,
                })
            }
            _ => None,
        };
        let fused = match f {
            Formula::And(gs) | Formula::Or(gs) if !gs.is_empty() => {
                gs.iter().map(from_now_part).collect::<Option<Vec<Part>>>()
            }
            _ => None,
        };
        let op = match f {
            _ if fused.is_some() => {
                Op::JunctionOf { and: matches!(f, Formula::And(_)), parts: fused.expect("checked") }
            }
            Formula::Eventually(iv, g) if g.is_propositional() => Op::EventuallyOf(*iv, expr(g)),
            Formula::Always(iv, g) if g.is_propositional() => Op::AlwaysOf(*iv, expr(g)),
            Formula::Until(iv, a, b) if a.is_propositional() && b.is_propositional() => {
                Op::UntilOf(*iv, expr(a), expr(b))
            }
            Formula::Not(g) => Op::Not(kids(g, out)),
            Formula::And(gs) => Op::And(gs.iter().map(|g| kids(g, out)).collect()),
            Formula::Or(gs) => Op::Or(gs.iter().map(|g| kids(g, out)).collect()),
            Formula::Implies(a, b) => {
                let a = kids(a, out);
                Op::Implies(a, kids(b, out))
            }
            Formula::Eventually(iv, g) => Op::Eventually(*iv, kids(g, out)),
            Formula::Always(iv, g) => Op::Always(*iv, kids(g, out)),
            Formula::Until(iv, a, b) => {
                let a = kids(a, out);
                Op::Until(*iv, a, kids(b, out))
            }
            _ => unreachable!("atoms are propositional"),
        };
        let (algo, ordered) = match &op {
            Op::JunctionOf { .. } => (Algo::Junction, false),
            Op::EventuallyOf(iv, _) | Op::AlwaysOf(iv, _) if iv.lo() == 0.0 => (Algo::FromNow, true),
            Op::EventuallyOf(..) | Op::AlwaysOf(..) | Op::UntilOf(..) => (Algo::Fast, true),
            // Over an ordered (non-propositional) operand, decisions stay in
            // order only if no window is empty, i.e. with a = 0: an empty
            // window closes without waiting for the operand.
            Op::Eventually(iv, c) | Op::Always(iv, c) if out[*c].ordered && iv.lo() == 0.0 => (Algo::Fast, true),
            Op::Eventually(..) | Op::Always(..) | Op::Until(..) => (Algo::General, false),
            Op::Not(c) => (Algo::Pointwise, out[*c].ordered),
            _ => (Algo::Pointwise, false),
        };
        (op, algo, ordered)
    };
    let from_now = match &op {
        Op::EventuallyOf(iv, e) | Op::AlwaysOf(iv, e) => FromNow {
            prop: if let PropExpr::Prop(p) = e { Some(*p) } else { None },
            b: iv.hi(),
            hit: if matches!(op, Op::EventuallyOf(..)) { Success } else { Failure },
        },
        _ => FromNow { prop: None, b: 0.0, hit: Success },
    };
    out.push(ENode {
        from_now,
        op,
        algo,
        ordered,
        single,
        keeps_vals: false,
        emits: true,
        vals: Ring::default(),
        single_val: Running,
        events: Vec::new(),
        pending: 0,
        lo: 0,
        q1: Queue::default(),
        q2: Queue::default(),
        counts: Ring::default(),
        single_count: 0,
    });
    out.len() - 1
}
