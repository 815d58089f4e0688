//! The JSON interchange formats of `INTERCHANGE.md`: formulas, trees, traces,
//! node statuses, verdicts, and the cases and results of `tbt replay`.
//!
//! [`Formula`](crate::Formula), [`Node`](crate::Node) and [`Tree`](crate::Tree) implement `serde::Serialize` and
//! `serde::Deserialize` in these formats; a tree is validated with
//! [`Tree::new`](crate::Tree::new) when it is read. The `*_from_json` and `parse_*` functions
//! return a [`JsonError`] that says where the mistake is: the node in
//! pre-order (with its label), a JSON Pointer (RFC 6901) to the offending
//! value, and the rule broken.
//!
//! Numbers are read correctly rounded (the nearest double), so a bound such as
//! `0.1` is the same double as the literal `0.1` in Rust.
//!
//! ```
//! use tbt_core::interchange::{self, StatusEntry};
//! use tbt_core::replay::{Engine, replay};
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
//! // Replaying a trace through the monitor (an application above the formats).
//! let trace = interchange::parse_trace(
//!     r#"[{"t": 0, "props": {"at_a": false, "low": false}},
//!         {"t": 1, "props": {"at_a": true, "low": false}}]"#,
//! )
//! .unwrap();
//! let run = replay(Engine::Monitor, &tree, &trace).unwrap();
//! assert_eq!(run.verdicts[1].value, Ternary::Success);
//! assert_eq!(run.verdicts[1].at, Some(1));
//! let status = |i: u32| StatusEntry { node: NodeId(i), status: run.last.status.as_ref().unwrap()[i as usize] };
//! assert_eq!(
//!     serde_json::to_string(&status(2)).unwrap(),
//!     r#"{"node":2,"state":"done","value":"S","start":1,"at":1}"#
//! );
//! ```

mod error;
mod formula;
mod read;
mod replay;
mod status;
mod trace;
mod tree;

pub use error::{JsonError, JsonErrorKind, Shape};
pub use formula::{formula_from_json, parse_formula};
pub use replay::{ReplayCase, ReplayOutcome, ReplayRecord};
pub use status::StatusEntry;
pub use trace::{parse_trace, trace_from_json};
pub use tree::{node_from_json, parse_tree, tree_from_json};

/// The deepest nesting of JSON values the converters follow.
///
/// Text parsed by `serde_json` is limited to 128 levels already; this limit
/// protects the converters (which recurse) from deeper [`serde_json::Value`]s built in
/// memory. It is above the deepest tree [`Tree::new`](crate::Tree::new) accepts.
pub const MAX_NESTING: usize = 300;

#[cfg(test)]
mod tests {
    use super::error::*;
    use super::read::*;
    use crate::tree::NodeId;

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
