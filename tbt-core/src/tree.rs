//! Temporal Behavior Trees (the outer logic, SEMANTICS.md Section 4).
//!
//! A [`Node`] is the tree as the user writes it (a recursive value, easy to
//! build and to pattern-match). [`Tree::new`] validates it and numbers its nodes
//! in pre-order ([`NodeId`]): a `Tree` that exists is valid.

use std::fmt;

use crate::formula::{Formula, Num};

pub use crate::node_id::NodeId;

/// What a node is, without its children.
#[derive(Clone, Debug, PartialEq)]
pub enum NodeKind {
    /// A bounded MITL formula, evaluated from the node's start.
    Action(Formula),
    /// A propositional formula, decided at the node's start in zero time.
    Condition(Formula),
    /// Children in order until one fails.
    Sequence,
    /// Children in order until one succeeds (also called fallback).
    Selector,
    /// All children at once; succeeds after `success` successes, fails after
    /// `failure` failures.
    Parallel {
        /// `M`: successes needed.
        success: usize,
        /// `K`: failures needed.
        failure: usize,
    },
    /// Swaps the child's success and failure.
    Not,
    /// Fails if the child has not decided within `b` time units of the start.
    Timeout(f64),
    /// Restarts a failing child, up to `n` attempts in all.
    Retry(u64),
    /// Restarts a succeeding child, up to `n` attempts in all.
    Repeat(u64),
}

impl NodeKind {
    /// The keyword of this kind in the grammar (`sequence`, `invert`, …).
    pub fn keyword(&self) -> &'static str {
        match self {
            NodeKind::Action(_) => "action",
            NodeKind::Condition(_) => "condition",
            NodeKind::Sequence => "sequence",
            NodeKind::Selector => "selector",
            NodeKind::Parallel { .. } => "parallel",
            NodeKind::Not => "invert",
            NodeKind::Timeout(_) => "timeout",
            NodeKind::Retry(_) => "retry",
            NodeKind::Repeat(_) => "repeat",
        }
    }

    /// `true` for the decorators `Not`, `Timeout`, `Retry`, `Repeat` (exactly one child).
    pub fn is_decorator(&self) -> bool {
        matches!(self, NodeKind::Not | NodeKind::Timeout(_) | NodeKind::Retry(_) | NodeKind::Repeat(_))
    }

    /// `true` for `Action` and `Condition` (no children).
    pub fn is_leaf(&self) -> bool {
        matches!(self, NodeKind::Action(_) | NodeKind::Condition(_))
    }
}

/// A tree as written: a kind, an optional label, and children.
///
/// ```
/// use tbt_core::{Formula, Node, Tree};
/// let ev = |p: &str| Formula::eventually(0.0, 30.0, Formula::prop(p)).unwrap();
/// let mission = Node::sequence([
///     Node::action(ev("at_a")).label("reach_a"),
///     Node::selector([
///         Node::condition(Formula::prop("charged")).label("enough"),
///         Node::action(ev("at_charger")),
///     ]),
///     Node::action(ev("at_b")),
/// ]);
/// let tree = Tree::new(mission).unwrap();
/// assert_eq!(tree.len(), 6);
/// assert_eq!(tree.find("enough").unwrap().index(), 3);
/// assert_eq!(tree.props(), ["at_a", "charged", "at_charger", "at_b"]);
/// ```
#[derive(Clone, Debug, PartialEq)]
pub struct Node {
    /// The node's label, unique in a tree.
    pub label: Option<String>,
    /// The node's kind.
    pub kind: NodeKind,
    /// The children, in order.
    pub children: Vec<Node>,
}

impl Node {
    fn new(kind: NodeKind, children: Vec<Node>) -> Node {
        Node { label: None, kind, children }
    }

    /// `Action(phi)`.
    pub fn action(phi: Formula) -> Node {
        Node::new(NodeKind::Action(phi), vec![])
    }

    /// `Condition(c)`; `c` must be propositional ([`Tree::new`] checks).
    pub fn condition(c: Formula) -> Node {
        Node::new(NodeKind::Condition(c), vec![])
    }

    /// `Sequence(children)`.
    pub fn sequence(children: impl IntoIterator<Item = Node>) -> Node {
        Node::new(NodeKind::Sequence, children.into_iter().collect())
    }

    /// `Selector(children)` (a fallback).
    pub fn selector(children: impl IntoIterator<Item = Node>) -> Node {
        Node::new(NodeKind::Selector, children.into_iter().collect())
    }

    /// `Parallel[M, K](children)`.
    pub fn parallel(success: usize, failure: usize, children: impl IntoIterator<Item = Node>) -> Node {
        Node::new(NodeKind::Parallel { success, failure }, children.into_iter().collect())
    }

    /// `Not(child)` (`invert` in the grammar).
    pub fn invert(child: Node) -> Node {
        Node::new(NodeKind::Not, vec![child])
    }

    /// `Timeout[b](child)`.
    pub fn timeout(b: f64, child: Node) -> Node {
        Node::new(NodeKind::Timeout(b), vec![child])
    }

    /// `Retry[n](child)`.
    pub fn retry(n: u64, child: Node) -> Node {
        Node::new(NodeKind::Retry(n), vec![child])
    }

    /// `Repeat[n](child)`.
    pub fn repeat(n: u64, child: Node) -> Node {
        Node::new(NodeKind::Repeat(n), vec![child])
    }

    /// The same node with a label.
    #[must_use]
    pub fn label(mut self, label: impl Into<String>) -> Node {
        self.label = Some(label.into());
        self
    }
}

/// One node of a validated [`Tree`].
#[derive(Clone, Debug, PartialEq)]
pub struct TreeNode {
    label: Option<String>,
    kind: NodeKind,
    parent: Option<NodeId>,
    children: Vec<NodeId>,
    end: NodeId,
}

impl TreeNode {
    /// The label, if any.
    pub fn label(&self) -> Option<&str> {
        self.label.as_deref()
    }

    /// The kind.
    pub fn kind(&self) -> &NodeKind {
        &self.kind
    }

    /// The parent (`None` for the root).
    pub fn parent(&self) -> Option<NodeId> {
        self.parent
    }

    /// The children, in order.
    pub fn children(&self) -> &[NodeId] {
        &self.children
    }

    /// One past the last node of this node's subtree: the subtree of `n` is
    /// `n .. end` in pre-order.
    pub fn subtree_end(&self) -> NodeId {
        self.end
    }
}

/// The rule an invalid tree breaks.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum TreeErrorKind {
    /// A sequence, selector or parallel without children.
    #[error("{0} has no children (expected at least one)")]
    EmptyComposite(&'static str),
    /// A decorator without exactly one child, or a leaf with children.
    #[error("{kind} must have {expected} child(ren), found {found}")]
    Arity {
        /// The node keyword.
        kind: &'static str,
        /// The number of children it takes.
        expected: usize,
        /// The number it has.
        found: usize,
    },
    /// `M` outside `1..=N`.
    #[error("parallel success threshold M = {m} is out of range: expected 1 <= M <= {n} (the number of children)")]
    SuccessThreshold {
        /// `M`.
        m: usize,
        /// The number of children.
        n: usize,
    },
    /// `K` outside `1..=N-M+1`.
    #[error(
        "parallel failure threshold K = {k} is out of range: expected 1 <= K <= {max} (N - M + 1 with N = {n}, M = {m})"
    )]
    FailureThreshold {
        /// `K`.
        k: usize,
        /// The largest allowed value.
        max: usize,
        /// The number of children.
        n: usize,
        /// `M`.
        m: usize,
    },
    /// A timeout bound that is not `0 < b < inf`.
    #[error("timeout bound {0} is out of range: expected 0 < b < inf")]
    TimeoutBound(f64),
    /// `retry(0)` or `repeat(0)`.
    #[error("{0} count must be at least 1")]
    ZeroCount(&'static str),
    /// A temporal operator in a condition.
    #[error(
        "condition `{formula}` contains the temporal operator `{operator}`: conditions must be propositional (use an action instead)"
    )]
    TemporalCondition {
        /// The condition's formula.
        formula: String,
        /// The first temporal subformula.
        operator: String,
    },
    /// A label used twice.
    #[error("duplicate label `{label}` (first used by node {first})")]
    DuplicateLabel {
        /// The label.
        label: String,
        /// The pre-order index of the first node with it.
        first: u32,
    },
    /// A label that is empty.
    #[error("empty label")]
    EmptyLabel,
    /// The tree is too deep.
    #[error("tree is nested deeper than {0} levels")]
    TooDeep(usize),
}

/// An invalid tree: which node (pre-order index and label) and which rule.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[error("{}{}: {kind}", node, label.as_ref().map(|l| format!(" (`{l}`)")).unwrap_or_default())]
pub struct TreeError {
    /// The offending node, in pre-order.
    pub node: NodeId,
    /// Its label, if it has one.
    pub label: Option<String>,
    /// The rule broken.
    pub kind: TreeErrorKind,
}

/// The deepest tree [`Tree::new`] accepts.
pub const MAX_DEPTH: usize = 256;

/// A validated Temporal Behavior Tree, its nodes numbered in pre-order.
#[derive(Clone, Debug, PartialEq)]
pub struct Tree {
    nodes: Vec<TreeNode>,
    props: Vec<String>,
}

impl Tree {
    /// Validates `root` (SEMANTICS.md Section 4) and numbers its nodes.
    ///
    /// Errors name the first offending node in pre-order; use
    /// [`Tree::validate_all`] to get every error.
    pub fn new(root: Node) -> Result<Tree, TreeError> {
        Tree::build(root).map_err(|mut errs| errs.swap_remove(0))
    }

    /// Like [`Tree::new`], but reports every error, in pre-order.
    pub fn validate_all(root: Node) -> Result<Tree, Vec<TreeError>> {
        Tree::build(root)
    }

    fn build(root: Node) -> Result<Tree, Vec<TreeError>> {
        let mut tree = Tree { nodes: Vec::new(), props: Vec::new() };
        let mut errors = Vec::new();
        // Iterative pre-order walk: (node, parent, depth).
        let mut stack: Vec<(Node, Option<NodeId>, usize)> = vec![(root, None, 0)];
        // The first node of every label, and the propositions seen: hashed,
        // so that building takes time linear in the size of the tree.
        let mut labels: std::collections::HashMap<String, u32> = std::collections::HashMap::new();
        let mut props_seen: std::collections::HashSet<String> = std::collections::HashSet::new();
        while let Some((node, parent, depth)) = stack.pop() {
            let id = NodeId(tree.nodes.len() as u32);
            let err = |kind| TreeError { node: id, label: node.label.clone(), kind };
            if depth >= MAX_DEPTH {
                errors.push(err(TreeErrorKind::TooDeep(MAX_DEPTH)));
                break;
            }
            let n = node.children.len();
            let kw = node.kind.keyword();
            match &node.kind {
                NodeKind::Action(_) | NodeKind::Condition(_) if n != 0 => {
                    errors.push(err(TreeErrorKind::Arity { kind: kw, expected: 0, found: n }))
                }
                k if k.is_decorator() && n != 1 => {
                    errors.push(err(TreeErrorKind::Arity { kind: kw, expected: 1, found: n }))
                }
                NodeKind::Sequence | NodeKind::Selector | NodeKind::Parallel { .. } if n == 0 => {
                    errors.push(err(TreeErrorKind::EmptyComposite(kw)))
                }
                _ => {}
            }
            match &node.kind {
                NodeKind::Parallel { success: m, failure: k } if n > 0 => {
                    let (m, k) = (*m, *k);
                    if m < 1 || m > n {
                        errors.push(err(TreeErrorKind::SuccessThreshold { m, n }));
                    } else if k < 1 || k > n - m + 1 {
                        errors.push(err(TreeErrorKind::FailureThreshold { k, max: n - m + 1, n, m }));
                    }
                }
                NodeKind::Timeout(b) if !(*b > 0.0 && b.is_finite()) => {
                    errors.push(err(TreeErrorKind::TimeoutBound(*b)))
                }
                NodeKind::Retry(0) | NodeKind::Repeat(0) => errors.push(err(TreeErrorKind::ZeroCount(kw))),
                NodeKind::Condition(c) => {
                    if let Some(op) = c.first_temporal() {
                        errors.push(err(TreeErrorKind::TemporalCondition {
                            formula: c.to_string(),
                            operator: op.to_string(),
                        }));
                    }
                }
                _ => {}
            }
            if let Some(l) = &node.label {
                if l.is_empty() {
                    errors.push(err(TreeErrorKind::EmptyLabel));
                } else if let Some(first) = labels.get(l) {
                    errors.push(err(TreeErrorKind::DuplicateLabel { label: l.clone(), first: *first }));
                } else {
                    labels.insert(l.clone(), id.0);
                }
            }
            if let NodeKind::Action(f) | NodeKind::Condition(f) = &node.kind {
                for p in f.props() {
                    if props_seen.insert(p.to_string()) {
                        tree.props.push(p.to_string());
                    }
                }
            }
            if let Some(p) = parent {
                tree.nodes[p.index()].children.push(id);
            }
            let Node { label, kind, children } = node;
            tree.nodes.push(TreeNode { label, kind, parent, children: Vec::new(), end: id });
            for c in children.into_iter().rev() {
                stack.push((c, Some(id), depth + 1));
            }
        }
        if !errors.is_empty() {
            return Err(errors);
        }
        // Subtree ends: children come after parents, so walk backwards.
        for i in (0..tree.nodes.len()).rev() {
            let end = match tree.nodes[i].children.last() {
                Some(c) => tree.nodes[c.index()].end,
                None => NodeId(i as u32 + 1),
            };
            tree.nodes[i].end = end;
        }
        Ok(tree)
    }

    /// Number of nodes.
    pub fn len(&self) -> usize {
        self.nodes.len()
    }

    /// Always `false`: a tree has a root.
    pub fn is_empty(&self) -> bool {
        self.nodes.is_empty()
    }

    /// The node with this id.
    ///
    /// # Panics
    /// If `id` is not a node of this tree.
    pub fn node(&self, id: NodeId) -> &TreeNode {
        &self.nodes[id.index()]
    }

    /// The node with this id, or `None` if out of range.
    pub fn get(&self, id: NodeId) -> Option<&TreeNode> {
        self.nodes.get(id.index())
    }

    /// All nodes with their ids, in pre-order.
    pub fn iter(&self) -> impl ExactSizeIterator<Item = (NodeId, &TreeNode)> + '_ {
        self.nodes.iter().enumerate().map(|(i, n)| (NodeId(i as u32), n))
    }

    /// All ids in pre-order.
    pub fn ids(&self) -> impl ExactSizeIterator<Item = NodeId> {
        (0..self.nodes.len() as u32).map(NodeId)
    }

    /// The node with this label.
    pub fn find(&self, label: &str) -> Option<NodeId> {
        self.iter().find(|(_, n)| n.label() == Some(label)).map(|(id, _)| id)
    }

    /// Every proposition the tree uses, in order of first occurrence (pre-order).
    /// Monitors evaluate propositions in this order.
    pub fn props(&self) -> &[String] {
        &self.props
    }

    /// The index of a proposition in [`Tree::props`].
    pub fn prop_index(&self, name: &str) -> Option<usize> {
        self.props.iter().position(|p| p == name)
    }

    /// The subtree at `id` as a [`Node`] value again.
    pub fn to_node(&self, id: NodeId) -> Node {
        let n = self.node(id);
        Node {
            label: n.label.clone(),
            kind: n.kind.clone(),
            children: n.children.iter().map(|&c| self.to_node(c)).collect(),
        }
    }

    /// The whole tree as a [`Node`] value.
    pub fn root(&self) -> Node {
        self.to_node(NodeId::ROOT)
    }

    fn fmt_node(&self, id: NodeId, indent: usize, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let n = self.node(id);
        let pad = "    ".repeat(indent);
        write!(f, "{pad}")?;
        if let Some(l) = &n.label {
            write!(f, "{l}: ")?;
        }
        match &n.kind {
            NodeKind::Action(phi) => writeln!(f, "{phi};"),
            NodeKind::Condition(c) => writeln!(f, "condition {c};"),
            NodeKind::Sequence | NodeKind::Selector | NodeKind::Parallel { .. } => {
                match &n.kind {
                    NodeKind::Parallel { success, failure } => {
                        writeln!(f, "parallel(success = {success}, failure = {failure}) {{")?
                    }
                    k => writeln!(f, "{} {{", k.keyword())?,
                }
                for &c in &n.children {
                    self.fmt_node(c, indent + 1, f)?;
                }
                writeln!(f, "{pad}}}")
            }
            NodeKind::Not | NodeKind::Timeout(_) | NodeKind::Retry(_) | NodeKind::Repeat(_) => {
                match &n.kind {
                    NodeKind::Not => writeln!(f, "invert")?,
                    NodeKind::Timeout(b) => writeln!(f, "timeout({})", Num(*b))?,
                    NodeKind::Retry(k) => writeln!(f, "retry({k})")?,
                    NodeKind::Repeat(k) => writeln!(f, "repeat({k})")?,
                    _ => unreachable!(),
                }
                self.fmt_node(n.children[0], indent + 1, f)
            }
        }
    }
}

/// Prints the root node in the grammar of DESIGN.md, one node per line.
impl fmt::Display for Tree {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        self.fmt_node(NodeId::ROOT, 0, f)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn ev(p: &str) -> Formula {
        Formula::eventually(0.0, 5.0, Formula::prop(p)).unwrap()
    }

    #[test]
    fn preorder_and_subtrees() {
        let t = Tree::new(Node::sequence([
            Node::retry(2, Node::action(ev("a"))),
            Node::parallel(1, 1, [Node::action(ev("b")), Node::condition(Formula::prop("c"))]),
        ]))
        .unwrap();
        let kinds: Vec<_> = t.iter().map(|(_, n)| n.kind().keyword()).collect();
        assert_eq!(kinds, ["sequence", "retry", "action", "parallel", "action", "condition"]);
        assert_eq!(t.node(NodeId(0)).subtree_end(), NodeId(6));
        assert_eq!(t.node(NodeId(1)).subtree_end(), NodeId(3));
        assert_eq!(t.node(NodeId(3)).children(), [NodeId(4), NodeId(5)]);
        assert_eq!(t.node(NodeId(4)).parent(), Some(NodeId(3)));
        assert_eq!(t.root(), t.to_node(NodeId::ROOT));
        assert_eq!(Tree::new(t.root()).unwrap(), t);
    }

    #[test]
    fn errors_name_node_and_rule() {
        let e = Tree::new(Node::sequence([Node::action(ev("a")), Node::parallel(3, 1, [Node::action(ev("b"))])]))
            .unwrap_err();
        assert_eq!(e.node, NodeId(2));
        assert_eq!(e.kind, TreeErrorKind::SuccessThreshold { m: 3, n: 1 });
        assert!(e.to_string().starts_with("node 2: parallel success threshold M = 3"), "{e}");

        let e = Tree::new(Node::parallel(2, 2, [Node::action(ev("a")), Node::action(ev("b"))])).unwrap_err();
        assert_eq!(e.kind, TreeErrorKind::FailureThreshold { k: 2, max: 1, n: 2, m: 2 });

        let e = Tree::new(Node::condition(ev("a")).label("c")).unwrap_err();
        assert!(matches!(e.kind, TreeErrorKind::TemporalCondition { .. }));
        assert_eq!(e.label.as_deref(), Some("c"));

        let e = Tree::new(Node::selector([])).unwrap_err();
        assert_eq!(e.kind, TreeErrorKind::EmptyComposite("selector"));

        let e = Tree::new(Node::sequence([Node::action(ev("a")).label("x"), Node::action(ev("b")).label("x")]))
            .unwrap_err();
        assert_eq!(e.kind, TreeErrorKind::DuplicateLabel { label: "x".into(), first: 1 });

        for b in [0.0, -1.0, f64::INFINITY, f64::NAN] {
            let e = Tree::new(Node::timeout(b, Node::action(ev("a")))).unwrap_err();
            assert!(matches!(e.kind, TreeErrorKind::TimeoutBound(_)));
        }
        let e = Tree::new(Node::retry(0, Node::action(ev("a")))).unwrap_err();
        assert_eq!(e.kind, TreeErrorKind::ZeroCount("retry"));

        let all = Tree::validate_all(Node::sequence([Node::selector([]), Node::repeat(0, Node::action(ev("a")))]))
            .unwrap_err();
        assert_eq!(all.len(), 2);
    }

    #[test]
    fn deep_trees_are_refused_not_overflowing() {
        let mut n = Node::action(ev("a"));
        for _ in 0..1_000 {
            n = Node::invert(n);
        }
        let e = Tree::new(n).unwrap_err();
        assert_eq!(e.kind, TreeErrorKind::TooDeep(MAX_DEPTH));
    }
}
