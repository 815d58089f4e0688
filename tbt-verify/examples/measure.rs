//! Checks every benchmark model once and prints, tab-separated: the model,
//! states stored, seconds of exploration, states per second, bytes per
//! stored state, the two root answers, and the seconds of the whole check
//! (exploration, witnesses and their replay through the monitor).
//!
//! `cargo run --release -p tbt-verify --example measure -- [OPTIONS] [MODEL]`
//!
//! * `--export DIR` also writes each model's `.tck` file with the free
//!   environment that may end the trace, for `bench/tck_compare.sh`;
//! * `--no-deadlock` skips the deadlock test (which needs the whole zone
//!   graph and an exact test on every successor);
//! * `--whole` explores the whole zone graph even once every question is
//!   answered "yes" (what `tck-reach` does when no label is searched);
//! * `--max-bounds` extrapolates with `Extra_M` instead of `Extra_LU`;
//! * `--repeat N` checks each model `N` times and prints the fastest run
//!   (the least disturbed by other load on the machine).

#[path = "../benches/models/mod.rs"]
mod models;

use std::time::Instant;

use tbt_verify::{Extrapolation, Options, check_named};

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let export = args.iter().position(|a| a == "--export").and_then(|i| args.get(i + 1)).cloned();
    let flag = |f: &str| args.iter().any(|a| a == f);
    let options = Options {
        deadlock: !flag("--no-deadlock"),
        stop_early: !flag("--whole"),
        extrapolation: if flag("--max-bounds") { Extrapolation::MaxBounds } else { Extrapolation::LowerUpper },
        ..Options::default()
    };
    let repeat: usize = args
        .iter()
        .position(|a| a == "--repeat")
        .and_then(|i| args.get(i + 1))
        .and_then(|n| n.parse().ok())
        .unwrap_or(1)
        .max(1);
    let values: Vec<&String> = [&export].into_iter().flatten().collect();
    let only: Option<&String> = args.iter().skip(1).find(|a| {
        // Model names are not numbers (the value of `--repeat`).
        !a.starts_with("--") && !values.contains(a) && a.parse::<usize>().is_err()
    });
    for (name, tree) in models::all() {
        if only.is_some_and(|o| *o != name) {
            continue;
        }
        if let Some(dir) = &export {
            let nta = tbt_uppaal::network_with(&tree, None, tbt_uppaal::Environment::FreeWithFinish)
                .expect("the model exports");
            let tck = tbt_uppaal::tchecker::to_tck(&nta, &name).expect("the model prints");
            std::fs::write(format!("{dir}/{name}.tck"), tck).expect("the directory is writable");
        }
        let mut best: Option<(tbt_verify::Report, f64)> = None;
        let mut failure = None;
        for _ in 0..repeat {
            let start = Instant::now();
            match check_named(&name, &tree, &options) {
                Ok(r) => {
                    let total = start.elapsed().as_secs_f64();
                    if best.as_ref().is_none_or(|(b, _)| r.explored.seconds < b.explored.seconds) {
                        best = Some((r, total));
                    }
                }
                Err(e) => failure = Some(e),
            }
        }
        match best.ok_or(failure) {
            Ok((r, total)) => println!(
                "{name}\t{}\t{:.4}\t{:.0}\t{}\t{}\t{}\t{:.4}",
                r.explored.states,
                r.explored.seconds,
                r.explored.states as f64 / r.explored.seconds.max(1e-9),
                r.explored.bytes / r.explored.states.max(1),
                r.succeed.answer,
                r.fail.answer,
                total
            ),
            Err(e) => println!("{name}\terror: {e:?}"),
        }
    }
}
