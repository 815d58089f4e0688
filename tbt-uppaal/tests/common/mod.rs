//! Trees shared by the integration tests: the paper's examples and one
//! fixture per node kind, built with the tree builder API.

#![allow(dead_code)]

use tbt_core::{Formula, Node, Tree};

/// `eventually[a, b] p`.
pub fn ev(a: f64, b: f64, p: &str) -> Formula {
    Formula::eventually(a, b, Formula::prop(p)).unwrap()
}

/// The mobile-robot mission of the paper (Fig. 2; DESIGN.md): reach A, then
/// recharge if the battery is low, then reach B, each within 30 time units.
pub fn mobile_robot() -> Tree {
    Tree::new(
        Node::sequence([
            Node::action(ev(0.0, 30.0, "at_a")).label("reach_a"),
            Node::selector([
                Node::condition(Formula::prop("charged")).label("enough"),
                Node::action(ev(0.0, 30.0, "at_charger")).label("go_charge"),
            ])
            .label("recharge_if_low"),
            Node::action(ev(0.0, 30.0, "at_b")).label("reach_b"),
        ])
        .label("mission"),
    )
    .unwrap()
}

/// The pick-and-place sequence of the paper (Sec. 6.2, Fig. 8), as in
/// `examples/specs/pick_and_place.tbt`: reach the cube and stay near it
/// (`eventually always`), grasp it, bring it to the target.
pub fn pick_and_place() -> Tree {
    let fg = Formula::eventually(0.0, 50.0, Formula::always(0.0, 2.0, Formula::prop("near_cube")).unwrap()).unwrap();
    Tree::new(
        Node::sequence([
            Node::action(fg).label("reach_object"),
            Node::action(ev(0.0, 50.0, "grasped")).label("grasp_object"),
            Node::action(ev(0.0, 50.0, "cube_at_target")).label("move_obj2target"),
        ])
        .label("pick_and_place"),
    )
    .unwrap()
}

/// One small tree per node kind, named after the kind.
pub fn node_kinds() -> Vec<(&'static str, Tree)> {
    let tree = |n: Node| Tree::new(n).unwrap();
    let act = |b: f64, p: &str| Node::action(ev(0.0, b, p));
    vec![
        (
            "action",
            tree(
                Node::action(
                    Formula::until(Formula::prop("p"), 1.0, 4.0, Formula::prop("q"))
                        .unwrap()
                        .and(Formula::always(0.0, 2.0, Formula::prop("r").not()).unwrap()),
                )
                .label("act"),
            ),
        ),
        ("condition", tree(Node::condition(Formula::prop("p").and(Formula::prop("q").not())).label("cond"))),
        ("sequence", tree(Node::sequence([act(5.0, "p").label("first"), act(5.0, "q").label("second")]).label("seq"))),
        (
            "selector",
            tree(
                Node::selector([Node::condition(Formula::prop("p")).label("check"), act(5.0, "q").label("fix")])
                    .label("sel"),
            ),
        ),
        (
            "parallel",
            tree(
                Node::parallel(
                    2,
                    2,
                    [act(5.0, "p").label("left"), act(5.0, "q").label("middle"), act(5.0, "r").label("right")],
                )
                .label("par"),
            ),
        ),
        ("invert", tree(Node::invert(act(5.0, "p").label("child")).label("inv"))),
        ("timeout", tree(Node::timeout(3.0, act(10.0, "p").label("child")).label("limit"))),
        ("retry", tree(Node::retry(2, act(5.0, "p").label("child")).label("again"))),
        ("repeat", tree(Node::repeat(3, act(5.0, "p").label("child")).label("thrice"))),
    ]
}
