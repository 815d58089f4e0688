//! Export time: a sequence of `n` leaves (`eventually[0, 30] p_i`, one
//! proposition each) turned into automata with a free environment, then
//! printed as UPPAAL XML (into one `String`, and streamed in chunks to a
//! writer, here `io::sink()`, as `tbt export` streams it to its file) and as
//! TChecker (both ways), at `n = 10^3, 10^4, 10^5`. Every
//! step is linear in `n`: the work per leaf stays flat. The network and the
//! document are freed outside the measured time, as `tbt export`, which
//! exits right after writing, does not free them.
//!
//! `cargo bench -p tbt-uppaal --bench export`; `TBT_EXPORT_ONCE=N` instead
//! exports the `N`-leaf sequence once, as UPPAAL XML streamed to
//! `io::sink()`, in a function named `measured`, for an instruction counter
//! (`valgrind --tool=callgrind --toggle-collect='*measured*'`).

use std::hint::black_box;
use std::io;
use std::time::Duration;

use criterion::{BenchmarkId, Criterion, SamplingMode, Throughput, criterion_group};
use tbt_core::{Formula, Node, Tree};

/// `sequence { l0: eventually[0, 30] p0; … }` with `n` leaves.
fn sequence(n: usize) -> Tree {
    let leaf = |i: usize| {
        Node::action(Formula::eventually(0.0, 30.0, Formula::prop(format!("p{i}"))).expect("a valid interval"))
            .label(format!("l{i}"))
    };
    Tree::new(Node::sequence((0..n).map(leaf)).label("mission")).expect("a valid tree")
}

fn export(c: &mut Criterion) {
    let mut group = c.benchmark_group("export");
    group.sampling_mode(SamplingMode::Flat);
    for n in [1_000, 10_000, 100_000] {
        let tree = sequence(n);
        group.throughput(Throughput::Elements(n as u64));
        group.bench_with_input(BenchmarkId::new("automata", n), &tree, |b, tree| {
            b.iter_with_large_drop(|| tbt_uppaal::network(black_box(tree), Some(1.0)).expect("a network"))
        });
        group.bench_with_input(BenchmarkId::new("tree_to_xml", n), &tree, |b, tree| {
            b.iter_with_large_drop(|| {
                let nta = tbt_uppaal::network(black_box(tree), Some(1.0)).expect("a network");
                let xml = tbt_uppaal::uppaal::to_xml(&nta).expect("a document");
                (nta, xml)
            })
        });
        group.bench_with_input(BenchmarkId::new("tree_to_xml_stream", n), &tree, |b, tree| {
            b.iter_with_large_drop(|| {
                let nta = tbt_uppaal::network(black_box(tree), Some(1.0)).expect("a network");
                tbt_uppaal::uppaal::write_xml(&nta, io::sink()).expect("a document");
                nta
            })
        });
        group.bench_with_input(BenchmarkId::new("tree_to_tchecker", n), &tree, |b, tree| {
            b.iter_with_large_drop(|| {
                let nta = tbt_uppaal::network(black_box(tree), Some(1.0)).expect("a network");
                let tck = tbt_uppaal::tchecker::to_tck(&nta, "mission").expect("a document");
                (nta, tck)
            })
        });
        group.bench_with_input(BenchmarkId::new("tree_to_tchecker_stream", n), &tree, |b, tree| {
            b.iter_with_large_drop(|| {
                let nta = tbt_uppaal::network(black_box(tree), Some(1.0)).expect("a network");
                tbt_uppaal::tchecker::write_tck(&nta, "mission", io::sink()).expect("a document");
                nta
            })
        });
    }
    group.finish();
}

/// One export of `tree`, streamed; the network is returned, so that freeing
/// it falls outside the count.
#[inline(never)]
fn measured(tree: &Tree) -> tbt_core::automata::Nta {
    let nta = tbt_uppaal::network(black_box(tree), Some(1.0)).expect("a network");
    tbt_uppaal::uppaal::write_xml(&nta, io::sink()).expect("a document");
    nta
}

criterion_group! {
    name = benches;
    config = Criterion::default().sample_size(10).warm_up_time(Duration::from_secs(1)).measurement_time(Duration::from_secs(4));
    targets = export
}

fn main() {
    if let Ok(n) = std::env::var("TBT_EXPORT_ONCE") {
        let Ok(n) = n.parse::<usize>() else {
            eprintln!("TBT_EXPORT_ONCE: `{n}` is not a number of leaves");
            std::process::exit(2);
        };
        let tree = sequence(n);
        let nta = measured(&tree);
        println!("{n} leaves: {} templates", nta.templates.len());
        return;
    }
    benches();
    Criterion::default().configure_from_args().final_summary();
}
