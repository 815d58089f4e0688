//! The run-time side of the typed automata that `tbt!` generates.
//!
//! For a spec inside the automata fragment ([`crate::automata`]), `tbt!`
//! prints the spec's network of timed automata as Rust: an `enum` of
//! locations per automaton, the clocks (the time stamp of their last reset)
//! and the variables as fields of one `Copy` value, and one method per edge.
//! The network is built by tbt-core at compile time, exactly the network that
//! [`crate::automata::Simulator::for_tree`] runs; the generated code takes
//! the same edges in the same order. What the generated code calls at run
//! time is here, and needs only `core`:
//!
//! * the exact clock comparisons of SEMANTICS.md 1 ([`crate::time::cmp_diff`]:
//!   a clock constraint `x <= b` is decided on the exact value of
//!   `t - t_reset`);
//! * [`accepts`] and [`refusal`], the refusal of bad time stamps, as
//!   [`crate::Monitor::step`] refuses them ([`check`] both at once);
//! * [`start`] and [`decide`], what the events the builder records beside
//!   each edge mean for the node statuses (shared with the simulator).
//!
//! ```
//! use tbt_core::typed::{decide, start};
//! use tbt_core::{NodeStatus, Ternary};
//! // A sequence (node 0) of two leaves (nodes 1 and 2).
//! let mut nodes = [NodeStatus::Idle; 3];
//! start(&mut nodes, 0, 3, 0);
//! start(&mut nodes, 1, 2, 0);
//! decide(&mut nodes, 0, 3, Ternary::Failure, 4);
//! assert_eq!(nodes[1], NodeStatus::Halted { start: 0, at: 4 });
//! ```

use crate::status::NodeStatus;
use crate::ternary::Ternary;
use crate::trace::{ObservationError, check_time};

/// Checks that an observation at time `t` may be number `position`, after the
/// time stamp `last` (if any), on a monitor that is `finished` or not: the
/// errors of [`crate::Monitor::step`], in the same order.
#[inline]
pub fn check(position: usize, t: f64, last: Option<f64>, finished: bool) -> Result<(), ObservationError> {
    if finished {
        return Err(ObservationError::Finished { position });
    }
    check_time(position, t, last)
}

/// Whether an observation at time `t` is accepted after the time stamp
/// `last` (`-inf` before the first observation) on a monitor that is
/// `finished` or not: the observations that [`check`] accepts, in one
/// comparison per condition (`t > last` fails on NaN, `t < inf` on `inf`).
#[inline]
pub fn accepts(t: f64, last: f64, finished: bool) -> bool {
    !finished && t > last && t < f64::INFINITY
}

/// The error of an observation at time `t` that [`accepts`] refused: the one
/// that [`check`] returns (the path out of the step, kept out of line).
#[cold]
#[inline(never)]
pub fn refusal(position: usize, t: f64, last: Option<f64>, finished: bool) -> ObservationError {
    match check(position, t, last, finished) {
        Err(e) => e,
        Ok(()) => unreachable!("`accepts` and `check` accept the same observations"),
    }
}

/// The node `node` (pre-order index; its subtree ends before `end`) starts at
/// position `k`: its subtree is reset to idle first, so that a restarted node
/// reports its current attempt.
#[inline]
pub fn start(nodes: &mut [NodeStatus], node: usize, end: usize, k: usize) {
    nodes[node..end].fill(NodeStatus::Idle);
    nodes[node] = NodeStatus::Running { since: k };
}

/// The node `node` (its subtree ends before `end`) decides `value` at
/// position `k`; its descendants still running are halted there. Returns
/// `false`, and changes nothing, if the node was not running.
#[inline]
pub fn decide(nodes: &mut [NodeStatus], node: usize, end: usize, value: Ternary, k: usize) -> bool {
    let NodeStatus::Running { since } = nodes[node] else { return false };
    nodes[node] = NodeStatus::Done { value, start: since, at: k };
    for d in &mut nodes[node + 1..end] {
        if let NodeStatus::Running { since } = *d {
            *d = NodeStatus::Halted { start: since, at: k };
        }
    }
    true
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn accepts_what_check_accepts() {
        let times = [f64::NEG_INFINITY, -1.0, -0.0, 0.0, 0.5, 1.0, 2.0, f64::INFINITY, f64::NAN];
        for finished in [false, true] {
            for last in [None, Some(-1.0), Some(0.0), Some(1.0)] {
                for t in times {
                    let checked = check(3, t, last, finished);
                    assert_eq!(
                        accepts(t, last.unwrap_or(f64::NEG_INFINITY), finished),
                        checked.is_ok(),
                        "{t} {last:?}"
                    );
                    if let Err(e) = checked {
                        // Debug, not `==`: a NaN time stamp is not equal to itself.
                        assert_eq!(format!("{:?}", refusal(3, t, last, finished)), format!("{e:?}"));
                    }
                }
            }
        }
    }
}
