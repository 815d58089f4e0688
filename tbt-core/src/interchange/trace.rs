//! Traces in JSON (INTERCHANGE.md "Traces").

use std::collections::BTreeMap;

use serde_json::Value;

use crate::trace::Observation;

use super::error::*;
use super::read::*;

// Traces

pub(super) fn trace_at(v: &Value, path: &Path, props: Option<&[String]>) -> Read<Vec<Observation>> {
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
