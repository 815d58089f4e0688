//! Answers on small trees whose answers are known by hand.

use tbt_core::{Formula, Node, Tree};
use tbt_verify::{Answer, Options, check};

fn ev(a: f64, b: f64, p: &str) -> Formula {
    Formula::eventually(a, b, Formula::prop(p)).unwrap()
}

#[test]
fn mission_can_succeed_and_fail() {
    let tree = Tree::new(
        Node::sequence([
            Node::action(ev(0.0, 30.0, "at_a")).label("reach_a"),
            Node::selector([
                Node::condition(Formula::prop("charged")).label("enough"),
                Node::action(ev(0.0, 30.0, "at_charger")).label("go_charge"),
            ]),
            Node::action(ev(0.0, 30.0, "at_b")).label("reach_b"),
        ])
        .label("mission"),
    )
    .unwrap();
    let opts = Options { deadlock: true, ..Options::default() };
    let r = check(&tree, &opts).unwrap();
    println!("{r}");
    println!("{}", r.to_json());
    assert_eq!(r.succeed.answer, Answer::Yes);
    assert_eq!(r.fail.answer, Answer::Yes);
}
