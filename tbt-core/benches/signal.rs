//! Signal workload of `BENCH.md`: the value of each of F1–F5 at every
//! position of the SplitMix64 trace, `N = 10^6` observations at period 1,
//! each value handed out as soon as it is decided.
//!
//! Run with `--bench` (as `cargo bench` does, and without `--profile-time`), it first prints the peak number
//! of observations the monitor holds (`SignalMonitor::retained`) for
//! `N = 10^4, 10^6, 10^7`: memory does not grow with the trace.

mod workload;

use std::hint::black_box;
use std::time::Duration;

use criterion::{Criterion, SamplingMode, Throughput, criterion_group};
use tbt_core::{Formula, Props, SignalMonitor, Ternary};
use workload::Xy;

/// Steps a fresh monitor of `f` over the whole trace, then finishes it;
/// returns the number of successes, so that every value is consumed.
fn run(f: &Formula, props: &Props<Xy>, trace: &[Xy]) -> usize {
    let mut m = SignalMonitor::new(f, props.clone()).expect("every proposition is defined");
    let mut successes = 0;
    for (i, s) in trace.iter().enumerate() {
        let d = m.step(i as f64, s).expect("increasing time stamps");
        successes += d.values.iter().filter(|&&v| v == Ternary::Success).count();
    }
    successes += m.finish().values.iter().filter(|&&v| v == Ternary::Success).count();
    successes
}

/// Peak `retained()` and `capacity()` over `n` observations, generated on the fly.
fn peak_retained(f: &Formula, props: &Props<Xy>, n: usize) -> (usize, usize) {
    let mut m = SignalMonitor::new(f, props.clone()).expect("every proposition is defined");
    let (mut peak, mut cap) = (0, 0);
    for i in 0..n {
        black_box(m.step(i as f64, &workload::observation(i)).expect("increasing time stamps").values.len());
        peak = peak.max(m.retained());
        cap = cap.max(m.capacity());
    }
    black_box(m.finish().values.len());
    (peak.max(m.retained()), cap.max(m.capacity()))
}

fn memory_table() {
    let props = workload::props();
    let sizes = [10_000, 1_000_000, 10_000_000];
    println!("peak SignalMonitor::retained() / capacity() (observations needed / room for), period 1");
    println!("{:<4} {:>8} {:>10} {:>10} {:>10}", "", "horizon", "N=10^4", "N=10^6", "N=10^7");
    for (name, f) in workload::formulas() {
        let peaks: Vec<String> =
            sizes.iter().map(|&n| peak_retained(&f, &props, n)).map(|(r, c)| format!("{r}/{c}")).collect();
        println!("{name:<4} {:>8} {:>10} {:>10} {:>10}", f.horizon(), peaks[0], peaks[1], peaks[2]);
    }
    println!();
}

fn signal(c: &mut Criterion) {
    let trace = workload::trace(workload::N);
    let props = workload::props();
    let mut group = c.benchmark_group("signal");
    group.throughput(Throughput::Elements(workload::N as u64));
    group.sampling_mode(SamplingMode::Flat);
    for (name, f) in workload::formulas() {
        group.bench_function(name, |b| b.iter(|| run(black_box(&f), &props, black_box(&trace))));
    }
    group.finish();
}

criterion_group! {
    name = benches;
    config = Criterion::default().sample_size(10).warm_up_time(Duration::from_secs(1)).measurement_time(Duration::from_secs(5));
    targets = signal
}

fn main() {
    let args: Vec<String> = std::env::args().collect();
    if args.iter().any(|a| a == "--bench") && !args.iter().any(|a| a == "--profile-time" || a == "--list") {
        memory_table();
    }
    benches();
    Criterion::default().configure_from_args().final_summary();
}
