//! The paper's mobile-robot case study (Example 6.1, Fig. 6 and 7): the
//! robot's world in the loop.
//!
//! A robot on a 10 × 10 grid with two wall columns must reach goal A, then,
//! if its battery is at most 80 %, the charger, then goal B, each within
//! `T = 30` time units (the spec `examples/specs/mobile_robot.tbt`, Fig. 2).
//! Each move to an adjacent free cell takes one time unit and 1 % of the
//! battery; an empty battery cannot move; arriving at the charger refills
//! the battery to 100 %.
//!
//! The example synthesizes, with `tbt_verify::synthesize`, the shortest run
//! of the world on which the spec's root succeeds, from 100 % and from 75 %
//! battery. It prints each run with the decisions of the tree's nodes, checks
//! it with the online monitor, checks that the 75 % run passes the charger
//! between A and B and the 100 % run does not, writes each as a CSV trace
//! that `tbt monitor examples/specs/mobile_robot.tbt DIR/run_75.csv --finish`
//! accepts, and draws it as SVG and PNG. Then it falsifies: with `T = 9`,
//! too little for the ways from A to the charger and on to B, it proves
//! that no run from 75 % succeeds, finds that from 100 % (no charge needed)
//! one still does, and shows the shortest run on which the mission fails.
//!
//! Run with
//!
//! ```text
//! cargo run --release --example mobile_robot                 # writes target/mobile_robot/
//! cargo run --release --example mobile_robot -- --out DIR    # writes DIR/
//! ```
//!
//! It exits with status 1 if a run is missing, is not accepted by the
//! monitor, or does not go where the case study says.

#[path = "mobile_robot/plot.rs"]
mod plot;
#[path = "mobile_robot/world.rs"]
mod world;

use std::error::Error;
use std::fs;
use std::path::PathBuf;
use std::process::ExitCode;
use std::time::Instant;

use tbt::Ternary;
use tbt_verify::Goal;
use world::{Grid, Mission, SPEC, SPEC_PATH, Trip, Visits, monitor_csv, write_csv};

/// Where the files go without `--out`.
const DEFAULT_OUT: &str = "target/mobile_robot";

/// The budget of the falsification: less than the 11 moves from A to the
/// charger and the 10 from the charger to B.
const SHORT_BUDGET: u32 = 9;

const USAGE: &str = "usage: mobile_robot [--out DIR]   (default DIR: target/mobile_robot)";

fn main() -> ExitCode {
    match run() {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {e}");
            ExitCode::FAILURE
        }
    }
}

/// The output directory from the command line.
fn out_dir() -> Result<Option<PathBuf>, String> {
    let mut args = std::env::args_os().skip(1);
    let mut out = PathBuf::from(DEFAULT_OUT);
    while let Some(arg) = args.next() {
        match arg.to_str() {
            Some("--out" | "-o") => out = args.next().map(PathBuf::from).ok_or("--out needs a directory")?,
            Some("--help" | "-h") => {
                println!("{USAGE}");
                return Ok(None);
            }
            _ => return Err(format!("unexpected argument {arg:?}\n{USAGE}")),
        }
    }
    Ok(Some(out))
}

fn run() -> Result<(), Box<dyn Error>> {
    let Some(out) = out_dir()? else { return Ok(()) };
    let started = Instant::now();
    let grid = Grid::paper();
    let mission = Mission::parse(SPEC)?;
    mission.check_cells(&grid)?;
    println!("spec {SPEC_PATH}:\n{}", mission.tree());
    println!("world (S start, A, B, C charger, # wall; y up):\n{}", grid.draw());
    fs::create_dir_all(&out).map_err(|e| format!("{}: {e}", out.display()))?;

    let mut failures = Vec::new();
    let mut trips = Vec::new();
    for battery in [100, 75] {
        let trip = Trip::synthesize(&mission, &grid, battery, Goal::Success)?.map_err(|proof| {
            format!("no run from {battery} % battery succeeds ({} product states explored)", proof.states)
        })?;
        println!("== from {battery} % battery ==");
        print_trip(&mission, &trip);
        if trip.replay.last.value != Ternary::Success || trip.replay.finish.value != Ternary::Success {
            failures.push(format!("{battery} %: the monitor says {} on the synthesized run", trip.replay.last));
        }

        let csv = out.join(format!("run_{battery}.csv"));
        write_csv(&csv, &trip.steps).map_err(|e| format!("{}: {e}", csv.display()))?;
        let verdict = monitor_csv(SPEC, &csv)?;
        println!("{}: `tbt monitor {SPEC_PATH} {} --finish` gives {verdict}", csv.display(), csv.display());
        if verdict.value != Ternary::Success {
            failures.push(format!("{}: monitored to {verdict}", csv.display()));
        }

        let svg = out.join(format!("run_{battery}.svg"));
        let png = out.join(format!("run_{battery}.png"));
        let title = format!(
            "From {battery} % battery: {} moves, the mission succeeds at t = {}",
            trip.steps.len() - 1,
            trip.duration
        );
        let subtitle = "Reach A; if the battery is at most 80 %, reach the charger; then reach B; each within T = 30 \
                        (examples/specs/mobile_robot.tbt)"
            .to_string();
        let picture = plot::Picture { grid: &grid, mission: &mission, trip: &trip, title, subtitle };
        plot::save(&picture, &svg, &png)?;
        println!("pictures: {} and {}\n", svg.display(), png.display());
        trips.push(trip);
    }

    // Where the runs went: a robot that arrives at A with at most 80 % must
    // recharge before B (the 75 % run), one with more need not (the 100 %
    // run, whose shortest way to B goes over the walls, far from the charger).
    for trip in &trips {
        let Visits { a, b, charger_between, .. } = &trip.visits;
        let (Some(a), Some(b)) = (*a, *b) else {
            failures.push(format!("{} %: the run does not reach A and then B", trip.battery));
            continue;
        };
        let at_a = trip.steps[a].1.battery;
        let charger: Vec<String> = charger_between.iter().map(|&k| format!("t = {}", trip.steps[k].0)).collect();
        println!(
            "{:>3} %: A at t = {} with {at_a} %, B at t = {}; the charger between them: {}",
            trip.battery,
            trip.steps[a].0,
            trip.steps[b].0,
            if charger.is_empty() { "never".to_string() } else { charger.join(", ") }
        );
        let low = at_a <= 80;
        if trip.visits.charges_between() != low || low != (trip.battery == 75) {
            failures.push(format!(
                "{} %: expected the run {} the charger between A and B",
                trip.battery,
                if trip.battery == 75 { "to pass" } else { "not to pass" }
            ));
        }
    }

    // Falsification: with T less than the 11 moves from A to the charger
    // (and the 10 from there to B), no run from 75 % succeeds (a proof);
    // from 100 %, which needs no charge, the legs of 7 and 7 moves still fit.
    let short = Mission::with_budget(SHORT_BUDGET)?;
    println!("\n== falsification: T = {SHORT_BUDGET} ==");
    match Trip::synthesize(&short, &grid, 75, Goal::Success)? {
        Ok(trip) => {
            failures.push(format!("T = {SHORT_BUDGET}, 75 %: a run succeeds at t = {} (expected none)", trip.duration))
        }
        Err(proof) => println!(
            "from 75 % battery no run succeeds: proved by exploring all {} product states in {:.3} s",
            proof.states, proof.seconds
        ),
    }
    match Trip::synthesize(&short, &grid, 100, Goal::Success)? {
        Ok(trip) if !trip.visits.charges_between() => println!(
            "from 100 % battery a run still succeeds, at t = {} ({} product states explored)",
            trip.duration, trip.explored.states
        ),
        Ok(_) => failures.push(format!("T = {SHORT_BUDGET}, 100 %: the run passes the charger")),
        Err(proof) => failures.push(format!("T = {SHORT_BUDGET}, 100 %: no run succeeds ({} states)", proof.states)),
    }
    match Trip::synthesize(&short, &grid, 75, Goal::Failure)? {
        Ok(trip) => {
            println!(
                "the shortest run on which the mission fails, from 75 % ({} product states explored):",
                trip.explored.states
            );
            print_trip(&short, &trip);
            if trip.replay.last.value != Ternary::Failure {
                failures.push(format!("T = {SHORT_BUDGET}: the monitor says {} on the failing run", trip.replay.last));
            }
        }
        Err(proof) => failures.push(format!("T = {SHORT_BUDGET}: no run fails ({} states)", proof.states)),
    }

    println!("\n== summary ==");
    for trip in &trips {
        println!(
            "{:>3} % battery: {} moves, duration {}, {} product states explored in {:.3} s",
            trip.battery,
            trip.steps.len() - 1,
            trip.duration,
            trip.explored.states,
            trip.explored.seconds
        );
    }
    println!("total time {:.3} s; files in {}", started.elapsed().as_secs_f64(), out.display());

    if failures.is_empty() {
        Ok(())
    } else {
        Err(format!("the case study does not hold:\n  {}", failures.join("\n  ")).into())
    }
}

/// Prints a run: the arrivals at which a node starts or decides, with
/// those changes in the order of the cascade, then the monitor's verdict.
fn print_trip(mission: &Mission, trip: &Trip) {
    let tree = mission.tree();
    println!("{:>5}  {:<8} {:>8}  what the nodes do", "t", "cell", "battery");
    for (k, (t, robot)) in trip.steps.iter().enumerate() {
        let changes = trip.changes_at(tree, k, false);
        if changes.is_empty() {
            continue;
        }
        let cell = format!("({}, {})", robot.x, robot.y);
        println!("{t:>5}  {cell:<8} {:>7}%  {}", robot.battery, changes.join(", "));
    }
    let (last, finish) = (trip.replay.last, trip.replay.finish);
    let when = last.at.map_or("undecided".into(), |k| format!("at observation {k}, t = {}", trip.steps[k].0));
    println!("monitor: root {} {when}; after finish(): {}", last.value, finish.value);
}
