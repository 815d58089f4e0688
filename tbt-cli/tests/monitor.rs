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
fn standard_input_is_read_row_by_row_while_the_pipe_stays_open() {
    use std::io::{BufRead, BufReader, Write};
    use std::process::Stdio;
    use std::sync::mpsc;
    use std::time::Duration;

    let dir = scratch("stdin");
    let spec = dir.join("s.tbt");
    std::fs::write(&spec, "spec S { prop p = x > 0; g: eventually[0, 10] p; }").unwrap();
    let mut child = Command::new(env!("CARGO_BIN_EXE_tbt"))
        .args(["monitor", spec.to_str().unwrap(), "-", "--json"])
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let mut stdin = child.stdin.take().unwrap();
    // Lines of standard output arrive through a channel, so that a monitor
    // that waits for more input before writing fails the test instead of
    // hanging it.
    let (send, lines) = mpsc::channel();
    let stdout = BufReader::new(child.stdout.take().unwrap());
    let reading = std::thread::spawn(move || {
        for line in stdout.lines() {
            if send.send(line.unwrap()).is_err() {
                break;
            }
        }
    });
    let next = || {
        let line = lines.recv_timeout(Duration::from_secs(60)).expect("the row's verdict while the pipe is open");
        serde_json::from_str::<Value>(&line).unwrap()
    };
    stdin.write_all(b"t,x\n").unwrap();
    stdin.flush().unwrap();
    for (k, x) in [0, 0, 0].iter().enumerate() {
        writeln!(stdin, "{k},{x}").unwrap();
        stdin.flush().unwrap();
        assert_eq!(next(), json!({"k": k, "t": k as f64, "verdict": "R", "decided_at": null}));
    }
    stdin.write_all(b"3,1\n").unwrap();
    stdin.flush().unwrap();
    assert_eq!(next(), json!({"k": 3, "t": 3.0, "verdict": "S", "decided_at": 3}));
    drop(stdin);
    assert_eq!(next()["final"]["verdict"], "S");
    assert!(child.wait().unwrap().success());
    reading.join().unwrap();
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn bad_rows_are_errors_with_line_and_column() {
    let dir = scratch("rows");
    let spec = dir.join("s.tbt");
    let trace = dir.join("t.csv");
    std::fs::write(&spec, "spec S { prop p = x > 0 && ok; p; }").unwrap();
    let cases = [
        ("t,x,ok\n0,1,true\n1,NaN,true\n", "t.csv:3:3: column `x`: `NaN` is not a finite number"),
        ("t,x,ok\n0, inf,true\n", "t.csv:2:4: column `x`: `inf` is not a finite number"),
        ("t,x,ok\n0,1,true\n1,2\n", "t.csv:3:4: expected 3 fields (as in the header), found 2"),
        ("t,x,ok\n0,1,true,4\n", "t.csv:2:10: expected 3 fields (as in the header), found 4"),
        ("t,x,ok\n0,1,yes\n", "t.csv:2:5: column `ok`: expected a number or `true`/`false`, found `yes`"),
        ("t,x,ok\nnow,1,true\n", "t.csv:2:1: column `t`: expected a time stamp (a number), found `now`"),
        ("x,t\n", "t.csv:1:1: the first column must be `t`, found `x`"),
    ];
    for (json, args) in [(true, vec!["--json"]), (false, vec![])] {
        for (text, message) in cases {
            std::fs::write(&trace, text).unwrap();
            let mut all = vec!["monitor", spec.to_str().unwrap(), trace.to_str().unwrap()];
            all.extend(&args);
            let (code, out, err) = tbt(&all);
            assert_eq!(code, 2, "{text:?}: {out}{err}");
            assert_eq!(err, format!("error: {}/{message}\n", dir.display()), "{text:?}");
            // The rows before the bad one have been reported.
            let good = text.lines().count().saturating_sub(2);
            if json {
                assert_eq!(out.lines().count(), good, "{text:?}: {out}");
            }
        }
    }
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn the_timeline_shows_only_changes() {
    let dir = scratch("timeline");
    let spec = dir.join("s.tbt");
    let trace = dir.join("t.csv");
    // A sequence with two leaves: `hold` runs from 0 and succeeds when its
    // window closes at 50, `reach` starts then and succeeds when x > 5.
    std::fs::write(
        &spec,
        "spec S { prop p = x > 0; prop q = x > 5; sequence { hold: always[0, 50] p; reach: eventually[0, 80] q; } }",
    )
    .unwrap();
    let mut text = String::from("t,x\n");
    for k in 0..100 {
        text.push_str(&format!("{k},{}\n", if k == 70 { 9 } else { 1 }));
    }
    std::fs::write(&trace, &text).unwrap();
    let (code, out, err) = tbt(&["monitor", spec.to_str().unwrap(), trace.to_str().unwrap()]);
    assert_eq!(code, 0, "{err}");
    let steps: Vec<&str> = out.lines().filter(|l| l.starts_with("k=")).collect();
    assert_eq!(steps, ["k=0 t=0: Running", "k=50 t=50: Running", "k=70 t=70: Success at 70"], "{out}");
    assert!(out.contains("\n    #1 hold: Success (started 0, decided 50)\n"), "{out}");
    assert!(out.contains("\n    #2 reach: Success (started 50, decided 70)\n"), "{out}");
    assert!(out.ends_with("100 observations read, 3 with a change\nfinal: Success at 70\n"), "{out}");
    std::fs::remove_dir_all(&dir).unwrap();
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
