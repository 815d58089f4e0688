//! The benchmark workload of `BENCH.md`, defined to the bit: the SplitMix64
//! trace, the formulas F1–F5 of the signal workload, and the tree of the tree
//! workload, built with the `tbt-core` API.
//!
//! Shared by the benches (`benches/signal.rs`, `benches/tree.rs`) and by the
//! test of the check values (`tests/bench_workload.rs`); each user needs only
//! part of it.

#![allow(dead_code)]

use tbt_core::robustness::RobustnessMonitor;
use tbt_core::{Formula, Node, Props, Tree};

/// The seed of the SplitMix64 stream.
pub const SEED: u64 = 42;

/// The SplitMix64 increment.
pub const GAMMA: u64 = 0x9E37_79B9_7F4A_7C15;

/// `N` of the benches: observations per run.
pub const N: usize = 1_000_000;

/// The `k`-th SplitMix64 output `z_k` (all arithmetic wrapping on `u64`).
pub fn splitmix64(k: u64) -> u64 {
    let mut z = SEED.wrapping_add(k.wrapping_add(1).wrapping_mul(GAMMA));
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^ (z >> 31)
}

/// `u_k = (z_k >> 11) * 2^-53`, a double in `[0, 1)` (exact: 53 bits).
pub fn uniform(k: u64) -> f64 {
    // 2^-53, exactly.
    const SCALE: f64 = 1.0 / 9_007_199_254_740_992.0;
    (splitmix64(k) >> 11) as f64 * SCALE
}

/// The state of one observation: the two signals.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Xy {
    /// `x_i = u_{2i}`.
    pub x: f64,
    /// `y_i = u_{2i+1}`.
    pub y: f64,
}

/// The observation at position `i` (its time stamp is `i`).
pub fn observation(i: usize) -> Xy {
    let k = 2 * i as u64;
    Xy { x: uniform(k), y: uniform(k + 1) }
}

/// The first `n` observations; observation `i` is at time `i`.
pub fn trace(n: usize) -> Vec<Xy> {
    (0..n).map(observation).collect()
}

/// The thresholds of F5's ten terms, `0.5 + 0.05 k` for `k = 0 … 9`, as the
/// decimal literals of the formula.
pub const F5_THRESHOLDS: [f64; 10] = [0.50, 0.55, 0.60, 0.65, 0.70, 0.75, 0.80, 0.85, 0.90, 0.95];

/// The name of the proposition `x >= th` (th in hundredths: `x_ge_055`).
fn x_ge(th: f64) -> String {
    format!("x_ge_{:03}", (th * 100.0).round() as u32)
}

fn ev(b: f64, phi: Formula) -> Formula {
    Formula::eventually(0.0, b, phi).expect("valid interval")
}

fn alw(b: f64, phi: Formula) -> Formula {
    Formula::always(0.0, b, phi).expect("valid interval")
}

fn until(phi: Formula, b: f64, psi: Formula) -> Formula {
    Formula::until(phi, 0.0, b, psi).expect("valid interval")
}

/// `F1 = eventually[0,10] (x >= 0.9)`.
pub fn f1() -> Formula {
    ev(10.0, Formula::prop(x_ge(0.9)))
}

/// `F2 = always[0,10] (x <= 0.95)`.
pub fn f2() -> Formula {
    alw(10.0, Formula::prop("x_le_095"))
}

/// `F3 = (x >= 0.5) until[0,10] (y >= 0.9)`.
pub fn f3() -> Formula {
    until(Formula::prop(x_ge(0.5)), 10.0, Formula::prop("y_ge_090"))
}

/// `F4 = always[0,50] eventually[0,10] (x >= 0.9)`.
pub fn f4() -> Formula {
    alw(50.0, ev(10.0, Formula::prop(x_ge(0.9))))
}

/// `F5 = eventually[0,10] (x >= 0.50) && … && eventually[0,10] (x >= 0.95)`.
pub fn f5() -> Formula {
    Formula::And(F5_THRESHOLDS.iter().map(|&th| ev(10.0, Formula::prop(x_ge(th)))).collect())
}

/// F1 … F5 with their names.
pub fn formulas() -> [(&'static str, Formula); 5] {
    [("F1", f1()), ("F2", f2()), ("F3", f3()), ("F4", f4()), ("F5", f5())]
}

/// Every proposition of the workload, as a closure over [`Xy`].
pub fn props() -> Props<Xy> {
    let mut p = Props::new()
        .with("x_le_095", |s: &Xy| s.x <= 0.95)
        .with("y_ge_090", |s: &Xy| s.y >= 0.9)
        .with("x_lt_100", |s: &Xy| s.x < 1.0)
        .with("x_ge_000", |s: &Xy| s.x >= 0.0);
    for th in F5_THRESHOLDS {
        p.insert(x_ge(th), move |s: &Xy| s.x >= th);
    }
    p
}

/// The formula of leaf `Lj` of the tree workload.
pub fn leaf(j: usize) -> Formula {
    match j % 3 {
        0 => ev(1000.0, Formula::prop(x_ge(0.9))),
        1 => alw(10.0, Formula::prop("x_lt_100")),
        _ => until(Formula::prop(x_ge(0.0)), 1000.0, Formula::prop("y_ge_090")),
    }
}

/// Number of leaves of the tree workload.
pub const LEAVES: usize = 100;

/// `repeat(1000000000) sequence { L0 … L99 }`.
pub fn tree_node() -> Node {
    Node::repeat(1_000_000_000, Node::sequence((0..LEAVES).map(|j| Node::action(leaf(j)).label(format!("L{j}")))))
}

/// The validated tree of the tree workload.
pub fn tree() -> Tree {
    Tree::new(tree_node()).expect("the workload tree is valid")
}

/// Every proposition of the workload with its robustness (SEMANTICS.md 6):
/// `x >= c` has robustness `x - c`, `x <= c` (or `<`) has `c - x`.
pub fn robust_props() -> Props<Xy> {
    use tbt_core::props::Comparison::{Ge, Le, Lt};
    let mut p = Props::new()
        .with_comparison("x_le_095", |s: &Xy| s.x, Le, |_: &Xy| 0.95)
        .with_comparison("y_ge_090", |s: &Xy| s.y, Ge, |_: &Xy| 0.9)
        .with_comparison("x_lt_100", |s: &Xy| s.x, Lt, |_: &Xy| 1.0)
        .with_comparison("x_ge_000", |s: &Xy| s.x, Ge, |_: &Xy| 0.0);
    for th in F5_THRESHOLDS {
        p = p.with_comparison(x_ge(th), |s: &Xy| s.x, Ge, move |_: &Xy| th);
    }
    p
}

/// The peak of [`RobustnessMonitor::retained`] (observations still held)
/// and of [`RobustnessMonitor::capacity`] (room in the largest buffer) while
/// the online robustness monitor of `f` runs over the first `n`
/// observations of the trace and `finish`es. Shared by the memory test
/// (`tests/robustness_workload.rs`) and the table the robustness bench
/// prints.
pub fn peak_retained(f: &Formula, n: usize) -> (usize, usize) {
    let mut m = RobustnessMonitor::new(f, robust_props()).expect("every proposition is defined");
    let (mut peak, mut cap) = (0, 0);
    for i in 0..n {
        let decided = m.step(i as f64, &observation(i)).expect("increasing time stamps").values.len();
        std::hint::black_box(decided);
        peak = peak.max(m.retained());
        cap = cap.max(m.capacity());
    }
    std::hint::black_box(m.finish().values.len());
    (peak.max(m.retained()), cap.max(m.capacity()))
}
