//! `until` over propositional operands, in amortized O(1) per observation
//! with two queues of witness positions ([`until_fast`]).

use super::Ctx;
use super::node::ENode;
use crate::formula::Interval;
use crate::ternary::Ternary::{Failure, Success};
use crate::time::{diff_ge, diff_le, diff_lt};

/// `phi until[a, b] psi` with propositional operands (`now`: their values at
/// the new position, `None` when closing): position `i` succeeds at the first
/// `psi` in its window not after the first failure of `phi` from `i` on, and
/// fails at that failure or when the window closes.
#[inline]
pub(super) fn until_fast(node: &mut ENode, now: Option<(bool, bool)>, iv: Interval, ctx: &Ctx<'_>) {
    let (a, b) = (iv.lo(), iv.hi());
    let k = ctx.last();
    if let Some((phi, psi)) = now {
        node.open_position(k);
        if psi {
            node.q1.push_back(k);
        }
        if !phi {
            node.q2.push_back(k);
        }
    }
    let tk = ctx.t(k);
    let end = if node.single { (ctx.start + 1).min(ctx.next) } else { ctx.next };
    while node.pending < end {
        let i = node.pending;
        let ti = ctx.t(i);
        while node.q2.front().is_some_and(|m| m < i) {
            node.q2.pop_front();
        }
        while let Some(l) = node.q1.front() {
            if l < i || (a > 0.0 && diff_lt(ctx.t(l), ti, a)) {
                node.q1.pop_front();
            } else {
                break;
            }
        }
        let fail = node.q2.front();
        let witness = node.q1.front().filter(|&l| diff_le(ctx.t(l), ti, b));
        let decided = match (witness, fail) {
            (Some(w), f) if f.is_none_or(|f| w <= f) => Success,
            (_, Some(_)) => Failure,
            _ if ctx.closing || diff_ge(tk, ti, b) => Failure,
            _ => break,
        };
        node.set(i, decided);
        node.pending += 1;
    }
}
