//! Not part of the stable API: what the expansion of `tbt!` and the macro
//! itself use. Anything here may change in any release.
//!
//! The parser's entry point for the macro and its syntax trees hold `syn`
//! and `proc_macro2` types; they are here, and nowhere else in the public
//! API, so that a new version of `syn` is not a breaking change of this
//! crate.

#[cfg(feature = "syntax")]
pub use crate::syntax::ast::{
    Bound, BoundValue, ConstDecl, FormulaAst, IntervalAst, NodeAst, NodeKindAst, PropBody, PropDecl, SignalAst, SpecAst,
};
#[cfg(feature = "syntax")]
pub use crate::syntax::macro_input::{RustSpecs, parse_rust};
#[cfg(feature = "syntax")]
pub use crate::syntax::valid::variant_name;
