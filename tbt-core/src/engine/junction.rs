//! A conjunction or disjunction of `[0, b]` windows over propositional
//! operands, evaluated in one node ([`junction`]).

use std::cmp::Ordering;

use super::Ctx;
use super::node::{ENode, FromNow, Op};
use crate::ternary::Ternary::{Failure, Running, Success};
use crate::time::cmp_diff;

/// A conjunction or disjunction of `eventually[0, b]` / `always[0, b]` over
/// propositional operands: each operand runs [`window_from_now`]'s
/// algorithm in place. Its operands decide positions in order, so the
/// junction needs no counts: an absorbing decision (a failure under `and`, a
/// success under `or`) decides the junction's position at once, and a
/// position every operand has passed without absorbing it takes the other
/// value. (The window loop is written out again rather than shared with
/// `window_from_now` through a closure: sharing it measured 10 % slower on
/// the benchmark's conjunction of ten windows.)
pub(super) fn junction(node: &mut ENode, ctx: &Ctx<'_>) {
    let k = ctx.last();
    if !ctx.closing && (!node.single || k == ctx.start) {
        node.open_position(k);
    }
    let end = if node.single { (ctx.start + 1).min(ctx.next) } else { ctx.next };
    let Op::JunctionOf { and, parts } = &mut node.op else { unreachable!("a junction") };
    let (absorbing, other) = if *and { (Failure, Success) } else { (Success, Failure) };
    // Taken out of `op` while the node's values are updated.
    let mut parts = std::mem::take(parts);
    // An operand's absorbing decision decides the junction at once; its other
    // decisions only move the operand's frontier.
    let absorb = |node: &mut ENode, i: usize| {
        if node.value_at(i, ctx.start) == Running {
            node.set(i, absorbing);
        }
    };
    // Every operand has decided the positions below `lo`.
    let mut lo = end;
    for part in &mut parts {
        let FromNow { prop, b, hit } = part.params;
        let miss = !hit;
        if ctx.closing {
            // No hit in any open window.
            if miss == absorbing {
                while part.pending < end {
                    absorb(node, part.pending);
                    part.pending += 1;
                }
            }
            part.pending = part.pending.max(end);
        } else {
            let v = match prop {
                Some(p) => ctx.valuation[p],
                None => part.expr.eval(ctx.valuation),
            };
            let is_hit = v == (hit == Success);
            let tk = ctx.t(k);
            while part.pending < end {
                let i = part.pending;
                match cmp_diff(tk, ctx.t(i), b) {
                    Ordering::Greater => {}
                    Ordering::Equal if !is_hit => {}
                    _ => break,
                }
                if miss == absorbing {
                    absorb(node, i);
                }
                part.pending += 1;
            }
            if is_hit {
                if hit == absorbing {
                    while part.pending < end {
                        absorb(node, part.pending);
                        part.pending += 1;
                    }
                }
                part.pending = part.pending.max(end);
            }
        }
        lo = lo.min(part.pending);
    }
    if let Op::JunctionOf { parts: slot, .. } = &mut node.op {
        *slot = parts;
    }
    // Decided by every operand and absorbed by none: the other value.
    for i in node.pending..lo {
        if node.value_at(i, ctx.start) == Running {
            node.set(i, other);
        }
    }
    node.advance_pending(ctx.next);
}
