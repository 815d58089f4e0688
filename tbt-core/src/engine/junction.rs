//! A conjunction or disjunction of `[0, b]` windows over propositional
//! operands, evaluated in one node ([`junction`]).

use std::cmp::Ordering;

use super::Prefix;
use super::node::{EvalNode, FromNow, Operator};
use crate::ternary::Ternary::{Failure, Running, Success};
use crate::time::cmp_diff;

/// A conjunction or disjunction of `eventually[0, b]` / `always[0, b]` over
/// propositional operands: each operand runs
/// [`window_from_now`](super::window::window_from_now)'s algorithm in place. Its operands decide positions in order, so the
/// junction needs no counts: an absorbing decision (a failure under `and`, a
/// success under `or`) decides the junction's position at once, and a
/// position every operand has passed without absorbing it takes the other
/// value. (The window loop is written out again rather than shared with
/// `window_from_now` through a closure: sharing it measured 10 % slower on
/// the benchmark's conjunction of ten windows.)
pub(super) fn junction(node: &mut EvalNode, prefix: &Prefix<'_>) {
    let k = prefix.last();
    if !prefix.closing && (!node.single || k == prefix.start) {
        node.open_position(k);
    }
    let end = prefix.end(node.single);
    let Operator::JunctionOf { and, operands } = &mut node.operator else { unreachable!("a junction") };
    let (absorbing, other) = if *and { (Failure, Success) } else { (Success, Failure) };
    // Taken out of `operator` while the node's values are updated.
    let mut operands = std::mem::take(operands);
    // An operand's absorbing decision decides the junction at once; its other
    // decisions only move the operand's frontier.
    let absorb = |node: &mut EvalNode, i: usize| {
        if node.value_at(i, prefix.start) == Running {
            node.set(i, absorbing);
        }
    };
    // Every operand has decided the positions below `passed_by_all`.
    let mut passed_by_all = end;
    for operand in &mut operands {
        let FromNow { prop, b, hit } = operand.window;
        let miss = !hit;
        if prefix.closing {
            // No hit in any open window.
            if miss == absorbing {
                while operand.pending < end {
                    absorb(node, operand.pending);
                    operand.pending += 1;
                }
            }
            operand.pending = operand.pending.max(end);
        } else {
            let value = match prop {
                Some(p) => prefix.valuation[p],
                None => operand.expr.eval(prefix.valuation),
            };
            let is_hit = value == (hit == Success);
            let t_k = prefix.time(k);
            while operand.pending < end {
                let i = operand.pending;
                match cmp_diff(t_k, prefix.time(i), b) {
                    Ordering::Greater => {}
                    Ordering::Equal if !is_hit => {}
                    _ => break,
                }
                if miss == absorbing {
                    absorb(node, i);
                }
                operand.pending += 1;
            }
            if is_hit {
                if hit == absorbing {
                    while operand.pending < end {
                        absorb(node, operand.pending);
                        operand.pending += 1;
                    }
                }
                operand.pending = operand.pending.max(end);
            }
        }
        passed_by_all = passed_by_all.min(operand.pending);
    }
    if let Operator::JunctionOf { operands: slot, .. } = &mut node.operator {
        *slot = operands;
    }
    // Decided by every operand and absorbed by none: the other value.
    for i in node.pending..passed_by_all {
        if node.value_at(i, prefix.start) == Running {
            node.set(i, other);
        }
    }
    node.advance_pending(prefix.next);
}
