//! Nodes decided position by position: propositional subformulas on the new
//! observation ([`immediate`]), and `!`, `&&`, `||`, `->` above temporal
//! operators, driven by their operands' events ([`pointwise`]).

use super::Ctx;
use super::node::{ENode, Op};
use crate::ternary::Ternary::{self, Failure, Running, Success};

/// A propositional subformula: decided at every new position.
#[inline]
pub(super) fn immediate(node: &mut ENode, ctx: &Ctx<'_>) {
    let k = ctx.last();
    if ctx.closing || (node.single && k != ctx.start) {
        return;
    }
    let Op::Immediate(e) = &node.op else { unreachable!() };
    let v = Ternary::from_bool(e.eval(ctx.valuation));
    node.set(k, v);
    node.pending = ctx.next;
}

/// Pointwise operators, driven by their children's events: every child
/// decides each position once, so a conjunction is `Failure` at the first
/// failing child and `Success` when the count of succeeding children reaches
/// their number (dually for disjunction and implication). O(1) per event.
pub(super) fn pointwise(node: &mut ENode, done: &[ENode], ctx: &Ctx<'_>) {
    let k = ctx.last();
    let new = !ctx.closing && (!node.single || k == ctx.start);
    if new {
        node.open_position(k);
        if node.single {
            node.single_count = 0;
        } else if matches!(node.op, Op::And(_) | Op::Or(_) | Op::Implies(..)) {
            node.counts.set(k, 0);
        }
    }
    match node.op {
        Op::Not(c) => {
            for &(l, v) in &done[c].events {
                node.set(l, !v);
            }
        }
        Op::And(ref cs) | Op::Or(ref cs) => {
            let (absorbing, other) =
                if matches!(node.op, Op::And(_)) { (Failure, Success) } else { (Success, Failure) };
            let n = cs.len() as u32;
            if n == 0 {
                if new {
                    node.set(k, other);
                }
            } else {
                // Borrow the operand list out of `op` while `node` is updated.
                let cs = match &mut node.op {
                    Op::And(cs) | Op::Or(cs) => std::mem::take(cs),
                    _ => unreachable!(),
                };
                for &c in &cs {
                    for &(l, v) in &done[c].events {
                        count_event(node, l, v == absorbing, absorbing, other, n);
                    }
                }
                if let Op::And(slot) | Op::Or(slot) = &mut node.op {
                    *slot = cs;
                }
            }
        }
        Op::Implies(a, b) => {
            // a -> b is !a || b.
            for &(l, v) in &done[a].events {
                count_event(node, l, v == Failure, Success, Failure, 2);
            }
            for &(l, v) in &done[b].events {
                count_event(node, l, v == Success, Success, Failure, 2);
            }
        }
        _ => unreachable!("not a pointwise operator"),
    }
    node.advance_pending(ctx.next);
}

/// One child decided position `l`: `absorbs` if its value decides the
/// operator (`absorbing`); otherwise it counts towards `other`, reached when
/// all `n` children agree.
#[inline(always)]
fn count_event(node: &mut ENode, l: usize, absorbs: bool, absorbing: Ternary, other: Ternary, n: u32) {
    let decided = if node.single { node.single_val != Running } else { node.vals.get(l) != Running };
    if decided {
        return;
    }
    if absorbs {
        node.set(l, absorbing);
        return;
    }
    let c = if node.single {
        node.single_count += 1;
        node.single_count
    } else {
        let c = node.counts.get(l) + 1;
        node.counts.set(l, c);
        c
    };
    if c == n {
        node.set(l, other);
    }
}
