//! A `#![no_std]` library (for a microcontroller, say) that monitors the
//! paper's mission (Fig. 2) in its control loop with the typed automata of
//! `tbt!`: the whole monitor is one `Copy` value ([`MissionAutomaton`]) of
//! fixed size, stepped without allocation and without `std`.
//!
//! It depends on `tbt` with `default-features = false`; the continuous
//! integration builds it (`cargo build -p tbt-embedded-example`).

#![no_std]

use tbt::{NodeStatus, ObservationError, Verdict};

/// What the robot's sensors report at each control tick.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Robot {
    /// The grid cell the robot is in.
    pub cell: (i32, i32),
    /// The battery level in percent.
    pub battery: f32,
}

tbt::tbt! {
    /// Reach A; if the battery is low, recharge; then reach B (paper Fig. 2),
    /// in control ticks.
    #[automaton]
    pub spec Mission for Robot {
        prop at_a = |r| r.cell == (1, 8);
        prop at_b = |r| r.cell == (8, 8);
        prop at_charger = |r| r.cell == (5, 1);
        prop charged = |r| r.battery > 80.0;

        mission: sequence {
            reach_a: eventually[0, 300] at_a;
            recharge_if_low: selector {
                enough: condition charged;
                go_charge: eventually[0, 300] at_charger;
            }
            reach_b: eventually[0, 300] at_b;
        }
    }
}

/// The monitor of a control loop: the typed network of [`Mission`] and the
/// tick count.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Supervisor {
    monitor: MissionAutomaton,
    tick: u32,
}

impl Supervisor {
    /// A supervisor before the first tick.
    pub const fn new() -> Supervisor {
        Supervisor { monitor: Mission::automaton_monitor(), tick: 0 }
    }

    /// One control tick: observes the robot and returns the mission's
    /// verdict so far.
    pub fn tick(&mut self, robot: &Robot) -> Result<Verdict, ObservationError> {
        let verdict = self.monitor.step(f64::from(self.tick), robot)?;
        self.tick += 1;
        Ok(verdict)
    }

    /// Whether the robot is on its way to the charger right now.
    pub fn charging(&self) -> bool {
        matches!(self.monitor.status(MissionNode::GoCharge), NodeStatus::Running { .. })
    }

    /// Ends the mission (no more ticks follow) and returns its verdict.
    pub fn end(&mut self) -> Verdict {
        self.monitor.finish()
    }
}
