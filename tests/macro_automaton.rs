//! `Spec::automaton()` on a spec written with `tbt!`.

use tbt::automata::{self, AutomataError};
use tbt::tbt;

#[path = "common/mission.rs"]
mod mission;
use mission::{Mission, Robot};

tbt! {
    spec Nested for Robot {
        prop at_a = |r| r.cell == (1, 8);
        hold: eventually[0, 10] always[1, 2] at_a;
    }
}

#[test]
fn the_mission_compiles_to_the_network_of_its_tree() {
    let nta = Mission::automaton().expect("the mission is in the automata's fragment");
    let tree = Mission::tree();
    let direct = automata::build(&tree, automata::exact_time_unit(&tree).unwrap()).unwrap();
    assert_eq!(nta, direct);
    assert!(nta.validate().is_ok());
    // The robot's run of the demo, through the automata and the monitor.
    let times: Vec<f64> = (0..3).map(f64::from).collect();
    let cells = [(1, 7), (1, 8), (8, 8)];
    let robots: Vec<Robot> = cells.iter().map(|&cell| Robot { cell, battery: 90.0 }).collect();
    let valuations: Vec<Vec<bool>> = robots
        .iter()
        .map(|r| {
            tree.props()
                .iter()
                .map(|p| match p.as_str() {
                    "at_a" => r.cell == (1, 8),
                    "at_b" => r.cell == (8, 8),
                    "at_charger" => r.cell == (5, 1),
                    "charged" => r.battery > 80.0,
                    other => panic!("unexpected proposition {other}"),
                })
                .collect()
        })
        .collect();
    let trace = times.iter().copied().zip(valuations.iter().map(Vec::as_slice));
    let run = automata::simulate_run(&tree, &tbt::Props::indexed(tree.props()), trace).unwrap();
    let mut monitor = Mission::monitor();
    for (t, r) in times.iter().zip(&robots) {
        monitor.step(*t, r).unwrap();
    }
    assert_eq!(run.verdicts.last().copied(), Some(monitor.verdict()));
    assert_eq!(run.last.status, Some(monitor.statuses()));
}

#[test]
fn a_leaf_outside_the_fragment_is_named() {
    match Nested::automaton() {
        Err(AutomataError::Unsupported { subformula, .. }) => {
            assert_eq!(subformula, "eventually[0, 10] always[1, 2] at_a")
        }
        other => panic!("expected an unsupported-leaf error, got {other:?}"),
    }
}
