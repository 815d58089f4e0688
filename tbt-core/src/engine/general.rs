//! Temporal operators whose operands may decide out of order: the undecided
//! positions are re-evaluated from the definition (SEMANTICS.md 3.1) after
//! each observation ([`general`], [`evaluate_at`]). Exact, but O(window) per
//! position.

use super::Ctx;
use super::node::{ENode, Op};
use crate::ternary::Ternary::{self, Failure, Running, Success};
use crate::time::{diff_gt, diff_lt};

/// Any temporal operator over any operands, straight from the definition.
pub(super) fn general(node: &mut ENode, done: &[ENode], ctx: &Ctx<'_>) {
    if !ctx.closing {
        node.open_position(ctx.last());
    }
    let end = if node.single { (ctx.start + 1).min(ctx.next) } else { ctx.next };
    for i in node.pending..end {
        if node.value_at(i, ctx.start) != Running {
            continue;
        }
        let v = evaluate_at(&node.op, done, i, ctx);
        if v != Running {
            node.set(i, v);
        }
    }
    node.advance_pending(ctx.next);
}

/// `V(op, i)` on the current prefix, from the operands' current values.
fn evaluate_at(op: &Op, done: &[ENode], i: usize, ctx: &Ctx<'_>) -> Ternary {
    let ti = ctx.t(i);
    let k = ctx.last();
    let v = |c: usize, l: usize| done[c].value_at(l, ctx.start);
    let iv = match op {
        Op::Eventually(iv, _) | Op::Always(iv, _) | Op::Until(iv, ..) => *iv,
        _ => unreachable!("only temporal operators are general"),
    };
    let (a, b) = (iv.lo(), iv.hi());
    let open = !ctx.closing && diff_lt(ctx.t(k), ti, b);
    match *op {
        Op::Eventually(_, c) | Op::Always(_, c) => {
            let ev = matches!(op, Op::Eventually(..));
            let (unit, absorbing) = if ev { (Failure, Success) } else { (Success, Failure) };
            let mut acc = unit;
            for l in i..=k {
                let tl = ctx.t(l);
                if diff_gt(tl, ti, b) {
                    break;
                }
                if diff_lt(tl, ti, a) {
                    continue;
                }
                acc = if ev { acc.or(v(c, l)) } else { acc.and(v(c, l)) };
                if acc == absorbing {
                    return acc;
                }
            }
            if open {
                acc = if ev { acc.or(Running) } else { acc.and(Running) };
            }
            acc
        }
        Op::Until(_, l_op, r_op) => {
            let mut acc = Failure;
            let mut run = Success; // min of phi over [i, l)
            for l in i..=k {
                let tl = ctx.t(l);
                if diff_gt(tl, ti, b) {
                    break;
                }
                if !diff_lt(tl, ti, a) {
                    acc = acc.or(v(r_op, l).and(run));
                    if acc == Success {
                        return acc;
                    }
                }
                run = run.and(v(l_op, l));
            }
            if open {
                // The window reaches past k, so `run` is the min over [i, k].
                acc = acc.or(run.and(Running));
            }
            acc
        }
        _ => unreachable!(),
    }
}
