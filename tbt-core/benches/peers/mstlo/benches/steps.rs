//! One run of the online interval workload of `rosi.rs`, for counting
//! instructions (load-independent, unlike timings):
//!
//! ```text
//! cargo bench --manifest-path tbt-core/benches/peers/mstlo/Cargo.toml --bench steps --no-run
//! valgrind --tool=callgrind target/release/deps/steps-* tbt|mstlo F1..F5 N
//! ```
//!
//! The instructions per observation are the difference between the counts
//! at two `N` (5000 and 1000, say) divided by the difference of the `N`s,
//! which cancels the set-up.

#[path = "../../../workload/mod.rs"]
mod workload;

use std::time::Duration;

use mstlo::monitor::{Rosi, StlMonitor};
use mstlo::{RobustnessInterval, Step, parse_stl};
use tbt_core::robustness::RobustnessMonitor;

/// F1-F5 in mstlo's syntax (as in `rosi.rs`).
fn mstlo_formula(k: usize) -> String {
    let f5 =
        workload::F5_THRESHOLDS.iter().map(|th| format!("(F[0, 10](x >= {th:.2}))")).collect::<Vec<_>>().join(" && ");
    let texts = [
        "F[0, 10](x >= 0.9)".to_string(),
        "G[0, 10](x <= 0.95)".to_string(),
        "(x >= 0.5) U[0, 10] (y >= 0.9)".to_string(),
        "G[0, 50](F[0, 10](x >= 0.9))".to_string(),
        f5,
    ];
    texts[k].clone()
}

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let (Some(who), Some(name)) = (args.get(1), args.get(2)) else {
        eprintln!("usage: steps tbt|mstlo F1..F5 [N]");
        std::process::exit(2);
    };
    let Some(k) = ["F1", "F2", "F3", "F4", "F5"].iter().position(|f| f == name) else {
        eprintln!("unknown formula {name}");
        std::process::exit(2);
    };
    let n: usize = args.get(3).and_then(|s| s.parse().ok()).unwrap_or(5000);
    let trace = workload::trace(n);
    let mut count = 0;
    if who == "tbt" {
        let (_, f) = workload::formulas().into_iter().nth(k).expect("five formulas");
        let mut m = RobustnessMonitor::new(&f, workload::robust_props()).expect("every proposition");
        let mut open = Vec::new();
        for (i, s) in trace.iter().enumerate() {
            count += m.step(i as f64, s).expect("increasing").values.len();
            m.open_bounds_into(&mut open);
            count += open.len();
        }
        count += m.finish().values.len();
    } else {
        let uses_y = k == 2;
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
        let builder =
            StlMonitor::builder().formula(parse_stl(&mstlo_formula(k)).expect("mstlo parses it")).semantics(Rosi);
        let builder = if uses_y { builder.initialize_signals([("x", trace[0].x), ("y", trace[0].y)]) } else { builder };
        let mut m: StlMonitor<f64, RobustnessInterval> = builder.build().expect("mstlo builds it");
        for s in &steps {
            count += m.update(s).verdicts().len();
        }
    }
    println!("{count}");
}
