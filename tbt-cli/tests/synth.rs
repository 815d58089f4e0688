//! `tbt synth SPEC.tbt WORLD.json [--goal …] [--json] [-o RUN.csv] [--max-states N]
//! [--time-limit S]`: the JSON contract of INTERCHANGE.md, the text timeline,
//! the CSV run read back by `tbt monitor --finish`, and the errors.

use std::path::PathBuf;
use std::process::Command;

use serde_json::Value;

fn tbt(args: &[&str]) -> (i32, String, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_tbt")).args(args).output().unwrap();
    (out.status.code().unwrap_or(-1), String::from_utf8(out.stdout).unwrap(), String::from_utf8(out.stderr).unwrap())
}

/// A directory of files written by one test.
struct Dir(PathBuf);

impl Dir {
    fn new(name: &str) -> Dir {
        let dir = std::env::temp_dir().join(format!("tbt-synth-{name}-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        Dir(dir)
    }

    fn file(&self, name: &str, text: &str) -> String {
        let p = self.0.join(name);
        std::fs::write(&p, text).unwrap();
        p.to_str().unwrap().to_string()
    }

    fn path(&self, name: &str) -> String {
        self.0.join(name).to_str().unwrap().to_string()
    }
}

impl Drop for Dir {
    fn drop(&mut self) {
        let _ = std::fs::remove_dir_all(&self.0);
    }
}

const SPEC: &str = "spec Errand {
    prop at_end = x == 4;
    prop home = x == 0 && lit;
    errand: sequence {
        go: eventually[0, 10] at_end;
        back: eventually[0, BACK] home;
    }
}
";

/// A corridor of cells 0..=4 (signal `x`, and `lit`, true everywhere): a
/// move to a neighbour takes 1, waiting in a cell 2.
fn corridor() -> String {
    let states: Vec<String> = (0..5).map(|x| format!("[{x}, true]")).collect();
    let mut transitions = vec![];
    for x in 0..5 {
        transitions.push(format!("[{x}, {x}, 2]"));
        if x < 4 {
            transitions.push(format!("[{x}, {}, 1]", x + 1));
        }
        if x > 0 {
            transitions.push(format!("[{x}, {}, 1]", x - 1));
        }
    }
    format!(
        "{{\"signals\": [\"x\", \"lit\"],\n \"initial\": 0,\n \"states\": [{}],\n \"transitions\": [{}]}}\n",
        states.join(", "),
        transitions.join(", ")
    )
}

#[test]
fn a_run_is_found_printed_as_json_and_written_as_csv_that_the_monitor_accepts() {
    let dir = Dir::new("yes");
    let spec = dir.file("errand.tbt", &SPEC.replace("BACK", "10"));
    let world = dir.file("corridor.json", &corridor());
    let csv = dir.path("run.csv");
    let (code, out, err) = tbt(&["synth", &spec, &world, "--json", "-o", &csv]);
    assert_eq!(code, 0, "{err}");
    assert_eq!(out.lines().count(), 1, "{out}");
    let v: Value = serde_json::from_str(&out).unwrap();
    let keys: Vec<_> = v.as_object().unwrap().keys().cloned().collect();
    assert_eq!(keys, ["answer", "duration", "explored", "goal", "run", "steps"]);
    assert_eq!((&v["answer"], &v["goal"]), (&"yes".into(), &"success".into()));
    assert_eq!((v["duration"].as_f64(), v["steps"].as_u64()), (Some(8.0), Some(8)));
    let states: Vec<u64> = v["run"].as_array().unwrap().iter().map(|s| s["state"].as_u64().unwrap()).collect();
    assert_eq!(states, [0, 1, 2, 3, 4, 3, 2, 1, 0]);
    assert_eq!(v["run"][4], serde_json::json!({"t": 4.0, "state": 4}));
    assert!(v["explored"]["states"].as_u64().unwrap() > 5);
    let text = std::fs::read_to_string(&csv).unwrap();
    assert!(text.starts_with("t,x,lit\n0,0,true\n1,1,true\n"), "{text}");
    assert_eq!(text.lines().count(), 10);
    // The run, monitored with the end of the trace: the root succeeds at its
    // last row, before and after finish().
    let (code, out, err) = tbt(&["monitor", &spec, &csv, "--finish", "--json"]);
    assert_eq!(code, 0, "{err}");
    let last: Value = serde_json::from_str(out.lines().last().unwrap()).unwrap();
    assert_eq!(last["final"]["verdict"], "S", "{out}");
    assert_eq!(last["final"]["at"], 8, "{out}");
    assert_eq!(last["finish"]["verdict"], "S", "{out}");
}

#[test]
fn the_text_shows_the_run_with_node_decisions() {
    let dir = Dir::new("text");
    let spec = dir.file("errand.tbt", &SPEC.replace("BACK", "10"));
    let world = dir.file("corridor.json", &corridor());
    let (code, out, err) = tbt(&["synth", &spec, &world]);
    assert_eq!(code, 0, "{err}");
    assert!(out.contains("goal success: yes, in 8 time units and 8 steps"), "{out}");
    assert!(
        out.contains("#0 t = 0: state 0 (x = 0, lit = true)\n      errand (node 0) starts\n      go (node 1) starts"),
        "{out}"
    );
    assert!(
        out.contains("#4 t = 4: state 4 (x = 4, lit = true)\n      go (node 1) succeeds\n      back (node 2) starts"),
        "{out}"
    );
    assert!(
        out.contains(
            "#8 t = 8: state 0 (x = 0, lit = true)\n      back (node 2) succeeds\n      errand (node 0) succeeds"
        ),
        "{out}"
    );
}

#[test]
fn no_is_a_proof_and_failure_can_be_asked_for() {
    let dir = Dir::new("no");
    let spec = dir.file("errand.tbt", &SPEC.replace("BACK", "3"));
    let world = dir.file("corridor.json", &corridor());
    let csv = dir.path("run.csv");
    let (code, out, err) = tbt(&["synth", &spec, &world, "--json", "-o", &csv]);
    assert_eq!(code, 0, "{err}");
    let v: Value = serde_json::from_str(&out).unwrap();
    assert_eq!(v["answer"], "no");
    assert!(v["run"].is_null() && v["duration"].is_null() && v["steps"].is_null(), "{out}");
    assert!(!std::path::Path::new(&csv).exists());
    assert!(err.contains("is not written"), "{err}");
    let (code, out, _) = tbt(&["synth", &spec, &world]);
    assert_eq!(code, 0);
    assert!(out.contains("goal success: no (no run of the world reaches it"), "{out}");
    // Failure: `back` fails 3 after reaching the end at 4.
    let (code, out, err) = tbt(&["synth", &spec, &world, "--goal", "failure", "--json"]);
    assert_eq!(code, 0, "{err}");
    let v: Value = serde_json::from_str(&out).unwrap();
    assert_eq!((&v["answer"], &v["goal"], v["duration"].as_f64()), (&"yes".into(), &"failure".into(), Some(7.0)));
}

#[test]
fn errors_say_where_and_what() {
    let dir = Dir::new("errors");
    let spec = dir.file("errand.tbt", &SPEC.replace("BACK", "10"));
    let world = dir.file("corridor.json", &corridor());
    let bad = dir.file(
        "bad.json",
        "{\"signals\": [\"x\", \"lit\"], \"initial\": 0,\n \"states\": [[0, true]],\n \"transitions\": [[0, 7, 1]]}",
    );
    let (code, out, err) = tbt(&["synth", &spec, &bad]);
    assert_eq!((code, out.as_str()), (2, ""));
    assert_eq!(err, format!("error: {bad}:3:22: transition 0: unknown state 7 (the world has 1 state)\n"));
    let short = dir
        .file("short.json", "{\"signals\": [\"x\", \"lit\"], \"initial\": 0, \"states\": [[0]], \"transitions\": []}");
    let (code, _, err) = tbt(&["synth", &spec, &short]);
    assert_eq!(code, 2);
    assert!(err.contains(":1:52: state 0: expected 2 values (one per signal), found 1"), "{err}");
    // A signal of the spec that the world does not have: drawn with a caret.
    let unlit =
        dir.file("unlit.json", "{\"signals\": [\"x\"], \"initial\": 0, \"states\": [[0]], \"transitions\": []}");
    let (code, _, err) = tbt(&["synth", &spec, &unlit]);
    assert_eq!(code, 2);
    assert!(err.contains("unknown signal `lit`") && err.contains("errand.tbt:3:"), "{err}");
    let (code, _, err) = tbt(&["synth", &spec, &world, "--max-states", "2"]);
    assert_eq!(code, 2);
    assert!(err.contains("the limit of 2 product states was reached") && err.contains("no answer"), "{err}");
    let (code, _, err) = tbt(&["synth", &spec, &dir.path("missing.json")]);
    assert_eq!(code, 2);
    assert!(err.contains("cannot read"), "{err}");
}

#[test]
fn export_puts_the_world_in_the_model() {
    let dir = Dir::new("export");
    let spec = dir.file("errand.tbt", &SPEC.replace("BACK", "10"));
    let world = dir.file(
        "w.json",
        r#"{"signals": ["x", "lit"], "initial": 0, "states": [[0, true], [4, false]], "transitions": [[0, 1, 1.5], [1, 0, 1]]}"#,
    );
    let (code, tck, err) = tbt(&["export", &spec, "--world", &world, "--format", "tchecker"]);
    assert_eq!(code, 0, "{err}");
    // The unit 0.1 fits the duration 1.5 and the bounds.
    for line in [
        "int:1:0:1:0:world_state",
        "location:env:init{initial: : invariant:t_env<=0}",
        "location:env:ready1{}",
        "location:env:arrived1{committed:}",
        "edge:env:init:arrived0:tau{provided:t_env==0 : do:world_state=0;at_end=0;home=1;t_env=0}",
        "edge:env:ready0:arrived1:tau{provided:world_state==0&&t_env==15 : do:world_state=1;at_end=1;home=0;t_env=0}",
        "edge:env:arrived1:ready1:obs_send{}",
    ] {
        assert!(tck.lines().any(|l| l == line), "{line} in\n{tck}");
    }
    let (code, xml, err) = tbt(&["export", &spec, "--world", &world, "--format", "uppaal"]);
    assert_eq!(code, 0, "{err}");
    assert!(xml.contains("<name>Env</name>") && xml.contains(">arrived1</name>"), "{xml}");
    assert!(xml.contains("<formula>E&lt;&gt; errand.success</formula>"), "{xml}");
    let (code, _, err) = tbt(&["export", &spec, "--world", &world, "--format", "tchecker", "--time-unit", "1"]);
    assert_eq!(code, 2);
    assert!(err.contains("w.json: transition 0 (0 -> 1): duration = 1.5 is not an integer multiple"), "{err}");
    let (code, _, err) = tbt(&["export", &spec, "--world", &world, "--format", "tchecker", "--environment", "finish"]);
    assert_eq!(code, 2, "{err}");
}
