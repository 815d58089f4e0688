//! The JSON interchange formats of `INTERCHANGE.md`: formulas, trees, traces,
//! node statuses, verdicts, and the cases and results of `tbt replay`.
//!
//! [`Formula`], [`Node`] and [`Tree`] implement `serde::Serialize` and
//! `serde::Deserialize` in these formats; a [`Tree`] is validated with
//! [`Tree::new`] when it is read. The `*_from_json` and `parse_*` functions
//! return a [`JsonError`] that says where the mistake is: the node in
//! pre-order (with its label), a JSON Pointer (RFC 6901) to the offending
//! value, and the rule broken.
//!
//! Numbers are read correctly rounded (the nearest double), so a bound such as
//! `0.1` is the same double as the literal `0.1` in Rust.
//!
//! ```
//! use tbt_core::interchange::{self, Snapshot, StatusEntry};
//! use tbt_core::{Formula, Node, NodeId, NodeStatus, Ternary, Tree};
//!
//! let json = r#"{"seq": [
//!     {"label": "reach", "action": {"ev": {"a": 0, "b": 10, "f": {"p": "at_a"}}}},
//!     {"cond": {"not": {"p": "low"}}}
//! ]}"#;
//! let tree = interchange::parse_tree(json).unwrap();
//! assert_eq!(tree.find("reach"), Some(NodeId(1)));
//! assert_eq!(tree.props(), ["at_a", "low"]);
//! // Writing gives back the same tree.
//! let again: Tree = serde_json::from_str(&serde_json::to_string(&tree).unwrap()).unwrap();
//! assert_eq!(again, tree);
//!
//! // Errors name the node (pre-order), the place, and the rule.
//! let bad = r#"{"seq": [{"cond": {"p": "a"}}, {"action": {"alw": {"a": 2, "b": 1, "f": true}}}]}"#;
//! let err = interchange::parse_tree(bad).unwrap_err();
//! assert_eq!(err.node, Some(NodeId(2)));
//! assert_eq!(err.pointer, "/seq/1/action/alw/b");
//!
//! // Replaying a trace through the monitor.
//! let trace = interchange::parse_trace(
//!     r#"[{"t": 0, "props": {"at_a": false, "low": false}},
//!         {"t": 1, "props": {"at_a": true, "low": false}}]"#,
//! )
//! .unwrap();
//! let run = interchange::replay_monitor(&tree, &trace).unwrap();
//! assert_eq!(run.verdicts, [Ternary::Running, Ternary::Success]);
//! assert_eq!(run.decided_at, [None, Some(1)]);
//! let status = |i: u32| StatusEntry { node: NodeId(i), status: run.last.status.as_ref().unwrap()[i as usize] };
//! assert_eq!(
//!     serde_json::to_string(&status(2)).unwrap(),
//!     r#"{"node":2,"state":"done","value":"S","start":1,"at":1}"#
//! );
//! ```

use std::collections::BTreeMap;
use std::fmt;

use serde::de::{self, Deserialize, Deserializer};
use serde::ser::{self, Serialize, SerializeMap, Serializer};
use serde_json::{Map, Value};

use crate::formula::{Formula, Interval, IntervalError};
use crate::monitor::{BuildError, Monitor, NodeStatus, Verdict};
use crate::props::Props;
use crate::ternary::Ternary;
use crate::trace::{Observation, ObservationError};
use crate::tree::{Node, NodeId, NodeKind, Tree, TreeErrorKind};

/// The deepest nesting of JSON values the converters follow.
///
/// Text parsed by `serde_json` is limited to 128 levels already; this limit
/// protects the converters (which recurse) from deeper [`Value`]s built in
/// memory. It is above the deepest tree [`Tree::new`] accepts.
pub const MAX_NESTING: usize = 300;

// ---------------------------------------------------------------------------
// Errors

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
    /// Nested deeper than [`MAX_NESTING`].
    #[error("nested deeper than {0} levels")]
    TooDeep(usize),
    /// The tree was read but is invalid ([`Tree::new`]).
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

fn describe(v: &Value) -> String {
    match v {
        Value::Null => "null".to_string(),
        Value::Bool(b) => format!("the boolean {b}"),
        Value::Number(n) => format!("the number {n}"),
        Value::String(s) => format!("the string {s:?}"),
        Value::Array(_) => "an array".to_string(),
        Value::Object(_) => "an object".to_string(),
    }
}

// ---------------------------------------------------------------------------
// JSON Pointers, built without allocation until an error needs one

#[derive(Clone, Copy)]
enum Seg<'a> {
    Key(&'a str),
    Index(usize),
}

#[derive(Clone, Copy)]
struct Path<'a> {
    parent: Option<&'a Path<'a>>,
    seg: Option<Seg<'a>>,
}

impl<'a> Path<'a> {
    const ROOT: Path<'static> = Path { parent: None, seg: None };

    fn key<'b>(&'b self, k: &'b str) -> Path<'b>
    where
        'a: 'b,
    {
        Path { parent: Some(self), seg: Some(Seg::Key(k)) }
    }

    fn index<'b>(&'b self, i: usize) -> Path<'b>
    where
        'a: 'b,
    {
        Path { parent: Some(self), seg: Some(Seg::Index(i)) }
    }

    fn render(&self) -> String {
        let mut segs = Vec::new();
        let mut p = Some(self);
        while let Some(x) = p {
            if let Some(s) = x.seg {
                segs.push(s);
            }
            p = x.parent;
        }
        let mut out = String::new();
        for s in segs.into_iter().rev() {
            out.push('/');
            match s {
                Seg::Key(k) => out.push_str(&k.replace('~', "~0").replace('/', "~1")),
                Seg::Index(i) => out.push_str(&i.to_string()),
            }
        }
        out
    }

    fn err(&self, kind: JsonErrorKind) -> Box<JsonError> {
        Box::new(JsonError { node: None, label: None, pointer: self.render(), kind })
    }

    fn expected(&self, expected: &'static str, found: &Value) -> Box<JsonError> {
        self.err(JsonErrorKind::Expected { expected, found: describe(found) })
    }
}

// ---------------------------------------------------------------------------
// Reading helpers

/// Errors are boxed while reading, to keep deep recursion light on the stack.
type Read<T> = Result<T, Box<JsonError>>;

fn object<'v>(v: &'v Value, path: &Path, expected: &'static str) -> Read<&'v Map<String, Value>> {
    v.as_object().ok_or_else(|| path.expected(expected, v))
}

fn array<'v>(v: &'v Value, path: &Path, expected: &'static str) -> Read<&'v [Value]> {
    v.as_array().map(Vec::as_slice).ok_or_else(|| path.expected(expected, v))
}

/// Refuses keys outside `allowed`.
fn check_keys(m: &Map<String, Value>, path: &Path, what: Shape, allowed: &[&str]) -> Read<()> {
    match m.keys().find(|k| !allowed.contains(&k.as_str())) {
        Some(k) => Err(path.err(JsonErrorKind::UnknownKey { what, key: k.clone() })),
        None => Ok(()),
    }
}

fn field<'v>(m: &'v Map<String, Value>, path: &Path, key: &'static str) -> Read<&'v Value> {
    m.get(key).ok_or_else(|| path.err(JsonErrorKind::MissingKey(key)))
}

fn number(v: &Value, path: &Path) -> Read<f64> {
    match v {
        Value::Number(n) => n.as_f64().ok_or_else(|| path.expected("a number", v)),
        _ => Err(path.expected("a number", v)),
    }
}

fn count(v: &Value, path: &Path) -> Read<u64> {
    v.as_u64().ok_or_else(|| path.expected("a non-negative integer", v))
}

fn size(v: &Value, path: &Path) -> Read<usize> {
    usize::try_from(count(v, path)?).map_err(|_| path.expected("a non-negative integer that fits in usize", v))
}

/// Finds the one key of `m` in `kinds`; other keys must be in `extra`.
fn single_kind<'v>(
    m: &'v Map<String, Value>,
    path: &Path,
    what: Shape,
    kinds: &[&'static str],
    extra: &[&str],
) -> Read<(&'static str, &'v Value)> {
    let mut found: Option<(&'static str, &'v Value)> = None;
    for (k, v) in m {
        if let Some(&kind) = kinds.iter().find(|x| **x == k.as_str()) {
            if let Some((first, _)) = found {
                return Err(path.err(JsonErrorKind::SeveralKinds { what, first, second: kind }));
            }
            found = Some((kind, v));
        } else if !extra.contains(&k.as_str()) {
            return Err(path.err(JsonErrorKind::UnknownKey { what, key: k.clone() }));
        }
    }
    found.ok_or_else(|| path.err(JsonErrorKind::MissingKind { what }))
}

// ---------------------------------------------------------------------------
// Formulas

const FORMULA_KINDS: &[&str] = &["p", "not", "and", "or", "implies", "ev", "alw", "until"];
const FORMULA_VALUE: &str = "a formula (true, false or an object)";

fn interval(m: &Map<String, Value>, path: &Path) -> Read<Interval> {
    let a = number(field(m, path, "a")?, &path.key("a"))?;
    let b = number(field(m, path, "b")?, &path.key("b"))?;
    Interval::new(a, b).map_err(|error| {
        let bound = match error {
            IntervalError::Negative => "a",
            IntervalError::NotANumber if a.is_nan() => "a",
            IntervalError::Unbounded if a.is_infinite() => "a",
            _ => "b",
        };
        path.key(bound).err(JsonErrorKind::Interval { bound, a, b, error })
    })
}

fn formula_at(v: &Value, path: &Path, depth: usize) -> Read<Formula> {
    if depth > MAX_NESTING {
        return Err(path.err(JsonErrorKind::TooDeep(MAX_NESTING)));
    }
    let m = match v {
        Value::Bool(true) => return Ok(Formula::True),
        Value::Bool(false) => return Ok(Formula::False),
        Value::Object(m) => m,
        _ => return Err(path.expected(FORMULA_VALUE, v)),
    };
    let (key, body) = single_kind(m, path, Shape::Formula, FORMULA_KINDS, &[])?;
    let p = path.key(key);
    match key {
        "p" => match body {
            Value::String(s) if s.is_empty() => Err(p.err(JsonErrorKind::EmptyName)),
            Value::String(s) => Ok(Formula::Prop(s.clone())),
            _ => Err(p.expected("a proposition name (a string)", body)),
        },
        "not" => Ok(Formula::Not(Box::new(formula_at(body, &p, depth + 1)?))),
        "and" | "or" | "implies" => connective(key, body, &p, depth),
        "ev" | "alw" => unary_temporal(key, body, &p, depth),
        _ => until(body, &p, depth),
    }
}

fn connective(key: &'static str, body: &Value, p: &Path, depth: usize) -> Read<Formula> {
    let xs = array(body, p, if key == "implies" { "an array of two formulas" } else { "an array of formulas" })?;
    if key == "implies" && xs.len() != 2 {
        return Err(p.err(JsonErrorKind::ImpliesArity(xs.len())));
    }
    if xs.is_empty() {
        return Err(p.err(JsonErrorKind::NoOperands(key)));
    }
    let mut fs = Vec::with_capacity(xs.len());
    for (i, x) in xs.iter().enumerate() {
        fs.push(formula_at(x, &p.index(i), depth + 1)?);
    }
    Ok(match key {
        "and" => Formula::And(fs),
        "or" => Formula::Or(fs),
        _ => match <[Formula; 2]>::try_from(fs) {
            Ok([l, r]) => Formula::Implies(Box::new(l), Box::new(r)),
            Err(fs) => return Err(p.err(JsonErrorKind::ImpliesArity(fs.len()))),
        },
    })
}

fn unary_temporal(key: &str, body: &Value, p: &Path, depth: usize) -> Read<Formula> {
    let m = object(body, p, "an object {\"a\", \"b\", \"f\"}")?;
    check_keys(m, p, Shape::Temporal, &["a", "b", "f"])?;
    let i = interval(m, p)?;
    let f = Box::new(formula_at(field(m, p, "f")?, &p.key("f"), depth + 1)?);
    Ok(if key == "ev" { Formula::Eventually(i, f) } else { Formula::Always(i, f) })
}

fn until(body: &Value, p: &Path, depth: usize) -> Read<Formula> {
    let m = object(body, p, "an object {\"a\", \"b\", \"l\", \"r\"}")?;
    check_keys(m, p, Shape::Until, &["a", "b", "l", "r"])?;
    let i = interval(m, p)?;
    let l = Box::new(formula_at(field(m, p, "l")?, &p.key("l"), depth + 1)?);
    let r = Box::new(formula_at(field(m, p, "r")?, &p.key("r"), depth + 1)?);
    Ok(Formula::Until(i, l, r))
}

/// Reads a formula from a JSON value.
pub fn formula_from_json(v: &Value) -> Result<Formula, JsonError> {
    formula_at(v, &Path::ROOT, 0).map_err(|e| *e)
}

/// Reads a formula from JSON text.
///
/// ```
/// use tbt_core::{Formula, interchange::parse_formula};
/// let f = parse_formula(r#"{"until": {"a": 0, "b": 5, "l": {"p": "p"}, "r": {"p": "q"}}}"#).unwrap();
/// assert_eq!(f, Formula::until(Formula::prop("p"), 0.0, 5.0, Formula::prop("q")).unwrap());
/// ```
pub fn parse_formula(json: &str) -> Result<Formula, JsonError> {
    formula_from_json(&parse_value(json)?)
}

fn parse_value(json: &str) -> Result<Value, JsonError> {
    serde_json::from_str(json).map_err(|e| *Path::ROOT.err(JsonErrorKind::Syntax(e.to_string())))
}

#[derive(serde::Serialize)]
struct UnaryBody<'a> {
    a: f64,
    b: f64,
    f: &'a Formula,
}

#[derive(serde::Serialize)]
struct UntilBody<'a> {
    a: f64,
    b: f64,
    l: &'a Formula,
    r: &'a Formula,
}

/// Writes the JSON form of INTERCHANGE.md. An empty conjunction is written
/// `true` and an empty disjunction `false` (their meaning), since the format
/// has no n-ary operator without operands.
impl Serialize for Formula {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        let mut m = match self {
            Formula::True => return s.serialize_bool(true),
            Formula::False => return s.serialize_bool(false),
            Formula::And(xs) if xs.is_empty() => return s.serialize_bool(true),
            Formula::Or(xs) if xs.is_empty() => return s.serialize_bool(false),
            _ => s.serialize_map(Some(1))?,
        };
        match self {
            Formula::Prop(p) => m.serialize_entry("p", p)?,
            Formula::Not(f) => m.serialize_entry("not", f)?,
            Formula::And(xs) => m.serialize_entry("and", xs)?,
            Formula::Or(xs) => m.serialize_entry("or", xs)?,
            Formula::Implies(l, r) => m.serialize_entry("implies", &[l, r])?,
            Formula::Eventually(i, f) => m.serialize_entry("ev", &UnaryBody { a: i.lo(), b: i.hi(), f })?,
            Formula::Always(i, f) => m.serialize_entry("alw", &UnaryBody { a: i.lo(), b: i.hi(), f })?,
            Formula::Until(i, l, r) => m.serialize_entry("until", &UntilBody { a: i.lo(), b: i.hi(), l, r })?,
            Formula::True | Formula::False => unreachable!("handled above"),
        }
        m.end()
    }
}

/// Reads the JSON form of INTERCHANGE.md (errors as [`formula_from_json`]).
impl<'de> Deserialize<'de> for Formula {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Formula, D::Error> {
        formula_from_json(&Value::deserialize(d)?).map_err(de::Error::custom)
    }
}

// ---------------------------------------------------------------------------
// Trees

const NODE_KINDS: &[&str] = &["action", "cond", "seq", "sel", "par", "not", "timeout", "retry", "repeat"];

/// Reads nodes in pre-order, remembering where each one is.
///
/// Each node kind is read by its own small function, so that one level of
/// nesting takes little stack even in unoptimized builds.
struct NodeReader {
    pointers: Vec<String>,
}

impl NodeReader {
    fn node(&mut self, v: &Value, path: &Path, depth: usize) -> Read<Node> {
        let id = NodeId(u32::try_from(self.pointers.len()).unwrap_or(u32::MAX));
        self.pointers.push(path.render());
        let mut label = None;
        let r = self.node_body(v, path, depth, &mut label);
        r.map_err(|mut e| {
            if e.node.is_none() {
                e.node = Some(id);
                e.label = label;
            }
            e
        })
    }

    fn node_body(&mut self, v: &Value, path: &Path, depth: usize, label: &mut Option<String>) -> Read<Node> {
        if depth > MAX_NESTING {
            return Err(path.err(JsonErrorKind::TooDeep(MAX_NESTING)));
        }
        let m = object(v, path, "a tree node (an object)")?;
        match m.get("label") {
            None => {}
            Some(Value::String(s)) => *label = Some(s.clone()),
            Some(other) => return Err(path.key("label").expected("a label (a string)", other)),
        }
        let (key, body) = single_kind(m, path, Shape::TreeNode, NODE_KINDS, &["label"])?;
        let p = path.key(key);
        let node = match key {
            "action" => Node::action(formula_at(body, &p, depth + 1)?),
            "cond" => Node::condition(formula_at(body, &p, depth + 1)?),
            "seq" | "sel" => self.composite(key, body, &p, depth)?,
            "par" => self.parallel(body, &p, depth)?,
            "not" => Node::invert(self.node(body, &p, depth + 1)?),
            "timeout" => self.timeout(body, &p, depth)?,
            _ => self.counted(key, body, &p, depth)?,
        };
        Ok(match label.take() {
            Some(l) => node.label(l),
            None => node,
        })
    }

    fn composite(&mut self, key: &str, body: &Value, p: &Path, depth: usize) -> Read<Node> {
        let children = self.children(array(body, p, "an array of tree nodes")?, p, depth)?;
        Ok(if key == "seq" { Node::sequence(children) } else { Node::selector(children) })
    }

    fn parallel(&mut self, body: &Value, p: &Path, depth: usize) -> Read<Node> {
        let m = object(body, p, "an object {\"m\", \"k\", \"children\"}")?;
        check_keys(m, p, Shape::Parallel, &["m", "k", "children"])?;
        let success = size(field(m, p, "m")?, &p.key("m"))?;
        let failure = size(field(m, p, "k")?, &p.key("k"))?;
        let cp = p.key("children");
        let xs = array(field(m, p, "children")?, &cp, "an array of tree nodes")?;
        Ok(Node::parallel(success, failure, self.children(xs, &cp, depth)?))
    }

    fn timeout(&mut self, body: &Value, p: &Path, depth: usize) -> Read<Node> {
        let m = object(body, p, "an object {\"b\", \"child\"}")?;
        check_keys(m, p, Shape::Timeout, &["b", "child"])?;
        let b = number(field(m, p, "b")?, &p.key("b"))?;
        Ok(Node::timeout(b, self.node(field(m, p, "child")?, &p.key("child"), depth + 1)?))
    }

    fn counted(&mut self, key: &str, body: &Value, p: &Path, depth: usize) -> Read<Node> {
        let m = object(body, p, "an object {\"n\", \"child\"}")?;
        check_keys(m, p, Shape::Counted, &["n", "child"])?;
        let n = count(field(m, p, "n")?, &p.key("n"))?;
        let child = self.node(field(m, p, "child")?, &p.key("child"), depth + 1)?;
        Ok(if key == "retry" { Node::retry(n, child) } else { Node::repeat(n, child) })
    }

    fn children(&mut self, xs: &[Value], path: &Path, depth: usize) -> Read<Vec<Node>> {
        let mut out = Vec::with_capacity(xs.len());
        for (i, x) in xs.iter().enumerate() {
            out.push(self.node(x, &path.index(i), depth + 1)?);
        }
        Ok(out)
    }
}

fn tree_at(v: &Value, path: &Path) -> Read<Tree> {
    let mut reader = NodeReader { pointers: Vec::new() };
    let root = reader.node(v, path, 0)?;
    Tree::new(root).map_err(|e| {
        Box::new(JsonError {
            pointer: reader.pointers.get(e.node.index()).cloned().unwrap_or_default(),
            node: Some(e.node),
            label: e.label,
            kind: JsonErrorKind::Tree(e.kind),
        })
    })
}

/// Reads a tree as written (not validated) from a JSON value.
pub fn node_from_json(v: &Value) -> Result<Node, JsonError> {
    NodeReader { pointers: Vec::new() }.node(v, &Path::ROOT, 0).map_err(|e| *e)
}

/// Reads and validates a tree from a JSON value.
pub fn tree_from_json(v: &Value) -> Result<Tree, JsonError> {
    tree_at(v, &Path::ROOT).map_err(|e| *e)
}

/// Reads and validates a tree from JSON text.
///
/// ```
/// use tbt_core::{NodeId, interchange::parse_tree};
/// let e = parse_tree(r#"{"par": {"m": 3, "k": 1, "children": [{"cond": true}]}}"#).unwrap_err();
/// assert_eq!(e.node, Some(NodeId(0)));
/// assert!(e.to_string().contains("success threshold M = 3"), "{e}");
/// ```
pub fn parse_tree(json: &str) -> Result<Tree, JsonError> {
    tree_from_json(&parse_value(json)?)
}

#[derive(serde::Serialize)]
struct ParBody<'a> {
    m: usize,
    k: usize,
    children: &'a [Node],
}

#[derive(serde::Serialize)]
struct TimeoutBody<'a> {
    b: f64,
    child: &'a Node,
}

#[derive(serde::Serialize)]
struct CountBody<'a> {
    n: u64,
    child: &'a Node,
}

/// Writes the JSON form of INTERCHANGE.md, `"label"` first. A node whose
/// number of children its kind cannot have (a decorator without exactly one
/// child, a leaf with children) is an error.
impl Serialize for Node {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        let n = self.children.len();
        let arity = match &self.kind {
            k if k.is_leaf() => Some(0),
            k if k.is_decorator() => Some(1),
            _ => None,
        };
        if let Some(expected) = arity.filter(|&a| a != n) {
            return Err(ser::Error::custom(format!(
                "a `{}` node must have {expected} child(ren), found {n}",
                self.kind.keyword()
            )));
        }
        let mut m = s.serialize_map(Some(1 + usize::from(self.label.is_some())))?;
        if let Some(l) = &self.label {
            m.serialize_entry("label", l)?;
        }
        let c = &self.children;
        match &self.kind {
            NodeKind::Action(f) => m.serialize_entry("action", f)?,
            NodeKind::Condition(f) => m.serialize_entry("cond", f)?,
            NodeKind::Sequence => m.serialize_entry("seq", c)?,
            NodeKind::Selector => m.serialize_entry("sel", c)?,
            NodeKind::Parallel { success, failure } => {
                m.serialize_entry("par", &ParBody { m: *success, k: *failure, children: c })?
            }
            NodeKind::Not => m.serialize_entry("not", &c[0])?,
            NodeKind::Timeout(b) => m.serialize_entry("timeout", &TimeoutBody { b: *b, child: &c[0] })?,
            NodeKind::Retry(k) => m.serialize_entry("retry", &CountBody { n: *k, child: &c[0] })?,
            NodeKind::Repeat(k) => m.serialize_entry("repeat", &CountBody { n: *k, child: &c[0] })?,
        }
        m.end()
    }
}

/// Reads the JSON form of INTERCHANGE.md without validating it.
impl<'de> Deserialize<'de> for Node {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Node, D::Error> {
        node_from_json(&Value::deserialize(d)?).map_err(de::Error::custom)
    }
}

/// Writes the root node's JSON form.
impl Serialize for Tree {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        self.root().serialize(s)
    }
}

/// Reads and validates a tree (errors as [`tree_from_json`]).
impl<'de> Deserialize<'de> for Tree {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Tree, D::Error> {
        tree_from_json(&Value::deserialize(d)?).map_err(de::Error::custom)
    }
}

// ---------------------------------------------------------------------------
// Traces

fn trace_at(v: &Value, path: &Path, props: Option<&[String]>) -> Read<Vec<Observation>> {
    let xs = array(v, path, "a trace (an array of observations)")?;
    let mut out = Vec::with_capacity(xs.len());
    for (position, x) in xs.iter().enumerate() {
        let op = path.index(position);
        let m = object(x, &op, "an observation {\"t\", \"props\"}")?;
        check_keys(m, &op, Shape::Observation, &["t", "props"])?;
        let t = number(field(m, &op, "t")?, &op.key("t"))?;
        let pp = op.key("props");
        let pm = object(field(m, &op, "props")?, &pp, "an object of proposition values")?;
        let mut values = BTreeMap::new();
        for (name, val) in pm {
            match val {
                Value::Bool(b) => values.insert(name.clone(), *b),
                _ => return Err(pp.key(name).expected("true or false", val)),
            };
        }
        if let Some(missing) = props.and_then(|ps| ps.iter().find(|p| !values.contains_key(p.as_str()))) {
            return Err(pp.err(JsonErrorKind::MissingProp { position, prop: missing.clone() }));
        }
        out.push(Observation { t, props: values });
    }
    Ok(out)
}

/// Reads a trace `[{"t": …, "props": {…}}, …]` from a JSON value.
///
/// Time stamps are not checked here: monitors refuse those that do not
/// increase, naming the position.
pub fn trace_from_json(v: &Value) -> Result<Vec<Observation>, JsonError> {
    trace_at(v, &Path::ROOT, None).map_err(|e| *e)
}

/// Reads a trace from JSON text (see [`trace_from_json`]).
pub fn parse_trace(json: &str) -> Result<Vec<Observation>, JsonError> {
    trace_from_json(&parse_value(json)?)
}

// ---------------------------------------------------------------------------
// Statuses and verdicts

/// A node status with its node: `{"node": i, "state": …}` as in INTERCHANGE.md.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct StatusEntry {
    /// The node, in pre-order.
    pub node: NodeId,
    /// Its status.
    pub status: NodeStatus,
}

impl StatusEntry {
    /// Every status of `statuses` (in pre-order) with its node.
    pub fn all(statuses: &[NodeStatus]) -> Vec<StatusEntry> {
        statuses
            .iter()
            .enumerate()
            .map(|(i, &status)| StatusEntry { node: NodeId(u32::try_from(i).unwrap_or(u32::MAX)), status })
            .collect()
    }
}

impl Serialize for StatusEntry {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        let mut m = s.serialize_map(None)?;
        m.serialize_entry("node", &self.node)?;
        match self.status {
            NodeStatus::Idle => m.serialize_entry("state", "idle")?,
            NodeStatus::Running { since } => {
                m.serialize_entry("state", "running")?;
                m.serialize_entry("since", &since)?;
            }
            NodeStatus::Done { value, start, at } => {
                m.serialize_entry("state", "done")?;
                m.serialize_entry("value", &value)?;
                m.serialize_entry("start", &start)?;
                m.serialize_entry("at", &at)?;
            }
            NodeStatus::Halted { start, at } => {
                m.serialize_entry("state", "halted")?;
                m.serialize_entry("start", &start)?;
                m.serialize_entry("at", &at)?;
            }
        }
        m.end()
    }
}

#[derive(serde::Deserialize)]
#[serde(deny_unknown_fields)]
struct RawStatus {
    node: NodeId,
    state: String,
    since: Option<usize>,
    value: Option<Ternary>,
    start: Option<usize>,
    at: Option<usize>,
}

impl<'de> Deserialize<'de> for StatusEntry {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<StatusEntry, D::Error> {
        let r = RawStatus::deserialize(d)?;
        let fields = (r.since, r.value, r.start, r.at);
        let status = match (r.state.as_str(), fields) {
            ("idle", (None, None, None, None)) => NodeStatus::Idle,
            ("running", (Some(since), None, None, None)) => NodeStatus::Running { since },
            ("done", (None, Some(value), Some(start), Some(at))) if value.is_decided() => {
                NodeStatus::Done { value, start, at }
            }
            ("halted", (None, None, Some(start), Some(at))) => NodeStatus::Halted { start, at },
            ("idle" | "running" | "done" | "halted", _) => {
                let want = match r.state.as_str() {
                    "idle" => "no other key",
                    "running" => "`since` only",
                    "done" => "`value` (\"S\" or \"F\"), `start` and `at`",
                    _ => "`start` and `at`",
                };
                return Err(de::Error::custom(format!("a {:?} status takes {want}", r.state)));
            }
            (other, _) => {
                return Err(de::Error::custom(format!(
                    "unknown state {other:?} (expected \"idle\", \"running\", \"done\" or \"halted\")"
                )));
            }
        };
        Ok(StatusEntry { node: r.node, status })
    }
}

/// Writes `{"verdict": "S"|"R"|"F", "at": d|null}`.
impl Serialize for Verdict {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        let mut m = s.serialize_map(Some(2))?;
        m.serialize_entry("verdict", &self.value)?;
        m.serialize_entry("at", &self.at)?;
        m.end()
    }
}

#[derive(serde::Deserialize)]
#[serde(deny_unknown_fields)]
struct RawVerdict {
    verdict: Ternary,
    at: Option<usize>,
}

/// Reads `{"verdict": V, "at": d|null}`: `at` is `null` exactly when `V` is `"R"`.
impl<'de> Deserialize<'de> for Verdict {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Verdict, D::Error> {
        let r = RawVerdict::deserialize(d)?;
        if r.verdict.is_decided() != r.at.is_some() {
            return Err(de::Error::custom("`at` must be null exactly when the verdict is \"R\""));
        }
        Ok(Verdict { value: r.verdict, at: r.at })
    }
}

// ---------------------------------------------------------------------------
// `tbt replay`

/// One input line of `tbt replay`: `{"id": ID, "tree": TREE, "trace": TRACE}`.
#[derive(Clone, Debug, PartialEq)]
pub struct ReplayCase {
    /// The case's id, any JSON value, echoed in the result.
    pub id: Value,
    /// The tree.
    pub tree: Tree,
    /// The trace; every observation has a value for every proposition of the tree.
    pub trace: Vec<Observation>,
}

impl ReplayCase {
    /// Reads a case. Keys other than `id`, `tree` and `trace` are ignored (a
    /// case file may carry expected results); pointers in errors start at the
    /// case (`/tree/…`, `/trace/…`).
    pub fn from_json(v: &Value) -> Result<ReplayCase, JsonError> {
        let root = Path::ROOT;
        let read = || -> Read<ReplayCase> {
            let m = object(v, &root, "a case {\"id\", \"tree\", \"trace\"}")?;
            let id = field(m, &root, "id")?.clone();
            let tree = tree_at(field(m, &root, "tree")?, &root.key("tree"))?;
            let trace = trace_at(field(m, &root, "trace")?, &root.key("trace"), Some(tree.props()))?;
            Ok(ReplayCase { id, tree, trace })
        };
        read().map_err(|e| *e)
    }
}

/// The state of a run at one moment: the root's verdict and, when the engine
/// reports them, every node's status in pre-order.
#[derive(Clone, Debug, PartialEq)]
pub struct Snapshot {
    /// The root's verdict.
    pub verdict: Verdict,
    /// Every node's status, in pre-order (`None`: not reported).
    pub status: Option<Vec<NodeStatus>>,
}

/// Writes `{"verdict": V, "at": d|null, "status": [STATUS, …]|null}`.
impl Serialize for Snapshot {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        let mut m = s.serialize_map(Some(3))?;
        m.serialize_entry("verdict", &self.verdict.value)?;
        m.serialize_entry("at", &self.verdict.at)?;
        m.serialize_entry("status", &self.status.as_deref().map(StatusEntry::all))?;
        m.end()
    }
}

/// The result of replaying a trace.
#[derive(Clone, Debug, PartialEq)]
pub struct ReplayRun {
    /// The root's verdict after each prefix `x^0 … x^k`.
    pub verdicts: Vec<Ternary>,
    /// The root's decision position after each prefix.
    pub decided_at: Vec<Option<usize>>,
    /// After the last observation.
    pub last: Snapshot,
    /// After `finish()` (SEMANTICS.md 4.2).
    pub finish: Snapshot,
}

/// Why a trace could not be replayed.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum ReplayError {
    /// An observation without a value for a proposition of the tree.
    #[error("observation {position} has no value for the proposition `{prop}` of the tree")]
    MissingProp {
        /// The position.
        position: usize,
        /// The proposition.
        prop: String,
    },
    /// The monitor refused an observation.
    #[error(transparent)]
    Refused(#[from] ObservationError),
    /// The monitor could not be built.
    #[error(transparent)]
    Build(#[from] BuildError),
    /// The timed-automata engine could not run the case (for example a leaf
    /// outside its fragment).
    #[error("automata engine: {0}")]
    Automata(#[from] crate::automata::AutomataError),
}

/// Replays `trace` through the online [`Monitor`] of `tree` (a
/// `Monitor<[bool]>` over valuations in [`Tree::props`] order).
pub fn replay_monitor(tree: &Tree, trace: &[Observation]) -> Result<ReplayRun, ReplayError> {
    let names = tree.props();
    let mut m: Monitor<[bool]> = Monitor::new(tree.clone(), Props::indexed(names))?;
    let mut valuation = vec![false; names.len()];
    let mut verdicts = Vec::with_capacity(trace.len());
    let mut decided_at = Vec::with_capacity(trace.len());
    for (position, o) in trace.iter().enumerate() {
        for (slot, name) in valuation.iter_mut().zip(names) {
            *slot = *o.props.get(name).ok_or_else(|| ReplayError::MissingProp { position, prop: name.clone() })?;
        }
        let v = m.step(o.t, &valuation)?;
        verdicts.push(v.value);
        decided_at.push(v.at);
    }
    let last = Snapshot { verdict: m.verdict(), status: Some(m.statuses()) };
    let verdict = m.finish();
    let finish = Snapshot { verdict, status: Some(m.statuses()) };
    Ok(ReplayRun { verdicts, decided_at, last, finish })
}

/// Replays `trace` through the network of timed automata of `tree`
/// ([`crate::automata::simulate_run`]): the same results as
/// [`replay_monitor`] for every tree in the automata's fragment, statuses
/// included.
pub fn replay_automata(tree: &Tree, trace: &[Observation]) -> Result<ReplayRun, ReplayError> {
    let names = tree.props();
    let mut times = Vec::with_capacity(trace.len());
    let mut valuations = Vec::with_capacity(trace.len());
    for (position, o) in trace.iter().enumerate() {
        // Refuse bad time stamps exactly as the monitor does.
        crate::trace::check_time(position, o.t, times.last().copied())?;
        let v = names
            .iter()
            .map(|name| {
                o.props.get(name).copied().ok_or_else(|| ReplayError::MissingProp { position, prop: name.clone() })
            })
            .collect::<Result<Vec<bool>, _>>()?;
        times.push(o.t);
        valuations.push(v);
    }
    let run = crate::automata::simulate_run(tree, &times, &valuations)?;
    Ok(ReplayRun {
        verdicts: run.verdicts.iter().map(|v| v.value).collect(),
        decided_at: run.verdicts.iter().map(|v| v.at).collect(),
        last: Snapshot {
            verdict: run.verdicts.last().copied().unwrap_or(Verdict::RUNNING),
            status: Some(run.statuses),
        },
        finish: Snapshot { verdict: run.finish, status: Some(run.finish_statuses) },
    })
}

/// What one line of `tbt replay` reports.
#[derive(Clone, Debug, PartialEq)]
pub enum ReplayOutcome {
    /// The case ran.
    Run(ReplayRun),
    /// The case is invalid.
    Invalid(String),
    /// An observation was refused at `position`.
    Refused {
        /// The message.
        error: String,
        /// The refused observation's position.
        position: usize,
    },
}

/// One output line of `tbt replay`.
///
/// ```
/// use tbt_core::interchange::{ReplayOutcome, ReplayRecord};
/// let r = ReplayRecord { id: 7.into(), outcome: ReplayOutcome::Refused { error: "late".into(), position: 2 } };
/// assert_eq!(serde_json::to_string(&r).unwrap(), r#"{"id":7,"error":"late","position":2}"#);
/// ```
#[derive(Clone, Debug, PartialEq)]
pub struct ReplayRecord {
    /// The case's id (`null` when the line had none).
    pub id: Value,
    /// The result.
    pub outcome: ReplayOutcome,
}

impl ReplayRecord {
    /// Replays one case value through the monitor; never fails: errors are
    /// reported in the record.
    pub fn monitor(case: &Value) -> ReplayRecord {
        let id = case.get("id").cloned().unwrap_or(Value::Null);
        let outcome = match ReplayCase::from_json(case) {
            Err(e) => ReplayOutcome::Invalid(e.to_string()),
            Ok(c) => ReplayOutcome::from_result(replay_monitor(&c.tree, &c.trace)),
        };
        ReplayRecord { id, outcome }
    }

    /// Replays one case value through the timed-automata network; never
    /// fails: errors are reported in the record.
    pub fn automata(case: &Value) -> ReplayRecord {
        let id = case.get("id").cloned().unwrap_or(Value::Null);
        let outcome = match ReplayCase::from_json(case) {
            Err(e) => ReplayOutcome::Invalid(e.to_string()),
            Ok(c) => ReplayOutcome::from_result(replay_automata(&c.tree, &c.trace)),
        };
        ReplayRecord { id, outcome }
    }
}

impl ReplayOutcome {
    /// The outcome of a replay: a run, a refused observation, or an invalid case.
    pub fn from_result(r: Result<ReplayRun, ReplayError>) -> ReplayOutcome {
        match r {
            Ok(run) => ReplayOutcome::Run(run),
            Err(ReplayError::Refused(e)) => ReplayOutcome::Refused { error: e.to_string(), position: e.position() },
            Err(e) => ReplayOutcome::Invalid(e.to_string()),
        }
    }
}

/// Writes the line format of INTERCHANGE.md, keys in its order.
impl Serialize for ReplayRecord {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        let mut m = s.serialize_map(None)?;
        m.serialize_entry("id", &self.id)?;
        match &self.outcome {
            ReplayOutcome::Run(run) => {
                m.serialize_entry("verdicts", &run.verdicts)?;
                m.serialize_entry("decided_at", &run.decided_at)?;
                m.serialize_entry("final", &run.last)?;
                m.serialize_entry("finish", &run.finish)?;
            }
            ReplayOutcome::Invalid(error) => m.serialize_entry("error", error)?,
            ReplayOutcome::Refused { error, position } => {
                m.serialize_entry("error", error)?;
                m.serialize_entry("position", position)?;
            }
        }
        m.end()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn pointers_escape_tilde_and_slash() {
        let root = Path::ROOT;
        let a = root.key("a/b");
        let b = a.index(3);
        let c = b.key("~x");
        assert_eq!(c.render(), "/a~1b/3/~0x");
        assert_eq!(root.render(), "");
    }

    #[test]
    fn error_display_parts() {
        let e = JsonError {
            node: Some(NodeId(2)),
            label: Some("x".into()),
            pointer: "/seq/1".into(),
            kind: JsonErrorKind::MissingKey("f"),
        };
        assert_eq!(e.to_string(), "node 2 (`x`) at /seq/1: missing key `f`");
        let e = JsonError { node: None, label: None, pointer: String::new(), kind: JsonErrorKind::EmptyName };
        assert_eq!(e.to_string(), "proposition name is empty");
    }
}
