//! One table of cases run against every engine.
//!
//! `tests/conformance/cases.jsonl` holds the worked examples of SEMANTICS.md
//! (Sections 3.2 and 4.1, plus `finish()` and the empty trace) in the
//! interchange format, each with the results derived by hand from the
//! semantics: the root verdict and decision position after every prefix, and
//! every node's status after the last observation and after `finish()`. The
//! same table runs through the online monitor, the offline evaluator and the
//! timed-automata simulation, which must all give exactly those results.

use serde_json::Value;
use tbt::interchange::{ReplayCase, ReplayOutcome, ReplayRecord};
use tbt::replay::{Engine, replay};
use tbt::{Props, Run, offline};

fn cases() -> Vec<Value> {
    include_str!("conformance/cases.jsonl")
        .lines()
        .map(|l| serde_json::from_str(l).expect("every line of the table is JSON"))
        .collect()
}

/// The offline evaluator's results.
fn replay_offline(case: &ReplayCase) -> Run {
    let names = case.tree.props();
    let valuations: Vec<Vec<bool>> = case.trace.iter().map(|o| names.iter().map(|n| o.props[n]).collect()).collect();
    let trace = case.trace.iter().zip(&valuations).map(|(o, v)| (o.t, v.as_slice()));
    offline::run(case.tree.clone(), &Props::indexed(names), trace).expect("the table's traces are valid")
}

/// The results of one engine as the JSON object the table expects.
fn as_expected(id: &Value, run: Run) -> Value {
    let record = ReplayRecord { id: id.clone(), outcome: ReplayOutcome::Run(run) };
    let mut v = serde_json::to_value(&record).expect("records serialize");
    v.as_object_mut().expect("an object").remove("id");
    v
}

#[test]
fn every_engine_gives_the_results_derived_from_the_semantics() {
    let cases = cases();
    assert!(cases.len() >= 13, "the table lost cases");
    for line in cases {
        let case = ReplayCase::from_json(&line).expect("every case of the table is valid");
        let expected = &line["expect"];
        let id = &case.id;
        let monitor = replay(Engine::Monitor, &case.tree, &case.trace).expect("the monitor runs every case");
        assert_eq!(&as_expected(id, monitor), expected, "monitor, case {id}: {}", line["description"]);
        let offline = replay_offline(&case);
        assert_eq!(&as_expected(id, offline), expected, "offline, case {id}: {}", line["description"]);
        let automata =
            replay(Engine::Automata, &case.tree, &case.trace).expect("every case is in the automata's fragment");
        assert_eq!(&as_expected(id, automata), expected, "automata, case {id}: {}", line["description"]);
    }
}
