//! The benchmark workload of `BENCH.md`: its check values, its formulas and
//! tree, the values the signal monitor computes on it (against a direct
//! evaluation of the definitions), and the memory the signal monitor keeps.

#[path = "../benches/workload/mod.rs"]
mod workload;

use tbt_core::{Formula, Monitor, NodeId, NodeKind, NodeStatus, SignalMonitor, Ternary, Verdict};
use workload::Xy;

/// `BENCH.md` check values: `u_0` and `u_1` with 17 significant digits.
/// Derived once from the SplitMix64 definition with the same `u64` arithmetic
/// outside Rust (arbitrary-precision integers masked to 64 bits).
#[test]
fn check_values_u0_u1() {
    assert_eq!(workload::splitmix64(0), 0xBDD7_3226_2FEB_6E95);
    assert_eq!(workload::splitmix64(1), 0x28EF_E333_B266_F103);
    assert_eq!(workload::splitmix64(0) >> 11, 6_679_422_623_415_661);
    assert_eq!(workload::splitmix64(1) >> 11, 1_440_344_771_546_334);
    assert_eq!(format!("{:.16e}", workload::uniform(0)), "7.4156487877182331e-1");
    assert_eq!(format!("{:.16e}", workload::uniform(1)), "1.5991039287692010e-1");
}

#[test]
fn trace_interleaves_x_and_y() {
    let tr = workload::trace(2);
    assert_eq!(tr[0], Xy { x: workload::uniform(0), y: workload::uniform(1) });
    assert_eq!(tr[1], Xy { x: workload::uniform(2), y: workload::uniform(3) });
    assert_eq!(format!("{:.16e}", tr[1].x), "2.7860113025513866e-1");
    assert_eq!(format!("{:.16e}", tr[1].y), "3.4419071652363753e-1");
    // 53-bit mantissas scaled by 2^-53: always in [0, 1).
    assert!(workload::trace(10_000).iter().all(|s| (0.0..1.0).contains(&s.x) && (0.0..1.0).contains(&s.y)));
}

#[test]
fn formulas_as_written() {
    let shown: Vec<String> = workload::formulas().iter().map(|(_, f)| f.to_string()).collect();
    assert_eq!(shown[0], "eventually[0, 10] x_ge_090");
    assert_eq!(shown[1], "always[0, 10] x_le_095");
    assert_eq!(shown[2], "x_ge_050 until[0, 10] y_ge_090");
    assert_eq!(shown[3], "always[0, 50] eventually[0, 10] x_ge_090");
    let horizons: Vec<f64> = workload::formulas().iter().map(|(_, f)| f.horizon()).collect();
    assert_eq!(horizons, [10.0, 10.0, 10.0, 60.0, 10.0]);
}

/// The value of proposition `name` on a state with this `x`.
fn read_prop(name: &str, x: f64) -> Ternary {
    let mut m = SignalMonitor::new(&Formula::prop(name), workload::props()).expect("every proposition is defined");
    m.step(0.0, &Xy { x, y: 0.0 }).expect("first observation").values[0]
}

#[test]
fn f5_has_ten_terms_with_thresholds_half_plus_k_twentieths() {
    let Formula::And(terms) = workload::f5() else { panic!("F5 is a conjunction") };
    assert_eq!(terms.len(), 10);
    for (k, term) in terms.iter().enumerate() {
        let th = 0.5 + 0.05 * k as f64;
        let Formula::Eventually(iv, p) = term else { panic!("term {k} is an eventually") };
        assert_eq!((iv.lo(), iv.hi()), (0.0, 10.0));
        let name = format!("x_ge_{:03}", 50 + 5 * k);
        assert_eq!(**p, Formula::prop(name.as_str()));
        assert!((workload::F5_THRESHOLDS[k] - th).abs() < 1e-12);
        assert_eq!(read_prop(&name, th + 1e-9), Ternary::Success, "{name}");
        assert_eq!(read_prop(&name, th - 1e-9), Ternary::Failure, "{name}");
    }
    assert_eq!(workload::f5().props().len(), 10);
}

/// `V(Fi, j)` for every position `j` of `tr`, straight from the definitions
/// (SEMANTICS.md 3.1) at period 1 after `finish()`: the window `[0, b]` of
/// position `i` is `i ..= min(i + b, n - 1)`.
fn reference(formula: usize, tr: &[Xy]) -> Vec<bool> {
    let n = tr.len();
    let win = |i: usize, b: usize| i..=(i + b).min(n - 1);
    let eventually = |i: usize, th: f64| win(i, 10).any(|j| tr[j].x >= th);
    match formula {
        0 => (0..n).map(|i| eventually(i, 0.9)).collect(),
        1 => (0..n).map(|i| win(i, 10).all(|j| tr[j].x <= 0.95)).collect(),
        2 => (0..n).map(|i| win(i, 10).any(|l| tr[l].y >= 0.9 && (i..l).all(|m| tr[m].x >= 0.5))).collect(),
        3 => {
            let inner: Vec<bool> = (0..n).map(|i| eventually(i, 0.9)).collect();
            (0..n).map(|i| win(i, 50).all(|j| inner[j])).collect()
        }
        _ => (0..n).map(|i| workload::F5_THRESHOLDS.iter().all(|&th| eventually(i, th))).collect(),
    }
}

#[test]
fn signal_values_match_the_definitions() {
    let n = 5_000;
    let tr = workload::trace(n);
    for (fi, (name, f)) in workload::formulas().iter().enumerate() {
        let h = f.horizon() as usize;
        let mut m = SignalMonitor::new(f, workload::props()).expect("every proposition is defined");
        let mut got = Vec::with_capacity(n);
        for (i, s) in tr.iter().enumerate() {
            let d = m.step(i as f64, s).expect("increasing time stamps");
            assert_eq!(d.first, got.len(), "{name}: values come in position order");
            got.extend_from_slice(d.values);
            // Bounded: at period 1 position `j` is decided by observation `j + H`.
            assert!(got.len() + h > i, "{name}: {} values decided after observation {i}", got.len());
        }
        let d = m.finish();
        assert_eq!(d.first, got.len());
        got.extend_from_slice(d.values);
        assert_eq!(got.len(), n, "{name}: one value per position");
        let want = reference(fi, &tr);
        for (i, (&g, &w)) in got.iter().zip(&want).enumerate() {
            let w = if w { Ternary::Success } else { Ternary::Failure };
            assert_eq!(g, w, "{name} at position {i}");
        }
        // The workload exercises both outcomes.
        assert!(got.contains(&Ternary::Success) && got.contains(&Ternary::Failure), "{name}");
    }
}

/// Peak `retained()` and `capacity()` over a run of `n` observations at period 1.
fn peak_retained(f: &Formula, n: usize) -> (usize, usize) {
    let mut m = SignalMonitor::new(f, workload::props()).expect("every proposition is defined");
    let (mut peak, mut cap) = (0, 0);
    for i in 0..n {
        m.step(i as f64, &workload::observation(i)).expect("increasing time stamps");
        peak = peak.max(m.retained());
        cap = cap.max(m.capacity());
    }
    m.finish();
    (peak.max(m.retained()), cap.max(m.capacity()))
}

#[test]
fn memory_stays_within_the_horizon() {
    for (name, f) in workload::formulas() {
        let bound = f.horizon() as usize + 2;
        let (small, small_cap) = peak_retained(&f, 10_000);
        let (large, large_cap) = peak_retained(&f, 100_000);
        assert!(small <= bound, "{name}: {small} observations retained, bound {bound}");
        assert!(large <= bound, "{name}: {large} observations retained, bound {bound}");
        assert!(large_cap <= (4 * bound).max(16), "{name}: room for {large_cap} observations, bound {bound}");
        // Flat: ten times the trace, the same peak.
        assert_eq!((small, small_cap), (large, large_cap), "{name}");
    }
}

#[test]
fn tree_has_102_nodes() {
    let tree = workload::tree();
    assert_eq!(tree.len(), 102);
    let root = tree.node(NodeId::ROOT);
    assert_eq!(*root.kind(), NodeKind::Repeat(1_000_000_000));
    let seq = tree.node(root.children()[0]);
    assert_eq!(*seq.kind(), NodeKind::Sequence);
    assert_eq!(seq.children().len(), 100);
    for (j, &c) in seq.children().iter().enumerate() {
        let leaf = tree.node(c);
        assert_eq!(leaf.label(), Some(format!("L{j}").as_str()));
        let NodeKind::Action(f) = leaf.kind() else { panic!("L{j} is an action") };
        let want = match j % 3 {
            0 => "eventually[0, 1000] x_ge_090",
            1 => "always[0, 10] x_lt_100",
            _ => "x_ge_000 until[0, 1000] y_ge_090",
        };
        assert_eq!(f.to_string(), want, "L{j}");
    }
}

#[test]
fn no_leaf_fails_on_the_first_ten_thousand_observations() {
    let n = 10_000;
    let tr = workload::trace(n);
    let mut m = Monitor::new(workload::tree(), workload::props()).expect("every proposition is defined");
    let seq = m.tree().node(NodeId::ROOT).children()[0];
    let mut rounds = std::collections::BTreeSet::new();
    let mut leaf_successes = 0usize;
    let mut last: Vec<NodeStatus> = m.statuses();
    for (i, s) in tr.iter().enumerate() {
        assert_eq!(m.step(i as f64, s).expect("increasing time stamps"), Verdict::RUNNING, "at {i}");
        let now = m.statuses();
        for (id, st) in now.iter().enumerate() {
            assert!(!matches!(st, NodeStatus::Done { value: Ternary::Failure, .. }), "node {id} fails at {i}: {st}");
            if id >= 2 && st != &last[id] && matches!(st, NodeStatus::Done { value: Ternary::Success, .. }) {
                leaf_successes += 1;
            }
        }
        if let NodeStatus::Running { since } = m.status(seq) {
            rounds.insert(since);
        }
        last = now;
    }
    // The tree keeps handing over and restarting: the sequence has been
    // started more than once, and leaves have succeeded more than 100 times.
    assert!(rounds.len() > 1, "the sequence restarted: {rounds:?}");
    assert!(leaf_successes > 100, "{leaf_successes} leaf successes seen");
    // Independently of the tree: on this prefix, every value of the three leaf
    // formulas that is decided before the end of the trace is a success.
    for j in 0..3 {
        let f = workload::leaf(j);
        let mut sm = SignalMonitor::new(&f, workload::props()).expect("every proposition is defined");
        let mut decided = 0;
        for (i, s) in tr.iter().enumerate() {
            let d = sm.step(i as f64, s).expect("increasing time stamps");
            assert!(d.values.iter().all(|&v| v == Ternary::Success), "{f} fails at a position before {i}");
            decided += d.values.len();
        }
        assert!(decided >= n - f.horizon() as usize, "{f}: {decided} values decided");
    }
}
