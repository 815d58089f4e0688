//! Trees in JSON (INTERCHANGE.md "Trees"), validated on reading.

use serde::de::{self, Deserialize, Deserializer};
use serde::ser::{self, Serialize, SerializeMap, Serializer};
use serde_json::Value;

use crate::tree::{Node, NodeId, NodeKind, Tree};

use super::MAX_NESTING;
use super::error::*;
use super::formula::formula_at;
use super::read::*;

// Trees

pub(super) const NODE_KINDS: &[&str] = &["action", "cond", "seq", "sel", "par", "not", "timeout", "retry", "repeat"];

/// Reads nodes in pre-order, remembering where each one is.
///
/// Each node kind is read by its own small function, so that one level of
/// nesting takes little stack even in unoptimized builds.
pub(super) struct NodeReader {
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

pub(super) fn tree_at(v: &Value, path: &Path) -> Read<Tree> {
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
pub(super) struct ParBody<'a> {
    m: usize,
    k: usize,
    children: &'a [Node],
}

#[derive(serde::Serialize)]
pub(super) struct TimeoutBody<'a> {
    b: f64,
    child: &'a Node,
}

#[derive(serde::Serialize)]
pub(super) struct CountBody<'a> {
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
