//! Online monitors: the tree monitor ([`Monitor`]) and the signal monitor of
//! one formula ([`SignalMonitor`]).
//!
//! Both see a trace one observation at a time, refuse bad time stamps without
//! changing anything, and keep only the observations inside the horizon.
//! Inside, `crate::engine` evaluates formulas incrementally (its module docs
//! explain the algorithms) and `crate::execute` runs the tree greedily.

use std::fmt;
use std::sync::Arc;

use crate::engine::Engine;
use crate::formula::Formula;
pub use crate::props::BuildError;
use crate::props::{BoundProps, Props};
use crate::ternary::Ternary;
use crate::trace::{ObservationError, check_time};
use crate::tree::{NodeId, Tree};

use crate::execute::Executor;
pub use crate::status::{NodeStatus, Verdict};
use crate::status::{Run, Snapshot};

/// The online monitor of a tree over states of type `S`.
///
/// ```
/// use tbt_core::{Formula, Monitor, Node, Props, Ternary, Tree};
/// struct Robot { x: f64 }
/// let reach = Formula::eventually(0.0, 3.0, Formula::prop("there")).unwrap();
/// let tree = Tree::new(Node::action(reach).label("reach")).unwrap();
/// let props = Props::new().with("there", |r: &Robot| r.x >= 1.0);
/// let mut m = Monitor::new(tree, props).unwrap();
/// assert_eq!(m.step(0.0, &Robot { x: 0.0 }).unwrap().value, Ternary::Running);
/// let v = m.step(1.0, &Robot { x: 1.0 }).unwrap();
/// assert_eq!((v.value, v.at), (Ternary::Success, Some(1)));
/// // Bad time stamps are refused and change nothing.
/// assert!(m.step(0.5, &Robot { x: 0.0 }).is_err());
/// assert_eq!(m.len(), 2);
/// ```
pub struct Monitor<S: ?Sized> {
    exec: Executor,
    props: BoundProps<S>,
    scratch: Vec<bool>,
}

impl<S: ?Sized> Clone for Monitor<S> {
    fn clone(&self) -> Self {
        Monitor { exec: self.exec.clone(), props: self.props.clone(), scratch: self.scratch.clone() }
    }
}

impl<S: ?Sized> fmt::Debug for Monitor<S> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.debug_struct("Monitor").field("observed", &self.len()).field("verdict", &self.verdict()).finish()
    }
}

impl<S: ?Sized> Monitor<S> {
    /// A monitor of `tree`, its propositions taken from `props` by name.
    pub fn new(tree: impl Into<Arc<Tree>>, props: Props<S>) -> Result<Monitor<S>, BuildError> {
        let tree = tree.into();
        let props = props.bind(tree.props())?;
        Ok(Monitor { scratch: vec![false; props.len()], exec: Executor::new(tree), props })
    }

    /// Observes `state` at time `t` and returns the root's verdict.
    ///
    /// A time stamp that is NaN, infinite, or not greater than the previous
    /// one, or any observation after [`Monitor::finish`], is refused; the
    /// monitor is then exactly as it was.
    pub fn step(&mut self, t: f64, state: &S) -> Result<Verdict, ObservationError> {
        self.exec.check(t)?;
        self.props.eval(state, &mut self.scratch);
        Ok(self.exec.step_checked(t, &self.scratch))
    }

    /// Declares that no observation follows (SEMANTICS.md 4.2): every running
    /// node is decided at the last position. Idempotent; on an empty trace it
    /// changes nothing.
    pub fn finish(&mut self) -> Verdict {
        self.exec.finish()
    }

    /// Observes every `(time, state)` of `trace`, then calls
    /// [`Monitor::finish`], and reports the [`Run`]: the verdict after every
    /// observation and the snapshots after the last one and after `finish()`.
    ///
    /// This is the whole-trace shape every engine accepts (as
    /// [`offline::run`](crate::offline::run) does). The first refused
    /// observation ends the run with its error; the monitor is then left as
    /// it was before that observation.
    ///
    /// ```
    /// use tbt_core::{Formula, Monitor, Node, Props, Ternary, Tree};
    /// let tree = Tree::new(Node::action(Formula::eventually(0.0, 2.0, Formula::prop("p")).unwrap())).unwrap();
    /// let mut m = Monitor::new(tree, Props::new().with("p", |s: &bool| *s)).unwrap();
    /// let run = m.run([(0.0, &false), (1.0, &false)]).unwrap();
    /// assert_eq!(run.last.verdict.value, Ternary::Running);
    /// // Ended after t = 1, the window [0, 2] saw no `p`.
    /// assert_eq!((run.finish.verdict.value, run.finish.verdict.at), (Ternary::Failure, Some(1)));
    /// ```
    pub fn run<'a>(&mut self, trace: impl IntoIterator<Item = (f64, &'a S)>) -> Result<Run, ObservationError>
    where
        S: 'a,
    {
        let mut verdicts = Vec::new();
        for (t, state) in trace {
            verdicts.push(self.step(t, state)?);
        }
        let last = Snapshot::new(self.verdict(), self.statuses());
        let verdict = self.finish();
        Ok(Run { verdicts, last, finish: Snapshot::new(verdict, self.statuses()) })
    }

    /// The root's verdict now.
    pub fn verdict(&self) -> Verdict {
        self.exec.verdict()
    }

    /// The status of `node`.
    ///
    /// # Panics
    /// If `node` is not a node of the tree.
    pub fn status(&self, node: NodeId) -> NodeStatus {
        self.exec.status(node)
    }

    /// Every node's status, in pre-order.
    pub fn statuses(&self) -> Vec<NodeStatus> {
        self.exec.tree().ids().map(|id| self.exec.status(id)).collect()
    }

    /// The tree.
    pub fn tree(&self) -> &Tree {
        self.exec.tree()
    }

    /// Number of observations accepted.
    pub fn len(&self) -> usize {
        self.exec.len()
    }

    /// `true` before the first observation.
    pub fn is_empty(&self) -> bool {
        self.exec.len() == 0
    }

    /// `true` after [`Monitor::finish`].
    pub fn is_finished(&self) -> bool {
        self.exec.is_finished()
    }

    /// The time stamp of the last accepted observation.
    pub fn last_time(&self) -> Option<f64> {
        self.exec.last_time()
    }
}

/// Values decided by one [`SignalMonitor`] call: `V(phi, i)` for the
/// positions `first .. first + values.len()`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Decided<'a> {
    /// Position of the first value.
    pub first: usize,
    /// The values, in position order (never `Running`).
    pub values: &'a [Ternary],
}

impl Decided<'_> {
    /// `(position, value)` pairs.
    pub fn iter(&self) -> impl Iterator<Item = (usize, Ternary)> + '_ {
        self.values.iter().enumerate().map(|(j, &v)| (self.first + j, v))
    }
}

/// The signal monitor of one formula: `V(phi, i)` for every position `i`,
/// each handed out, in position order, as soon as it and all before it are
/// decided (what STL monitors such as rtamt compute).
///
/// ```
/// use tbt_core::{Formula, Props, SignalMonitor, Ternary::*};
/// let f = Formula::eventually(0.0, 2.0, Formula::prop("p")).unwrap();
/// let mut m = SignalMonitor::new(&f, Props::new().with("p", |x: &bool| *x)).unwrap();
/// assert!(m.step(0.0, &false).unwrap().values.is_empty());
/// assert!(m.step(1.0, &false).unwrap().values.is_empty());
/// let d = m.step(2.0, &true).unwrap();
/// assert_eq!((d.first, d.values), (0, &[Success, Success, Success][..]));
/// ```
pub struct SignalMonitor<S: ?Sized> {
    engine: Engine,
    props: BoundProps<S>,
    names: Vec<String>,
    scratch: Vec<bool>,
    out: Vec<Ternary>,
    next: usize,
    last_time: Option<f64>,
    finished: bool,
}

impl<S: ?Sized> fmt::Debug for SignalMonitor<S> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.debug_struct("SignalMonitor").field("observed", &self.next).finish()
    }
}

impl<S: ?Sized> SignalMonitor<S> {
    /// A signal monitor of `formula`, its propositions taken from `props`.
    pub fn new(formula: &Formula, props: Props<S>) -> Result<SignalMonitor<S>, BuildError> {
        let names: Vec<String> = formula.props().into_iter().map(str::to_string).collect();
        let props = props.bind(&names)?;
        let index = |p: &str| names.iter().position(|n| n == p).expect("listed");
        let engine = Engine::new(formula, &index, false);
        Ok(SignalMonitor {
            engine,
            scratch: vec![false; names.len()],
            names,
            props,
            out: Vec::new(),
            next: 0,
            last_time: None,
            finished: false,
        })
    }

    /// The propositions, in the order the monitor evaluates them.
    pub fn props(&self) -> &[String] {
        &self.names
    }

    /// Observes `state` at `t`; returns the values decided by it. Bad time
    /// stamps are refused and change nothing.
    pub fn step(&mut self, t: f64, state: &S) -> Result<Decided<'_>, ObservationError> {
        if self.finished {
            return Err(ObservationError::Finished { position: self.next });
        }
        check_time(self.next, t, self.last_time)?;
        self.props.eval(state, &mut self.scratch);
        self.next += 1;
        self.last_time = Some(t);
        self.engine.step(t, &self.scratch);
        self.out.clear();
        let first = self.engine.drain_in_order(&mut self.out);
        Ok(Decided { first, values: &self.out })
    }

    /// Declares the trace complete: every remaining value is decided.
    /// Idempotent: a second call hands out nothing.
    pub fn finish(&mut self) -> Decided<'_> {
        self.out.clear();
        if self.finished {
            return Decided { first: self.next, values: &self.out };
        }
        self.finished = true;
        self.engine.close();
        let first = self.engine.drain_in_order(&mut self.out);
        Decided { first, values: &self.out }
    }

    /// Number of observations accepted.
    pub fn len(&self) -> usize {
        self.next
    }

    /// `true` before the first observation.
    pub fn is_empty(&self) -> bool {
        self.next == 0
    }

    /// Number of observations the monitor still needs: those inside the
    /// horizon of an undecided position (bounded by the horizon).
    pub fn retained(&self) -> usize {
        self.engine.retained()
    }

    /// Number of observations the monitor has memory for: its buffers grow by
    /// doubling, so this stays below four times the largest
    /// [`retained`](SignalMonitor::retained) seen (and at least 16).
    pub fn capacity(&self) -> usize {
        self.engine.capacity()
    }
}
