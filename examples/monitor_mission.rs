//! The paper's mobile-robot mission (Fig. 2), monitored online.
//!
//! Reach A; if the battery is not above 80 %, reach the charger; then reach B,
//! each within `T` time units. A simulated robot drives on a grid, one cell per
//! time unit, and the monitor prints a timeline of the root verdict and of
//! every node whose status changes.
//!
//! Run with `cargo run --example monitor_mission`.

use tbt::{Formula, Monitor, Node, NodeStatus, Props, Tree};

/// Time budget of each reach task.
const T: f64 = 30.0;

const A: (i32, i32) = (1, 8);
const B: (i32, i32) = (8, 8);
const CHARGER: (i32, i32) = (5, 1);

/// What the robot reports at each tick.
#[derive(Clone, Debug)]
struct Robot {
    cell: (i32, i32),
    battery: f64,
}

fn mission() -> Tree {
    let reach = |p: &str| Formula::eventually(0.0, T, Formula::prop(p)).expect("0 <= 0 < T");
    Tree::new(
        Node::sequence([
            Node::action(reach("at_a")).label("reach_a"),
            Node::selector([
                Node::condition(Formula::prop("charged")).label("enough"),
                Node::action(reach("at_charger")).label("go_charge"),
            ])
            .label("recharge_if_low"),
            Node::action(reach("at_b")).label("reach_b"),
        ])
        .label("mission"),
    )
    .expect("the mission is a valid tree")
}

fn props() -> Props<Robot> {
    Props::new()
        .with("at_a", |r: &Robot| r.cell == A)
        .with("at_b", |r: &Robot| r.cell == B)
        .with("at_charger", |r: &Robot| r.cell == CHARGER)
        .with("charged", |r: &Robot| r.battery > 80.0)
}

/// One step towards `goal` along x first, then y.
fn toward(from: (i32, i32), goal: (i32, i32)) -> (i32, i32) {
    let (x, y) = from;
    if x != goal.0 { (x + (goal.0 - x).signum(), y) } else { (x, y + (goal.1 - y).signum()) }
}

/// The robot's run: to A, then (battery low) to the charger, then to B.
fn robot_trace() -> Vec<(f64, Robot)> {
    let mut robot = Robot { cell: (1, 1), battery: 100.0 };
    let mut trace = vec![(0.0, robot.clone())];
    let mut t = 0.0;
    for goal in [A, CHARGER, B] {
        while robot.cell != goal {
            robot.cell = toward(robot.cell, goal);
            robot.battery -= 3.0;
            if robot.cell == CHARGER {
                robot.battery = 100.0;
            }
            t += 1.0;
            trace.push((t, robot.clone()));
        }
    }
    trace
}

fn name(tree: &Tree, id: tbt::NodeId) -> String {
    let n = tree.node(id);
    match n.label() {
        Some(l) => l.to_string(),
        None => format!("#{} {}", id.index(), n.kind().keyword()),
    }
}

fn main() {
    let tree = mission();
    println!("spec:\n{tree}");
    let mut monitor = Monitor::new(tree.clone(), props()).expect("every proposition has a function");
    let mut before = monitor.statuses();
    println!("{:>5}  {:<8} {:>7}  {:<10} changes", "t", "cell", "battery", "verdict");
    for (t, robot) in robot_trace() {
        let verdict = monitor.step(t, &robot).expect("time stamps increase");
        let now = monitor.statuses();
        let changes: Vec<String> = tree
            .ids()
            .filter(|id| now[id.index()] != before[id.index()])
            .map(|id| format!("{}: {}", name(&tree, id), now[id.index()]))
            .collect();
        println!(
            "{t:>5}  {:<8} {:>6.0}%  {:<10} {}",
            format!("{:?}", robot.cell),
            robot.battery,
            verdict.to_string(),
            changes.join("; ")
        );
        before = now;
        if verdict.is_decided() {
            break;
        }
    }
    let verdict = monitor.finish();
    println!("\nfinal verdict: {verdict}");
    for id in tree.ids() {
        let s = monitor.status(id);
        let mark = match s {
            NodeStatus::Done { value: tbt::Ternary::Success, .. } => "ok  ",
            NodeStatus::Done { .. } => "FAIL",
            NodeStatus::Halted { .. } => "halt",
            NodeStatus::Running { .. } => "run ",
            NodeStatus::Idle => "    ",
        };
        println!("  [{mark}] {:<16} {s}", name(&tree, id));
    }
}
