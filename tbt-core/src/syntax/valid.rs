//! The validator: checks a parsed spec and turns it into [`Node`] and
//! [`Formula`] values.
//!
//! Every rule of the tree itself (thresholds, counts, labels, conditions,
//! empty composites) is the rule of [`Tree::validate_all`]; the validator only
//! maps its errors to the offending tokens, so the macro, the text format and
//! the builder API report the same texts. Intervals go through
//! [`Interval::new`] for the same reason.

use std::collections::HashSet;

use proc_macro2::{Ident, Span};

use super::ast::*;
use super::error::{DiagnosticKind as Kind, Error};
use crate::formula::{Formula, Interval, IntervalError};
use crate::tree::{Node, Tree, TreeErrorKind};

/// The errors of one validation, collected (serde's `Ctxt` habit).
#[derive(Default)]
pub(crate) struct Errors {
    errors: Vec<Error>,
}

impl Errors {
    pub(crate) fn error(&mut self, kind: Kind, span: Span, msg: impl std::fmt::Display) {
        self.errors.push(Error::new(kind, span, msg));
    }

    /// An error over the tokens from `start` to `end`.
    pub(crate) fn error_range(&mut self, kind: Kind, start: Span, end: Span, msg: impl std::fmt::Display) {
        self.errors.push(Error::range(kind, start, end, msg));
    }

    pub(crate) fn into_errors(self) -> Vec<Error> {
        self.errors
    }
}

/// A bound once constants are looked up.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) enum Value {
    /// Known now.
    Known(f64),
    /// A Rust constant: known only to the compiler (checked by const assertions).
    Deferred,
    /// Wrong, and already reported.
    Invalid,
}

/// How names are resolved.
pub(crate) struct Scope<'a> {
    pub(crate) mode: Mode,
    /// `None`: every proposition name is accepted (bare nodes and formulas).
    pub(crate) props: Option<HashSet<String>>,
    pub(crate) consts: &'a [(String, f64)],
}

fn is_infinity(path: &syn::Path) -> bool {
    let segs: Vec<String> = path.segments.iter().map(|s| s.ident.to_string()).collect();
    let segs: Vec<&str> = segs.iter().map(String::as_str).collect();
    matches!(
        segs.as_slice(),
        ["inf"] | ["infinity"] | ["INFINITY"] | ["f64", "INFINITY"] | ["std" | "core", "f64", "INFINITY"]
    )
}

impl Scope<'_> {
    pub(crate) fn value(&self, b: &Bound, errors: &mut Errors) -> Value {
        match &b.value {
            BoundValue::Number { value, .. } => Value::Known(*value),
            BoundValue::Invalid => Value::Invalid,
            BoundValue::Const(path) => {
                if let Some(id) = path.get_ident()
                    && let Some((_, v)) = self.consts.iter().find(|(n, _)| id == n)
                {
                    return Value::Known(*v);
                }
                if is_infinity(path) {
                    return Value::Known(f64::INFINITY);
                }
                match self.mode {
                    Mode::Rust => Value::Deferred,
                    Mode::Text => {
                        let name = quote_path(path);
                        if path.get_ident().is_some() {
                            errors.error(
                                Kind::UnknownConstant,
                                b.span,
                                format!("unknown constant `{name}`: declare it with `const {name} = NUMBER;`"),
                            );
                        } else {
                            errors.error(
                                Kind::Number,
                                b.span,
                                format!("expected a number or a constant name, found `{name}`"),
                            );
                        }
                        Value::Invalid
                    }
                }
            }
        }
    }

    /// A whole-number argument (`retry(N)`, `M`, `K`).
    fn count(&self, b: &Bound, what: &str, errors: &mut Errors) -> Value {
        match self.value(b, errors) {
            Value::Known(v) => {
                let integer = matches!(b.value, BoundValue::Number { integer: true, .. })
                    || (matches!(b.value, BoundValue::Const(_)) && v.fract() == 0.0);
                if !integer || !v.is_finite() {
                    errors.error_range(
                        Kind::Number,
                        b.span,
                        b.end,
                        format!("{what} must be a whole number, found {v}"),
                    );
                    Value::Invalid
                } else if v < 0.0 {
                    errors.error_range(Kind::Number, b.span, b.end, format!("{what} must be at least 1, found {v}"));
                    Value::Invalid
                } else if v >= 2f64.powi(53) {
                    errors.error_range(Kind::Number, b.span, b.end, format!("{what} is too large: {v}"));
                    Value::Invalid
                } else {
                    Value::Known(v)
                }
            }
            other => other,
        }
    }

    /// Checks `[a, b]`; returns the interval to build with (a stand-in if it
    /// is not known now or is wrong).
    pub(crate) fn interval(&self, iv: &IntervalAst, errors: &mut Errors) -> Interval {
        let stand_in = Interval::new(0.0, 1.0).expect("valid");
        let (lo, hi) = (self.value(&iv.lo, errors), self.value(&iv.hi, errors));
        let err = match (lo, hi) {
            (Value::Known(a), Value::Known(b)) => match Interval::new(a, b) {
                Ok(i) => return i,
                Err(e) => Some(e),
            },
            (Value::Known(a), _) if a < 0.0 => Some(IntervalError::Negative),
            (Value::Known(a), _) if a.is_infinite() => Some(IntervalError::Unbounded),
            (_, Value::Known(b)) if b.is_infinite() => Some(IntervalError::Unbounded),
            (_, Value::Known(b)) if b < 0.0 => Some(IntervalError::Negative),
            _ => None,
        };
        if let Some(e) = err {
            match e {
                IntervalError::Negative if matches!(lo, Value::Known(a) if a < 0.0) => {
                    errors.error_range(Kind::Interval(e), iv.lo.span, iv.lo.end, e)
                }
                IntervalError::Unbounded if matches!(hi, Value::Known(b) if b.is_infinite()) => {
                    errors.error_range(Kind::Interval(e), iv.hi.span, iv.hi.end, e)
                }
                _ => errors.error(Kind::Interval(e), iv.span, e),
            }
        }
        stand_in
    }

    /// The formula, with every proposition checked.
    pub(crate) fn formula(&self, f: &FormulaAst, errors: &mut Errors) -> Formula {
        match f {
            FormulaAst::True(_) => Formula::True,
            FormulaAst::False(_) => Formula::False,
            FormulaAst::Prop(p) => {
                let name = p.to_string();
                if let Some(props) = &self.props
                    && !props.contains(&name)
                {
                    let how = match self.mode {
                        Mode::Rust => format!("prop {name} = |state| …;"),
                        Mode::Text => format!("prop {name} = EXPRESSION;"),
                    };
                    errors.error(
                        Kind::UnknownProp,
                        p.span(),
                        format!("unknown prop `{name}`: declare it with `{how}`"),
                    );
                }
                Formula::Prop(name)
            }
            FormulaAst::Not(_, x) => self.formula(x, errors).not(),
            FormulaAst::And(xs) => Formula::And(xs.iter().map(|x| self.formula(x, errors)).collect()),
            FormulaAst::Or(xs) => Formula::Or(xs.iter().map(|x| self.formula(x, errors)).collect()),
            FormulaAst::Implies(_, l, r) => self.formula(l, errors).implies(self.formula(r, errors)),
            FormulaAst::Eventually(_, iv, x) => {
                Formula::Eventually(self.interval(iv, errors), Box::new(self.formula(x, errors)))
            }
            FormulaAst::Always(_, iv, x) => {
                Formula::Always(self.interval(iv, errors), Box::new(self.formula(x, errors)))
            }
            FormulaAst::Until(_, iv, l, r) => {
                let i = self.interval(iv, errors);
                Formula::Until(i, Box::new(self.formula(l, errors)), Box::new(self.formula(r, errors)))
            }
        }
    }

    /// The node as a [`Node`] value (stand-ins where a value is deferred or
    /// wrong), before the tree rules are checked.
    fn node(&self, n: &NodeAst, errors: &mut Errors) -> Node {
        // Recursive: the parser bounds the depth by `NEST_LIMIT`.
        let kids: Vec<Node> = n.children.iter().map(|c| self.node(c, errors)).collect();
        let count = |b: &Bound, what: &str, errors: &mut Errors| match self.count(b, what, errors) {
            Value::Known(v) => v as u64,
            _ => 1,
        };
        let node = match &n.kind {
            NodeKindAst::Action(f) => Node::action(self.formula(f, errors)),
            NodeKindAst::Condition(f) => Node::condition(self.formula(f, errors)),
            NodeKindAst::Sequence => Node::sequence(kids),
            NodeKindAst::Selector => Node::selector(kids),
            NodeKindAst::Parallel { success, failure } => {
                let m = count(success, "the success threshold M", errors) as usize;
                let k = count(failure, "the failure threshold K", errors) as usize;
                let (m, k) = match (self.value_quiet(success), self.value_quiet(failure)) {
                    // A deferred M leaves K unknowable, and the other way round.
                    (Value::Deferred, _) | (_, Value::Deferred) => (1, 1),
                    _ => (m, k),
                };
                Node::parallel(m, k, kids)
            }
            NodeKindAst::Invert => Node::invert(one(kids)),
            NodeKindAst::Timeout(b) => {
                let v = match self.value(b, errors) {
                    Value::Known(v) => v,
                    _ => 1.0,
                };
                Node::timeout(v, one(kids))
            }
            NodeKindAst::Retry(b) => Node::retry(count(b, "the retry count", errors), one(kids)),
            NodeKindAst::Repeat(b) => Node::repeat(count(b, "the repeat count", errors), one(kids)),
            NodeKindAst::Error => Node::action(Formula::True),
        };
        match &n.label {
            Some(l) => node.label(l.to_string()),
            None => node,
        }
    }

    fn value_quiet(&self, b: &Bound) -> Value {
        self.value(b, &mut Errors::default())
    }

    /// Validates a tree: its formulas, its bounds, and the rules of
    /// [`Tree::validate_all`], each error at its tokens.
    pub(crate) fn tree(&self, root: &NodeAst, errors: &mut Errors) -> Option<Tree> {
        let node = self.node(root, errors);
        match Tree::validate_all(node) {
            Ok(t) => Some(t),
            Err(errs) => {
                let order = root.preorder();
                for e in errs {
                    let Some(n) = order.get(e.node.index()) else {
                        errors.error(Kind::Tree(e.kind.clone()), root.span, &e.kind);
                        continue;
                    };
                    let bound = match (&e.kind, &n.kind) {
                        (TreeErrorKind::SuccessThreshold { .. }, NodeKindAst::Parallel { success, .. }) => {
                            Some(success)
                        }
                        (TreeErrorKind::FailureThreshold { .. }, NodeKindAst::Parallel { failure, .. }) => {
                            Some(failure)
                        }
                        (TreeErrorKind::TimeoutBound(_), NodeKindAst::Timeout(b)) => Some(b),
                        (TreeErrorKind::ZeroCount(_), NodeKindAst::Retry(b) | NodeKindAst::Repeat(b)) => Some(b),
                        _ => None,
                    };
                    if let Some(b) = bound {
                        errors.error_range(Kind::Tree(e.kind.clone()), b.span, b.end, &e.kind);
                        continue;
                    }
                    let span = match (&e.kind, &n.kind) {
                        (TreeErrorKind::TemporalCondition { .. }, NodeKindAst::Condition(f)) => {
                            f.first_temporal().map_or(n.span, FormulaAst::span)
                        }
                        (TreeErrorKind::DuplicateLabel { .. } | TreeErrorKind::EmptyLabel, _) => {
                            n.label.as_ref().map_or(n.span, Ident::span)
                        }
                        _ => n.span,
                    };
                    errors.error(Kind::Tree(e.kind.clone()), span, &e.kind);
                }
                None
            }
        }
    }
}

fn one(mut kids: Vec<Node>) -> Node {
    kids.pop().unwrap_or_else(|| Node::action(Formula::True))
}

pub(crate) fn quote_path(p: &syn::Path) -> String {
    let mut s = String::new();
    if p.leading_colon.is_some() {
        s.push_str("::");
    }
    for (i, seg) in p.segments.iter().enumerate() {
        if i > 0 {
            s.push_str("::");
        }
        s.push_str(&seg.ident.to_string());
    }
    s
}

/// The name of a node-enum variant for a label: `reach_a` → `ReachA`.
pub fn variant_name(label: &str) -> String {
    let mut out = String::new();
    for part in label.split('_').filter(|p| !p.is_empty()) {
        let mut cs = part.chars();
        if let Some(c) = cs.next() {
            out.extend(c.to_uppercase());
            out.push_str(cs.as_str());
        }
    }
    if out.is_empty() || out.starts_with(|c: char| c.is_ascii_digit()) || out == "Self" {
        out.insert(0, 'N');
    }
    out
}

/// Checks the names declared by a spec: constants, props and (in Rust mode)
/// the node-enum variants of the labels.
pub(crate) fn declarations(spec: &SpecAst, errors: &mut Errors) -> Vec<(String, f64)> {
    let mut consts: Vec<(String, f64)> = Vec::new();
    for c in &spec.consts {
        let name = c.name.to_string();
        if consts.iter().any(|(n, _)| *n == name) {
            errors.error(
                Kind::Duplicate,
                c.name.span(),
                format!("duplicate constant `{name}`: a constant of that name is already declared"),
            );
            continue;
        }
        match &c.value.value {
            BoundValue::Number { value, .. } => consts.push((name, *value)),
            BoundValue::Const(_) => errors.error(Kind::Number, c.value.span, "a constant's value must be a number"),
            BoundValue::Invalid => {}
        }
    }
    let mut seen: HashSet<String> = HashSet::with_capacity(spec.props.len());
    for p in &spec.props {
        let name = p.name.to_string();
        if seen.contains(&name) {
            errors.error(
                Kind::Duplicate,
                p.name.span(),
                format!("duplicate prop `{name}`: a prop of that name is already declared"),
            );
        } else {
            seen.insert(name);
        }
    }
    if spec.state.is_some()
        && let Some(root) = &spec.root
    {
        let mut variants: Vec<(String, String)> = Vec::new();
        for n in root.preorder() {
            let Some(l) = &n.label else { continue };
            let (label, v) = (l.to_string(), variant_name(&l.to_string()));
            match variants.iter().find(|(_, w)| *w == v) {
                Some((first, _)) if *first != label => errors.error(
                    Kind::Duplicate,
                    l.span(),
                    format!("labels `{first}` and `{label}` both name the variant `{v}` of the node enum: rename one"),
                ),
                Some(_) => {}
                None => variants.push((label, v)),
            }
        }
    }
    consts
}
