//! The online robustness monitor: the values of positions, handed out in
//! position order as they become final. The intervals of the positions
//! still open are computed on demand by [`open`].

use std::fmt;

use super::compile::{Compiled, Op};
use super::window::{Clamp, ClampQueue, MonoDeque};
use super::{Bounds, RobustnessError};
use crate::formula::{Formula, Interval};
use crate::props::{BoundProps, BuildError, Props};
use crate::time::{diff_ge, diff_gt, diff_le, diff_lt};
use crate::trace::{ObservationError, check_time};

mod open;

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

/// The final values of one node for the positions `base .. done()`, in a
/// vector whose first `head` entries are forgotten (so that every range of
/// positions is one slice); the forgotten front is dropped once it is as
/// long as what is kept, so the work stays amortized O(1) per value and the
/// room at most a few times what is kept.
#[derive(Clone, Debug, Default)]
struct Buffer {
    base: usize,
    head: usize,
    vals: Vec<f64>,
}

impl Buffer {
    #[inline]
    fn done(&self) -> usize {
        self.base + self.vals.len() - self.head
    }
    #[inline]
    fn get(&self, l: usize) -> f64 {
        self.vals[self.head + l - self.base]
    }
    /// The values of the positions `from .. done()`.
    #[inline]
    fn from(&self, from: usize) -> &[f64] {
        &self.vals[self.head + from - self.base..]
    }
    /// The values kept, oldest first.
    #[inline]
    fn live(&self) -> &[f64] {
        &self.vals[self.head..]
    }
    #[inline]
    fn last(&self) -> Option<f64> {
        self.vals.last().copied().filter(|_| self.vals.len() > self.head)
    }
    #[inline]
    fn push(&mut self, v: f64) {
        self.vals.push(v);
    }
    /// Forgets every value (they were handed out).
    fn clear(&mut self) {
        self.base = self.done();
        self.head = 0;
        self.vals.clear();
    }
    /// Forgets the positions below `keep`.
    #[inline]
    fn trim(&mut self, keep: usize) {
        let live = self.vals.len() - self.head;
        let drop = keep.saturating_sub(self.base).min(live);
        self.head += drop;
        self.base += drop;
        if self.head >= (live - drop).max(16) {
            self.vals.drain(..self.head);
            self.head = 0;
        }
    }
}

/// The formula shapes that have a lean path of their own (see the module
/// docs of [`crate::robustness`]); every other formula takes the general one.
#[derive(Clone, Copy, Debug, PartialEq)]
enum Shape {
    /// Node by node, in post-order.
    General,
    /// `eventually[0,b] p` (`max`) or `always[0,b] p` over one proposition:
    /// the nodes are `[Prop(0), Window]`.
    Window { max: bool, b: f64 },
}

impl Shape {
    fn of(compiled: &Compiled) -> Shape {
        match compiled.ops.as_slice() {
            [Op::Prop(0), Op::Window { max, iv, child: 0 }] if iv.lo() == 0.0 => {
                Shape::Window { max: *max, b: iv.hi() }
            }
            _ => Shape::General,
        }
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
    shape: Shape,
    props: BoundProps<S>,
    states: Vec<State>,
    bufs: Vec<Buffer>,
    /// The parent of each node (the root has none).
    parent: Vec<Option<usize>>,
    times: Buffer,
    scratch: Vec<f64>,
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
            shape: self.shape,
            props: self.props.clone(),
            states: self.states.clone(),
            bufs: self.bufs.clone(),
            parent: self.parent.clone(),
            times: self.times.clone(),
            scratch: self.scratch.clone(),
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
            shape: Shape::of(&compiled),
            scratch: vec![0.0; compiled.names.len()],
            compiled,
            props,
            states,
            parent,
            times: Buffer::default(),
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
        if let Shape::Window { max, b } = self.shape {
            let mut value = [0.0];
            self.props.eval_robustness(state, &mut value);
            self.advance_window(t, value[0], max, b);
        } else {
            let mut row = std::mem::take(&mut self.scratch);
            self.props.eval_robustness(state, &mut row);
            self.advance(t, &row);
            self.scratch = row;
        }
        Ok(self.emit())
    }

    /// Observes, at `t`, the robustness of every proposition (in the order
    /// of [`props`](RobustnessMonitor::props)); returns the values it decided.
    pub fn step_robustness(&mut self, t: f64, robustness: &[f64]) -> Result<Points<'_>, RobustnessError> {
        if robustness.len() != self.compiled.names.len() {
            return Err(RobustnessError::Shape { expected: self.compiled.names.len(), got: robustness.len() });
        }
        self.check(t)?;
        if let Shape::Window { max, b } = self.shape {
            self.advance_window(t, robustness[0], max, b);
        } else {
            self.advance(t, robustness);
        }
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
        self.forget_handed_out();
        if self.finished {
            return self.emit();
        }
        self.finished = true;
        self.update();
        self.emit()
    }

    /// The time stamp of the last observation.
    pub fn last_time(&self) -> Option<f64> {
        self.times.last()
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
        // The root's values are handed out as soon as they are decided.
        let root = self.compiled.root();
        let oldest = self.bufs[..root].iter().map(|b| b.base).chain([self.times.base]).min().unwrap_or(0);
        self.len - oldest.min(self.len)
    }

    /// Number of values the monitor has memory for in its largest buffer
    /// (a buffer drops its forgotten front once it is as long as what is
    /// kept, so this stays within a few times the horizon).
    pub fn capacity(&self) -> usize {
        self.bufs.iter().map(|b| b.vals.capacity()).chain([self.times.vals.capacity()]).max().unwrap_or(0)
    }

    #[inline]
    fn time(&self, l: usize) -> f64 {
        self.times.get(l)
    }

    /// Forgets the root's values handed out by the last call (they stay
    /// in its buffer until then, so that [`Points`] borrows them without a
    /// copy).
    #[inline]
    fn forget_handed_out(&mut self) {
        let root = self.compiled.root();
        self.bufs[root].clear();
    }

    /// The observation of `t`, where `value` is the proposition's
    /// robustness, for [`Shape::Window`]: the general path's
    /// [`update`](Self::update) specialised to one window over a
    /// proposition, keeping the same state (so that
    /// [`finish`](RobustnessMonitor::finish) and everything else are shared).
    ///
    /// The undecided positions are those whose window `[t_i, t_i + b]` is
    /// still open, and the deque holds the candidates of the first one's
    /// window, from it to the last observation (after decided ones that
    /// the next decision drops). The new observation closes
    /// the windows that end before `t` (their values are the aggregates
    /// without it), then, once pushed, those that end exactly at `t`.
    #[inline]
    fn advance_window(&mut self, t: f64, value: f64, max: bool, b: f64) {
        self.forget_handed_out();
        let n = self.len;
        self.times.push(t);
        self.len = n + 1;
        let empty = if max { f64::NEG_INFINITY } else { f64::INFINITY };
        let [values, out] = self.bufs.as_mut_slice() else { unreachable!("two nodes") };
        let State::Window { next, lo, hi, deque } = &mut self.states[1] else { unreachable!("a window") };
        let times = &self.times;
        while *next < n && diff_gt(t, times.get(*next), b) {
            deque.pop_below(*next);
            out.push(deque.get(empty));
            *next += 1;
        }
        deque.push(n, value);
        values.push(value);
        while *next <= n && diff_ge(t, times.get(*next), b) {
            deque.pop_below(*next);
            out.push(deque.get(empty));
            *next += 1;
        }
        *lo = *next;
        *hi = n + 1;
        values.trim(*next);
        self.times.trim((*next).min(n));
    }

    fn advance(&mut self, t: f64, robustness: &[f64]) {
        self.forget_handed_out();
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
                    if out.done() < a.done() {
                        out.vals.extend(a.from(out.done()).iter().map(|v| -v));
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
                        // With `a = 0` the window starts at `i` itself.
                        while iv.lo() > 0.0 && *lo < n && diff_lt(times.get(*lo), ti, iv.lo()) {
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
                        while iv.lo() > 0.0 && *lo < n && diff_lt(times.get(*lo), ti, iv.lo()) {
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

    /// Trims every buffer to what its parent (and [`open_bounds`](Self::open_bounds)) still needs.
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

    /// Hands out the root's new values (forgotten at the next call).
    #[inline]
    fn emit(&self) -> Points<'_> {
        let buf = &self.bufs[self.compiled.root()];
        Points { first: buf.base, values: buf.live() }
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

#[cfg(test)]
mod tests {
    use proptest::collection::vec;
    use proptest::prelude::*;
    use proptest::sample::select;

    use super::*;

    impl<S: ?Sized> RobustnessMonitor<S> {
        /// A monitor that takes the general path whatever the formula's shape.
        fn general(formula: &Formula, props: Props<S>) -> RobustnessMonitor<S> {
            let mut m = RobustnessMonitor::new(formula, props).expect("every proposition");
            m.shape = Shape::General;
            m
        }
    }

    fn props() -> Props<f64> {
        Props::new().with_comparison("p", |x: &f64| *x, crate::props::Comparison::Ge, |_: &f64| 0.0)
    }

    /// One run of a monitor: after each observation, what it decided, the
    /// open intervals, the values as if closed and what it holds; then what
    /// `finish` decides (twice).
    type Run = (Vec<(usize, Vec<f64>, usize, Vec<Bounds>, (usize, Vec<f64>), usize)>, Vec<(usize, Vec<f64>)>);

    fn run(mut m: RobustnessMonitor<f64>, times: &[f64], values: &[f64]) -> Run {
        let mut steps = Vec::new();
        for (&t, v) in times.iter().zip(values) {
            let d = m.step(t, v).expect("increasing");
            let decided = (d.first, d.values.to_vec());
            let open = m.open_bounds();
            steps.push((decided.0, decided.1, open.first, open.bounds, m.closed_values(), m.retained()));
        }
        let last = m.finish();
        let last = (last.first, last.values.to_vec());
        let again = m.finish();
        let again = (again.first, again.values.to_vec());
        (steps, vec![last, again])
    }

    #[test]
    fn the_window_shape_is_recognised() {
        let p = || Formula::prop("p");
        let lean = |f: &Formula| RobustnessMonitor::new(f, props()).expect("every proposition").shape != Shape::General;
        assert!(lean(&Formula::eventually(0.0, 3.0, p()).unwrap()));
        assert!(lean(&Formula::always(0.0, 0.5, p()).unwrap()));
        assert!(!lean(&Formula::eventually(1.0, 3.0, p()).unwrap()));
        assert!(!lean(&Formula::always(0.0, 3.0, Formula::Not(Box::new(p()))).unwrap()));
        assert!(!lean(&p()));
    }

    proptest! {
        /// The lean path of `eventually[0,b] p` / `always[0,b] p` hands out
        /// the same values at the same calls, the same intervals and holds
        /// as much as the general path, on time stamps whose differences
        /// often hit `b` exactly (and sometimes miss it by a rounding).
        #[test]
        fn the_window_path_is_the_general_path(
            max in any::<bool>(),
            b in select(vec![0.3, 1.0, 2.0, 2.5, 7.0]),
            gaps in vec(select(vec![0.1, 0.2, 0.5, 1.0, 1.5, 3.0]), 1..60),
            values in vec(select(vec![-2.0, -1.0, 0.0, 0.5, 1.0, 3.0, f64::INFINITY, f64::NEG_INFINITY]), 60),
        ) {
            let f = if max {
                Formula::eventually(0.0, b, Formula::prop("p")).unwrap()
            } else {
                Formula::always(0.0, b, Formula::prop("p")).unwrap()
            };
            let times: Vec<f64> = gaps.iter().scan(0.0, |t, g| { *t += g; Some(*t) }).collect();
            let lean = RobustnessMonitor::new(&f, props()).unwrap();
            prop_assert!(lean.shape != Shape::General);
            let general = RobustnessMonitor::general(&f, props());
            prop_assert_eq!(run(lean, &times, &values), run(general, &times, &values));
        }
    }
}
