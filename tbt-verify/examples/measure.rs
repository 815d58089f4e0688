//! Checks every benchmark model once and prints states, time, states per
//! second and memory per state (`cargo run --release -p tbt-verify --example
//! measure`); with `--export DIR`, also writes each model's `.tck` file with
//! the free environment that may end the trace, for `bench/tck_compare.sh`;
//! with `--no-deadlock`, skips the deadlock test (which needs the whole zone
//! graph and an exact test on every successor).

#[path = "../benches/models/mod.rs"]
mod models;

use tbt_verify::{Options, check_named};

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let export = args.iter().position(|a| a == "--export").and_then(|i| args.get(i + 1)).cloned();
    let deadlock = !args.iter().any(|a| a == "--no-deadlock");
    let only: Option<&String> = args.iter().skip(1).find(|a| !a.starts_with("--") && Some(*a) != export.as_ref());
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
        match check_named(&name, &tree, &Options { deadlock, ..Options::default() }) {
            Ok(r) => println!(
                "{name}\t{}\t{:.4}\t{:.0}\t{}\t{}\t{}",
                r.explored.states,
                r.explored.seconds,
                r.explored.states as f64 / r.explored.seconds.max(1e-9),
                r.explored.bytes / r.explored.states.max(1),
                r.succeed.answer,
                r.fail.answer
            ),
            Err(e) => println!("{name}\terror: {e}"),
        }
    }
}
