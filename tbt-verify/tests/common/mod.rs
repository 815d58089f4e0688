//! Shared by the integration tests: replaying witnesses through the monitor,
//! and random trees.

#![allow(dead_code)]

use proptest::prelude::*;
use tbt_core::interchange::parse_trace;
use tbt_core::replay::{Engine, replay};
use tbt_core::{Formula, Node, Ternary, Tree};
use tbt_verify::{Answer, Report, RootAnswer};

/// Replays the witness of `answer` (from its JSON form, as another tool
/// would read it) through the monitor and checks that the root decides
/// `value` at `answer.at`: on the prefix ending there (and not before), or
/// in `finish()` when `during_finish`.
pub fn confirm(tree: &Tree, answer: &RootAnswer, value: Ternary) {
    if answer.answer != Answer::Yes {
        assert!(answer.witness.is_none() && answer.at.is_none(), "a witness without a yes");
        return;
    }
    let witness = answer.witness.as_ref().expect("a yes has a witness");
    // The timeline follows the cascade: a node starts before it decides, and
    // decides before its parent does.
    let line = &witness.timeline;
    for (i, e) in line.iter().enumerate() {
        if let tbt_verify::Change::Decided(_) = e.change {
            let started_here = line.iter().position(|x| x.node == e.node && x.change == tbt_verify::Change::Started);
            if let Some(s) = started_here.filter(|&s| line[s].position == e.position) {
                assert!(s < i, "{:?} decides before it starts", e.node);
            }
            if let Some(parent) = tree.node(e.node).parent()
                && let Some(j) = line.iter().position(|x| {
                    x.node == parent && matches!(x.change, tbt_verify::Change::Decided(_)) && x.position == e.position
                })
            {
                assert!(i < j, "{:?} decides after its parent", e.node);
            }
        }
    }
    let json = serde_json::to_string(witness).unwrap();
    let trace = parse_trace(&json).expect("the witness is an INTERCHANGE trace");
    let run = replay(Engine::Monitor, tree, &trace).expect("the monitor accepts the witness");
    let at = answer.at.expect("a yes says where");
    assert_eq!(at, trace.len() - 1, "the witness ends where the root decides");
    if answer.during_finish {
        assert_eq!(run.last.verdict.value, Ternary::Running, "decided before finish() on {json}");
        assert_eq!((run.finish.verdict.value, run.finish.verdict.at), (value, Some(at)), "{json}");
    } else {
        assert_eq!((run.verdicts[at].value, run.verdicts[at].at), (value, Some(at)), "{json}");
        if at > 0 {
            assert_eq!(run.verdicts[at - 1].value, Ternary::Running, "decided earlier on {json}");
        }
    }
}

/// Confirms both root answers of a report.
pub fn confirm_report(tree: &Tree, report: &Report) {
    confirm(tree, &report.succeed, Ternary::Success);
    confirm(tree, &report.fail, Ternary::Failure);
}

/// A tree shape with bounds in whole units, scaled when it is made.
#[derive(Clone, Debug)]
pub enum Shape {
    Cond(usize, bool),
    Ev(u32, u32, usize, bool),
    Alw(u32, u32, usize, bool),
    Until(u32, u32, usize, usize),
    /// `eventually[a, b] always[0, d] p`, the nested pattern of the fragment.
    EvAlw(u32, u32, u32, usize),
    /// `eventually[a, b] p || q`: a leaf with a Boolean combination.
    EvOr(u32, u32, usize, usize),
    Seq(Vec<Shape>),
    Sel(Vec<Shape>),
    Par(usize, usize, Vec<Shape>),
    Not(Box<Shape>),
    Timeout(u32, Box<Shape>),
    Retry(u64, Box<Shape>),
    Repeat(u64, Box<Shape>),
}

const PROPS: [&str; 2] = ["p", "q"];

fn prop(i: usize, neg: bool) -> Formula {
    let p = Formula::prop(PROPS[i]);
    if neg { p.not() } else { p }
}

impl Shape {
    /// The tree, every bound multiplied by `scale`.
    pub fn node(&self, scale: f64) -> Node {
        let s = |x: u32| f64::from(x) * scale;
        match self {
            Shape::Cond(p, n) => Node::condition(prop(*p, *n)),
            Shape::Ev(a, b, p, n) => Node::action(Formula::eventually(s(*a), s(*b), prop(*p, *n)).unwrap()),
            Shape::Alw(a, b, p, n) => Node::action(Formula::always(s(*a), s(*b), prop(*p, *n)).unwrap()),
            Shape::Until(a, b, p, q) => {
                Node::action(Formula::until(prop(*p, false), s(*a), s(*b), prop(*q, false)).unwrap())
            }
            Shape::EvAlw(a, b, d, p) => Node::action(
                Formula::eventually(s(*a), s(*b), Formula::always(0.0, s(*d), prop(*p, false)).unwrap()).unwrap(),
            ),
            Shape::EvOr(a, b, p, q) => {
                Node::action(Formula::eventually(s(*a), s(*b), prop(*p, false)).unwrap().or(prop(*q, false)))
            }
            Shape::Seq(c) => Node::sequence(c.iter().map(|c| c.node(scale))),
            Shape::Sel(c) => Node::selector(c.iter().map(|c| c.node(scale))),
            Shape::Par(m, k, c) => Node::parallel(*m, *k, c.iter().map(|c| c.node(scale))),
            Shape::Not(c) => Node::invert(c.node(scale)),
            Shape::Timeout(b, c) => Node::timeout(s(*b), c.node(scale)),
            Shape::Retry(n, c) => Node::retry(*n, c.node(scale)),
            Shape::Repeat(n, c) => Node::repeat(*n, c.node(scale)),
        }
    }

    pub fn tree(&self, scale: f64) -> Tree {
        Tree::new(self.node(scale)).unwrap()
    }

    /// Action leaves plus timeouts: the decisions that need an observation
    /// of their own.
    pub fn timed_decisions(&self) -> usize {
        match self {
            Shape::Cond(..) => 0,
            Shape::Ev(..) | Shape::Alw(..) | Shape::Until(..) | Shape::EvAlw(..) | Shape::EvOr(..) => 1,
            Shape::Seq(c) | Shape::Sel(c) | Shape::Par(_, _, c) => c.iter().map(Shape::timed_decisions).sum(),
            Shape::Not(c) | Shape::Retry(_, c) | Shape::Repeat(_, c) => c.timed_decisions(),
            Shape::Timeout(_, c) => 1 + c.timed_decisions(),
        }
    }

    /// The largest bound.
    pub fn max_constant(&self) -> u32 {
        match self {
            Shape::Cond(..) => 0,
            Shape::Ev(_, b, ..) | Shape::Alw(_, b, ..) | Shape::Until(_, b, ..) | Shape::EvOr(_, b, ..) => *b,
            Shape::EvAlw(_, b, d, _) => *b.max(d),
            Shape::Seq(c) | Shape::Sel(c) | Shape::Par(_, _, c) => c.iter().map(Shape::max_constant).max().unwrap_or(0),
            Shape::Not(c) | Shape::Retry(_, c) | Shape::Repeat(_, c) => c.max_constant(),
            Shape::Timeout(b, c) => (*b).max(c.max_constant()),
        }
    }

    /// Propositions used.
    pub fn props(&self) -> usize {
        self.tree(1.0).props().len()
    }
}

fn window() -> impl Strategy<Value = (u32, u32)> {
    (0u32..=1, 1u32..=2).prop_map(|(a, w)| (a, (a + w).min(2).max(a + 1)))
}

/// Leaves whose every temporal operator applies to a proposition, with one
/// operator at most (the class of the equality test).
pub fn atom_leaf() -> impl Strategy<Value = Shape> {
    prop_oneof![
        (0..2usize, any::<bool>()).prop_map(|(p, n)| Shape::Cond(p, n)),
        (window(), 0..2usize, any::<bool>()).prop_map(|((a, b), p, n)| Shape::Ev(a, b, p, n)),
        (window(), 0..2usize, any::<bool>()).prop_map(|((a, b), p, n)| Shape::Alw(a, b, p, n)),
        (window(), 0..2usize, 0..2usize).prop_map(|((a, b), p, q)| Shape::Until(a, b, p, q)),
    ]
}

/// Every leaf kind of the automata fragment.
pub fn any_leaf() -> impl Strategy<Value = Shape> {
    prop_oneof![
        3 => atom_leaf(),
        1 => (window(), 1u32..=2, 0..2usize).prop_map(|((a, b), d, p)| Shape::EvAlw(a, b, d, p)),
        1 => (window(), 0..2usize, 0..2usize).prop_map(|((a, b), p, q)| Shape::EvOr(a, b, p, q)),
    ]
}

fn composite(inner: BoxedStrategy<Shape>, decorators: bool) -> BoxedStrategy<Shape> {
    let two = proptest::collection::vec(inner.clone(), 2);
    let mut options: Vec<BoxedStrategy<Shape>> = vec![
        two.clone().prop_map(Shape::Seq).boxed(),
        two.clone().prop_map(Shape::Sel).boxed(),
        (1usize..=2, two.clone())
            .prop_flat_map(|(m, c)| (Just(m), 1usize..=(3 - m), Just(c)))
            .prop_map(|(m, k, c)| Shape::Par(m, k, c))
            .boxed(),
        inner.clone().prop_map(|c| Shape::Not(Box::new(c))).boxed(),
        (1u32..=2, inner.clone()).prop_map(|(b, c)| Shape::Timeout(b, Box::new(c))).boxed(),
    ];
    if decorators {
        options.push((2u64..=2, inner.clone()).prop_map(|(n, c)| Shape::Retry(n, Box::new(c))).boxed());
        options.push((2u64..=2, inner).prop_map(|(n, c)| Shape::Repeat(n, Box::new(c))).boxed());
    }
    proptest::strategy::Union::new(options).boxed()
}

/// Small trees of single-operator leaves without Retry or Repeat, with at
/// most two decisions that need an observation (see the cross-check docs).
pub fn simple_tree() -> impl Strategy<Value = Shape> {
    atom_leaf()
        .prop_recursive(2, 4, 2, |inner| composite(inner.boxed(), false))
        .prop_filter("at most two timed decisions", |s| s.timed_decisions() <= 2)
}

/// Small trees of any leaf of the fragment and every node kind.
pub fn any_tree() -> impl Strategy<Value = Shape> {
    any_leaf()
        .prop_recursive(2, 4, 2, |inner| composite(inner.boxed(), true))
        .prop_filter("at most three timed decisions", |s| s.timed_decisions() <= 3)
}
