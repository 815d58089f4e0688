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
///
/// The text is shared by every report and indexed by line once
/// ([`Lines`]), so the work per error is that of the lines it shows: a
/// generated spec with an error on each of its 10^4 lines is parsed and
/// drawn in 0.4 s, where handing miette the whole text for each error
/// (which rescans and copies it every time) took 18 s. Each error is drawn
/// as it is ([`Drawn`]), without a `miette::Report` around it.
pub fn render_spec_errors(path: &Path, text: &str, diagnostics: &Diagnostics) -> String {
    let color = io::stderr().is_terminal() && std::env::var_os("NO_COLOR").is_none();
    let theme = if color { miette::GraphicalTheme::ascii() } else { miette::GraphicalTheme::none() };
    render_themed(path, text, diagnostics, theme)
}

/// [`render_spec_errors`] in the colours of `theme`.
fn render_themed(path: &Path, text: &str, diagnostics: &Diagnostics, theme: miette::GraphicalTheme) -> String {
    let handler = miette::GraphicalReportHandler::new_themed(theme).with_links(false);
    let name = path.display().to_string();
    let lines = Lines::new(&name, text);
    let mut out = String::new();
    for d in diagnostics.iter() {
        let drawn = Drawn { message: d.message(), range: d.location().range.clone(), lines: &lines };
        if handler.render_report(&mut out, &drawn).is_err() {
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

/// One spec error as miette draws it: the message, its span underlined,
/// and the spec's lines. Handed to the renderer as it is, not through a
/// `miette::Report`, which sets up a handler of its own for each error
/// (reading the environment to choose colours, every time).
#[derive(Debug)]
struct Drawn<'a> {
    message: &'a str,
    range: std::ops::Range<usize>,
    lines: &'a Lines<'a>,
}

impl std::fmt::Display for Drawn<'_> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.message)
    }
}

impl std::error::Error for Drawn<'_> {}

impl miette::Diagnostic for Drawn<'_> {
    fn source_code(&self) -> Option<&dyn miette::SourceCode> {
        Some(self.lines)
    }

    fn labels(&self) -> Option<Box<dyn Iterator<Item = miette::LabeledSpan> + '_>> {
        Some(Box::new(std::iter::once(miette::LabeledSpan::underline(self.range.clone()))))
    }
}

/// A spec's text for miette, borrowed by every report, with the offset at
/// which each line starts: a span is read from the lines around it alone.
#[derive(Debug)]
struct Lines<'t> {
    /// The file's name, as the reports show it.
    name: &'t str,
    /// The whole text.
    text: &'t str,
    /// The byte offset of each line's start, the first being 0. A line
    /// ends at `\n`, `\r\n` or a lone `\r`, as miette counts them.
    starts: Vec<usize>,
}

impl<'t> Lines<'t> {
    fn new(name: &'t str, text: &'t str) -> Lines<'t> {
        let bytes = text.as_bytes();
        let mut starts = vec![0];
        for (i, &b) in bytes.iter().enumerate() {
            if b == b'\n' || (b == b'\r' && bytes.get(i + 1) != Some(&b'\n')) {
                starts.push(i + 1);
            }
        }
        Lines { name, text, starts }
    }

    /// The line (0-based) that holds byte `offset`.
    fn line_of(&self, offset: usize) -> usize {
        self.starts.partition_point(|&s| s <= offset).saturating_sub(1)
    }
}

impl miette::SourceCode for Lines<'_> {
    fn read_span<'a>(
        &'a self,
        span: &miette::SourceSpan,
        context_lines_before: usize,
        context_lines_after: usize,
    ) -> Result<Box<dyn miette::SpanContents<'a> + 'a>, miette::MietteError> {
        let (offset, len) = (span.offset(), span.len());
        if offset + len > self.text.len() {
            return Err(miette::MietteError::OutOfBounds);
        }
        // The window: whole lines, from `context_lines_before` above the
        // span's first line to `context_lines_after` below its last.
        let first = self.line_of(offset).saturating_sub(context_lines_before);
        let last = self.line_of((offset + len).saturating_sub(1).max(offset)) + context_lines_after;
        let start = self.starts[first];
        let end = self.starts.get(last + 1).copied().unwrap_or(self.text.len());
        let window = &self.text.as_bytes()[start..end];
        let local = miette::SourceSpan::from((offset - start, len));
        let inner = <[u8] as miette::SourceCode>::read_span(window, &local, context_lines_before, context_lines_after)?;
        Ok(Box::new(miette::MietteSpanContents::new_named(
            self.name.to_string(),
            inner.data(),
            miette::SourceSpan::from((inner.span().offset() + start, inner.span().len())),
            inner.line() + first,
            inner.column(),
            inner.line_count(),
        )))
    }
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
        let drawn = render_themed(path, text, &diagnostics, miette::GraphicalTheme::none());
        assert!(drawn.contains("interval is reversed"), "{drawn}");
        assert!(drawn.contains("[dir/bad.tbt:3:15]"), "{drawn}");
        assert!(drawn.contains(" 3 |     eventually[5, 1] p;"), "{drawn}");
        assert!(drawn.contains("              ^^^^^^"), "{drawn}");
        let plain = Error::spec(path, text, diagnostics).to_string();
        assert!(plain.starts_with("dir/bad.tbt:3:15: interval is reversed"), "{plain}");
    }

    /// What miette draws from the whole text, as the reports did before
    /// they read the lines around each span alone.
    fn drawn_from_whole_text(path: &Path, text: &str, diagnostics: &Diagnostics) -> String {
        use miette::{GraphicalReportHandler, GraphicalTheme, LabeledSpan, MietteDiagnostic, NamedSource, Report};
        let handler = GraphicalReportHandler::new_themed(GraphicalTheme::none()).with_links(false);
        let mut out = String::new();
        for d in diagnostics.iter() {
            let label = LabeledSpan::underline(d.location().range.clone());
            let report = Report::new(MietteDiagnostic::new(d.message().to_string()).with_label(label))
                .with_source_code(NamedSource::new(path.display().to_string(), text.to_string()));
            handler.render_report(&mut out, report.as_ref()).unwrap();
            if !out.ends_with('\n') {
                out.push('\n');
            }
        }
        out
    }

    #[test]
    fn the_lines_around_a_span_draw_what_the_whole_text_draws() {
        let texts = [
            // Errors on the first line, inside, and on the last line with no newline after it.
            "spec S { prop p = x; eventually[5, 1] p;\n    prop q = ;\n    always[2, 1] p;\n}",
            // CRLF line ends, a lone CR, and an error spanning lines.
            "spec S {\r\n    prop p = x;\r\n\r    eventually[5,\r\n 1] p;\r\n    prop p = y;\r\n}\r\n",
            "spec S {\n    prop p = x;\n    eventually[5, 1] p;\n    prop q = x +;\n    q2: sequence { p; }\n}\n",
            "\n\n\nspec",
        ];
        for text in texts {
            let diagnostics = tbt_core::syntax::parse_text(text).unwrap_err();
            let path = Path::new("dir/bad.tbt");
            let want = drawn_from_whole_text(path, text, &diagnostics);
            let drawn = render_themed(path, text, &diagnostics, miette::GraphicalTheme::none());
            assert_eq!(drawn, want, "{text:?}");
        }
    }

    #[test]
    fn errors_far_down_a_long_spec_render_with_their_own_lines() {
        let mut text = String::from("spec S {\n");
        for i in 0..2_000 {
            text.push_str(&format!("    prop p{i} = |s| s.v > {i};\n"));
        }
        text.push_str("    eventually[0, 1] p0;\n}\n");
        let diagnostics = tbt_core::syntax::parse_text(&text).unwrap_err();
        assert_eq!(diagnostics.iter().count(), 2_000);
        let drawn = render_themed(Path::new("big.tbt"), &text, &diagnostics, miette::GraphicalTheme::none());
        assert!(drawn.contains("[big.tbt:2001:18]"), "{}", &drawn[drawn.len() - 600..]);
        assert!(drawn.contains(" 2001 |     prop p1999 = |s| s.v > 1999;"));
        assert!(drawn.contains("[big.tbt:2:15]"));
    }
}
