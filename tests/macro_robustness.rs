//! The robustness of `tbt!` props (SEMANTICS.md 6): a closure whose body is
//! a comparison gets the difference of its sides, any other prop is Boolean;
//! the spec's `props()` carries them to `tbt::robustness`.

use nalgebra::{Point3, Vector2};
use tbt::robustness::{self, Outcome, Reward, RobustnessMonitor};
use tbt::{NodeKind, tbt};

/// A robot arm's state, as robot code has it.
pub struct Arm {
    ee: Point3<f64>,
    cube: Point3<f64>,
    velocity: Vector2<f64>,
    gripper: f32,
    steps: u32,
    name: &'static str,
}

fn is_named(a: &Arm) -> bool {
    !a.name.is_empty()
}

const T: u32 = 10;

tbt! {
    spec PickAndPlace for Arm {
        prop near = |r| (r.ee - r.cube).norm() <= 0.05;
        prop slow = |r: &Arm| r.velocity.norm() < 0.1;
        prop closed = |r| r.gripper <= 0.1;
        prop late = |r| { r.steps > 3 };
        prop early = |r| 2 >= r.steps;
        prop high = |r| r.cube.z >= r.ee.z;
        prop named = is_named;
        prop same = |r| r.ee == r.cube;
        prop both = |r| r.gripper < 0.5 && r.steps > 1;
        prop after_m = |r| r.name > "m";

        pick: sequence {
            reach: eventually[0, T] always[0, 1] (near && slow);
            grasp: eventually[0, T] closed;
            rest: condition late || early || high || named || same || both || after_m;
        }
    }
}

fn arm(ee: [f64; 3], gripper: f32, steps: u32) -> Arm {
    Arm {
        ee: Point3::new(ee[0], ee[1], ee[2]),
        cube: Point3::new(0.4, 0.1, 0.02),
        velocity: Vector2::new(0.03, 0.04),
        gripper,
        steps,
        name: "arm",
    }
}

fn close(a: f64, b: f64) -> bool {
    (a - b).abs() < 1e-12
}

#[test]
fn comparisons_get_the_difference_of_their_sides() {
    let props = PickAndPlace::props();
    let a = arm([0.4, 0.1, 0.32], 0.25, 7);
    let rho = |name: &str| props.robustness(name, &a).unwrap();
    // `<=`, `<`: right minus left.
    assert!(close(rho("near"), 0.05 - 0.3), "{}", rho("near"));
    assert!(close(rho("slow"), 0.1 - 0.05));
    // An `f32` side: the difference of the two `f32` values as `f64`.
    assert!(close(rho("closed"), f64::from(0.1f32) - f64::from(0.25f32)));
    // `>`, `>=`: left minus right, integers as f64.
    assert_eq!(rho("late"), 4.0);
    assert_eq!(rho("early"), -5.0);
    assert!(close(rho("high"), 0.02 - 0.32));
    for name in ["near", "slow", "closed", "late", "early", "high", "after_m"] {
        assert_eq!(props.has_robustness(name), Some(true), "{name}");
    }
    // Everything else is Boolean.
    for name in ["named", "same", "both"] {
        assert_eq!(props.has_robustness(name), Some(false), "{name}");
    }
    assert_eq!(rho("named"), f64::INFINITY);
    assert_eq!(rho("same"), f64::NEG_INFINITY);
    assert_eq!(rho("both"), f64::INFINITY);
    // A comparison of other types is decided by its truth value.
    assert_eq!(rho("after_m"), f64::NEG_INFINITY);
    assert_eq!(props.robustness("after_m", &Arm { name: "robot", ..arm([0.0; 3], 0.0, 0) }), Some(f64::INFINITY));
}

#[test]
fn the_sign_agrees_with_the_prop() {
    let props = PickAndPlace::props();
    let names: Vec<String> = props.names().map(String::from).collect();
    for k in 0..60u32 {
        let x = f64::from(k) / 100.0;
        let a = arm([0.4 - x / 4.0, 0.1, 0.02 + x], (x as f32) / 2.0, k % 7);
        for name in &names {
            let holds = match name.as_str() {
                "near" => PickAndPlace::near(&a),
                "slow" => PickAndPlace::slow(&a),
                "closed" => PickAndPlace::closed(&a),
                "late" => PickAndPlace::late(&a),
                "early" => PickAndPlace::early(&a),
                "high" => PickAndPlace::high(&a),
                "named" => PickAndPlace::named(&a),
                "same" => PickAndPlace::same(&a),
                "both" => PickAndPlace::both(&a),
                "after_m" => PickAndPlace::after_m(&a),
                other => panic!("unexpected prop {other}"),
            };
            let r = props.robustness(name, &a).unwrap();
            assert!(if holds { r >= 0.0 } else { r <= 0.0 }, "{name} at {k}: {r} but {holds}");
        }
    }
}

#[test]
fn robustness_of_a_leaf_through_tbt_robustness() {
    let tree = PickAndPlace::tree();
    let reach = tree.find("reach").unwrap();
    let NodeKind::Action(formula) = tree.node(reach).kind() else { panic!("reach is an action") };
    // The end effector comes down onto the cube and stays.
    let heights = [0.32, 0.22, 0.12, 0.05, 0.04, 0.03, 0.06];
    let trace: Vec<(f64, Arm)> =
        heights.iter().enumerate().map(|(k, &z)| (k as f64, arm([0.4, 0.1, z], 1.0, 0))).collect();
    let values = robustness::signal(formula, &PickAndPlace::props(), trace.iter().map(|(t, a)| (*t, a))).unwrap();
    // near && slow: min(0.05 - |z - 0.02|, 0.1 - 0.05); always[0, 1] takes
    // the worse of two steps, eventually the best window: steps 4 and 5.
    let near = |z: f64| (0.05 - (z - 0.02f64).abs()).min(0.05);
    assert!(close(values[0], near(0.04).min(near(0.03))), "{values:?}");
    let mut online = RobustnessMonitor::new(formula, PickAndPlace::props()).unwrap();
    for (t, a) in &trace {
        online.step(*t, a).unwrap();
    }
    assert_eq!(online.finish().values, &values[..]);
}

#[test]
fn reward_on_the_spec() {
    let mut reward = Reward::new(PickAndPlace::tree(), PickAndPlace::props()).unwrap();
    let reach = PickAndPlace::tree().find("reach").unwrap();
    let first = reward.step(0.0, &arm([0.4, 0.1, 0.32], 1.0, 0)).unwrap();
    assert_eq!(first.active, Some(reach));
    // Far from the cube: the reward is the distance robustness so far.
    assert!(close(first.reward, 0.05 - 0.3), "{}", first.reward);
    let mut outcome = None;
    for (k, (z, g)) in [(0.03, 1.0), (0.02, 1.0), (0.02, 0.05), (0.02, 0.05)].into_iter().enumerate() {
        let step = reward.step((k + 1) as f64, &arm([0.4, 0.1, z], g, 5)).unwrap();
        if step.outcome.is_some() {
            outcome = step.outcome;
            break;
        }
    }
    assert_eq!(outcome, Some(Outcome::Success));
}
