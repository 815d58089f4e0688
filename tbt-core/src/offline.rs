//! Offline evaluation of a whole trace.
//!
//! Where the online monitors see one observation at a time, this module sees
//! the whole trace at once and computes, for every position `i` of every
//! subformula, the final value `V(phi, i)` *and the position where it is
//! decided* — the first prefix on which its three-valued value is not
//! `Running` — by recurrences over the operands' values and decision
//! positions (SEMANTICS.md 3.1), without any incremental state. Values that
//! only `finish()` decides have no decision position.
//!
//! The tree is then executed greedily over these tables (an `Action` started
//! at `s` decides `V(phi, s)` at its decision position), which gives exactly
//! what stepping a [`Monitor`](crate::Monitor) gives: the same verdict after
//! every prefix, the same statuses, the same `finish()`. The recurrences
//! scan each window directly: O(n · w) for a trace of `n` observations with
//! `w` of them per window.
//!
//! ```
//! use tbt_core::{Formula, Props, Ternary::*, offline};
//! let f = Formula::eventually(0.0, 3.0, Formula::prop("p")).unwrap();
//! let trace = [(0.0, false), (1.0, false), (2.0, true), (3.0, false)];
//! let props = Props::new().with("p", |s: &bool| *s);
//! let values = offline::signal(&f, &props, trace.iter().map(|(t, s)| (*t, s))).unwrap();
//! assert_eq!(values[0], offline::Value { value: Success, decided_at: Some(2) });
//! // At position 3 the window [3, 6] is still open at the end of the trace.
//! assert_eq!(values[3], offline::Value { value: Failure, decided_at: None });
//! ```

use std::sync::Arc;

use crate::execute::{Executor, NEVER, Table};
use crate::formula::{Formula, Interval};
use crate::props::{BuildError, Props};
use crate::status::{NodeStatus, Run, Snapshot};
use crate::ternary::Ternary::{self, Failure, Success};
use crate::time::{diff_ge, diff_gt, diff_lt};
use crate::trace::{ObservationError, check_time};
use crate::tree::{NodeKind, Tree};

/// The value of a formula at one position of a whole trace.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Value {
    /// `V(phi, i)` with the trace closed (never `Running`).
    pub value: Ternary,
    /// The first prefix on which the value is decided; `None` if only the
    /// end of the trace (`finish()`) decides it.
    pub decided_at: Option<usize>,
}

/// Why an offline evaluation failed.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum OfflineError {
    /// A proposition has no function.
    #[error(transparent)]
    Build(#[from] BuildError),
    /// A bad time stamp.
    #[error(transparent)]
    Observation(#[from] ObservationError),
}

fn collect<'a, S: ?Sized + 'a>(
    names: &[String],
    props: &Props<S>,
    trace: impl IntoIterator<Item = (f64, &'a S)>,
) -> Result<(Vec<f64>, Vec<Vec<bool>>), OfflineError> {
    let bound = props.bind(names).map_err(BuildError::from)?;
    let mut times: Vec<f64> = Vec::new();
    let mut vals = Vec::new();
    for (t, s) in trace {
        check_time(times.len(), t, times.last().copied())?;
        let mut v = vec![false; names.len()];
        bound.eval(s, &mut v);
        times.push(t);
        vals.push(v);
    }
    Ok((times, vals))
}

/// `V(formula, i)` with its decision position, for every position of a
/// whole trace of `(time, state)` pairs.
pub fn signal<'a, S: ?Sized + 'a>(
    formula: &Formula,
    props: &Props<S>,
    trace: impl IntoIterator<Item = (f64, &'a S)>,
) -> Result<Vec<Value>, OfflineError> {
    let names: Vec<String> = formula.props().into_iter().map(str::to_string).collect();
    let (times, vals) = collect(&names, props, trace)?;
    let index = |p: &str| names.iter().position(|n| n == p).expect("listed");
    let table = table(formula, &index, &times, &vals);
    Ok(table.into_iter().map(|(value, d)| Value { value, decided_at: (d != NEVER).then_some(d) }).collect())
}

/// Runs `tree` over a whole trace: the verdict after every prefix and the
/// statuses before and after `finish()`, as stepping a monitor would give.
pub fn run<'a, S: ?Sized + 'a>(
    tree: impl Into<Arc<Tree>>,
    props: &Props<S>,
    trace: impl IntoIterator<Item = (f64, &'a S)>,
) -> Result<Run, OfflineError> {
    let tree = tree.into();
    let (times, vals) = collect(tree.props(), props, trace)?;
    let index = |p: &str| tree.prop_index(p).expect("a tree lists its propositions");
    let tables: Vec<Option<Arc<Table>>> = tree
        .iter()
        .map(|(_, n)| match n.kind() {
            NodeKind::Action(f) | NodeKind::Condition(f) => Some(Arc::new(table(f, &index, &times, &vals))),
            _ => None,
        })
        .collect();
    let mut exec = Executor::with_tables(Arc::clone(&tree), tables);
    let mut verdicts = Vec::with_capacity(times.len());
    for (t, v) in times.iter().zip(&vals) {
        verdicts.push(exec.step_checked(*t, v));
    }
    let statuses: Vec<NodeStatus> = tree.ids().map(|id| exec.status(id)).collect();
    let last = Snapshot::new(exec.verdict(), statuses);
    let finish_verdict = exec.finish();
    let finish = Snapshot::new(finish_verdict, tree.ids().map(|id| exec.status(id)).collect());
    Ok(Run { verdicts, last, finish })
}

/// The table of `f` over the whole trace.
pub(crate) fn table(f: &Formula, index: &dyn Fn(&str) -> usize, times: &[f64], vals: &[Vec<bool>]) -> Table {
    let n = times.len();
    let sub = |g: &Formula| table(g, index, times, vals);
    match f {
        Formula::True => (0..n).map(|i| (Success, i)).collect(),
        Formula::False => (0..n).map(|i| (Failure, i)).collect(),
        Formula::Prop(p) => {
            let p = index(p);
            (0..n).map(|i| (Ternary::from_bool(vals[i][p]), i)).collect()
        }
        Formula::Not(g) => sub(g).into_iter().map(|(v, d)| (!v, d)).collect(),
        Formula::And(gs) => combine(gs.iter().map(sub).collect(), n, Failure),
        Formula::Or(gs) => combine(gs.iter().map(sub).collect(), n, Success),
        Formula::Implies(a, b) => {
            let na = sub(a).into_iter().map(|(v, d)| (!v, d)).collect();
            combine(vec![na, sub(b)], n, Success)
        }
        Formula::Eventually(iv, g) => window(&sub(g), *iv, times, Success),
        Formula::Always(iv, g) => window(&sub(g), *iv, times, Failure),
        Formula::Until(iv, a, b) => until(&sub(a), &sub(b), *iv, times),
    }
}

/// n-ary `and` (`absorbing = Failure`) or `or` (`absorbing = Success`):
/// decided at the first absorbing operand, else when the last one decides.
fn combine(ops: Vec<Table>, n: usize, absorbing: Ternary) -> Table {
    (0..n)
        .map(|i| {
            let first_absorbing = ops.iter().filter(|o| o[i].0 == absorbing).map(|o| o[i].1).min();
            match first_absorbing {
                Some(d) => (absorbing, d),
                None => (!absorbing, ops.iter().map(|o| o[i].1).max().unwrap_or(i)),
            }
        })
        .collect()
}

/// For each position `i`: the first `k >= i` with `t_k - t_i >= b`, the
/// window's first and one-past-last positions.
fn windows(iv: Interval, times: &[f64]) -> Vec<(usize, usize, usize)> {
    let n = times.len();
    let (a, b) = (iv.lo(), iv.hi());
    let (mut close, mut lo, mut hi) = (0, 0, 0);
    (0..n)
        .map(|i| {
            let ti = times[i];
            close = close.max(i);
            while close < n && diff_lt(times[close], ti, b) {
                close += 1;
            }
            lo = lo.max(i);
            while lo < n && diff_lt(times[lo], ti, a) {
                lo += 1;
            }
            hi = hi.max(lo);
            while hi < n && !diff_gt(times[hi], ti, b) {
                hi += 1;
            }
            debug_assert!(close == n || diff_ge(times[close], ti, b));
            (if close < n { close } else { NEVER }, lo, hi)
        })
        .collect()
}

/// `eventually` (`hit = Success`) or `always` (`hit = Failure`).
fn window(child: &Table, iv: Interval, times: &[f64], hit: Ternary) -> Table {
    windows(iv, times)
        .into_iter()
        .map(|(close, lo, hi)| {
            let w = &child[lo..hi];
            match w.iter().filter(|(v, _)| *v == hit).map(|&(_, d)| d).min() {
                Some(d) => (hit, d),
                None => (!hit, w.iter().map(|&(_, d)| d).fold(close, usize::max)),
            }
        })
        .collect()
}

/// `phi until[a, b] psi`.
fn until(phi: &Table, psi: &Table, iv: Interval, times: &[f64]) -> Table {
    // next_fail[i]: the earliest decision of a failure of phi at some m >= i.
    let mut next_fail = vec![NEVER; phi.len() + 1];
    for m in (0..phi.len()).rev() {
        let here = if phi[m].0 == Failure { phi[m].1 } else { NEVER };
        next_fail[m] = next_fail[m + 1].min(here);
    }
    windows(iv, times)
        .into_iter()
        .enumerate()
        .map(|(i, (close, lo, hi))| {
            // Success: a psi in the window with phi on [i, l) — decided when
            // all of those are.
            let mut best = None::<usize>;
            let mut phi_ok_upto = i; // phi is S on [i, phi_ok_upto)
            let mut phi_dec = 0usize; // max decision of phi on [i, l)
            for (l, &(psi_v, psi_d)) in psi.iter().enumerate().take(hi).skip(lo) {
                while phi_ok_upto < l && phi[phi_ok_upto].0 == Success {
                    phi_dec = phi_dec.max(phi[phi_ok_upto].1);
                    phi_ok_upto += 1;
                }
                if phi_ok_upto < l {
                    break;
                }
                if psi_v == Success {
                    let d = psi_d.max(phi_dec);
                    best = Some(best.map_or(d, |b| b.min(d)));
                }
            }
            if let Some(d) = best {
                return (Success, d);
            }
            // Failure: every term of the window is F, and either the window
            // is closed or a failure of phi at some m >= i is decided.
            let kb = next_fail[i].min(close);
            // When term l (psi at l with phi on [i, l)) is decided F.
            let mut term_f = Vec::with_capacity(hi - lo);
            let mut first_phi_fail = NEVER; // min decision of a phi failure on [i, l)
            let mut m = i;
            for (l, &(psi_v, psi_d)) in psi.iter().enumerate().take(hi).skip(lo) {
                while m < l {
                    if phi[m].0 == Failure {
                        first_phi_fail = first_phi_fail.min(phi[m].1);
                    }
                    m += 1;
                }
                let psi_f = if psi_v == Failure { psi_d } else { NEVER };
                term_f.push((l, psi_f.min(first_phi_fail)));
            }
            let mut k = kb;
            loop {
                if k == NEVER {
                    break;
                }
                let worst = term_f.iter().filter(|(l, _)| *l <= k).map(|&(_, d)| d).max().unwrap_or(0);
                if worst <= k {
                    break;
                }
                k = worst;
            }
            (Failure, k)
        })
        .collect()
}
