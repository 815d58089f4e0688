//! `tbt robustness SPEC.tbt TRACE.csv [--json] [--signal] [--online]`: the
//! reward on a log and a leaf's robustness signal, checked against the
//! library's offline robustness on the same samples.

use std::path::PathBuf;
use std::process::Command;

use serde_json::{Value, json};
use tbt_core::csv::{Reader, Row};
use tbt_core::robustness;
use tbt_core::syntax::parse_text;
use tbt_core::{NodeId, NodeKind};

fn tbt(args: &[&str]) -> (i32, String, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_tbt"))
        .args(args)
        .current_dir(concat!(env!("CARGO_MANIFEST_DIR"), "/.."))
        .output()
        .unwrap();
    (out.status.code().unwrap_or(-1), String::from_utf8(out.stdout).unwrap(), String::from_utf8(out.stderr).unwrap())
}

fn json_lines(stdout: &str) -> Vec<Value> {
    stdout.lines().map(|l| serde_json::from_str(l).unwrap()).collect()
}

fn scratch(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("tbt-robustness-cli-{}-{name}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

fn write(dir: &std::path::Path, file: &str, text: &str) -> String {
    let p = dir.join(file);
    std::fs::write(&p, text).unwrap();
    p.to_str().unwrap().to_string()
}

/// A robustness value as the command writes it: a number, or "inf" / "-inf".
fn real(v: &Value) -> f64 {
    match v {
        Value::String(s) if s == "inf" => f64::INFINITY,
        Value::String(s) if s == "-inf" => f64::NEG_INFINITY,
        other => other.as_f64().unwrap_or_else(|| panic!("not a robustness value: {other}")),
    }
}

/// A path relative to the repository's root (an absolute path stays as it is).
fn repo(path: &str) -> PathBuf {
    std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("..").join(path)
}

/// The rows of a CSV trace, as the command reads them.
fn rows(path: &str) -> (Vec<String>, Vec<Row>) {
    let file = std::fs::File::open(repo(path)).unwrap();
    let mut reader = Reader::new(std::io::BufReader::new(file)).unwrap();
    let mut out = Vec::new();
    let mut row = Row::default();
    while reader.read_row(&mut row).unwrap() {
        out.push(row.clone());
    }
    (reader.signals().to_vec(), out)
}

/// The library's offline robustness of action node `leaf` of `spec_path`
/// at every position of `rows`.
fn offline(spec_path: &str, leaf: NodeId, columns: &[String], rows: &[Row]) -> Vec<f64> {
    let text = std::fs::read_to_string(repo(spec_path)).unwrap();
    let spec = parse_text(&text).unwrap();
    let props = spec.bind(columns).unwrap();
    let NodeKind::Action(f) = spec.tree().node(leaf).kind() else { panic!("not an action") };
    robustness::signal(f, &props, rows.iter().map(|r| (r.t, &r.values[..]))).unwrap()
}

const PICK: &str = "examples/specs/pick_and_place.tbt";
const PICK_LOG: &str = "examples/specs/pick_and_place.csv";

#[test]
fn reward_of_the_pick_and_place_log() {
    let (code, out, err) = tbt(&["robustness", PICK, PICK_LOG, "--json"]);
    assert_eq!(code, 0, "{err}");
    let lines = json_lines(&out);
    // The root succeeds at k = 23 (see `tbt monitor`): 24 reward lines, then the leaves.
    assert_eq!(lines.len(), 24 + 1, "{out}");
    let (columns, log) = rows(PICK_LOG);
    for (k, l) in lines[..24].iter().enumerate() {
        assert_eq!(l.as_object().unwrap().keys().collect::<Vec<_>>(), ["active", "k", "reward", "t"]);
        assert_eq!(l["k"], json!(k));
        assert_eq!(l["t"], json!(log[k].t));
        // reach_object (#1) until it succeeds at 12, grasp_object (#2) at 12, then move_obj2target (#3).
        let active = if k < 12 {
            1
        } else if k == 12 {
            2
        } else {
            3
        };
        assert_eq!(l["active"], json!(active), "k = {k}");
    }
    // The reward of the active leaf is its robustness at its start on the
    // observations so far: the library's offline value on that prefix.
    let reward = |k: usize| real(&lines[k]["reward"]);
    for k in 0..12 {
        let prefix = offline(PICK, NodeId(1), &columns, &log[..=k]);
        assert_eq!(reward(k), prefix[0], "k = {k}");
    }
    assert!(reward(0) < 0.0 && reward(11) > 0.0);
    for k in 13..24 {
        let since = offline(PICK, NodeId(3), &columns, &log[13..=k]);
        assert_eq!(reward(k), since[0], "k = {k}");
    }
    // Each leaf at its start, on the observations it saw.
    let leaves = &lines[24]["leaves"];
    let starts: Vec<_> = leaves.as_array().unwrap().iter().map(|l| (l["node"].clone(), l["start"].clone())).collect();
    assert_eq!(starts, [(json!(1), json!(0)), (json!(2), json!(12)), (json!(3), json!(13))]);
    assert_eq!(real(&leaves[0]["rho"]), offline(PICK, NodeId(1), &columns, &log[..=12])[0]);
    assert_eq!(real(&leaves[1]["rho"]), offline(PICK, NodeId(2), &columns, &log[12..=13])[0]);
    assert_eq!(real(&leaves[2]["rho"]), reward(23));
    assert!(real(&leaves[2]["rho"]) > 0.0);
}

#[test]
fn online_reward_brackets_the_closed_value() {
    let (code, out, err) = tbt(&["robustness", PICK, PICK_LOG, "--json", "--online"]);
    assert_eq!(code, 0, "{err}");
    let lines = json_lines(&out);
    for l in &lines[..lines.len() - 1] {
        let keys: Vec<_> = l.as_object().unwrap().keys().cloned().collect();
        assert_eq!(keys, ["active", "hi", "k", "lo", "reward", "t"]);
        let (lo, r, hi) = (real(&l["lo"]), real(&l["reward"]), real(&l["hi"]));
        assert!(lo <= r && r <= hi, "{l}");
    }
    // eventually: the upper bound stays open, written as a string.
    assert_eq!(lines[0]["hi"], json!("inf"));
    assert_eq!(lines[0]["lo"], json!("-inf"));
    assert!(real(&lines[5]["lo"]).is_finite());
}

#[test]
fn the_text_table() {
    let (code, out, err) = tbt(&["robustness", PICK, PICK_LOG]);
    assert_eq!(code, 0, "{err}");
    assert!(out.starts_with("spec PickAndPlace over examples/specs/pick_and_place.csv: the reward"), "{out}");
    assert!(out.contains("     k          t     reward  active\n"), "{out}");
    assert!(out.contains("    12         12    -0.3000  #2 grasp_object\n"), "{out}");
    assert!(out.contains("25 observations read; the episode ended with success at k=23\n"), "{out}");
    assert!(out.contains("#1 reach_object               0     0.0400\n"), "{out}");
    let (code, out, err) = tbt(&["robustness", PICK, PICK_LOG, "--online"]);
    assert_eq!(code, 0, "{err}");
    assert!(out.contains("     k          t     reward         lo         hi  active\n"), "{out}");
    assert!(out.contains("     0          0    -0.5828       -inf        inf  #1 reach_object\n"), "{out}");
}

/// A leaf over two signals with windows shorter than the log, so that
/// values are decided (and written) while the log is read.
fn wave(dir: &std::path::Path, n: usize) -> String {
    let mut csv = String::from("t,x,moving\n");
    for k in 0..n {
        let x = (k as f64 * 0.37).sin() + 0.2 * (k as f64 * 1.3).cos();
        csv.push_str(&format!("{},{x},{}\n", k as f64 * 0.5, if k % 7 < 4 { "true" } else { "false" }));
    }
    write(dir, "wave.csv", &csv)
}

#[test]
fn signal_equals_the_library_offline_robustness() {
    let dir = scratch("signal");
    let log = wave(&dir, 300);
    for (i, formula) in [
        "eventually[0, 3] always[0.5, 2] high",
        "high until[1, 4] (!high && low)",
        "always[0, 1.5] (high || eventually[0, 2] deep)",
        "eventually[0, 2] (m && always[0, 1] high)",
    ]
    .iter()
    .enumerate()
    {
        let spec = write(
            &dir,
            &format!("leaf{i}.tbt"),
            &format!(
                "spec L {{ prop high = x >= 0.3; prop low = x < 0.1; prop deep = x <= -0.5; prop m = moving; {formula}; }}"
            ),
        );
        let (code, out, err) = tbt(&["robustness", &spec, &log, "--signal", "--json", "--online"]);
        assert_eq!(code, 0, "{formula}: {err}");
        let lines = json_lines(&out);
        let (columns, rows) = rows(&log);
        let want = offline(&spec, NodeId::ROOT, &columns, &rows);
        assert_eq!(lines.len(), want.len());
        for (k, (l, w)) in lines.iter().zip(&want).enumerate() {
            assert_eq!((l["k"].clone(), l["t"].clone()), (json!(k), json!(rows[k].t)));
            assert_eq!(real(&l["rho"]), *w, "{formula} at {k}");
            let (lo, hi) = (real(&l["lo"]), real(&l["hi"]));
            assert!(lo <= *w && *w <= hi, "{formula} at {k}: {l}");
        }
        // Without --online: the same values, no interval.
        let (_, plain, _) = tbt(&["robustness", &spec, &log, "--signal", "--json"]);
        let plain = json_lines(&plain);
        assert!(plain.iter().zip(&lines).all(|(p, l)| p["rho"] == l["rho"] && p.get("lo").is_none()));
    }
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn signal_lines_come_while_the_log_is_read() {
    // A long log read from standard input: the first positions are written
    // before the input ends (the window is 3 s, the log 2 000 s).
    use std::io::{BufRead, BufReader, Write};
    let dir = scratch("stream");
    let spec = write(&dir, "s.tbt", "spec S { prop p = x >= 0.5; eventually[0, 3] p; }");
    let mut child = Command::new(env!("CARGO_BIN_EXE_tbt"))
        .args(["robustness", &spec, "-", "--signal", "--json"])
        .stdin(std::process::Stdio::piped())
        .stdout(std::process::Stdio::piped())
        .spawn()
        .unwrap();
    let mut stdin = child.stdin.take().unwrap();
    writeln!(stdin, "t,x").unwrap();
    for k in 0..10 {
        writeln!(stdin, "{k},{}", k % 3).unwrap();
    }
    stdin.flush().unwrap();
    let mut stdout = BufReader::new(child.stdout.take().unwrap());
    let mut first = String::new();
    stdout.read_line(&mut first).unwrap();
    // x at 0..=3 is 0, 1, 2, 0: the best is 2 - 0.5.
    assert_eq!(serde_json::from_str::<Value>(&first).unwrap(), json!({"k": 0, "t": 0.0, "rho": 1.5}));
    drop(stdin);
    let rest: Vec<String> = stdout.lines().map(|l| l.unwrap()).collect();
    assert_eq!(rest.len(), 9);
    assert!(child.wait().unwrap().success());
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn infinities_are_strings() {
    let dir = scratch("inf");
    let log = write(&dir, "log.csv", "t,moving\n0,true\n1,false\n2,true\n");
    // A Boolean signal has robustness +inf or -inf.
    let spec = write(&dir, "b.tbt", "spec B { prop m = moving; m; }");
    let (code, out, err) = tbt(&["robustness", &spec, &log, "--signal", "--json", "--online"]);
    assert_eq!(code, 0, "{err}");
    assert_eq!(
        json_lines(&out),
        [
            json!({"k": 0, "t": 0.0, "rho": "inf", "lo": "inf", "hi": "inf"}),
            json!({"k": 1, "t": 1.0, "rho": "-inf", "lo": "-inf", "hi": "-inf"}),
            json!({"k": 2, "t": 2.0, "rho": "inf", "lo": "inf", "hi": "inf"}),
        ]
    );
    let (_, text, _) = tbt(&["robustness", &spec, &log, "--signal"]);
    assert!(text.contains("     1          1       -inf\n"), "{text}");
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn a_failing_leaf_ends_the_episode_with_a_negative_reward() {
    let dir = scratch("fail");
    let spec = write(
        &dir,
        "s.tbt",
        "spec S { prop near = d <= 1; prop safe = v < 2;\n  sequence { reach: eventually[0, 10] near; hold: always[0, 5] safe; } }",
    );
    // near at t = 2, then v goes over 2 at t = 4: `hold` fails there.
    let log = write(&dir, "log.csv", "t,d,v\n0,3,0\n1,2,0\n2,0.5,1\n3,0.2,1.5\n4,0.1,2.5\n5,0.1,0\n6,0.1,0\n");
    let (code, out, err) = tbt(&["robustness", &spec, &log, "--json"]);
    assert_eq!(code, 0, "{err}");
    let lines = json_lines(&out);
    // No line after the observation that ended the episode (rows 5 and 6 are read and checked).
    assert_eq!(lines.len(), 5 + 1, "{out}");
    let active: Vec<_> = lines[..5].iter().map(|l| l["active"].as_u64().unwrap()).collect();
    assert_eq!(active, [1, 1, 2, 2, 2]);
    let rewards: Vec<f64> = lines[..5].iter().map(|l| real(&l["reward"])).collect();
    assert_eq!(rewards, [1.0 - 3.0, 1.0 - 2.0, 2.0 - 1.0, 2.0 - 1.5, 2.0 - 2.5]);
    assert_eq!(
        lines[5],
        json!({"leaves": [{"node": 1, "start": 0, "rho": 0.5}, {"node": 2, "start": 2, "rho": -0.5}]})
    );
    let (_, text, _) = tbt(&["robustness", &spec, &log]);
    assert!(text.contains("7 observations read; the episode ended with failure at k=4"), "{text}");
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn a_leaf_that_never_starts_has_no_value() {
    let dir = scratch("never");
    let spec = write(
        &dir,
        "s.tbt",
        "spec S { prop a = x > 0; sequence { first: always[0, 5] a; second: eventually[0, 1] a; } }",
    );
    let log = write(&dir, "log.csv", "t,x\n0,1\n1,2\n");
    let (code, out, err) = tbt(&["robustness", &spec, &log, "--json"]);
    assert_eq!(code, 0, "{err}");
    let lines = json_lines(&out);
    assert_eq!(
        lines.last().unwrap(),
        &json!({"leaves": [{"node": 1, "start": 0, "rho": 1.0}, {"node": 2, "start": null, "rho": null}]})
    );
    let (_, text, _) = tbt(&["robustness", &spec, &log]);
    assert!(text.contains("2 observations read; the episode has not ended\n"), "{text}");
    assert!(text.contains("#2 second                     -          -\n"), "{text}");
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn errors_say_where() {
    let dir = scratch("errors");
    let spec = write(&dir, "s.tbt", "spec S { prop p = x > 0; eventually[0, 2] p; }");
    // A bad value: line 3, column 3; the rows before it were reported.
    let bad = write(&dir, "bad.csv", "t,x\n0,-1\n1,abc\n");
    let (code, out, err) = tbt(&["robustness", &spec, &bad, "--json"]);
    assert_eq!(code, 2);
    assert_eq!(json_lines(&out).len(), 1);
    assert_eq!(err, format!("error: {bad}:3:3: column `x`: expected a number or `true`/`false`, found `abc`\n"));
    let (code, _, err) = tbt(&["robustness", &spec, &bad, "--signal"]);
    assert_eq!(code, 2);
    assert!(err.starts_with(&format!("error: {bad}:3:3: ")), "{err}");
    // Time stamps that do not increase, even after the episode ended.
    let back = write(&dir, "back.csv", "t,x\n0,1\n1,1\n1,2\n");
    let (code, _, err) = tbt(&["robustness", &spec, &back]);
    assert_eq!(code, 2);
    assert!(err.contains(&format!("{back}:4: observation 2: time stamp 1 is not greater")), "{err}");
    // --signal on a tree: a clear error, nothing on standard output.
    let (code, out, err) = tbt(&["robustness", PICK, PICK_LOG, "--signal", "--json"]);
    assert_eq!((code, out.as_str()), (2, ""));
    assert!(
        err.starts_with(&format!(
            "error: {PICK}: --signal needs a spec whose root is a single action leaf (a formula); its root is #0 pick_and_place"
        )),
        "{err}"
    );
    // A signal the log does not have: the spec's position and a caret.
    let (code, _, err) = tbt(&["robustness", PICK, &bad]);
    assert_eq!(code, 2);
    assert!(err.contains("unknown signal `ee_x`"), "{err}");
    assert!(err.contains(&format!("[{PICK}:14:")), "{err}");
    assert!(err.contains('^'), "{err}");
    // A file that does not exist.
    let (code, _, err) = tbt(&["robustness", &spec, "no/such.csv"]);
    assert_eq!(code, 2);
    assert!(err.starts_with("error: cannot read no/such.csv: "), "{err}");
    std::fs::remove_dir_all(&dir).unwrap();
}
