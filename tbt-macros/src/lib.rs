//! The `tbt!` proc macro: Temporal Behavior Trees inline in Rust.
//!
//! A thin shim: the grammar is parsed and validated by `tbt_core::syntax`
//! (the same code that reads `.tbt` files at run time); this crate only turns
//! the validated spec into Rust ([`expand`](crate)), or, on error, into
//! `compile_error!`s at the offending tokens and a stand-in of the spec's items.
//! Use it through the `tbt` crate, whose docs describe the grammar.

mod expand;
mod fallback;
mod typed;

use proc_macro::TokenStream;

/// Defines Temporal Behavior Trees: `VIS spec NAME for STATE { props… root }`.
///
/// See the `tbt` crate's documentation for the grammar and what is generated.
///
/// A prop whose closure's body is a comparison `<`, `<=`, `>=`, `>`
/// (`|r| r.battery > 80.0`, `|r| (r.ee - r.cube).norm() <= 0.05`) also gets a
/// robustness function, its two sides as `f64` (`lhs - rhs` for `>=`, `>`,
/// `rhs - lhs` for `<=`, `<`; SEMANTICS.md 6) when both are numbers; every
/// other prop (a function, any other closure, a comparison of other types) is
/// Boolean: robustness `+∞` when it holds, `-∞` when not. The expansion only
/// hands the two sides, as written, to `tbt::__private`; the spec type's
/// `props()` carries the robustness functions.
#[proc_macro]
pub fn tbt(input: TokenStream) -> TokenStream {
    expand::expand(input.into()).into()
}
