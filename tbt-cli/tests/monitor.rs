//! `tbt monitor SPEC.tbt TRACE.csv [--json] [--finish]` on the example specs
//! and on broken inputs.

use std::process::Command;

use serde_json::{Value, json};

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

fn done(node: u32, value: &str, start: usize, at: usize) -> Value {
    json!({"node": node, "state": "done", "value": value, "start": start, "at": at})
}

#[test]
fn mission_full_battery() {
    // The robot reaches A (1, 8) at t = 7 with 93 % battery, so the selector's
    // condition succeeds at once, and B (8, 8) at t = 14.
    let (code, out, err) =
        tbt(&["monitor", "examples/specs/mobile_robot.tbt", "examples/specs/mobile_robot.csv", "--json", "--finish"]);
    assert_eq!(code, 0, "{err}");
    let lines = json_lines(&out);
    assert_eq!(lines.len(), 15 + 1);
    for (k, l) in lines[..15].iter().enumerate() {
        let decided = k >= 14;
        assert_eq!(l["k"], json!(k));
        assert_eq!(l["t"], json!(k as f64));
        assert_eq!(l["verdict"], json!(if decided { "S" } else { "R" }));
        assert_eq!(l["decided_at"], if decided { json!(14) } else { Value::Null });
    }
    let status = json!([
        done(0, "S", 0, 14),
        done(1, "S", 0, 7),
        done(2, "S", 7, 7),
        done(3, "S", 7, 7),
        {"node": 4, "state": "idle"},
        done(5, "S", 7, 14),
    ]);
    let expected = json!({"verdict": "S", "at": 14, "status": status});
    assert_eq!(lines[15], json!({"final": expected, "finish": expected}));
}

#[test]
fn mission_low_battery_recharges() {
    // 68 % at A (t = 7): the condition fails, the robot reaches the charger
    // (5, 1) at t = 18, then B at t = 28.
    let (code, out, err) =
        tbt(&["monitor", "examples/specs/mobile_robot.tbt", "examples/specs/mobile_robot_low_battery.csv", "--json"]);
    assert_eq!(code, 0, "{err}");
    let lines = json_lines(&out);
    let last = lines.last().unwrap();
    assert!(last.get("finish").is_none(), "no `finish` without --finish");
    assert_eq!(last["final"]["verdict"], "S");
    assert_eq!(last["final"]["at"], 28);
    let st = &last["final"]["status"];
    assert_eq!(st[3], done(3, "F", 7, 7));
    assert_eq!(st[4], done(4, "S", 7, 18));
    assert_eq!(st[5], done(5, "S", 18, 28));
}

#[test]
fn pick_and_place_timeline() {
    let (code, out, err) = tbt(&["monitor", "examples/specs/pick_and_place.tbt", "examples/specs/pick_and_place.csv"]);
    assert_eq!(code, 0, "{err}");
    // The end effector is near the cube from t = 10 and stays, so the
    // `always[0, 2]` window closes at t = 12; the gripper closes at t = 13;
    // the cube is at the target at t = 23.
    assert!(out.contains("#1 reach_object: Success (started 0, decided 12)"), "{out}");
    assert!(out.contains("#2 grasp_object: Success (started 12, decided 13)"), "{out}");
    assert!(out.contains("k=23 t=23: Success at 23"), "{out}");
    assert!(out.ends_with("final: Success at 23\n"), "{out}");
}

#[test]
fn finish_decides_what_is_running() {
    let dir = std::env::temp_dir().join(format!("tbt-monitor-cli-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let spec = dir.join("s.tbt");
    let trace = dir.join("t.csv");
    std::fs::write(&spec, "spec S { prop p = x > 0; g: always[0, 10] p; }").unwrap();
    std::fs::write(&trace, "t,x\n0,1\n1,true\n").unwrap();
    let (code, out, _) = tbt(&["monitor", spec.to_str().unwrap(), trace.to_str().unwrap(), "--json", "--finish"]);
    assert_eq!(code, 0);
    let last = json_lines(&out).pop().unwrap();
    assert_eq!(
        last["final"],
        json!({"verdict": "R", "at": null, "status": [{"node": 0, "state": "running", "since": 0}]})
    );
    assert_eq!(last["finish"], json!({"verdict": "S", "at": 1, "status": [done(0, "S", 0, 1)]}));
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn spec_errors_have_file_line_column_and_caret() {
    let dir = std::env::temp_dir().join(format!("tbt-monitor-err-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let spec = dir.join("bad.tbt");
    let trace = dir.join("t.csv");
    std::fs::write(&spec, "spec S {\n    prop p = x;\n    eventually[5, 1] q;\n}\n").unwrap();
    std::fs::write(&trace, "t,x\n0,1\n").unwrap();
    let (code, out, err) = tbt(&["monitor", spec.to_str().unwrap(), trace.to_str().unwrap()]);
    assert_eq!(code, 2);
    assert_eq!(out, "");
    assert!(err.contains("interval is reversed: a > b"), "{err}");
    assert!(err.contains("unknown prop `q`"), "{err}");
    assert!(err.contains("bad.tbt:3:15]"), "{err}");
    assert!(err.contains("bad.tbt:3:22]"), "{err}");
    assert!(err.contains(" 3 |     eventually[5, 1] q;"), "{err}");
    assert!(err.contains("              ^^^^^^"), "{err}");

    // A signal the trace lacks is an error in the spec, too.
    std::fs::write(&spec, "spec S {\n    prop p = y > 1;\n    p;\n}\n").unwrap();
    let (code, _, err) = tbt(&["monitor", spec.to_str().unwrap(), trace.to_str().unwrap()]);
    assert_eq!(code, 2);
    assert!(err.contains("unknown signal `y`: the trace has no column of that name (its columns: x)"), "{err}");
    assert!(err.contains("bad.tbt:2:14]"), "{err}");

    // CSV errors name the line and the column.
    std::fs::write(&spec, "spec S { prop p = x; p; }").unwrap();
    std::fs::write(&trace, "t,x\n0,1\n1,maybe\n").unwrap();
    let (code, _, err) = tbt(&["monitor", spec.to_str().unwrap(), trace.to_str().unwrap()]);
    assert_eq!(code, 2);
    assert!(err.contains("t.csv:3:3: column `x`: expected a number or `true`/`false`, found `maybe`"), "{err}");
    std::fs::write(&trace, "t,x\n1,1\n1,0\n").unwrap();
    let (code, _, err) = tbt(&["monitor", spec.to_str().unwrap(), trace.to_str().unwrap(), "--json"]);
    assert_eq!(code, 2);
    assert!(
        err.contains("t.csv:3: observation 1: time stamp 1 is not greater than the previous time stamp 1"),
        "{err}"
    );
    std::fs::remove_dir_all(&dir).unwrap();
}

/// A fresh directory for one test's files.
fn scratch(name: &str) -> std::path::PathBuf {
    let dir = std::env::temp_dir().join(format!("tbt-monitor-{name}-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

#[test]
fn spec_errors_look_the_same_in_monitor_and_export() {
    let dir = scratch("shape");
    let spec = dir.join("bad.tbt");
    let trace = dir.join("t.csv");
    std::fs::write(&spec, "spec S {\n    prop p = x;\n    eventually[5, 1] p;\n}\n").unwrap();
    std::fs::write(&trace, "t,x\n0,1\n").unwrap();
    let (code, out, monitor) = tbt(&["monitor", spec.to_str().unwrap(), trace.to_str().unwrap()]);
    assert_eq!((code, out.as_str()), (2, ""));
    let (code, out, export) = tbt(&["export", spec.to_str().unwrap(), "--format", "uppaal"]);
    assert_eq!((code, out.as_str()), (2, ""));
    assert_eq!(monitor, export);
    assert!(export.contains("interval is reversed: a > b"), "{export}");
    assert!(export.contains("bad.tbt:3:15]"), "{export}");
    assert!(export.contains(" 3 |     eventually[5, 1] p;"), "{export}");
    assert!(export.contains("              ^^^^^^"), "{export}");
    std::fs::remove_dir_all(&dir).unwrap();
}
