//! Where the robustness of a `.tbt` spec comes from: its comparison props
//! (SEMANTICS.md 6), checked on `examples/specs/pick_and_place.tbt` and its
//! trace.

use std::io::BufReader;

use tbt_core::robustness;
use tbt_core::syntax::parse_text;
use tbt_core::{Monitor, NodeKind, Ternary};

fn example(name: &str) -> String {
    let root = concat!(env!("CARGO_MANIFEST_DIR"), "/../examples/specs/");
    std::fs::read_to_string(format!("{root}{name}")).unwrap()
}

fn trace() -> (Vec<String>, Vec<(f64, Vec<f64>)>) {
    let text = example("pick_and_place.csv");
    let reader = tbt_core::csv::Reader::new(BufReader::new(text.as_bytes())).unwrap();
    let columns = reader.signals().to_vec();
    let rows = reader.map(|r| r.map(|r| (r.t, r.values))).collect::<Result<Vec<_>, _>>().unwrap();
    (columns, rows)
}

fn distance(a: [f64; 3], b: [f64; 3]) -> f64 {
    a.iter().zip(&b).map(|(x, y)| (x - y) * (x - y)).sum::<f64>().sqrt()
}

#[test]
fn pick_and_place_props_have_distance_robustness() {
    let spec = parse_text(&example("pick_and_place.tbt")).unwrap();
    let (columns, rows) = trace();
    let props = spec.bind(&columns).unwrap();
    let col = |name: &str| columns.iter().position(|c| c == name).unwrap();
    let point = |row: &[f64], prefix: &str| {
        [row[col(&format!("{prefix}_x"))], row[col(&format!("{prefix}_y"))], row[col(&format!("{prefix}_z"))]]
    };
    for name in ["near_cube", "grasped", "cube_at_target"] {
        assert_eq!(props.has_robustness(name), Some(true), "{name}");
    }
    let mut near_seen = false;
    for (_, row) in &rows {
        let near = 0.05 - distance(point(row, "ee"), point(row, "cube"));
        let at_target = 0.05 - distance(point(row, "cube"), point(row, "target"));
        let grasped = 0.1 - row[col("gripper")];
        for (name, expected) in [("near_cube", near), ("cube_at_target", at_target), ("grasped", grasped)] {
            let rho = props.robustness(name, row).unwrap();
            assert!((rho - expected).abs() < 1e-12, "{name} at {row:?}: {rho} != {expected}");
        }
        near_seen |= near > 0.0;
    }
    assert!(near_seen, "the trace reaches the cube");
}

#[test]
fn distances_decide_as_the_squared_distances_did() {
    // The spec as it was written before `dist`: the same verdicts on the trace.
    let now = parse_text(&example("pick_and_place.tbt")).unwrap();
    let squared = example("pick_and_place.tbt")
        .replace(
            "dist((ee_x, ee_y, ee_z), (cube_x, cube_y, cube_z)) <= 0.05",
            "(ee_x - cube_x) * (ee_x - cube_x) + (ee_y - cube_y) * (ee_y - cube_y) + (ee_z - cube_z) * (ee_z - cube_z) <= 0.0025",
        )
        .replace(
            "dist((cube_x, cube_y, cube_z), (target_x, target_y, target_z)) <= 0.05",
            "(cube_x - target_x) * (cube_x - target_x) + (cube_y - target_y) * (cube_y - target_y) + (cube_z - target_z) * (cube_z - target_z) <= 0.0025",
        );
    let before = parse_text(&squared).unwrap();
    assert_ne!(before, now, "the replacement is broken");
    let (columns, rows) = trace();
    let mut monitors = [now, before].map(|s| Monitor::new(s.tree().clone(), s.bind(&columns).unwrap()).unwrap());
    for (t, row) in &rows {
        let [a, b] = monitors.each_mut().map(|m| m.step(*t, row.as_slice()).unwrap());
        assert_eq!(a, b, "at t = {t}");
    }
    let v = monitors[0].verdict();
    assert_eq!((v.value, v.at), (Ternary::Success, Some(23)));
}

#[test]
fn leaf_robustness_comes_from_the_distances() {
    let spec = parse_text(&example("pick_and_place.tbt")).unwrap();
    let (columns, rows) = trace();
    let props = spec.bind(&columns).unwrap();
    let reach = spec.tree().find("reach_object").unwrap();
    let NodeKind::Action(formula) = spec.tree().node(reach).kind() else { panic!("reach_object is an action") };
    let rho = robustness::signal(formula, &props, rows.iter().map(|(t, r)| (*t, r.as_slice()))).unwrap();
    // eventually[0, 50] always[0, 2] near_cube at 0: the best 3-step window of
    // 0.05 - distance over the trace.
    let near: Vec<f64> = rows.iter().map(|(_, r)| props.robustness("near_cube", r.as_slice()).unwrap()).collect();
    let best =
        near.windows(3).map(|w| w.iter().copied().fold(f64::INFINITY, f64::min)).fold(f64::NEG_INFINITY, f64::max);
    assert!((rho[0] - best).abs() < 1e-12, "{} != {best}", rho[0]);
    assert!(rho[0] > 0.0 && rho[0] < 0.05);
}
