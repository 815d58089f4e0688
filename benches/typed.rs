//! The typed automata of `tbt!` (`NAME::automaton_monitor()`) against the
//! `Monitor` of the same spec, on the mission spec (paper Fig. 2), the
//! pick-and-place spec (`examples/specs/pick_and_place.tbt`, written with
//! `tbt!`) and the tree workload of `BENCH.md`; and, on the mission, against
//! a monitor written by hand for that one tree (the floor).
//!
//! Run with `cargo bench --bench typed`. Every run starts from a fresh
//! monitor made outside the measured time, steps it over the whole trace and
//! finishes it.
//!
//! Criterion measures one row after the other, so a change in the machine's
//! speed between rows shifts their ratio. `TBT_TYPED_ALTERNATE=31 cargo bench
//! --bench typed` instead samples every monitor of a spec once per round,
//! in turn, for 31 rounds, and prints the fastest and median samples and the
//! median of the per-round ratios. `TBT_TYPED_ONCE=SPEC/MONITOR` runs one
//! monitor once, for an instruction counter.

#[path = "../tbt-core/benches/workload/mod.rs"]
mod workload;

use std::hint::black_box;
use std::time::{Duration, Instant};

use criterion::{BatchSize, Criterion, SamplingMode, Throughput, criterion_group};
use tbt::time::cmp_diff;
use tbt::{Monitor, Ternary, Verdict};
use workload::Xy;

/// The mobile robot of the mission.
#[derive(Clone, Copy, Debug)]
pub struct Robot {
    cell: (i32, i32),
    battery: f64,
}

tbt::tbt! {
    /// Reach A; if the battery is low, recharge; then reach B (paper Fig. 2).
    pub spec Mission for Robot {
        prop at_a = |r| r.cell == (1, 8);
        prop at_b = |r| r.cell == (8, 8);
        prop at_charger = |r| r.cell == (5, 1);
        prop charged = |r| r.battery > 80.0;

        mission: sequence {
            reach_a: eventually[0, 30] at_a;
            recharge_if_low: selector {
                enough: condition charged;
                go_charge: eventually[0, 30] at_charger;
            }
            reach_b: eventually[0, 30] at_b;
        }
    }
}

/// The arm of the pick-and-place task.
#[derive(Clone, Copy, Debug)]
pub struct Arm {
    ee: [f64; 3],
    cube: [f64; 3],
    gripper: f64,
}

fn dist(p: [f64; 3], q: [f64; 3]) -> f64 {
    ((p[0] - q[0]).powi(2) + (p[1] - q[1]).powi(2) + (p[2] - q[2]).powi(2)).sqrt()
}

/// Where the cube goes.
const TARGET: [f64; 3] = [0.6, -0.2, 0.1];

tbt::tbt! {
    /// The pick-and-place task of the paper (Sec. 6.2, Fig. 8), as in
    /// `examples/specs/pick_and_place.tbt` (`T = 50`, `HOLD = 2`).
    pub spec PickAndPlace for Arm {
        prop near_cube = |a| dist(a.ee, a.cube) <= 0.05;
        prop grasped = |a| a.gripper <= 0.1;
        prop cube_at_target = |a| dist(a.cube, TARGET) <= 0.05;

        pick_and_place: sequence {
            reach_object: eventually[0, 50] always[0, 2] near_cube;
            grasp_object: eventually[0, 50] grasped;
            move_obj2target: eventually[0, 50] cube_at_target;
        }
    }
}

tbt::tbt! {
    /// The tree workload of `BENCH.md`: `repeat(1000000000) sequence { L0 … L99 }`.
    pub spec Workload for Xy {
        prop x_ge_090 = |s| s.x >= 0.9;
        prop x_lt_100 = |s| s.x < 1.0;
        prop x_ge_000 = |s| s.x >= 0.0;
        prop y_ge_090 = |s| s.y >= 0.9;

        repeat(1000000000) sequence {
            l0: eventually[0, 1000] x_ge_090;
            l1: always[0, 10] x_lt_100;
            l2: x_ge_000 until[0, 1000] y_ge_090;
            l3: eventually[0, 1000] x_ge_090;
            l4: always[0, 10] x_lt_100;
            l5: x_ge_000 until[0, 1000] y_ge_090;
            l6: eventually[0, 1000] x_ge_090;
            l7: always[0, 10] x_lt_100;
            l8: x_ge_000 until[0, 1000] y_ge_090;
            l9: eventually[0, 1000] x_ge_090;
            l10: always[0, 10] x_lt_100;
            l11: x_ge_000 until[0, 1000] y_ge_090;
            l12: eventually[0, 1000] x_ge_090;
            l13: always[0, 10] x_lt_100;
            l14: x_ge_000 until[0, 1000] y_ge_090;
            l15: eventually[0, 1000] x_ge_090;
            l16: always[0, 10] x_lt_100;
            l17: x_ge_000 until[0, 1000] y_ge_090;
            l18: eventually[0, 1000] x_ge_090;
            l19: always[0, 10] x_lt_100;
            l20: x_ge_000 until[0, 1000] y_ge_090;
            l21: eventually[0, 1000] x_ge_090;
            l22: always[0, 10] x_lt_100;
            l23: x_ge_000 until[0, 1000] y_ge_090;
            l24: eventually[0, 1000] x_ge_090;
            l25: always[0, 10] x_lt_100;
            l26: x_ge_000 until[0, 1000] y_ge_090;
            l27: eventually[0, 1000] x_ge_090;
            l28: always[0, 10] x_lt_100;
            l29: x_ge_000 until[0, 1000] y_ge_090;
            l30: eventually[0, 1000] x_ge_090;
            l31: always[0, 10] x_lt_100;
            l32: x_ge_000 until[0, 1000] y_ge_090;
            l33: eventually[0, 1000] x_ge_090;
            l34: always[0, 10] x_lt_100;
            l35: x_ge_000 until[0, 1000] y_ge_090;
            l36: eventually[0, 1000] x_ge_090;
            l37: always[0, 10] x_lt_100;
            l38: x_ge_000 until[0, 1000] y_ge_090;
            l39: eventually[0, 1000] x_ge_090;
            l40: always[0, 10] x_lt_100;
            l41: x_ge_000 until[0, 1000] y_ge_090;
            l42: eventually[0, 1000] x_ge_090;
            l43: always[0, 10] x_lt_100;
            l44: x_ge_000 until[0, 1000] y_ge_090;
            l45: eventually[0, 1000] x_ge_090;
            l46: always[0, 10] x_lt_100;
            l47: x_ge_000 until[0, 1000] y_ge_090;
            l48: eventually[0, 1000] x_ge_090;
            l49: always[0, 10] x_lt_100;
            l50: x_ge_000 until[0, 1000] y_ge_090;
            l51: eventually[0, 1000] x_ge_090;
            l52: always[0, 10] x_lt_100;
            l53: x_ge_000 until[0, 1000] y_ge_090;
            l54: eventually[0, 1000] x_ge_090;
            l55: always[0, 10] x_lt_100;
            l56: x_ge_000 until[0, 1000] y_ge_090;
            l57: eventually[0, 1000] x_ge_090;
            l58: always[0, 10] x_lt_100;
            l59: x_ge_000 until[0, 1000] y_ge_090;
            l60: eventually[0, 1000] x_ge_090;
            l61: always[0, 10] x_lt_100;
            l62: x_ge_000 until[0, 1000] y_ge_090;
            l63: eventually[0, 1000] x_ge_090;
            l64: always[0, 10] x_lt_100;
            l65: x_ge_000 until[0, 1000] y_ge_090;
            l66: eventually[0, 1000] x_ge_090;
            l67: always[0, 10] x_lt_100;
            l68: x_ge_000 until[0, 1000] y_ge_090;
            l69: eventually[0, 1000] x_ge_090;
            l70: always[0, 10] x_lt_100;
            l71: x_ge_000 until[0, 1000] y_ge_090;
            l72: eventually[0, 1000] x_ge_090;
            l73: always[0, 10] x_lt_100;
            l74: x_ge_000 until[0, 1000] y_ge_090;
            l75: eventually[0, 1000] x_ge_090;
            l76: always[0, 10] x_lt_100;
            l77: x_ge_000 until[0, 1000] y_ge_090;
            l78: eventually[0, 1000] x_ge_090;
            l79: always[0, 10] x_lt_100;
            l80: x_ge_000 until[0, 1000] y_ge_090;
            l81: eventually[0, 1000] x_ge_090;
            l82: always[0, 10] x_lt_100;
            l83: x_ge_000 until[0, 1000] y_ge_090;
            l84: eventually[0, 1000] x_ge_090;
            l85: always[0, 10] x_lt_100;
            l86: x_ge_000 until[0, 1000] y_ge_090;
            l87: eventually[0, 1000] x_ge_090;
            l88: always[0, 10] x_lt_100;
            l89: x_ge_000 until[0, 1000] y_ge_090;
            l90: eventually[0, 1000] x_ge_090;
            l91: always[0, 10] x_lt_100;
            l92: x_ge_000 until[0, 1000] y_ge_090;
            l93: eventually[0, 1000] x_ge_090;
            l94: always[0, 10] x_lt_100;
            l95: x_ge_000 until[0, 1000] y_ge_090;
            l96: eventually[0, 1000] x_ge_090;
            l97: always[0, 10] x_lt_100;
            l98: x_ge_000 until[0, 1000] y_ge_090;
            l99: eventually[0, 1000] x_ge_090;
        }
    }
}

/// The mission, written by hand for this one tree: the floor of what a
/// monitor of it can cost (the verdict only, no node statuses).
#[derive(Clone, Copy, Debug)]
struct HandWritten {
    /// 0: reach A, 1: go charge, 2: reach B, 3: decided.
    phase: u8,
    start: f64,
    next: usize,
    verdict: Verdict,
}

impl HandWritten {
    fn new() -> HandWritten {
        HandWritten { phase: 0, start: 0.0, next: 0, verdict: Verdict::RUNNING }
    }

    /// One `eventually[0, 30] p` leaf started at `self.start`: `Some(value)` once decided.
    fn reach(&self, t: f64, p: bool) -> Option<bool> {
        if cmp_diff(t, self.start, 30.0).is_le() && p {
            Some(true)
        } else if cmp_diff(t, self.start, 30.0).is_ge() {
            Some(false)
        } else {
            None
        }
    }

    fn decide(&mut self, value: bool, k: usize) {
        self.phase = 3;
        self.verdict = Verdict { value: Ternary::from_bool(value), at: Some(k) };
    }

    fn step(&mut self, t: f64, r: &Robot) -> Verdict {
        let k = self.next;
        if k == 0 {
            self.start = t;
        }
        self.next += 1;
        if self.phase == 0 {
            match self.reach(t, r.cell == (1, 8)) {
                Some(true) => {
                    self.start = t;
                    self.phase = if r.battery > 80.0 { 2 } else { 1 };
                }
                Some(false) => self.decide(false, k),
                None => {}
            }
        }
        if self.phase == 1 {
            match self.reach(t, r.cell == (5, 1)) {
                Some(true) => {
                    self.start = t;
                    self.phase = 2;
                }
                Some(false) => self.decide(false, k),
                None => {}
            }
        }
        if self.phase == 2
            && let Some(value) = self.reach(t, r.cell == (8, 8))
        {
            self.decide(value, k);
        }
        self.verdict
    }
}

/// The mission's trace: A at 25 (battery low), the charger at 50, B at 75.
fn mission_trace() -> Vec<Robot> {
    (0..90)
        .map(|i| {
            let cell = match i {
                25 => (1, 8),
                50 => (5, 1),
                75 => (8, 8),
                _ => (0, 0),
            };
            Robot { cell, battery: 40.0 }
        })
        .collect()
}

/// The arm's trace: near the cube from 30 to 34, grasped at 60, the cube at
/// the target at 100.
fn arm_trace() -> Vec<Arm> {
    (0..150)
        .map(|i| {
            let ee = if (30..=34).contains(&i) { [0.3, 0.3, 0.0] } else { [0.0, 0.0, 0.5] };
            let cube = if i >= 100 { TARGET } else { [0.3, 0.31, 0.0] };
            let gripper = if i >= 60 { 0.05 } else { 0.8 };
            Arm { ee, cube, gripper }
        })
        .collect()
}

/// Steps anything with `step(t, &state)` over `trace` at period 1.
macro_rules! run {
    ($m:expr, $trace:expr) => {{
        let m = $m;
        for (i, s) in $trace.iter().enumerate() {
            black_box(m.step(i as f64, s).expect("increasing time stamps"));
        }
        m.finish()
    }};
}

fn mission(c: &mut Criterion) {
    let trace = mission_trace();
    let mut group = c.benchmark_group("typed/mission");
    group.throughput(Throughput::Elements(trace.len() as u64));
    group.bench_function("monitor", |b| {
        b.iter_batched_ref(Mission::monitor, |m: &mut Monitor<Robot>| run!(m, black_box(&trace)), BatchSize::SmallInput)
    });
    group.bench_function("typed", |b| {
        b.iter_batched_ref(Mission::automaton_monitor, |m| run!(m, black_box(&trace)), BatchSize::SmallInput)
    });
    group.bench_function("hand_written", |b| {
        b.iter_batched_ref(
            HandWritten::new,
            |m| {
                for (i, s) in black_box(&trace).iter().enumerate() {
                    black_box(m.step(i as f64, s));
                }
                m.verdict
            },
            BatchSize::SmallInput,
        )
    });
    group.finish();
}

fn pick_and_place(c: &mut Criterion) {
    let trace = arm_trace();
    let mut group = c.benchmark_group("typed/pick_and_place");
    group.throughput(Throughput::Elements(trace.len() as u64));
    group.bench_function("monitor", |b| {
        b.iter_batched_ref(
            PickAndPlace::monitor,
            |m: &mut Monitor<Arm>| run!(m, black_box(&trace)),
            BatchSize::SmallInput,
        )
    });
    group.bench_function("typed", |b| {
        b.iter_batched_ref(PickAndPlace::automaton_monitor, |m| run!(m, black_box(&trace)), BatchSize::SmallInput)
    });
    group.finish();
}

fn tree_workload(c: &mut Criterion) {
    let trace = workload::trace(workload::N);
    let mut group = c.benchmark_group("typed/tree_workload");
    group.throughput(Throughput::Elements(workload::N as u64));
    group.sampling_mode(SamplingMode::Flat);
    group.bench_function("monitor", |b| {
        b.iter_batched_ref(Workload::monitor, |m: &mut Monitor<Xy>| run!(m, black_box(&trace)), BatchSize::LargeInput)
    });
    group.bench_function("typed", |b| {
        b.iter_batched_ref(Workload::automaton_monitor, |m| run!(m, black_box(&trace)), BatchSize::LargeInput)
    });
    group.finish();
}

criterion_group! {
    name = benches;
    config = Criterion::default().sample_size(10).warm_up_time(Duration::from_secs(1)).measurement_time(Duration::from_secs(3));
    targets = mission, pick_and_place, tree_workload
}

/// Runs `f` once; the frame that an instruction counter is told to count
/// (`valgrind --tool=callgrind --toggle-collect='*measured*'`).
#[inline(never)]
fn measured<R>(f: impl FnOnce() -> R) -> R {
    f()
}

/// One run of one monitor over its trace, for counting instructions: `which`
/// is `SPEC/MONITOR` as the criterion names (`mission/typed`,
/// `tree_workload/monitor`, ...). Prints the number of observations.
fn once(which: &str) {
    let n = match which {
        "mission/monitor" | "mission/typed" | "mission/hand_written" => {
            let trace = mission_trace();
            match which {
                "mission/monitor" => {
                    let mut m = Mission::monitor();
                    black_box(measured(|| run!(&mut m, black_box(&trace))));
                }
                "mission/typed" => {
                    let mut m = Mission::automaton_monitor();
                    black_box(measured(|| run!(&mut m, black_box(&trace))));
                }
                _ => {
                    let mut m = HandWritten::new();
                    black_box(measured(|| {
                        for (i, s) in black_box(&trace).iter().enumerate() {
                            black_box(m.step(i as f64, s));
                        }
                        m.verdict
                    }));
                }
            }
            trace.len()
        }
        "pick_and_place/monitor" | "pick_and_place/typed" => {
            let trace = arm_trace();
            if which.ends_with("monitor") {
                let mut m = PickAndPlace::monitor();
                black_box(measured(|| run!(&mut m, black_box(&trace))));
            } else {
                let mut m = PickAndPlace::automaton_monitor();
                black_box(measured(|| run!(&mut m, black_box(&trace))));
            }
            trace.len()
        }
        "tree_workload/monitor" | "tree_workload/typed" => {
            let trace = workload::trace(workload::N);
            if which.ends_with("monitor") {
                let mut m = Workload::monitor();
                black_box(measured(|| run!(&mut m, black_box(&trace))));
            } else {
                let mut m = Workload::automaton_monitor();
                black_box(measured(|| run!(&mut m, black_box(&trace))));
            }
            trace.len()
        }
        _ => {
            eprintln!(
                "TBT_TYPED_ONCE: unknown run `{which}` (mission|pick_and_place|tree_workload / monitor|typed|hand_written)"
            );
            std::process::exit(2);
        }
    };
    println!("{which}: {n} observations");
}

/// The mean time of one run over `n` fresh monitors made by `make` (outside
/// the measured time), each stepped over its whole trace by `run`.
fn sample<M, R>(n: usize, make: impl Fn() -> M, mut run: impl FnMut(&mut M) -> R) -> Duration {
    let mut monitors: Vec<M> = (0..n).map(|_| make()).collect();
    let start = Instant::now();
    for m in &mut monitors {
        black_box(run(m));
    }
    let elapsed = start.elapsed();
    drop(monitors);
    elapsed / n as u32
}

/// One spec's monitors measured in turn, `rounds` times: in each round every
/// monitor is sampled once, so a change in the machine's speed between rows
/// (which shifts criterion's one-row-after-the-other medians) reaches every
/// monitor of the round alike. Prints, per monitor, the fastest and the
/// median sample, and for each pair the median of the per-round ratios.
fn alternate(spec: &str, rounds: usize, monitors: &mut [(&str, &mut dyn FnMut() -> Duration)]) {
    let mut times: Vec<Vec<Duration>> = vec![Vec::new(); monitors.len()];
    for _ in 0..rounds {
        for (i, (_, f)) in monitors.iter_mut().enumerate() {
            times[i].push(f());
        }
    }
    println!("{spec} ({rounds} rounds): fastest / median");
    for (i, (name, _)) in monitors.iter().enumerate() {
        let mut t = times[i].clone();
        t.sort();
        println!("  {name:<13} {:>12.3?} / {:>12.3?}", t[0], t[t.len() / 2]);
    }
    let median_ratio = |a: usize, b: usize| {
        let mut r: Vec<f64> = times[a].iter().zip(&times[b]).map(|(x, y)| x.as_secs_f64() / y.as_secs_f64()).collect();
        r.sort_by(f64::total_cmp);
        (r[0], r[r.len() / 2], r[r.len() - 1])
    };
    for (a, b) in [(0, 1), (1, 2)] {
        if b < monitors.len() {
            let (lo, mid, hi) = median_ratio(a, b);
            println!("  {} / {}: {mid:.2}× (rounds range {lo:.2}×–{hi:.2}×)", monitors[a].0, monitors[b].0);
        }
    }
}

/// `TBT_TYPED_ALTERNATE=ROUNDS`: every spec's monitors measured in turn
/// (see [`alternate`]), batches of fresh monitors sized so that a sample
/// lasts about a millisecond or more.
fn alternating(rounds: usize) {
    let trace = mission_trace();
    alternate(
        "mission",
        rounds,
        &mut [
            ("monitor", &mut || sample(200, Mission::monitor, |m| run!(m, black_box(&trace)))),
            ("typed", &mut || sample(2000, Mission::automaton_monitor, |m| run!(m, black_box(&trace)))),
            ("hand_written", &mut || {
                sample(2000, HandWritten::new, |m| {
                    for (i, s) in black_box(&trace).iter().enumerate() {
                        black_box(m.step(i as f64, s));
                    }
                    m.verdict
                })
            }),
        ],
    );
    let trace = arm_trace();
    alternate(
        "pick_and_place",
        rounds,
        &mut [
            ("monitor", &mut || sample(200, PickAndPlace::monitor, |m| run!(m, black_box(&trace)))),
            ("typed", &mut || sample(2000, PickAndPlace::automaton_monitor, |m| run!(m, black_box(&trace)))),
        ],
    );
    let trace = workload::trace(workload::N);
    alternate(
        "tree_workload",
        rounds,
        &mut [
            ("monitor", &mut || sample(1, Workload::monitor, |m| run!(m, black_box(&trace)))),
            ("typed", &mut || sample(1, Workload::automaton_monitor, |m| run!(m, black_box(&trace)))),
        ],
    );
}

/// The criterion benches; with `TBT_TYPED_ONCE=SPEC/MONITOR` in the
/// environment, one run of that monitor instead (see [`once`]); with
/// `TBT_TYPED_ALTERNATE=ROUNDS`, the monitors measured in turn (see
/// [`alternating`]).
fn main() {
    if let Ok(which) = std::env::var("TBT_TYPED_ONCE") {
        once(&which);
        return;
    }
    if let Ok(rounds) = std::env::var("TBT_TYPED_ALTERNATE") {
        match rounds.parse::<usize>() {
            Ok(rounds) if rounds > 0 => alternating(rounds),
            _ => {
                eprintln!("TBT_TYPED_ALTERNATE: expected a number of rounds (1 or more), got `{rounds}`");
                std::process::exit(2);
            }
        }
        return;
    }
    benches();
    Criterion::default().configure_from_args().final_summary();
}
