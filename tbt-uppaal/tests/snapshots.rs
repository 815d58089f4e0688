//! Snapshots of the exported documents: the paper's mobile-robot mission
//! (Fig. 2), the pick-and-place sequence (Fig. 8) and one tree per node kind.
//! The documents are deterministic, so any change in the construction or the
//! printers shows up here for review.

mod common;

use tbt_core::automata::AutomataError;
use tbt_uppaal::{ExportError, dot, network, summary::summary, tchecker, uppaal};

#[test]
fn mobile_robot_mission() {
    let tree = common::mobile_robot();
    let nta = network(&tree, Some(1.0)).unwrap();
    insta::assert_snapshot!("mobile_robot_summary", summary(&nta));
    insta::assert_snapshot!("mobile_robot_xml", uppaal::to_xml(&nta).unwrap());
    insta::assert_snapshot!("mobile_robot_tck", tchecker::to_tck(&nta, "mission").unwrap());
    insta::assert_snapshot!("mobile_robot_tree_dot", dot::tree_to_dot(&tree));
    insta::assert_snapshot!("mobile_robot_network_dot", dot::nta_to_dot(&nta).unwrap());
    insta::assert_snapshot!("mobile_robot_dot", dot::to_dot(&tree, &nta).unwrap());
}

#[test]
fn mobile_robot_root_has_n_plus_two_outer_locations() {
    // Sec. 5.3: a tree of Sequence/Selector nodes over N leaves is one
    // automaton whose outer logic has N + 2 states: one entry per leaf, and the
    // global success and failure (the leaves' own waiting and reaction states
    // come on top, and `idle` waits for the first observation).
    let tree = common::mobile_robot();
    let nta = network(&tree, Some(1.0)).unwrap();
    let root = nta.template(nta.interface.root);
    let leaves = tree.iter().filter(|(_, n)| n.kind().is_leaf()).count();
    let outer = root
        .locations
        .iter()
        .filter(|l| {
            use tbt_core::automata::LocationRole::*;
            matches!(l.role, Entry | Success | Failure)
        })
        .count();
    assert_eq!(outer, leaves + 2);
}

#[test]
fn pick_and_place_sequence() {
    // Fig. 8: the reach leaf is `eventually[0,50] always[0,2] near_cube`, a
    // nested pattern with an exact leaf automaton (one more clock, reset at the
    // start of the current run of `near_cube`).
    let tree = common::pick_and_place();
    insta::assert_snapshot!("pick_and_place_tree_dot", dot::tree_to_dot(&tree));
    let nta = network(&tree, Some(1.0)).unwrap();
    let clocks: Vec<&str> = nta.clocks.iter().map(|c| c.name.as_str()).collect();
    assert_eq!(clocks, ["x_reach_object", "y_reach_object", "x_grasp_object", "x_move_obj2target", "t_env"]);
    insta::assert_snapshot!("pick_and_place_summary", summary(&nta));
    insta::assert_snapshot!("pick_and_place_xml", uppaal::to_xml(&nta).unwrap());
    insta::assert_snapshot!("pick_and_place_tck", tchecker::to_tck(&nta, "pick_and_place").unwrap());
}

#[test]
fn nested_operators_outside_the_fragment_are_refused() {
    // An inner window not starting at 0 has no exact automaton: the export is
    // refused with the subformula named (never a wrong model).
    use tbt_core::{Formula, Node, Tree};
    let f = Formula::eventually(0.0, 50.0, Formula::always(1.0, 2.0, Formula::prop("near_cube")).unwrap()).unwrap();
    let tree = Tree::new(Node::action(f)).unwrap();
    let err = network(&tree, Some(1.0)).unwrap_err();
    assert!(
        matches!(&err, ExportError::Automata(AutomataError::Unsupported { subformula, .. })
            if subformula == "eventually[0, 50] always[1, 2] near_cube"),
        "{err:?}"
    );
}

#[test]
fn one_tree_per_node_kind() {
    for (kind, tree) in common::node_kinds() {
        let nta = network(&tree, Some(1.0)).unwrap();
        insta::assert_snapshot!(format!("{kind}_summary"), summary(&nta));
        insta::assert_snapshot!(format!("{kind}_xml"), uppaal::to_xml(&nta).unwrap());
        insta::assert_snapshot!(format!("{kind}_tck"), tchecker::to_tck(&nta, kind).unwrap());
    }
}

#[test]
fn exports_are_deterministic() {
    let mut trees = vec![common::mobile_robot(), common::pick_and_place()];
    trees.extend(common::node_kinds().into_iter().map(|(_, t)| t));
    for tree in trees {
        let (a, b) = (network(&tree, Some(1.0)).unwrap(), network(&tree.clone(), Some(1.0)).unwrap());
        assert_eq!(uppaal::to_xml(&a).unwrap(), uppaal::to_xml(&b).unwrap());
        assert_eq!(tchecker::to_tck(&a, "s").unwrap(), tchecker::to_tck(&b, "s").unwrap());
        assert_eq!(dot::nta_to_dot(&a).unwrap(), dot::nta_to_dot(&b).unwrap());
        assert_eq!(dot::to_dot(&tree, &a).unwrap(), dot::to_dot(&tree, &b).unwrap());
    }
}
