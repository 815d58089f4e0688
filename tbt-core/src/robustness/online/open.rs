//! The intervals of the positions still open: what the monitor can say of
//! a position before its value is final.
//!
//! Computed on demand from the monitor's state, never kept: one pass over
//! the open positions of each node, bottom up, a sliding window for
//! `eventually` / `always` and the window with its clamps for `until`. A
//! closed window (every observation it needs is in) gives a point; an open
//! one leaves the bound that later observations can still move infinite.

use super::*;

impl<S: ?Sized> RobustnessMonitor<S> {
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

    /// The intervals of node `j`'s open positions (`closed`: as if no
    /// observation followed).
    fn open_of(&self, j: usize, closed: bool) -> Vec<Bounds> {
        let mut out = Vec::new();
        self.open_into(j, closed, &mut out);
        out
    }

    /// Appends the intervals of node `j` at the positions `from .. len()`:
    /// points where decided, the open intervals after.
    fn bounds_from(&self, j: usize, from: usize, closed: bool, out: &mut Vec<Bounds>) {
        let b = &self.bufs[j];
        let done = b.done();
        let base = out.len();
        if from < done {
            // Positions already forgotten lie before the parent's windows
            // and are never read.
            let kept = from.max(b.base);
            out.resize(base + (kept - from), Bounds::UNKNOWN);
            out.extend(b.from(kept).iter().map(|&v| Bounds::point(v)));
        }
        self.open_into(j, closed, out);
        if from > done {
            // Rare: decided further than its operand (empty windows).
            out.drain(base..base + (from - done));
        }
    }

    /// Appends the intervals of node `j`'s open positions to `out`, using
    /// the room after them as scratch (so that a caller that keeps `out`
    /// allocates nothing once it has grown).
    fn open_into(&self, j: usize, closed: bool, out: &mut Vec<Bounds>) {
        let n = self.len;
        let first = self.bufs[j].done();
        if first >= n {
            return;
        }
        if let Shape::Window { max, .. } = self.shape {
            // `j` is the root (the proposition is never open).
            self.window_open_points(max, first, closed, out);
            return;
        }
        let count = n - first;
        let base = out.len();
        match &self.compiled.ops[j] {
            Op::Const(_) | Op::Prop(_) => {}
            Op::Not(a) => {
                self.open_into(*a, closed, out);
                for b in &mut out[base..] {
                    *b = Bounds { lo: -b.hi, hi: -b.lo };
                }
            }
            Op::Junction { and, parts } => {
                // The operands' intervals from `first` on, one block each,
                // combined into a block after them, moved down at the end.
                for &p in parts {
                    self.bounds_from(p, first, closed, out);
                }
                // Junctions of no operand are constants: never open.
                let (result, rest) = out[base..].split_at_mut(count);
                for block in rest.chunks_exact(count) {
                    if *and {
                        for (r, b) in result.iter_mut().zip(block) {
                            *r = Bounds { lo: r.lo.min(b.lo), hi: r.hi.min(b.hi) };
                        }
                    } else {
                        for (r, b) in result.iter_mut().zip(block) {
                            *r = Bounds { lo: r.lo.max(b.lo), hi: r.hi.max(b.hi) };
                        }
                    }
                }
                out.truncate(base + count);
            }
            Op::Window { max, iv, child } => {
                let c = &self.bufs[*child];
                if let State::Window { hi, deque, .. } = &self.states[j]
                    && !closed
                    && iv.lo() == 0.0
                    && *hi == n
                {
                    // Every operand value is in the deque (so decided), and
                    // every open position's window holds them all.
                    deque_suffix(deque, *max, false, first, n, out);
                    return;
                }
                if c.done() == n && first >= c.base && self.covers(*iv, first) {
                    // The operand is decided at every position (a
                    // proposition, say): read its values directly.
                    self.window_suffix_points(*max, iv.hi(), first, closed, c.from(first), out);
                    return;
                }
                self.bounds_from(*child, first, closed, out);
                if self.covers(*iv, first) {
                    self.window_suffix(*max, iv.hi(), first, closed, &mut out[base..]);
                    return;
                }
                let start = out.len();
                out.resize(start + count, Bounds::UNKNOWN);
                let (operand, result) = out.split_at_mut(start);
                self.window_bounds(*max, *iv, first, closed, &operand[base..], result);
                out.copy_within(start.., base);
                out.truncate(base + count);
            }
            Op::Until { iv, phi, psi } => {
                self.bounds_from(*phi, first, closed, out);
                self.bounds_from(*psi, first, closed, out);
                if self.covers(*iv, first) {
                    self.until_suffix(iv.hi(), first, closed, &mut out[base..]);
                    out.truncate(base + count);
                    return;
                }
                let start = out.len();
                out.resize(start + count, Bounds::UNKNOWN);
                let (operands, result) = out.split_at_mut(start);
                let (phis, psis) = operands[base..].split_at(count);
                self.until_bounds(*iv, first, closed, phis, psis, result);
                out.copy_within(start.., base);
                out.truncate(base + count);
            }
        }
    }

    /// The open intervals of [`Shape::Window`] (positions `first ..`): see
    /// [`deque_suffix`].
    fn window_open_points(&self, max: bool, first: usize, closed: bool, out: &mut Vec<Bounds>) {
        let State::Window { deque, .. } = &self.states[1] else { unreachable!("a window") };
        deque_suffix(deque, max, closed, first, self.len, out);
    }

    /// `true` if the window `[t_i, t_i + b]` of every position from `first`
    /// on holds every observation from it on (`a = 0`, and the last
    /// observation is within `b` of `first`): then the window aggregates
    /// are suffix aggregates, computed in one backward pass in place.
    fn covers(&self, iv: Interval, first: usize) -> bool {
        iv.lo() == 0.0 && diff_le(self.time(self.len - 1), self.time(first), iv.hi())
    }

    /// `eventually[0,b]` (`max`) or `always[0,b]` when the windows
    /// [`covers`](Self::covers): `values` holds the operand's intervals at
    /// the positions `first ..` and is overwritten with the result.
    fn window_suffix(&self, max: bool, b: f64, first: usize, closed: bool, values: &mut [Bounds]) {
        let o = self.open_start(b, first, closed) - first;
        let empty = if max { f64::NEG_INFINITY } else { f64::INFINITY };
        let (mut lo, mut hi) = (empty, empty);
        let (closed_part, open_part) = values.split_at_mut(o);
        if max {
            // Open windows: a later value may be larger.
            for v in open_part.iter_mut().rev() {
                lo = lo.max(v.lo);
                hi = hi.max(v.hi);
                *v = Bounds { lo, hi: f64::INFINITY };
            }
            for v in closed_part.iter_mut().rev() {
                lo = lo.max(v.lo);
                hi = hi.max(v.hi);
                *v = Bounds { lo, hi };
            }
        } else {
            for v in open_part.iter_mut().rev() {
                lo = lo.min(v.lo);
                hi = hi.min(v.hi);
                *v = Bounds { lo: f64::NEG_INFINITY, hi };
            }
            for v in closed_part.iter_mut().rev() {
                lo = lo.min(v.lo);
                hi = hi.min(v.hi);
                *v = Bounds { lo, hi };
            }
        }
    }

    /// [`window_suffix`](Self::window_suffix) when the operand's values at
    /// the positions `first ..` are all decided (`values`): appends the
    /// result to `out`.
    fn window_suffix_points(
        &self,
        max: bool,
        b: f64,
        first: usize,
        closed: bool,
        values: &[f64],
        out: &mut Vec<Bounds>,
    ) {
        let o = self.open_start(b, first, closed) - first;
        let base = out.len();
        out.resize(base + values.len(), Bounds::UNKNOWN);
        let result = &mut out[base..];
        let (closed_part, open_part) = result.split_at_mut(o);
        let (closed_values, open_values) = values.split_at(o);
        let mut acc = if max { f64::NEG_INFINITY } else { f64::INFINITY };
        if max {
            for (r, &v) in open_part.iter_mut().zip(open_values).rev() {
                acc = acc.max(v);
                *r = Bounds { lo: acc, hi: f64::INFINITY };
            }
            for (r, &v) in closed_part.iter_mut().zip(closed_values).rev() {
                acc = acc.max(v);
                *r = Bounds::point(acc);
            }
        } else {
            for (r, &v) in open_part.iter_mut().zip(open_values).rev() {
                acc = acc.min(v);
                *r = Bounds { lo: f64::NEG_INFINITY, hi: acc };
            }
            for (r, &v) in closed_part.iter_mut().zip(closed_values).rev() {
                acc = acc.min(v);
                *r = Bounds::point(acc);
            }
        }
    }

    /// `phi until[0,b] psi` when the windows [`covers`](Self::covers):
    /// `values` holds phi's intervals at the positions `first ..`, then
    /// psi's; the first half is overwritten with the result. The recurrence
    /// is `G_i = max(psi_i, min(phi_i, G_{i+1}))`, `G_n = -∞`, for the lower
    /// and the upper bounds; an open window adds the least upper bound of
    /// phi on `[i, n)` (psi unknown at a later position).
    fn until_suffix(&self, b: f64, first: usize, closed: bool, values: &mut [Bounds]) {
        let o = self.open_start(b, first, closed) - first;
        let (phis, psis) = values.split_at_mut(self.len - first);
        let (mut gl, mut gh, mut phi_hi) = (f64::NEG_INFINITY, f64::NEG_INFINITY, f64::INFINITY);
        for (k, (p, q)) in phis.iter_mut().zip(psis.iter()).enumerate().rev() {
            gl = q.lo.max(p.lo.min(gl));
            gh = q.hi.max(p.hi.min(gh));
            phi_hi = phi_hi.min(p.hi);
            *p = Bounds { lo: gl, hi: if k >= o { gh.max(phi_hi) } else { gh } };
        }
    }

    /// `true` if a later observation could still fall in the window
    /// `[t_i + a, t_i + b]` of position `i`.
    #[inline]
    fn window_open(&self, i: usize, b: f64, closed: bool) -> bool {
        !closed && !diff_ge(self.time(self.len - 1), self.time(i), b)
    }

    /// The first position from `from` on whose window `[t_i + a, t_i + b]`
    /// is still open (`len()` if none, or if `closed`): windows close in
    /// position order, so one scan from `from` finds it.
    fn open_start(&self, b: f64, from: usize, closed: bool) -> usize {
        if closed {
            return self.len;
        }
        let mut o = from;
        while o < self.len && !self.window_open(o, b, closed) {
            o += 1;
        }
        o
    }

    /// The first position from `first` on whose window `[t_i, t_i + b]`
    /// holds every observation from `i` on (`len()` if none): from there
    /// on, the window aggregates are suffix aggregates.
    fn suffix_start(&self, b: f64, first: usize) -> usize {
        let last = self.time(self.len - 1);
        if diff_le(last, self.time(first), b) {
            return first;
        }
        let mut s = self.len;
        while s > first && diff_le(last, self.time(s - 1), b) {
            s -= 1;
        }
        s
    }

    /// The intervals of `eventually` (`max`) or `always` over `iv` at the
    /// positions `first ..`, from the operand's intervals `child` at the
    /// same positions.
    ///
    /// With `a = 0`, the positions whose window reaches the last
    /// observation take suffix aggregates (one backward pass); the others,
    /// when their windows share a position `c` (the last of them), take the
    /// aggregate of `[i, c]` (a backward pass) and of `(c, end of window)`
    /// (a forward pass). Otherwise, a sliding window with monotone deques.
    fn window_bounds(&self, max: bool, iv: Interval, first: usize, closed: bool, child: &[Bounds], out: &mut [Bounds]) {
        let n = self.len;
        let empty = if max { f64::NEG_INFINITY } else { f64::INFINITY };
        let join = |x: Bounds, y: Bounds| {
            if max {
                Bounds { lo: x.lo.max(y.lo), hi: x.hi.max(y.hi) }
            } else {
                Bounds { lo: x.lo.min(y.lo), hi: x.hi.min(y.hi) }
            }
        };
        let finish = |b: Bounds, open_now: bool| match (max, open_now) {
            (true, true) => Bounds { lo: b.lo, hi: f64::INFINITY },
            (false, true) => Bounds { lo: f64::NEG_INFINITY, hi: b.hi },
            _ => b,
        };
        let b = iv.hi();
        if iv.lo() == 0.0 {
            let s = self.suffix_start(b, first);
            let o = self.open_start(b, s, closed);
            let mut acc = Bounds::point(empty);
            for i in (o..n).rev() {
                acc = join(acc, child[i - first]);
                out[i - first] = finish(acc, true);
            }
            for i in (s..o).rev() {
                acc = join(acc, child[i - first]);
                out[i - first] = acc;
            }
            if s == first {
                return;
            }
            // Positions `first .. s`: closed windows, all holding `s - 1`?
            let c = s - 1;
            if diff_le(self.time(c), self.time(first), b) {
                let mut acc = Bounds::point(empty);
                for i in (first..s).rev() {
                    acc = join(acc, child[i - first]);
                    out[i - first] = acc;
                }
                let (mut acc, mut h) = (Bounds::point(empty), s);
                for i in first..s {
                    let ti = self.time(i);
                    while h < n && diff_le(self.time(h), ti, b) {
                        acc = join(acc, child[h - first]);
                        h += 1;
                    }
                    out[i - first] = join(out[i - first], acc);
                }
                return;
            }
        }
        let (mut dlo, mut dhi) = (MonoDeque::new(max), MonoDeque::new(max));
        let (mut lo, mut hi) = (first, first);
        for i in first..n {
            let ti = self.time(i);
            while lo < n && diff_lt(self.time(lo), ti, iv.lo()) {
                lo += 1;
            }
            dlo.pop_below(lo);
            dhi.pop_below(lo);
            hi = hi.max(lo);
            while hi < n && diff_le(self.time(hi), ti, b) {
                let c = child[hi - first];
                dlo.push(hi, c.lo);
                dhi.push(hi, c.hi);
                hi += 1;
            }
            let agg = Bounds { lo: dlo.get(empty), hi: dhi.get(empty) };
            out[i - first] = finish(agg, self.window_open(i, b, closed));
        }
    }

    /// The intervals of `phi until[a,b] psi` at the positions `first ..`,
    /// from the operands' intervals at the same positions.
    fn until_bounds(
        &self,
        iv: Interval,
        first: usize,
        closed: bool,
        phis: &[Bounds],
        psis: &[Bounds],
        out: &mut [Bounds],
    ) {
        let n = self.len;
        let b = iv.hi();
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
                let p = phis[pushed - first];
                blo.push(pushed, p.lo);
                bhi.push(pushed, p.hi);
                pushed += 1;
            }
            blo.pop_below(i);
            bhi.pop_below(i);
            qlo.pop_below(lo);
            qhi.pop_below(lo);
            hi = hi.max(lo);
            while hi < n && diff_le(self.time(hi), ti, b) {
                let (p, s) = (phis[hi - first], psis[hi - first]);
                qlo.push(hi, Clamp { l: s.lo, h: p.lo });
                qhi.push(hi, Clamp { l: s.hi, h: p.hi });
                hi += 1;
            }
            let (l, mut h) = if qlo.len() == 0 {
                (f64::NEG_INFINITY, f64::NEG_INFINITY)
            } else {
                (blo.get(f64::INFINITY).min(qlo.get().l), bhi.get(f64::INFINITY).min(qhi.get().l))
            };
            if self.window_open(i, b, closed) {
                // A later observation in the window: psi unknown there,
                // phi on [i, n) as seen.
                h = h.max(suffix[i - first]);
            }
            out[i - first] = Bounds { lo: l, hi: h };
        }
    }
}

/// Appends the intervals of the positions `first .. n` of a window node
/// `[0, b]` whose deque holds every position from `first` on (and maybe
/// decided ones before it, skipped): each position's aggregate so far is
/// the suffix aggregate from it, the value of the first candidate at or
/// after it (the candidates are the suffix maxima, or minima), so one
/// forward pass over the deque gives them all; open windows (`!closed`)
/// leave the other bound infinite.
fn deque_suffix(deque: &MonoDeque, max: bool, closed: bool, first: usize, n: usize, out: &mut Vec<Bounds>) {
    let fill = |out: &mut Vec<Bounds>, bounds: fn(f64) -> Bounds| {
        out.reserve(n - first);
        let mut i = first;
        for &(p, v) in deque.candidates() {
            let b = bounds(v);
            while i <= p {
                out.push(b);
                i += 1;
            }
        }
    };
    match (closed, max) {
        (true, _) => fill(out, Bounds::point),
        (false, true) => fill(out, |v| Bounds { lo: v, hi: f64::INFINITY }),
        (false, false) => fill(out, |v| Bounds { lo: f64::NEG_INFINITY, hi: v }),
    }
}
