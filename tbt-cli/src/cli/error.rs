//! The errors of the subcommands, and how they are shown.
//!
//! Every error says which file it concerns and, where the input has
//! positions, the line and column (`FILE:LINE:COLUMN: what`). Errors in a
//! `.tbt` spec are drawn by one renderer, [`render_spec_errors`], for every
//! subcommand: the message, `FILE:LINE:COLUMN`, the offending line and a caret
//! under the offending text. [`Error::report`] prints an error on standard
//! error and gives exit status 2.

use std::fmt;
use std::io::{self, IsTerminal, Write};
use std::path::{Path, PathBuf};
use std::process::ExitCode;

use tbt_core::csv::CsvError;
use tbt_core::syntax::Diagnostics;
use tbt_core::{BuildError, JsonError, ObservationError};

/// An error that stops a subcommand.
#[derive(Debug, thiserror::Error)]
pub enum Error {
    /// Neither a spec nor a JSON tree was given.
    #[error("no spec given (SPEC.tbt or --json TREE.json)")]
    NoInput,
    /// A file could not be read.
    #[error("cannot read {}: {source}", path.display())]
    Read {
        /// The file.
        path: PathBuf,
        /// Why.
        source: io::Error,
    },
    /// The output could not be written.
    #[error("cannot write {what}: {source}")]
    Write {
        /// The file, or "the output" for standard output.
        what: String,
        /// Why.
        source: io::Error,
    },
    /// Errors in a `.tbt` spec (shown with [`render_spec_errors`]).
    #[error("{}", SpecLines { path, diagnostics })]
    Spec {
        /// The spec's file.
        path: PathBuf,
        /// Its text.
        text: String,
        /// The errors, in source order.
        diagnostics: Diagnostics,
    },
    /// A CSV trace that cannot be read.
    #[error("{name}:{source}")]
    Trace {
        /// The trace's name (its path, or `<stdin>`).
        name: String,
        /// What is wrong, with line and column.
        source: CsvError,
    },
    /// A row of a trace that the monitor refuses (time stamps not increasing).
    #[error("{name}:{line}: {source}")]
    Observation {
        /// The trace's name (its path, or `<stdin>`).
        name: String,
        /// The row's line.
        line: usize,
        /// What is wrong.
        source: ObservationError,
    },
    /// A JSON tree that is not valid.
    #[error("{}: {source}", path.display())]
    Json {
        /// The file.
        path: PathBuf,
        /// What is wrong, and where in the document.
        source: Box<JsonError>,
    },
    /// A tree that cannot be exported.
    #[error("{}: {source}", path.display())]
    Export {
        /// The file the tree came from.
        path: PathBuf,
        /// Why.
        source: tbt_uppaal::ExportError,
    },
    /// A spec the checker cannot check (a time bound too large for the
    /// automata, an internal inconsistency).
    #[error("{}: {source}", path.display())]
    Check {
        /// The spec's file.
        path: PathBuf,
        /// Why.
        source: tbt_verify::Error,
    },
    /// `tbt robustness --signal` on a spec whose root is not an action leaf.
    #[error(
        "{}: --signal needs a spec whose root is a single action leaf (a formula); its root is {root} \
         (without --signal, the reward of the tree is computed)",
        path.display()
    )]
    NotALeaf {
        /// The spec's file.
        path: PathBuf,
        /// The root, as `#0 sequence` or `#0 LABEL`.
        root: String,
    },
    /// A JSON world that cannot be read (with line and column).
    #[error("{}:{source}", path.display())]
    World {
        /// The world's file.
        path: PathBuf,
        /// What is wrong, and where.
        source: tbt_verify::WorldError,
    },
    /// A tree the monitor cannot be built for.
    #[error("{}: {source}", path.display())]
    Build {
        /// The spec's file.
        path: PathBuf,
        /// Why.
        source: BuildError,
    },
}

/// The plain form of a spec's errors: one `FILE:LINE:COLUMN: what` per line.
struct SpecLines<'a> {
    path: &'a Path,
    diagnostics: &'a Diagnostics,
}

impl fmt::Display for SpecLines<'_> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        for (i, d) in self.diagnostics.iter().enumerate() {
            if i > 0 {
                f.write_str("\n")?;
            }
            write!(f, "{}:{}:{}: {}", self.path.display(), d.location().line, d.location().column, d.message())?;
        }
        Ok(())
    }
}

impl Error {
    /// Reads a file as text.
    pub fn read(path: &Path) -> Result<String, Error> {
        std::fs::read_to_string(path).map_err(|source| Error::Read { path: path.to_path_buf(), source })
    }

    /// An error of writing to standard output.
    pub fn output(source: io::Error) -> Error {
        Error::Write { what: "the output".into(), source }
    }

    /// The errors of the spec in `path`, whose text is `text`.
    pub fn spec(path: &Path, text: &str, diagnostics: Diagnostics) -> Error {
        Error::Spec { path: path.to_path_buf(), text: text.to_string(), diagnostics }
    }

    /// Prints the error on standard error (a spec's errors with a caret,
    /// others as `error: FILE:LINE:COLUMN: what`); the exit status is 2.
    pub fn report(&self) -> ExitCode {
        let text = match self {
            Error::Spec { path, text, diagnostics } => render_spec_errors(path, text, diagnostics),
            other => format!("error: {other}\n"),
        };
        let _ = io::stderr().lock().write_all(text.as_bytes());
        ExitCode::from(2)
    }
}

/// Renders the errors of a spec with miette: the message, file, line and
/// column, the offending line, and a caret under the offending text. Colour
/// only when standard error is a terminal and `NO_COLOR` is not set.
pub fn render_spec_errors(path: &Path, text: &str, diagnostics: &Diagnostics) -> String {
    use miette::{GraphicalReportHandler, GraphicalTheme, LabeledSpan, MietteDiagnostic, NamedSource, Report};
    let color = io::stderr().is_terminal() && std::env::var_os("NO_COLOR").is_none();
    let theme = if color { GraphicalTheme::ascii() } else { GraphicalTheme::none() };
    let handler = GraphicalReportHandler::new_themed(theme).with_links(false);
    let name = path.display().to_string();
    let mut out = String::new();
    for d in diagnostics.iter() {
        let range = d.location().range.clone();
        let diagnostic = MietteDiagnostic::new(d.message().to_string()).with_label(LabeledSpan::underline(range));
        let report = Report::new(diagnostic).with_source_code(NamedSource::new(name.clone(), text.to_string()));
        if handler.render_report(&mut out, report.as_ref()).is_err() {
            // Formatting into a String fails only if miette does; fall back
            // to the plain form, which loses nothing but the drawing.
            out.push_str(&format!("{}:{}:{}: {}", name, d.location().line, d.location().column, d.message()));
        }
        if !out.ends_with('\n') {
            out.push('\n');
        }
    }
    out
}

impl Error {
    /// The exit status of a command that ended with `result`: success, also
    /// when the reader of the output has gone (`| head`: nothing more to
    /// say); otherwise the error, reported.
    pub fn exit(result: Result<(), Error>) -> ExitCode {
        match result {
            Ok(()) => ExitCode::SUCCESS,
            Err(Error::Write { source, .. }) if source.kind() == io::ErrorKind::BrokenPipe => ExitCode::SUCCESS,
            Err(e) => e.report(),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn spec_errors_draw_a_caret_and_have_a_plain_form() {
        let text = "spec S {\n    prop p = x;\n    eventually[5, 1] p;\n}\n";
        let diagnostics = tbt_core::syntax::parse_text(text).unwrap_err();
        let path = Path::new("dir/bad.tbt");
        let drawn = render_spec_errors(path, text, &diagnostics);
        assert!(drawn.contains("interval is reversed"), "{drawn}");
        assert!(drawn.contains("[dir/bad.tbt:3:15]"), "{drawn}");
        assert!(drawn.contains(" 3 |     eventually[5, 1] p;"), "{drawn}");
        assert!(drawn.contains("              ^^^^^^"), "{drawn}");
        let plain = Error::spec(path, text, diagnostics).to_string();
        assert!(plain.starts_with("dir/bad.tbt:3:15: interval is reversed"), "{plain}");
    }
}
