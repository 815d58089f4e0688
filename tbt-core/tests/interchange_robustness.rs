//! Replaying any JSON value gives a record, never a panic: a case line can
//! hold anything, and both engines answer it with results or an error.

use proptest::prelude::*;
use serde_json::{Value, json};
use tbt_core::interchange::ReplayOutcome;
use tbt_core::replay::{Engine, record};

/// Any JSON value, with the interchange format's keys over-represented so
/// that generated values reach deep into the readers.
fn any_json() -> impl Strategy<Value = Value> {
    let key = prop::sample::select(vec![
        "id", "tree", "trace", "t", "props", "p", "not", "and", "or", "implies", "ev", "alw", "until", "a", "b", "f",
        "l", "r", "action", "cond", "seq", "sel", "par", "m", "k", "children", "timeout", "child", "retry", "repeat",
        "n", "label", "x",
    ]);
    let leaf = prop_oneof![
        Just(Value::Null),
        any::<bool>().prop_map(Value::Bool),
        (-3i64..20).prop_map(|i| json!(i)),
        prop::sample::select(vec![0.5, -0.0, 1e300, 2.5, 1e-9]).prop_map(|f| json!(f)),
        prop::sample::select(vec!["p", "q", "", "S", "x"]).prop_map(|s| json!(s)),
    ];
    leaf.prop_recursive(6, 64, 6, move |inner| {
        prop_oneof![
            prop::collection::vec(inner.clone(), 0..5).prop_map(Value::Array),
            prop::collection::vec((key.clone(), inner), 0..4)
                .prop_map(|kv| Value::Object(kv.into_iter().map(|(k, v)| (k.to_string(), v)).collect())),
        ]
    })
}

/// A case whose tree and trace are arbitrary JSON.
fn any_case() -> impl Strategy<Value = Value> {
    (any_json(), any_json()).prop_map(|(tree, trace)| json!({"id": 1, "tree": tree, "trace": trace}))
}

fn check(case: &Value) {
    for record in [record(Engine::Monitor, case), record(Engine::Automata, case)] {
        let line = serde_json::to_value(&record).expect("records serialize");
        match &record.outcome {
            ReplayOutcome::Run(run) => {
                // A case that runs has a trace: one verdict per observation.
                let observations = case["trace"].as_array().map(Vec::len);
                assert_eq!(Some(run.verdicts.len()), observations, "{line}");
                assert_eq!(line["decided_at"].as_array().map(Vec::len), observations, "{line}");
            }
            ReplayOutcome::Invalid(e) | ReplayOutcome::Refused { error: e, .. } => {
                assert!(!e.is_empty(), "an error without a message: {line}")
            }
            other => panic!("an outcome this test does not know: {other:?}"),
        }
    }
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 2000, failure_persistence: None, ..ProptestConfig::default() })]

    #[test]
    fn any_value_is_answered(v in any_json()) {
        check(&v);
    }

    #[test]
    fn any_case_is_answered(c in any_case()) {
        check(&c);
    }
}

#[test]
fn a_valid_case_runs_on_both_engines() {
    let case = json!({"id": "ok", "tree": {"action": {"ev": {"a": 0, "b": 2, "f": {"p": "p"}}}},
                      "trace": [{"t": 0, "props": {"p": false}}, {"t": 1, "props": {"p": true}}]});
    for record in [record(Engine::Monitor, &case), record(Engine::Automata, &case)] {
        match record.outcome {
            ReplayOutcome::Run(run) => {
                assert_eq!(run.verdicts.iter().map(|v| v.at).collect::<Vec<_>>(), [None, Some(1)])
            }
            other => panic!("expected a run, got {other:?}"),
        }
    }
}
