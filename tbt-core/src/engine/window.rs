//! Sliding windows of `eventually` and `always` whose decisions come in
//! position order, in amortized O(1) per observation: [`window_fast`] over an
//! ordered operand with a queue of witnesses, and [`window_from_now`] for the
//! common `[0, b]` window over a propositional operand, with no queue at all.

use std::cmp::Ordering;

use super::Prefix;
use super::node::EvalNode;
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
    node: &mut EvalNode,
    child_events: &[(usize, Ternary)],
    frontier: usize,
    interval: Interval,
    hit: Ternary,
    prefix: &Prefix<'_>,
) {
    let (a, b) = (interval.lo(), interval.hi());
    let k = prefix.last();
    if !prefix.closing {
        node.open_position(k);
    }
    for &(l, value) in child_events {
        if value == hit {
            node.witnesses.push_back(l);
        }
    }
    let t_k = prefix.time(k);
    let end = prefix.end(node.single);
    while node.pending < end {
        let i = node.pending;
        let t_i = prefix.time(i);
        // Drop witnesses before the window (they are before every later
        // window too). With a = 0 the window starts at i itself.
        while let Some(l) = node.witnesses.front() {
            if l < i || (a > 0.0 && diff_lt(prefix.time(l), t_i, a)) {
                node.witnesses.pop_front();
            } else {
                break;
            }
        }
        let decided = match node.witnesses.front() {
            Some(l) if diff_le(prefix.time(l), t_i, b) => hit,
            _ if prefix.closing || diff_ge(t_k, t_i, b) => {
                // Closed: decided once no child position of the window is
                // undecided. The child's undecided positions are `frontier..`
                // (it is ordered); the window starts at `window_start`.
                if a > 0.0 {
                    node.window_start = node.window_start.max(i);
                    while node.window_start < prefix.next && diff_lt(prefix.time(node.window_start), t_i, a) {
                        node.window_start += 1;
                    }
                } else {
                    node.window_start = i;
                }
                let first_open = frontier.max(node.window_start);
                if first_open >= prefix.next || diff_gt(prefix.time(first_open), t_i, b) {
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
pub(super) fn window_from_now(node: &mut EvalNode, now: Option<bool>, b: f64, hit: Ternary, prefix: &Prefix<'_>) {
    let end = prefix.end(node.single);
    let Some(is_hit) = now else {
        // Closing: no hit in any open window.
        while node.pending < end {
            node.set(node.pending, !hit);
            node.pending += 1;
        }
        return;
    };
    let k = prefix.last();
    node.open_position(k);
    let t_k = prefix.time(k);
    while node.pending < end {
        let i = node.pending;
        match cmp_diff(t_k, prefix.time(i), b) {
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
