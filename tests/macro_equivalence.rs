//! The same spec written three ways — with `tbt!`, as a `.tbt` text, and with
//! the builder API — gives identical trees, and identical verdicts and
//! statuses on random traces.

use proptest::prelude::*;
use tbt::syntax::parse_text;
use tbt::{Formula as F, Monitor, Node, Spec, Tree};

/// The state: one Boolean per proposition.
#[derive(Clone, Debug)]
pub struct St {
    a: bool,
    b: bool,
    level: f64,
}

const T: u32 = 4;

tbt::tbt! {
    /// Every node kind, short forms, constants.
    pub spec Mixed for St {
        prop a = |s| s.a;
        prop b = |s| s.b;
        prop high = |s| s.level > 0.5;

        root: sequence {
            first: eventually[0, 3] a;
            pick: selector {
                condition high && !b;
                retry(2) always[0, 2] b;
            }
            par: parallel(success = 1, failure = 2) {
                a until[0, T] b;
                timeout(3) eventually[1, 5] (a -> b);
                invert G[0, 1] a;
            }
            repeat(2) F[0, 2] high || a;
        }
    }
}

const MIXED_TEXT: &str = "
    spec Mixed {
        const T = 4;
        prop a = a;
        prop b = b;
        prop high = level > 0.5;

        root: sequence {
            first: eventually[0, 3] a;
            pick: selector {
                condition high && !b;
                retry(2) always[0, 2] b;
            }
            par: parallel(success = 1, failure = 2) {
                a until[0, T] b;
                timeout(3) eventually[1, 5] (a -> b);
                invert G[0, 1] a;
            }
            repeat(2) F[0, 2] high || a;
        }
    }
";

fn mixed_builder() -> Tree {
    let p = F::prop;
    let ev = |a, b, f| F::eventually(a, b, f).unwrap();
    let alw = |a, b, f| F::always(a, b, f).unwrap();
    Tree::new(
        Node::sequence([
            Node::action(ev(0.0, 3.0, p("a"))).label("first"),
            Node::selector([
                Node::condition(p("high").and(p("b").not())),
                Node::retry(2, Node::action(alw(0.0, 2.0, p("b")))),
            ])
            .label("pick"),
            Node::parallel(
                1,
                2,
                [
                    Node::action(F::until(p("a"), 0.0, 4.0, p("b")).unwrap()),
                    Node::timeout(3.0, Node::action(ev(1.0, 5.0, p("a").implies(p("b"))))),
                    Node::invert(Node::action(alw(0.0, 1.0, p("a")))),
                ],
            )
            .label("par"),
            Node::repeat(2, Node::action(ev(0.0, 2.0, p("high")).or(p("a")))),
        ])
        .label("root"),
    )
    .unwrap()
}

#[test]
fn three_ways_one_tree() {
    let text = parse_text(MIXED_TEXT).unwrap();
    assert_eq!(*Mixed::tree(), mixed_builder());
    assert_eq!(*text.tree(), mixed_builder());
    assert_eq!(MixedNode::Par.id(), Mixed::tree().find("par").unwrap());
    assert_eq!(MixedNode::ALL.map(MixedNode::label), ["root", "first", "pick", "par"]);
}

fn states() -> impl Strategy<Value = Vec<(f64, St)>> {
    let step = (1u32..=4, any::<bool>(), any::<bool>(), prop_oneof![Just(0.0), Just(0.3), Just(0.9)]);
    prop::collection::vec(step, 0..40).prop_map(|v| {
        let mut t = 0.0;
        v.into_iter()
            .map(|(dt, a, b, level)| {
                // Steps of 0.5 to 2 time units: exact in binary, and on both sides of window edges.
                t += f64::from(dt) * 0.5;
                (t, St { a, b, level })
            })
            .collect()
    })
}

proptest! {
    #[test]
    fn three_ways_one_run(trace in states()) {
        let text = parse_text(MIXED_TEXT).unwrap();
        let columns = ["a", "b", "level"].map(String::from);
        let mut by_macro = Mixed::monitor();
        let mut by_text = Monitor::new(text.tree().clone(), text.bind(&columns).unwrap()).unwrap();
        let props = <Mixed as Spec>::props();
        let mut by_builder: Monitor<St> = Monitor::new(mixed_builder(), props).unwrap();
        for (t, s) in &trace {
            let row = [f64::from(u8::from(s.a)), f64::from(u8::from(s.b)), s.level];
            let v1 = by_macro.step(*t, s).unwrap();
            let v2 = by_text.step(*t, &row[..]).unwrap();
            let v3 = by_builder.step(*t, s).unwrap();
            prop_assert_eq!(v1, v2);
            prop_assert_eq!(v1, v3);
            prop_assert_eq!(by_macro.statuses(), by_text.statuses());
            prop_assert_eq!(by_macro.statuses(), by_builder.statuses());
        }
        prop_assert_eq!(by_macro.finish(), by_text.finish());
        prop_assert_eq!(by_macro.verdict(), by_builder.finish());
        prop_assert_eq!(by_macro.statuses(), by_text.statuses());
        prop_assert_eq!(by_macro.statuses(), by_builder.statuses());
    }
}
