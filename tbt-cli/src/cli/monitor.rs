//! `tbt monitor SPEC.tbt TRACE.csv [--json] [--finish]`: a `.tbt` spec over a
//! CSV trace (INTERCHANGE.md).
//!
//! The trace's header is `t,SIGNAL,…`; each row is one observation, its
//! values numbers or `true`/`false`. Errors in the spec are printed with file,
//! line, column and a caret under the offending text; every error in the input
//! gives exit status 2.

use std::io::{IsTerminal, Write};
use std::path::{Path, PathBuf};
use std::process::ExitCode;

use tbt_core::Snapshot;
use tbt_core::syntax::{Diagnostics, TextSpec, parse_text};
use tbt_core::{Monitor, NodeId, NodeStatus, Tree};

/// Arguments of `tbt monitor`.
#[derive(clap::Args)]
pub struct Args {
    /// The spec: a `.tbt` file holding one `spec NAME { … }`.
    pub spec: PathBuf,
    /// The trace: CSV with the header `t,SIGNAL,…`, values numbers or `true`/`false`.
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
    match monitor(&args) {
        Ok(()) => ExitCode::SUCCESS,
        Err(msg) => {
            let mut err = std::io::stderr().lock();
            let _ = err.write_all(msg.as_bytes());
            if !msg.ends_with('\n') {
                let _ = err.write_all(b"\n");
            }
            ExitCode::from(2)
        }
    }
}

fn read(path: &Path) -> Result<String, String> {
    std::fs::read_to_string(path).map_err(|e| format!("error: cannot read {}: {e}", path.display()))
}

fn monitor(args: &Args) -> Result<(), String> {
    let spec_src = read(&args.spec)?;
    let spec = parse_text(&spec_src).map_err(|d| render(&args.spec, &spec_src, &d))?;
    let trace_src = read(&args.trace)?;
    let trace = Csv::parse(&trace_src).map_err(|e| format!("error: {}:{e}", args.trace.display()))?;
    let props = spec.bind(&trace.signals).map_err(|d| render(&args.spec, &spec_src, &d))?;
    let mut m = Monitor::new(spec.tree().clone(), props).map_err(|e| format!("error: {e}"))?;

    let stdout = std::io::stdout();
    let mut out = std::io::BufWriter::new(stdout.lock());
    let mut timeline = Timeline::new(&spec, &args.trace);
    if !args.json {
        timeline.header(&mut out);
    }
    for (k, row) in trace.rows.iter().enumerate() {
        let v = m.step(row.t, &row.values).map_err(|e| format!("error: {}:{}: {e}", args.trace.display(), row.line))?;
        if args.json {
            let line = StepLine { k, t: row.t, verdict: v.value, decided_at: v.at };
            let _ = writeln!(out, "{}", serde_json::to_string(&line).expect("serializable"));
        } else {
            timeline.step(&mut out, &format!("k={k} t={}", row.t), &m);
        }
    }
    let last = Snapshot { verdict: m.verdict(), status: Some(m.statuses()) };
    let finish = args.finish.then(|| {
        m.finish();
        Snapshot { verdict: m.verdict(), status: Some(m.statuses()) }
    });
    if args.json {
        let line = FinalLine { last: &last, finish: finish.as_ref() };
        let _ = writeln!(out, "{}", serde_json::to_string(&line).expect("serializable"));
    } else {
        let _ = writeln!(out, "final: {}", last.verdict);
        if finish.is_some() {
            timeline.step(&mut out, "finish", &m);
            let _ = writeln!(out, "after finish: {}", m.verdict());
        }
    }
    out.flush().map_err(|e| format!("error: cannot write the output: {e}"))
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

/// Renders the errors of a spec with miette: file, line, column, and a caret
/// under the offending text.
pub(crate) fn render(path: &Path, src: &str, diags: &Diagnostics) -> String {
    use miette::{GraphicalReportHandler, GraphicalTheme, LabeledSpan, MietteDiagnostic, NamedSource, Report};
    let color = std::io::stderr().is_terminal() && std::env::var_os("NO_COLOR").is_none();
    let theme = if color { GraphicalTheme::ascii() } else { GraphicalTheme::none() };
    let handler = GraphicalReportHandler::new_themed(theme).with_links(false);
    let name = path.display().to_string();
    let mut out = String::new();
    for d in diags.iter() {
        let l = d.location();
        let diag = MietteDiagnostic::new(d.message()).with_label(LabeledSpan::underline(l.range.clone()));
        let report = Report::new(diag).with_source_code(NamedSource::new(name.clone(), src.to_string()));
        let _ = handler.render_report(&mut out, report.as_ref());
        if !out.ends_with('\n') {
            out.push('\n');
        }
    }
    out
}

/// The human timeline: after each observation, the root's verdict and the
/// statuses that changed.
struct Timeline {
    names: Vec<String>,
    previous: Vec<NodeStatus>,
    spec: String,
    trace: String,
}

fn node_name(tree: &Tree, id: NodeId) -> String {
    let n = tree.node(id);
    match n.label() {
        Some(l) => format!("#{} {l}", id.0),
        None => format!("#{} {}", id.0, n.kind().keyword()),
    }
}

impl Timeline {
    fn new(spec: &TextSpec, trace: &Path) -> Timeline {
        let tree = spec.tree();
        Timeline {
            names: tree.ids().map(|id| node_name(tree, id)).collect(),
            previous: vec![NodeStatus::Idle; tree.len()],
            spec: spec.name().to_string(),
            trace: trace.display().to_string(),
        }
    }

    fn header(&self, out: &mut impl Write) {
        let _ = writeln!(out, "spec {} over {} ({} nodes)", self.spec, self.trace, self.names.len());
    }

    fn step<S: ?Sized>(&mut self, out: &mut impl Write, what: &str, m: &Monitor<S>) {
        let _ = writeln!(out, "{what}: {}", m.verdict());
        for (i, s) in m.statuses().into_iter().enumerate() {
            if s != self.previous[i] {
                let _ = writeln!(out, "    {}: {s}", self.names[i]);
                self.previous[i] = s;
            }
        }
    }
}

/// One row of the trace.
struct Row {
    line: usize,
    t: f64,
    values: Vec<f64>,
}

/// A CSV trace: `t,SIGNAL,…`, then one row per observation.
struct Csv {
    signals: Vec<String>,
    rows: Vec<Row>,
}

/// Splits a line into trimmed fields with their 1-based character columns
/// (a field may be wrapped in double quotes).
fn fields(line: &str) -> Vec<(usize, &str)> {
    let mut out = Vec::new();
    let mut col = 1;
    for f in line.split(',') {
        let lead = f.chars().take_while(|c| c.is_whitespace()).count();
        let v = f.trim();
        let v = v.strip_prefix('"').and_then(|v| v.strip_suffix('"')).unwrap_or(v);
        out.push((col + lead, v));
        col += f.chars().count() + 1;
    }
    out
}

impl Csv {
    fn parse(src: &str) -> Result<Csv, String> {
        let mut lines = src.lines().enumerate().map(|(i, l)| (i + 1, l)).filter(|(_, l)| !l.trim().is_empty());
        let Some((hline, header)) = lines.next() else {
            return Err("1:1: empty trace: expected a header `t,SIGNAL,…`".into());
        };
        let header = fields(header);
        match header.first() {
            Some((_, "t")) => {}
            Some((c, other)) => return Err(format!("{hline}:{c}: the first column must be `t`, found `{other}`")),
            None => unreachable!("split yields at least one field"),
        }
        let mut signals: Vec<String> = Vec::new();
        for &(c, name) in &header[1..] {
            if name.is_empty() {
                return Err(format!("{hline}:{c}: empty column name"));
            }
            if name == "t" || signals.iter().any(|s| s == name) {
                return Err(format!("{hline}:{c}: duplicate column `{name}`"));
            }
            signals.push(name.to_string());
        }
        let mut rows = Vec::new();
        for (n, line) in lines {
            let fs = fields(line);
            if fs.len() != header.len() {
                return Err(format!("{n}:1: expected {} fields (as in the header), found {}", header.len(), fs.len()));
            }
            let value = |(c, v): (usize, &str), name: &str| -> Result<f64, String> {
                match v {
                    "true" => Ok(1.0),
                    "false" => Ok(0.0),
                    _ => v.parse::<f64>().map_err(|_| {
                        format!("{n}:{c}: column `{name}`: expected a number or `true`/`false`, found `{v}`")
                    }),
                }
            };
            let t = match fs[0].1 {
                "true" | "false" => {
                    return Err(format!(
                        "{n}:{}: column `t`: expected a time stamp (a number), found `{}`",
                        fs[0].0, fs[0].1
                    ));
                }
                _ => value(fs[0], "t")?,
            };
            let values =
                fs[1..].iter().zip(&signals).map(|(&f, name)| value(f, name)).collect::<Result<Vec<_>, _>>()?;
            rows.push(Row { line: n, t, values });
        }
        Ok(Csv { signals, rows })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn csv_rows_and_errors() {
        let c = Csv::parse("t, x ,ok\n0,1.5,true\n\n1,-2,false\n").unwrap();
        assert_eq!(c.signals, ["x", "ok"]);
        assert_eq!(c.rows.len(), 2);
        assert_eq!((c.rows[1].line, c.rows[1].t), (4, 1.0));
        assert_eq!(c.rows[0].values, [1.5, 1.0]);
        assert_eq!(
            Csv::parse("t,x\n0,abc\n").err().unwrap(),
            "2:3: column `x`: expected a number or `true`/`false`, found `abc`"
        );
        assert_eq!(Csv::parse("x,t\n").err().unwrap(), "1:1: the first column must be `t`, found `x`");
        assert_eq!(Csv::parse("t,x\n0\n").err().unwrap(), "2:1: expected 2 fields (as in the header), found 1");
        assert_eq!(Csv::parse("t,x,x\n").err().unwrap(), "1:5: duplicate column `x`");
    }
}
