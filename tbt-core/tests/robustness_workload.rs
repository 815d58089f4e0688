//! Robustness on the `BENCH.md` workload: the online monitor's values
//! against the offline ones and against a direct evaluation of the
//! definitions at period 1, and the memory the online monitor keeps.

#[path = "../benches/workload/mod.rs"]
mod workload;

use tbt_core::robustness::{self, RobustnessMonitor};
use workload::Xy;

/// `ρ(Fi, j)` straight from SEMANTICS.md 6 at period 1, closed at the end:
/// the window `[0, b]` of position `i` is `i ..= min(i + b, n - 1)`.
fn reference(formula: usize, tr: &[Xy]) -> Vec<f64> {
    let n = tr.len();
    let win = |i: usize, b: usize| i..=(i + b).min(n - 1);
    let max = |it: &mut dyn Iterator<Item = f64>| it.fold(f64::NEG_INFINITY, f64::max);
    let eventually = |i: usize, th: f64| max(&mut win(i, 10).map(|j| tr[j].x - th));
    match formula {
        0 => (0..n).map(|i| eventually(i, 0.9)).collect(),
        1 => (0..n).map(|i| win(i, 10).map(|j| 0.95 - tr[j].x).fold(f64::INFINITY, f64::min)).collect(),
        2 => (0..n)
            .map(|i| max(&mut win(i, 10).map(|l| (i..l).map(|m| tr[m].x - 0.5).fold(tr[l].y - 0.9, f64::min))))
            .collect(),
        3 => {
            let inner: Vec<f64> = (0..n).map(|i| eventually(i, 0.9)).collect();
            (0..n).map(|i| win(i, 50).map(|j| inner[j]).fold(f64::INFINITY, f64::min)).collect()
        }
        _ => (0..n)
            .map(|i| workload::F5_THRESHOLDS.iter().map(|&th| eventually(i, th)).fold(f64::INFINITY, f64::min))
            .collect(),
    }
}

#[test]
fn offline_and_online_values_match_the_definitions() {
    let n = 3_000;
    let tr = workload::trace(n);
    let props = workload::robust_props();
    for (fi, (name, f)) in workload::formulas().iter().enumerate() {
        let want = reference(fi, &tr);
        let offline = robustness::signal(f, &props, tr.iter().enumerate().map(|(i, s)| (i as f64, s))).unwrap();
        assert_eq!(offline, want, "{name} offline");
        let h = f.horizon() as usize;
        let mut m = RobustnessMonitor::new(f, props.clone()).unwrap();
        let mut got = Vec::with_capacity(n);
        for (i, s) in tr.iter().enumerate() {
            let d = m.step(i as f64, s).unwrap();
            assert_eq!(d.first, got.len(), "{name}");
            got.extend_from_slice(d.values);
            // Decided at the horizon: position j by observation j + H.
            assert!(got.len() + h > i, "{name}: {} values decided after observation {i}", got.len());
        }
        got.extend_from_slice(m.finish().values);
        assert_eq!(got, want, "{name} online");
        assert!(want.iter().any(|&v| v > 0.0) && want.iter().any(|&v| v < 0.0), "{name}");
    }
}

#[test]
fn memory_stays_within_the_horizon() {
    for (name, f) in workload::formulas() {
        let bound = f.horizon() as usize + 2;
        let (small, small_cap) = workload::peak_retained(&f, 10_000);
        let (large, large_cap) = workload::peak_retained(&f, 100_000);
        assert!(small <= bound, "{name}: {small} observations retained, bound {bound}");
        assert!(large <= bound, "{name}: {large} observations retained, bound {bound}");
        assert!(large_cap <= (4 * bound).max(16), "{name}: room for {large_cap} values, bound {bound}");
        assert_eq!((small, small_cap), (large, large_cap), "{name}: flat");
    }
}
