//! The checker's answers against TChecker's `tck-reach` on the exported
//! `.tck` model of the same trees (free environment that may end the trace),
//! with the state counts of both for the whole zone graph printed side by
//! side.
//!
//! `tck-reach` comes from `$TBT_TCK_REACH` or the `PATH`; without it the test
//! is skipped with a record (`tbt_testkit`), or fails under
//! `TBT_REQUIRE_TOOLS=1`.

mod common;

use std::path::Path;
use std::process::Command;

use proptest::strategy::{Strategy, ValueTree};
use proptest::test_runner::TestRunner;
use tbt_core::Tree;
use tbt_uppaal::{Environment, network_with, tchecker};
use tbt_verify::{Answer, Options, check};

/// Runs `tck-reach` with `args` on `file`: its output, as `KEY value` lines.
fn tck_reach(prog: &Path, file: &Path, args: &[&str]) -> String {
    let out = Command::new(prog).args(args).arg(file).output().unwrap_or_else(|e| panic!("{}: {e}", prog.display()));
    let text = String::from_utf8_lossy(&out.stdout).into_owned();
    assert!(
        out.status.success(),
        "tck-reach failed on {}:\n{text}{}",
        file.display(),
        String::from_utf8_lossy(&out.stderr)
    );
    text
}

fn field<'a>(text: &'a str, key: &str) -> Option<&'a str> {
    text.lines().find_map(|l| l.strip_prefix(key).map(str::trim))
}

/// `tck-reach`'s verdict on `label` (breadth-first reachability).
fn reach(prog: &Path, file: &Path, label: &str) -> bool {
    let text = tck_reach(prog, file, &["-a", "reach", "-s", "bfs", "-l", label]);
    match field(&text, "REACHABLE") {
        Some("true") => true,
        Some("false") => false,
        _ => panic!("no verdict from tck-reach:\n{text}"),
    }
}

/// The states `tck-reach` stores for the whole zone graph, breadth-first
/// with zone inclusion (what tbt-verify does with `stop_early` off).
fn whole_graph(prog: &Path, file: &Path) -> String {
    let text = tck_reach(prog, file, &["-a", "covreach", "-s", "bfs"]);
    field(&text, "STORED_STATES").unwrap_or("?").to_string()
}

/// Random trees with bounds in whole units and (so that lower and upper
/// bounds differ in LU extrapolation) three times larger, and the example
/// specs.
fn trees() -> Vec<(String, Tree)> {
    let mut runner = TestRunner::deterministic();
    let strategy = common::any_tree();
    let mut out: Vec<(String, Tree)> = (0..40)
        .map(|i| {
            let scale = if i % 2 == 0 { 1.0 } else { 3.0 };
            (format!("random{i}"), strategy.new_tree(&mut runner).expect("a tree").current().tree(scale))
        })
        .collect();
    for file in ["mobile_robot.tbt", "pick_and_place.tbt"] {
        let path = format!("{}/../examples/specs/{file}", env!("CARGO_MANIFEST_DIR"));
        let spec = tbt_core::syntax::parse_text(&std::fs::read_to_string(&path).unwrap()).unwrap();
        out.push((file.to_string(), spec.tree().clone()));
    }
    out
}

#[test]
fn answers_equal_tck_reach() {
    let Some(prog) = tbt_testkit::external_tool("TBT_TCK_REACH", "tck-reach", "tbt-verify answers_equal_tck_reach")
    else {
        return;
    };
    let dir = std::env::temp_dir().join(format!("tbt-verify-tck-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    for (name, tree) in trees() {
        let nta = network_with(&tree, None, Environment::FreeWithFinish).unwrap();
        let path = dir.join(format!("{name}.tck"));
        std::fs::write(&path, tchecker::to_tck(&nta, "spec").unwrap()).unwrap();
        let ours = check(&tree, &Options::default()).unwrap();
        let whole = check(&tree, &Options { stop_early: false, ..Options::default() }).unwrap();
        let succeed = reach(&prog, &path, tchecker::SUCCESS_LABEL);
        let fail = reach(&prog, &path, tchecker::FAILURE_LABEL);
        eprintln!(
            "{name}: whole zone graph: tbt-verify {} states, tck-reach {} states",
            whole.explored.states,
            whole_graph(&prog, &path)
        );
        assert_eq!(ours.succeed.answer == Answer::Yes, succeed, "{name}: can succeed, on {tree}");
        assert_eq!(ours.fail.answer == Answer::Yes, fail, "{name}: can fail, on {tree}");
        assert_eq!((whole.succeed.answer, whole.fail.answer), (ours.succeed.answer, ours.fail.answer), "{name}");
    }
    std::fs::remove_dir_all(&dir).ok();
}
