//! `tbt monitor SPEC.tbt TRACE.csv [--json] [--finish]`: a `.tbt` spec over a
//! CSV trace (INTERCHANGE.md).
//!
//! The trace is read as a stream ([`tbt_core::csv::Reader`]): one row at a
//! time, from a file or, for `-`, from standard input, so memory does not grow
//! with the trace's length. Each row's output is written as soon as the row
//! has been monitored and flushed whenever the next row has not arrived yet,
//! so `tail -f run.csv | tbt monitor spec.tbt - --json` shows each verdict as
//! its row comes in. Errors in the spec are printed with file, line, column
//! and a caret under the offending text; errors in the trace with file, line
//! and column; every error gives exit status 2 (the rows before a bad row
//! have been reported).
//!
//! The human timeline prints a line only at an observation that changed
//! something (the root's verdict or a node's status), and ends with the
//! number of observations read.

use std::fs::File;
use std::io::{self, BufReader, IsTerminal, Read, Write};
use std::path::{Path, PathBuf};
use std::process::ExitCode;

use tbt_core::Snapshot;
use tbt_core::csv::{Reader, Row};
use tbt_core::syntax::{TextSpec, parse_text};
use tbt_core::{Monitor, NodeId, NodeStatus, Tree, Verdict};

use super::error::Error;
use super::progress::Progress;

/// Arguments of `tbt monitor`.
#[derive(clap::Args)]
pub struct Args {
    /// The spec: a `.tbt` file holding one `spec NAME { … }`.
    pub spec: PathBuf,
    /// The trace: CSV with the header `t,SIGNAL,…`, values numbers or `true`/`false`;
    /// `-` reads standard input.
    pub trace: PathBuf,
    /// Print JSON lines (one per observation, then the final state) instead of a timeline.
    #[arg(long)]
    pub json: bool,
    /// Declare the trace complete after its last row and report the state after that.
    #[arg(long)]
    pub finish: bool,
}

/// Runs `tbt monitor`.
pub fn run(args: Args) -> ExitCode {
    Error::exit(monitor(&args))
}

fn monitor(args: &Args) -> Result<(), Error> {
    let spec_text = Error::read(&args.spec)?;
    let spec = parse_text(&spec_text).map_err(|d| Error::spec(&args.spec, &spec_text, d))?;
    let stdin = args.trace == Path::new("-");
    let name = if stdin { "<stdin>".to_string() } else { args.trace.display().to_string() };
    let source: Box<dyn Read> = if stdin {
        Box::new(io::stdin())
    } else {
        Box::new(File::open(&args.trace).map_err(|source| Error::Read { path: args.trace.clone(), source })?)
    };
    let trace_error = |source| Error::Trace { name: name.clone(), source };
    let mut reader = Reader::new(BufReader::with_capacity(super::INPUT_BUFFER, source)).map_err(trace_error)?;
    let props = spec.bind(reader.signals()).map_err(|d| Error::spec(&args.spec, &spec_text, d))?;
    let mut m =
        Monitor::new(spec.tree().clone(), props).map_err(|source| Error::Build { path: args.spec.clone(), source })?;

    let stdout = io::stdout();
    // A counter only where it does not mix with the output.
    let mut progress = if stdout.is_terminal() { Progress::hidden() } else { Progress::new("rows read", "rows/s") };
    let mut out = io::BufWriter::new(stdout.lock());
    let mut timeline = Timeline::new(&spec, &m);
    if !args.json {
        timeline.header(&mut out, &spec, &name).map_err(Error::output)?;
    }
    let mut row = Row::default();
    while reader.read_row(&mut row).map_err(trace_error)? {
        let k = m.len();
        let v = m.step(row.t, &row.values).map_err(|source| Error::Observation {
            name: name.clone(),
            line: row.line,
            source,
        })?;
        if args.json {
            let line = StepLine { k, t: row.t, verdict: v.value, decided_at: v.at };
            json_line(&mut out, &line)?;
        } else {
            timeline.step(&mut out, format_args!("k={k} t={}", row.t), &m).map_err(Error::output)?;
        }
        progress.inc(1);
        // Flush before the next read could wait for input: a row whose
        // whole line is already buffered is monitored first.
        if !reader.get_ref().buffer().contains(&b'\n') {
            out.flush().map_err(Error::output)?;
        }
    }
    progress.finish();
    let last = Snapshot { verdict: m.verdict(), status: Some(m.statuses()) };
    let observations = m.len();
    let finish = args.finish.then(|| {
        m.finish();
        Snapshot { verdict: m.verdict(), status: Some(m.statuses()) }
    });
    if args.json {
        json_line(&mut out, &FinalLine { last: &last, finish: finish.as_ref() })?;
    } else {
        timeline.footer(&mut out, observations, &last.verdict).map_err(Error::output)?;
        if finish.is_some() {
            timeline.step(&mut out, format_args!("finish"), &m).map_err(Error::output)?;
            writeln!(out, "after finish: {}", m.verdict()).map_err(Error::output)?;
        }
    }
    out.flush().map_err(Error::output)
}

/// Writes one JSON line.
fn json_line(out: &mut impl Write, value: &impl serde::Serialize) -> Result<(), Error> {
    serde_json::to_writer(&mut *out, value).map_err(|e| Error::output(e.into()))?;
    out.write_all(b"\n").map_err(Error::output)
}

#[derive(serde::Serialize)]
struct StepLine {
    k: usize,
    t: f64,
    verdict: tbt_core::Ternary,
    decided_at: Option<usize>,
}

#[derive(serde::Serialize)]
struct FinalLine<'a> {
    #[serde(rename = "final")]
    last: &'a Snapshot,
    #[serde(skip_serializing_if = "Option::is_none")]
    finish: Option<&'a Snapshot>,
}

/// The human timeline: at each observation that changed the root's verdict
/// or a node's status, the verdict and the statuses that changed.
struct Timeline {
    names: Vec<String>,
    /// The statuses as last printed.
    previous: Vec<NodeStatus>,
    /// The verdict as last printed.
    verdict: Verdict,
    /// Lines printed for observations.
    changes: usize,
    /// The nodes whose status changed at this step (reused).
    changed: Vec<NodeId>,
}

fn node_name(tree: &Tree, id: NodeId) -> String {
    let n = tree.node(id);
    match n.label() {
        Some(l) => format!("#{} {l}", id.0),
        None => format!("#{} {}", id.0, n.kind().keyword()),
    }
}

impl Timeline {
    fn new<S: ?Sized>(spec: &TextSpec, m: &Monitor<S>) -> Timeline {
        let tree = spec.tree();
        Timeline {
            names: tree.ids().map(|id| node_name(tree, id)).collect(),
            previous: m.statuses(),
            verdict: m.verdict(),
            changes: 0,
            changed: Vec::new(),
        }
    }

    fn header(&self, out: &mut impl Write, spec: &TextSpec, trace: &str) -> io::Result<()> {
        writeln!(
            out,
            "spec {} over {trace} ({} nodes); a line for each observation that changes a status",
            spec.name(),
            self.names.len()
        )
    }

    /// Prints `what`, the verdict and the changed statuses, if anything changed.
    fn step<S: ?Sized>(
        &mut self,
        out: &mut impl Write,
        what: std::fmt::Arguments<'_>,
        m: &Monitor<S>,
    ) -> io::Result<()> {
        self.changed.clear();
        for id in m.tree().ids() {
            if m.status(id) != self.previous[id.index()] {
                self.changed.push(id);
            }
        }
        let verdict = m.verdict();
        if self.changed.is_empty() && verdict == self.verdict {
            return Ok(());
        }
        self.verdict = verdict;
        self.changes += 1;
        writeln!(out, "{what}: {verdict}")?;
        for &id in &self.changed {
            let s = m.status(id);
            writeln!(out, "    {}: {s}", self.names[id.index()])?;
            self.previous[id.index()] = s;
        }
        Ok(())
    }

    fn footer(&self, out: &mut impl Write, observations: usize, verdict: &Verdict) -> io::Result<()> {
        let lines = self.changes;
        writeln!(out, "{observations} observations read, {lines} with a change")?;
        writeln!(out, "final: {verdict}")
    }
}
