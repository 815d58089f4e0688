//! The models of the checking benchmarks (also exported for TChecker by
//! `examples/export_models.rs`).

use tbt_core::{Formula, Node, Tree};

fn spec(file: &str) -> (String, Tree) {
    let path = format!("{}/../examples/specs/{file}", env!("CARGO_MANIFEST_DIR"));
    let src = std::fs::read_to_string(&path).expect("the example spec exists");
    let spec = tbt_core::syntax::parse_text(&src).expect("the example spec parses");
    (spec.name().to_string(), spec.tree().clone())
}

/// Leaf `j`: `eventually[0, 10] p_j` for `j % 2 == 0`, else `always[0, 5] q_j`,
/// over three propositions.
fn leaf(j: usize) -> Node {
    let p = Formula::prop(["a", "b", "c"][j % 3]);
    let f = if j.is_multiple_of(2) { Formula::eventually(0.0, 10.0, p) } else { Formula::always(0.0, 5.0, p) };
    Node::action(f.expect("valid interval"))
}

/// Every benchmark model, by name.
pub fn all() -> Vec<(String, Tree)> {
    let mut out = vec![spec("mobile_robot.tbt"), spec("pick_and_place.tbt")];
    out[0].0 = "mission".into();
    out[1].0 = "pick_and_place".into();
    for n in [10, 100, 1000] {
        out.push((format!("sequence_{n}"), Tree::new(Node::sequence((0..n).map(leaf))).expect("valid tree")));
    }
    for n in [4, 6, 8] {
        let par = Node::parallel(n, 1, (0..n).map(leaf));
        out.push((format!("parallel_{n}"), Tree::new(par).expect("valid tree")));
    }
    out
}
