//! Checking speed (issue 8): states per second and total time of a full
//! check (every question, deadlock freedom included, so the whole zone graph
//! is explored) for the mission spec, the pick-and-place spec, sequences of
//! 10, 100 and 1,000 leaves and parallels of 4, 6 and 8 leaves. Before the
//! measurements, one line per model gives its states, states per second and
//! memory per state.
//!
//! The same models are exported for TChecker by `bench/tck_compare.sh`.

mod models;

use std::hint::black_box;
use std::time::Duration;

use criterion::{Criterion, SamplingMode, Throughput, criterion_group, criterion_main};
use tbt_verify::{Options, check_named};

fn options() -> Options {
    Options { deadlock: true, ..Options::default() }
}

fn check(c: &mut Criterion) {
    let mut group = c.benchmark_group("check");
    group.sampling_mode(SamplingMode::Flat);
    for (name, tree) in models::all() {
        let r = check_named(&name, &tree, &options()).expect("the model is checked");
        eprintln!(
            "{name}: {} states, {:.0} states/s, {} bytes/state, succeed {} fail {}",
            r.explored.states,
            r.explored.states as f64 / r.explored.seconds.max(1e-9),
            r.explored.bytes / r.explored.states.max(1),
            r.succeed.answer,
            r.fail.answer
        );
        group.throughput(Throughput::Elements(r.explored.states as u64));
        group.bench_function(&name, |b| b.iter(|| check_named(&name, black_box(&tree), &options()).unwrap()));
    }
    group.finish();
}

criterion_group! {
    name = benches;
    config = Criterion::default().sample_size(10).warm_up_time(Duration::from_secs(1)).measurement_time(Duration::from_secs(3));
    targets = check
}
criterion_main!(benches);
