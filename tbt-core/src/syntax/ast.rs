//! The syntax tree of grammar v1, as written, with the span of every part.
//!
//! The parser (module `parse`) builds it; the validator (module `valid`)
//! checks it and turns it into [`crate::Node`] and [`crate::Formula`] values.
//! The `tbt!` macro expands the validated syntax tree into Rust.
//!
//! Its types are made of `syn` and `proc_macro2` types, so they are not part
//! of the stable API: the macro reaches them through `tbt_core::__private`.

use proc_macro2::{Ident, Span};

use super::signal::SignalExpr;

/// Whether a spec is written inside Rust (`tbt!`) or in a `.tbt` file.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Mode {
    /// `spec NAME for STATE { … }`: props are Rust closures, bounds may be
    /// Rust constants.
    Rust,
    /// `spec NAME { … }`: props are expressions over signals, bounds may be
    /// `const` declarations of the file.
    Text,
}

/// One `spec`.
#[derive(Clone, Debug)]
pub struct SpecAst {
    /// Outer attributes, such as doc comments (`tbt!` only).
    pub attrs: Vec<syn::Attribute>,
    /// The visibility (`tbt!` only).
    pub vis: syn::Visibility,
    /// The spec's name.
    pub name: Ident,
    /// The state type after `for` (`tbt!` only).
    pub state: Option<syn::Type>,
    /// `const NAME = NUMBER;` declarations (`.tbt` files only).
    pub consts: Vec<ConstDecl>,
    /// The propositions, in order of declaration.
    pub props: Vec<PropDecl>,
    /// The root node; `None` if the spec has none (an error).
    pub root: Option<NodeAst>,
    /// The span of the spec's braces.
    pub body_span: Span,
}

/// `const NAME = NUMBER;`.
#[derive(Clone, Debug)]
pub struct ConstDecl {
    /// The constant's name.
    pub name: Ident,
    /// Its value.
    pub value: Bound,
}

/// `prop NAME = BODY;`.
#[derive(Clone, Debug)]
pub struct PropDecl {
    /// Outer attributes (doc comments).
    pub attrs: Vec<syn::Attribute>,
    /// The proposition's name.
    pub name: Ident,
    /// Its definition.
    pub body: PropBody,
}

/// The right side of a `prop`.
#[derive(Clone, Debug)]
pub enum PropBody {
    /// Any Rust expression of a type `Fn(&STATE) -> bool` (`tbt!`).
    Rust(Box<syn::Expr>),
    /// An expression over signals (`.tbt` files).
    Signal(SignalAst),
}

/// A spanned signal expression, as parsed: the expression and every name in it.
#[derive(Clone, Debug)]
pub struct SignalAst {
    /// The expression; every name is a [`SignalExpr::Signal`] until the
    /// validator resolves the spec's constants.
    pub expr: SignalExpr,
    /// Every name used, with its span, in order of occurrence.
    pub names: Vec<Ident>,
}

/// A number where the grammar takes one: a bound, a count, `M`, `K`.
#[derive(Clone, Debug)]
pub struct Bound {
    /// The span of the written number or name (its first token).
    pub span: Span,
    /// The span of its last token (the same as `span` for one token).
    pub end: Span,
    /// What was written.
    pub value: BoundValue,
}

/// What a [`Bound`] is.
#[derive(Clone, Debug)]
pub enum BoundValue {
    /// A numeric literal (possibly negated, possibly infinite).
    Number {
        /// The value of the literal.
        value: f64,
        /// `true` if written as an integer literal.
        integer: bool,
    },
    /// A named constant: a Rust constant (`tbt!`) or a `const` of the file.
    Const(syn::Path),
    /// Not a number (already reported).
    Invalid,
}

/// A node, with its optional label.
#[derive(Clone, Debug)]
pub struct NodeAst {
    /// `LABEL:` before the node.
    pub label: Option<Ident>,
    /// The span of the node's keyword (or of its formula, for an action).
    pub span: Span,
    /// What the node is.
    pub kind: NodeKindAst,
    /// Its children (a decorator has one).
    pub children: Vec<NodeAst>,
}

/// The kind of a [`NodeAst`].
#[derive(Clone, Debug)]
pub enum NodeKindAst {
    /// `FORMULA;` (or `action FORMULA;`).
    Action(FormulaAst),
    /// `condition FORMULA;`.
    Condition(FormulaAst),
    /// `sequence { … }`.
    Sequence,
    /// `selector { … }` or `fallback { … }`.
    Selector,
    /// `parallel(success = M, failure = K) { … }`.
    Parallel {
        /// `M`.
        success: Bound,
        /// `K`.
        failure: Bound,
    },
    /// `invert NODE`.
    Invert,
    /// `timeout(B) NODE`.
    Timeout(Bound),
    /// `retry(N) NODE`.
    Retry(Bound),
    /// `repeat(N) NODE`.
    Repeat(Bound),
    /// A node that could not be parsed (its error is already reported).
    Error,
}

/// `[a, b]`.
#[derive(Clone, Debug)]
pub struct IntervalAst {
    /// The span of the brackets.
    pub span: Span,
    /// `a`.
    pub lo: Bound,
    /// `b`.
    pub hi: Bound,
}

/// A formula, as written.
#[derive(Clone, Debug)]
pub enum FormulaAst {
    /// `true`.
    True(Span),
    /// `false`.
    False(Span),
    /// A proposition.
    Prop(Ident),
    /// `!φ` (the span of `!`).
    Not(Span, Box<FormulaAst>),
    /// `φ1 && … && φn` (two or more operands, as written without parentheses).
    And(Vec<FormulaAst>),
    /// `φ1 || … || φn` (two or more operands).
    Or(Vec<FormulaAst>),
    /// `φ -> ψ` (the span of `->`).
    Implies(Span, Box<FormulaAst>, Box<FormulaAst>),
    /// `eventually[a, b] φ` or `F[a, b] φ` (the span of the operator).
    Eventually(Span, IntervalAst, Box<FormulaAst>),
    /// `always[a, b] φ` or `G[a, b] φ`.
    Always(Span, IntervalAst, Box<FormulaAst>),
    /// `φ until[a, b] ψ` or `φ U[a, b] ψ`.
    Until(Span, IntervalAst, Box<FormulaAst>, Box<FormulaAst>),
}

impl FormulaAst {
    /// The span of the formula's main operator (or atom).
    pub fn span(&self) -> Span {
        match self {
            FormulaAst::True(s) | FormulaAst::False(s) => *s,
            FormulaAst::Prop(i) => i.span(),
            FormulaAst::Not(s, _)
            | FormulaAst::Implies(s, ..)
            | FormulaAst::Eventually(s, ..)
            | FormulaAst::Always(s, ..)
            | FormulaAst::Until(s, ..) => *s,
            FormulaAst::And(fs) | FormulaAst::Or(fs) => fs.first().map_or_else(Span::call_site, FormulaAst::span),
        }
    }

    /// The direct subformulas, left to right.
    pub fn children(&self) -> Vec<&FormulaAst> {
        match self {
            FormulaAst::True(_) | FormulaAst::False(_) | FormulaAst::Prop(_) => vec![],
            FormulaAst::Not(_, f) | FormulaAst::Eventually(_, _, f) | FormulaAst::Always(_, _, f) => vec![f],
            FormulaAst::And(fs) | FormulaAst::Or(fs) => fs.iter().collect(),
            FormulaAst::Implies(_, l, r) | FormulaAst::Until(_, _, l, r) => vec![l, r],
        }
    }

    /// The first temporal subformula in pre-order (the same one
    /// [`crate::Formula::first_temporal`] finds).
    pub fn first_temporal(&self) -> Option<&FormulaAst> {
        match self {
            FormulaAst::Eventually(..) | FormulaAst::Always(..) | FormulaAst::Until(..) => Some(self),
            _ => self.children().into_iter().find_map(FormulaAst::first_temporal),
        }
    }
}

impl NodeAst {
    /// The nodes of this subtree in pre-order (the order of [`crate::NodeId`]).
    pub fn preorder(&self) -> Vec<&NodeAst> {
        let mut out = Vec::new();
        let mut stack = vec![self];
        while let Some(n) = stack.pop() {
            out.push(n);
            stack.extend(n.children.iter().rev());
        }
        out
    }
}
