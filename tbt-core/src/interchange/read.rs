//! Reading helpers: JSON Pointers built without allocation until an error
//! needs one, and typed accessors that fail with a [`JsonError`](super::JsonError).

use serde_json::{Map, Value};

use super::error::*;

// JSON Pointers, built without allocation until an error needs one

#[derive(Clone, Copy)]
pub(super) enum Seg<'a> {
    Key(&'a str),
    Index(usize),
}

#[derive(Clone, Copy)]
pub(super) struct Path<'a> {
    parent: Option<&'a Path<'a>>,
    seg: Option<Seg<'a>>,
}

impl<'a> Path<'a> {
    pub(super) const ROOT: Path<'static> = Path { parent: None, seg: None };

    pub(super) fn key<'b>(&'b self, k: &'b str) -> Path<'b>
    where
        'a: 'b,
    {
        Path { parent: Some(self), seg: Some(Seg::Key(k)) }
    }

    pub(super) fn index<'b>(&'b self, i: usize) -> Path<'b>
    where
        'a: 'b,
    {
        Path { parent: Some(self), seg: Some(Seg::Index(i)) }
    }

    pub(super) fn render(&self) -> String {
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

    pub(super) fn err(&self, kind: JsonErrorKind) -> Box<JsonError> {
        Box::new(JsonError { node: None, label: None, pointer: self.render(), kind })
    }

    pub(super) fn expected(&self, expected: &'static str, found: &Value) -> Box<JsonError> {
        self.err(JsonErrorKind::Expected { expected, found: describe(found) })
    }
}

// ---------------------------------------------------------------------------
// Reading helpers

/// Errors are boxed while reading, to keep deep recursion light on the stack.
pub(super) type Read<T> = Result<T, Box<JsonError>>;

pub(super) fn object<'v>(v: &'v Value, path: &Path, expected: &'static str) -> Read<&'v Map<String, Value>> {
    v.as_object().ok_or_else(|| path.expected(expected, v))
}

pub(super) fn array<'v>(v: &'v Value, path: &Path, expected: &'static str) -> Read<&'v [Value]> {
    v.as_array().map(Vec::as_slice).ok_or_else(|| path.expected(expected, v))
}

/// Refuses keys outside `allowed`.
pub(super) fn check_keys(m: &Map<String, Value>, path: &Path, what: Shape, allowed: &[&str]) -> Read<()> {
    match m.keys().find(|k| !allowed.contains(&k.as_str())) {
        Some(k) => Err(path.err(JsonErrorKind::UnknownKey { what, key: k.clone() })),
        None => Ok(()),
    }
}

pub(super) fn field<'v>(m: &'v Map<String, Value>, path: &Path, key: &'static str) -> Read<&'v Value> {
    m.get(key).ok_or_else(|| path.err(JsonErrorKind::MissingKey(key)))
}

pub(super) fn number(v: &Value, path: &Path) -> Read<f64> {
    match v {
        Value::Number(n) => n.as_f64().ok_or_else(|| path.expected("a number", v)),
        _ => Err(path.expected("a number", v)),
    }
}

pub(super) fn count(v: &Value, path: &Path) -> Read<u64> {
    v.as_u64().ok_or_else(|| path.expected("a non-negative integer", v))
}

pub(super) fn size(v: &Value, path: &Path) -> Read<usize> {
    usize::try_from(count(v, path)?).map_err(|_| path.expected("a non-negative integer that fits in usize", v))
}

/// Finds the one key of `m` in `kinds`; other keys must be in `extra`.
pub(super) fn single_kind<'v>(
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

/// Parses JSON text, correctly rounded.
pub(super) fn parse_value(json: &str) -> Result<Value, JsonError> {
    serde_json::from_str(json).map_err(|e| *Path::ROOT.err(JsonErrorKind::Syntax(e.to_string())))
}
