//! The typed automata of `tbt!` never allocate: a counting global allocator
//! sees no allocation, reallocation or deallocation while the generated
//! monitor steps over a long trace and finishes, and the state keeps its
//! size whatever the trace's length.
//!
//! Run without the test harness (`harness = false`): the counter counts the
//! whole process, and no other thread may run meanwhile.

use std::alloc::System;
use std::hint::black_box;

use stats_alloc::{INSTRUMENTED_SYSTEM, Region, StatsAlloc};

#[global_allocator]
static GLOBAL: &StatsAlloc<System> = &INSTRUMENTED_SYSTEM;

/// The robot's state.
#[derive(Clone, Copy, Debug)]
pub struct Robot {
    cell: (i32, i32),
    battery: f64,
}

tbt::tbt! {
    /// The paper's mission (Fig. 2), inside a repeat so that it runs on.
    pub spec Mission for Robot {
        prop at_a = |r| r.cell == (1, 8);
        prop at_b = |r| r.cell == (8, 8);
        prop at_charger = |r| r.cell == (5, 1);
        prop charged = |r| r.battery > 80.0;

        repeat(1000000) mission: sequence {
            reach_a: eventually[0, 30] at_a;
            recharge_if_low: selector {
                enough: condition charged;
                go_charge: eventually[0, 30] at_charger;
            }
            reach_b: eventually[0, 30] at_b;
        }
    }
}

/// The robot at tick `i`: A, the charger and B in turn, every 10 ticks.
fn robot(i: u32) -> Robot {
    let cell = match i % 30 {
        5 => (1, 8),
        15 => (5, 1),
        25 => (8, 8),
        _ => (0, 0),
    };
    Robot { cell, battery: if i % 60 < 30 { 40.0 } else { 90.0 } }
}

/// The allocations while `f` runs.
fn allocations(f: impl FnOnce()) -> usize {
    let region = Region::new(GLOBAL);
    f();
    let change = region.change();
    change.allocations + change.reallocations + change.deallocations
}

fn main() {
    // The counter counts: a vector allocates.
    assert!(allocations(|| drop(black_box(vec![1u8; 16]))) > 0, "the counting allocator counts nothing");

    let mut m = Mission::automaton_monitor();
    let mut decided = 0;
    let steps = allocations(|| {
        for i in 0..100_000 {
            let v = m.step(f64::from(i), black_box(&robot(i))).expect("increasing time stamps");
            decided += usize::from(v.is_decided());
        }
        black_box(m.finish());
    });
    assert_eq!(steps, 0, "the typed monitor allocated while stepping");
    assert_eq!(decided, 0, "the repeat keeps running over the trace");
    assert!(m.verdict().is_decided(), "finish() decides");
    assert_eq!(std::mem::size_of_val(&m), MissionAutomaton::STATE_SIZE);

    // The monitor of the same spec allocates (the counter sees the difference).
    let mut monitor = Mission::monitor();
    let generic = allocations(|| {
        for i in 0..1_000 {
            monitor.step(f64::from(i), &robot(i)).expect("increasing time stamps");
        }
    });
    println!("typed: {steps} allocations over 100000 steps; Monitor: {generic} over 1000 steps");
    println!("typed_allocations: ok (state size {} bytes)", MissionAutomaton::STATE_SIZE);
}
