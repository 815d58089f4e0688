//! Online robustness intervals on the `BENCH.md` trace (period 1): tbt-core's
//! `RobustnessMonitor` (every decided point, and the intervals of every open
//! position after each observation) next to mstlo's RoSI monitor (its
//! verdicts after each update), for F1-F5 at `N = 10^5`.

#[path = "../../../workload/mod.rs"]
mod workload;

use std::hint::black_box;
use std::time::Duration;

use criterion::{Criterion, SamplingMode, Throughput, criterion_group, criterion_main};
use mstlo::monitor::{Rosi, StlMonitor};
use mstlo::{RobustnessInterval, Step, parse_stl};
use tbt_core::robustness::RobustnessMonitor;
use workload::Xy;

const N: usize = 100_000;

/// F1-F5 in mstlo's syntax.
fn mstlo_formulas() -> [(&'static str, String); 5] {
    let f5 =
        workload::F5_THRESHOLDS.iter().map(|th| format!("(F[0, 10](x >= {th:.2}))")).collect::<Vec<_>>().join(" && ");
    [
        ("F1", "F[0, 10](x >= 0.9)".to_string()),
        ("F2", "G[0, 10](x <= 0.95)".to_string()),
        ("F3", "(x >= 0.5) U[0, 10] (y >= 0.9)".to_string()),
        ("F4", "G[0, 50](F[0, 10](x >= 0.9))".to_string()),
        ("F5", f5),
    ]
}

fn tbt_intervals(f: &tbt_core::Formula, trace: &[Xy]) -> usize {
    let mut m = RobustnessMonitor::new(f, workload::robust_props()).expect("every proposition");
    let mut count = 0;
    let mut open = Vec::new();
    for (i, s) in trace.iter().enumerate() {
        count += m.step(i as f64, s).expect("increasing").values.len();
        m.open_bounds_into(&mut open);
        count += open.len();
    }
    count + m.finish().values.len()
}

/// mstlo's RoSI monitor over `steps`; a formula over both signals has them
/// defined from `t = 0` by `initial` (its steps then start at `t = 1`).
fn mstlo_rosi(text: &str, initial: Option<Xy>, steps: &[Step<f64>]) -> usize {
    let builder = StlMonitor::builder().formula(parse_stl(text).expect("mstlo parses it")).semantics(Rosi);
    let builder = match initial {
        Some(s) => builder.initialize_signals([("x", s.x), ("y", s.y)]),
        None => builder,
    };
    let mut m: StlMonitor<f64, RobustnessInterval> = builder.build().expect("mstlo builds it");
    let mut count = 0;
    for s in steps {
        count += m.update(s).verdicts().len();
    }
    count
}

fn bench(c: &mut Criterion) {
    let trace = workload::trace(N);
    let mut group = c.benchmark_group("intervals");
    group.throughput(Throughput::Elements(N as u64));
    group.sampling_mode(SamplingMode::Flat);
    for ((name, f), (_, text)) in workload::formulas().into_iter().zip(mstlo_formulas()) {
        let uses_y = name == "F3";
        let initial = uses_y.then_some(trace[0]);
        let steps: Vec<Step<f64>> = trace
            .iter()
            .enumerate()
            .skip(usize::from(uses_y))
            .flat_map(|(i, s)| {
                let t = Duration::from_secs(i as u64);
                let x = Step::new("x", s.x, t);
                let y = uses_y.then(|| Step::new("y", s.y, t));
                std::iter::once(x).chain(y)
            })
            .collect();
        group.bench_function(format!("tbt/{name}"), |b| b.iter(|| tbt_intervals(black_box(&f), black_box(&trace))));
        group.bench_function(format!("mstlo/{name}"), |b| {
            b.iter(|| mstlo_rosi(black_box(&text), initial, black_box(&steps)))
        });
    }
    group.finish();
}

criterion_group! {
    name = benches;
    config = Criterion::default().sample_size(10).warm_up_time(Duration::from_secs(1)).measurement_time(Duration::from_secs(5));
    targets = bench
}
criterion_main!(benches);
