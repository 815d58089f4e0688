//! `tbt export`: a spec as UPPAAL XML, TChecker `.tck` or Graphviz DOT.
//!
//! The tree comes from a `.tbt` file (or, with `--json`, from a tree in the
//! JSON form of INTERCHANGE.md). The exported network is the tree's automata
//! with a free environment (any valuation at any time), so that a model
//! checker can ask whether the spec can succeed or fail at all.
//!
//! With `--world WORLD.json` (a world of INTERCHANGE.md, and a `.tbt` spec
//! whose props are evaluated on its states as `tbt synth` does) the
//! environment is the world instead
//! ([`tbt_core::automata::add_world_environment`]): the world's state in a
//! bounded integer variable, an edge per transition that waits exactly its
//! duration on a clock, sets the state and the props to the target's values
//! and broadcasts the observation. `E<>
//! success` then asks what `tbt synth` answers. The time unit must make every
//! bound and every duration a whole number of ticks; without `--time-unit`
//! the first of 1, 0.1, 0.01, 0.001 that does is used. Errors go to
//! standard error with the file they come from (errors in a `.tbt` spec with
//! line, column and a caret, as in `tbt monitor`); the exit status is then 2.

use std::fs;
use std::io::{self, Write};
use std::path::{Path, PathBuf};
use std::process::ExitCode;

use tbt_core::Tree;

use super::error::Error;

/// Arguments of `tbt export`.
#[derive(Clone, clap::Args)]
pub struct Args {
    /// The `.tbt` spec to export.
    #[arg(value_name = "SPEC.tbt", required_unless_present = "json", conflicts_with = "json")]
    spec: Option<PathBuf>,
    /// Read the tree from a JSON file (the tree form of INTERCHANGE.md) instead of a `.tbt` spec.
    #[arg(long, value_name = "TREE.json")]
    json: Option<PathBuf>,
    /// The output format: `dot` draws the tree and the network, `dot-tree` the tree alone.
    #[arg(long, value_enum)]
    format: Format,
    /// The time unit U: clock constants are ticks of U, and every time bound must be an integer
    /// multiple of U. Default: the first of 1, 0.1, 0.01, 0.001 that fits every bound.
    #[arg(long, value_name = "U")]
    time_unit: Option<f64>,
    /// Write the output to FILE instead of standard output.
    #[arg(short = 'o', long = "output", value_name = "FILE")]
    output: Option<PathBuf>,
    /// The environment that plays observations: `free` makes any observation at any time,
    /// forever; `finish` may also end the trace after any observation.
    #[arg(long, value_enum, default_value_t = Env::Free, conflicts_with = "world")]
    environment: Env,
    /// Use a world (the JSON of INTERCHANGE.md) as the environment: its runs are the traces, the
    /// spec's props evaluated on its states (as `tbt synth` does). Needs a `.tbt` spec.
    #[arg(long, value_name = "WORLD.json", conflicts_with = "json")]
    world: Option<PathBuf>,
}

/// The environments of `tbt export`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
enum Env {
    /// Any valuation at any time, forever.
    Free,
    /// Any valuation at any time, and the trace may end after any observation.
    Finish,
}

/// The output formats of `tbt export`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
enum Format {
    /// UPPAAL XML (flat-1_6) with queries.
    Uppaal,
    /// TChecker's `.tck` file format.
    Tchecker,
    /// Graphviz DOT of the tree and of the network.
    Dot,
    /// Graphviz DOT of the tree only (any tree, also outside the automata fragment).
    DotTree,
}

/// Runs `tbt export`.
pub fn run(args: Args) -> ExitCode {
    Error::exit(export(&args))
}

/// Exports the spec to the output (or says why not, with the file it
/// concerns). UPPAAL and TChecker documents are streamed to the output as
/// they are printed; the output file is created when the first chunk is
/// written, after every check of the network passed, so a failed export
/// leaves an existing file as it was.
fn export(args: &Args) -> Result<(), Error> {
    let (tree, name, source) = read_tree(args)?;
    let context = |e: tbt_uppaal::ExportError| Error::Export { path: source.clone(), source: e };
    if args.format == Format::DotTree {
        let dot = tbt_uppaal::dot::tree_to_dot(&tree);
        return write_output(args.output.as_deref(), |out| out.write_all(dot.as_bytes()).map_err(Into::into), context);
    }
    let nta = match &args.world {
        Some(world) => world_network(args, &tree, world, &source)?,
        None => {
            let env = match args.environment {
                Env::Free => tbt_uppaal::Environment::Free,
                Env::Finish => tbt_uppaal::Environment::FreeWithFinish,
            };
            tbt_uppaal::network_with(&tree, args.time_unit, env).map_err(context)?
        }
    };
    let print = |out: &mut dyn Write| -> Result<(), Failure> {
        match args.format {
            Format::Uppaal => tbt_uppaal::uppaal::write_xml(&nta, out)?,
            Format::Tchecker => tbt_uppaal::tchecker::write_tck(&nta, &name, out)?,
            Format::Dot => out.write_all(tbt_uppaal::dot::to_dot(&tree, &nta)?.as_bytes())?,
            Format::DotTree => unreachable!("handled above"),
        }
        Ok(())
    };
    write_output(args.output.as_deref(), print, context)?;
    // The process exits next: freeing the network and the tree one
    // allocation at a time (some 10^5 of them for a spec of 10^4 leaves)
    // would only delay the exit.
    std::mem::forget(nta);
    std::mem::forget(tree);
    Ok(())
}

/// Why printing to the output stopped.
enum Failure {
    /// The network cannot be exported.
    Export(tbt_uppaal::ExportError),
    /// The output refused a write.
    Io(io::Error),
}

impl From<tbt_uppaal::ExportError> for Failure {
    fn from(e: tbt_uppaal::ExportError) -> Self {
        Failure::Export(e)
    }
}

impl From<io::Error> for Failure {
    fn from(e: io::Error) -> Self {
        Failure::Io(e)
    }
}

/// Runs `print` on the output (the file, else standard output), then
/// flushes it. An error of the output is reported as the output's, with its
/// cause, even when it reaches `print` as an [`tbt_uppaal::ExportError`];
/// any other export error as `context` says.
fn write_output(
    output: Option<&Path>,
    print: impl FnOnce(&mut dyn Write) -> Result<(), Failure>,
    context: impl FnOnce(tbt_uppaal::ExportError) -> Error,
) -> Result<(), Error> {
    let what = output.map_or_else(|| "the output".to_string(), |p| p.display().to_string());
    let mut sink = Sink { target: Target::Unopened(output), error: None };
    let printed = print(&mut sink).and_then(|()| sink.flush().map_err(Failure::Io));
    match (printed, sink.error) {
        (Ok(()), _) => Ok(()),
        (Err(_), Some(source)) | (Err(Failure::Io(source)), None) => Err(Error::Write { what, source }),
        (Err(Failure::Export(source)), None) => Err(context(source)),
    }
}

/// The output of `tbt export`: a file created at the first write, or
/// standard output; it keeps the first error it met, with its cause.
struct Sink<'p> {
    target: Target<'p>,
    error: Option<io::Error>,
}

enum Target<'p> {
    Unopened(Option<&'p Path>),
    File(fs::File),
    Stdout(io::StdoutLock<'static>),
}

impl Sink<'_> {
    fn writer(&mut self) -> io::Result<&mut dyn Write> {
        if let Target::Unopened(output) = self.target {
            self.target = match output {
                Some(path) => Target::File(fs::File::create(path)?),
                None => Target::Stdout(io::stdout().lock()),
            };
        }
        Ok(match &mut self.target {
            Target::File(f) => f,
            Target::Stdout(s) => s,
            Target::Unopened(_) => unreachable!("opened above"),
        })
    }

    /// Keeps `e` (the first error only) and passes it on.
    fn keep<T>(&mut self, r: io::Result<T>) -> io::Result<T> {
        r.inspect_err(|e| {
            if self.error.is_none() {
                self.error = Some(io::Error::new(e.kind(), e.to_string()));
            }
        })
    }
}

impl Write for Sink<'_> {
    fn write(&mut self, buf: &[u8]) -> io::Result<usize> {
        let r = self.writer().and_then(|w| w.write(buf));
        self.keep(r)
    }

    fn write_all(&mut self, buf: &[u8]) -> io::Result<()> {
        let r = self.writer().and_then(|w| w.write_all(buf));
        self.keep(r)
    }

    fn flush(&mut self) -> io::Result<()> {
        // An export that wrote nothing still makes its (empty) file.
        let r = self.writer().and_then(|w| w.flush());
        self.keep(r)
    }
}

/// The tree's automata with the world of `path` as their environment, in
/// the time unit given, else the first default unit that fits every bound
/// and every duration.
fn world_network(args: &Args, tree: &Tree, path: &Path, spec_path: &Path) -> Result<tbt_core::automata::Nta, Error> {
    let world_text = Error::read(path)?;
    let world = tbt_verify::JsonWorld::parse(&world_text)
        .map_err(|source| Error::World { path: path.to_path_buf(), source })?;
    let text = Error::read(spec_path)?;
    let spec = tbt_core::syntax::parse_text(&text).map_err(|d| Error::spec(spec_path, &text, d))?;
    let rows = spec.bind(world.signals()).map_err(|d| Error::spec(spec_path, &text, d))?;
    let valuations = world
        .valuations(&rows, tree.props())
        .map_err(|e| Error::Check { path: spec_path.to_path_buf(), source: tbt_verify::Error::Props(e) })?;
    let units = match args.time_unit {
        Some(u) => vec![u],
        None => tbt_uppaal::DEFAULT_TIME_UNITS.to_vec(),
    };
    let mut last = None;
    for u in units {
        let attempt = tbt_uppaal::network_with(tree, Some(u), tbt_uppaal::Environment::None).and_then(|mut nta| {
            tbt_core::automata::add_world_environment(
                &mut nta,
                world.initial_state(),
                &valuations,
                world.transitions(),
            )?;
            Ok(nta)
        });
        match attempt {
            Ok(nta) => return Ok(nta),
            Err(e) => last = Some(e),
        }
    }
    let source = last.expect("at least one time unit is tried");
    // A duration names its transition: the world is at fault; else the spec.
    let at_fault = if source.to_string().contains("transition ") { path } else { spec_path };
    Err(Error::Export { path: at_fault.to_path_buf(), source })
}

/// The tree, a system name for it, and the file it came from.
fn read_tree(args: &Args) -> Result<(Tree, String, PathBuf), Error> {
    if let Some(path) = &args.json {
        let text = Error::read(path)?;
        let tree = tbt_core::interchange::parse_tree(&text)
            .map_err(|e| Error::Json { path: path.clone(), source: Box::new(e) })?;
        return Ok((tree, tbt_uppaal::tchecker::system_name(file_stem(path)), path.clone()));
    }
    let path = args.spec.as_ref().ok_or(Error::NoInput)?;
    let text = Error::read(path)?;
    let spec = tbt_core::syntax::parse_text(&text).map_err(|d| Error::spec(path, &text, d))?;
    let read = (spec.tree().clone(), tbt_uppaal::tchecker::system_name(spec.name()), path.clone());
    // Not freed, as the tree and network are not (see `export`).
    std::mem::forget(spec);
    Ok(read)
}

fn file_stem(path: &Path) -> &str {
    path.file_stem().and_then(|s| s.to_str()).unwrap_or("tbt")
}

#[cfg(test)]
mod tests {
    use super::*;

    fn args(spec: Option<&Path>, json: Option<&Path>, format: Format, unit: Option<f64>) -> Args {
        Args {
            spec: spec.map(Path::to_path_buf),
            json: json.map(Path::to_path_buf),
            format,
            time_unit: unit,
            output: None,
            environment: Env::Free,
            world: None,
        }
    }

    fn temp(name: &str, text: &str) -> PathBuf {
        let dir = std::env::temp_dir().join(format!("tbt-export-test-{}", std::process::id()));
        fs::create_dir_all(&dir).unwrap();
        let p = dir.join(name);
        fs::write(&p, text).unwrap();
        p
    }

    /// What `tbt export` writes for `args`, read back from its output file.
    fn exported(args: &Args) -> Result<String, Error> {
        static NEXT: std::sync::atomic::AtomicUsize = std::sync::atomic::AtomicUsize::new(0);
        let n = NEXT.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
        let out = temp(&format!("out-{n}"), "");
        fs::remove_file(&out).unwrap();
        let args = Args { output: Some(out.clone()), ..args.clone() };
        export(&args)?;
        Ok(fs::read_to_string(&out).unwrap())
    }

    const SPEC: &str = "spec Reach { prop at_a = x > 1; reach_a: eventually[0, 2.5] at_a; }";

    #[test]
    fn exports_a_spec_in_every_format() {
        let p = temp("reach.tbt", SPEC);
        let xml = exported(&args(Some(&p), None, Format::Uppaal, None)).unwrap();
        assert!(xml.contains("<formula>E&lt;&gt; reach_a.success</formula>"), "{xml}");
        // 2.5 is 25 ticks of the default unit 0.1.
        assert!(xml.contains("x_reach_a &lt;= 25") || xml.contains("x_reach_a &lt; 25"), "{xml}");
        let tck = exported(&args(Some(&p), None, Format::Tchecker, None)).unwrap();
        assert!(tck.contains("system:Reach\n"), "{tck}");
        let mut finish = args(Some(&p), None, Format::Tchecker, None);
        finish.environment = Env::Finish;
        let tck = exported(&finish).unwrap();
        assert!(tck.lines().any(|l| l.starts_with("sync:env@close_send:")), "{tck}");
        let dot = exported(&args(Some(&p), None, Format::Dot, Some(0.5))).unwrap();
        assert!(dot.starts_with("digraph tbt {") && dot.matches("digraph").count() == 1, "{dot}");
        assert!(dot.contains("\"cluster_tree\"") && dot.contains("\"cluster_network\""), "{dot}");
    }

    #[test]
    fn a_bound_off_the_time_unit_is_an_error_naming_it() {
        let p = temp("reach2.tbt", SPEC);
        let e = exported(&args(Some(&p), None, Format::Uppaal, Some(1.0))).unwrap_err().to_string();
        assert!(e.starts_with(&format!("{}: ", p.display())), "{e}");
        assert!(e.contains("2.5") && e.contains("time unit 1"), "{e}");
    }

    #[test]
    fn parse_errors_name_the_file_and_position() {
        let p = temp("bad.tbt", "spec S { prop p = x; eventually[5, 1] p; }");
        let e = exported(&args(Some(&p), None, Format::Uppaal, None)).unwrap_err().to_string();
        assert!(e.starts_with(&format!("{}:1:", p.display())) && e.contains(": interval is reversed"), "{e}");
        let missing = Path::new("/nonexistent/spec.tbt");
        assert!(
            exported(&args(Some(missing), None, Format::Uppaal, None)).unwrap_err().to_string().contains("cannot read")
        );
    }

    #[test]
    fn a_failed_export_leaves_the_output_file_as_it_was() {
        let p = temp("fg2.tbt", "spec S { prop p = x; hold: eventually[0, 5] always[0.5, 1] p; }");
        let out = temp("kept.xml", "an earlier export");
        let args = Args { output: Some(out.clone()), ..args(Some(&p), None, Format::Uppaal, None) };
        let e = export(&args).unwrap_err().to_string();
        assert!(e.starts_with(&format!("{}: ", p.display())) && e.contains("always[0.5, 1] p"), "{e}");
        assert_eq!(fs::read_to_string(&out).unwrap(), "an earlier export");
    }

    #[test]
    fn an_output_that_cannot_be_written_is_named_with_its_cause() {
        let p = temp("reach3.tbt", SPEC);
        let dir = temp("a-file", "");
        let out = dir.join("x.xml");
        let args = Args { output: Some(out.clone()), ..args(Some(&p), None, Format::Uppaal, None) };
        let e = export(&args).unwrap_err().to_string();
        assert!(e.starts_with(&format!("cannot write {}: ", out.display())), "{e}");
    }

    #[test]
    fn trees_outside_the_fragment_still_draw() {
        let p = temp("fg.tbt", "spec S { prop p = x; hold: eventually[0, 5] always[0.5, 1] p; }");
        let e = exported(&args(Some(&p), None, Format::Tchecker, None)).unwrap_err().to_string();
        assert!(e.contains("eventually[0, 5] always[0.5, 1] p"), "{e}");
        let dot = exported(&args(Some(&p), None, Format::DotTree, None)).unwrap();
        assert!(dot.contains("eventually[0, 5] always[0.5, 1] p"), "{dot}");
    }

    #[test]
    fn exports_a_json_tree() {
        let p = temp(
            "two-step.json",
            r#"{"seq": [{"action": {"ev": {"a": 0, "b": 3, "f": {"p": "a"}}}, "label": "first"},
                        {"cond": {"p": "b"}, "label": "second"}], "label": "both"}"#,
        );
        let tck = exported(&args(None, Some(&p), Format::Tchecker, Some(1.0))).unwrap();
        assert!(tck.contains("system:two_step\n"), "{tck}");
        assert!(tck.contains("location:both:success{labels:success}"), "{tck}");
        let bad = temp("bad.json", r#"{"seq": []}"#);
        let e = exported(&args(None, Some(&bad), Format::Tchecker, None)).unwrap_err().to_string();
        assert!(e.starts_with(&format!("{}: ", bad.display())), "{e}");
    }
}
