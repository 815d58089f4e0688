//! `tbt check SPEC.tbt [--json] [--max-states N] [--time-limit SECONDS]` on
//! the example specs and on small specs with answers known by hand.
//!
//! Every witness printed with `--json` is read back with
//! `tbt_core::interchange::parse_trace` and replayed through the monitor
//! (`tbt_core::replay`, which runs `tbt_core::Monitor` with
//! `Props::indexed`): the root must decide the claimed verdict at the claimed
//! position, on a prefix or, with `during_finish`, only in `finish()`.

use std::path::PathBuf;
use std::process::Command;

use serde_json::Value;
use tbt_core::interchange::parse_trace;
use tbt_core::replay::{Engine, replay};
use tbt_core::syntax::parse_text;
use tbt_core::{Ternary, Tree};

/// The repository's root, where the example specs are.
fn root() -> PathBuf {
    PathBuf::from(concat!(env!("CARGO_MANIFEST_DIR"), "/.."))
}

fn tbt(args: &[&str]) -> (i32, String, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_tbt")).args(args).current_dir(root()).output().unwrap();
    (out.status.code().unwrap_or(-1), String::from_utf8(out.stdout).unwrap(), String::from_utf8(out.stderr).unwrap())
}

/// A spec written by a test, in a directory of its own.
struct SpecFile {
    path: PathBuf,
    text: String,
}

impl SpecFile {
    fn new(name: &str, text: &str) -> SpecFile {
        let dir = std::env::temp_dir().join(format!("tbt-check-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let path = dir.join(format!("{name}.tbt"));
        std::fs::write(&path, text).unwrap();
        SpecFile { path, text: text.to_string() }
    }

    fn path(&self) -> &str {
        self.path.to_str().unwrap()
    }
}

impl Drop for SpecFile {
    fn drop(&mut self) {
        let _ = std::fs::remove_file(&self.path);
    }
}

/// `tbt check --json` on `path` (plus `extra`): exit status 0, nothing on
/// standard error, exactly one line of JSON.
fn check_json(path: &str, extra: &[&str]) -> Value {
    let mut args = vec!["check", path, "--json"];
    args.extend_from_slice(extra);
    let (code, out, err) = tbt(&args);
    assert_eq!(code, 0, "{err}");
    assert_eq!(err, "", "nothing on standard error when it is not a terminal");
    assert_eq!(out.lines().count(), 1, "one line: {out}");
    assert!(out.ends_with('\n'));
    serde_json::from_str(&out).unwrap()
}

/// The answers `(succeed, fail)`.
fn answers(v: &Value) -> (&str, &str) {
    (v["succeed"]["answer"].as_str().unwrap(), v["fail"]["answer"].as_str().unwrap())
}

/// The node answers of node `i`: `[can_start, can_succeed, can_fail]`.
fn node(v: &Value, i: usize) -> [Option<bool>; 3] {
    let n = &v["nodes"][i];
    assert_eq!(n["node"], i);
    ["can_start", "can_succeed", "can_fail"].map(|k| n[k].as_bool())
}

/// Checks the shape of one answer and replays its witness through the
/// monitor: the root decides `value` at `at` (in `finish()` exactly when
/// `during_finish`). Returns the witness's length, if any.
fn confirm(tree: &Tree, answer: &Value, value: Ternary) -> Option<usize> {
    let keys: Vec<&str> = answer.as_object().unwrap().keys().map(String::as_str).collect();
    assert_eq!(keys, ["answer", "at", "during_finish", "witness"]);
    if answer["answer"] != "yes" {
        assert!(answer["witness"].is_null() && answer["at"].is_null(), "{answer}");
        assert_eq!(answer["during_finish"], false);
        return None;
    }
    let trace = parse_trace(&answer["witness"].to_string()).expect("the witness is an INTERCHANGE trace");
    for o in &trace {
        let mut names: Vec<&str> = o.props.keys().map(String::as_str).collect();
        let mut props: Vec<&str> = tree.props().iter().map(String::as_str).collect();
        names.sort();
        props.sort();
        assert_eq!(names, props, "every prop of the spec, by its declared name, in every observation");
    }
    let at = answer["at"].as_u64().expect("`at` with every witness") as usize;
    assert!(at < trace.len().max(1), "{answer}");
    let run = replay(Engine::Monitor, tree, &trace).expect("the monitor accepts the witness");
    if answer["during_finish"].as_bool().unwrap() {
        assert_eq!(run.last.verdict.value, Ternary::Running, "undecided before finish(): {answer}");
        assert_eq!((run.finish.verdict.value, run.finish.verdict.at), (value, Some(at)), "{answer}");
    } else {
        let v = run.verdicts[at];
        assert_eq!((v.value, v.at), (value, Some(at)), "decided at {at}: {answer}");
        if at > 0 {
            assert_eq!(run.verdicts[at - 1].value, Ternary::Running, "not decided before {at}");
        }
    }
    Some(trace.len())
}

/// Checks the whole JSON object against the INTERCHANGE contract and replays
/// both witnesses.
fn confirm_report(tree: &Tree, name: &str, v: &Value) {
    assert_eq!(v["spec"], name);
    let keys: Vec<&str> = v.as_object().unwrap().keys().map(String::as_str).collect();
    let unknown = answers(v).0 == "unknown" || answers(v).1 == "unknown";
    if unknown {
        assert_eq!(keys, ["explored", "fail", "nodes", "reason", "spec", "succeed"]);
        assert!(!v["reason"].as_str().unwrap().is_empty());
    } else {
        assert!(keys == ["explored", "fail", "nodes", "spec", "succeed"] || keys.contains(&"reason"), "{keys:?}");
    }
    assert!(v["explored"]["states"].as_u64().unwrap() >= 1);
    assert!(v["explored"]["seconds"].as_f64().unwrap() >= 0.0);
    let nodes = v["nodes"].as_array().unwrap();
    assert_eq!(nodes.len(), tree.len());
    for id in tree.ids() {
        assert_eq!(nodes[id.index()]["label"].as_str(), tree.node(id).label());
    }
    confirm(tree, &v["succeed"], Ternary::Success);
    confirm(tree, &v["fail"], Ternary::Failure);
}

fn tree_of(text: &str) -> Tree {
    parse_text(text).unwrap().tree().clone()
}

#[test]
fn the_example_specs_can_succeed_and_fail_and_have_no_dead_node() {
    for (file, name) in
        [("examples/specs/mobile_robot.tbt", "Mission"), ("examples/specs/pick_and_place.tbt", "PickAndPlace")]
    {
        let text = std::fs::read_to_string(root().join(file)).unwrap();
        let tree = tree_of(&text);
        let v = check_json(file, &[]);
        confirm_report(&tree, name, &v);
        assert_eq!(answers(&v), ("yes", "yes"), "{file}");
        assert_eq!(v["succeed"]["during_finish"], false, "{file}");
        assert_eq!(v["fail"]["during_finish"], false, "{file}");
        assert!(v.get("reason").is_none(), "{file}: {v}");
        for id in tree.ids() {
            assert_eq!(node(&v, id.index()), [Some(true); 3], "{file}: node {}", id.0);
        }
    }
}

#[test]
fn a_timeline_follows_the_cascade() {
    // Everything decides at the first observation where `p` holds: each
    // node starts, then its children's events come left to right, then its
    // decision.
    let spec = SpecFile::new(
        "cascade",
        "spec Cascade {
            prop p = x > 0;
            m: sequence { a: eventually[0, 3] p; s: selector { c: condition p; } b: eventually[0, 3] p; }
        }",
    );
    let (code, out, err) = tbt(&["check", spec.path()]);
    assert_eq!(code, 0, "{err}");
    let expected = [
        "m (node 0) starts",
        "a (node 1) starts",
        "a (node 1) succeeds",
        "s (node 2) starts",
        "c (node 3) starts",
        "c (node 3) succeeds",
        "s (node 2) succeeds",
        "b (node 4) starts",
        "b (node 4) succeeds",
        "m (node 0) succeeds",
    ]
    .map(|l| format!("        {l}\n"))
    .concat();
    assert!(out.contains(&format!("  witness (1 observations):\n    #0 t = 0: true: p\n{expected}can fail:")), "{out}");
}

#[test]
fn the_mission_fails_only_after_its_first_window() {
    // The first action `eventually[0, 30] at_a` fails at the first
    // observation after t = 30 without `at_a`: the shortest failure has two
    // observations, the second one later than 30.
    let v = check_json("examples/specs/mobile_robot.tbt", &[]);
    let trace = &v["fail"]["witness"];
    assert_eq!(trace.as_array().unwrap().len(), 2, "{v}");
    assert_eq!(trace[0]["props"]["at_a"], false);
    assert!(trace[1]["t"].as_f64().unwrap() > 30.0, "{v}");
}

const DEAD_CHILD: &str = "spec DeadChild {
    prop p = x > 0;
    prop q = y > 0;
    choose: selector {
        always_ok: condition p || !p;
        never: eventually[0, 3] q;
    }
}
";

#[test]
fn a_selector_child_after_a_child_that_cannot_fail_is_dead() {
    let spec = SpecFile::new("dead_child", DEAD_CHILD);
    let tree = tree_of(&spec.text);
    let v = check_json(spec.path(), &[]);
    confirm_report(&tree, "DeadChild", &v);
    assert_eq!(answers(&v), ("yes", "no"));
    assert_eq!(v["succeed"]["at"], 0);
    assert_eq!(node(&v, 0), [Some(true), Some(true), Some(false)]);
    assert_eq!(node(&v, 1), [Some(true), Some(true), Some(false)]);
    assert_eq!(node(&v, 2), [Some(false), Some(false), Some(false)]);
    assert_eq!(v["nodes"][2]["label"], "never");

    let (code, out, err) = tbt(&["check", spec.path()]);
    assert_eq!(code, 0, "{err}");
    assert!(
        out.starts_with("free environment: any time stamps, and any value of p, q at every observation\n"),
        "{out}"
    );
    assert!(out.contains("spec DeadChild: zone-graph exploration ("), "{out}");
    assert!(out.contains("\ncan succeed: yes, decided at observation #0\n"), "{out}");
    assert!(out.contains("\ncan fail: no\n"), "{out}");
    assert!(out.contains("never fails (A[] not failure): yes"), "{out}");
    assert!(out.contains("\ndead nodes:\n  choose (node 0) can never fail\n  always_ok (node 1) can never fail\n  never (node 2) can never start\n"), "{out}");
    assert!(out.contains("\ndeadlock freedom: unknown (not checked"), "{out}");
    let (code, out, err) = tbt(&["check", spec.path(), "--deadlock"]);
    assert_eq!(code, 0, "{err}");
    assert!(out.contains("\ndeadlock freedom: yes\n"), "{out}");
    assert!(!out.contains("can start: yes, at observation"), "{out}");
    let (code, out, err) = tbt(&["check", spec.path(), "--node-witnesses"]);
    assert_eq!(code, 0, "{err}");
    assert!(
        out.contains("\nalways_ok (node 1) can start: yes, at observation #0\n  witness (1 observations):\n"),
        "{out}"
    );
    assert!(out.contains("\nalways_ok (node 1) can succeed: yes, at observation #0\n"), "{out}");
    assert!(!out.contains("never (node 2) can start: yes"), "{out}");
    // A limit leaves the node questions open: said so, with the reason.
    let (code, out, err) = tbt(&["check", spec.path(), "--max-states", "1", "--deadlock"]);
    assert_eq!(code, 0, "{err}");
    assert!(!out.contains("dead nodes: none"), "{out}");
    assert!(out.contains("dead nodes: unknown for "), "{out}");
    assert!(out.contains("deadlock freedom: unknown (the limit of 1 symbolic states was reached)"), "{out}");
}

const LATE: &str = "spec Late {
    prop p = x > 0;
    late: timeout(2) reach: eventually[3, 10] p;
}
";

#[test]
fn a_timeout_shorter_than_its_childs_earliest_success_never_succeeds() {
    let spec = SpecFile::new("late", LATE);
    let tree = tree_of(&spec.text);
    let v = check_json(spec.path(), &[]);
    confirm_report(&tree, "Late", &v);
    assert_eq!(answers(&v), ("no", "yes"));
    assert_eq!(node(&v, 0), [Some(true), Some(false), Some(true)]);
    // The child starts, and may even decide S at the observation where the
    // timeout fires, but that decision does not count.
    assert_eq!(node(&v, 1)[0], Some(true));
    // The failure comes with the first observation later than 2.
    let trace = &v["fail"]["witness"];
    assert!(trace.as_array().unwrap().last().unwrap()["t"].as_f64().unwrap() > 2.0, "{v}");

    let (code, out, _) = tbt(&["check", spec.path()]);
    assert_eq!(code, 0);
    assert!(out.contains("\ncan succeed: no\ncan fail: yes, decided at observation #"), "{out}");
    assert!(out.contains("late (node 0) fails"), "the failure's timeline: {out}");
    assert!(out.contains("late (node 0) can never succeed"), "{out}");
}

const FAILS_AT_THE_END: &str = "spec FailsAtTheEnd {
    prop p = x > 0;
    root: invert timeout(2) hold: always[0, 5] p;
}
";

#[test]
fn a_spec_that_can_fail_only_in_finish_says_so() {
    // `always[0, 5] p` cannot succeed before t = 5, when the timeout has
    // fired (F, so the root succeeds) long before; only a trace that ends
    // earlier closes the action with S, and the root with F.
    let spec = SpecFile::new("fails_at_the_end", FAILS_AT_THE_END);
    let tree = tree_of(&spec.text);
    let v = check_json(spec.path(), &[]);
    confirm_report(&tree, "FailsAtTheEnd", &v);
    assert_eq!(answers(&v), ("yes", "yes"));
    assert_eq!(v["succeed"]["during_finish"], false);
    assert_eq!(v["fail"]["during_finish"], true);

    let (code, out, _) = tbt(&["check", spec.path()]);
    assert_eq!(code, 0);
    assert!(out.contains("can fail: yes, decided at observation #"), "{out}");
    assert!(out.contains(" in finish()\n"), "{out}");
    let closing = out.split("    finish():\n").nth(1).expect("the witness's finish() step");
    assert!(closing.starts_with("        hold (node 2) succeeds\n"), "{out}");
    assert!(closing.contains("root (node 0) fails"), "{out}");
}

#[test]
fn witnesses_may_need_fractions_of_the_time_unit() {
    // Three hand-overs inside one time unit: the witness needs an
    // observation strictly between 0 and 1.
    let spec = SpecFile::new(
        "quick",
        "spec Quick {
            prop p = x > 0;
            all: timeout(1) sequence {
                eventually[0, 1] p;
                eventually[0, 1] !p;
                eventually[0, 1] p;
            }
        }",
    );
    let tree = tree_of(&spec.text);
    let v = check_json(spec.path(), &[]);
    confirm_report(&tree, "Quick", &v);
    let times: Vec<f64> =
        v["succeed"]["witness"].as_array().unwrap().iter().map(|o| o["t"].as_f64().unwrap()).collect();
    assert!(times.iter().any(|&t| t > 0.0 && t < 1.0 && t.fract() != 0.0), "{times:?}");
}

#[test]
fn a_state_limit_gives_unknown_with_a_reason() {
    let tree = tree_of(&std::fs::read_to_string(root().join("examples/specs/mobile_robot.tbt")).unwrap());
    let v = check_json("examples/specs/mobile_robot.tbt", &["--max-states", "1"]);
    confirm_report(&tree, "Mission", &v);
    assert_eq!(answers(&v), ("unknown", "unknown"));
    assert!(v["reason"].as_str().unwrap().contains("limit of 1 symbolic states"), "{v}");
    assert_eq!(v["explored"]["states"], 1);
    // No node answer is claimed either way.
    assert!(v["nodes"].as_array().unwrap().iter().all(|n| n["can_succeed"].is_null()), "{v}");

    let (code, out, _) = tbt(&["check", "examples/specs/mobile_robot.tbt", "--max-states", "1"]);
    assert_eq!(code, 0);
    assert!(out.contains("can succeed: unknown\ncan fail: unknown\n"), "{out}");
    assert!(out.contains("unknown because: the limit of 1 symbolic states was reached"), "{out}");
}

#[test]
fn a_generous_time_limit_changes_nothing() {
    let plain = check_json("examples/specs/pick_and_place.tbt", &[]);
    let timed = check_json("examples/specs/pick_and_place.tbt", &["--time-limit", "600"]);
    for v in [&plain, &timed] {
        assert_eq!(answers(v), ("yes", "yes"));
    }
    assert_eq!(plain["nodes"], timed["nodes"]);
    assert_eq!(plain["explored"]["states"], timed["explored"]["states"]);
}

#[test]
fn bad_limits_are_usage_errors() {
    for args in [["--max-states", "0"], ["--max-states", "many"], ["--time-limit", "-1"], ["--time-limit", "NaN"]] {
        let (code, out, err) = tbt(&["check", "examples/specs/mobile_robot.tbt", args[0], args[1]]);
        assert_eq!(code, 2, "{args:?}");
        assert_eq!(out, "");
        assert!(err.contains(args[0]) || err.contains(args[1]), "{args:?}: {err}");
    }
}

#[test]
fn a_leaf_outside_the_automata_fragment_is_never_answered_no() {
    // A window nested in the left operand of `until` is outside the leaf
    // automata: the bounded search with the monitor finds the success (a
    // certain yes), but the failure, which is impossible, stays unknown.
    let spec = SpecFile::new(
        "nested",
        "spec Nested {
            prop p = x > 0;
            prop q = y > 0;
            choose: selector {
                condition p || !p;
                (eventually[0, 2] p) until[0, 4] q;
            }
        }",
    );
    let tree = tree_of(&spec.text);
    let v = check_json(spec.path(), &["--max-states", "2000"]);
    confirm_report(&tree, "Nested", &v);
    assert_eq!(answers(&v), ("yes", "unknown"));
    let reason = v["reason"].as_str().unwrap();
    assert!(reason.contains("outside the automata fragment") && reason.contains("no witness among"), "{reason}");
    let (code, out, _) = tbt(&["check", spec.path(), "--max-states", "2000"]);
    assert_eq!(code, 0);
    assert!(out.contains("bounded search with the monitor"), "{out}");
    assert!(out.contains("can fail: unknown"), "{out}");
}

#[test]
fn an_error_in_the_spec_is_drawn_with_a_caret_and_exits_2() {
    let spec = SpecFile::new("broken", "spec Broken {\n    prop p = x > 0;\n    reach: eventually[5, 1] p;\n}\n");
    let (code, out, err) = tbt(&["check", spec.path(), "--json"]);
    assert_eq!(code, 2);
    assert_eq!(out, "", "nothing on standard output");
    assert!(err.contains("interval is reversed"), "{err}");
    assert!(err.contains(&format!("[{}:3:22]", spec.path())), "{err}");
    assert!(err.contains(" 3 |     reach: eventually[5, 1] p;"), "{err}");
    assert!(err.contains("                     ^^^^^^"), "{err}");

    let (code, _, err) = tbt(&["check", "examples/specs/no_such_spec.tbt"]);
    assert_eq!(code, 2);
    assert!(err.starts_with("error: cannot read examples/specs/no_such_spec.tbt: "), "{err}");
}

#[test]
fn the_help_says_that_props_are_free_booleans() {
    let (code, out, _) = tbt(&["check", "--help"]);
    assert_eq!(code, 0);
    let text = out.split_whitespace().collect::<Vec<_>>().join(" ");
    assert!(text.contains("each prop is a free Boolean"), "{out}");
    assert!(text.contains("--max-states <N>") && text.contains("--time-limit <SECONDS>"), "{out}");
}
