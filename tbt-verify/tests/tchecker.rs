//! The checker's answers against TChecker's `tck-reach` on the exported
//! `.tck` model of the same trees (free environment that may end the trace),
//! with the state counts of both printed side by side.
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
use tbt_verify::{Options, Verdict, check};

/// `tck-reach`'s verdict and its numbers of visited and stored states.
fn reach(prog: &Path, file: &Path, label: &str) -> (bool, String) {
    let out = Command::new(prog)
        .args(["-a", "reach", "-s", "bfs", "-l", label])
        .arg(file)
        .output()
        .unwrap_or_else(|e| panic!("{}: {e}", prog.display()));
    let text = String::from_utf8_lossy(&out.stdout).into_owned();
    assert!(
        out.status.success(),
        "tck-reach failed on {}:\n{text}{}",
        file.display(),
        String::from_utf8_lossy(&out.stderr)
    );
    let field = |key: &str| text.lines().find_map(|l| l.strip_prefix(key).map(|v| v.trim().to_string()));
    let verdict = match field("REACHABLE").as_deref() {
        Some("true") => true,
        Some("false") => false,
        _ => panic!("no verdict from tck-reach:\n{text}"),
    };
    let states = format!(
        "visited {} stored {}",
        field("VISITED_STATES").unwrap_or_else(|| "?".into()),
        field("STORED_STATES").unwrap_or_else(|| "?".into())
    );
    (verdict, states)
}

fn trees() -> Vec<(String, Tree)> {
    let mut runner = TestRunner::deterministic();
    let strategy = common::any_tree();
    (0..24)
        .map(|i| (format!("random{i}"), strategy.new_tree(&mut runner).expect("a tree").current().tree(1.0)))
        .collect()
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
        let nta = network_with(&tree, Some(1.0), Environment::FreeWithFinish).unwrap();
        let path = dir.join(format!("{name}.tck"));
        std::fs::write(&path, tchecker::to_tck(&nta, "spec").unwrap()).unwrap();
        let ours = check(&tree, &Options::default()).unwrap();
        let (succeed, s1) = reach(&prog, &path, tchecker::SUCCESS_LABEL);
        let (fail, s2) = reach(&prog, &path, tchecker::FAILURE_LABEL);
        eprintln!(
            "{name}: tbt-verify {} states (all questions); tck-reach success: {s1}, failure: {s2}",
            ours.explored.states
        );
        assert_eq!(ours.succeed.answer == Verdict::Yes, succeed, "{name}: can succeed, on {tree}");
        assert_eq!(ours.fail.answer == Verdict::Yes, fail, "{name}: can fail, on {tree}");
    }
}
