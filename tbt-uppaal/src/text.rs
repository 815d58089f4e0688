//! Writing a document into one buffer: guards, invariants, updates and
//! integers appended in place, in UPPAAL's or TChecker's syntax.
//!
//! Every printer of the crate writes straight into one [`Doc`] that grows
//! with the document: no piece of a document (an expression, an attribute, a
//! line) is a `String` of its own, and integers are written in place
//! ([`Doc::int`]) rather than through `core::fmt`. A network of `n` leaves is a document of
//! some kilobytes per leaf, so this is what makes exporting a large spec take
//! time proportional to the bytes written, with a small constant (see the
//! crate's `export` benchmark).
//!
//! XML text is escaped by [`escaped`] while it is appended (the five
//! characters `<`, `>`, `&`, `'` and `"` as their predefined entities, as
//! XML writers do). Expressions need no second pass: their names are
//! identifiers and their numbers digits, so only the operators can hold
//! those characters, and [`Syntax::UppaalXml`] writes the operators already
//! escaped, straight into the document.

use std::borrow::{Borrow, Cow};
use std::fmt;

use tbt_core::automata::{AssignOp, ClockConstraint, CmpOp, Constraint, IntTerm, Update};

use crate::names::Names;

/// The expression syntaxes.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Syntax {
    /// UPPAAL: `x <= 30 && m == 1 && p && !q`, updates `x = 0, m += 1, p = true`.
    Uppaal,
    /// UPPAAL inside XML text: as [`Syntax::Uppaal`], with the operators'
    /// `<`, `>` and `&` written as entities (`x &lt;= 30 &amp;&amp; p`).
    UppaalXml,
    /// TChecker: `x<=30&&m==1&&p==1&&q==0`, updates `x=0;m=m+1;p=1`.
    Tchecker,
}

impl Syntax {
    /// `true` for UPPAAL's syntax, plain or in XML.
    fn uppaal(self) -> bool {
        self != Syntax::Tchecker
    }

    /// Appends the conjunction between two conjuncts. Each literal is
    /// appended in an arm of its own, so that each is a fixed-size copy.
    fn and(self, out: &mut Doc) {
        match self {
            Syntax::Uppaal => out.push_str(" && "),
            Syntax::UppaalXml => out.push_str(" &amp;&amp; "),
            Syntax::Tchecker => out.push_str("&&"),
        }
    }

    /// Appends the separator between two updates.
    fn then(self, out: &mut Doc) {
        match self {
            Syntax::Uppaal | Syntax::UppaalXml => out.push_str(", "),
            Syntax::Tchecker => out.push(';'),
        }
    }

    /// A comparison between two operands, with the spaces around it.
    fn op(self, out: &mut Doc, op: CmpOp) {
        match (self, op) {
            (Syntax::Uppaal, CmpOp::Lt) => out.push_str(" < "),
            (Syntax::Uppaal, CmpOp::Le) => out.push_str(" <= "),
            (Syntax::Uppaal, CmpOp::Gt) => out.push_str(" > "),
            (Syntax::Uppaal, CmpOp::Ge) => out.push_str(" >= "),
            (Syntax::UppaalXml, CmpOp::Lt) => out.push_str(" &lt; "),
            (Syntax::UppaalXml, CmpOp::Le) => out.push_str(" &lt;= "),
            (Syntax::UppaalXml, CmpOp::Gt) => out.push_str(" &gt; "),
            (Syntax::UppaalXml, CmpOp::Ge) => out.push_str(" &gt;= "),
            (Syntax::Uppaal | Syntax::UppaalXml, CmpOp::Eq) => out.push_str(" == "),
            (Syntax::Uppaal | Syntax::UppaalXml, CmpOp::Ne) => out.push_str(" != "),
            (Syntax::Tchecker, CmpOp::Lt) => out.push('<'),
            (Syntax::Tchecker, CmpOp::Le) => out.push_str("<="),
            (Syntax::Tchecker, CmpOp::Gt) => out.push('>'),
            (Syntax::Tchecker, CmpOp::Ge) => out.push_str(">="),
            (Syntax::Tchecker, CmpOp::Eq) => out.push_str("=="),
            (Syntax::Tchecker, CmpOp::Ne) => out.push_str("!="),
        }
    }
}

/// A document being written: bytes that are always UTF-8 (text goes in as
/// `&str` and `char`), with `String`'s `push_str` and `push`, and integers
/// written in place.
///
/// A byte buffer of its own rather than a `String`: most of an exported
/// document is short numbers (coordinates, ids, bounds), and a `String` can
/// only take a number's digits as a `&str` of some length, which is a call
/// to `memcpy` for a few bytes. [`Doc::int`] instead gathers the digits in
/// one word, appends its eight bytes at once and cuts the rest off again.
#[derive(Clone, Debug, Default)]
pub(crate) struct Doc {
    bytes: Vec<u8>,
}

impl Doc {
    /// An empty document with room for `capacity` bytes.
    pub(crate) fn with_capacity(capacity: usize) -> Doc {
        Doc { bytes: Vec::with_capacity(capacity) }
    }

    /// Reserves room for `additional` more bytes.
    pub(crate) fn reserve(&mut self, additional: usize) {
        self.bytes.reserve(additional);
    }

    /// The number of bytes written.
    pub(crate) fn len(&self) -> usize {
        self.bytes.len()
    }

    /// Empties the document, keeping its memory.
    pub(crate) fn clear(&mut self) {
        self.bytes.clear();
    }

    /// The bytes written.
    pub(crate) fn as_bytes(&self) -> &[u8] {
        &self.bytes
    }

    /// The document as a `String`.
    pub(crate) fn into_string(self) -> String {
        String::from_utf8(self.bytes).expect("a document is written from `&str` and `char` only")
    }

    /// Appends `text`.
    #[inline]
    pub(crate) fn push_str(&mut self, text: &str) {
        self.bytes.extend_from_slice(text.as_bytes());
    }

    /// Appends `c`.
    #[inline]
    pub(crate) fn push(&mut self, c: char) {
        if c.is_ascii() {
            self.bytes.push(c as u8);
        } else {
            self.push_str(c.encode_utf8(&mut [0; 4]));
        }
    }

    /// Appends the decimal digits of `value` (with a `-` if negative).
    #[inline]
    pub(crate) fn int(&mut self, value: i64) {
        if value < 0 {
            self.bytes.push(b'-');
        }
        self.count(value.unsigned_abs());
    }

    /// Appends the decimal digits of `value`.
    #[inline]
    pub(crate) fn count(&mut self, value: impl Into<u64>) {
        let value = value.into();
        match u32::try_from(value) {
            Ok(short) if short < 100_000_000 => self.digits(short),
            _ => self.push_str(itoa::Buffer::new().format(value)),
        }
    }

    /// Appends the digits of `value`, which has at most eight, as one
    /// eight-byte store cut back to the number's length ([`register`]).
    fn digits(&mut self, value: u32) {
        let (number, digits) = register(value);
        let end = self.bytes.len() + digits;
        self.bytes.extend_from_slice(&number.to_le_bytes());
        self.bytes.truncate(end);
    }

    /// Appends a name: its 16-byte block, cut back to the name's length,
    /// when it has one (the usual case), else its text.
    #[inline]
    pub(crate) fn name(&mut self, name: &Name<'_>) {
        let len = name.text.len();
        if len <= Name::BLOCK {
            let end = self.bytes.len() + len;
            self.bytes.extend_from_slice(&name.block);
            self.bytes.truncate(end);
        } else {
            self.push_str(&name.text);
        }
    }

    /// Appends a short text, as one fixed-size copy cut back to its length.
    #[inline]
    pub(crate) fn short(&mut self, text: &Short) {
        let end = self.bytes.len() + usize::from(text.len);
        self.bytes.extend_from_slice(&text.bytes);
        self.bytes.truncate(end);
    }
}

/// The digits of `value`, which has at most eight, and their number:
/// gathered in one `u64`, two at a time from the right, each pair going
/// below the ones after it, so that the first digit is its lowest byte.
/// (The digits stay in a register: writing them into a byte array and
/// reading that back as one word would stall the processor.)
fn register(mut value: u32) -> (u64, usize) {
    debug_assert!(value < 100_000_000);
    let mut number = 0u64;
    let mut digits = 0;
    while value >= 100 {
        let pair = 2 * (value % 100) as usize;
        value /= 100;
        number = number << 16 | u64::from(u16::from_le_bytes([PAIRS[pair], PAIRS[pair + 1]]));
        digits += 2;
    }
    if value >= 10 {
        let pair = 2 * value as usize;
        number = number << 16 | u64::from(u16::from_le_bytes([PAIRS[pair], PAIRS[pair + 1]]));
        digits += 2;
    } else {
        number = number << 8 | u64::from(b'0' + value as u8);
        digits += 1;
    }
    (number, digits)
}

/// A resolved name of a network, as the printers hold it: its text, and,
/// when it has at most [`Name::BLOCK`] bytes (nearly every name does), the
/// same bytes padded with zeros to a block of that size, so that
/// [`Doc::name`] appends it as one fixed-size copy. A printer writes a name
/// for every clock, variable and channel an expression mentions; as a
/// `&str` of some length each would be a call to `memcpy`, and reading it
/// would follow a pointer to the network's heap.
#[derive(Clone, Debug, PartialEq, Eq)]
pub(crate) struct Name<'a> {
    text: Cow<'a, str>,
    block: [u8; Name::BLOCK],
}

impl<'a> Name<'a> {
    /// The size of the block.
    const BLOCK: usize = 16;

    /// The name `text`.
    pub(crate) fn new(text: Cow<'a, str>) -> Name<'a> {
        let mut block = [0; Name::BLOCK];
        if let Some(bytes) = block.get_mut(..text.len()) {
            bytes.copy_from_slice(text.as_bytes());
        }
        Name { text, block }
    }
}

impl std::ops::Deref for Name<'_> {
    type Target = str;

    fn deref(&self) -> &str {
        &self.text
    }
}

impl Borrow<str> for Name<'_> {
    fn borrow(&self) -> &str {
        &self.text
    }
}

impl fmt::Display for Name<'_> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.text)
    }
}

impl PartialEq<str> for Name<'_> {
    fn eq(&self, other: &str) -> bool {
        self.text == other
    }
}

impl PartialEq<&str> for Name<'_> {
    fn eq(&self, other: &&str) -> bool {
        self.text == *other
    }
}

/// An ASCII text of at most [`Short::CAPACITY`] bytes, kept in a block of
/// that size, so that [`Doc::short`] appends it as one fixed-size copy: the
/// UPPAAL printer's location ids (`id<template>_<location>`, at most 23
/// bytes), which every transition writes twice.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) struct Short {
    bytes: [u8; Short::CAPACITY],
    len: u8,
}

impl Short {
    /// The size of the block.
    const CAPACITY: usize = 24;

    /// `prefix` (at most [`Short::CAPACITY`]` - 10` bytes, ASCII) followed
    /// by the digits of `number`.
    pub(crate) fn numbered(prefix: &str, number: u32) -> Short {
        assert!(prefix.is_ascii() && prefix.len() <= Short::CAPACITY - 10, "a short prefix");
        let mut bytes = [0; Short::CAPACITY];
        bytes[..prefix.len()].copy_from_slice(prefix.as_bytes());
        let mut len = prefix.len();
        if number < 100_000_000 {
            let (digits, count) = register(number);
            bytes[len..len + 8].copy_from_slice(&digits.to_le_bytes());
            len += count;
        } else {
            let mut buffer = itoa::Buffer::new();
            let digits = buffer.format(number).as_bytes();
            bytes[len..len + digits.len()].copy_from_slice(digits);
            len += digits.len();
        }
        bytes[len..].fill(0);
        Short { bytes, len: len as u8 }
    }
}

/// `00`, `01`, …, `99`.
const PAIRS: &[u8; 200] = b"\
    0001020304050607080910111213141516171819\
    2021222324252627282930313233343536373839\
    4041424344454647484950515253545556575859\
    6061626364656667686970717273747576777879\
    8081828384858687888990919293949596979899";

impl std::fmt::Write for Doc {
    fn write_str(&mut self, s: &str) -> std::fmt::Result {
        self.push_str(s);
        Ok(())
    }
}

/// Appends `text` with `<`, `>`, `&`, `'` and `"` escaped for XML.
pub(crate) fn escaped(out: &mut Doc, text: &str) {
    let mut start = 0;
    for (i, b) in text.bytes().enumerate() {
        let entity = match b {
            b'<' => "&lt;",
            b'>' => "&gt;",
            b'&' => "&amp;",
            b'\'' => "&apos;",
            b'"' => "&quot;",
            _ => continue,
        };
        out.push_str(&text[start..i]);
        out.push_str(entity);
        start = i + 1;
    }
    out.push_str(&text[start..]);
}

/// Appends `items`, each written by `write`, with `separator` between them.
#[inline]
fn joined<T>(out: &mut Doc, items: &[T], separator: impl Fn(&mut Doc), mut write: impl FnMut(&mut Doc, &T)) {
    for (i, item) in items.iter().enumerate() {
        if i > 0 {
            separator(out);
        }
        write(out, item);
    }
}

/// Appends a clock constraint: `x <= 30` / `x<=30`.
pub(crate) fn clock_constraint(out: &mut Doc, c: &ClockConstraint, names: &Names, syntax: Syntax) {
    out.name(&names.clocks[c.clock.index()]);
    syntax.op(out, c.op);
    out.int(c.bound);
}

/// Appends a conjunction of clock constraints (an invariant).
pub(crate) fn clock_constraints(out: &mut Doc, cs: &[ClockConstraint], names: &Names, syntax: Syntax) {
    joined(out, cs, |out| syntax.and(out), |out, c| clock_constraint(out, c, names, syntax));
}

/// Appends one conjunct of a guard.
pub(crate) fn constraint(out: &mut Doc, c: &Constraint, names: &Names, syntax: Syntax) {
    match *c {
        Constraint::Clock(cc) => clock_constraint(out, &cc, names, syntax),
        Constraint::Int { var, op, rhs } => {
            out.name(&names.vars[var.index()]);
            syntax.op(out, op);
            match rhs {
                IntTerm::Const(k) => out.int(k),
                IntTerm::Var(v) => out.name(&names.vars[v.index()]),
            }
        }
        Constraint::Bool { var, value } => match syntax {
            Syntax::Uppaal | Syntax::UppaalXml => {
                if !value {
                    out.push('!');
                }
                out.name(&names.vars[var.index()]);
            }
            Syntax::Tchecker => {
                out.name(&names.vars[var.index()]);
                out.push_str(if value { "==1" } else { "==0" });
            }
        },
    }
}

/// Appends a guard (a conjunction; nothing for the empty guard).
pub(crate) fn guard(out: &mut Doc, cs: &[Constraint], names: &Names, syntax: Syntax) {
    joined(out, cs, |out| syntax.and(out), |out, c| constraint(out, c, names, syntax));
}

/// Appends one update.
pub(crate) fn update(out: &mut Doc, u: &Update, names: &Names, syntax: Syntax) {
    match (*u, syntax.uppaal()) {
        (Update::ResetClock(c), _) => {
            out.name(&names.clocks[c.index()]);
            if syntax.uppaal() {
                out.push_str(" = 0");
            } else {
                out.push_str("=0");
            }
        }
        (Update::Int { var, op, value }, true) => {
            out.name(&names.vars[var.index()]);
            match op {
                AssignOp::Set => out.push_str(" = "),
                AssignOp::Add => out.push_str(" += "),
                AssignOp::Sub => out.push_str(" -= "),
            }
            out.int(value);
        }
        (Update::Int { var, op, value }, false) => {
            let v = &names.vars[var.index()];
            out.name(v);
            out.push('=');
            // TChecker has no `+=`: `m=m+1`, with the sign folded in.
            let adds = match op {
                AssignOp::Set => {
                    out.int(value);
                    return;
                }
                AssignOp::Add => value >= 0,
                AssignOp::Sub => value < 0,
            };
            out.name(v);
            out.push(if adds { '+' } else { '-' });
            out.count(value.unsigned_abs());
        }
        (Update::Bool { var, value }, true) => {
            out.name(&names.vars[var.index()]);
            if value {
                out.push_str(" = true");
            } else {
                out.push_str(" = false");
            }
        }
        (Update::Bool { var, value }, false) => {
            out.name(&names.vars[var.index()]);
            out.push_str(if value { "=1" } else { "=0" });
        }
    }
}

/// Appends a sequence of updates.
pub(crate) fn updates(out: &mut Doc, us: &[Update], names: &Names, syntax: Syntax) {
    joined(out, us, |out| syntax.then(out), |out, u| update(out, u, names, syntax));
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn escaping_keeps_other_text() {
        let mut out = Doc::default();
        out.push('[');
        escaped(&mut out, "x < 3 && y > 'a' \"b\" é");
        assert_eq!(out.into_string(), "[x &lt; 3 &amp;&amp; y &gt; &apos;a&apos; &quot;b&quot; é");
        let mut plain = Doc::default();
        escaped(&mut plain, "no entities");
        assert_eq!(plain.into_string(), "no entities");
    }

    #[test]
    fn integers_are_written_as_itoa_writes_them() {
        let mut values: Vec<i64> = vec![0, 7, -42, i64::MIN, i64::MAX, 99_999_999, 100_000_000, -100_000_000];
        for digits in 0..19 {
            let p = 10i64.pow(digits);
            values.extend([p - 1, p, p + 1, -p, -(p - 1)]);
        }
        for v in values {
            let mut out = Doc::default();
            out.push_str("a");
            out.int(v);
            out.push('é');
            assert_eq!(out.into_string(), format!("a{v}é"));
        }
        let mut out = Doc::default();
        out.count(u64::MAX);
        out.count(0u32);
        assert_eq!(out.into_string(), format!("{}0", u64::MAX));
    }

    #[test]
    fn names_are_written_whole_at_every_length() {
        for len in 0..40 {
            let text: String = (0..len).map(|i| char::from(b'a' + (i % 26) as u8)).collect();
            let name = Name::new(Cow::Owned(text.clone()));
            let mut out = Doc::default();
            out.push('[');
            out.name(&name);
            out.push(']');
            assert_eq!(out.into_string(), format!("[{text}]"));
            assert_eq!(&*name, text.as_str());
        }
    }

    #[test]
    fn numbered_texts_are_the_prefix_and_the_number() {
        for prefix in ["", "id0_", "id4294967295_"] {
            for number in [0, 9, 10, 99_999_999, 100_000_000, u32::MAX] {
                let mut out = Doc::default();
                out.short(&Short::numbered(prefix, number));
                out.push('"');
                assert_eq!(out.into_string(), format!("{prefix}{number}\""));
            }
        }
    }

    proptest::proptest! {
        #[test]
        fn any_integer_is_written_as_display_writes_it(v: i64, u: u64) {
            let mut out = Doc::default();
            out.int(v);
            out.push(' ');
            out.count(u);
            proptest::prop_assert_eq!(out.into_string(), format!("{v} {u}"));
        }
    }
}
