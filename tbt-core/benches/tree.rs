//! Tree workload of `BENCH.md`: `repeat(1000000000) sequence { L0 … L99 }`
//! over the SplitMix64 trace, `N = 10^6` observations at period 1. No leaf
//! fails on this trace, so the tree keeps handing over and restarting.

mod workload;

use std::hint::black_box;
use std::sync::Arc;
use std::time::Duration;

use criterion::{Criterion, SamplingMode, Throughput, criterion_group, criterion_main};
use tbt_core::{Monitor, Props, Tree, Verdict};
use workload::Xy;

/// Steps a fresh monitor of `tree` over the whole trace, then finishes it;
/// returns the number of observations at which the root was decided.
fn run(tree: &Arc<Tree>, props: &Props<Xy>, trace: &[Xy]) -> (usize, Verdict) {
    let mut m = Monitor::new(Arc::clone(tree), props.clone()).expect("every proposition is defined");
    let mut decided = 0;
    for (i, s) in trace.iter().enumerate() {
        decided += usize::from(m.step(i as f64, s).expect("increasing time stamps").is_decided());
    }
    (decided, m.finish())
}

fn tree(c: &mut Criterion) {
    let trace = workload::trace(workload::N);
    let props = workload::props();
    let tree = Arc::new(workload::tree());
    let mut group = c.benchmark_group("tree");
    group.throughput(Throughput::Elements(workload::N as u64));
    group.sampling_mode(SamplingMode::Flat);
    group.bench_function("repeat_sequence_100", |b| b.iter(|| run(&tree, &props, black_box(&trace))));
    group.finish();
}

criterion_group! {
    name = benches;
    config = Criterion::default().sample_size(10).warm_up_time(Duration::from_secs(1)).measurement_time(Duration::from_secs(5));
    targets = tree
}
criterion_main!(benches);
