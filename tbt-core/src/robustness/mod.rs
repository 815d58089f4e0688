//! Robustness: the quantitative semantics of leaf formulas (SEMANTICS.md 6),
//! offline over a whole trace, online as intervals that narrow, and the
//! tree reward of the paper's pick-and-place task.
//!
//! * [`signal`] / [`signal_of_values`]: `ρ(phi, i)` at every position of a
//!   whole trace (like [`crate::offline::signal`] for verdicts).
//! * [`RobustnessMonitor`]: after each observation the interval `[lo, hi]`
//!   of every open position ([`RobustnessMonitor::open_bounds`]), and the
//!   decided values handed out in position order as soon as they are final.
//! * [`Reward`]: a tree's reward during an episode (paper Sec. 6.2).
//!
//! Where the numbers come from: each proposition's robustness on the state,
//! given to [`Props`](crate::Props) with
//! [`with_comparison`](crate::Props::with_comparison) or
//! [`with_robustness`](crate::Props::with_robustness); a proposition given
//! only a truth function is Boolean (`+∞` when it holds, `-∞` otherwise).
//!
//! ```
//! use tbt_core::{Formula, Props, robustness::{self, RobustnessMonitor}};
//! use tbt_core::props::Comparison::{Ge, Le};
//! struct Arm { dist: f64 }
//! // reach: within 5 s, get within 0.05 of the cube.
//! let reach = Formula::eventually(0.0, 5.0, Formula::prop("near")).unwrap();
//! let props = Props::new().with_comparison("near", |a: &Arm| a.dist, Le, |_: &Arm| 0.05);
//! let trace: Vec<(f64, Arm)> =
//!     [0.5, 0.3, 0.1, 0.04, 0.2].iter().enumerate().map(|(k, &d)| (k as f64, Arm { dist: d })).collect();
//! // Offline: the value at every position.
//! let rho = robustness::signal(&reach, &props, trace.iter().map(|(t, a)| (*t, a))).unwrap();
//! assert!((rho[0] - 0.01).abs() < 1e-12 && (rho[4] + 0.15).abs() < 1e-12);
//! // Online: the interval of position 0 narrows as observations come.
//! let mut m = RobustnessMonitor::new(&reach, props).unwrap();
//! let mut lows = Vec::new();
//! for (t, a) in &trace {
//!     m.step(*t, a).unwrap();
//!     lows.push(m.open_bounds().bounds[0].lo);
//! }
//! assert!(lows.windows(2).all(|w| w[0] <= w[1]) && lows[3] > 0.0); // success seen at t = 3
//! let last = m.finish();
//! assert_eq!(last.values, &rho[..]);
//! ```
//!
//! # Design
//!
//! **One table, two directions.** The robustness of SEMANTICS 6 is the
//! Boolean table of 3.1 with `min`/`max` over reals. Offline, every node of
//! the compiled formula becomes an array over positions, computed from its
//! operands' arrays in one left-to-right pass. Online, every node is a
//! stream: it hands its final values to its parent in position order, and a
//! position is final as soon as every value it depends on is final and no
//! later observation can fall into its window. Because finality only
//! depends on time stamps, it comes in position order at every node, which
//! is what makes the streams simple (unlike the Boolean monitor, where an
//! early success can decide a later position first).
//!
//! **Why monotone deques.** The windows `[t_i + a, t_i + b]` only move right
//! as `i` grows, so their maximum (`eventually`) or minimum (`always`) is a
//! sliding-window aggregate: a deque of candidate positions whose values
//! decrease from front to back holds the maximum at its front; a new value
//! removes the candidates it dominates, and positions that left the window
//! are popped from the front (Lemire's streaming maximum filter). Each
//! position is pushed and popped once, so the work is amortized O(1) per
//! observation whatever the window length, where a rescan of the window
//! would cost O(window) per position. Window membership uses the exact
//! comparisons of [`crate::time`] (SEMANTICS 1), so window edges are
//! decided on the exact values of the time stamps.
//!
//! **Until.** `ρ(phi until[a,b] psi, i) = max_{l ∈ W(i)} min(ρ(psi,l),
//! min_{i≤m<l} ρ(phi,m))` splits at the window's first position `lo(i)`:
//! `min(P, G)` with `P = min phi[i .. lo)` (a sliding minimum) and
//! `G = max_{lo≤l<hi} min(psi(l), min phi[lo..l))`. `G` is the composition
//! `f_lo ∘ … ∘ f_{hi-1}` applied to `-∞` of the clamps
//! `f_m(x) = max(psi(m), min(phi(m), x))`; clamps compose into clamps
//! (`(l1,h1) ∘ (l2,h2) = (max(l1, min(h1,l2)), min(h1,h2))`), associatively
//! but not commutatively, so the window is a queue of two stacks of partial
//! compositions, again amortized O(1) per observation.
//!
//! **The until caveat.** Our until is the non-strict pointwise until of
//! SEMANTICS 3.1: `phi` on `[i, l)`, not at `l`. Definitions that require
//! `phi` also at `l` (`i ≤ m ≤ l`, as SEMANTICS 6 warns for rtamt) give
//! ours for `phi until[a,b] (phi && psi)`. rtamt 0.4.10's discrete-time
//! offline evaluator in fact takes `phi` on `[i, l)` too: the cross-check
//! (`tests/rtamt.rs`) agrees exactly on both `F3` of BENCH.md and its
//! `phi && psi` variant, which differ on that trace.
//!
//! **Intervals.** After a prefix, the interval of a position is the same
//! table in interval arithmetic (`min`, `max` and negation are monotone, so
//! lower bounds come from lower bounds and upper from upper, negation
//! swapping them), with `[-∞, +∞]` for every position of an open window
//! that is not observed yet: an open `eventually` has `hi = +∞`, an open
//! `always` has `lo = -∞`, an open `until` has `hi` at least
//! `min phi[i .. k]`. Decided values are points; the open positions of each
//! node are those after its last final one, at most a horizon's worth, and
//! [`RobustnessMonitor::open_bounds`] computes their intervals on demand,
//! node by node, with work linear in what it returns and, in the two
//! common cases below, no allocation once the caller's buffer
//! ([`RobustnessMonitor::open_bounds_into`]) has grown: each node's
//! intervals are built in that buffer right after its operands', which
//! serve as scratch. When a window starts at `a = 0` and
//! holds every observation from the first open position on (the usual
//! case), its aggregates are suffix aggregates: one backward pass in place,
//! no deque; for `until` the suffix form is the recurrence
//! `G_i = max(psi_i, min(phi_i, G_{i+1}))`. When some open positions'
//! windows are already closed (an `always[0,50]` over an `eventually`
//! whose values are not final yet, say), and they all hold their last
//! position `c`, each aggregate is that of `[i, c]` (a backward pass)
//! joined with that of the rest of its window (a forward pass); otherwise
//! (windows from `a > 0`, say) a sliding window with monotone deques. The intervals only narrow as
//! observations come, a position's interval is a point once
//! `t_k - t_i >= H(phi)` (often sooner), and `finish()` closes every
//! window. A property test checks every interval against the table
//! recomputed from scratch on the prefix (`tests/robustness.rs`).
//!
//! **One window over one proposition.** `eventually[0,b] p` and
//! `always[0,b] p`, the commonest leaves, take a lean path of their own
//! (recognised from the compiled nodes, whatever the names): each
//! observation closes the windows that end before it, joins the deque,
//! then closes those that end exactly at it, with no walk over the nodes.
//! Its open intervals, like those of any `[0,b]` window whose operand is
//! decided up to the last observation (a proposition, say), are read off
//! the deque in one forward pass: its candidates are the suffix maxima (or
//! minima) of the open positions, and every open position's aggregate so
//! far is the suffix one. The lean path keeps the
//! general path's state, so `finish` and the rest are shared, and a
//! property test checks that it hands out the same values, intervals and
//! memory as the general path (`online.rs`). Decided values are handed out
//! from the root's buffer without a copy and forgotten at the next call.
//!
//! **Memory.** Each node keeps its final values only from the first position
//! its parent's open window still needs, and the time stamps from the first
//! undecided position of any temporal node: at most a horizon's worth of
//! observations ([`RobustnessMonitor::retained`]), each in one vector
//! whose forgotten front is dropped once it is as long as what is kept
//! (amortized O(1) per value, room a few times the horizon, and every range
//! of positions one slice).
//!
//! No crate is used for the sliding windows: the two small structures
//! (a monotone deque, a two-stack queue of clamps) are a few dozen lines,
//! and the clamp composition of `until` is specific to this semantics.

mod compile;
mod offline;
mod online;
mod reward;
mod window;

pub use offline::{signal, signal_of_values};
pub use online::{OpenBounds, Points, RobustnessMonitor};
pub use reward::{LeafRobustness, Outcome, Reward, RewardError, RewardStep, Shaping, ShapingValue};

use crate::props::BuildError;
use crate::trace::ObservationError;

/// A robustness interval `[lo, hi]` (bounds may be infinite).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Bounds {
    /// The least value the robustness can still take.
    pub lo: f64,
    /// The greatest value the robustness can still take.
    pub hi: f64,
}

impl Bounds {
    /// Nothing known: `[-∞, +∞]`.
    pub const UNKNOWN: Bounds = Bounds { lo: f64::NEG_INFINITY, hi: f64::INFINITY };

    /// The interval `[v, v]`.
    pub fn point(v: f64) -> Bounds {
        Bounds { lo: v, hi: v }
    }

    /// `true` if `lo == hi`.
    pub fn is_point(&self) -> bool {
        self.lo == self.hi
    }

    /// `true` if `v` lies in the interval.
    pub fn contains(&self, v: f64) -> bool {
        self.lo <= v && v <= self.hi
    }
}

/// Why a robustness computation failed.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum RobustnessError {
    /// A proposition has no function.
    #[error(transparent)]
    Build(#[from] BuildError),
    /// A bad time stamp.
    #[error(transparent)]
    Observation(#[from] ObservationError),
    /// The robustness values given do not match the propositions.
    #[error("expected {expected} robustness values, got {got}")]
    Shape {
        /// How many values were expected.
        expected: usize,
        /// How many were given.
        got: usize,
    },
}
