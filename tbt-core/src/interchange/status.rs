//! Node statuses, verdicts and snapshots in JSON (INTERCHANGE.md "Statuses and results").

use serde::de::{self, Deserialize, Deserializer};
use serde::ser::{Serialize, SerializeMap, Serializer};

use crate::status::{NodeStatus, Snapshot, Verdict};
use crate::ternary::Ternary;
use crate::tree::NodeId;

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
pub(super) struct RawStatus {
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
pub(super) struct RawVerdict {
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
