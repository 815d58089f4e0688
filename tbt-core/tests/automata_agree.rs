//! The automata network, simulated over random traces, agrees with the monitor
//! on the root verdict and its decision position after every prefix
//! (SEMANTICS.md 5), on the verdict after `finish()` at every prefix
//! (SEMANTICS.md 4.2), and on every node's status after every prefix and after
//! `finish()`, for random trees whose leaves are in the supported fragment
//! (nested `eventually always` and `always eventually` included), over traces
//! whose time stamps hit window edges exactly as well as irregular ones, and
//! for trees with decimal bounds (tenths, hundredths) over decimal time
//! stamps (0.1 s sampling by repeated addition, random decimals), which no
//! common time unit of the model's integers fits. `automata::build`, which
//! records no edge events, builds the network `build_with_events` builds.

use proptest::prelude::*;
use tbt_core::automata::Simulator;
use tbt_core::{Formula, Monitor, Node, Props, Tree};

mod simulation;
use simulation::{simulate, simulate_run};

const PROPS: [&str; 3] = ["a", "b", "c"];

fn propositional() -> impl Strategy<Value = Formula> {
    let atom = prop_oneof![
        6 => (0..PROPS.len()).prop_map(|i| Formula::prop(PROPS[i])),
        1 => Just(Formula::True),
        1 => Just(Formula::False),
    ];
    atom.prop_recursive(2, 6, 2, |inner| {
        prop_oneof![
            inner.clone().prop_map(Formula::not),
            (inner.clone(), inner.clone()).prop_map(|(a, b)| a.and(b)),
            (inner.clone(), inner.clone()).prop_map(|(a, b)| a.or(b)),
            (inner.clone(), inner).prop_map(|(a, b)| a.implies(b)),
        ]
    })
}

/// Interval bounds in halves, so that window edges are hit exactly by the
/// trace's time stamps as well as missed.
fn interval() -> impl Strategy<Value = (f64, f64)> {
    (0u32..5, 1u32..7).prop_map(|(a, w)| (a as f64 / 2.0, (a + w) as f64 / 2.0))
}

/// The inner bound `d` of a nested operator, in halves.
fn hold_bound() -> impl Strategy<Value = f64> {
    (1u32..6).prop_map(|d| d as f64 / 2.0)
}

/// `eventually[a,b] always[0,d] p` and its dual `always[a,b] eventually[0,d] p`.
fn nested() -> impl Strategy<Value = Formula> {
    prop_oneof![
        (interval(), hold_bound(), propositional())
            .prop_map(|((a, b), d, p)| { Formula::eventually(a, b, Formula::always(0.0, d, p).unwrap()).unwrap() }),
        (interval(), hold_bound(), propositional())
            .prop_map(|((a, b), d, p)| { Formula::always(a, b, Formula::eventually(0.0, d, p).unwrap()).unwrap() }),
    ]
}

fn temporal() -> impl Strategy<Value = Formula> {
    prop_oneof![
        2 => (interval(), propositional()).prop_map(|((a, b), p)| Formula::eventually(a, b, p).unwrap()),
        2 => (interval(), propositional()).prop_map(|((a, b), p)| Formula::always(a, b, p).unwrap()),
        2 => (interval(), propositional(), propositional())
            .prop_map(|((a, b), p, q)| Formula::until(p, a, b, q).unwrap()),
        3 => nested(),
    ]
}

fn leaf_formula() -> impl Strategy<Value = Formula> {
    let base = prop_oneof![3 => temporal(), 1 => propositional()];
    base.prop_recursive(2, 4, 2, |inner| {
        prop_oneof![
            inner.clone().prop_map(Formula::not),
            (inner.clone(), inner.clone()).prop_map(|(a, b)| a.and(b)),
            (inner.clone(), inner.clone()).prop_map(|(a, b)| a.or(b)),
            (inner.clone(), inner).prop_map(|(a, b)| a.implies(b)),
        ]
    })
}

fn tree() -> impl Strategy<Value = Node> {
    let leaf = prop_oneof![3 => leaf_formula().prop_map(Node::action), 1 => propositional().prop_map(Node::condition)];
    leaf.prop_recursive(4, 16, 4, |inner| {
        prop_oneof![
            prop::collection::vec(inner.clone(), 1..4).prop_map(Node::sequence),
            prop::collection::vec(inner.clone(), 1..4).prop_map(Node::selector),
            (prop::collection::vec(inner.clone(), 1..4), 0usize..4, 0usize..4).prop_map(|(cs, m, k)| {
                let n = cs.len();
                let m = 1 + m % n;
                let k = 1 + k % (n - m + 1);
                Node::parallel(m, k, cs)
            }),
            inner.clone().prop_map(Node::invert),
            (1u32..8, inner.clone()).prop_map(|(b, c)| Node::timeout(b as f64 / 2.0, c)),
            (1u64..4, inner.clone()).prop_map(|(n, c)| Node::retry(n, c)),
            (1u64..4, inner).prop_map(|(n, c)| Node::repeat(n, c)),
        ]
    })
}

/// A gap between two time stamps: mostly quarters (so that many time
/// differences equal window bounds exactly), sometimes irregular (sevenths, not
/// exact in binary, and arbitrary doubles).
fn gap() -> impl Strategy<Value = f64> {
    prop_oneof![
        6 => (1u32..7).prop_map(|q| q as f64 / 4.0),
        1 => (1u32..14).prop_map(|s| s as f64 / 7.0),
        1 => 0.001f64..1.75,
    ]
}

/// A trace of up to 14 observations: a start time and positive gaps.
fn trace() -> impl Strategy<Value = (Vec<f64>, Vec<Vec<bool>>)> {
    (-4i32..4, prop::collection::vec((gap(), prop::collection::vec(any::<bool>(), 3)), 0..14)).prop_map(
        |(start, obs)| {
            let mut t = start as f64 / 4.0;
            let mut times = Vec::new();
            let mut vals = Vec::new();
            for (gap, v) in obs {
                times.push(t);
                vals.push(v);
                t += gap;
            }
            (times, vals)
        },
    )
}

/// A trace of up to 40 observations, closer together and with propositions
/// mostly true: several runs of a nested operator's operand fit in one window.
fn long_trace() -> impl Strategy<Value = (Vec<f64>, Vec<Vec<bool>>)> {
    (-4i32..4, prop::collection::vec((gap(), prop::collection::vec(prop::bool::weighted(0.7), 3)), 0..40)).prop_map(
        |(start, obs)| {
            let mut t = start as f64 / 4.0;
            let (mut times, mut vals) = (Vec::new(), Vec::new());
            for (gap, v) in obs {
                times.push(t);
                vals.push(v);
                t += gap / 2.0;
            }
            (times, vals)
        },
    )
}

/// A decimal: tenths mostly, sometimes hundredths (as a parser reads them:
/// the nearest double).
fn decimal(max_tenths: u32) -> impl Strategy<Value = f64> {
    prop_oneof![
        3 => (0..=max_tenths).prop_map(|t| t as f64 / 10.0),
        1 => (0..=10 * max_tenths).prop_map(|h| h as f64 / 100.0),
    ]
}

fn decimal_interval() -> impl Strategy<Value = (f64, f64)> {
    (decimal(6), decimal(6)).prop_filter_map("a nonempty interval", |(a, w)| (w > 0.0).then_some((a, a + w)))
}

fn decimal_temporal() -> impl Strategy<Value = Formula> {
    let d = || decimal(5).prop_filter("positive", |d| *d > 0.0);
    prop_oneof![
        2 => (decimal_interval(), propositional()).prop_map(|((a, b), p)| Formula::eventually(a, b, p).unwrap()),
        2 => (decimal_interval(), propositional()).prop_map(|((a, b), p)| Formula::always(a, b, p).unwrap()),
        1 => (decimal_interval(), propositional(), propositional())
            .prop_map(|((a, b), p, q)| Formula::until(p, a, b, q).unwrap()),
        1 => (decimal_interval(), d(), propositional())
            .prop_map(|((a, b), d, p)| Formula::eventually(a, b, Formula::always(0.0, d, p).unwrap()).unwrap()),
        1 => (decimal_interval(), d(), propositional())
            .prop_map(|((a, b), d, p)| Formula::always(a, b, Formula::eventually(0.0, d, p).unwrap()).unwrap()),
    ]
}

fn decimal_tree() -> impl Strategy<Value = Node> {
    let leaf = prop_oneof![
        3 => decimal_temporal().prop_map(Node::action),
        1 => (decimal_temporal(), decimal_temporal()).prop_map(|(a, b)| Node::action(a.and(b))),
        1 => propositional().prop_map(Node::condition),
    ];
    leaf.prop_recursive(3, 10, 3, |inner| {
        prop_oneof![
            prop::collection::vec(inner.clone(), 1..4).prop_map(Node::sequence),
            prop::collection::vec(inner.clone(), 1..4).prop_map(Node::selector),
            prop::collection::vec(inner.clone(), 2..4).prop_map(|cs| Node::parallel(cs.len() - 1, 2, cs)),
            inner.clone().prop_map(Node::invert),
            (decimal(8), inner.clone()).prop_map(|(b, c)| Node::timeout(b.max(0.1), c)),
            (1u64..3, inner).prop_map(|(n, c)| Node::retry(n, c)),
        ]
    })
}

/// Up to 24 observations, from a decimal start: mostly 0.1 s apart (by
/// repeated addition, so `0.1 + 0.1 + 0.1 > 0.3`), sometimes a random decimal
/// or an arbitrary gap.
fn decimal_trace() -> impl Strategy<Value = (Vec<f64>, Vec<Vec<bool>>)> {
    let gap = prop_oneof![6 => Just(0.1), 2 => (1u32..40).prop_map(|h| h as f64 / 100.0), 1 => 0.001f64..0.5];
    (-5i32..5, prop::collection::vec((gap, prop::collection::vec(any::<bool>(), 3)), 0..24)).prop_map(|(start, obs)| {
        let mut t = start as f64 / 10.0;
        let (mut times, mut vals) = (Vec::new(), Vec::new());
        for (gap, v) in obs {
            times.push(t);
            vals.push(v);
            t += gap;
        }
        (times, vals)
    })
}

/// Ends copies of both runs and compares the verdicts and statuses.
fn check_finish(sim: &Simulator, m: &Monitor<[bool]>, what: &dyn Fn() -> String) -> Result<(), TestCaseError> {
    let (mut sim, mut m) = (sim.clone(), m.clone());
    let got = sim.finish().map_err(|e| TestCaseError::fail(format!("{e}\n{}", what())))?;
    let expected = m.finish();
    prop_assert_eq!(got, expected, "finish after {}", what());
    prop_assert!(expected.is_decided() || m.is_empty());
    prop_assert_eq!(sim.statuses().unwrap(), m.statuses(), "statuses after finish after {}", what());
    Ok(())
}

fn check(tree: &Tree, times: &[f64], vals: &[Vec<bool>]) -> Result<(), TestCaseError> {
    let mut sim = Simulator::for_tree(tree).map_err(|e| TestCaseError::fail(format!("{e}\n{tree}")))?;
    let mut m = Monitor::new(tree.clone(), Props::indexed(tree.props())).unwrap();
    check_finish(&sim, &m, &|| format!("the empty prefix of\n{tree}"))?;
    for (k, (&t, v)) in times.iter().zip(vals).enumerate() {
        let what = || format!("prefix {k} of\n{tree}times {times:?}\nvaluations {vals:?}");
        let expected = m.step(t, &v[..]).unwrap();
        let got = sim.step(t, v).map_err(|e| TestCaseError::fail(format!("{e}\n{}", what())))?;
        prop_assert_eq!(got, expected, "{}", what());
        prop_assert_eq!(sim.statuses().unwrap(), m.statuses(), "statuses after {}", what());
        check_finish(&sim, &m, &what)?;
    }
    // The whole-trace entry point reports the same.
    let run = simulate_run(tree, times, vals).map_err(|e| TestCaseError::fail(format!("{e}\n{tree}")))?;
    prop_assert_eq!(&run.verdicts, &simulate(tree, times, vals).unwrap());
    prop_assert_eq!(run.verdicts.last().copied().unwrap_or(tbt_core::Verdict::RUNNING), m.verdict());
    prop_assert_eq!(&run.statuses, &m.statuses());
    prop_assert_eq!(run.finish, m.finish());
    prop_assert_eq!(&run.finish_statuses, &m.statuses());
    Ok(())
}

/// The valuation of the tree's own propositions, from a valuation of a, b, c.
fn project(tree: &Tree, v: &[bool]) -> Vec<bool> {
    tree.props().iter().map(|p| v[PROPS.iter().position(|q| q == p).unwrap()]).collect()
}

/// The number of cases: `PROPTEST_CASES` if set, else 2000.
fn cases() -> u32 {
    std::env::var("PROPTEST_CASES").ok().and_then(|s| s.parse().ok()).unwrap_or(2000)
}

proptest! {
    // 2000 cases unless `PROPTEST_CASES` asks for another number.
    #![proptest_config(ProptestConfig { cases: cases(), ..ProptestConfig::default() })]

    #[test]
    fn simulation_agrees_with_monitor(node in tree(), (times, vals) in trace()) {
        let tree = Tree::new(node).unwrap();
        let vals: Vec<Vec<bool>> = vals.iter().map(|v| project(&tree, v)).collect();
        check(&tree, &times, &vals)?;
    }

    #[test]
    fn single_leaves_agree_with_monitor(f in leaf_formula(), (times, vals) in trace()) {
        let tree = Tree::new(Node::action(f)).unwrap();
        let vals: Vec<Vec<bool>> = vals.iter().map(|v| project(&tree, v)).collect();
        check(&tree, &times, &vals)?;
    }

    #[test]
    fn nested_leaves_agree_with_monitor(f in nested(), (times, vals) in long_trace()) {
        let tree = Tree::new(Node::action(f)).unwrap();
        let vals: Vec<Vec<bool>> = vals.iter().map(|v| project(&tree, v)).collect();
        check(&tree, &times, &vals)?;
    }

    #[test]
    fn decimal_bounds_and_time_stamps_agree_with_monitor(node in decimal_tree(), (times, vals) in decimal_trace()) {
        let tree = Tree::new(node).unwrap();
        let vals: Vec<Vec<bool>> = vals.iter().map(|v| project(&tree, v)).collect();
        check(&tree, &times, &vals)?;
    }
}

proptest! {
    #![proptest_config(ProptestConfig { cases: cases() / 8, ..ProptestConfig::default() })]

    /// `automata::build`, which records no edge events, builds the network
    /// that `build_with_events` builds beside its events (one list per edge).
    #[test]
    fn build_is_build_with_events_without_the_events(node in tree()) {
        let tree = Tree::new(node).unwrap();
        let unit = tbt_core::automata::exact_time_unit(&tree).unwrap();
        let (with_events, events) = tbt_core::automata::build_with_events(&tree, unit).unwrap();
        prop_assert_eq!(tbt_core::automata::build(&tree, unit).unwrap(), with_events.clone());
        prop_assert_eq!(events.len(), with_events.templates.len());
        for (t, e) in with_events.templates.iter().zip(&events) {
            prop_assert_eq!(t.edges.len(), e.len());
        }
    }
}
