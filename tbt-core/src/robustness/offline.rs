//! Offline robustness: `ρ(phi, i)` at every position of a whole trace.

use super::RobustnessError;
use super::compile::{Compiled, Op};
use super::window::{Clamp, ClampQueue, MonoDeque};
use crate::formula::{Formula, Interval};
use crate::props::BuildError;
use crate::props::Props;
use crate::time::{diff_gt, diff_lt};
use crate::trace::check_time;

/// `ρ(formula, i)` for every position `i` of a whole trace of `(time, state)`
/// pairs (SEMANTICS.md 6, windows closed at the end of the trace).
///
/// ```
/// use tbt_core::{Formula, Props, robustness};
/// use tbt_core::props::Comparison::Ge;
/// let f = Formula::eventually(0.0, 2.0, Formula::prop("high")).unwrap();
/// let props = Props::new().with_comparison("high", |x: &f64| *x, Ge, |_: &f64| 0.5);
/// let trace = [(0.0, 0.1), (1.0, 0.7), (2.0, 0.2), (3.0, 0.3)];
/// let rho = robustness::signal(&f, &props, trace.iter().map(|(t, x)| (*t, x))).unwrap();
/// let want = [0.7 - 0.5, 0.7 - 0.5, 0.3 - 0.5, 0.3 - 0.5];
/// assert_eq!(rho, want);
/// ```
pub fn signal<'a, S: ?Sized + 'a>(
    formula: &Formula,
    props: &Props<S>,
    trace: impl IntoIterator<Item = (f64, &'a S)>,
) -> Result<Vec<f64>, RobustnessError> {
    let compiled = Compiled::new(formula);
    let bound = props.bind(&compiled.names).map_err(BuildError::from)?;
    let m = compiled.names.len();
    let mut times: Vec<f64> = Vec::new();
    let mut values: Vec<f64> = Vec::new();
    let mut row = vec![0.0; m];
    for (t, s) in trace {
        check_time(times.len(), t, times.last().copied())?;
        bound.eval_robustness(s, &mut row);
        times.push(t);
        values.extend_from_slice(&row);
    }
    Ok(evaluate(&compiled, &times, &values))
}

/// `ρ(formula, i)` for every position, from the robustness of each
/// proposition at each observation: `values[k * m + p]` is the robustness of
/// proposition `p` of `formula.props()` (in that order, `m` of them) at
/// observation `k`, taken at `times[k]`.
///
/// ```
/// use tbt_core::{Formula, robustness};
/// let f = Formula::always(0.0, 1.0, Formula::prop("p")).unwrap();
/// let rho = robustness::signal_of_values(&f, &[0.0, 1.0, 2.0], &[3.0, -1.0, 2.0]).unwrap();
/// assert_eq!(rho, [-1.0, -1.0, 2.0]);
/// ```
pub fn signal_of_values(formula: &Formula, times: &[f64], values: &[f64]) -> Result<Vec<f64>, RobustnessError> {
    let compiled = Compiled::new(formula);
    for (k, &t) in times.iter().enumerate() {
        check_time(k, t, k.checked_sub(1).map(|j| times[j]))?;
    }
    let m = compiled.names.len();
    if values.len() != times.len() * m {
        return Err(RobustnessError::Shape { expected: times.len() * m, got: values.len() });
    }
    Ok(evaluate(&compiled, times, values))
}

/// The robustness of every node at every position; returns the root's.
/// Each node's table is consumed by its parent (every node has one), so at
/// most a few tables are alive at a time and negation and junctions work in
/// place.
pub(crate) fn evaluate(c: &Compiled, times: &[f64], values: &[f64]) -> Vec<f64> {
    let n = times.len();
    let m = c.names.len();
    let mut tables: Vec<Vec<f64>> = Vec::with_capacity(c.ops.len());
    let take = |tables: &mut Vec<Vec<f64>>, j: usize| std::mem::take(&mut tables[j]);
    for op in &c.ops {
        let table = match op {
            Op::Const(v) => vec![*v; n],
            Op::Prop(p) => values.iter().skip(*p).step_by(m.max(1)).take(n).copied().collect(),
            Op::Not(a) => {
                let mut t = take(&mut tables, *a);
                for v in &mut t {
                    *v = -*v;
                }
                t
            }
            Op::Junction { and, parts } => {
                let mut out = take(&mut tables, parts[0]);
                for p in &parts[1..] {
                    let other = take(&mut tables, *p);
                    if *and {
                        for (o, v) in out.iter_mut().zip(&other) {
                            *o = o.min(*v);
                        }
                    } else {
                        for (o, v) in out.iter_mut().zip(&other) {
                            *o = o.max(*v);
                        }
                    }
                }
                out
            }
            Op::Window { max, iv, child } => {
                let child = take(&mut tables, *child);
                window(&child, *max, *iv, times)
            }
            Op::Until { iv, phi, psi } => {
                let (phi, psi) = (take(&mut tables, *phi), take(&mut tables, *psi));
                until(&phi, &psi, *iv, times)
            }
        };
        tables.push(table);
    }
    tables.pop().unwrap_or_default()
}

/// `max` (eventually) or `min` (always) of `child` over each window.
fn window(child: &[f64], max: bool, iv: Interval, times: &[f64]) -> Vec<f64> {
    let n = times.len();
    let empty = if max { f64::NEG_INFINITY } else { f64::INFINITY };
    let mut dq = MonoDeque::new(max);
    let (mut lo, mut hi) = (0, 0);
    (0..n)
        .map(|i| {
            let ti = times[i];
            lo = lo.max(i);
            // With `a = 0` the window starts at `i` itself.
            while iv.lo() > 0.0 && lo < n && diff_lt(times[lo], ti, iv.lo()) {
                lo += 1;
            }
            dq.pop_below(lo);
            hi = hi.max(lo);
            while hi < n && !diff_gt(times[hi], ti, iv.hi()) {
                dq.push(hi, child[hi]);
                hi += 1;
            }
            dq.get(empty)
        })
        .collect()
}

/// `phi until[a, b] psi`: at `i`, `min(P, G)` with `P = min phi[i .. lo)`
/// (the part of the prefix before the window) and `G` the composition of
/// the clamps `x ↦ max(psi(m), min(phi(m), x))` over the window, applied to
/// `-∞`; `-∞` if the window is empty.
fn until(phi: &[f64], psi: &[f64], iv: Interval, times: &[f64]) -> Vec<f64> {
    let n = times.len();
    let mut before = MonoDeque::new(false);
    let mut q = ClampQueue::new();
    let (mut lo, mut hi, mut pushed) = (0, 0, 0);
    (0..n)
        .map(|i| {
            let ti = times[i];
            lo = lo.max(i);
            // With `a = 0` the window starts at `i` itself.
            while iv.lo() > 0.0 && lo < n && diff_lt(times[lo], ti, iv.lo()) {
                lo += 1;
            }
            pushed = pushed.max(i);
            while pushed < lo {
                before.push(pushed, phi[pushed]);
                pushed += 1;
            }
            before.pop_below(i);
            q.pop_below(lo);
            hi = hi.max(lo);
            while hi < n && !diff_gt(times[hi], ti, iv.hi()) {
                q.push(hi, Clamp { l: psi[hi], h: phi[hi] });
                hi += 1;
            }
            if q.len() == 0 { f64::NEG_INFINITY } else { before.get(f64::INFINITY).min(q.get().l) }
        })
        .collect()
}
