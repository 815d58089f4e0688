//! The world of the mobile-robot case study (paper Example 6.1, Fig. 6) and
//! what is done with it: synthesize a run, replay it through the monitor,
//! check where it went, write it as a CSV trace and monitor that file as
//! `tbt monitor --finish` does.
//!
//! This file is shared by `examples/mobile_robot.rs` and by the test
//! `tests/mobile_robot.rs` (which includes it with `#[path]`), so that the
//! test checks exactly what the example prints.
//!
//! The spec is `examples/specs/mobile_robot.tbt`, included as text: the
//! example and the command line read one spec. Its propositions are
//! functions of the signals `x`, `y` and `battery`, compiled once and
//! evaluated on the robot's state.

use std::collections::HashSet;
use std::error::Error;
use std::fmt;
use std::fs::File;
use std::io::{BufReader, BufWriter, Write};
use std::path::Path;

use tbt::csv::Reader;
use tbt::syntax::{TextSpec, parse_text};
use tbt::{Monitor, NodeId, NodeKind, NodeStatus, Props, Ternary, Tree, Verdict};
use tbt_verify::{Change, Goal, SynthAnswer, SynthOptions, World, synthesize};

/// The spec of the mission (paper Fig. 2), as the command line reads it.
pub const SPEC: &str = include_str!("../specs/mobile_robot.tbt");

/// Where [`SPEC`] lives, relative to the workspace root.
pub const SPEC_PATH: &str = "examples/specs/mobile_robot.tbt";

/// The signals of the robot's state, in the order of [`Robot::signals`]
/// (and of the CSV columns after `t`).
pub const SIGNALS: [&str; 3] = ["x", "y", "battery"];

/// A cell of the grid: `(x, y)`, `x` to the right, `y` up, from 0.
pub type Cell = (i32, i32);

/// The robot's state: its cell and its battery in percent.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct Robot {
    /// Column.
    pub x: i32,
    /// Row.
    pub y: i32,
    /// Battery in percent, `0..=100`.
    pub battery: i32,
}

impl Robot {
    /// The cell the robot is in.
    pub fn cell(&self) -> Cell {
        (self.x, self.y)
    }

    /// The values of [`SIGNALS`].
    pub fn signals(&self) -> [f64; 3] {
        [f64::from(self.x), f64::from(self.y), f64::from(self.battery)]
    }
}

/// The grid world of Fig. 6: free cells, two wall columns, a start cell, the
/// charger and the goals A and B.
///
/// Each move goes to an adjacent free cell (north, east, south, west), takes
/// one time unit and 1 % of the battery; with an empty battery the robot
/// cannot move. Arriving at the charger refills the battery to
/// [`Grid::capacity`]. The robot never waits: every step of a run is a move.
#[derive(Clone, Debug)]
pub struct Grid {
    /// Columns `0..width`.
    pub width: i32,
    /// Rows `0..height`.
    pub height: i32,
    /// The cells of the walls.
    pub walls: HashSet<Cell>,
    /// Where the robot starts.
    pub start: Cell,
    /// The charging station.
    pub charger: Cell,
    /// Goal A.
    pub a: Cell,
    /// Goal B.
    pub b: Cell,
    /// A full battery, in percent.
    pub capacity: i32,
}

impl Grid {
    /// The grid of the paper's Fig. 6, as this case study lays it out (and
    /// as tbt-verify's synthesis tests and benchmarks do): 10 × 10 cells,
    /// walls in the columns `x = 3` and `x = 6` from the bottom row up to
    /// row 6, so that the way from A (top left) to B (top right) leads over
    /// the walls, and the charger, at the bottom between the walls, is a
    /// detour. The start is at `(1, 1)`; A, B and the charger are the cells
    /// of the spec's propositions.
    pub fn paper() -> Grid {
        let walls = [3, 6].into_iter().flat_map(|x| (0..7).map(move |y| (x, y))).collect();
        Grid { width: 10, height: 10, walls, start: (1, 1), charger: (5, 1), a: (1, 8), b: (8, 8), capacity: 100 }
    }

    /// Whether the robot may stand in `cell`.
    pub fn is_free(&self, (x, y): Cell) -> bool {
        (0..self.width).contains(&x) && (0..self.height).contains(&y) && !self.walls.contains(&(x, y))
    }

    /// The robot in the start cell with `battery` percent.
    pub fn start(&self, battery: i32) -> Robot {
        Robot { x: self.start.0, y: self.start.1, battery }
    }

    /// Where the robot can be after one move from `robot`.
    pub fn moves(&self, robot: &Robot) -> Vec<Robot> {
        if robot.battery <= 0 {
            return Vec::new();
        }
        [(0, 1), (1, 0), (0, -1), (-1, 0)]
            .into_iter()
            .map(|(dx, dy)| (robot.x + dx, robot.y + dy))
            .filter(|&cell| self.is_free(cell))
            .map(|(x, y)| {
                let battery = if (x, y) == self.charger { self.capacity } else { robot.battery - 1 };
                Robot { x, y, battery }
            })
            .collect()
    }

    /// The grid as the world of a synthesis, the robot starting with
    /// `battery` percent.
    pub fn world(&self, battery: i32) -> GridWorld<'_> {
        GridWorld { grid: self, battery }
    }
}

/// The grid with the robot's initial battery: the labelled transition system
/// of the synthesis (each move lasts one time unit).
#[derive(Clone, Copy, Debug)]
pub struct GridWorld<'g> {
    /// The grid.
    pub grid: &'g Grid,
    /// The battery at the start, in percent.
    pub battery: i32,
}

impl World for GridWorld<'_> {
    type State = Robot;

    fn initial(&self) -> Robot {
        self.grid.start(self.battery)
    }

    fn successors(&self, state: &Robot, out: &mut Vec<(Robot, f64)>) {
        out.extend(self.grid.moves(state).into_iter().map(|r| (r, 1.0)));
    }
}

/// The spec with its propositions as functions of the robot's state.
pub struct Mission {
    /// The parsed spec.
    pub spec: TextSpec,
    /// Its propositions over [`Robot`].
    pub props: Props<Robot>,
}

impl Mission {
    /// Parses `text` (a `.tbt` spec over the signals [`SIGNALS`]).
    pub fn parse(text: &str) -> Result<Mission, Box<dyn Error>> {
        let spec = parse_text(text).map_err(|d| format!("{SPEC_PATH}: {d}"))?;
        let columns: Vec<String> = SIGNALS.iter().map(|s| s.to_string()).collect();
        let mut props = Props::new();
        for name in spec.tree().props() {
            let prop = spec.props().iter().find(|p| p.name == *name).ok_or_else(|| format!("no prop `{name}`"))?;
            let signal = prop.expr.compile(&columns).map_err(|e| format!("prop `{name}`: {e}"))?;
            props.insert(name.clone(), move |r: &Robot| signal.holds(&r.signals()));
        }
        Ok(Mission { spec, props })
    }

    /// The mission of [`SPEC`] with the time budget `T` set to `budget`.
    pub fn with_budget(budget: u32) -> Result<Mission, Box<dyn Error>> {
        const LINE: &str = "const T = 30;";
        if !SPEC.contains(LINE) {
            return Err(format!("{SPEC_PATH} has no line `{LINE}`").into());
        }
        Mission::parse(&SPEC.replace(LINE, &format!("const T = {budget};")))
    }

    /// The tree.
    pub fn tree(&self) -> &Tree {
        self.spec.tree()
    }

    /// Checks that the spec's propositions `at_a`, `at_b` and `at_charger`
    /// hold exactly at the grid's cells A, B and the charger.
    pub fn check_cells(&self, grid: &Grid) -> Result<(), String> {
        for (prop, cell) in [("at_a", grid.a), ("at_b", grid.b), ("at_charger", grid.charger)] {
            let at: Vec<Cell> = (0..grid.width)
                .flat_map(|x| (0..grid.height).map(move |y| (x, y)))
                .filter(|&(x, y)| self.props.holds(prop, &Robot { x, y, battery: grid.capacity }) == Some(true))
                .collect();
            if at != [cell] {
                return Err(format!("prop `{prop}` holds at {at:?}, the grid has it at {cell:?}"));
            }
        }
        Ok(())
    }
}

/// One change of a node's status on a run, as the monitor reports it.
#[derive(Clone, Debug, PartialEq)]
pub struct Event {
    /// The time stamp of the observation (`None`: in `finish()`).
    pub t: Option<f64>,
    /// The node.
    pub node: NodeId,
    /// Its label, or its kind.
    pub name: String,
    /// Its new status.
    pub status: NodeStatus,
}

/// What happened to a node, in words.
pub fn change_text(change: Change) -> &'static str {
    match change {
        Change::Started => "starts",
        Change::Decided(Ternary::Success) => "succeeds",
        Change::Decided(Ternary::Failure) => "fails",
        Change::Decided(Ternary::Running) => "runs",
        Change::Halted => "is halted",
    }
}

impl Trip {
    /// The changes the synthesis reports at observation `k`, as text
    /// (`reach_a succeeds`), in the order of the cascade; `decided` keeps
    /// only the decisions.
    pub fn changes_at(&self, tree: &Tree, k: usize, decided: bool) -> Vec<String> {
        self.decisions
            .iter()
            .filter(|e| e.position == k && !e.during_finish)
            .filter(|e| !decided || matches!(e.change, Change::Decided(_)))
            .map(|e| format!("{} {}", node_name(tree, e.node), change_text(e.change)))
            .collect()
    }
}

impl Event {
    /// Whether the node decided (succeeded or failed) here.
    pub fn decided(&self) -> Option<Ternary> {
        match self.status {
            NodeStatus::Done { value, .. } => Some(value),
            _ => None,
        }
    }
}

impl fmt::Display for Event {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let what = match self.status {
            NodeStatus::Idle => "idle".to_string(),
            NodeStatus::Running { .. } => "starts".to_string(),
            NodeStatus::Done { value, .. } => value.to_string(),
            NodeStatus::Halted { .. } => "halted".to_string(),
        };
        write!(f, "{} {what}", self.name)
    }
}

/// A node's label, or its kind.
pub fn node_name(tree: &Tree, id: NodeId) -> String {
    let node = tree.node(id);
    match node.label() {
        Some(l) => l.to_string(),
        None => format!("#{} {}", id.index(), node.kind().keyword()),
    }
}

/// A run replayed through the online monitor.
#[derive(Clone, Debug)]
pub struct Replay {
    /// Every change of a node's status, in order.
    pub events: Vec<Event>,
    /// The root's verdict after the last observation.
    pub last: Verdict,
    /// The root's verdict after `finish()`.
    pub finish: Verdict,
    /// After each observation, the action that is running (the task the
    /// robot is on as it moves to the next cell).
    pub running: Vec<Option<NodeId>>,
}

/// Runs the monitor of `mission` over the timed word of `steps` (arrival
/// time and state), then `finish()`.
pub fn replay(mission: &Mission, steps: &[(f64, Robot)]) -> Result<Replay, Box<dyn Error>> {
    let tree = mission.tree();
    let mut monitor = Monitor::new(tree.clone(), mission.props.clone())?;
    let mut before = monitor.statuses();
    let mut events = Vec::new();
    let mut record = |t: Option<f64>, now: Vec<NodeStatus>, events: &mut Vec<Event>| {
        for id in tree.ids() {
            if now[id.index()] != before[id.index()] {
                events.push(Event { t, node: id, name: node_name(tree, id), status: now[id.index()] });
            }
        }
        before = now;
    };
    let mut running = Vec::new();
    for (t, robot) in steps {
        monitor.step(*t, robot)?;
        let now = monitor.statuses();
        running.push(tree.ids().find(|id| {
            matches!(tree.node(*id).kind(), NodeKind::Action(_))
                && matches!(now[id.index()], NodeStatus::Running { .. })
        }));
        record(Some(*t), now, &mut events);
    }
    let last = monitor.verdict();
    let finish = monitor.finish();
    record(None, monitor.statuses(), &mut events);
    Ok(Replay { events, last, finish, running })
}

/// The positions of the first visit of A, of the first visit of B after it,
/// and of the charger's visits strictly between them.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Visits {
    /// First arrival at A.
    pub a: Option<usize>,
    /// First arrival at B after A.
    pub b: Option<usize>,
    /// Arrivals at the charger after A and before B.
    pub charger_between: Vec<usize>,
    /// Every arrival at the charger.
    pub charger: Vec<usize>,
}

impl Visits {
    /// Where the robot of `steps` went on `grid`.
    pub fn of(grid: &Grid, steps: &[(f64, Robot)]) -> Visits {
        let at =
            |cell: Cell, from: usize| steps.iter().skip(from).position(|(_, r)| r.cell() == cell).map(|i| i + from);
        let a = at(grid.a, 0);
        let b = a.and_then(|a| at(grid.b, a));
        let charger: Vec<usize> =
            steps.iter().enumerate().filter(|(_, (_, r))| r.cell() == grid.charger).map(|(i, _)| i).collect();
        let charger_between = match (a, b) {
            (Some(a), Some(b)) => charger.iter().copied().filter(|&i| a < i && i < b).collect(),
            _ => Vec::new(),
        };
        Visits { a, b, charger_between, charger }
    }

    /// Whether the robot reached A, then the charger, then B.
    pub fn charges_between(&self) -> bool {
        self.b.is_some() && !self.charger_between.is_empty()
    }
}

/// Writes `steps` as a CSV trace: header `t,x,y,battery`, one row per
/// arrival.
pub fn write_csv(path: &Path, steps: &[(f64, Robot)]) -> std::io::Result<()> {
    let mut out = BufWriter::new(File::create(path)?);
    writeln!(out, "t,{}", SIGNALS.join(","))?;
    for (t, r) in steps {
        writeln!(out, "{t},{},{},{}", r.x, r.y, r.battery)?;
    }
    out.flush()
}

/// Monitors the CSV trace at `path` against the spec `text` the way
/// `tbt monitor SPEC TRACE --finish` does (the same parser, CSV reader,
/// binding of columns and monitor), and returns the verdict after `finish()`.
pub fn monitor_csv(text: &str, path: &Path) -> Result<Verdict, Box<dyn Error>> {
    let spec = parse_text(text).map_err(|d| d.to_string())?;
    let file = File::open(path).map_err(|e| format!("{}: {e}", path.display()))?;
    let mut reader = Reader::new(BufReader::new(file)).map_err(|e| format!("{}: {e}", path.display()))?;
    let props = spec.bind(reader.signals()).map_err(|d| d.to_string())?;
    let mut monitor = Monitor::new(spec.tree().clone(), props)?;
    let mut row = tbt::csv::Row::default();
    while reader.read_row(&mut row).map_err(|e| format!("{}: {e}", path.display()))? {
        monitor.step(row.t, &row.values)?;
    }
    Ok(monitor.finish())
}

impl Grid {
    /// The grid as text, top row first: `S` start, `A`, `B`, `C` charger,
    /// `#` wall, `.` free.
    pub fn draw(&self) -> String {
        let mut out = String::new();
        for y in (0..self.height).rev() {
            out.push_str(&format!("{y:>2} "));
            for x in 0..self.width {
                let c = match (x, y) {
                    c if c == self.start => 'S',
                    c if c == self.a => 'A',
                    c if c == self.b => 'B',
                    c if c == self.charger => 'C',
                    c if self.walls.contains(&c) => '#',
                    _ => '.',
                };
                out.push(' ');
                out.push(c);
            }
            out.push('\n');
        }
        out.push_str("   ");
        for x in 0..self.width {
            out.push_str(&format!(" {}", x % 10));
        }
        out.push('\n');
        out
    }
}

/// The size and time of a search.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Effort {
    /// Product states explored.
    pub states: usize,
    /// Wall-clock seconds.
    pub seconds: f64,
}

/// A synthesized run, replayed through the monitor.
#[derive(Clone, Debug)]
pub struct Trip {
    /// The battery at the start, in percent.
    pub battery: i32,
    /// Arrival times and states, from the start at `t = 0`.
    pub steps: Vec<(f64, Robot)>,
    /// The total duration.
    pub duration: f64,
    /// What the online monitor says of the run.
    pub replay: Replay,
    /// Where the run went.
    pub visits: Visits,
    /// The node decisions the synthesis reports, in the order of the
    /// cascade at each observation (the same as the monitor's, checked).
    pub decisions: Vec<tbt_verify::Event>,
    /// What the search took.
    pub explored: Effort,
}

impl Trip {
    /// The shortest run from the start with `battery` percent on which the
    /// root of `mission` decides `goal`; `Err` with the product explored when
    /// there is none (a proof: the whole product was explored).
    pub fn synthesize(
        mission: &Mission,
        grid: &Grid,
        battery: i32,
        goal: Goal,
    ) -> Result<Result<Trip, Effort>, Box<dyn Error>> {
        let options = SynthOptions { goal, ..SynthOptions::default() };
        let found = synthesize(mission.tree(), &mission.props, &grid.world(battery), &options)?;
        let explored = Effort { states: found.explored.states, seconds: found.explored.seconds };
        let Some(run) = found.run else {
            return match found.answer {
                SynthAnswer::No => Ok(Err(explored)),
                other => Err(format!("the search answered {other:?} without a run").into()),
            };
        };
        let steps = run.steps;
        let replay = replay(mission, &steps)?;
        // The decisions the synthesis reports are those the monitor makes.
        let reported: Vec<(f64, NodeId, Ternary)> = run
            .decisions
            .iter()
            .filter_map(|e| match e.change {
                Change::Decided(v) if !e.during_finish => Some((steps[e.position].0, e.node, v)),
                _ => None,
            })
            .collect();
        let monitored: Vec<(f64, NodeId, Ternary)> =
            replay.events.iter().filter_map(|e| Some((e.t?, e.node, e.decided()?))).collect();
        let sorted = |mut v: Vec<(f64, NodeId, Ternary)>| {
            v.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.index().cmp(&b.1.index())));
            v
        };
        if sorted(reported) != sorted(monitored) {
            return Err(format!("{battery} %: the synthesis reports other decisions than the monitor makes").into());
        }
        let visits = Visits::of(grid, &steps);
        Ok(Ok(Trip { battery, steps, duration: run.duration, replay, visits, decisions: run.decisions, explored }))
    }
}
