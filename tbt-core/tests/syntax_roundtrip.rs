//! parse → `Display` → parse gives the same tree, for random trees and
//! formulas (every operator, nesting, labels).

use proptest::prelude::*;
use tbt_core::syntax::{parse_formula, parse_node};
use tbt_core::{Formula, Node, Tree};

fn bound() -> impl Strategy<Value = (f64, f64)> {
    (0u32..8, 1u32..8, prop_oneof![Just(1.0), Just(0.5), Just(0.25)])
        .prop_map(|(a, w, unit)| (f64::from(a) * unit, f64::from(a + w) * unit))
}

fn formula() -> impl Strategy<Value = Formula> {
    let leaf = prop_oneof![
        Just(Formula::True),
        Just(Formula::False),
        prop_oneof![Just("a"), Just("b"), Just("F"), Just("G"), Just("U"), Just("until_x")].prop_map(Formula::prop),
    ];
    leaf.prop_recursive(5, 40, 3, |inner| {
        prop_oneof![
            inner.clone().prop_map(Formula::not),
            prop::collection::vec(inner.clone(), 2..4).prop_map(Formula::And),
            prop::collection::vec(inner.clone(), 2..4).prop_map(Formula::Or),
            (inner.clone(), inner.clone()).prop_map(|(l, r)| l.implies(r)),
            (bound(), inner.clone()).prop_map(|((a, b), f)| Formula::eventually(a, b, f).unwrap()),
            (bound(), inner.clone()).prop_map(|((a, b), f)| Formula::always(a, b, f).unwrap()),
            (inner.clone(), bound(), inner).prop_map(|(l, (a, b), r)| Formula::until(l, a, b, r).unwrap()),
        ]
    })
}

fn node() -> impl Strategy<Value = Node> {
    let leaf = prop_oneof![
        formula().prop_map(Node::action),
        formula().prop_map(|f| if f.is_propositional() { Node::condition(f) } else { Node::action(f) }),
    ];
    leaf.prop_recursive(4, 30, 4, |inner| {
        prop_oneof![
            prop::collection::vec(inner.clone(), 1..4).prop_map(Node::sequence),
            prop::collection::vec(inner.clone(), 1..4).prop_map(Node::selector),
            prop::collection::vec(inner.clone(), 1..4).prop_flat_map(|kids| {
                let n = kids.len();
                (1..=n)
                    .prop_flat_map(move |m| (Just(m), 1..=n - m + 1))
                    .prop_map(move |(m, k)| Node::parallel(m, k, kids.clone()))
            }),
            inner.clone().prop_map(Node::invert),
            (1u32..20, inner.clone()).prop_map(|(b, c)| Node::timeout(f64::from(b) * 0.5, c)),
            (1u64..4, inner.clone()).prop_map(|(n, c)| Node::retry(n, c)),
            (1u64..4, inner).prop_map(|(n, c)| Node::repeat(n, c)),
        ]
    })
}

/// Labels the nodes whose pre-order index is in `mask`.
fn labelled(n: Node, mask: u64, next: &mut u32) -> Node {
    let i = *next;
    *next += 1;
    let Node { label: _, kind, children } = n;
    let children = children.into_iter().map(|c| labelled(c, mask, next)).collect();
    let n = Node { label: None, kind, children };
    if mask >> (i % 64) & 1 == 1 { n.label(format!("n{i}")) } else { n }
}

proptest! {
    #[test]
    fn formulas_round_trip(f in formula()) {
        let shown = f.to_string();
        let back = parse_formula(&shown).unwrap_or_else(|e| panic!("{shown}\n{e}"));
        prop_assert_eq!(back, f);
    }

    #[test]
    fn trees_round_trip(n in node(), mask in any::<u64>()) {
        let tree = Tree::new(labelled(n, mask, &mut 0)).unwrap();
        let shown = tree.to_string();
        let back = parse_node(&shown).unwrap_or_else(|e| panic!("{shown}\n{e}"));
        prop_assert_eq!(back, tree);
    }
}
