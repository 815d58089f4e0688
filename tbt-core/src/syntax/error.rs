//! The errors of a source text: what kind of mistake ([`DiagnosticKind`]),
//! where ([`Location`]), and a message that says what was expected.
//!
//! Inside the parser an error is a [`syn::Error`] (so that `tbt!` reports it
//! at the user's tokens) with its kind beside it; [`Diagnostics`] are what
//! the text entry points return, with byte offsets, lines and columns instead
//! of spans.

use std::fmt;
use std::ops::Range;

use proc_macro2::{Punct, Spacing, Span, TokenStream, TokenTree};

use crate::formula::IntervalError;
use crate::tree::TreeErrorKind;

/// What kind of mistake a [`Diagnostic`] reports (its message says more).
#[derive(Clone, Debug, PartialEq)]
#[non_exhaustive]
pub enum DiagnosticKind {
    /// The text is not made of tokens: an unterminated string or comment, an
    /// unbalanced bracket, a character that is no token of the grammar.
    Lex,
    /// The tokens do not follow the grammar; the message says what was
    /// expected there.
    Syntax,
    /// Nodes, formulas, brackets or prefix operators nested deeper than
    /// [`NEST_LIMIT`](super::NEST_LIMIT).
    NestLimit,
    /// A temporal operator without an interval (`eventually p`): every
    /// operator of the grammar is bounded.
    Unbounded,
    /// Where the grammar takes a number (a bound, a count, a constant's
    /// value), what is written is not one, or not a whole number, or too large.
    Number,
    /// An interval `[a, b]` that is not `0 <= a < b < inf`
    /// ([`Interval::new`](crate::Interval::new) refuses it).
    Interval(IntervalError),
    /// A rule of the tree is broken ([`Tree::validate_all`](crate::Tree::validate_all)
    /// reports it).
    Tree(TreeErrorKind),
    /// A formula uses a prop that the spec does not declare.
    UnknownProp,
    /// A bound names a constant that the `.tbt` file does not declare.
    UnknownConstant,
    /// A prop reads a signal that the trace has no column for
    /// ([`TextSpec::bind`](super::TextSpec::bind)).
    UnknownSignal,
    /// A `.tbt` prop's expression uses what expressions over signals do not
    /// have (an operator, a function, a literal, a path).
    PropExpression,
    /// A `.tbt` prop's function given the wrong number of arguments, a
    /// number where a point is expected or a point where a number is, a
    /// point that does not have 2 or 3 coordinates, or points of different
    /// dimensions.
    PropShape,
    /// Something declared twice: a spec, a prop, a constant, a threshold, or
    /// two labels that name the same variant of the node enum.
    Duplicate,
    /// A spec without a root node.
    NoRoot,
    /// A spec with a second root node.
    SecondRoot,
    /// A `.tbt` file with more than one spec.
    SeveralSpecs,
    /// What belongs to the other form of a spec: `for STATE` in a `.tbt`
    /// file, `const` declarations inside `tbt!`, a `tbt!` spec without
    /// `for STATE`.
    Misplaced,
    /// A `tbt!` prop named like a method of the spec type.
    ReservedName,
}

/// Where an error is in a source text.
#[derive(Clone, Debug, PartialEq, Eq, Hash)]
#[non_exhaustive]
pub struct Location {
    /// Byte offsets into the source (empty, at the end of the source, for an
    /// error about its end).
    pub range: Range<usize>,
    /// The line, from 1.
    pub line: usize,
    /// The column, from 1, in characters.
    pub column: usize,
}

impl Location {
    /// The location of `span`, a span of a token of `src`. Spans that are not
    /// of the text (syn reports the end of the input at the call site) are
    /// the end of the text.
    pub(crate) fn of(span: Span, src: &str) -> Location {
        let range = span.byte_range();
        if span.source_text().is_none() || range.end > src.len() {
            return Location::end_of(src);
        }
        let start = span.start();
        Location { range, line: start.line, column: start.column + 1 }
    }

    /// The (empty) location just after the last character of `src`.
    pub(crate) fn end_of(src: &str) -> Location {
        let last_line = src.rfind('\n').map_or(src, |i| &src[i + 1..]);
        Location {
            range: src.len()..src.len(),
            line: 1 + src.matches('\n').count(),
            column: 1 + last_line.chars().count(),
        }
    }

    /// The start of `src`.
    pub(crate) fn start() -> Location {
        Location { range: 0..0, line: 1, column: 1 }
    }
}

/// One error in a source text.
#[derive(Clone, Debug, PartialEq)]
pub struct Diagnostic {
    kind: DiagnosticKind,
    message: String,
    location: Location,
}

impl Diagnostic {
    pub(crate) fn new(kind: DiagnosticKind, message: String, location: Location) -> Diagnostic {
        Diagnostic { kind, message, location }
    }

    /// What kind of mistake.
    pub fn kind(&self) -> &DiagnosticKind {
        &self.kind
    }

    /// What is wrong, and what is expected.
    pub fn message(&self) -> &str {
        &self.message
    }

    /// Where.
    pub fn location(&self) -> &Location {
        &self.location
    }
}

/// `LINE:COLUMN: MESSAGE`.
impl fmt::Display for Diagnostic {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}:{}: {}", self.location.line, self.location.column, self.message)
    }
}

/// The errors of a source text, in source order (never empty).
///
/// ```
/// use tbt_core::syntax::{DiagnosticKind, parse_text};
/// let src = "spec S { prop p = x; eventually[0, 5] q; }";
/// let errors = parse_text(src).unwrap_err();
/// let e = errors.iter().next().unwrap();
/// assert_eq!(e.kind(), &DiagnosticKind::UnknownProp);
/// assert_eq!(&src[e.location().range.clone()], "q");
/// assert_eq!(e.to_string(), "1:39: unknown prop `q`: declare it with `prop q = EXPRESSION;`");
/// ```
#[derive(Clone, Debug, PartialEq)]
pub struct Diagnostics(Vec<Diagnostic>);

impl Diagnostics {
    /// The errors of `src`, sorted by position, without repetitions.
    pub(crate) fn from_errors(src: &str, errors: Vec<Error>) -> Diagnostics {
        let mut ds: Vec<Diagnostic> = errors
            .into_iter()
            .flat_map(|e| {
                let kind = e.kind;
                e.error.into_iter().map(move |m| Diagnostic {
                    kind: kind.clone(),
                    message: m.to_string(),
                    location: Location::of(m.span(), src),
                })
            })
            .collect();
        Diagnostics::sorted(&mut ds);
        Diagnostics(ds)
    }

    /// `diagnostics`, sorted by position, without repetitions.
    pub(crate) fn from_vec(mut diagnostics: Vec<Diagnostic>) -> Diagnostics {
        Diagnostics::sorted(&mut diagnostics);
        Diagnostics(diagnostics)
    }

    fn sorted(ds: &mut Vec<Diagnostic>) {
        ds.sort_by_key(|d| (d.location.range.start, d.location.range.end));
        ds.dedup();
    }

    /// The errors.
    pub fn iter(&self) -> impl ExactSizeIterator<Item = &Diagnostic> {
        self.0.iter()
    }

    /// The number of errors.
    pub fn len(&self) -> usize {
        self.0.len()
    }

    /// Always `false`.
    pub fn is_empty(&self) -> bool {
        self.0.is_empty()
    }
}

impl<'a> IntoIterator for &'a Diagnostics {
    type Item = &'a Diagnostic;
    type IntoIter = std::slice::Iter<'a, Diagnostic>;

    fn into_iter(self) -> Self::IntoIter {
        self.0.iter()
    }
}

/// One error per line: `LINE:COLUMN: MESSAGE`.
impl fmt::Display for Diagnostics {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        for (i, d) in self.0.iter().enumerate() {
            if i > 0 {
                f.write_str("\n")?;
            }
            write!(f, "{d}")?;
        }
        Ok(())
    }
}

impl std::error::Error for Diagnostics {}

/// An error of the parser or the validator: a `syn` error (the message at
/// the user's tokens) and its kind.
#[derive(Debug)]
pub(crate) struct Error {
    pub(crate) kind: DiagnosticKind,
    pub(crate) error: syn::Error,
}

impl Error {
    /// An error at one token.
    pub(crate) fn new(kind: DiagnosticKind, span: Span, message: impl fmt::Display) -> Error {
        Error { kind, error: syn::Error::new(span, message) }
    }

    /// An error over the tokens from `start` to `end`.
    pub(crate) fn range(kind: DiagnosticKind, start: Span, end: Span, message: impl fmt::Display) -> Error {
        let mut a = Punct::new('.', Spacing::Alone);
        a.set_span(start);
        let mut b = a.clone();
        b.set_span(end);
        let tokens: TokenStream = [TokenTree::from(a), b.into()].into_iter().collect();
        Error { kind, error: syn::Error::new_spanned(tokens, message) }
    }

    /// A `syn` error of the given kind.
    pub(crate) fn with(kind: DiagnosticKind, error: syn::Error) -> Error {
        Error { kind, error }
    }
}

/// The errors of `syn` itself are about the tokens it expected.
impl From<syn::Error> for Error {
    fn from(error: syn::Error) -> Error {
        Error { kind: DiagnosticKind::Syntax, error }
    }
}
