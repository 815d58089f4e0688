//! Robustness (SEMANTICS.md 6) over random formulas and traces: the offline
//! values against a direct transcription of the table, the online intervals
//! against the offline values and the Boolean monitor, and the tree reward.

use proptest::collection::vec;
use proptest::prelude::*;
use proptest::sample::select;
use proptest::test_runner::Config;

use tbt_core::props::Comparison::{Ge, Gt};
use tbt_core::robustness::{self, Bounds, RobustnessError, RobustnessMonitor};
use tbt_core::time::{diff_ge, diff_le};
use tbt_core::{Formula, Monitor, Node, ObservationError, Props, SignalMonitor, Ternary, Tree};

/// A state: three real signals.
type State = [f64; 3];

/// `p`: `x0 >= 0` (robustness `x0`); `q`: `x1 > 0` (robustness `x1`, false
/// at 0); `r`: `x2 > 0` as a Boolean proposition (`±∞`).
fn props() -> Props<State> {
    Props::new()
        .with_comparison("p", |s: &State| s[0], Ge, |_: &State| 0.0)
        .with_comparison("q", |s: &State| s[1], Gt, |_: &State| 0.0)
        .with("r", |s: &State| s[2] > 0.0)
}

/// The robustness of a proposition, written out again for the reference.
fn prop_rho(name: &str, s: &State) -> f64 {
    match name {
        "p" => s[0],
        "q" => s[1],
        _ if s[2] > 0.0 => f64::INFINITY,
        _ => f64::NEG_INFINITY,
    }
}

// ---------------------------------------------------------------- reference

/// `ρ(f, i)` on the trace `times`/`states` (closed at its end), straight
/// from the table of SEMANTICS.md 6.
fn naive(f: &Formula, i: usize, times: &[f64], states: &[State]) -> f64 {
    let r = |g: &Formula, l: usize| naive(g, l, times, states);
    let window = |a: f64, b: f64| {
        (i..times.len()).filter(move |&l| diff_ge(times[l], times[i], a) && diff_le(times[l], times[i], b))
    };
    match f {
        Formula::True => f64::INFINITY,
        Formula::False => f64::NEG_INFINITY,
        Formula::Prop(p) => prop_rho(p, &states[i]),
        Formula::Not(g) => -r(g, i),
        Formula::And(gs) => gs.iter().map(|g| r(g, i)).fold(f64::INFINITY, f64::min),
        Formula::Or(gs) => gs.iter().map(|g| r(g, i)).fold(f64::NEG_INFINITY, f64::max),
        Formula::Implies(g, h) => (-r(g, i)).max(r(h, i)),
        Formula::Eventually(iv, g) => window(iv.lo(), iv.hi()).map(|l| r(g, l)).fold(f64::NEG_INFINITY, f64::max),
        Formula::Always(iv, g) => window(iv.lo(), iv.hi()).map(|l| r(g, l)).fold(f64::INFINITY, f64::min),
        Formula::Until(iv, g, h) => window(iv.lo(), iv.hi())
            .map(|l| (i..l).map(|m| r(g, m)).fold(r(h, l), f64::min))
            .fold(f64::NEG_INFINITY, f64::max),
    }
}

/// The interval of `ρ(f, i)` after the prefix `times`/`states` (no
/// observation after its last one yet), straight from SEMANTICS.md 6: the
/// table in interval arithmetic, every position of an open window that is
/// not observed yet contributing `[-∞, +∞]`.
fn naive_bounds(f: &Formula, i: usize, times: &[f64], states: &[State]) -> Bounds {
    let last = times[times.len() - 1];
    let r = |g: &Formula, l: usize| naive_bounds(g, l, times, states);
    let window = |a: f64, b: f64| {
        (i..times.len()).filter(move |&l| diff_ge(times[l], times[i], a) && diff_le(times[l], times[i], b))
    };
    // A later observation can still fall in `[t_i + a, t_i + b]`.
    let open = |b: f64| !diff_ge(last, times[i], b);
    let min = |x: Bounds, y: Bounds| Bounds { lo: x.lo.min(y.lo), hi: x.hi.min(y.hi) };
    let max = |x: Bounds, y: Bounds| Bounds { lo: x.lo.max(y.lo), hi: x.hi.max(y.hi) };
    let neg = |x: Bounds| Bounds { lo: -x.hi, hi: -x.lo };
    let (top, bottom) = (Bounds::point(f64::INFINITY), Bounds::point(f64::NEG_INFINITY));
    match f {
        Formula::True => top,
        Formula::False => bottom,
        Formula::Prop(p) => Bounds::point(prop_rho(p, &states[i])),
        Formula::Not(g) => neg(r(g, i)),
        Formula::And(gs) => gs.iter().map(|g| r(g, i)).fold(top, min),
        Formula::Or(gs) => gs.iter().map(|g| r(g, i)).fold(bottom, max),
        Formula::Implies(g, h) => max(neg(r(g, i)), r(h, i)),
        Formula::Eventually(iv, g) => {
            let seen = window(iv.lo(), iv.hi()).map(|l| r(g, l)).fold(bottom, max);
            if open(iv.hi()) { max(seen, Bounds::UNKNOWN) } else { seen }
        }
        Formula::Always(iv, g) => {
            let seen = window(iv.lo(), iv.hi()).map(|l| r(g, l)).fold(top, min);
            if open(iv.hi()) { min(seen, Bounds::UNKNOWN) } else { seen }
        }
        Formula::Until(iv, g, h) => {
            let seen = window(iv.lo(), iv.hi()).map(|l| (i..l).map(|m| r(g, m)).fold(r(h, l), min)).fold(bottom, max);
            if open(iv.hi()) {
                // A later `l`: psi unknown there, phi on `[i, l)` seen up to the last observation.
                let later = (i..times.len()).map(|m| r(g, m)).fold(Bounds::UNKNOWN, min);
                max(seen, later)
            } else {
                seen
            }
        }
    }
}

// ---------------------------------------------------------------- generators

fn interval() -> impl Strategy<Value = (f64, f64)> {
    let lo = [0.0, 0.5, 1.0, 2.0];
    let hi = [0.5, 1.0, 1.5, 2.0, 3.0, 4.0];
    let pairs: Vec<(f64, f64)> =
        lo.iter().flat_map(|&a| hi.iter().filter(move |&&b| a < b).map(move |&b| (a, b))).collect();
    select(pairs)
}

fn formula() -> BoxedStrategy<Formula> {
    let atom = prop_oneof![
        1 => Just(Formula::True),
        1 => Just(Formula::False),
        10 => select(vec!["p", "q", "r"]).prop_map(Formula::prop),
    ];
    atom.prop_recursive(3, 20, 3, |inner| {
        prop_oneof![
            2 => inner.clone().prop_map(Formula::not),
            2 => vec(inner.clone(), 0..=3).prop_map(Formula::And),
            2 => vec(inner.clone(), 0..=3).prop_map(Formula::Or),
            1 => (inner.clone(), inner.clone()).prop_map(|(a, b)| a.implies(b)),
            3 => (interval(), inner.clone()).prop_map(|((a, b), f)| Formula::eventually(a, b, f).unwrap()),
            3 => (interval(), inner.clone()).prop_map(|((a, b), f)| Formula::always(a, b, f).unwrap()),
            3 => (interval(), inner.clone(), inner).prop_map(|((a, b), f, g)| Formula::until(f, a, b, g).unwrap()),
        ]
    })
    .boxed()
}

/// Time stamps from dyadic increments (exact window edges), starting at 0
/// or -1, and states from a few values including 0.
fn trace() -> impl Strategy<Value = (Vec<f64>, Vec<State>)> {
    let value = select(vec![-2.0, -1.0, -0.5, 0.0, 0.5, 1.0, 2.0]);
    (
        select(vec![0.0, -1.0]),
        vec((select(vec![0.25, 0.5, 1.0, 1.5, 2.0]), [value.clone(), value.clone(), value]), 0..=18),
    )
        .prop_map(|(start, steps)| {
            let mut t = start;
            let mut times = Vec::new();
            let mut states = Vec::new();
            for (j, (d, s)) in steps.into_iter().enumerate() {
                if j > 0 {
                    t += d;
                }
                times.push(t);
                states.push(s);
            }
            (times, states)
        })
}

fn offline(f: &Formula, times: &[f64], states: &[State]) -> Vec<f64> {
    robustness::signal(f, &props(), times.iter().copied().zip(states)).expect("valid trace")
}

/// `V(f, i)` on every prefix `k >= i`: `verdicts[i][k - i]`, from the tree
/// monitor of the single action `f` run on the observations from `i` on.
fn verdicts(f: &Formula, times: &[f64], states: &[State]) -> Vec<Vec<Ternary>> {
    let tree = std::sync::Arc::new(Tree::new(Node::action(f.clone())).expect("an action"));
    (0..times.len())
        .map(|i| {
            let mut m = Monitor::new(tree.clone(), props()).expect("every proposition");
            (i..times.len()).map(|k| m.step(times[k], &states[k]).expect("increasing").value).collect()
        })
        .collect()
}

fn same(a: f64, b: f64) -> bool {
    a == b || (a.is_nan() && b.is_nan())
}

fn within(inner: Bounds, outer: Bounds) -> bool {
    outer.lo <= inner.lo && inner.hi <= outer.hi && inner.lo <= inner.hi
}

proptest! {
    #![proptest_config(Config { cases: 400, ..Config::default() })]

    /// The offline values are the table of SEMANTICS.md 6, exactly.
    #[test]
    fn offline_is_the_table(f in formula(), (times, states) in trace()) {
        let got = offline(&f, &times, &states);
        prop_assert_eq!(got.len(), times.len());
        for (i, &g) in got.iter().enumerate() {
            let want = naive(&f, i, &times, &states);
            prop_assert!(same(g, want), "{} at {}: {} != {}", f, i, g, want);
        }
    }

    /// The online intervals: they contain the final value, only narrow,
    /// agree in sign with the Boolean verdict on every prefix, are points
    /// once decided (at the latest at the horizon) and then equal the
    /// offline value; `closed_values` is the offline value of the prefix;
    /// `finish` closes everything.
    #[test]
    fn online_intervals(f in formula(), (times, states) in trace()) {
        let full = offline(&f, &times, &states);
        let v = verdicts(&f, &times, &states);
        let h = f.horizon();
        let mut m = RobustnessMonitor::new(&f, props()).expect("every proposition");
        let mut decided: Vec<f64> = Vec::new();
        let mut previous: Vec<Bounds> = Vec::new();
        for k in 0..times.len() {
            let d = m.step(times[k], &states[k]).expect("increasing");
            prop_assert_eq!(d.first, decided.len(), "points come in position order");
            decided.extend_from_slice(d.values);
            let open = m.open_bounds();
            prop_assert_eq!(open.first, decided.len());
            prop_assert_eq!(open.first + open.bounds.len(), k + 1, "one interval per open position");
            let now: Vec<Bounds> =
                decided.iter().map(|&x| Bounds::point(x)).chain(open.bounds.iter().copied()).collect();
            for i in 0..=k {
                let b = now[i];
                prop_assert!(b.contains(full[i]) || (b.is_point() && same(b.lo, full[i])),
                    "{} at {} after {}: {:?} misses {}", f, i, k, b, full[i]);
                if i < previous.len() {
                    prop_assert!(within(b, previous[i]), "{} at {} after {}: {:?} not within {:?}", f, i, k, b, previous[i]);
                }
                let verdict = v[i][k - i];
                if b.lo > 0.0 {
                    prop_assert_eq!(verdict, Ternary::Success, "{} at {} after {}: {:?}", f, i, k, b);
                }
                if b.hi < 0.0 {
                    prop_assert_eq!(verdict, Ternary::Failure, "{} at {} after {}: {:?}", f, i, k, b);
                }
                if diff_ge(times[k], times[i], h) {
                    prop_assert!(i < decided.len(), "{} at {} after {}: not decided at the horizon", f, i, k);
                }
                if i < decided.len() {
                    prop_assert!(same(decided[i], full[i]), "{} at {}: decided {} != offline {}", f, i, decided[i], full[i]);
                }
            }
            let (first, closed) = m.closed_values();
            prop_assert_eq!(first, decided.len());
            let prefix = offline(&f, &times[..=k], &states[..=k]);
            for (j, &c) in closed.iter().enumerate() {
                prop_assert!(same(c, prefix[first + j]), "{} at {} after {}: closed {} != {}", f, first + j, k, c, prefix[first + j]);
                prop_assert!(open.bounds[j].contains(c) || same(c, open.bounds[j].lo));
            }
            previous = now;
        }
        let d = m.finish();
        prop_assert_eq!(d.first, decided.len());
        decided.extend_from_slice(d.values);
        prop_assert_eq!(decided.len(), times.len());
        for i in 0..times.len() {
            prop_assert!(same(decided[i], full[i]));
        }
        prop_assert!(m.finish().values.is_empty(), "finish is idempotent");
        prop_assert!(m.open_bounds().bounds.is_empty());
    }

    /// After every observation, the interval of every position (decided
    /// points and [`RobustnessMonitor::open_bounds`]) is the interval table
    /// recomputed from scratch on the prefix.
    #[test]
    fn open_bounds_are_the_interval_table(f in formula(), (times, states) in trace()) {
        let mut m = RobustnessMonitor::new(&f, props()).expect("every proposition");
        let mut decided: Vec<f64> = Vec::new();
        let mut open = Vec::new();
        for k in 0..times.len() {
            decided.extend_from_slice(m.step(times[k], &states[k]).expect("increasing").values);
            let first = m.open_bounds_into(&mut open);
            prop_assert_eq!(first, decided.len());
            let now = decided.iter().map(|&x| Bounds::point(x)).chain(open.iter().copied());
            for (i, got) in now.enumerate() {
                let want = naive_bounds(&f, i, &times[..=k], &states[..=k]);
                prop_assert!(same(got.lo, want.lo) && same(got.hi, want.hi),
                    "{} at {} after {}: {:?} != {:?}", f, i, k, got, want);
            }
        }
    }

    /// The sign agrees with the signal monitor's values on the whole trace.
    #[test]
    fn sign_agrees_with_the_signal_monitor(f in formula(), (times, states) in trace()) {
        let full = offline(&f, &times, &states);
        let mut m = SignalMonitor::new(&f, props()).expect("every proposition");
        let mut values = Vec::new();
        for k in 0..times.len() {
            values.extend_from_slice(m.step(times[k], &states[k]).expect("increasing").values);
        }
        values.extend_from_slice(m.finish().values);
        for (i, (&rho, &value)) in full.iter().zip(&values).enumerate() {
            if rho > 0.0 {
                prop_assert_eq!(value, Ternary::Success, "{} at {}", f, i);
            }
            if rho < 0.0 {
                prop_assert_eq!(value, Ternary::Failure, "{} at {}", f, i);
            }
        }
    }
}

#[test]
fn bad_input_is_refused_and_changes_nothing() {
    let f = Formula::eventually(0.0, 2.0, Formula::prop("p")).unwrap();
    let mut m = RobustnessMonitor::new(&f, props()).unwrap();
    m.step(0.0, &[1.0, 0.0, 0.0]).unwrap();
    let before = m.open_bounds();
    assert!(matches!(m.step(0.0, &[5.0, 0.0, 0.0]), Err(ObservationError::NotIncreasing { position: 1, .. })));
    assert!(matches!(m.step(f64::NAN, &[5.0, 0.0, 0.0]), Err(ObservationError::NotFinite { .. })));
    assert!(matches!(m.step_robustness(1.0, &[1.0, 2.0]), Err(RobustnessError::Shape { expected: 1, got: 2 })));
    assert_eq!((m.len(), m.open_bounds()), (1, before));
    m.step_robustness(1.0, &[3.0]).unwrap();
    assert_eq!(m.open_bounds().bounds[0], Bounds { lo: 3.0, hi: f64::INFINITY });
    m.finish();
    assert!(matches!(m.step(9.0, &[0.0; 3]), Err(ObservationError::Finished { position: 2 })));
    let missing = RobustnessMonitor::new(&Formula::prop("nope"), props());
    assert!(missing.is_err());
    let err = robustness::signal_of_values(&f, &[0.0, 1.0], &[1.0]).unwrap_err();
    assert_eq!(err.to_string(), "expected 2 robustness values, got 1");
    let err = robustness::signal_of_values(&f, &[1.0, 0.0], &[1.0, 1.0]).unwrap_err();
    assert!(err.to_string().starts_with("observation 1"), "{err}");
}

#[test]
fn props_keep_their_api_and_gain_robustness() {
    let p: Props<State> = Props::new().with("a", |s: &State| s[0] > 0.0).with_robustness(
        "b",
        |s: &State| s[1] >= 1.0,
        |s: &State| s[1] - 1.0,
    );
    assert_eq!(p.names().collect::<Vec<_>>(), ["a", "b"]);
    assert_eq!((p.has_robustness("a"), p.has_robustness("b"), p.has_robustness("c")), (Some(false), Some(true), None));
    assert_eq!(p.robustness("a", &[1.0, 0.0, 0.0]), Some(f64::INFINITY));
    assert_eq!(p.robustness("a", &[-1.0, 0.0, 0.0]), Some(f64::NEG_INFINITY));
    assert_eq!(p.robustness("b", &[0.0, 3.0, 0.0]), Some(2.0));
    // Replacing keeps the position and drops the old robustness function.
    let p = p.with("b", |s: &State| s[1] > 0.0).with("c", |_: &State| true);
    assert_eq!(p.names().collect::<Vec<_>>(), ["a", "b", "c"]);
    assert_eq!(p.has_robustness("b"), Some(false));
    // Strict and non-strict comparisons: the same robustness, `0` decides nothing.
    let p: Props<f64> = Props::new().with_comparison("ge", |x: &f64| *x, Ge, |_: &f64| 3.0).with_comparison(
        "gt",
        |x: &f64| *x,
        Gt,
        |_: &f64| 3.0,
    );
    assert_eq!((p.robustness("ge", &3.0), p.robustness("gt", &3.0)), (Some(0.0), Some(0.0)));
    let mut m =
        Monitor::new(Tree::new(Node::condition(Formula::prop("ge").and(Formula::prop("gt").not()))).unwrap(), p)
            .unwrap();
    assert_eq!(m.step(0.0, &3.0).unwrap().value, Ternary::Success);
}

/// Worked examples of SEMANTICS.md 3.2 with numbers: intervals after each
/// observation.
#[test]
fn worked_intervals() {
    // eventually[0,3] p, times 0..3, x0 = -1, -2, 1, -3.
    let f = Formula::eventually(0.0, 3.0, Formula::prop("p")).unwrap();
    let mut m = RobustnessMonitor::new(&f, props()).unwrap();
    let inf = f64::INFINITY;
    let mut seen = Vec::new();
    for (k, x) in [-1.0, -2.0, 1.0, -3.0].into_iter().enumerate() {
        let d = m.step(k as f64, &[x, 0.0, 0.0]).unwrap();
        seen.push((d.values.to_vec(), m.open_bounds().bounds));
    }
    assert_eq!(seen[0], (vec![], vec![Bounds { lo: -1.0, hi: inf }]));
    assert_eq!(seen[2].1[0], Bounds { lo: 1.0, hi: inf });
    // At t = 3 the window of position 0 is closed: decided, 1.
    assert_eq!(seen[3].0, vec![1.0]);
    assert_eq!(seen[3].1[0], Bounds { lo: 1.0, hi: inf });
    // always[1,3] p at 0: t = 0 lies outside the window.
    let g = Formula::always(1.0, 3.0, Formula::prop("p")).unwrap();
    let rho = robustness::signal_of_values(&g, &[0.0, 1.0, 2.0, 3.0], &[-5.0, 2.0, 1.0, 4.0]).unwrap();
    assert_eq!(rho, [1.0, 1.0, 4.0, inf]);
    // p until[0,5] q: p on [i, l), not at l (ours, and rtamt 0.4.10's); a
    // definition with p also at l is ours of p until (p && q).
    let u = Formula::until(Formula::prop("p"), 0.0, 5.0, Formula::prop("q")).unwrap();
    let rho = robustness::signal_of_values(&u, &[0.0, 1.0, 2.0], &[2.0, -1.0, 3.0, -1.0, -4.0, 5.0]).unwrap();
    assert_eq!(rho, [2.0, 3.0, 5.0]);
    let phi_at_l = Formula::until(Formula::prop("p"), 0.0, 5.0, Formula::prop("p").and(Formula::prop("q"))).unwrap();
    let rho = robustness::signal_of_values(&phi_at_l, &[0.0, 1.0, 2.0], &[2.0, -1.0, 3.0, -1.0, -4.0, 5.0]).unwrap();
    assert_eq!(rho, [-1.0, -1.0, -4.0]);
}
