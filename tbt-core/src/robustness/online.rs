//! The online robustness monitor: intervals of open positions, decided
//! points in position order.

use std::collections::VecDeque;
use std::fmt;

use super::compile::{Compiled, Op};
use super::window::{Clamp, ClampQueue, MonoDeque};
use super::{Bounds, RobustnessError};
use crate::formula::{Formula, Interval};
use crate::props::{BoundProps, BuildError, Props};
use crate::time::{diff_ge, diff_gt, diff_le, diff_lt};
use crate::trace::{ObservationError, check_time};

/// Robustness values decided by one [`RobustnessMonitor`] call: `ρ(phi, i)`
/// for the positions `first .. first + values.len()`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Points<'a> {
    /// Position of the first value.
    pub first: usize,
    /// The values, in position order.
    pub values: &'a [f64],
}

impl Points<'_> {
    /// `(position, value)` pairs.
    pub fn iter(&self) -> impl Iterator<Item = (usize, f64)> + '_ {
        self.values.iter().enumerate().map(|(j, &v)| (self.first + j, v))
    }
}

/// The robustness intervals of the positions still open:
/// `bounds[j]` is the interval of position `first + j`.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct OpenBounds {
    /// The first open position (every position before it is decided).
    pub first: usize,
    /// One interval per open position, up to the last observation.
    pub bounds: Vec<Bounds>,
}

/// The final values of one node for the positions `base .. base + vals.len()`.
#[derive(Clone, Debug, Default)]
struct Buffer {
    base: usize,
    vals: VecDeque<f64>,
}

impl Buffer {
    #[inline]
    fn done(&self) -> usize {
        self.base + self.vals.len()
    }
    #[inline]
    fn get(&self, l: usize) -> f64 {
        self.vals[l - self.base]
    }
    #[inline]
    fn push(&mut self, v: f64) {
        self.vals.push_back(v);
    }
    /// Forgets the positions below `keep`.
    fn trim(&mut self, keep: usize) {
        let drop = keep.saturating_sub(self.base).min(self.vals.len());
        for _ in 0..drop {
            self.vals.pop_front();
        }
        self.base += drop;
    }
}

/// Incremental state of a temporal node.
#[derive(Clone, Debug)]
enum State {
    Pointwise,
    /// `eventually` / `always`: `next` is the first undecided position,
    /// `lo` the first position of its window (among those observed), `hi`
    /// the next child position to push into `deque`.
    Window {
        next: usize,
        lo: usize,
        hi: usize,
        deque: MonoDeque,
    },
    /// `until`: as above, plus `before` (min of `phi` on `[next, lo)`, its
    /// pushes up to `pushed`) and `clamps` (the window's clamps).
    Until {
        next: usize,
        lo: usize,
        hi: usize,
        pushed: usize,
        before: MonoDeque,
        clamps: ClampQueue,
    },
}

/// The online robustness monitor of one formula (SEMANTICS.md 6).
///
/// After each observation, [`open_bounds`](RobustnessMonitor::open_bounds)
/// gives the interval `[lo, hi]` of every position still open; the values of
/// positions that became final are handed out by
/// [`step`](RobustnessMonitor::step), in position order, as soon as they are
/// (a position is final once every observation its value depends on has been
/// seen, at the latest when `t_k - t_i >= H(phi)`). Memory is bounded by the
/// horizon.
///
/// ```
/// use tbt_core::{Formula, Props, robustness::{Bounds, RobustnessMonitor}};
/// use tbt_core::props::Comparison::Ge;
/// let f = Formula::eventually(0.0, 2.0, Formula::prop("high")).unwrap();
/// let props = Props::new().with_comparison("high", |x: &f64| *x, Ge, |_: &f64| 1.0);
/// let mut m = RobustnessMonitor::new(&f, props).unwrap();
/// assert!(m.step(0.0, &0.0).unwrap().values.is_empty());
/// m.step(1.0, &3.0).unwrap();
/// // Position 0: the window [0, 2] has seen -1 and 2; a later value may be larger.
/// assert_eq!(m.open_bounds().bounds[0], Bounds { lo: 2.0, hi: f64::INFINITY });
/// let d = m.step(2.0, &0.5).unwrap();
/// assert_eq!((d.first, d.values), (0, &[2.0][..]));
/// let d = m.finish();
/// assert_eq!((d.first, d.values), (1, &[2.0, -0.5][..]));
/// ```
pub struct RobustnessMonitor<S: ?Sized> {
    compiled: Compiled,
    props: BoundProps<S>,
    states: Vec<State>,
    bufs: Vec<Buffer>,
    /// The parent of each node (the root has none).
    parent: Vec<Option<usize>>,
    times: Buffer,
    scratch: Vec<f64>,
    out: Vec<f64>,
    len: usize,
    finished: bool,
}

impl<S: ?Sized> fmt::Debug for RobustnessMonitor<S> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.debug_struct("RobustnessMonitor").field("observed", &self.len).field("decided", &self.decided()).finish()
    }
}

impl<S: ?Sized> Clone for RobustnessMonitor<S> {
    fn clone(&self) -> Self {
        RobustnessMonitor {
            compiled: self.compiled.clone(),
            props: self.props.clone(),
            states: self.states.clone(),
            bufs: self.bufs.clone(),
            parent: self.parent.clone(),
            times: self.times.clone(),
            scratch: self.scratch.clone(),
            out: self.out.clone(),
            len: self.len,
            finished: self.finished,
        }
    }
}

impl<S: ?Sized> RobustnessMonitor<S> {
    /// A monitor of `formula`, the robustness of its propositions taken from
    /// `props` (a proposition without a robustness function is Boolean, `±∞`).
    pub fn new(formula: &Formula, props: Props<S>) -> Result<RobustnessMonitor<S>, BuildError> {
        let compiled = Compiled::new(formula);
        let props = props.bind(&compiled.names)?;
        let mut parent = vec![None; compiled.ops.len()];
        let states = compiled
            .ops
            .iter()
            .enumerate()
            .map(|(j, op)| {
                let kids: Vec<usize> = match op {
                    Op::Const(_) | Op::Prop(_) => vec![],
                    Op::Not(a) | Op::Window { child: a, .. } => vec![*a],
                    Op::Junction { parts, .. } => parts.clone(),
                    Op::Until { phi, psi, .. } => vec![*phi, *psi],
                };
                for k in kids {
                    parent[k] = Some(j);
                }
                match op {
                    Op::Window { max, .. } => State::Window { next: 0, lo: 0, hi: 0, deque: MonoDeque::new(*max) },
                    Op::Until { .. } => State::Until {
                        next: 0,
                        lo: 0,
                        hi: 0,
                        pushed: 0,
                        before: MonoDeque::new(false),
                        clamps: ClampQueue::new(),
                    },
                    _ => State::Pointwise,
                }
            })
            .collect();
        Ok(RobustnessMonitor {
            bufs: vec![Buffer::default(); compiled.ops.len()],
            scratch: vec![0.0; compiled.names.len()],
            compiled,
            props,
            states,
            parent,
            times: Buffer::default(),
            out: Vec::new(),
            len: 0,
            finished: false,
        })
    }

    /// The propositions, in the order [`step_robustness`](RobustnessMonitor::step_robustness) takes them.
    pub fn props(&self) -> &[String] {
        &self.compiled.names
    }

    /// Observes `state` at `t`; returns the values it decided. Bad time
    /// stamps are refused and change nothing.
    pub fn step(&mut self, t: f64, state: &S) -> Result<Points<'_>, ObservationError> {
        self.check(t)?;
        let mut row = std::mem::take(&mut self.scratch);
        self.props.eval_robustness(state, &mut row);
        self.advance(t, &row);
        self.scratch = row;
        Ok(self.emit())
    }

    /// Observes, at `t`, the robustness of every proposition (in the order
    /// of [`props`](RobustnessMonitor::props)); returns the values it decided.
    pub fn step_robustness(&mut self, t: f64, robustness: &[f64]) -> Result<Points<'_>, RobustnessError> {
        if robustness.len() != self.compiled.names.len() {
            return Err(RobustnessError::Shape { expected: self.compiled.names.len(), got: robustness.len() });
        }
        self.check(t)?;
        self.advance(t, robustness);
        Ok(self.emit())
    }

    fn check(&self, t: f64) -> Result<(), ObservationError> {
        if self.finished {
            return Err(ObservationError::Finished { position: self.len });
        }
        check_time(self.len, t, self.last_time())
    }

    /// Declares the trace complete: every remaining value is decided and
    /// handed out. Idempotent: a second call hands out nothing.
    pub fn finish(&mut self) -> Points<'_> {
        if self.finished {
            self.out.clear();
            return Points { first: self.decided(), values: &self.out };
        }
        self.finished = true;
        self.update();
        self.emit()
    }

    /// The time stamp of the last observation.
    pub fn last_time(&self) -> Option<f64> {
        self.times.vals.back().copied()
    }

    /// Number of observations accepted.
    pub fn len(&self) -> usize {
        self.len
    }

    /// `true` before the first observation.
    pub fn is_empty(&self) -> bool {
        self.len == 0
    }

    /// `true` after [`finish`](RobustnessMonitor::finish).
    pub fn is_finished(&self) -> bool {
        self.finished
    }

    /// Number of positions whose value is decided (and was handed out).
    pub fn decided(&self) -> usize {
        self.bufs[self.compiled.root()].done()
    }

    /// Number of observations the monitor still holds: the oldest value or
    /// time stamp it keeps is this many positions back (bounded by the
    /// horizon).
    pub fn retained(&self) -> usize {
        let oldest = self.bufs.iter().map(|b| b.base).chain([self.times.base]).min().unwrap_or(0);
        self.len - oldest.min(self.len)
    }

    /// Number of values the monitor has memory for in its largest buffer
    /// (buffers grow by doubling and never shrink).
    pub fn capacity(&self) -> usize {
        self.bufs.iter().map(|b| b.vals.capacity()).chain([self.times.vals.capacity()]).max().unwrap_or(0)
    }

    #[inline]
    fn time(&self, l: usize) -> f64 {
        self.times.get(l)
    }

    fn advance(&mut self, t: f64, robustness: &[f64]) {
        self.times.push(t);
        self.len += 1;
        for (j, op) in self.compiled.ops.iter().enumerate() {
            match op {
                Op::Const(v) => self.bufs[j].push(*v),
                Op::Prop(p) => self.bufs[j].push(robustness[*p]),
                _ => {}
            }
        }
        self.update();
    }

    /// Decides what can be decided, node by node in post-order, then forgets
    /// what no node needs any more.
    fn update(&mut self) {
        let n = self.len;
        let finished = self.finished;
        for j in 0..self.compiled.ops.len() {
            let (done, rest) = self.bufs.split_at_mut(j);
            let out = &mut rest[0];
            match &self.compiled.ops[j] {
                Op::Const(_) | Op::Prop(_) => {}
                Op::Not(a) => {
                    let a = &done[*a];
                    for l in out.done()..a.done() {
                        out.push(-a.get(l));
                    }
                }
                Op::Junction { and, parts } => {
                    let upto = parts.iter().map(|&p| done[p].done()).min().unwrap_or(n);
                    for l in out.done()..upto {
                        let vals = parts.iter().map(|&p| done[p].get(l));
                        out.push(if *and {
                            vals.fold(f64::INFINITY, f64::min)
                        } else {
                            vals.fold(f64::NEG_INFINITY, f64::max)
                        });
                    }
                }
                Op::Window { max, iv, child } => {
                    let State::Window { next, lo, hi, deque } = &mut self.states[j] else { unreachable!() };
                    let child = &done[*child];
                    let empty = if *max { f64::NEG_INFINITY } else { f64::INFINITY };
                    let times = &self.times;
                    while *next < n {
                        let i = *next;
                        let ti = times.get(i);
                        *lo = (*lo).max(i);
                        while *lo < n && diff_lt(times.get(*lo), ti, iv.lo()) {
                            *lo += 1;
                        }
                        deque.pop_below(*lo);
                        *hi = (*hi).max(*lo);
                        while *hi < child.done() && diff_le(times.get(*hi), ti, iv.hi()) {
                            deque.push(*hi, child.get(*hi));
                            *hi += 1;
                        }
                        if !complete(times, *hi, n, ti, *iv, finished) {
                            break;
                        }
                        out.push(deque.get(empty));
                        *next += 1;
                    }
                }
                Op::Until { iv, phi, psi } => {
                    let State::Until { next, lo, hi, pushed, before, clamps } = &mut self.states[j] else {
                        unreachable!()
                    };
                    let (phi, psi) = (&done[*phi], &done[*psi]);
                    let ready = phi.done().min(psi.done());
                    let times = &self.times;
                    while *next < n {
                        let i = *next;
                        let ti = times.get(i);
                        *lo = (*lo).max(i);
                        while *lo < n && diff_lt(times.get(*lo), ti, iv.lo()) {
                            *lo += 1;
                        }
                        *pushed = (*pushed).max(i);
                        while *pushed < (*lo).min(phi.done()) {
                            before.push(*pushed, phi.get(*pushed));
                            *pushed += 1;
                        }
                        before.pop_below(i);
                        clamps.pop_below(*lo);
                        *hi = (*hi).max(*lo);
                        while *hi < ready && diff_le(times.get(*hi), ti, iv.hi()) {
                            clamps.push(*hi, Clamp { l: psi.get(*hi), h: phi.get(*hi) });
                            *hi += 1;
                        }
                        if !complete(times, *hi, n, ti, *iv, finished) {
                            break;
                        }
                        let v = if clamps.len() == 0 {
                            f64::NEG_INFINITY
                        } else {
                            before.get(f64::INFINITY).min(clamps.get().l)
                        };
                        out.push(v);
                        *next += 1;
                    }
                }
            }
        }
        self.forget();
    }

    /// Trims every buffer to what its parent (and [`open_bounds`]) still needs.
    fn forget(&mut self) {
        let mut keep_times = self.len;
        for j in 0..self.compiled.ops.len() {
            let keep = match self.parent[j] {
                None => self.bufs[j].done(),
                Some(p) => match (&self.compiled.ops[p], &self.states[p]) {
                    (Op::Window { .. }, State::Window { next, lo, .. }) => (*lo).max(*next),
                    (Op::Until { phi, .. }, State::Until { next, lo, .. }) => {
                        if *phi == j {
                            *next
                        } else {
                            (*lo).max(*next)
                        }
                    }
                    _ => self.bufs[p].done(),
                },
            };
            if let State::Window { next, .. } | State::Until { next, .. } = &self.states[j] {
                keep_times = keep_times.min(*next);
            }
            // The root's values are kept until handed out.
            if self.parent[j].is_some() {
                self.bufs[j].trim(keep);
            }
        }
        // The last time stamp is always kept (window tests against it).
        self.times.trim(keep_times.min(self.len.saturating_sub(1)));
    }

    /// Hands out the root's new values and forgets them.
    fn emit(&mut self) -> Points<'_> {
        let root = self.compiled.root();
        let buf = &mut self.bufs[root];
        self.out.clear();
        self.out.extend(buf.vals.iter());
        buf.vals.clear();
        let first = buf.base;
        buf.base += self.out.len();
        Points { first, values: &self.out }
    }

    /// The interval `[lo, hi]` of every position still open, after the last
    /// observation (computed on demand: one sliding-window pass over the
    /// open positions of each node).
    pub fn open_bounds(&self) -> OpenBounds {
        let mut bounds = Vec::new();
        let first = self.open_bounds_into(&mut bounds);
        OpenBounds { first, bounds }
    }

    /// [`open_bounds`](RobustnessMonitor::open_bounds) into a buffer the
    /// caller keeps (replacing its contents); returns the first open position.
    pub fn open_bounds_into(&self, bounds: &mut Vec<Bounds>) -> usize {
        let root = self.compiled.root();
        bounds.clear();
        self.open_into(root, self.finished, bounds);
        self.bufs[root].done()
    }

    /// What the open positions' values would be if the trace ended now
    /// (their values after [`finish`](RobustnessMonitor::finish), which lie
    /// inside their intervals): `values[j]` is position `first + j`'s.
    pub fn closed_values(&self) -> (usize, Vec<f64>) {
        let root = self.compiled.root();
        (self.bufs[root].done(), self.open_of(root, true).into_iter().map(|b| b.lo).collect())
    }

    /// The value at `l` of node `j` as an interval: a point if decided,
    /// else from `open` (the intervals of `j`'s open positions).
    fn at(&self, j: usize, open: &[Bounds], l: usize) -> Bounds {
        let b = &self.bufs[j];
        if l < b.done() { Bounds::point(b.get(l)) } else { open[l - b.done()] }
    }

    /// The intervals of node `j`'s open positions (`closed`: as if no
    /// observation followed).
    fn open_of(&self, j: usize, closed: bool) -> Vec<Bounds> {
        let mut out = Vec::new();
        self.open_into(j, closed, &mut out);
        out
    }

    /// `true` if the window `[t_i, t_i + b]` of every position from `first`
    /// on holds every observation from it on (`a = 0`, and the last
    /// observation is within `b` of `first`): then the window aggregates
    /// are suffix aggregates, computed in one backward pass.
    fn covers(&self, iv: Interval, first: usize) -> bool {
        iv.lo() == 0.0 && diff_le(self.time(self.len - 1), self.time(first), iv.hi())
    }

    /// Appends the intervals of node `j`'s open positions to `out`.
    fn open_into(&self, j: usize, closed: bool, out: &mut Vec<Bounds>) {
        let n = self.len;
        let first = self.bufs[j].done();
        if first >= n {
            return;
        }
        let base = out.len();
        let is_open = |i: usize, b: f64| !closed && !diff_ge(self.time(n - 1), self.time(i), b);
        match &self.compiled.ops[j] {
            Op::Const(_) | Op::Prop(_) => {}
            Op::Not(a) => {
                self.open_into(*a, closed, out);
                for b in &mut out[base..] {
                    *b = Bounds { lo: -b.hi, hi: -b.lo };
                }
            }
            Op::Junction { and, parts } => {
                // The operands' open intervals, one after the other in one buffer.
                let mut flat = Vec::new();
                let mut starts = Vec::with_capacity(parts.len() + 1);
                for &p in parts {
                    starts.push(flat.len());
                    self.open_into(p, closed, &mut flat);
                }
                starts.push(flat.len());
                out.extend((first..n).map(|l| {
                    let it = parts.iter().enumerate().map(|(k, &p)| self.at(p, &flat[starts[k]..starts[k + 1]], l));
                    if *and {
                        it.fold(Bounds::point(f64::INFINITY), |x, y| Bounds { lo: x.lo.min(y.lo), hi: x.hi.min(y.hi) })
                    } else {
                        it.fold(Bounds::point(f64::NEG_INFINITY), |x, y| Bounds {
                            lo: x.lo.max(y.lo),
                            hi: x.hi.max(y.hi),
                        })
                    }
                }));
            }
            Op::Window { max, iv, child } => {
                let open = self.open_of(*child, closed);
                let empty = if *max { f64::NEG_INFINITY } else { f64::INFINITY };
                let finish = |l: f64, h: f64, open_now: bool| match (*max, open_now) {
                    (true, true) => Bounds { lo: l, hi: f64::INFINITY },
                    (false, true) => Bounds { lo: f64::NEG_INFINITY, hi: h },
                    _ => Bounds { lo: l, hi: h },
                };
                if self.covers(*iv, first) {
                    out.resize(base + (n - first), Bounds::UNKNOWN);
                    let (mut l, mut h) = (empty, empty);
                    for i in (first..n).rev() {
                        let b = self.at(*child, &open, i);
                        if *max {
                            l = l.max(b.lo);
                            h = h.max(b.hi);
                        } else {
                            l = l.min(b.lo);
                            h = h.min(b.hi);
                        }
                        out[base + i - first] = finish(l, h, is_open(i, iv.hi()));
                    }
                    return;
                }
                let (mut dlo, mut dhi) = (MonoDeque::new(*max), MonoDeque::new(*max));
                let (mut lo, mut hi) = (first, first);
                for i in first..n {
                    let ti = self.time(i);
                    while lo < n && diff_lt(self.time(lo), ti, iv.lo()) {
                        lo += 1;
                    }
                    dlo.pop_below(lo);
                    dhi.pop_below(lo);
                    hi = hi.max(lo);
                    while hi < n && diff_le(self.time(hi), ti, iv.hi()) {
                        let b = self.at(*child, &open, hi);
                        dlo.push(hi, b.lo);
                        dhi.push(hi, b.hi);
                        hi += 1;
                    }
                    out.push(finish(dlo.get(empty), dhi.get(empty), is_open(i, iv.hi())));
                }
            }
            Op::Until { iv, phi, psi } => {
                let (ophi, opsi) = (self.open_of(*phi, closed), self.open_of(*psi, closed));
                if self.covers(*iv, first) {
                    // G_i = max(psi_i, min(phi_i, G_{i+1})), G_n = -inf, for
                    // the lower and the upper bounds; the open term is the
                    // least upper bound of phi on [i, n).
                    out.resize(base + (n - first), Bounds::UNKNOWN);
                    let (mut gl, mut gh, mut phi_hi) = (f64::NEG_INFINITY, f64::NEG_INFINITY, f64::INFINITY);
                    for i in (first..n).rev() {
                        let (p, q) = (self.at(*phi, &ophi, i), self.at(*psi, &opsi, i));
                        gl = q.lo.max(p.lo.min(gl));
                        gh = q.hi.max(p.hi.min(gh));
                        phi_hi = phi_hi.min(p.hi);
                        let h = if is_open(i, iv.hi()) { gh.max(phi_hi) } else { gh };
                        out[base + i - first] = Bounds { lo: gl, hi: h };
                    }
                    return;
                }
                let phis: Vec<Bounds> = (first..n).map(|l| self.at(*phi, &ophi, l)).collect();
                // suffix[m - first] = min of phi's upper bounds on [m, n).
                let mut suffix = vec![f64::INFINITY; phis.len() + 1];
                for m in (0..phis.len()).rev() {
                    suffix[m] = suffix[m + 1].min(phis[m].hi);
                }
                let (mut blo, mut bhi) = (MonoDeque::new(false), MonoDeque::new(false));
                let (mut qlo, mut qhi) = (ClampQueue::new(), ClampQueue::new());
                let (mut lo, mut hi, mut pushed) = (first, first, first);
                for i in first..n {
                    let ti = self.time(i);
                    lo = lo.max(i);
                    while lo < n && diff_lt(self.time(lo), ti, iv.lo()) {
                        lo += 1;
                    }
                    while pushed < lo {
                        let b = phis[pushed - first];
                        blo.push(pushed, b.lo);
                        bhi.push(pushed, b.hi);
                        pushed += 1;
                    }
                    blo.pop_below(i);
                    bhi.pop_below(i);
                    qlo.pop_below(lo);
                    qhi.pop_below(lo);
                    hi = hi.max(lo);
                    while hi < n && diff_le(self.time(hi), ti, iv.hi()) {
                        let (p, s) = (phis[hi - first], self.at(*psi, &opsi, hi));
                        qlo.push(hi, Clamp { l: s.lo, h: p.lo });
                        qhi.push(hi, Clamp { l: s.hi, h: p.hi });
                        hi += 1;
                    }
                    let (l, mut h) = if qlo.len() == 0 {
                        (f64::NEG_INFINITY, f64::NEG_INFINITY)
                    } else {
                        (blo.get(f64::INFINITY).min(qlo.get().l), bhi.get(f64::INFINITY).min(qhi.get().l))
                    };
                    if is_open(i, iv.hi()) {
                        // A later observation in the window: psi unknown
                        // there, phi on [i, n) as seen.
                        h = h.max(suffix[i - first]);
                    }
                    out.push(Bounds { lo: l, hi: h });
                }
            }
        }
    }
}

/// Whether the window `[t_i + a, t_i + b]` of a position at `ti` holds no
/// more positions than those before `hi` (all pushed): `hi` is observed and
/// past the window, or every observation is pushed and no later one can be
/// in the window (it is closed, or the trace is finished).
#[inline]
fn complete(times: &Buffer, hi: usize, n: usize, ti: f64, iv: Interval, finished: bool) -> bool {
    if hi < n { diff_gt(times.get(hi), ti, iv.hi()) } else { finished || diff_ge(times.get(n - 1), ti, iv.hi()) }
}
