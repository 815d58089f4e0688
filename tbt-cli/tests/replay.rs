//! `tbt replay` end to end: JSON-lines cases in, results out (INTERCHANGE.md).
//! Expected values are worked out by hand from SEMANTICS.md.

use std::io::Write;
use std::process::{Command, Output, Stdio};

use serde_json::{Value, json};

fn tbt(args: &[&str], input: &str) -> Output {
    let mut child = Command::new(env!("CARGO_BIN_EXE_tbt"))
        .args(args)
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("the tbt binary runs");
    let mut stdin = child.stdin.take().unwrap();
    // A command that exits before reading all its input closes the pipe:
    // that is its answer, not a failure of the test.
    if let Err(e) = stdin.write_all(input.as_bytes()) {
        assert_eq!(e.kind(), std::io::ErrorKind::BrokenPipe, "{e}");
    }
    drop(stdin);
    child.wait_with_output().unwrap()
}

/// Runs `tbt replay` on the lines and parses one JSON value per output line.
fn replay(lines: &[String]) -> Vec<Value> {
    let out = tbt(&["replay"], &(lines.join("\n") + "\n"));
    assert_eq!(out.status.code(), Some(0), "stderr: {}", String::from_utf8_lossy(&out.stderr));
    let text = String::from_utf8(out.stdout).unwrap();
    let values: Vec<Value> = text.lines().map(|l| serde_json::from_str(l).expect(l)).collect();
    assert_eq!(values.len(), lines.len(), "one output line per input line:\n{text}");
    values
}

fn case(id: Value, tree: Value, trace: Value) -> String {
    json!({"id": id, "tree": tree, "trace": trace}).to_string()
}

/// One observation per integer time `0..n`, with `props(t)` as the valuation.
fn trace(n: u32, props: impl Fn(u32) -> Vec<(&'static str, bool)>) -> Value {
    Value::Array(
        (0..n)
            .map(|t| {
                let m: serde_json::Map<String, Value> =
                    props(t).into_iter().map(|(k, b)| (k.to_string(), Value::Bool(b))).collect();
                json!({"t": t, "props": m})
            })
            .collect(),
    )
}

fn ev(a: f64, b: f64, p: &str) -> Value {
    json!({"action": {"ev": {"a": a, "b": b, "f": {"p": p}}}})
}

fn alw(a: f64, b: f64, p: &str) -> Value {
    json!({"action": {"alw": {"a": a, "b": b, "f": {"p": p}}}})
}

fn idle(i: u32) -> Value {
    json!({"node": i, "state": "idle"})
}

fn running(i: u32, since: u32) -> Value {
    json!({"node": i, "state": "running", "since": since})
}

fn done(i: u32, value: &str, start: u32, at: u32) -> Value {
    json!({"node": i, "state": "done", "value": value, "start": start, "at": at})
}

fn halted(i: u32, start: u32, at: u32) -> Value {
    json!({"node": i, "state": "halted", "start": start, "at": at})
}

fn snapshot(verdict: &str, at: Option<u32>, status: Vec<Value>) -> Value {
    json!({"verdict": verdict, "at": at, "status": status})
}

/// SEMANTICS.md 4.1 example 1: `Sequence(eventually[0,10] a, always[0,2] b)`,
/// `a` from t=4 on, `b` true at 4, 5, 6 (and false before).
fn example_1_tree() -> Value {
    json!({"seq": [ev(0.0, 10.0, "a"), alw(0.0, 2.0, "b")]})
}

fn example_1_trace(n: u32) -> Value {
    trace(n, |t| vec![("a", t >= 4), ("b", t >= 4)])
}

#[test]
fn semantics_example_1_sequence() {
    let out = replay(&[case(json!("ex1"), example_1_tree(), example_1_trace(7))]);
    // The first child decides S at 4; the second starts at 4 and decides S at 6
    // (t6 - t4 = 2 closes its window); the root decides (S, 6).
    let last = snapshot("S", Some(6), vec![done(0, "S", 0, 6), done(1, "S", 0, 4), done(2, "S", 4, 6)]);
    assert_eq!(
        out[0],
        json!({
            "id": "ex1",
            "verdicts": ["R", "R", "R", "R", "R", "R", "S"],
            "decided_at": [null, null, null, null, null, null, 6],
            "final": last,
            "finish": last,
        })
    );
}

#[test]
fn semantics_example_1_cut_short_then_finished() {
    // Up to t=5 only: `always[0,2] b` started at 4 is still open; finish()
    // closes it at the last position 5 with b true at 4 and 5: S at 5.
    let out = replay(&[case(json!(1), example_1_tree(), example_1_trace(6))]);
    assert_eq!(out[0]["verdicts"], json!(["R", "R", "R", "R", "R", "R"]));
    assert_eq!(out[0]["decided_at"], json!([null, null, null, null, null, null]));
    assert_eq!(out[0]["final"], snapshot("R", None, vec![running(0, 0), done(1, "S", 0, 4), running(2, 4)]));
    assert_eq!(
        out[0]["finish"],
        snapshot("S", Some(5), vec![done(0, "S", 0, 5), done(1, "S", 0, 4), done(2, "S", 4, 5)])
    );
}

#[test]
fn semantics_example_2_selector() {
    // `Selector(Condition(c), eventually[0,5] g)`, c false at 0, g true at 3.
    let tree = json!({"sel": [{"cond": {"p": "c"}}, ev(0.0, 5.0, "g")]});
    let out = replay(&[case(json!(2), tree, trace(4, |t| vec![("c", false), ("g", t == 3)]))]);
    let last = snapshot("S", Some(3), vec![done(0, "S", 0, 3), done(1, "F", 0, 0), done(2, "S", 0, 3)]);
    assert_eq!(out[0]["verdicts"], json!(["R", "R", "R", "S"]));
    assert_eq!(out[0]["decided_at"], json!([null, null, null, 3]));
    assert_eq!(out[0]["final"], last);
    assert_eq!(out[0]["finish"], last);
}

fn example_3_tree() -> Value {
    json!({"par": {"m": 2, "k": 1, "children": [ev(0.0, 5.0, "a"), ev(0.0, 5.0, "b"), alw(0.0, 5.0, "c")]}})
}

#[test]
fn semantics_example_3_parallel() {
    // `a` true only at 1, `b` only at 2, `c` throughout: the second success at
    // 2 decides (S, 2); `always c` is still running and is halted at 2. The
    // observation at t=3 changes nothing.
    let c_true = trace(4, |t| vec![("a", t == 1), ("b", t == 2), ("c", true)]);
    // Variant: `c` false at 2. `b` (success number 2) is counted before `c`
    // (failure number 1): still (S, 2), and `c` is Done F at 2.
    let c_false_at_2 = trace(3, |t| vec![("a", t == 1), ("b", t == 2), ("c", t != 2)]);
    let out = replay(&[case(json!("3a"), example_3_tree(), c_true), case(json!("3b"), example_3_tree(), c_false_at_2)]);

    let last =
        snapshot("S", Some(2), vec![done(0, "S", 0, 2), done(1, "S", 0, 1), done(2, "S", 0, 2), halted(3, 0, 2)]);
    assert_eq!(
        out[0],
        json!({"id": "3a", "verdicts": ["R", "R", "S", "S"], "decided_at": [null, null, 2, 2], "final": last, "finish": last})
    );
    let last =
        snapshot("S", Some(2), vec![done(0, "S", 0, 2), done(1, "S", 0, 1), done(2, "S", 0, 2), done(3, "F", 0, 2)]);
    assert_eq!(
        out[1],
        json!({"id": "3b", "verdicts": ["R", "R", "S"], "decided_at": [null, null, 2], "final": last, "finish": last})
    );
}

#[test]
fn empty_trace_is_running_with_every_node_idle() {
    let out = replay(&[case(json!({"name": "empty"}), example_1_tree(), json!([]))]);
    let none = snapshot("R", None, vec![idle(0), idle(1), idle(2)]);
    assert_eq!(
        out[0],
        json!({"id": {"name": "empty"}, "verdicts": [], "decided_at": [], "final": none, "finish": none})
    );
}

#[test]
fn errors_are_reported_per_line_and_the_run_goes_on() {
    let good = case(json!(6), json!({"cond": {"p": "c"}}), trace(1, |_| vec![("c", true)]));
    let lines = vec![
        // Parallel[3,1] with one child: node 0 breaks 1 <= M <= N.
        case(json!("bad-par"), json!({"par": {"m": 3, "k": 1, "children": [ev(0.0, 1.0, "a")]}}), json!([])),
        // A reversed interval in node 2.
        case(json!("bad-interval"), json!({"seq": [ev(0.0, 1.0, "a"), ev(4.0, 2.0, "b")]}), json!([])),
        // A time stamp that does not increase, at position 2.
        case(
            json!("late"),
            json!({"cond": {"p": "c"}}),
            json!([
                {"t": 0, "props": {"c": false}}, {"t": 1, "props": {"c": false}}, {"t": 1, "props": {"c": true}}
            ]),
        ),
        // An observation without proposition `b` of the tree, at position 1
        // (the extra proposition `z` is ignored).
        case(
            json!(null),
            example_1_tree(),
            json!([
                {"t": 0, "props": {"a": false, "b": false, "z": true}}, {"t": 1, "props": {"a": false}}
            ]),
        ),
        "this is not JSON".to_string(),
        good.clone(),
        "[1, 2]".to_string(),
        good,
    ];
    let out = replay(&lines);
    let error = |i: usize| out[i]["error"].as_str().unwrap_or_else(|| panic!("line {}: {}", i + 1, out[i])).to_string();

    assert_eq!(out[0]["id"], "bad-par");
    assert!(error(0).starts_with("node 0 at /tree: parallel success threshold M = 3"), "{}", error(0));
    assert_eq!(out[0].as_object().unwrap().len(), 2);

    assert_eq!(out[1]["id"], "bad-interval");
    assert!(
        error(1).starts_with("node 2 at /tree/seq/1/action/ev/b: bad bound `b` of the interval [4, 2]"),
        "{}",
        error(1)
    );

    assert_eq!(
        out[2],
        json!({
            "id": "late",
            "error": "observation 2: time stamp 1 is not greater than the previous time stamp 1",
            "position": 2,
        })
    );

    assert_eq!(out[3]["id"], Value::Null);
    assert!(error(3).contains("observation 1 has no value for the proposition `b`"), "{}", error(3));
    assert!(error(3).starts_with("at /trace/1/props"), "{}", error(3));

    assert_eq!(out[4]["id"], Value::Null);
    assert!(error(4).starts_with("line 5: not JSON"), "{}", error(4));

    assert_eq!(out[6]["id"], Value::Null);
    assert!(error(6).starts_with("line 7: "), "{}", error(6));

    // The good case, before and after errors: the condition decides S at 0.
    for i in [5, 7] {
        let last = snapshot("S", Some(0), vec![done(0, "S", 0, 0)]);
        assert_eq!(out[i], json!({"id": 6, "verdicts": ["S"], "decided_at": [0], "final": last, "finish": last}));
    }
}

#[test]
fn output_is_compact_with_the_spec_key_order() {
    let out = tbt(&["replay"], &case(json!(1), json!({"cond": {"p": "c"}}), trace(1, |_| vec![("c", true)])));
    assert_eq!(out.status.code(), Some(0));
    let status = r#"[{"node":0,"state":"done","value":"S","start":0,"at":0}]"#;
    let expected = format!(
        "{{\"id\":1,\"verdicts\":[\"S\"],\"decided_at\":[0],\"final\":{{\"verdict\":\"S\",\"at\":0,\"status\":{status}}},\
         \"finish\":{{\"verdict\":\"S\",\"at\":0,\"status\":{status}}}}}\n"
    );
    assert_eq!(String::from_utf8(out.stdout).unwrap(), expected);
}

#[test]
fn ids_are_echoed() {
    let ids = [json!(null), json!(1.5), json!(-3), json!("x"), json!([1, {"k": true}]), json!({"a": {"b": "c"}})];
    let lines: Vec<String> = ids.iter().map(|id| case(id.clone(), json!({"cond": true}), json!([]))).collect();
    let out = replay(&lines);
    for (id, o) in ids.iter().zip(&out) {
        assert_eq!(&o["id"], id);
        assert_eq!(o["verdicts"], json!([]));
    }
}

#[test]
fn window_edges_use_the_exact_doubles() {
    // `eventually[0, 0.3] p` started at t = 0.1, p true at the next time
    // stamp. With the nearest doubles, 0.4 - 0.1 = 0.30000000000000004 > 0.3
    // exactly, so the observation at 0.4 lies outside the window and the leaf
    // fails there; at 0.39999999999999997 it lies inside.
    let tree = json!({"action": {"ev": {"a": 0, "b": 0.3, "f": {"p": "p"}}}});
    let obs = |t: &str| format!(r#"[{{"t": 0.1, "props": {{"p": false}}}}, {{"t": {t}, "props": {{"p": true}}}}]"#);
    let lines = [
        format!(r#"{{"id": "out", "tree": {tree}, "trace": {}}}"#, obs("0.4")),
        format!(r#"{{"id": "in", "tree": {tree}, "trace": {}}}"#, obs("0.39999999999999997")),
    ];
    let out = replay(&lines);
    assert_eq!(out[0]["verdicts"], json!(["R", "F"]));
    assert_eq!(out[1]["verdicts"], json!(["R", "S"]));
}

#[test]
fn automata_engine_agrees_with_the_monitor() {
    let input = [
        case(json!("ex1"), example_1_tree(), example_1_trace(7)),
        case(json!("ex1-cut"), example_1_tree(), example_1_trace(5)),
        case(json!("3a"), example_3_tree(), json!([])),
    ]
    .join("\n");
    let automata = tbt(&["replay", "--engine", "automata"], &input);
    assert_eq!(automata.status.code(), Some(0), "{}", String::from_utf8_lossy(&automata.stderr));
    let monitor = tbt(&["replay", "--engine", "monitor"], &input);
    let parse = |o: &Output| -> Vec<Value> {
        String::from_utf8_lossy(&o.stdout).lines().map(|l| serde_json::from_str(l).unwrap()).collect()
    };
    let (a, m) = (parse(&automata), parse(&monitor));
    assert_eq!(a.len(), 3);
    // Verdicts, decision positions and every status, before and after finish().
    assert_eq!(a, m);
}

#[test]
fn automata_engine_names_a_leaf_outside_its_fragment() {
    let nested = json!({"action": {"ev": {"a": 0, "b": 5, "f": {"alw": {"a": 1, "b": 2, "f": {"p": "p"}}}}}});
    let input = case(json!("nested"), nested, trace(2, |_| vec![("p", true)]));
    let out = tbt(&["replay", "--engine", "automata"], &input);
    assert_eq!(out.status.code(), Some(0));
    let line: Value = serde_json::from_str(String::from_utf8_lossy(&out.stdout).trim()).unwrap();
    assert_eq!(line["id"], "nested");
    let error = line["error"].as_str().expect("an error line");
    assert!(error.contains("outside the supported fragment"), "{error}");
}
