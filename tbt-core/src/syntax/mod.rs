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
//! * Every error is a [`Diagnostic`]: its [`DiagnosticKind`], its message and
//!   its [`Location`] (byte range, line and column), always inside the text
//!   (or just after its end, for an error about the end).
//!
//! The input of `tbt!` goes through the same parser and validator; the
//! syntax trees it is read into hold `syn` types, so they are reached only
//! through the `#[doc(hidden)]` module `tbt_core::__private`, which is not
//! part of the stable API.
//!
//! At run time, a text is read by `proc_macro2`'s own lexer, which keeps
//! every text it has read (to find lines and columns) for as long as the
//! thread lives: a program that parses many specs on one long-lived thread
//! holds all their texts.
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

pub(crate) mod ast;
mod error;
mod kw;
pub(crate) mod macro_input;
mod parse;
pub mod signal;
pub(crate) mod typed;
pub(crate) mod valid;

use std::fmt;

use proc_macro2::TokenStream;

use crate::formula::Formula;
use crate::props::Props;
use crate::tree::Tree;
use ast::{Mode, PropBody, SpecAst};
use error::Error;
pub use error::{Diagnostic, DiagnosticKind, Diagnostics, Location};
#[cfg(test)]
use macro_input::parse_rust;
pub use signal::{CompileError, CompiledSignal, SignalExpr, UnknownSignal};
#[cfg(test)]
use valid::variant_name;
use valid::{Errors, Scope};

/// The deepest nesting of nodes, and of formulas, that the parser accepts.
pub const NEST_LIMIT: usize = 64;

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
    ///
    /// A prop that is a comparison `<`, `<=`, `>=`, `>` carries its
    /// robustness, the difference of its sides (SEMANTICS.md 6,
    /// [`CompiledSignal::robustness`]); every other prop is Boolean (`±∞`).
    ///
    /// ```
    /// use tbt_core::syntax::parse_text;
    /// let spec = parse_text("spec S {
    ///     prop near = dist((x, y), (0, 0)) <= 0.5;
    ///     prop moving = moving;
    ///     eventually[0, 5] near && moving;
    /// }").unwrap();
    /// let props = spec.bind(&["x".into(), "y".into(), "moving".into()]).unwrap();
    /// assert_eq!(props.robustness("near", &[0.3, 0.4, 1.0]), Some(0.0));
    /// assert_eq!(props.robustness("near", &[3.0, 4.0, 1.0]), Some(-4.5));
    /// assert_eq!(props.robustness("moving", &[0.0, 0.0, 1.0]), Some(f64::INFINITY));
    /// assert_eq!(props.has_robustness("moving"), Some(false));
    /// ```
    pub fn bind(&self, columns: &[String]) -> Result<Props<[f64]>, Diagnostics> {
        let mut props = Props::new();
        let mut errors = Vec::new();
        for p in self.tree.props() {
            let Some(tp) = self.props.iter().find(|q| q.name == *p) else { continue };
            match tp.expr.compile(columns) {
                Ok(c) if c.is_comparison() => {
                    let truth = c.clone();
                    props.insert_robustness(
                        p.clone(),
                        move |row: &[f64]| truth.holds(row),
                        move |row: &[f64]| c.robustness(row),
                    );
                }
                Ok(c) => props.insert(p.clone(), move |row: &[f64]| c.holds(row)),
                Err(CompileError::UnknownSignal(UnknownSignal(s))) => {
                    let location = tp.signals.iter().find(|(n, _)| *n == s).map(|(_, l)| l.clone());
                    errors.push(Diagnostic::new(
                        DiagnosticKind::UnknownSignal,
                        format!(
                            "unknown signal `{s}`: the trace has no column of that name (its columns: {})",
                            columns.join(", ")
                        ),
                        location.unwrap_or_else(Location::start),
                    ));
                }
                // The parser refuses these at their tokens already.
                Err(e) => errors.push(Diagnostic::new(DiagnosticKind::PropShape, e.to_string(), Location::start())),
            }
        }
        if errors.is_empty() { Ok(props) } else { Err(Diagnostics::from_vec(errors)) }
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

/// The tokens of `src`; a lexical error is reported at the character where
/// it starts (the lexer's span is empty: it covers that character here).
pub(crate) fn lex(src: &str) -> Result<TokenStream, Diagnostics> {
    src.parse::<TokenStream>().map_err(|e| {
        let mut location = Location::of(e.span(), src);
        let first = src.get(location.range.start..).and_then(|s| s.chars().next());
        match first {
            Some(c) => location.range.end = location.range.start + c.len_utf8(),
            None => location = Location::end_of(src),
        }
        let message = match first {
            Some('"') => "unterminated string".to_string(),
            Some('/') => "unterminated comment".to_string(),
            Some(c @ ('(' | ')' | '[' | ']' | '{' | '}')) => format!("unbalanced `{c}`"),
            Some(c) => format!("unexpected character `{c}`: not a token of the grammar"),
            None => "unexpected end of input".to_string(),
        };
        Diagnostics::from_vec(vec![Diagnostic::new(DiagnosticKind::Lex, message, location)])
    })
}

/// Parses and validates a `.tbt` file: exactly one `spec NAME { … }`.
///
/// Every error is reported, each with its line and column.
pub fn parse_text(src: &str) -> Result<TextSpec, Diagnostics> {
    let tokens = lex(src)?;
    let mut parser = parse::Parser::new(Mode::Text);
    let specs = parser.specs(tokens);
    let mut errors = parser.errors;
    if specs.is_empty() && errors.is_empty() {
        return Err(Diagnostics::from_vec(vec![Diagnostic::new(
            DiagnosticKind::Syntax,
            "expected `spec NAME { … }`".into(),
            Location::end_of(src),
        )]));
    }
    for extra in specs.iter().skip(1) {
        errors.push(Error::new(
            DiagnosticKind::SeveralSpecs,
            extra.name.span(),
            "a `.tbt` file holds exactly one spec",
        ));
    }
    let Some(spec) = specs.into_iter().next() else {
        return Err(Diagnostics::from_errors(src, errors));
    };
    let (out, more) = check_text(&spec, src);
    errors.extend(more);
    match out {
        Some(s) if errors.is_empty() => Ok(s),
        _ => Err(Diagnostics::from_errors(src, errors)),
    }
}

fn check_text(spec: &SpecAst, src: &str) -> (Option<TextSpec>, Vec<Error>) {
    let mut validation = Errors::default();
    let consts = valid::declarations(spec, &mut validation);
    let names = spec.props.iter().map(|p| p.name.to_string()).collect();
    let scope = Scope { mode: Mode::Text, props: Some(names), consts: &consts };
    let tree = spec.root.as_ref().and_then(|r| scope.tree(r, &mut validation));
    let mut props = Vec::new();
    for p in &spec.props {
        let PropBody::Signal(ast) = &p.body else { continue };
        let mut expr = ast.expr.clone();
        expr.resolve_consts(&|n| consts.iter().find(|(c, _)| c == n).map(|(_, v)| *v));
        let mut signals: Vec<(String, Location)> = Vec::new();
        for id in &ast.names {
            let s = id.to_string();
            if !consts.iter().any(|(c, _)| *c == s) && !signals.iter().any(|(n, _)| *n == s) {
                signals.push((s, Location::of(id.span(), src)));
            }
        }
        props.push(TextProp { name: p.name.to_string(), expr, signals });
    }
    let errors = validation.into_errors();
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
    let mut parser = parse::Parser::new(Mode::Text);
    let root = parser.bare_node(tokens);
    let mut errors = parser.errors;
    let mut validation = Errors::default();
    let scope = Scope { mode: Mode::Text, props: None, consts: &[] };
    let tree = root.as_ref().and_then(|r| scope.tree(r, &mut validation));
    errors.extend(validation.into_errors());
    match tree {
        Some(t) if errors.is_empty() => Ok(t),
        _ => Err(Diagnostics::from_errors(src, errors)),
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
    let mut parser = parse::Parser::new(Mode::Text);
    let ast = parser.bare_formula(tokens);
    let mut errors = parser.errors;
    let mut validation = Errors::default();
    let scope = Scope { mode: Mode::Text, props: None, consts: &[] };
    let f = ast.as_ref().map(|a| scope.formula(a, &mut validation));
    errors.extend(validation.into_errors());
    match f {
        Some(f) if errors.is_empty() => Ok(f),
        _ => Err(Diagnostics::from_errors(src, errors)),
    }
}

#[cfg(test)]
mod tests;
