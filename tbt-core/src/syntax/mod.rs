//! The one parser and validator of the grammar (v1), shared by the `tbt!`
//! macro (at compile time) and `.tbt` files (at run time).
//!
//! It is written on `syn`: a `.tbt` file is read as Rust tokens, so comments,
//! literals and identifiers follow Rust's rules, and both forms of a spec go
//! through the same code, with the same errors.
//!
//! * [`parse_text`] reads a `.tbt` file into a [`TextSpec`] (a validated
//!   [`Tree`] and propositions over signals).
//! * [`parse_node`] and [`parse_formula`] read a bare node or formula, with
//!   any proposition names.
//! * [`parse_rust`] reads the input of `tbt!` into syntax trees ([`ast`]) and
//!   the errors, each at its tokens.
//!
//! ```
//! use tbt_core::syntax::parse_text;
//! let spec = parse_text("
//!     spec Reach {
//!         const T = 30;
//!         prop at_a = abs(x - 1) < 0.5 && abs(y - 8) < 0.5;
//!         reach_a: eventually[0, T] at_a;
//!     }
//! ").unwrap();
//! assert_eq!(spec.tree().to_string(), "reach_a: eventually[0, 30] at_a;\n");
//!
//! let err = parse_text("spec S { prop p = x; eventually[5, 1] p; }").unwrap_err();
//! assert_eq!(err.to_string(), "1:32: interval is reversed: a > b (expected 0 <= a < b < inf)");
//! ```

pub mod ast;
mod kw;
mod parse;
pub mod signal;
mod valid;

use std::fmt;
use std::ops::Range;

use proc_macro2::TokenStream;

use crate::formula::Formula;
use crate::props::Props;
use crate::tree::Tree;
use ast::{Mode, PropBody, SpecAst};
pub use signal::{CompiledSignal, SignalExpr, UnknownSignal};
pub use valid::variant_name;
use valid::{Ctxt, Scope};

/// The deepest nesting of nodes, and of formulas, that the parser accepts.
pub const NEST_LIMIT: usize = 64;

/// Where an error is in a source text.
#[derive(Clone, Debug, PartialEq, Eq, Hash)]
pub struct Location {
    /// Byte offsets into the source.
    pub range: Range<usize>,
    /// The line, from 1.
    pub line: usize,
    /// The column, from 1, in characters.
    pub column: usize,
}

impl Location {
    fn of(span: proc_macro2::Span) -> Location {
        let start = span.start();
        Location { range: span.byte_range(), line: start.line, column: start.column + 1 }
    }
}

/// One error in a source text.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Diagnostic {
    /// What is wrong, and what is expected.
    pub message: String,
    /// Where.
    pub location: Location,
}

/// The errors of a source text, in source order (never empty).
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Diagnostics(Vec<Diagnostic>);

impl Diagnostics {
    /// Converts the errors of `syn` (spans of a text parsed at run time).
    pub fn from_syn(e: &syn::Error) -> Diagnostics {
        Diagnostics::from_errors(e.into_iter().collect())
    }

    fn from_errors(errors: Vec<syn::Error>) -> Diagnostics {
        let mut ds: Vec<Diagnostic> = errors
            .iter()
            .flat_map(|e| e.into_iter())
            .map(|e| Diagnostic { message: e.to_string(), location: Location::of(e.span()) })
            .collect();
        ds.sort_by_key(|d| (d.location.range.start, d.location.range.end));
        ds.dedup();
        Diagnostics(ds)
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

/// One error per line: `LINE:COLUMN: MESSAGE`.
impl fmt::Display for Diagnostics {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        for (i, d) in self.0.iter().enumerate() {
            if i > 0 {
                f.write_str("\n")?;
            }
            write!(f, "{}:{}: {}", d.location.line, d.location.column, d.message)?;
        }
        Ok(())
    }
}

impl std::error::Error for Diagnostics {}

/// A proposition of a `.tbt` spec (two are equal when their names and
/// expressions are, wherever they were written).
#[derive(Clone, Debug)]
pub struct TextProp {
    /// Its name.
    pub name: String,
    /// Its definition over signals (constants resolved).
    pub expr: SignalExpr,
    /// The first occurrence of every signal it reads, for error messages.
    signals: Vec<(String, Location)>,
}

impl PartialEq for TextProp {
    fn eq(&self, other: &TextProp) -> bool {
        self.name == other.name && self.expr == other.expr
    }
}

/// A validated `.tbt` spec: a tree, and its propositions over signals.
#[derive(Clone, Debug, PartialEq)]
pub struct TextSpec {
    name: String,
    consts: Vec<(String, f64)>,
    props: Vec<TextProp>,
    tree: Tree,
}

impl TextSpec {
    /// The spec's name.
    pub fn name(&self) -> &str {
        &self.name
    }

    /// The `const` declarations, in order.
    pub fn consts(&self) -> &[(String, f64)] {
        &self.consts
    }

    /// The propositions, in order of declaration.
    pub fn props(&self) -> &[TextProp] {
        &self.props
    }

    /// The tree.
    pub fn tree(&self) -> &Tree {
        &self.tree
    }

    /// Every signal the tree's propositions read, in order of first occurrence.
    pub fn signals(&self) -> Vec<&str> {
        let mut out: Vec<&str> = Vec::new();
        for p in self.tree.props() {
            if let Some(tp) = self.props.iter().find(|q| q.name == *p) {
                for s in tp.expr.signals() {
                    if !out.contains(&s) {
                        out.push(s);
                    }
                }
            }
        }
        out
    }

    /// The tree's propositions as functions of a row of signal values, the
    /// value of signal `columns[i]` in `row[i]`. Every signal must be a column;
    /// the errors point into the spec.
    pub fn bind(&self, columns: &[String]) -> Result<Props<[f64]>, Diagnostics> {
        let mut props = Props::new();
        let mut errors = Vec::new();
        for p in self.tree.props() {
            let Some(tp) = self.props.iter().find(|q| q.name == *p) else { continue };
            match tp.expr.compile(columns) {
                Ok(c) => props.insert(p.clone(), move |row: &[f64]| c.holds(row)),
                Err(UnknownSignal(s)) => {
                    let location = tp.signals.iter().find(|(n, _)| *n == s).map(|(_, l)| l.clone());
                    errors.push(Diagnostic {
                        message: format!(
                            "unknown signal `{s}`: the trace has no column of that name (its columns: {})",
                            columns.join(", ")
                        ),
                        location: location.unwrap_or(Location { range: 0..0, line: 1, column: 1 }),
                    });
                }
            }
        }
        if errors.is_empty() {
            Ok(props)
        } else {
            errors.sort_by_key(|d| d.location.range.start);
            errors.dedup();
            Err(Diagnostics(errors))
        }
    }
}

/// Prints the spec in the grammar; parsing the text gives the same spec.
impl fmt::Display for TextSpec {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        writeln!(f, "spec {} {{", self.name)?;
        for (n, v) in &self.consts {
            writeln!(f, "    const {n} = {v};")?;
        }
        for p in &self.props {
            writeln!(f, "    prop {} = {};", p.name, p.expr)?;
        }
        if !self.consts.is_empty() || !self.props.is_empty() {
            writeln!(f)?;
        }
        for line in self.tree.to_string().lines() {
            writeln!(f, "    {line}")?;
        }
        f.write_str("}\n")
    }
}

fn lex(src: &str) -> Result<TokenStream, Diagnostics> {
    src.parse::<TokenStream>().map_err(|e| {
        let location = Location::of(e.span());
        let message = match src.get(location.range.start..).and_then(|s| s.chars().next()) {
            Some('"') => "unterminated string".to_string(),
            Some('/') => "unterminated comment".to_string(),
            Some(c @ ('(' | ')' | '[' | ']' | '{' | '}')) => format!("unbalanced `{c}`"),
            Some(c) => format!("unexpected character `{c}`: not a token of the grammar"),
            None => "unexpected end of input".to_string(),
        };
        Diagnostics(vec![Diagnostic { message, location }])
    })
}

/// Parses and validates a `.tbt` file: exactly one `spec NAME { … }`.
///
/// Every error is reported, each with its line and column.
pub fn parse_text(src: &str) -> Result<TextSpec, Diagnostics> {
    let tokens = lex(src)?;
    let mut p = parse::Parser::new(Mode::Text);
    let specs = p.specs(tokens);
    let mut errors = p.errors;
    if specs.is_empty() && errors.is_empty() {
        return Err(Diagnostics(vec![Diagnostic {
            message: "expected `spec NAME { … }`".into(),
            location: Location { range: 0..0, line: 1, column: 1 },
        }]));
    }
    for extra in specs.iter().skip(1) {
        errors.push(syn::Error::new(extra.name.span(), "a `.tbt` file holds exactly one spec"));
    }
    let Some(spec) = specs.into_iter().next() else {
        return Err(Diagnostics::from_errors(errors));
    };
    let (out, more) = check_text(&spec);
    errors.extend(more);
    match out {
        Some(s) if errors.is_empty() => Ok(s),
        _ => Err(Diagnostics::from_errors(errors)),
    }
}

fn check_text(spec: &SpecAst) -> (Option<TextSpec>, Vec<syn::Error>) {
    let mut cx = Ctxt::default();
    let consts = valid::declarations(spec, &mut cx);
    let names: Vec<String> = spec.props.iter().map(|p| p.name.to_string()).collect();
    let scope = Scope { mode: Mode::Text, props: Some(names), consts: &consts };
    let tree = spec.root.as_ref().and_then(|r| scope.tree(r, &mut cx));
    let mut props = Vec::new();
    for p in &spec.props {
        let PropBody::Signal(ast) = &p.body else { continue };
        let mut expr = ast.expr.clone();
        expr.resolve_consts(&|n| consts.iter().find(|(c, _)| c == n).map(|(_, v)| *v));
        let mut signals: Vec<(String, Location)> = Vec::new();
        for id in &ast.names {
            let s = id.to_string();
            if !consts.iter().any(|(c, _)| *c == s) && !signals.iter().any(|(n, _)| *n == s) {
                signals.push((s, Location::of(id.span())));
            }
        }
        props.push(TextProp { name: p.name.to_string(), expr, signals });
    }
    let errors = cx.into_errors();
    let out = tree.map(|tree| TextSpec { name: spec.name.to_string(), consts, props, tree });
    (out, errors)
}

/// Parses a bare node (a tree without `spec` around it, as [`Tree`]'s
/// `Display` prints it); any proposition name is accepted.
///
/// ```
/// use tbt_core::syntax::parse_node;
/// let t = parse_node("sequence { a: eventually[0, 5] p; condition q; }").unwrap();
/// assert_eq!(t.len(), 3);
/// assert_eq!(parse_node(&t.to_string()).unwrap(), t);
/// ```
pub fn parse_node(src: &str) -> Result<Tree, Diagnostics> {
    let tokens = lex(src)?;
    let mut p = parse::Parser::new(Mode::Text);
    let root = p.bare_node(tokens);
    let mut errors = p.errors;
    let mut cx = Ctxt::default();
    let scope = Scope { mode: Mode::Text, props: None, consts: &[] };
    let tree = root.as_ref().and_then(|r| scope.tree(r, &mut cx));
    errors.extend(cx.into_errors());
    match tree {
        Some(t) if errors.is_empty() => Ok(t),
        _ => Err(Diagnostics::from_errors(errors)),
    }
}

/// Parses a bare formula; any proposition name is accepted.
///
/// ```
/// use tbt_core::syntax::parse_formula;
/// let f = parse_formula("a until[0, 5] b -> F[1, 2] c || !d").unwrap();
/// assert_eq!(f.to_string(), "a until[0, 5] b -> eventually[1, 2] c || !d");
/// ```
pub fn parse_formula(src: &str) -> Result<Formula, Diagnostics> {
    let tokens = lex(src)?;
    let mut p = parse::Parser::new(Mode::Text);
    let ast = p.bare_formula(tokens);
    let mut errors = p.errors;
    let mut cx = Ctxt::default();
    let scope = Scope { mode: Mode::Text, props: None, consts: &[] };
    let f = ast.as_ref().map(|a| scope.formula(a, &mut cx));
    errors.extend(cx.into_errors());
    match f {
        Some(f) if errors.is_empty() => Ok(f),
        _ => Err(Diagnostics::from_errors(errors)),
    }
}

/// The input of `tbt!`, parsed and validated.
pub struct RustSpecs {
    /// Every spec whose header could be read (also when it has errors: the
    /// macro emits a stand-in for it).
    pub specs: Vec<SpecAst>,
    /// Every error, each at its tokens; empty if the input is valid.
    pub errors: Vec<syn::Error>,
}

/// Names the spec type takes itself, which props may not use.
const RESERVED: &[&str] = &["monitor", "tree", "props", "automaton"];

/// Parses and validates the input of `tbt!`: one or more
/// `VIS spec NAME for STATE { … }`.
pub fn parse_rust(tokens: TokenStream) -> RustSpecs {
    let mut p = parse::Parser::new(Mode::Rust);
    let specs = p.specs(tokens);
    let mut errors = p.errors;
    for (i, s) in specs.iter().enumerate() {
        if specs[..i].iter().any(|t| t.name == s.name) {
            errors.push(syn::Error::new(s.name.span(), format!("duplicate spec `{}`", s.name)));
        }
        let mut cx = Ctxt::default();
        let consts = valid::declarations(s, &mut cx);
        for pr in &s.props {
            if RESERVED.iter().any(|r| pr.name == r) {
                cx.error(
                    pr.name.span(),
                    format!("prop name `{}` is taken by a method of the spec type: choose another name", pr.name),
                );
            }
        }
        let names: Vec<String> = s.props.iter().map(|p| p.name.to_string()).collect();
        let scope = Scope { mode: Mode::Rust, props: Some(names), consts: &consts };
        if let Some(root) = &s.root {
            scope.tree(root, &mut cx);
        }
        errors.extend(cx.into_errors());
    }
    RustSpecs { specs, errors }
}

#[cfg(test)]
mod tests;
