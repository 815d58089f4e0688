//! Nodes decided position by position: propositional subformulas on the new
//! observation ([`immediate`]), and `!`, `&&`, `||`, `->` above temporal
//! operators, driven by their operands' events ([`pointwise`]).

use super::Prefix;
use super::node::{EvalNode, Operator};
use crate::ternary::Ternary::{self, Failure, Running, Success};

/// A propositional subformula: decided at every new position.
#[inline]
pub(super) fn immediate(node: &mut EvalNode, prefix: &Prefix<'_>) {
    let k = prefix.last();
    if prefix.closing || (node.single && k != prefix.start) {
        return;
    }
    let Operator::Immediate(expr) = &node.operator else { unreachable!("an immediate node") };
    let value = Ternary::from_bool(expr.eval(prefix.valuation));
    node.set(k, value);
    node.pending = prefix.next;
}

/// Pointwise operators, driven by their children's events: every child
/// decides each position once, so a conjunction is `Failure` at the first
/// failing child and `Success` when the count of succeeding children reaches
/// their number (dually for disjunction and implication). O(1) per event.
pub(super) fn pointwise(node: &mut EvalNode, done: &[EvalNode], prefix: &Prefix<'_>) {
    let k = prefix.last();
    // Whether the new position `k` is one this node evaluates.
    let evaluates_k = !prefix.closing && (!node.single || k == prefix.start);
    if evaluates_k {
        node.open_position(k);
        if node.single {
            node.start_count = 0;
        } else if matches!(node.operator, Operator::And(_) | Operator::Or(_) | Operator::Implies(..)) {
            node.counts.set(k, 0);
        }
    }
    match node.operator {
        Operator::Not(operand) => {
            for &(l, value) in &done[operand].events {
                node.set(l, !value);
            }
        }
        Operator::And(ref operands) | Operator::Or(ref operands) => {
            let (absorbing, other) =
                if matches!(node.operator, Operator::And(_)) { (Failure, Success) } else { (Success, Failure) };
            let all = operands.len() as u32;
            if all == 0 {
                if evaluates_k {
                    node.set(k, other);
                }
            } else {
                // Borrow the operand list out of `operator` while `node` is updated.
                let operands = match &mut node.operator {
                    Operator::And(operands) | Operator::Or(operands) => std::mem::take(operands),
                    _ => unreachable!("a conjunction or disjunction"),
                };
                for &operand in &operands {
                    for &(l, value) in &done[operand].events {
                        count_event(node, l, value == absorbing, absorbing, other, all);
                    }
                }
                if let Operator::And(slot) | Operator::Or(slot) = &mut node.operator {
                    *slot = operands;
                }
            }
        }
        Operator::Implies(phi, psi) => {
            // phi -> psi is !phi || psi.
            for &(l, value) in &done[phi].events {
                count_event(node, l, value == Failure, Success, Failure, 2);
            }
            for &(l, value) in &done[psi].events {
                count_event(node, l, value == Success, Success, Failure, 2);
            }
        }
        _ => unreachable!("not a pointwise operator"),
    }
    node.advance_pending(prefix.next);
}

/// One child decided position `l`: `absorbs` if its value decides the
/// operator (`absorbing`); otherwise it counts towards `other`, reached when
/// `all` children agree.
#[inline(always)]
fn count_event(node: &mut EvalNode, l: usize, absorbs: bool, absorbing: Ternary, other: Ternary, all: u32) {
    let decided = if node.single { node.start_value != Running } else { node.values.get(l) != Running };
    if decided {
        return;
    }
    if absorbs {
        node.set(l, absorbing);
        return;
    }
    let agreeing = if node.single {
        node.start_count += 1;
        node.start_count
    } else {
        let agreeing = node.counts.get(l) + 1;
        node.counts.set(l, agreeing);
        agreeing
    };
    if agreeing == all {
        node.set(l, other);
    }
}
