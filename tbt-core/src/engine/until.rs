//! `until` over propositional operands, in amortized O(1) per observation
//! with two queues of witness positions ([`until_fast`]).

use super::Prefix;
use super::node::EvalNode;
use crate::formula::Interval;
use crate::ternary::Ternary::{Failure, Success};
use crate::time::{diff_ge, diff_le, diff_lt};

/// `phi until[a, b] psi` with propositional operands (`now`: their values at
/// the new position, `None` when closing): position `i` succeeds at the first
/// `psi` in its window not after the first failure of `phi` from `i` on, and
/// fails at that failure or when the window closes.
#[inline]
pub(super) fn until_fast(node: &mut EvalNode, now: Option<(bool, bool)>, interval: Interval, prefix: &Prefix<'_>) {
    let (a, b) = (interval.lo(), interval.hi());
    let k = prefix.last();
    if let Some((phi, psi)) = now {
        node.open_position(k);
        if psi {
            node.witnesses.push_back(k);
        }
        if !phi {
            node.phi_failures.push_back(k);
        }
    }
    let t_k = prefix.time(k);
    let end = prefix.end(node.single);
    while node.pending < end {
        let i = node.pending;
        let t_i = prefix.time(i);
        while node.phi_failures.front().is_some_and(|failure| failure < i) {
            node.phi_failures.pop_front();
        }
        while let Some(l) = node.witnesses.front() {
            if l < i || (a > 0.0 && diff_lt(prefix.time(l), t_i, a)) {
                node.witnesses.pop_front();
            } else {
                break;
            }
        }
        let first_failure = node.phi_failures.front();
        let witness = node.witnesses.front().filter(|&l| diff_le(prefix.time(l), t_i, b));
        let decided = match (witness, first_failure) {
            (Some(witness), failure) if failure.is_none_or(|failure| witness <= failure) => Success,
            (_, Some(_)) => Failure,
            _ if prefix.closing || diff_ge(t_k, t_i, b) => Failure,
            _ => break,
        };
        node.set(i, decided);
        node.pending += 1;
    }
}
