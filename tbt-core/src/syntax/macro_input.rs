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
const RESERVED: &[&str] = &["monitor", "tree", "props", "automaton"];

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
        let names: Vec<String> = s.props.iter().map(|p| p.name.to_string()).collect();
        let scope = Scope { mode: Mode::Rust, props: Some(names), consts: &consts };
        if let Some(root) = &s.root {
            scope.tree(root, &mut validation);
        }
        errors.extend(validation.into_errors());
    }
    RustSpecs { specs, errors: errors.into_iter().map(|e| e.error).collect() }
}
