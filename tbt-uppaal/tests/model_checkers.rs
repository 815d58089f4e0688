//! The exported models, checked by the model checkers' own tools when they
//! are installed:
//!
//! * UPPAAL's parser library (UTAP): a program that loads and type-checks an
//!   UPPAAL XML model, exit status 0 when it is fine — UTAP's `syntaxcheck`,
//!   from `$TBT_UTAP_CHECK` or `syntaxcheck` on the `PATH`;
//! * TChecker: `tck-syntax` (from `$TBT_TCK_SYNTAX` or the `PATH`) checks
//!   every `.tck` file, and `tck-reach` (from `$TBT_TCK_REACH` or the
//!   `PATH`) decides whether the root's success and failure are reachable;
//! * Graphviz: `dot` (from `$TBT_DOT` or the `PATH`) reads every picture.
//!
//! A test whose tool is missing is skipped with a record (`tbt_testkit`):
//! a message, a line in `$TBT_SKIPPED`, and a failure under
//! `TBT_REQUIRE_TOOLS=1`.

mod common;

use std::path::{Path, PathBuf};
use std::process::Command;

use tbt_core::{Formula, Monitor, Node, Props, Ternary, Tree};
use tbt_uppaal::{Environment, dot, network, network_with, tchecker, uppaal};

/// The tool from the environment variable `var`, else `name` on the `PATH`;
/// where it is missing, `test` is skipped with a record.
fn tool(var: &str, name: &str, test: &str) -> Option<PathBuf> {
    tbt_testkit::external_tool(var, name, test)
}

fn scratch_dir() -> PathBuf {
    let d = std::env::temp_dir().join(format!("tbt-uppaal-tools-{}", std::process::id()));
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// Runs `prog args… file`; the exit status and the standard output.
fn run(prog: &Path, args: &[&str], file: &Path) -> (bool, String) {
    let out = Command::new(prog).args(args).arg(file).output().unwrap_or_else(|e| panic!("{}: {e}", prog.display()));
    let text = String::from_utf8_lossy(&out.stdout).into_owned();
    let err = String::from_utf8_lossy(&out.stderr).into_owned();
    (out.status.success(), format!("{text}{err}"))
}

/// Every tree of the tests, with a name.
fn trees() -> Vec<(String, Tree)> {
    let mut v = vec![("mission".to_string(), common::mobile_robot())];
    v.extend(common::node_kinds().into_iter().map(|(k, t)| (k.to_string(), t)));
    v
}

/// `eventually[0, 5] (p || !p)` succeeds at its first observation: it can
/// never fail; inverted, it can never succeed.
fn cannot_fail() -> Tree {
    let taut = Formula::prop("p").or(Formula::prop("p").not());
    Tree::new(Node::action(Formula::eventually(0.0, 5.0, taut).unwrap()).label("sure")).unwrap()
}

#[test]
fn utap_loads_and_type_checks_every_model() {
    let Some(check) = tool("TBT_UTAP_CHECK", "syntaxcheck", "utap_loads_and_type_checks_every_model") else {
        return;
    };
    let dir = scratch_dir();
    let mut all = trees();
    all.push(("cannot_fail".into(), cannot_fail()));
    for (name, tree) in all {
        for env in [Environment::Free, Environment::FreeWithFinish] {
            let path = dir.join(format!("{name}-{env:?}.xml"));
            std::fs::write(&path, uppaal::to_xml(&network_with(&tree, Some(1.0), env).unwrap()).unwrap()).unwrap();
            let (ok, out) = run(&check, &[], &path);
            assert!(ok, "{name} ({env:?}): UTAP refuses the model:\n{out}");
        }
    }
}

#[test]
fn tck_syntax_accepts_every_model() {
    let Some(syntax) = tool("TBT_TCK_SYNTAX", "tck-syntax", "tck_syntax_accepts_every_model") else {
        return;
    };
    let dir = scratch_dir();
    for (name, tree) in trees() {
        for env in [Environment::Free, Environment::FreeWithFinish] {
            let path = dir.join(format!("{name}-{env:?}.tck"));
            std::fs::write(&path, tchecker::to_tck(&network_with(&tree, Some(1.0), env).unwrap(), &name).unwrap())
                .unwrap();
            let (ok, out) = run(&syntax, &["-c"], &path);
            assert!(ok && out.contains("Syntax OK"), "{name} ({env:?}): tck-syntax refuses the model:\n{out}");
        }
    }
}

/// Whether `tck-reach` reaches a location labelled `label`.
fn reachable(reach: &Path, file: &Path, label: &str) -> bool {
    let (ok, out) = run(reach, &["-a", "reach", "-l", label], file);
    assert!(ok, "tck-reach failed on {}:\n{out}", file.display());
    match out.lines().find_map(|l| l.strip_prefix("REACHABLE ")) {
        Some("true") => true,
        Some("false") => false,
        _ => panic!("no verdict from tck-reach:\n{out}"),
    }
}

#[test]
fn tck_reach_finds_the_verdicts_a_free_environment_allows() {
    let Some(reach) = tool("TBT_TCK_REACH", "tck-reach", "tck_reach_finds_the_verdicts_a_free_environment_allows")
    else {
        return;
    };
    let dir = scratch_dir();
    let write = |name: &str, tree: &Tree| {
        let path = dir.join(format!("{name}-reach.tck"));
        std::fs::write(&path, tchecker::to_tck(&network(tree, Some(1.0)).unwrap(), "spec").unwrap()).unwrap();
        path
    };
    // With any valuation at any time, every one of these trees can succeed and
    // can fail.
    for (name, tree) in trees() {
        let path = write(&name, &tree);
        assert!(reachable(&reach, &path, tchecker::SUCCESS_LABEL), "{name} cannot succeed");
        assert!(reachable(&reach, &path, tchecker::FAILURE_LABEL), "{name} cannot fail");
    }
    let sure = write("cannot_fail", &cannot_fail());
    assert!(reachable(&reach, &sure, tchecker::SUCCESS_LABEL));
    assert!(!reachable(&reach, &sure, tchecker::FAILURE_LABEL), "a tautology failed");
    let never = write("cannot_succeed", &Tree::new(Node::invert(cannot_fail().root())).unwrap());
    assert!(!reachable(&reach, &never, tchecker::SUCCESS_LABEL), "an inverted tautology succeeded");
    assert!(reachable(&reach, &never, tchecker::FAILURE_LABEL));
    // A timeout shorter than the earliest possible success can never succeed.
    let late = Tree::new(Node::timeout(2.0, Node::action(common::ev(3.0, 10.0, "p")))).unwrap();
    let late = write("too_late", &late);
    assert!(!reachable(&reach, &late, tchecker::SUCCESS_LABEL), "succeeded after its timeout");
    assert!(reachable(&reach, &late, tchecker::FAILURE_LABEL));
}

/// The value of `key="…"` in a line of a DOT certificate.
fn dot_attr<'a>(line: &'a str, key: &str) -> Option<&'a str> {
    let start = line.find(&format!(" {key}=\"")).or_else(|| line.find(&format!("[{key}=\"")))? + key.len() + 3;
    line[start..].split('"').next()
}

/// A rational `n` or `n/d` of a certificate.
fn rational(s: &str) -> f64 {
    match s.split_once('/') {
        Some((n, d)) => n.parse::<f64>().unwrap() / d.parse::<f64>().unwrap(),
        None => s.parse().unwrap(),
    }
}

/// The observations (time, valuation in the order of `tree.props()`) of the
/// concrete run `tck-reach` finds to a location labelled `label`: the run is
/// followed from its initial state, and each transition of the environment's
/// `obs_send` is an observation, at the sum of the delays so far, of the
/// valuation in its source state.
fn witness(reach: &Path, file: &Path, label: &str, tree: &Tree) -> (Vec<(f64, Vec<bool>)>, bool) {
    let (ok, out) = run(reach, &["-a", "reach", "-l", label, "-C", "concrete"], file);
    assert!(ok && out.contains("REACHABLE true"), "{out}");
    let mut values = std::collections::HashMap::new();
    let mut next = std::collections::HashMap::new();
    let mut initial = None;
    for line in out.lines().map(str::trim) {
        let Some((id, _)) = line.split_once(" [") else { continue };
        if let Some((src, dst)) = id.split_once(" -> ") {
            let sync = dot_attr(line, "sync").unwrap_or("");
            let event = if sync.contains("@obs_send") {
                Some(true)
            } else if sync.contains("@close_send") {
                Some(false)
            } else {
                None
            };
            let delay = rational(dot_attr(line, "delay").expect("a delay"));
            assert!(next.insert(src.to_string(), (dst.to_string(), delay, event)).is_none(), "not a path");
        } else {
            values.insert(id.to_string(), dot_attr(line, "intval").unwrap_or("").to_string());
            if dot_attr(line, "initial") == Some("true") {
                initial = Some(id.to_string());
            }
        }
    }
    let mut obs = Vec::new();
    let mut closed = false;
    let mut now = 0.0;
    let mut at = initial.expect("an initial state");
    while let Some((dst, delay, event)) = next.remove(&at) {
        now += delay;
        match event {
            Some(true) => {
                assert!(!closed, "an observation after the end of the trace");
                let vals = &values[&at];
                let valuation = tree.props().iter().map(|p| vals.split(',').any(|kv| kv == format!("{p}=1"))).collect();
                obs.push((now, valuation));
            }
            Some(false) => closed = true,
            None => {}
        }
        at = dst;
    }
    assert!(next.is_empty(), "the certificate is not one path");
    (obs, closed)
}

/// Checks that the runs `tck-reach` finds to the root's success and failure
/// are runs on which the monitor gives that verdict at that observation; the
/// number of runs that end the trace.
fn confirm_witnesses(reach: &Path, env: Environment, suffix: &str) -> usize {
    let dir = scratch_dir();
    let mut ended = 0;
    let mut all = trees();
    all.push(("late".into(), Tree::new(Node::timeout(4.0, Node::action(common::ev(3.0, 10.0, "p")))).unwrap()));
    all.push(("hold".into(), Tree::new(Node::action(Formula::always(0.0, 3.0, Formula::prop("p")).unwrap())).unwrap()));
    for (name, tree) in all {
        let path = dir.join(format!("{name}-{suffix}.tck"));
        std::fs::write(&path, tchecker::to_tck(&network_with(&tree, Some(1.0), env).unwrap(), "spec").unwrap())
            .unwrap();
        for (label, expected) in
            [(tchecker::SUCCESS_LABEL, Ternary::Success), (tchecker::FAILURE_LABEL, Ternary::Failure)]
        {
            let (run, closed) = witness(reach, &path, label, &tree);
            assert!(!run.is_empty(), "{name}: a verdict needs an observation");
            let mut m = Monitor::new(tree.clone(), Props::indexed(tree.props())).unwrap();
            let mut verdict = None;
            for (t, v) in &run {
                verdict = Some(m.step(*t, v.as_slice()).unwrap());
            }
            if closed {
                verdict = Some(m.finish());
                ended += 1;
            }
            let verdict = verdict.unwrap();
            assert_eq!(
                verdict.value, expected,
                "{name}: the monitor disagrees with the run to {label}: {run:?}, closed: {closed}"
            );
            assert_eq!(verdict.at, Some(run.len() - 1), "{name}: decided at another observation: {run:?}");
        }
    }
    ended
}

/// A small deterministic generator (64-bit LCG) of trees over `p`, `q`, `r`.
struct Gen(u64);

impl Gen {
    fn below(&mut self, n: u64) -> u64 {
        self.0 = self.0.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
        (self.0 >> 33) % n
    }

    fn prop(&mut self) -> Formula {
        let p = Formula::prop(["p", "q", "r"][self.below(3) as usize]);
        if self.below(3) == 0 { p.not() } else { p }
    }

    fn leaf(&mut self) -> Node {
        let a = self.below(3) as f64;
        let b = a + 1.0 + self.below(4) as f64;
        match self.below(5) {
            0 => Node::condition(self.prop()),
            1 => Node::action(Formula::eventually(a, b, self.prop()).unwrap()),
            2 => Node::action(Formula::always(a, b, self.prop()).unwrap()),
            3 => Node::action(Formula::until(self.prop(), a, b, self.prop()).unwrap()),
            _ => Node::action(Formula::eventually(a, b, self.prop()).unwrap().or(self.prop())),
        }
    }

    fn node(&mut self, depth: u32) -> Node {
        if depth == 0 || self.below(3) == 0 {
            return self.leaf();
        }
        let kids = |g: &mut Gen, n: u64| (0..n).map(|_| g.node(depth - 1)).collect::<Vec<_>>();
        match self.below(8) {
            0 => Node::sequence(kids(self, 2)),
            1 => Node::selector(kids(self, 2)),
            2 => {
                // 1 <= M <= N and 1 <= K <= N - M + 1.
                let c = kids(self, 2);
                let m = 1 + self.below(2);
                Node::parallel(m as usize, 1 + self.below(3 - m) as usize, c)
            }
            3 => Node::invert(self.node(depth - 1)),
            4 => Node::timeout(1.0 + self.below(4) as f64, self.node(depth - 1)),
            5 => Node::retry(2, self.node(depth - 1)),
            6 => Node::repeat(2, self.node(depth - 1)),
            _ => Node::sequence(kids(self, 3)),
        }
    }
}

#[test]
fn random_trees_pass_every_tool() {
    let test = "random_trees_pass_every_tool";
    let utap = tool("TBT_UTAP_CHECK", "syntaxcheck", test);
    let syntax = tool("TBT_TCK_SYNTAX", "tck-syntax", test);
    let reach = tool("TBT_TCK_REACH", "tck-reach", test);
    if utap.is_none() && syntax.is_none() && reach.is_none() {
        return;
    }
    let dir = scratch_dir();
    let mut g = Gen(20240611);
    for i in 0..60 {
        let tree = Tree::new(g.node(3)).unwrap();
        let env = if i % 2 == 0 { Environment::Free } else { Environment::FreeWithFinish };
        let nta = network_with(&tree, Some(1.0), env).unwrap_or_else(|e| panic!("random tree {i}: {e}\n{tree}"));
        if let Some(check) = &utap {
            let path = dir.join(format!("random{i}.xml"));
            std::fs::write(&path, uppaal::to_xml(&nta).unwrap()).unwrap();
            let (ok, out) = run(check, &[], &path);
            assert!(ok, "random tree {i}: UTAP refuses the model:\n{out}\n{tree}");
        }
        let path = dir.join(format!("random{i}.tck"));
        std::fs::write(&path, tchecker::to_tck(&nta, "spec").unwrap()).unwrap();
        if let Some(syntax) = &syntax {
            let (ok, out) = run(syntax, &["-c"], &path);
            assert!(ok && out.contains("Syntax OK"), "random tree {i}: tck-syntax refuses the model:\n{out}\n{tree}");
        }
        if let Some(reach) = &reach {
            for (label, expected) in
                [(tchecker::SUCCESS_LABEL, Ternary::Success), (tchecker::FAILURE_LABEL, Ternary::Failure)]
            {
                if !reachable(reach, &path, label) {
                    continue;
                }
                let (run, closed) = witness(reach, &path, label, &tree);
                let mut m = Monitor::new(tree.clone(), Props::indexed(tree.props())).unwrap();
                let mut verdict = None;
                for (t, v) in &run {
                    verdict = Some(m.step(*t, v.as_slice()).unwrap());
                }
                if closed {
                    verdict = Some(m.finish());
                }
                let verdict = verdict.expect("a verdict needs an observation");
                assert_eq!(
                    (verdict.value, verdict.at),
                    (expected, Some(run.len() - 1)),
                    "random tree {i} ({env:?}): the monitor disagrees with the run to {label}: {run:?}, closed: {closed}\n{tree}"
                );
            }
        }
    }
}

#[test]
fn tck_reach_witnesses_are_confirmed_by_the_monitor() {
    let Some(reach) = tool("TBT_TCK_REACH", "tck-reach", "tck_reach_witnesses_are_confirmed_by_the_monitor") else {
        return;
    };
    assert_eq!(confirm_witnesses(&reach, Environment::Free, "free"), 0);
    // Some of the runs to a verdict end the trace (and the monitor's
    // `finish()` agrees with them).
    assert!(confirm_witnesses(&reach, Environment::FreeWithFinish, "finish") > 0);
}

#[test]
fn graphviz_reads_every_picture() {
    let Some(dot_prog) = tool("TBT_DOT", "dot", "graphviz_reads_every_picture") else {
        return;
    };
    let dir = scratch_dir();
    let mut all = trees();
    all.push(("pick_and_place".into(), common::pick_and_place()));
    for (name, tree) in all {
        let mut pictures = vec![("tree", dot::tree_to_dot(&tree))];
        if let Ok(nta) = network(&tree, Some(1.0)) {
            pictures.push(("network", dot::nta_to_dot(&nta).unwrap()));
            pictures.push(("root", dot::template_to_dot(&nta, nta.interface.root).unwrap()));
        }
        for (what, text) in pictures {
            let path = dir.join(format!("{name}-{what}.dot"));
            std::fs::write(&path, text).unwrap();
            let (ok, out) = run(&dot_prog, &["-Tsvg", "-o", "/dev/null"], &path);
            assert!(ok, "{name} {what}: dot refuses the picture:\n{out}");
        }
    }
}
