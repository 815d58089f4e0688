//! The paper's mission (Fig. 2) written with `tbt!`, shared by the tests
//! that read its network (`#[path]`-included: each test file is a crate).

/// The robot's state.
pub struct Robot {
    /// The cell of the grid it is in.
    pub cell: (i32, i32),
    /// Its battery, in percent.
    pub battery: f64,
}

tbt::tbt! {
    /// Reach A; if the battery is low, recharge; then reach B.
    pub spec Mission for Robot {
        prop at_a = |r| r.cell == (1, 8);
        prop at_b = |r| r.cell == (8, 8);
        prop at_charger = |r| r.cell == (5, 1);
        prop charged = |r| r.battery > 80.0;

        mission: sequence {
            reach_a: eventually[0, 30] at_a;
            recharge_if_low: selector {
                enough: condition charged;
                go_charge: eventually[0, 30] at_charger;
            }
            reach_b: eventually[0, 30] at_b;
        }
    }
}
