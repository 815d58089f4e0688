//! Robustness on the `BENCH.md` signal workload, `N = 10^6` at period 1:
//!
//! * `robustness_offline/Fi`: `ρ(Fi, i)` at every position of the whole
//!   trace ([`robustness::signal`]);
//! * `robustness_online/Fi`: a [`RobustnessMonitor`] stepped over the trace,
//!   every value handed out as soon as it is final;
//! * `robustness_intervals/Fi`: the same, and after every observation the
//!   interval of every open position ([`RobustnessMonitor::open_bounds`]).
//!
//! Run with `--bench` (as `cargo bench` does), it first prints the peak
//! number of observations the online monitor holds
//! (`RobustnessMonitor::retained` / `capacity`) for `N = 10^4, 10^6, 10^7`.

mod workload;

use std::hint::black_box;
use std::time::Duration;

use criterion::{Criterion, SamplingMode, Throughput, criterion_group};
use tbt_core::robustness::{self, RobustnessMonitor};
use tbt_core::{Formula, Props};
use workload::Xy;

fn offline(f: &Formula, props: &Props<Xy>, trace: &[Xy]) -> f64 {
    let rho = robustness::signal(f, props, trace.iter().enumerate().map(|(i, s)| (i as f64, s))).expect("valid");
    rho.iter().copied().filter(|v| v.is_finite()).sum()
}

fn online(f: &Formula, props: &Props<Xy>, trace: &[Xy], intervals: bool) -> f64 {
    let mut m = RobustnessMonitor::new(f, props.clone()).expect("every proposition is defined");
    let mut sum = 0.0;
    let mut open = Vec::new();
    for (i, s) in trace.iter().enumerate() {
        sum += m.step(i as f64, s).expect("increasing time stamps").values.iter().sum::<f64>();
        if intervals {
            m.open_bounds_into(&mut open);
            sum += open.first().map_or(0.0, |b| b.lo.max(-1.0)) + open.len() as f64;
        }
    }
    sum + m.finish().values.iter().sum::<f64>()
}

fn memory_table() {
    let sizes = [10_000, 1_000_000, 10_000_000];
    println!(
        "peak RobustnessMonitor::retained() / capacity() (observations held / room in the largest buffer), period 1"
    );
    println!("{:<4} {:>8} {:>10} {:>10} {:>10}", "", "horizon", "N=10^4", "N=10^6", "N=10^7");
    for (name, f) in workload::formulas() {
        let peaks: Vec<String> =
            sizes.iter().map(|&n| workload::peak_retained(&f, n)).map(|(r, c)| format!("{r}/{c}")).collect();
        println!("{name:<4} {:>8} {:>10} {:>10} {:>10}", f.horizon(), peaks[0], peaks[1], peaks[2]);
    }
    println!();
}

fn benches_of(c: &mut Criterion) {
    let trace = workload::trace(workload::N);
    let props = workload::robust_props();
    for (group_name, kind) in [("robustness_offline", 0), ("robustness_online", 1), ("robustness_intervals", 2)] {
        let mut group = c.benchmark_group(group_name);
        group.throughput(Throughput::Elements(workload::N as u64));
        group.sampling_mode(SamplingMode::Flat);
        for (name, f) in workload::formulas() {
            group.bench_function(name, |b| {
                b.iter(|| match kind {
                    0 => offline(black_box(&f), &props, black_box(&trace)),
                    1 => online(black_box(&f), &props, black_box(&trace), false),
                    _ => online(black_box(&f), &props, black_box(&trace), true),
                })
            });
        }
        group.finish();
    }
}

criterion_group! {
    name = benches;
    config = Criterion::default().sample_size(10).warm_up_time(Duration::from_secs(1)).measurement_time(Duration::from_secs(5));
    targets = benches_of
}

fn main() {
    let args: Vec<String> = std::env::args().collect();
    if args.iter().any(|a| a == "--bench") && !args.iter().any(|a| a == "--profile-time" || a == "--list") {
        memory_table();
    }
    benches();
    Criterion::default().configure_from_args().final_summary();
}
