//! Errors of reading the JSON formats: where (node, JSON Pointer) and which rule.

use std::fmt;

use serde_json::Value;

use crate::formula::IntervalError;
use crate::tree::{NodeId, TreeErrorKind};

/// A JSON document that is not a valid formula, tree, trace or case.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub struct JsonError {
    /// The offending tree node, in pre-order, when the error is inside a tree.
    pub node: Option<NodeId>,
    /// That node's label, if it has one.
    pub label: Option<String>,
    /// A JSON Pointer (RFC 6901) to the offending value; empty for the whole
    /// document.
    pub pointer: String,
    /// What is wrong.
    pub kind: JsonErrorKind,
}

impl fmt::Display for JsonError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let mut prefixed = false;
        if let Some(node) = self.node {
            write!(f, "{node}")?;
            if let Some(l) = &self.label {
                write!(f, " (`{l}`)")?;
            }
            prefixed = true;
        }
        if !self.pointer.is_empty() {
            if prefixed {
                f.write_str(" ")?;
            }
            write!(f, "at {}", self.pointer)?;
            prefixed = true;
        }
        if prefixed {
            f.write_str(": ")?;
        }
        write!(f, "{}", self.kind)
    }
}

/// The rule a JSON document breaks.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum JsonErrorKind {
    /// The text is not JSON.
    #[error("invalid JSON: {0}")]
    Syntax(String),
    /// A value of the wrong type.
    #[error("expected {expected}, found {found}")]
    Expected {
        /// What was expected.
        expected: &'static str,
        /// What was found.
        found: String,
    },
    /// A key that the object does not take.
    #[error("unknown key `{key}` in {what} (expected {})", what.keys())]
    UnknownKey {
        /// The kind of object.
        what: Shape,
        /// The key.
        key: String,
    },
    /// An object with no key saying what it is.
    #[error("{what} names no kind (expected {})", what.keys())]
    MissingKind {
        /// The kind of object.
        what: Shape,
    },
    /// An object with two keys saying what it is.
    #[error("{what} names two kinds, `{first}` and `{second}` (expected exactly one of {})", what.keys())]
    SeveralKinds {
        /// The kind of object.
        what: Shape,
        /// One kind key.
        first: &'static str,
        /// Another kind key.
        second: &'static str,
    },
    /// A required key is absent.
    #[error("missing key `{0}`")]
    MissingKey(&'static str),
    /// `and` or `or` with no operand.
    #[error("`{0}` needs at least one operand")]
    NoOperands(&'static str),
    /// `implies` without exactly two operands.
    #[error("`implies` needs exactly 2 operands, found {0}")]
    ImpliesArity(usize),
    /// `{"p": ""}`.
    #[error("proposition name is empty")]
    EmptyName,
    /// An interval that is not `0 <= a < b < inf`; `bound` is the bound at fault.
    #[error("bad bound `{bound}` of the interval [{a}, {b}]: {error}")]
    Interval {
        /// `"a"` or `"b"`.
        bound: &'static str,
        /// The lower bound read.
        a: f64,
        /// The upper bound read.
        b: f64,
        /// The rule broken.
        error: IntervalError,
    },
    /// Nested deeper than [`MAX_NESTING`](super::MAX_NESTING).
    #[error("nested deeper than {0} levels")]
    TooDeep(usize),
    /// The tree was read but is invalid ([`Tree::new`](crate::Tree::new)).
    #[error(transparent)]
    Tree(TreeErrorKind),
    /// An observation without a value for one of the tree's propositions.
    #[error("observation {position} has no value for the proposition `{prop}` of the tree")]
    MissingProp {
        /// The position in the trace.
        position: usize,
        /// The proposition.
        prop: String,
    },
}

/// The kinds of JSON object the formats have, as named in errors.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
#[non_exhaustive]
pub enum Shape {
    /// A formula object (`{"p": …}`, `{"ev": …}`, …).
    Formula,
    /// A tree node object.
    TreeNode,
    /// The body of `ev` or `alw`.
    Temporal,
    /// The body of `until`.
    Until,
    /// The body of `par`.
    Parallel,
    /// The body of `timeout`.
    Timeout,
    /// The body of `retry` or `repeat`.
    Counted,
    /// An observation of a trace.
    Observation,
}

impl Shape {
    /// The keys this kind of object takes.
    pub fn keys(self) -> &'static str {
        match self {
            Shape::Formula => "one of `p`, `not`, `and`, `or`, `implies`, `ev`, `alw`, `until`",
            Shape::TreeNode => {
                "`label` and one of `action`, `cond`, `seq`, `sel`, `par`, `not`, `timeout`, `retry`, `repeat`"
            }
            Shape::Temporal => "`a`, `b`, `f`",
            Shape::Until => "`a`, `b`, `l`, `r`",
            Shape::Parallel => "`m`, `k`, `children`",
            Shape::Timeout => "`b`, `child`",
            Shape::Counted => "`n`, `child`",
            Shape::Observation => "`t`, `props`",
        }
    }
}

impl fmt::Display for Shape {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            Shape::Formula => "a formula",
            Shape::TreeNode => "a tree node",
            Shape::Temporal => "a temporal operator",
            Shape::Until => "`until`",
            Shape::Parallel => "`par`",
            Shape::Timeout => "`timeout`",
            Shape::Counted => "`retry`/`repeat`",
            Shape::Observation => "an observation",
        })
    }
}

pub(super) fn describe(v: &Value) -> String {
    match v {
        Value::Null => "null".to_string(),
        Value::Bool(b) => format!("the boolean {b}"),
        Value::Number(n) => format!("the number {n}"),
        Value::String(s) => format!("the string {s:?}"),
        Value::Array(_) => "an array".to_string(),
        Value::Object(_) => "an object".to_string(),
    }
}
