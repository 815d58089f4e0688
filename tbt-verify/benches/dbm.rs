//! The DBM operations of one exploration step (delay, three guards, a reset,
//! an inclusion test), ours against the `clock-zones` crate's integer zones,
//! for zones over 3, 6 and 12 clocks: the measurement behind the choice
//! explained in `src/dbm.rs`.

use std::hint::black_box;
use std::time::Duration;

use clock_zones::{Clock, Constraint, Zone, ZoneI64};
use criterion::{BenchmarkId, Criterion, criterion_group, criterion_main};
use tbt_verify::dbm::{Dbm, le, lt};

fn ours(clocks: usize) -> bool {
    let mut z = Dbm::zero(clocks + 1);
    let mut seen = Dbm::zero(clocks + 1);
    seen.up();
    let mut ok = true;
    for round in 0..4 {
        z.up();
        for x in 1..=clocks {
            ok &= z.constrain(x, 0, le(10 + (x as i64 + round) % 5));
        }
        ok &= z.constrain(0, 1, lt(-1));
        z.reset(1 + round as usize % clocks);
        ok &= seen.includes(&z);
    }
    ok
}

fn theirs(clocks: usize) -> bool {
    let mut z = ZoneI64::new_zero(clocks);
    let mut seen = ZoneI64::new_zero(clocks);
    seen.future();
    let mut ok = true;
    for round in 0..4 {
        z.future();
        for x in 0..clocks {
            z.add_constraint(Constraint::new_le(Clock::variable(x), 10 + (x as i64 + 1 + round) % 5));
        }
        z.add_constraint(Constraint::new_gt(Clock::variable(0), 1));
        ok &= !z.is_empty();
        z.reset(Clock::variable(round as usize % clocks), 0);
        ok &= seen.includes(&z);
    }
    ok
}

fn dbm(c: &mut Criterion) {
    let mut group = c.benchmark_group("dbm_step");
    for clocks in [3, 6, 12] {
        assert_eq!(ours(clocks), theirs(clocks));
        group.bench_with_input(BenchmarkId::new("tbt_verify", clocks), &clocks, |b, &n| b.iter(|| ours(black_box(n))));
        group.bench_with_input(BenchmarkId::new("clock_zones", clocks), &clocks, |b, &n| {
            b.iter(|| theirs(black_box(n)))
        });
    }
    group.finish();
}

criterion_group! {
    name = benches;
    config = Criterion::default().sample_size(20).warm_up_time(Duration::from_secs(1)).measurement_time(Duration::from_secs(2));
    targets = dbm
}
criterion_main!(benches);
