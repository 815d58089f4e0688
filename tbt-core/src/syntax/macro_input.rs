//! The input of `tbt!`: one or more `VIS spec NAME for STATE { … }`, parsed
//! and validated by the same code as `.tbt` files, with the errors as `syn`
//! errors at the user's tokens (the macro turns them into `compile_error!`s).
//!
//! Not part of the stable API: the macro reaches it through
//! `tbt_core::__private`.

use proc_macro2::TokenStream;

use super::ast::{Mode, SpecAst};
use super::error::{DiagnosticKind, Error};
use super::parse;
use super::valid::{self, Errors, Scope};

/// The input of `tbt!`, parsed and validated.
pub struct RustSpecs {
    /// Every spec whose header could be read (also when it has errors: the
    /// macro emits a stand-in for it).
    pub specs: Vec<SpecAst>,
    /// Every error, each at its tokens; empty if the input is valid.
    pub errors: Vec<syn::Error>,
}

/// Names the spec type takes itself, which props may not use.
const RESERVED: &[&str] = &["monitor", "tree", "props", "automaton", "automaton_monitor"];

/// Parses and validates the input of `tbt!`: one or more
/// `VIS spec NAME for STATE { … }`.
pub fn parse_rust(tokens: TokenStream) -> RustSpecs {
    let mut parser = parse::Parser::new(Mode::Rust);
    let specs = parser.specs(tokens);
    let mut errors: Vec<Error> = parser.errors;
    for (i, s) in specs.iter().enumerate() {
        if specs[..i].iter().any(|t| t.name == s.name) {
            errors.push(Error::new(DiagnosticKind::Duplicate, s.name.span(), format!("duplicate spec `{}`", s.name)));
        }
        let mut validation = Errors::default();
        let consts = valid::declarations(s, &mut validation);
        for pr in &s.props {
            if RESERVED.iter().any(|r| pr.name == r) {
                validation.error(
                    DiagnosticKind::ReservedName,
                    pr.name.span(),
                    format!("prop name `{}` is taken by a method of the spec type: choose another name", pr.name),
                );
            }
        }
        let names = s.props.iter().map(|p| p.name.to_string()).collect();
        let scope = Scope { mode: Mode::Rust, props: Some(names), consts: &consts };
        if let Some(root) = &s.root {
            scope.tree(root, &mut validation);
        }
        errors.extend(validation.into_errors());
    }
    RustSpecs { specs, errors: errors.into_iter().map(|e| e.error).collect() }
}

/// A `tbt!` prop whose closure's body is a comparison `lhs OP rhs` with `OP`
/// one of `<`, `<=`, `>=`, `>` (through parentheses and a block of one
/// expression): the props whose robustness comes from their two sides
/// (SEMANTICS.md 6). Every other prop is Boolean.
pub struct RustComparison<'a> {
    /// The closure's parameter (the one argument of a prop).
    pub input: &'a syn::Pat,
    /// The comparison.
    pub op: crate::props::Comparison,
    /// The left side.
    pub lhs: &'a syn::Expr,
    /// The right side.
    pub rhs: &'a syn::Expr,
}

/// The comparison a `tbt!` prop's body is, if it is a closure of one
/// parameter whose body is a comparison `<`, `<=`, `>=` or `>`.
pub fn rust_comparison(prop: &syn::Expr) -> Option<RustComparison<'_>> {
    use crate::props::Comparison;
    let syn::Expr::Closure(closure) = strip(prop) else { return None };
    if closure.inputs.len() != 1 || closure.asyncness.is_some() {
        return None;
    }
    let syn::Expr::Binary(b) = strip(&closure.body) else { return None };
    let op = match b.op {
        syn::BinOp::Lt(_) => Comparison::Lt,
        syn::BinOp::Le(_) => Comparison::Le,
        syn::BinOp::Ge(_) => Comparison::Ge,
        syn::BinOp::Gt(_) => Comparison::Gt,
        _ => return None,
    };
    Some(RustComparison { input: &closure.inputs[0], op, lhs: &b.left, rhs: &b.right })
}

/// The expression inside parentheses, invisible groups and blocks of one
/// expression.
fn strip(mut e: &syn::Expr) -> &syn::Expr {
    loop {
        match e {
            syn::Expr::Paren(p) => e = &p.expr,
            syn::Expr::Group(g) => e = &g.expr,
            syn::Expr::Block(b) if b.attrs.is_empty() && b.label.is_none() && b.block.stmts.len() == 1 => {
                match &b.block.stmts[0] {
                    syn::Stmt::Expr(x, None) => e = x,
                    _ => return e,
                }
            }
            _ => return e,
        }
    }
}
