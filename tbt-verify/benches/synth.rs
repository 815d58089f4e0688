//! Synthesis speed (issue 9): product states, states per second and total
//! time of `synthesize` on the mobile robot's grid world (Example 6.1,
//! Fig. 6: two wall columns, battery in 1 % steps, a move takes one time
//! unit and 1 %, the charger refills) from 100 % and 75 %, and on grids of
//! 10×10, 50×50 and 100×100 cells of the same shape with a battery of four
//! times the side in units (from 50×50 on, the robot must recharge between
//! A and B) and the mission's deadlines at twice the side. Before the measurements, one line
//! per model gives its product states, states per second and memory.
//!
//! Run: `cargo bench -p tbt-verify --bench synth` (criterion), or
//! `cargo bench -p tbt-verify --bench synth -- --test` for the figures of one
//! run of each model.

#[path = "../tests/common/grid.rs"]
mod grid;

use std::hint::black_box;
use std::time::Duration;

use criterion::{Criterion, SamplingMode, Throughput, criterion_group, criterion_main};
use grid::Grid;
use tbt_core::{Formula, Node, Tree};
use tbt_verify::{SynthOptions, synthesize};

/// The mission of `examples/specs/mobile_robot.tbt` with deadline `t`.
fn mission(t: f64) -> Tree {
    let reach = |p: &str| Node::action(Formula::eventually(0.0, t, Formula::prop(p)).unwrap()).label(p);
    Tree::new(
        Node::sequence([
            reach("at_a"),
            Node::selector([Node::condition(Formula::prop("charged")), reach("at_charger")]),
            reach("at_b"),
        ])
        .label("mission"),
    )
    .unwrap()
}

fn models() -> Vec<(String, Tree, Grid)> {
    let mut out = vec![
        ("case study 100 %".to_string(), mission(30.0), Grid::case_study(100)),
        ("case study 75 %".to_string(), mission(30.0), Grid::case_study(75)),
    ];
    for n in [10u16, 50, 100] {
        out.push((format!("grid {n}x{n}"), mission(f64::from(2 * n)), Grid::scaled(n, 4 * n)));
    }
    out
}

fn synth(c: &mut Criterion) {
    let mut group = c.benchmark_group("synth");
    group.sampling_mode(SamplingMode::Flat);
    for (name, tree, world) in models() {
        let props = world.props();
        let found = synthesize(&tree, &props, &world, &SynthOptions::default()).expect("a synthesis");
        let e = &found.explored;
        eprintln!(
            "{name}: {} product states, {:.0} states/s, {:.3} s, {} bytes/state, answer {}, duration {:?}",
            e.states,
            e.states as f64 / e.seconds.max(1e-9),
            e.seconds,
            e.bytes / e.states.max(1),
            found.answer,
            found.run.as_ref().map(|r| r.duration)
        );
        group.throughput(Throughput::Elements(e.states as u64));
        group.bench_function(&name, |b| {
            b.iter(|| synthesize(black_box(&tree), &props, &world, &SynthOptions::default()).unwrap())
        });
    }
    group.finish();
}

criterion_group! {
    name = benches;
    config = Criterion::default().sample_size(10).warm_up_time(Duration::from_secs(1)).measurement_time(Duration::from_secs(3));
    targets = synth
}
criterion_main!(benches);
