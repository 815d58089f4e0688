//! The mobile-robot case study (examples/mobile_robot.rs, paper Example 6.1):
//! the runs synthesized from 100 % and 75 % battery succeed under the online
//! monitor, go where the paper's Fig. 7 shows them (the 75 % run recharges
//! between A and B, the 100 % run does not), are as short as the grid
//! allows, and their CSV traces are accepted by the command line's monitor.
//!
//! The test runs the example's own code: its world module is included here.

use std::collections::{HashMap, VecDeque};
use std::fs;

use proptest::prelude::*;
use tbt::Ternary;
use tbt_verify::Goal;

// The example's module; the test uses most, not all, of it.
#[allow(dead_code)]
#[path = "../examples/mobile_robot/world.rs"]
mod world;

use world::{Cell, Grid, Mission, Robot, SPEC, Trip, Visits, monitor_csv, write_csv};

/// The fewest moves from `from` to `to` on the grid, walls only (no battery).
fn distance(grid: &Grid, from: Cell, to: Cell) -> Option<u32> {
    let mut seen = HashMap::from([(from, 0)]);
    let mut queue = VecDeque::from([from]);
    while let Some(c) = queue.pop_front() {
        let d = seen[&c];
        if c == to {
            return Some(d);
        }
        for n in [(c.0 + 1, c.1), (c.0 - 1, c.1), (c.0, c.1 + 1), (c.0, c.1 - 1)] {
            if grid.is_free(n) && !seen.contains_key(&n) {
                seen.insert(n, d + 1);
                queue.push_back(n);
            }
        }
    }
    None
}

fn trip(mission: &Mission, grid: &Grid, battery: i32) -> Trip {
    match Trip::synthesize(mission, grid, battery, Goal::Success).unwrap() {
        Ok(trip) => trip,
        Err(proof) => panic!("no run from {battery} %: {proof:?}"),
    }
}

/// Every step of the run is a move of the world, one time unit after the
/// previous one, from the start at time 0.
fn assert_legal(grid: &Grid, battery: i32, steps: &[(f64, Robot)]) {
    assert_eq!(steps[0], (0.0, grid.start(battery)));
    for pair in steps.windows(2) {
        let [(t0, from), (t1, to)] = pair else { unreachable!() };
        assert_eq!(*t1, t0 + 1.0);
        assert!(grid.moves(from).contains(to), "{from:?} -> {to:?} is no move");
    }
}

#[test]
fn the_spec_names_the_cells_of_the_grid() {
    let mission = Mission::parse(SPEC).unwrap();
    mission.check_cells(&Grid::paper()).unwrap();
    let mut moved = Grid::paper();
    moved.a = (2, 8);
    assert!(mission.check_cells(&moved).unwrap_err().contains("at_a"));
}

#[test]
fn moves_cost_battery_and_the_charger_refills() {
    let grid = Grid::paper();
    let at = |x, y, battery| Robot { x, y, battery };
    // Walls and edges: from (2, 5) the wall at x = 3 is not a move.
    let from = at(2, 5, 50);
    let mut next: Vec<Cell> = grid.moves(&from).iter().map(Robot::cell).collect();
    next.sort();
    assert_eq!(next, [(1, 5), (2, 4), (2, 6)]);
    assert!(grid.moves(&from).iter().all(|r| r.battery == 49));
    assert_eq!(grid.moves(&at(0, 0, 10)).len(), 2);
    // No move with an empty battery; the charger refills.
    assert!(grid.moves(&at(1, 1, 0)).is_empty());
    let charged = grid.moves(&at(4, 1, 1)).into_iter().find(|r| r.cell() == grid.charger).unwrap();
    assert_eq!(charged.battery, grid.capacity);
}

#[test]
fn both_runs_succeed_under_the_monitor_and_are_shortest() {
    let (grid, mission) = (Grid::paper(), Mission::parse(SPEC).unwrap());
    let d = |from, to| distance(&grid, from, to).unwrap() as f64;
    for battery in [100, 75] {
        let trip = trip(&mission, &grid, battery);
        assert_legal(&grid, battery, &trip.steps);
        assert_eq!(trip.replay.last.value, Ternary::Success, "{battery} %");
        assert_eq!(trip.replay.last.at, Some(trip.steps.len() - 1), "decided at the last arrival");
        assert_eq!(trip.replay.finish.value, Ternary::Success);
        assert_eq!(trip.duration, trip.steps.last().unwrap().0);
        // Each task's way on the grid, charging where the battery requires it.
        let direct = d(grid.start, grid.a) + d(grid.a, grid.b);
        let via_charger = d(grid.start, grid.a) + d(grid.a, grid.charger) + d(grid.charger, grid.b);
        let expected = if battery == 100 { direct } else { via_charger };
        assert_eq!(trip.duration, expected, "{battery} %");
    }
}

#[test]
fn the_low_battery_run_recharges_between_a_and_b_and_the_full_one_does_not() {
    let (grid, mission) = (Grid::paper(), Mission::parse(SPEC).unwrap());
    let low = trip(&mission, &grid, 75);
    assert!(low.visits.charges_between(), "{:?}", low.visits);
    let Visits { a: Some(a), b: Some(b), .. } = low.visits else { panic!() };
    assert!(low.steps[a].1.battery <= 80 && a < b);
    let full = trip(&mission, &grid, 100);
    assert!(!full.visits.charges_between());
    assert!(full.visits.charger.is_empty(), "the full run never passes the charger: {:?}", full.visits);
    assert!(full.visits.b.is_some());
}

#[test]
fn the_csv_runs_are_accepted_by_the_command_line_monitor() {
    let (grid, mission) = (Grid::paper(), Mission::parse(SPEC).unwrap());
    let dir = std::path::Path::new(env!("CARGO_TARGET_TMPDIR")).join("mobile_robot");
    fs::create_dir_all(&dir).unwrap();
    for battery in [100, 75] {
        let trip = trip(&mission, &grid, battery);
        let path = dir.join(format!("run_{battery}.csv"));
        write_csv(&path, &trip.steps).unwrap();
        let text = fs::read_to_string(&path).unwrap();
        let mut lines = text.lines();
        assert_eq!(lines.next(), Some("t,x,y,battery"));
        assert_eq!(lines.next(), Some(format!("0,1,1,{battery}").as_str()));
        assert_eq!(text.lines().count(), trip.steps.len() + 1);
        let verdict = monitor_csv(SPEC, &path).unwrap();
        assert_eq!((verdict.value, verdict.at), (Ternary::Success, Some(trip.steps.len() - 1)));
        // A run cut before B is not accepted.
        write_csv(&path, &trip.steps[..trip.steps.len() - 1]).unwrap();
        assert_eq!(monitor_csv(SPEC, &path).unwrap().value, Ternary::Failure);
    }
}

#[test]
fn with_too_little_time_for_the_charger_no_low_battery_run_succeeds() {
    let grid = Grid::paper();
    let d = |from, to| distance(&grid, from, to).unwrap();
    // Less than each leg of the recharging run, enough for the direct one.
    let budget = d(grid.a, grid.charger).min(d(grid.charger, grid.b)) - 1;
    assert!(budget >= d(grid.start, grid.a).max(d(grid.a, grid.b)));
    let short = Mission::with_budget(budget).unwrap();
    let proof = Trip::synthesize(&short, &grid, 75, Goal::Success).unwrap().unwrap_err();
    assert!(proof.states > 0);
    // From 100 % no charge is needed, and the direct legs fit.
    let full = Trip::synthesize(&short, &grid, 100, Goal::Success).unwrap().unwrap();
    assert!(!full.visits.charges_between());
    assert_eq!(full.replay.last.value, Ternary::Success);
    // The falsifying run: the monitor decides Failure on it.
    let failing = Trip::synthesize(&short, &grid, 75, Goal::Failure).unwrap().unwrap();
    assert_legal(&grid, 75, &failing.steps);
    assert_eq!(failing.replay.last.value, Ternary::Failure);
    assert_eq!(failing.replay.last.at, Some(failing.steps.len() - 1));
    // One more time unit for the way to the charger, and it succeeds.
    let enough = Mission::with_budget(d(grid.a, grid.charger)).unwrap();
    assert!(Trip::synthesize(&enough, &grid, 75, Goal::Success).unwrap().is_ok());
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(12))]

    /// From any battery level: a run exists exactly when the robot can
    /// reach the charger; it is a run of the world, the monitor accepts it,
    /// and it passes the charger between A and B exactly when it arrives at
    /// A with at most 80 %.
    #[test]
    fn every_synthesized_run_is_legal_and_accepted(battery in 0i32..=100) {
        let (grid, mission) = (Grid::paper(), Mission::parse(SPEC).unwrap());
        let to_charger = distance(&grid, grid.start, grid.charger).unwrap() as i32;
        match Trip::synthesize(&mission, &grid, battery, Goal::Success).unwrap() {
            Ok(trip) => {
                prop_assert!(battery >= to_charger);
                assert_legal(&grid, battery, &trip.steps);
                prop_assert_eq!(trip.replay.last.value, Ternary::Success);
                let a = trip.visits.a.unwrap();
                prop_assert_eq!(trip.visits.charges_between(), trip.steps[a].1.battery <= 80);
            }
            Err(proof) => {
                prop_assert!(battery < to_charger, "no run from {} %", battery);
                prop_assert!(proof.states > 0);
            }
        }
    }
}
