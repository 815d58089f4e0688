//! Temporal operators whose operands may decide out of order: the undecided
//! positions are re-evaluated from the definition (SEMANTICS.md 3.1) after
//! each observation ([`general`], [`evaluate_at`]). Exact, but O(window) per
//! position.

use super::Prefix;
use super::node::{EvalNode, Operator};
use crate::ternary::Ternary::{self, Failure, Running, Success};
use crate::time::{diff_gt, diff_lt};

/// Any temporal operator over any operands, straight from the definition.
pub(super) fn general(node: &mut EvalNode, done: &[EvalNode], prefix: &Prefix<'_>) {
    if !prefix.closing {
        node.open_position(prefix.last());
    }
    let end = prefix.end(node.single);
    for i in node.pending..end {
        if node.value_at(i, prefix.start) != Running {
            continue;
        }
        let value = evaluate_at(&node.operator, done, i, prefix);
        if value != Running {
            node.set(i, value);
        }
    }
    node.advance_pending(prefix.next);
}

/// `V(phi, i)` of the node's formula `phi` (its `operator` over operands in
/// `done`) on the current prefix, from the operands' current values
/// (SEMANTICS.md 3.1, `R` while the window is open).
fn evaluate_at(operator: &Operator, done: &[EvalNode], i: usize, prefix: &Prefix<'_>) -> Ternary {
    let t_i = prefix.time(i);
    let k = prefix.last();
    let value = |operand: usize, l: usize| done[operand].value_at(l, prefix.start);
    let interval = match operator {
        Operator::Eventually(interval, _) | Operator::Always(interval, _) | Operator::Until(interval, ..) => *interval,
        _ => unreachable!("only temporal operators are general"),
    };
    let (a, b) = (interval.lo(), interval.hi());
    let open = !prefix.closing && diff_lt(prefix.time(k), t_i, b);
    match *operator {
        Operator::Eventually(_, operand) | Operator::Always(_, operand) => {
            let eventually = matches!(operator, Operator::Eventually(..));
            let (unit, absorbing) = if eventually { (Failure, Success) } else { (Success, Failure) };
            let mut result = unit;
            for l in i..=k {
                let t_l = prefix.time(l);
                if diff_gt(t_l, t_i, b) {
                    break;
                }
                if diff_lt(t_l, t_i, a) {
                    continue;
                }
                let here = value(operand, l);
                result = if eventually { result.or(here) } else { result.and(here) };
                if result == absorbing {
                    return result;
                }
            }
            if open {
                result = if eventually { result.or(Running) } else { result.and(Running) };
            }
            result
        }
        Operator::Until(_, phi, psi) => {
            let mut result = Failure;
            let mut phi_so_far = Success; // min of phi over [i, l)
            for l in i..=k {
                let t_l = prefix.time(l);
                if diff_gt(t_l, t_i, b) {
                    break;
                }
                if !diff_lt(t_l, t_i, a) {
                    result = result.or(value(psi, l).and(phi_so_far));
                    if result == Success {
                        return result;
                    }
                }
                phi_so_far = phi_so_far.and(value(phi, l));
            }
            if open {
                // The window reaches past k, so `phi_so_far` is the min over
                // [i, k].
                result = result.or(phi_so_far.and(Running));
            }
            result
        }
        _ => unreachable!("only temporal operators are general"),
    }
}
