//! Formulas in JSON (INTERCHANGE.md "Formulas").

use serde::de::{self, Deserialize, Deserializer};
use serde::ser::{Serialize, SerializeMap, Serializer};
use serde_json::{Map, Value};

use crate::formula::{Formula, Interval, IntervalError};

use super::MAX_NESTING;
use super::error::*;
use super::read::*;

// Formulas

pub(super) const FORMULA_KINDS: &[&str] = &["p", "not", "and", "or", "implies", "ev", "alw", "until"];
pub(super) const FORMULA_VALUE: &str = "a formula (true, false or an object)";

pub(super) fn interval(m: &Map<String, Value>, path: &Path) -> Read<Interval> {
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

pub(super) fn formula_at(v: &Value, path: &Path, depth: usize) -> Read<Formula> {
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

pub(super) fn connective(key: &'static str, body: &Value, p: &Path, depth: usize) -> Read<Formula> {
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

pub(super) fn unary_temporal(key: &str, body: &Value, p: &Path, depth: usize) -> Read<Formula> {
    let m = object(body, p, "an object {\"a\", \"b\", \"f\"}")?;
    check_keys(m, p, Shape::Temporal, &["a", "b", "f"])?;
    let i = interval(m, p)?;
    let f = Box::new(formula_at(field(m, p, "f")?, &p.key("f"), depth + 1)?);
    Ok(if key == "ev" { Formula::Eventually(i, f) } else { Formula::Always(i, f) })
}

pub(super) fn until(body: &Value, p: &Path, depth: usize) -> Read<Formula> {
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

#[derive(serde::Serialize)]
pub(super) struct UnaryBody<'a> {
    a: f64,
    b: f64,
    f: &'a Formula,
}

#[derive(serde::Serialize)]
pub(super) struct UntilBody<'a> {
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
