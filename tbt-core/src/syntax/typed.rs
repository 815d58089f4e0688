//! The typed network of a `tbt!` spec, built at compile time.
//!
//! For a spec inside the automata fragment, `tbt!` prints the spec's network
//! of timed automata as Rust ([`crate::typed`] is its run-time side). The
//! macro has no semantics of its own: this module validates the spec into a
//! [`Tree`] and builds the very network that
//! [`Simulator::for_tree`](crate::automata::Simulator::for_tree) runs (clock
//! constants are ranks of the tree's time bounds, [`TypedNetwork::constants`]
//! tells the bound of each), with the events of every edge; the macro prints
//! what it is given.
//!
//! A spec is outside the typed form when a time bound is a Rust constant (its
//! value is known only to the compiler, after the macro has run) or a leaf is
//! outside the automata fragment (see [`crate::automata`] for why the
//! fragment stops where it does); [`typed_network`] then says which, at the
//! offending tokens.

use super::ast::{Bound, BoundValue, FormulaAst, NodeAst, NodeKindAst, SpecAst};
use super::valid::{self, Errors, Scope};
use crate::automata::{AutomataError, EdgeEvents, Nta};
use crate::tree::Tree;

/// A spec's tree and its network, as the typed form prints them.
#[derive(Clone, Debug)]
pub struct TypedNetwork {
    /// The validated tree.
    pub tree: Tree,
    /// The network, its clock constants ranks of [`TypedNetwork::constants`].
    pub nta: Nta,
    /// `events[template][edge]`: the nodes every edge starts and decides.
    pub events: EdgeEvents,
    /// The time bound every clock constant stands for.
    pub constants: Vec<f64>,
}

/// The typed network of a valid spec, or why the spec has none: an error at
/// the first bound written as a Rust constant, or at the subformula outside
/// the automata fragment (naming it), or at the spec's name for a network too
/// large.
pub fn typed_network(spec: &SpecAst) -> Result<TypedNetwork, syn::Error> {
    let Some(root) = &spec.root else {
        return Err(syn::Error::new(spec.name.span(), "the spec has no root node"));
    };
    if let Some(b) = first_constant(root) {
        return Err(syn::Error::new(
            b.span,
            "the typed automaton needs every time bound and count as a number: a Rust constant is known \
             only after `tbt!` has run (write the number, or leave out `#[automaton]` to keep the monitor)",
        ));
    }
    let mut errors = Errors::default();
    let consts = valid::declarations(spec, &mut errors);
    let scope = Scope { mode: super::ast::Mode::Rust, props: None, consts: &consts };
    let Some(tree) = scope.tree(root, &mut errors) else {
        return Err(syn::Error::new(spec.name.span(), "the spec is not valid"));
    };
    match crate::automata::builder::build_ranked(&tree) {
        Ok((nta, events, constants)) => Ok(TypedNetwork { tree, nta, events, constants }),
        Err(AutomataError::Unsupported { node, subformula }) => {
            let at = root.preorder().get(node.index()).map(|n| subformula_span(&scope, n, &subformula));
            let message = format!(
                "`#[automaton]`: the subformula `{subformula}` is outside the automata fragment: temporal \
                 operators must apply to propositional formulas, except `eventually[a, b] always[0, d] p` and \
                 `always[a, b] eventually[0, d] p` with `p` propositional (leave out `#[automaton]` to keep the monitor)"
            );
            Err(syn::Error::new(at.unwrap_or_else(|| spec.name.span()), message))
        }
        Err(e) => Err(syn::Error::new(spec.name.span(), format!("`#[automaton]`: {e}"))),
    }
}

/// The span of the subformula of leaf `node` that prints as `subformula`
/// (the leaf's span if none does).
fn subformula_span(scope: &Scope<'_>, node: &NodeAst, subformula: &str) -> proc_macro2::Span {
    let NodeKindAst::Action(f) = &node.kind else { return node.span };
    let mut stack = vec![f];
    while let Some(g) = stack.pop() {
        if scope.formula(g, &mut Errors::default()).to_string() == subformula {
            return g.span();
        }
        stack.extend(g.children().into_iter().rev());
    }
    node.span
}

/// The first bound of the tree written as a Rust constant, in pre-order.
fn first_constant(root: &NodeAst) -> Option<&Bound> {
    let is_const = |b: &&Bound| matches!(b.value, BoundValue::Const(_));
    for n in root.preorder() {
        let own: Vec<&Bound> = match &n.kind {
            NodeKindAst::Parallel { success, failure } => vec![success, failure],
            NodeKindAst::Timeout(b) | NodeKindAst::Retry(b) | NodeKindAst::Repeat(b) => vec![b],
            _ => vec![],
        };
        if let Some(b) = own.into_iter().find(is_const) {
            return Some(b);
        }
        let (NodeKindAst::Action(f) | NodeKindAst::Condition(f)) = &n.kind else { continue };
        let mut stack = vec![f];
        while let Some(g) = stack.pop() {
            if let FormulaAst::Eventually(_, iv, _) | FormulaAst::Always(_, iv, _) | FormulaAst::Until(_, iv, ..) = g
                && let Some(b) = [&iv.lo, &iv.hi].into_iter().find(is_const)
            {
                return Some(b);
            }
            stack.extend(g.children().into_iter().rev());
        }
    }
    None
}
