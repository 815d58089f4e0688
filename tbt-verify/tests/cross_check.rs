//! The zone checker against an independent oracle: an exhaustive search with
//! the monitor (SEMANTICS.md 3–4) over every trace of a finite family.
//!
//! # Why the family is enough (the equality test)
//!
//! Take a tree whose action leaves each have one temporal operator applied to
//! propositions (`eventually`, `always`, `until`) or are conditions, with no
//! Retry or Repeat, and let `A` be its action leaves plus its Timeouts and `M`
//! its largest bound (integers). For any trace, and any set of node decisions
//! on it:
//!
//! 1. **Fewer observations.** Delete every observation at which no node
//!    starts or decides, except the first and the last. No decision changes:
//!    at such a position every running leaf stays `R`, which for these leaves
//!    means the observation is outside its window or agrees with the operator
//!    (`p` false for `eventually`, true for `always`, `p && !q` for `until`),
//!    and such a position changes no later value; Timeouts fire only at a
//!    position they decide. Every node decides at most once (no Retry or
//!    Repeat), and a decision of a composite node happens where a leaf or a
//!    Timeout decides or where a node starts (a hand-over), so at most
//!    `L = 2 + A` observations remain.
//! 2. **Short gaps.** Every comparison the monitor makes is a difference of two
//!    time stamps against a bound `<= M`. Shortening a gap longer than `M + 1`
//!    by a whole number of units, down to `(M, M + 1]`, keeps every difference
//!    that spans it above `M` and leaves the others alone.
//! 3. **A grid.** A comparison `t_l - t_i ≺ c` with `c` an integer depends only
//!    on the integer parts of `t_l`, `t_i` and on the order (and equality) of
//!    their fractional parts. Replacing the `r <= L` distinct fractional parts
//!    (0 among them, as the first time stamp is 0 by time invariance) by
//!    `0, 1/(L+1), …` in the same order changes no comparison.
//!
//! So every node decision reachable at all is reachable by a trace of at most
//! `L` observations, the first at 0, gaps at most `M + 1`, time stamps
//! multiples of `1/(L+1)`, which the search below enumerates completely (with
//! the tree's bounds multiplied by `L + 1`, so the grid is the integers and
//! time stamps are exact). On these trees the checker's answers must equal
//! the search's, for the root (with `during_finish`) and for every node.
//!
//! On any tree of the fragment (nested leaves, Boolean combinations, Retry
//! and Repeat), a coarser search must still find nothing the checker denies.

mod common;

use common::{Shape, any_tree, confirm_report, simple_tree};
use proptest::prelude::*;
use tbt_core::interchange::parse_trace;
use tbt_core::replay::{Engine, replay};
use tbt_core::{NodeStatus, Ternary};
use tbt_verify::search::{SearchBounds, search};
use tbt_verify::{Answer, Deadlock, Extrapolation, NodeQuestion, Options, check};

fn cases(default: u32) -> u32 {
    std::env::var("PROPTEST_CASES").ok().and_then(|s| s.parse().ok()).unwrap_or(default)
}

fn yes(v: Answer) -> bool {
    v == Answer::Yes
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(cases(24)))]

    /// On the class of the module docs, the checker and the complete search
    /// agree on every answer.
    #[test]
    fn equals_the_exhaustive_search(shape in simple_tree()) {
        let l = 2 + shape.timed_decisions();
        let scale = (l + 1) as f64;
        let tree = shape.tree(scale);
        let gap = f64::from(shape.max_constant() + 1) * scale;
        let bounds = SearchBounds {
            grid: 1.0,
            horizon: Some(gap * (l - 1) as f64),
            max_gap: Some(gap),
            max_observations: l,
            max_steps: u64::MAX,
        };
        let out = search(&tree, 1.0, &bounds);
        prop_assert!(out.complete);
        let report = check(&tree, &Options { deadlock: true, ..Options::default() }).unwrap();
        confirm_report(&tree, &report);
        prop_assert_eq!(yes(report.succeed.answer), out.succeed.is_some(), "succeed on {}", tree);
        prop_assert_eq!(yes(report.fail.answer), out.fail.is_some(), "fail on {}", tree);
        if let Some(f) = &out.succeed {
            prop_assert_eq!(report.succeed.during_finish, f.during_finish, "succeed in finish() on {}", tree);
        }
        if let Some(f) = &out.fail {
            prop_assert_eq!(report.fail.during_finish, f.during_finish, "fail in finish() on {}", tree);
        }
        for (n, seen) in report.nodes.iter().zip(&out.nodes) {
            prop_assert_eq!([n.can_start, n.can_succeed, n.can_fail], seen.map(Some), "node {} of {}", n.node, tree);
        }
        prop_assert_eq!(&report.deadlock, &Deadlock::Free);
    }

    /// `Extra_LU` is as exact as the classic max-constant abstraction: on any
    /// tree of the fragment (bounds scaled so that lower and upper constants
    /// differ), both give the same answer to every question.
    #[test]
    fn lu_and_max_bounds_extrapolations_answer_the_same(shape in any_tree(), scale in 1u32..=3) {
        let tree = shape.tree(f64::from(scale));
        let options = |extrapolation| Options { deadlock: true, extrapolation, ..Options::default() };
        let lu = check(&tree, &options(Extrapolation::LowerUpper)).unwrap();
        let max = check(&tree, &options(Extrapolation::MaxBounds)).unwrap();
        confirm_report(&tree, &lu);
        confirm_report(&tree, &max);
        for (a, b, q) in [(&lu.succeed, &max.succeed, "succeed"), (&lu.fail, &max.fail, "fail")] {
            prop_assert_eq!((a.answer, a.during_finish), (b.answer, b.during_finish), "{} on {}", q, tree);
        }
        prop_assert_eq!(&lu.nodes, &max.nodes, "nodes of {}", tree);
        prop_assert_eq!(&lu.deadlock, &Deadlock::Free, "deadlock in {}", tree);
        prop_assert_eq!(&max.deadlock, &Deadlock::Free, "deadlock in {}", tree);
    }

    /// With node witnesses asked for, every node question answered "yes" has
    /// one, and the monitor (replaying its JSON trace) shows the node doing
    /// it at the witness's last observation, or in `finish()`.
    #[test]
    fn node_witnesses_are_confirmed_by_the_monitor(shape in any_tree()) {
        let tree = shape.tree(1.0);
        let report = check(&tree, &Options { node_witnesses: true, ..Options::default() }).unwrap();
        let yes: Vec<(usize, NodeQuestion)> = report
            .nodes
            .iter()
            .flat_map(|n| {
                [n.can_start, n.can_succeed, n.can_fail]
                    .into_iter()
                    .zip(NodeQuestion::ALL)
                    .filter(|(a, _)| *a == Some(true))
                    .map(move |(_, q)| (n.node, q))
            })
            .collect();
        let have: Vec<(usize, NodeQuestion)> = report.node_witnesses.iter().map(|w| (w.node, w.question)).collect();
        // Below a Retry or Repeat a witness may be left out (a decision
        // erased by a restart at the same observation cannot be confirmed);
        // everywhere else every "yes" has one.
        let looped = |n: usize| {
            let mut at = tree.node(tbt_core::NodeId(n as u32)).parent();
            let mut found = false;
            while let Some(p) = at {
                found |= matches!(tree.node(p).kind(), tbt_core::NodeKind::Retry(_) | tbt_core::NodeKind::Repeat(_));
                at = tree.node(p).parent();
            }
            found
        };
        prop_assert!(have.iter().all(|h| yes.contains(h)), "on {}", tree);
        let missing: Vec<_> = yes.iter().filter(|y| !have.contains(y)).collect();
        prop_assert!(missing.iter().all(|(n, _)| looped(*n)), "no witness for {:?} on {}", missing, tree);
        for w in &report.node_witnesses {
            let json = serde_json::to_string(&w.witness).unwrap();
            let trace = parse_trace(&json).unwrap();
            prop_assert_eq!(w.at, trace.len() - 1);
            let run = replay(Engine::Monitor, &tree, &trace).unwrap();
            let statuses = if w.during_finish { run.finish_statuses() } else { run.statuses() }.unwrap();
            let status = statuses[w.node];
            let done = matches!(status, NodeStatus::Running { since } if since == w.at)
                || matches!(status, NodeStatus::Done { start, .. } | NodeStatus::Halted { start, .. } if start == w.at);
            let ok = match w.question {
                NodeQuestion::Start => done,
                NodeQuestion::Succeed => matches!(status, NodeStatus::Done { value: Ternary::Success, at, .. } if at == w.at),
                NodeQuestion::Fail => matches!(status, NodeStatus::Done { value: Ternary::Failure, at, .. } if at == w.at),
            };
            prop_assert!(ok, "node {} does not {} at #{} on {} of {}: {:?}", w.node, w.question.verb(), w.at, json, tree, status);
        }
    }

    /// On any tree of the fragment, whatever a bounded search reaches the
    /// checker calls reachable (so every "no" is confirmed by the search).
    #[test]
    fn reaches_whatever_the_search_reaches(shape in any_tree()) {
        let tree: tbt_core::Tree = Shape::tree(&shape, 1.0);
        let bounds = SearchBounds {
            grid: 0.5,
            horizon: None,
            max_gap: Some(f64::from(shape.max_constant() + 1)),
            max_observations: 4,
            max_steps: 300_000,
        };
        let out = search(&tree, 1.0, &bounds);
        let report = check(&tree, &Options::default()).unwrap();
        confirm_report(&tree, &report);
        prop_assert!(out.succeed.is_none() || yes(report.succeed.answer), "the search succeeds on {}", tree);
        prop_assert!(out.fail.is_none() || yes(report.fail.answer), "the search fails on {}", tree);
        if let (Some(f), Answer::Yes) = (&out.succeed, report.succeed.answer) {
            prop_assert!(f.during_finish || !report.succeed.during_finish, "a prefix success missed on {}", tree);
        }
        if let (Some(f), Answer::Yes) = (&out.fail, report.fail.answer) {
            prop_assert!(f.during_finish || !report.fail.during_finish, "a prefix failure missed on {}", tree);
        }
        for (n, seen) in report.nodes.iter().zip(&out.nodes) {
            for (claim, seen) in [n.can_start, n.can_succeed, n.can_fail].into_iter().zip(seen) {
                prop_assert!(!seen || claim == Some(true), "node {} of {}", n.node, tree);
            }
        }
    }
}
