//! Sliding windows of `eventually` and `always` whose decisions come in
//! position order, in amortized O(1) per observation: [`window_fast`] over an
//! ordered operand with a queue of witnesses, and [`window_from_now`] for the
//! common `[0, b]` window over a propositional operand, with no queue at all.

use std::cmp::Ordering;

use super::Ctx;
use super::node::ENode;
use crate::formula::Interval;
use crate::ternary::Ternary;
use crate::time::{cmp_diff, diff_ge, diff_gt, diff_le, diff_lt};

/// `eventually` (`hit = Success`) or `always` (`hit = Failure`) over an
/// ordered child: position `i` takes the value `hit` at the first child `hit`
/// in its window, and the other value once the window is closed and covered
/// by the child's decided prefix (`frontier`: the child's first undecided
/// position). A propositional operand has queued its witness already and
/// passes no events.
#[inline(always)]
pub(super) fn window_fast(
    node: &mut ENode,
    child_events: &[(usize, Ternary)],
    frontier: usize,
    iv: Interval,
    hit: Ternary,
    ctx: &Ctx<'_>,
) {
    let (a, b) = (iv.lo(), iv.hi());
    let k = ctx.last();
    if !ctx.closing {
        node.open_position(k);
    }
    for &(l, v) in child_events {
        if v == hit {
            node.q1.push_back(l);
        }
    }
    let tk = ctx.t(k);
    let end = if node.single { (ctx.start + 1).min(ctx.next) } else { ctx.next };
    while node.pending < end {
        let i = node.pending;
        let ti = ctx.t(i);
        // Drop witnesses before the window (they are before every later
        // window too). With a = 0 the window starts at i itself.
        while let Some(l) = node.q1.front() {
            if l < i || (a > 0.0 && diff_lt(ctx.t(l), ti, a)) {
                node.q1.pop_front();
            } else {
                break;
            }
        }
        let decided = match node.q1.front() {
            Some(l) if diff_le(ctx.t(l), ti, b) => hit,
            _ if ctx.closing || diff_ge(tk, ti, b) => {
                // Closed: decided once no child position of the window is
                // undecided. The child's undecided positions are `frontier..`
                // (it is ordered); the window starts at `lo`.
                if a > 0.0 {
                    node.lo = node.lo.max(i);
                    while node.lo < ctx.next && diff_lt(ctx.t(node.lo), ti, a) {
                        node.lo += 1;
                    }
                } else {
                    node.lo = i;
                }
                let first_open = frontier.max(node.lo);
                if first_open >= ctx.next || diff_gt(ctx.t(first_open), ti, b) {
                    !hit
                } else {
                    break;
                }
            }
            _ => break,
        };
        node.set(i, decided);
        node.pending += 1;
    }
}

/// `eventually[0, b]` (`hit = Success`) or `always[0, b]` (`hit = Failure`)
/// over a propositional operand; `now`: whether the new observation is a hit
/// (`None` when closing). Every undecided position has seen no hit yet, so no
/// witness needs remembering: the new observation first closes the windows it
/// lies beyond (or on the edge of, without being a hit), then, if it is a hit,
/// decides every position still open.
#[inline(always)]
pub(super) fn window_from_now(node: &mut ENode, now: Option<bool>, b: f64, hit: Ternary, ctx: &Ctx<'_>) {
    let end = if node.single { (ctx.start + 1).min(ctx.next) } else { ctx.next };
    let Some(is_hit) = now else {
        // Closing: no hit in any open window.
        while node.pending < end {
            node.set(node.pending, !hit);
            node.pending += 1;
        }
        return;
    };
    let k = ctx.last();
    node.open_position(k);
    let tk = ctx.t(k);
    while node.pending < end {
        let i = node.pending;
        match cmp_diff(tk, ctx.t(i), b) {
            Ordering::Greater => {}
            Ordering::Equal if !is_hit => {}
            _ => break,
        }
        node.set(i, !hit);
        node.pending += 1;
    }
    if is_hit {
        while node.pending < end {
            node.set(node.pending, hit);
            node.pending += 1;
        }
    }
}
