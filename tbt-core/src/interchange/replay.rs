//! The lines of `tbt replay` (INTERCHANGE.md): cases in, records out. Which
//! engine runs a case is chosen above this layer, in [`crate::replay`].

use serde::ser::{Serialize, SerializeMap, Serializer};
use serde_json::Value;

use crate::status::Run;
use crate::ternary::Ternary;
use crate::trace::Observation;
use crate::tree::Tree;

use super::error::*;
use super::read::*;
use super::trace::trace_at;
use super::tree::tree_at;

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

/// What one line of `tbt replay` reports.
#[derive(Clone, Debug, PartialEq)]
#[non_exhaustive]
pub enum ReplayOutcome {
    /// The case ran.
    Run(Run),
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

/// Writes the line format of INTERCHANGE.md, keys in its order.
impl Serialize for ReplayRecord {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        let mut m = s.serialize_map(None)?;
        m.serialize_entry("id", &self.id)?;
        match &self.outcome {
            ReplayOutcome::Run(run) => {
                let values: Vec<Ternary> = run.verdicts.iter().map(|v| v.value).collect();
                let decided_at: Vec<Option<usize>> = run.verdicts.iter().map(|v| v.at).collect();
                m.serialize_entry("verdicts", &values)?;
                m.serialize_entry("decided_at", &decided_at)?;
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
