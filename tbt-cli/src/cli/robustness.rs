//! `tbt robustness SPEC.tbt TRACE.csv [--json] [--signal] [--online]`:
//! the quantitative semantics of a `.tbt` spec on a CSV log (SEMANTICS.md 6,
//! INTERCHANGE.md).
//!
//! Two views:
//!
//! * **The reward** (default): the tree is executed on the log as `tbt
//!   monitor` executes it, and at each observation the reward of
//!   [`tbt_core::robustness::Reward`] (its default shaping, the paper's
//!   scheme) is printed with the active action leaf; at the end, each action
//!   leaf's robustness at its start position, on the observations it saw
//!   (from its start to its decision, or to the end of the log), windows
//!   closed there ([`LeafRobustness::closed`](tbt_core::robustness::LeafRobustness::closed)).
//!   The episode ends where the reward ends it (the root decides, or an
//!   action leaf fails): the rows after that are still read and checked, but
//!   have no reward line.
//! * **The signal** (`--signal`, for a spec whose root is a single action
//!   leaf): the offline robustness `ρ(phi, k)` at every position `k` of the
//!   log, windows closed at its end (rtamt's offline view).
//!
//! `--online` adds, after each observation, the robustness interval `[lo,
//! hi]` known on the prefix: of the active leaf at its start position
//! (reward), or of position `k` after observation `k` (signal; the final
//! value lies inside it).
//!
//! The log is read as a stream ([`tbt_core::csv::Reader`]), as by `tbt
//! monitor`. The signal view is computed by the online
//! [`RobustnessMonitor`], whose decided values are the offline ones: a
//! position's line is written once its value is final (at most a horizon's
//! worth of observations later, the rest at the end of the log), so memory
//! is bounded by the horizon, not by the log's length. Errors are reported
//! as by `tbt monitor`: the spec's with file, line, column and a caret, the
//! log's with file, line and column; exit status 2.
//!
//! In JSON, infinite values are the strings `"inf"` and `"-inf"` (and a value
//! that is not a number, from `sqrt` of a negative number, is `"nan"`).

use std::collections::VecDeque;
use std::fs::File;
use std::io::{self, BufReader, IsTerminal, Read, Write};
use std::path::{Path, PathBuf};
use std::process::ExitCode;

use tbt_core::csv::{Reader, Row};
use tbt_core::robustness::{Outcome, Reward, RewardError, RewardStep};
use tbt_core::syntax::{TextSpec, parse_text};
use tbt_core::{Bounds, NodeId, NodeKind, RobustnessMonitor, Tree};

use super::error::Error;
use super::progress::Progress;

/// What `tbt robustness --help` says at length.
pub const LONG_ABOUT: &str = "\
The robustness of a .tbt spec on a CSV log (SEMANTICS.md 6).

By default, the tree is executed on the log and each observation gets the reward of the \
paper's pick-and-place scheme: the robustness of the active action leaf at its start \
position, on the observations so far (negative once a leaf fails). At the end, each \
action leaf's robustness at its start position, on the observations it saw (null if it \
never started). The episode ends when the root decides \
or an action leaf fails; later rows are checked but get no reward.

With --signal (the spec's root must be a single action leaf): the offline robustness \
of that formula at every position of the log.

With --json, one JSON line per observation, {\"k\", \"t\", \"reward\", \"active\"} \
(or {\"k\", \"t\", \"rho\"} with --signal), then for the reward a last line \
{\"leaves\": [{\"node\", \"start\", \"rho\"}, ...]}; infinities are \"inf\" and \"-inf\". \
--online adds \"lo\" and \"hi\", the interval known after each observation.";

/// Arguments of `tbt robustness`.
#[derive(clap::Args)]
pub struct Args {
    /// The spec: a `.tbt` file holding one `spec NAME { … }`.
    pub spec: PathBuf,
    /// The log: CSV with the header `t,SIGNAL,…`; `-` reads standard input.
    pub trace: PathBuf,
    /// Print JSON lines instead of a table.
    #[arg(long)]
    pub json: bool,
    /// The offline robustness of the root (a single action leaf) at every position.
    #[arg(long)]
    pub signal: bool,
    /// Add the robustness interval `lo`, `hi` known after each observation.
    #[arg(long)]
    pub online: bool,
}

/// Runs `tbt robustness`.
pub fn run(args: Args) -> ExitCode {
    Error::exit(robustness(&args))
}

/// The log being read, and how its errors are named.
struct Log {
    name: String,
    reader: Reader<BufReader<Box<dyn Read>>>,
}

impl Log {
    fn open(path: &Path) -> Result<Log, Error> {
        let stdin = path == Path::new("-");
        let name = if stdin { "<stdin>".to_string() } else { path.display().to_string() };
        let source: Box<dyn Read> = if stdin {
            Box::new(io::stdin())
        } else {
            Box::new(File::open(path).map_err(|source| Error::Read { path: path.to_path_buf(), source })?)
        };
        let reader = Reader::new(BufReader::with_capacity(super::INPUT_BUFFER, source))
            .map_err(|source| Error::Trace { name: name.clone(), source })?;
        Ok(Log { name, reader })
    }

    /// The next row, `false` at the end.
    fn next(&mut self, row: &mut Row) -> Result<bool, Error> {
        self.reader.read_row(row).map_err(|source| Error::Trace { name: self.name.clone(), source })
    }

    /// `true` if the next row's line is not buffered yet (reading it could wait).
    fn would_wait(&self) -> bool {
        !self.reader.get_ref().buffer().contains(&b'\n')
    }

    fn observation(&self, line: usize, source: tbt_core::ObservationError) -> Error {
        Error::Observation { name: self.name.clone(), line, source }
    }
}

fn robustness(args: &Args) -> Result<(), Error> {
    let spec_text = Error::read(&args.spec)?;
    let spec = parse_text(&spec_text).map_err(|d| Error::spec(&args.spec, &spec_text, d))?;
    // Refuse a wrong mode before reading the log.
    let leaf = match (args.signal, spec.tree().node(NodeId::ROOT).kind()) {
        (true, NodeKind::Action(f)) => Some(f.clone()),
        (true, _) => {
            let root = node_name(spec.tree(), NodeId::ROOT);
            return Err(Error::NotALeaf { path: args.spec.clone(), root });
        }
        (false, _) => None,
    };
    let mut log = Log::open(&args.trace)?;
    let props = spec.bind(log.reader.signals()).map_err(|d| Error::spec(&args.spec, &spec_text, d))?;
    let stdout = io::stdout();
    // A counter only where it does not mix with the output.
    let progress = if stdout.is_terminal() { Progress::hidden() } else { Progress::new("rows read", "rows/s") };
    let mut out = io::BufWriter::new(stdout.lock());
    let build = |source| Error::Build { path: args.spec.clone(), source };
    match leaf {
        Some(formula) => {
            let monitor = RobustnessMonitor::new(&formula, props).map_err(build)?;
            signal(args, &spec, &mut log, monitor, &mut out, progress)?;
        }
        None => {
            let reward = Reward::new(spec.tree().clone(), props).map_err(build)?;
            reward_view(args, &spec, &mut log, reward, &mut out, progress)?;
        }
    }
    out.flush().map_err(Error::output)
}

/// The reward view: a line per observation, then the leaves.
fn reward_view(
    args: &Args,
    spec: &TextSpec,
    log: &mut Log,
    mut reward: Reward<[f64]>,
    out: &mut impl Write,
    mut progress: Progress,
) -> Result<(), Error> {
    let tree = spec.tree();
    let names: Vec<String> = tree.ids().map(|id| node_name(tree, id)).collect();
    let text = !args.json;
    if text {
        writeln!(
            out,
            "spec {} over {}: the reward (robustness of the active action leaf at its start)",
            spec.name(),
            log.name
        )
        .map_err(Error::output)?;
        let bounds = if args.online { format!(" {:>10} {:>10}", "lo", "hi") } else { String::new() };
        writeln!(out, "{:>6} {:>10} {:>10}{bounds}  active", "k", "t", "reward").map_err(Error::output)?;
    }
    let mut row = Row::default();
    let mut k = 0usize;
    // After the episode ended, the time stamps are still checked.
    let mut last: Option<f64> = None;
    let mut ended: Option<(Outcome, usize)> = None;
    while log.next(&mut row)? {
        tbt_core::trace::check_time(k, row.t, last).map_err(|e| log.observation(row.line, e))?;
        last = Some(row.t);
        if ended.is_none() {
            match reward.step(row.t, &row.values) {
                Ok(step) => {
                    write_reward(out, args, &names, k, row.t, &step)?;
                    if let Some(o) = step.outcome {
                        ended = Some((o, k));
                    }
                }
                Err(RewardError::Observation(e)) => return Err(log.observation(row.line, e)),
                // Not reached: `ended` is set at the step that ends the episode.
                Err(RewardError::Ended(o)) => ended = Some((o, k)),
            }
        }
        k += 1;
        progress.inc(1);
        if log.would_wait() {
            out.flush().map_err(Error::output)?;
        }
    }
    progress.finish();
    let leaves: Vec<LeafLine> =
        reward.leaves().iter().map(|l| LeafLine { node: l.node.0, start: l.start, rho: l.closed.map(Real) }).collect();
    if text {
        let end = match ended {
            Some((o, at)) => format!("the episode ended with {} at k={at}", outcome_name(o)),
            None => "the episode has not ended".to_string(),
        };
        writeln!(out, "{k} observations read; {end}").map_err(Error::output)?;
        writeln!(out, "{:<24} {:>6} {:>10}", "action leaf", "start", "rho").map_err(Error::output)?;
        for l in &leaves {
            let start = l.start.map_or("-".to_string(), |s| s.to_string());
            let rho = l.rho.map_or("-".to_string(), |r| r.to_string());
            writeln!(out, "{:<24} {start:>6} {rho:>10}", names[l.node as usize]).map_err(Error::output)?;
        }
        Ok(())
    } else {
        json_line(out, &LeavesLine { leaves })
    }
}

/// Writes the line of one observation's reward.
fn write_reward(
    out: &mut impl Write,
    args: &Args,
    names: &[String],
    k: usize,
    t: f64,
    step: &RewardStep,
) -> Result<(), Error> {
    let (lo, hi) = match (args.online, step.bounds) {
        (true, Some(b)) => (Some(Real(b.lo)), Some(Real(b.hi))),
        (true, None) => (Some(Real(f64::NEG_INFINITY)), Some(Real(f64::INFINITY))),
        (false, _) => (None, None),
    };
    if args.json {
        let line = RewardLine { k, t, reward: Real(step.reward), active: step.active.map(|id| id.0), lo, hi };
        return json_line(out, &line);
    }
    let bounds = match (lo, hi) {
        (Some(lo), Some(hi)) => format!(" {lo:>10} {hi:>10}"),
        _ => String::new(),
    };
    let active = step.active.map_or("-", |id| &names[id.index()]);
    writeln!(out, "{k:>6} {t:>10} {:>10}{bounds}  {active}", Real(step.reward)).map_err(Error::output)
}

/// The signal view: a line per position, written once its value is final.
fn signal(
    args: &Args,
    spec: &TextSpec,
    log: &mut Log,
    mut monitor: RobustnessMonitor<[f64]>,
    out: &mut impl Write,
    mut progress: Progress,
) -> Result<(), Error> {
    let text = !args.json;
    if text {
        let root = node_name(spec.tree(), NodeId::ROOT);
        writeln!(out, "spec {} over {}: the robustness of {root} at every position", spec.name(), log.name)
            .map_err(Error::output)?;
        let bounds = if args.online { format!(" {:>10} {:>10}", "lo", "hi") } else { String::new() };
        writeln!(out, "{:>6} {:>10} {:>10}{bounds}", "k", "t", "rho").map_err(Error::output)?;
    }
    // The positions not yet decided: their time stamps and (with
    // --online) the interval known after their own observation.
    let mut pending: VecDeque<(f64, Option<Bounds>)> = VecDeque::new();
    let mut decided: Vec<f64> = Vec::new();
    let mut open: Vec<Bounds> = Vec::new();
    let mut written = 0usize;
    let mut row = Row::default();
    while log.next(&mut row)? {
        let k = monitor.len();
        let points = monitor.step(row.t, &row.values).map_err(|e| log.observation(row.line, e))?;
        decided.clear();
        decided.extend_from_slice(points.values);
        let bounds = args.online.then(|| {
            let first = monitor.open_bounds_into(&mut open);
            // Decided at its own observation already: a point.
            if k < first { Bounds::point(decided[decided.len() - (first - k)]) } else { open[k - first] }
        });
        pending.push_back((row.t, bounds));
        for &rho in &decided {
            write_signal(out, text, written, pending.pop_front().expect("one entry per position"), rho)?;
            written += 1;
        }
        progress.inc(1);
        if log.would_wait() {
            out.flush().map_err(Error::output)?;
        }
    }
    progress.finish();
    let rest = monitor.finish();
    for &rho in rest.values {
        write_signal(out, text, written, pending.pop_front().expect("one entry per position"), rho)?;
        written += 1;
    }
    if text {
        writeln!(out, "{written} observations read").map_err(Error::output)?;
    }
    Ok(())
}

fn write_signal(
    out: &mut impl Write,
    text: bool,
    k: usize,
    (t, bounds): (f64, Option<Bounds>),
    rho: f64,
) -> Result<(), Error> {
    let (lo, hi) = (bounds.map(|b| Real(b.lo)), bounds.map(|b| Real(b.hi)));
    if text {
        let bounds = match (lo, hi) {
            (Some(lo), Some(hi)) => format!(" {lo:>10} {hi:>10}"),
            _ => String::new(),
        };
        writeln!(out, "{k:>6} {t:>10} {:>10}{bounds}", Real(rho)).map_err(Error::output)
    } else {
        json_line(out, &SignalLine { k, t, rho: Real(rho), lo, hi })
    }
}

fn outcome_name(o: Outcome) -> &'static str {
    match o {
        Outcome::Success => "success",
        Outcome::Failure => "failure",
    }
}

fn node_name(tree: &Tree, id: NodeId) -> String {
    let n = tree.node(id);
    match n.label() {
        Some(l) => format!("#{} {l}", id.0),
        None => format!("#{} {}", id.0, n.kind().keyword()),
    }
}

/// Writes one JSON line.
fn json_line(out: &mut impl Write, value: &impl serde::Serialize) -> Result<(), Error> {
    serde_json::to_writer(&mut *out, value).map_err(|e| Error::output(e.into()))?;
    out.write_all(b"\n").map_err(Error::output)
}

/// A robustness value: a JSON number when finite, else `"inf"`, `"-inf"`
/// or `"nan"` (JSON has no infinities). In text, four decimals.
#[derive(Clone, Copy, Debug)]
struct Real(f64);

impl Real {
    fn name(self) -> Option<&'static str> {
        match self.0 {
            v if v.is_nan() => Some("nan"),
            f64::INFINITY => Some("inf"),
            f64::NEG_INFINITY => Some("-inf"),
            _ => None,
        }
    }
}

impl serde::Serialize for Real {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        match self.name() {
            Some(name) => s.serialize_str(name),
            None => s.serialize_f64(self.0),
        }
    }
}

impl std::fmt::Display for Real {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self.name() {
            Some(name) => f.pad(name),
            None => f.pad(&format!("{:.4}", self.0)),
        }
    }
}

#[derive(serde::Serialize)]
struct RewardLine {
    k: usize,
    t: f64,
    reward: Real,
    active: Option<u32>,
    #[serde(skip_serializing_if = "Option::is_none")]
    lo: Option<Real>,
    #[serde(skip_serializing_if = "Option::is_none")]
    hi: Option<Real>,
}

#[derive(serde::Serialize)]
struct LeafLine {
    node: u32,
    start: Option<usize>,
    rho: Option<Real>,
}

#[derive(serde::Serialize)]
struct LeavesLine {
    leaves: Vec<LeafLine>,
}

#[derive(serde::Serialize)]
struct SignalLine {
    k: usize,
    t: f64,
    rho: Real,
    #[serde(skip_serializing_if = "Option::is_none")]
    lo: Option<Real>,
    #[serde(skip_serializing_if = "Option::is_none")]
    hi: Option<Real>,
}

#[cfg(test)]
mod tests {
    use super::Real;

    #[test]
    fn reals_name_what_json_cannot_write() {
        let json = |v: f64| serde_json::to_string(&Real(v)).unwrap();
        assert_eq!(json(0.25), "0.25");
        assert_eq!(json(f64::INFINITY), "\"inf\"");
        assert_eq!(json(f64::NEG_INFINITY), "\"-inf\"");
        assert_eq!(json(f64::NAN), "\"nan\"");
        assert_eq!(format!("{:>6}", Real(-0.5)), "-0.5000");
        assert_eq!(format!("{:>6}", Real(f64::NEG_INFINITY)), "  -inf");
    }
}
