//! Time bounds are exact multiples of the time unit, or an export error that
//! names the bound: never a rounded constant.

mod common;

use tbt_core::automata::AutomataError;
use tbt_core::{Formula, Node, Tree};
use tbt_uppaal::{ExportError, network, uppaal};

fn leaf(a: f64, b: f64) -> Tree {
    Tree::new(Node::action(Formula::eventually(a, b, Formula::prop("p")).unwrap()).label("go")).unwrap()
}

/// The clock constants compared with the leaf's clock in the document (not
/// its reset).
fn constants(xml: &str) -> Vec<i64> {
    let mut v: Vec<i64> = xml
        .split("x_go ")
        .skip(1)
        .filter(|s| !s.starts_with("= "))
        .filter_map(|s| s.split_whitespace().nth(1))
        .filter_map(|n| n.trim_end_matches(|c: char| !c.is_ascii_digit()).parse().ok())
        .collect();
    v.sort_unstable();
    v.dedup();
    v
}

#[test]
fn bounds_become_ticks_of_the_unit() {
    let nta = network(&leaf(1.5, 2.5), Some(0.5)).unwrap();
    assert_eq!(nta.time_unit, 0.5);
    let xml = uppaal::to_xml(&nta).unwrap();
    assert_eq!(constants(&xml), [3, 5], "{xml}");
    assert!(xml.contains("one tick is 0.5 time unit(s)"));
    // Decimal units work although 0.1 is not exact in binary: 0.3 / 0.1 is
    // within the tolerance of 3.
    let xml = uppaal::to_xml(&network(&leaf(0.3, 0.7), Some(0.1)).unwrap()).unwrap();
    assert_eq!(constants(&xml), [3, 7], "{xml}");
}

#[test]
fn a_bound_off_the_unit_is_an_error_naming_it() {
    let err = network(&leaf(0.0, 2.5), Some(1.0)).unwrap_err();
    match &err {
        ExportError::Automata(AutomataError::TimeUnit { bound, unit, what }) => {
            assert_eq!((*bound, *unit), (2.5, 1.0));
            assert!(!what.is_empty());
        }
        other => panic!("{other:?}"),
    }
    assert!(err.to_string().contains("2.5") && err.to_string().contains("time unit 1"), "{err}");
    // Just outside the tolerance 1e-9·max(|b|, u) is an error too.
    assert!(network(&leaf(0.0, 2.0 + 1e-6), Some(1.0)).is_err());
    let timeout = Tree::new(Node::timeout(1.25, Node::action(common::ev(0.0, 5.0, "p")))).unwrap();
    assert!(
        matches!(network(&timeout, Some(0.5)), Err(ExportError::Automata(AutomataError::TimeUnit { bound, .. })) if bound == 1.25)
    );
}

#[test]
fn bad_units_are_refused() {
    for u in [0.0, -1.0, f64::NAN, f64::INFINITY] {
        assert!(
            matches!(network(&leaf(0.0, 2.0), Some(u)), Err(ExportError::Automata(AutomataError::BadUnit(_)))),
            "{u}"
        );
    }
}

#[test]
fn the_default_unit_is_the_first_that_fits() {
    assert_eq!(network(&leaf(0.0, 30.0), None).unwrap().time_unit, 1.0);
    assert_eq!(network(&leaf(0.5, 2.5), None).unwrap().time_unit, 0.1);
    assert_eq!(network(&leaf(0.0, 0.25), None).unwrap().time_unit, 0.01);
    let xml = uppaal::to_xml(&network(&leaf(0.5, 2.5), None).unwrap()).unwrap();
    assert_eq!(constants(&xml), [5, 25], "{xml}");
}
