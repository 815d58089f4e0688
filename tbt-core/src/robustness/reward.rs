//! The tree reward of the paper's pick-and-place task (Sec. 6.2,
//! SEMANTICS.md 6 last paragraph).
//!
//! The tree is executed as the [`Monitor`](crate::Monitor) executes it. At each observation
//! the **active leaf** is the action leaf running after the observation (or,
//! if none runs any more, the one that decided at it); the reward is that
//! leaf's robustness at its start position, on the observations from its
//! start to now. A leaf that decides `F` ends the episode with failure and a
//! reward `<= 0`; the root deciding `S` ends it with success.
//!
//! **Shaping choices** ([`Shaping`], all documented defaults are the paper's
//! scheme):
//!
//! * which number of the robustness interval is the reward
//!   ([`ShapingValue`]): by default [`ShapingValue::Closed`], the robustness
//!   of the partial episode as if it ended now (what the paper computes with
//!   rtamt on the trace so far); or the interval's lower or upper bound, or
//!   its middle;
//! * `scale` (default `1`), a factor on that value;
//! * `leaf_bonus` (default `0`): added once per action leaf that has
//!   succeeded so far in the episode, so that progress along a Sequence
//!   is not undone by the next leaf's first, low, values;
//! * `success_bonus` / `failure_penalty` (default `0`): added to / taken
//!   from the reward of the step that ends the episode; on failure the
//!   reward is `min(value, 0) - failure_penalty`, so it is never positive;
//! * `clip` (default none): rewards are clipped to `[-clip, clip]` (Boolean
//!   propositions give `±∞`);
//! * `end_on_leaf_failure` (default `true`): a failing leaf ends the episode
//!   even where the tree could recover (a Selector); with `false` only the
//!   root's decision ends it.
//!
//! When several action leaves run at once (a Parallel), the active one is
//! the one with the least reward (ties: the first in pre-order). When none
//! runs after the observation, it is the leaf that failed at it, else the
//! last (in pre-order) that decided at it: in a Sequence, the one whose
//! success completed the cascade.
//!
//! ```
//! use tbt_core::{Formula, Node, Props, Tree};
//! use tbt_core::props::Comparison::{Ge, Le};
//! use tbt_core::robustness::{Outcome, Reward};
//! struct Arm { x: f64, grip: f64 }
//! let ev = |p: &str| Formula::eventually(0.0, 10.0, Formula::prop(p)).unwrap();
//! let tree = Tree::new(Node::sequence([
//!     Node::action(ev("at_cube")).label("reach"),
//!     Node::action(ev("closed")).label("grasp"),
//! ])).unwrap();
//! let props = Props::new()
//!     .with_comparison("at_cube", |a: &Arm| a.x, Ge, |_: &Arm| 1.0)
//!     .with_comparison("closed", |a: &Arm| a.grip, Le, |_: &Arm| 0.1);
//! let mut reward = Reward::new(tree, props).unwrap();
//! let reach = reward.tree().find("reach").unwrap();
//! let grasp = reward.tree().find("grasp").unwrap();
//! let r = reward.step(0.0, &Arm { x: 0.5, grip: 1.0 }).unwrap();
//! assert_eq!((r.reward, r.active, r.outcome), (-0.5, Some(reach), None));
//! // The cube is reached: `grasp` starts at the same observation.
//! let r = reward.step(1.0, &Arm { x: 1.0, grip: 0.6 }).unwrap();
//! assert_eq!((r.reward, r.active), (-0.5, Some(grasp)));
//! let r = reward.step(2.0, &Arm { x: 1.0, grip: 0.05 }).unwrap();
//! assert_eq!(r.outcome, Some(Outcome::Success));
//! assert!((r.reward - 0.05).abs() < 1e-12);
//! ```

use std::sync::Arc;

use super::{Bounds, RobustnessMonitor};
use crate::execute::Executor;
use crate::formula::Formula;
use crate::props::{BoundProps, BuildError, Props};
use crate::status::NodeStatus;
use crate::ternary::Ternary;
use crate::trace::ObservationError;
use crate::tree::{NodeId, NodeKind, Tree};

/// How an episode ended.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Outcome {
    /// The root decided `S`.
    Success,
    /// An action leaf (or the root) decided `F`.
    Failure,
}

/// Which number of a robustness interval is the reward.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Default)]
pub enum ShapingValue {
    /// The value if the episode ended now (windows closed): the robustness
    /// of the partial episode, the paper's reward.
    #[default]
    Closed,
    /// The interval's lower bound (pessimistic).
    Lower,
    /// The interval's upper bound (optimistic).
    Upper,
    /// The middle of the interval when both bounds are finite, else the
    /// finite bound, else `0`.
    Middle,
}

/// The documented shaping choices of [`Reward`] (see the module docs).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Shaping {
    /// Which number of the interval is the reward.
    pub value: ShapingValue,
    /// Factor on the value.
    pub scale: f64,
    /// Added once per action leaf that has succeeded in the episode.
    pub leaf_bonus: f64,
    /// Added to the reward of the step that ends the episode with success.
    pub success_bonus: f64,
    /// Taken from the reward of the step that ends the episode with failure.
    pub failure_penalty: f64,
    /// Rewards are clipped to `[-clip, clip]` when set.
    pub clip: Option<f64>,
    /// A failing action leaf ends the episode (SEMANTICS.md 6).
    pub end_on_leaf_failure: bool,
}

impl Default for Shaping {
    /// The paper's scheme: the partial-episode robustness of the active
    /// leaf, unscaled, no bonus, no clipping.
    fn default() -> Shaping {
        Shaping {
            value: ShapingValue::Closed,
            scale: 1.0,
            leaf_bonus: 0.0,
            success_bonus: 0.0,
            failure_penalty: 0.0,
            clip: None,
            end_on_leaf_failure: true,
        }
    }
}

/// The reward of one observation.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RewardStep {
    /// The reward.
    pub reward: f64,
    /// The active action leaf, if any.
    pub active: Option<NodeId>,
    /// Its robustness interval at its start position.
    pub bounds: Option<Bounds>,
    /// `Some` when this observation ended the episode.
    pub outcome: Option<Outcome>,
}

/// One action leaf's robustness at its (latest) start position.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LeafRobustness {
    /// The action leaf.
    pub node: NodeId,
    /// Its start position (of its latest attempt), `None` if it never started.
    pub start: Option<usize>,
    /// `ρ(phi, start)` once decided (always after [`Reward::finish`]).
    pub rho: Option<f64>,
    /// Its robustness interval at its start, on the observations it saw.
    pub bounds: Option<Bounds>,
    /// Its robustness at its start on the observations it saw, as if they
    /// ended there (windows closed): `rho` once decided, else the value of
    /// [`ShapingValue::Closed`]; `None` if it never started.
    pub closed: Option<f64>,
}

/// Why a reward step was refused.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum RewardError {
    /// A bad time stamp; nothing changed.
    #[error(transparent)]
    Observation(#[from] ObservationError),
    /// The episode has ended; start a new one with [`Reward::reset`].
    #[error("the episode ended with {0:?}; reset the reward for a new episode")]
    Ended(Outcome),
}

/// One action leaf and the robustness monitor of its current start.
struct Leaf<S: ?Sized> {
    node: NodeId,
    formula: Formula,
    run: Option<LeafRun<S>>,
}

struct LeafRun<S: ?Sized> {
    start: usize,
    monitor: RobustnessMonitor<S>,
    /// `ρ(phi, start)` once decided.
    value: Option<f64>,
}

/// The reward of a tree during an episode (see the module docs).
pub struct Reward<S: ?Sized> {
    monitor: Executor,
    fresh: Executor,
    bound: BoundProps<S>,
    valuation: Vec<bool>,
    props: Props<S>,
    leaves: Vec<Leaf<S>>,
    shaping: Shaping,
    ended: Option<Outcome>,
}

impl<S: ?Sized> std::fmt::Debug for Reward<S> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Reward").field("observed", &self.monitor.len()).field("ended", &self.ended).finish()
    }
}

impl<S: ?Sized> Reward<S> {
    /// The reward of `tree` with the robustness of its propositions from
    /// `props`, with the default [`Shaping`].
    pub fn new(tree: impl Into<Arc<Tree>>, props: Props<S>) -> Result<Reward<S>, BuildError> {
        let tree = tree.into();
        let bound = props.bind(tree.props())?;
        let monitor = Executor::new(Arc::clone(&tree));
        let leaves = tree
            .iter()
            .filter_map(|(id, n)| match n.kind() {
                NodeKind::Action(f) => Some(Leaf { node: id, formula: f.clone(), run: None }),
                _ => None,
            })
            .collect();
        Ok(Reward {
            fresh: monitor.clone(),
            monitor,
            valuation: vec![false; bound.len()],
            bound,
            props,
            leaves,
            shaping: Shaping::default(),
            ended: None,
        })
    }

    /// The same with other shaping choices.
    #[must_use]
    pub fn with_shaping(mut self, shaping: Shaping) -> Reward<S> {
        self.shaping = shaping;
        self
    }

    /// The shaping choices.
    pub fn shaping(&self) -> &Shaping {
        &self.shaping
    }

    /// The tree.
    pub fn tree(&self) -> &Tree {
        self.monitor.tree()
    }

    /// The status of `node` in the episode's execution of the tree.
    ///
    /// # Panics
    /// If `node` is not a node of the tree.
    pub fn status(&self, node: NodeId) -> NodeStatus {
        self.monitor.status(node)
    }

    /// Number of observations of the episode.
    pub fn len(&self) -> usize {
        self.monitor.len()
    }

    /// `true` before the episode's first observation.
    pub fn is_empty(&self) -> bool {
        self.monitor.len() == 0
    }

    /// How the episode ended, if it did.
    pub fn outcome(&self) -> Option<Outcome> {
        self.ended
    }

    /// Every action leaf's robustness at its start position, in pre-order.
    pub fn leaves(&self) -> Vec<LeafRobustness> {
        self.leaves
            .iter()
            .map(|leaf| match &leaf.run {
                None => LeafRobustness { node: leaf.node, start: None, rho: None, bounds: None, closed: None },
                Some(run) => LeafRobustness {
                    node: leaf.node,
                    start: Some(run.start),
                    rho: run.value,
                    bounds: Some(Self::leaf_bounds(run, ShapingValue::Lower).0),
                    closed: Some(Self::leaf_bounds(run, ShapingValue::Closed).1),
                },
            })
            .collect()
    }

    /// Starts a new episode.
    pub fn reset(&mut self) {
        self.monitor = self.fresh.clone();
        for leaf in &mut self.leaves {
            leaf.run = None;
        }
        self.ended = None;
    }

    /// Observes `state` at `t` and returns the reward. Bad time stamps are
    /// refused and change nothing; so is any step after the episode ended.
    pub fn step(&mut self, t: f64, state: &S) -> Result<RewardStep, RewardError> {
        if let Some(o) = self.ended {
            return Err(RewardError::Ended(o));
        }
        self.monitor.check(t)?;
        self.bound.eval(state, &mut self.valuation);
        let verdict = self.monitor.step_checked(t, &self.valuation);
        let k = self.monitor.len() - 1;
        for leaf in &mut self.leaves {
            let status = self.monitor.status(leaf.node);
            let (start, sees_k) = match status {
                NodeStatus::Idle => continue,
                NodeStatus::Running { since } => (since, true),
                NodeStatus::Done { start, at, .. } | NodeStatus::Halted { start, at } => (start, at == k),
            };
            if leaf.run.as_ref().is_none_or(|r| r.start != start) {
                let monitor = RobustnessMonitor::new(&leaf.formula, self.props.clone())
                    .expect("the tree monitor was built from the same propositions");
                leaf.run = Some(LeafRun { start, monitor, value: None });
            }
            let run = leaf.run.as_mut().expect("just set");
            if sees_k && run.monitor.last_time().is_none_or(|last| last < t) {
                let points = run.monitor.step(t, state).expect("the tree monitor accepted the time stamp");
                if points.first == 0 && !points.values.is_empty() {
                    run.value = Some(points.values[0]);
                }
            }
        }
        let outcome = match verdict.value {
            Ternary::Success => Some(Outcome::Success),
            Ternary::Failure => Some(Outcome::Failure),
            Ternary::Running => None,
        };
        Ok(self.reward_at(k, outcome, false))
    }

    /// Declares that the episode ends here (SEMANTICS.md 4.2): the tree is
    /// closed and the reward computed on closed windows. `None` if the
    /// episode had already ended or is empty.
    pub fn finish(&mut self) -> Option<RewardStep> {
        if self.ended.is_some() || self.monitor.len() == 0 {
            return None;
        }
        let k = self.monitor.len() - 1;
        let verdict = self.monitor.finish();
        for leaf in &mut self.leaves {
            if let Some(run) = &mut leaf.run {
                let points = run.monitor.finish();
                if points.first == 0 && !points.values.is_empty() {
                    run.value = Some(points.values[0]);
                }
            }
        }
        let outcome = match verdict.value {
            Ternary::Success => Some(Outcome::Success),
            _ => Some(Outcome::Failure),
        };
        Some(self.reward_at(k, outcome, true))
    }

    fn leaf_bounds(run: &LeafRun<S>, value: ShapingValue) -> (Bounds, f64) {
        if let Some(v) = run.value {
            return (Bounds::point(v), v);
        }
        let b = run.monitor.open_bounds().bounds.first().copied().unwrap_or(Bounds::UNKNOWN);
        let v = match value {
            ShapingValue::Closed => run.monitor.closed_values().1.first().copied().unwrap_or(f64::NEG_INFINITY),
            ShapingValue::Lower => b.lo,
            ShapingValue::Upper => b.hi,
            ShapingValue::Middle => match (b.lo.is_finite(), b.hi.is_finite()) {
                (true, true) => 0.5 * (b.lo + b.hi),
                (true, false) => b.lo,
                (false, true) => b.hi,
                (false, false) => 0.0,
            },
        };
        (b, v)
    }

    fn reward_at(&mut self, k: usize, root: Option<Outcome>, closing: bool) -> RewardStep {
        let sh = self.shaping;
        let mut running: Vec<(usize, Bounds, f64)> = Vec::new();
        let mut decided: Vec<(usize, Bounds, f64, Ternary)> = Vec::new();
        for (j, leaf) in self.leaves.iter().enumerate() {
            let Some(run) = &leaf.run else { continue };
            let status = self.monitor.status(leaf.node);
            match status {
                NodeStatus::Running { .. } if !closing => {
                    let (b, v) = Self::leaf_bounds(run, sh.value);
                    running.push((j, b, v));
                }
                NodeStatus::Done { value, at, .. } if at == k => {
                    let (b, v) = Self::leaf_bounds(run, sh.value);
                    decided.push((j, b, v, value));
                }
                _ => {}
            }
        }
        let failed = decided.iter().find(|d| d.3 == Ternary::Failure).copied();
        let mut outcome = root;
        if outcome.is_none() && sh.end_on_leaf_failure && failed.is_some() {
            outcome = Some(Outcome::Failure);
        }
        let pick = |xs: &[(usize, Bounds, f64)]| xs.iter().copied().min_by(|a, b| a.2.total_cmp(&b.2));
        let chosen = match (outcome, failed) {
            (Some(Outcome::Failure), Some(f)) => Some((f.0, f.1, f.2)),
            _ => pick(&running).or_else(|| decided.last().map(|d| (d.0, d.1, d.2))),
        };
        let successes = self
            .leaves
            .iter()
            .filter(|l| matches!(self.monitor.status(l.node), NodeStatus::Done { value: Ternary::Success, .. }))
            .count();
        let value = chosen.map_or(0.0, |c| c.2) * sh.scale;
        let mut reward = value + sh.leaf_bonus * successes as f64;
        match outcome {
            Some(Outcome::Success) => reward += sh.success_bonus,
            Some(Outcome::Failure) => reward = value.min(0.0) - sh.failure_penalty,
            None => {}
        }
        if let Some(c) = sh.clip {
            reward = reward.clamp(-c.abs(), c.abs());
        }
        self.ended = outcome;
        RewardStep { reward, active: chosen.map(|c| self.leaves[c.0].node), bounds: chosen.map(|c| c.1), outcome }
    }
}
