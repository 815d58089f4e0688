//! The mobile robot's grid world of the paper's Example 6.1 (Fig. 6), in
//! any size: shared by the synthesis tests and benchmarks.
//!
//! Cells `(x, y)` with `0 <= x, y < size`; two wall columns, at `x = size/3`
//! and `x = 2·size/3`, from the bottom row up to `y = size - 4`, so the way
//! from goal A (top left) to goal B (top right) goes over the walls and the
//! charger (bottom middle, between the walls) is a detour. A move to one of
//! the four neighbours that is free takes one time unit and one unit of
//! battery; with an empty battery the robot cannot move; arriving at the
//! charger fills the battery.

#![allow(dead_code)]

use tbt_core::Props;
use tbt_verify::World;

/// A grid world.
#[derive(Clone, Debug)]
pub struct Grid {
    pub size: u16,
    pub capacity: u16,
    pub start: (u16, u16),
    pub a: (u16, u16),
    pub b: (u16, u16),
    pub charger: (u16, u16),
    /// The battery at the start.
    pub battery: u16,
}

/// The robot: its cell and its battery.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct Robot {
    pub x: u16,
    pub y: u16,
    pub battery: u16,
}

impl Grid {
    /// The case study: 10×10 cells, the cells of `examples/specs/mobile_robot.tbt`
    /// (A at (1, 8), B at (8, 8), the charger at (5, 1)), start at (1, 1),
    /// battery in percent.
    pub fn case_study(battery: u16) -> Grid {
        Grid { size: 10, capacity: 100, start: (1, 1), a: (1, 8), b: (8, 8), charger: (5, 1), battery }
    }

    /// A `size × size` grid of the same shape, with a battery of `capacity`
    /// units, full at the start.
    pub fn scaled(size: u16, capacity: u16) -> Grid {
        Grid {
            size,
            capacity,
            start: (1, 1),
            a: (1, size - 2),
            b: (size - 2, size - 2),
            charger: (size / 2, 1),
            battery: capacity,
        }
    }

    /// `true` if the cell is a wall.
    pub fn wall(&self, x: u16, y: u16) -> bool {
        (x == self.size / 3 || x == 2 * self.size / 3) && y + 4 <= self.size
    }

    /// The spec's props over the robot (`examples/specs/mobile_robot.tbt`).
    pub fn props(&self) -> Props<Robot> {
        let (a, b, c) = (self.a, self.b, self.charger);
        let charged = u32::from(self.capacity) * 80;
        Props::new()
            .with("at_a", move |r: &Robot| (r.x, r.y) == a)
            .with("at_b", move |r: &Robot| (r.x, r.y) == b)
            .with("at_charger", move |r: &Robot| (r.x, r.y) == c)
            .with("charged", move |r: &Robot| u32::from(r.battery) * 100 > charged)
    }
}

impl World for Grid {
    type State = Robot;

    fn initial(&self) -> Robot {
        Robot { x: self.start.0, y: self.start.1, battery: self.battery }
    }

    fn successors(&self, r: &Robot, out: &mut Vec<(Robot, f64)>) {
        if r.battery == 0 {
            return;
        }
        let moves = [(1i32, 0i32), (-1, 0), (0, 1), (0, -1)];
        for (dx, dy) in moves {
            let (x, y) = (i32::from(r.x) + dx, i32::from(r.y) + dy);
            if x < 0 || y < 0 || x >= i32::from(self.size) || y >= i32::from(self.size) {
                continue;
            }
            let (x, y) = (x as u16, y as u16);
            if self.wall(x, y) {
                continue;
            }
            let battery = if (x, y) == self.charger { self.capacity } else { r.battery - 1 };
            out.push((Robot { x, y, battery }, 1.0));
        }
    }
}
