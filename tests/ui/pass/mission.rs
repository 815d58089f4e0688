//! The paper's mission (Fig. 2) with a constant bound, stepped and asked for statuses by type.

use tbt::{NodeStatus, Spec, Ternary};

pub struct Robot {
    cell: (i32, i32),
    battery: f64,
}

const T: u32 = 30;

tbt::tbt! {
    /// Reach A; if the battery is low, recharge; then reach B.
    pub spec Mission for Robot {
        prop at_a       = |r| r.cell == (1, 8);
        prop at_b       = |r| r.cell == (8, 8);
        prop at_charger = |r| r.cell == (5, 1);
        prop charged    = |r| r.battery > 80.0;

        mission: sequence {
            reach_a: eventually[0, T] at_a;
            recharge_if_low: selector {
                enough: condition charged;
                go_charge: eventually[0, T] at_charger;
            }
            reach_b: eventually[0, T] at_b;
        }
    }
}

fn main() {
    let mut m: tbt::Monitor<Robot> = Mission::monitor();
    m.step(0.0, &Robot { cell: (1, 8), battery: 50.0 }).unwrap();
    assert_eq!(m.status(MissionNode::Enough.id()), NodeStatus::Done { value: Ternary::Failure, start: 0, at: 0 });
    assert_eq!(m.status(MissionNode::GoCharge.into()), NodeStatus::Running { since: 0 });
    m.step(1.0, &Robot { cell: (5, 1), battery: 49.0 }).unwrap();
    let v = m.step(2.0, &Robot { cell: (8, 8), battery: 100.0 }).unwrap();
    assert_eq!((v.value, v.at), (Ternary::Success, Some(2)));
    assert_eq!(MissionNode::ALL.len(), 6);
    assert_eq!(MissionNode::RechargeIfLow.label(), "recharge_if_low");
    assert_eq!(<Mission as Spec>::NAME, "Mission");
    assert!(Mission::at_a(&Robot { cell: (1, 8), battery: 0.0 }));
    assert_eq!(Mission::tree().len(), 6);
}
