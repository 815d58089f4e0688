//! The networks of the example specs, locked as snapshots: a change to a
//! spec, or to how specs become automata, shows up in review as a change to
//! `tests/snapshots/network_listing__*.snap` (accept it with
//! `cargo insta review`, or `INSTA_UPDATE=always cargo test --test network_listing`).

use tbt::automata::{self, listing};
use tbt::syntax::parse_text;

#[path = "common/mission.rs"]
mod mission;
use mission::Mission;

fn spec_file(name: &str) -> String {
    let path = format!("{}/examples/specs/{name}", env!("CARGO_MANIFEST_DIR"));
    let text = std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{path}: {e}"));
    let spec = parse_text(&text).unwrap_or_else(|e| panic!("{path}: {e}"));
    // The time unit `Spec::automaton()` picks: the largest that makes every bound exact.
    let unit = automata::exact_time_unit(spec.tree()).unwrap_or_else(|e| panic!("{path}: {e}"));
    let nta = automata::build(spec.tree(), unit).unwrap_or_else(|e| panic!("{path}: {e}"));
    listing(&nta)
}

#[test]
fn mission_written_with_the_macro() {
    let nta = Mission::automaton().expect("the mission is in the automata's fragment");
    insta::assert_snapshot!(listing(&nta));
}

#[test]
fn mobile_robot_spec_file() {
    let text = spec_file("mobile_robot.tbt");
    // The file and the macro spell the same mission.
    assert_eq!(text, listing(&Mission::automaton().unwrap()));
    insta::assert_snapshot!(text);
}

#[test]
fn pick_and_place_spec_file() {
    insta::assert_snapshot!(spec_file("pick_and_place.tbt"));
}
