//! The checker's answers against TChecker's `tck-reach` on the exported
//! `.tck` model of the same trees (free environment that may end the trace),
//! with the state counts of both for the whole zone graph printed side by
//! side.
//!
//! The same for synthesis: the network with a world as its environment (the
//! model of `tbt export --world`), where `E<> success` must hold exactly when
//! `synthesize` finds a run: on random small worlds, and on the case-study
//! grid of Example 6.1 (a few thousand world states) from 100 % and 75 % and
//! with a deadline too short.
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

/// `tck-reach`'s verdict on `label` (breadth-first reachability with zone
/// inclusion: `-a reach` keeps every zone and does not finish on the
/// grid worlds).
fn reach(prog: &Path, file: &Path, label: &str) -> bool {
    let text = tck_reach(prog, file, &["-a", "covreach", "-s", "bfs", "-l", label]);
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

/// A world listed explicitly: the valuation of every state (in the order of
/// the tree's props) and its transitions, state 0 initial.
struct Listed {
    valuations: Vec<Vec<bool>>,
    transitions: Vec<(usize, usize, f64)>,
}

impl tbt_verify::World for Listed {
    type State = usize;
    fn initial(&self) -> usize {
        0
    }
    fn successors(&self, s: &usize, out: &mut Vec<(usize, f64)>) {
        out.extend(self.transitions.iter().filter(|t| t.0 == *s).map(|t| (t.1, t.2)));
    }
}

/// Random small worlds over `p`, `q` (a deterministic stream).
fn small_worlds(count: usize) -> Vec<Listed> {
    let mut x = 11u64;
    let mut below = |n: u64| {
        x = x.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
        (x >> 33) % n
    };
    (0..count)
        .map(|_| {
            let n = 2 + below(3) as usize;
            let valuations = (0..n).map(|_| vec![below(2) == 1, below(2) == 1]).collect();
            let mut transitions = vec![];
            for s in 0..n {
                for _ in 0..1 + below(2) {
                    transitions.push((s, below(n as u64) as usize, [1.0, 2.0][below(2) as usize]));
                }
            }
            Listed { valuations, transitions }
        })
        .collect()
}

/// `tck-reach` on the tree's network with a world as its environment (the
/// model of `tbt export --world`) against `synthesize`, for success and
/// failure: random trees on random small worlds.
#[test]
fn synthesis_answers_equal_tck_reach_on_the_world_model() {
    use tbt_verify::{Goal, SynthAnswer, SynthOptions, synthesize};
    let Some(prog) = tbt_testkit::external_tool(
        "TBT_TCK_REACH",
        "tck-reach",
        "tbt-verify synthesis_answers_equal_tck_reach_on_the_world_model",
    ) else {
        return;
    };
    let dir = std::env::temp_dir().join(format!("tbt-verify-tck-world-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let mut cases: Vec<(String, Tree, Listed)> = vec![];
    // Random small worlds; the case-study grid has its own test below.
    for ((name, tree), world) in trees().into_iter().zip(small_worlds(24)) {
        // The valuations are of `p`, `q`; the tree's props are some of them.
        let valuations = world
            .valuations
            .iter()
            .map(|v| tree.props().iter().map(|n| if n == "p" { v[0] } else { v[1] }).collect())
            .collect();
        cases.push((name, tree, Listed { valuations, transitions: world.transitions }));
    }
    for (name, tree, world) in cases {
        let mut nta = network_with(&tree, Some(1.0), Environment::None).unwrap();
        tbt_core::automata::add_world_environment(&mut nta, 0, &world.valuations, &world.transitions).unwrap();
        let path = dir.join(format!("{name}_world.tck"));
        std::fs::write(&path, tchecker::to_tck(&nta, "world").unwrap()).unwrap();
        let names = tree.props().to_vec();
        let props = names.iter().enumerate().fold(tbt_core::Props::new(), |p, (j, n)| {
            let v: Vec<bool> = world.valuations.iter().map(|v| v[j]).collect();
            p.with(n.clone(), move |s: &usize| v[*s])
        });
        for (goal, label) in [(Goal::Success, tchecker::SUCCESS_LABEL), (Goal::Failure, tchecker::FAILURE_LABEL)] {
            let options = SynthOptions { goal, ..SynthOptions::default() };
            let ours = synthesize(&tree, &props, &world, &options).unwrap();
            let theirs = reach(&prog, &path, label);
            eprintln!(
                "{name} {goal}: synthesize {} ({} states); tck-reach {theirs}",
                ours.answer, ours.explored.states
            );
            assert_eq!(ours.answer == SynthAnswer::Yes, theirs, "{name}: goal {goal} on {tree}");
        }
    }
}

#[path = "common/grid.rs"]
mod grid;

/// The reachable part of a grid world as the JSON world of INTERCHANGE.md
/// (signals `x`, `y`, `battery`; state 0 is the start), as a file given to
/// `tbt synth` and `tbt export --world` would hold it.
fn grid_json(world: &grid::Grid) -> String {
    use tbt_verify::World;
    let mut index = std::collections::HashMap::new();
    let mut states = vec![world.initial()];
    index.insert(states[0], 0usize);
    let mut transitions = vec![];
    let mut out = vec![];
    let mut k = 0;
    while k < states.len() {
        out.clear();
        world.successors(&states[k], &mut out);
        for &(next, d) in &out {
            let j = *index.entry(next).or_insert_with(|| {
                states.push(next);
                states.len() - 1
            });
            transitions.push(serde_json::json!([k, j, d]));
        }
        k += 1;
    }
    let states: Vec<_> = states.iter().map(|r| serde_json::json!([r.x, r.y, r.battery])).collect();
    serde_json::json!({"signals": ["x", "y", "battery"], "initial": 0, "states": states, "transitions": transitions})
        .to_string()
}

/// The case study of Example 6.1 (the grid of Fig. 6, the mission of
/// `examples/specs/mobile_robot.tbt`) asked of `tck-reach` on the exported
/// world model and of `synthesize` on the same JSON world with the spec's
/// props bound to its signals, as `tbt export --world` and `tbt synth` do:
/// from 100 % and 75 % with the spec's `T = 30`, and the falsification of
/// the example with `T = 9` (from 75 % no run succeeds, a proof on both
/// sides; from 100 % one does; the mission can fail).
#[test]
fn synthesis_answers_equal_tck_reach_on_the_case_study_grid() {
    use tbt_verify::{Goal, JsonWorld, SynthAnswer, SynthOptions, synthesize};
    let Some(prog) = tbt_testkit::external_tool(
        "TBT_TCK_REACH",
        "tck-reach",
        "tbt-verify synthesis_answers_equal_tck_reach_on_the_case_study_grid",
    ) else {
        return;
    };
    let dir = std::env::temp_dir().join(format!("tbt-verify-tck-grid-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = format!("{}/../examples/specs/mobile_robot.tbt", env!("CARGO_MANIFEST_DIR"));
    let text = std::fs::read_to_string(&path).unwrap();
    // (T, battery, goal, the answer of the example)
    let cases = [
        (30, 100, Goal::Success, true),
        (30, 100, Goal::Failure, true),
        (30, 75, Goal::Success, true),
        (30, 75, Goal::Failure, true),
        (9, 75, Goal::Success, false),
        (9, 100, Goal::Success, true),
        (9, 75, Goal::Failure, true),
    ];
    for (budget, battery, goal, expected) in cases {
        let spec =
            tbt_core::syntax::parse_text(&text.replace("const T = 30;", &format!("const T = {budget};"))).unwrap();
        let world = JsonWorld::parse(&grid_json(&grid::Grid::case_study(battery))).unwrap();
        let rows = spec.bind(world.signals()).unwrap();
        let tree = spec.tree();
        let valuations = world.valuations(&rows, tree.props()).unwrap();
        let mut nta = network_with(tree, Some(1.0), Environment::None).unwrap();
        tbt_core::automata::add_world_environment(&mut nta, world.initial_state(), &valuations, world.transitions())
            .unwrap();
        let file = dir.join(format!("grid_t{budget}_{battery}.tck"));
        std::fs::write(&file, tchecker::to_tck(&nta, "mission").unwrap()).unwrap();
        let props = world.props(&rows, tree.props()).unwrap();
        let ours = synthesize(tree, &props, &world, &SynthOptions { goal, ..SynthOptions::default() }).unwrap();
        let label = if goal == Goal::Success { tchecker::SUCCESS_LABEL } else { tchecker::FAILURE_LABEL };
        let start = std::time::Instant::now();
        let text = tck_reach(&prog, &file, &["-a", "covreach", "-s", "bfs", "-l", label]);
        let theirs = match field(&text, "REACHABLE") {
            Some("true") => true,
            Some("false") => false,
            _ => panic!("no verdict from tck-reach:\n{text}"),
        };
        eprintln!(
            "T = {budget}, {battery} %, {goal}: synthesize {} ({} states, {:.3} s); tck-reach {theirs} ({} states, {:.1} s)",
            ours.answer,
            ours.explored.states,
            ours.explored.seconds,
            field(&text, "STORED_STATES").unwrap_or("?"),
            start.elapsed().as_secs_f64()
        );
        assert_eq!(ours.answer == SynthAnswer::Yes, expected, "T = {budget}, {battery} %, {goal}");
        assert_eq!(theirs, expected, "tck-reach: T = {budget}, {battery} %, {goal}");
    }
    std::fs::remove_dir_all(&dir).ok();
}
