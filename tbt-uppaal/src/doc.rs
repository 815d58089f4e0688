//! The buffer a printer writes a document into, and the pieces it is made
//! of: text, integers, names and ids, each appended in place.
//!
//! Most of an exported document is short pieces: literal markup, numbers
//! (coordinates, ids, bounds) and names. Each goes straight into one buffer;
//! none is a `String` of its own, and none goes through `core::fmt`. Short
//! pieces of some length (numbers, names, ids) are appended as one store of
//! a fixed-size block (8, 16 or 24 bytes) whose first bytes are the piece,
//! the rest being overwritten by what follows: appending them as a `&str`
//! of some length would be a call to `memcpy` for a few bytes.
//!
//! # Two writers
//!
//! [`Doc`] is the document: a buffer that grows, and is always UTF-8 up to
//! its end (everything appended is text). A [`Cursor`] writes one element
//! (a location, a transition) into the room a `Doc` has left, then hands it
//! back ([`Doc::write_with`]). The cursor is there for speed: it holds the
//! room as a `&mut [u8]` and never grows it, so the compiler keeps its
//! position in a register across the element's dozens of appends, where
//! appending to a growing buffer must load and store its length around
//! every one. An element that does not fit marks the cursor full and is
//! written again into more room.
//!
//! Both implement [`Text`], which the printers and the expression writers
//! of [`crate::text`] are written against.

use std::borrow::{Borrow, Cow};
use std::fmt;

/// Where a printer appends text: [`Doc`] or [`Cursor`].
///
/// Two methods append bytes; the others are written with them. Everything
/// appended is UTF-8 text (`&str`, `char`, ASCII digits), so a document is
/// always UTF-8.
pub(crate) trait Text {
    /// Appends `bytes`, which are UTF-8 text.
    fn put(&mut self, bytes: &[u8]);

    /// Appends the first `len` bytes of `block` (UTF-8 text, `len <= N`),
    /// as one store of all `N`: the bytes after `len` are overwritten by
    /// what is appended next.
    fn block<const N: usize>(&mut self, block: &[u8; N], len: usize);

    /// Appends `text`.
    #[inline]
    fn push_str(&mut self, text: &str) {
        self.put(text.as_bytes());
    }

    /// Appends `c`.
    #[inline]
    fn push(&mut self, c: char) {
        if c.is_ascii() {
            self.put(&[c as u8]);
        } else {
            self.put(c.encode_utf8(&mut [0; 4]).as_bytes());
        }
    }

    /// Appends the decimal digits of `value` (with a `-` if negative).
    #[inline]
    fn int(&mut self, value: i64) {
        if value < 0 {
            self.put(b"-");
        }
        self.count(value.unsigned_abs());
    }

    /// Appends the decimal digits of `value`.
    #[inline]
    fn count(&mut self, value: impl Into<u64>) {
        let value = value.into();
        match u32::try_from(value) {
            Ok(short) if short < 100_000_000 => {
                let (number, digits) = register(short);
                self.block(&number.to_le_bytes(), digits);
            }
            _ => self.put(itoa::Buffer::new().format(value).as_bytes()),
        }
    }

    /// Appends a name: its 16-byte block, cut back to the name's length,
    /// when it has one (the usual case), else its text.
    #[inline]
    fn name(&mut self, name: &Name<'_>) {
        let len = name.text.len();
        if len <= Name::BLOCK {
            self.block(&name.block, len);
        } else {
            self.put(name.text.as_bytes());
        }
    }

    /// Appends a short text, as one fixed-size copy cut back to its length.
    #[inline]
    fn short(&mut self, text: &Short) {
        self.block(&text.bytes, usize::from(text.len));
    }
}

/// A document being written: bytes that are always UTF-8 up to its end.
///
/// The buffer is kept filled with bytes (zeros, or text past the end) up to
/// its length, and the document's end is kept apart: so a [`Cursor`] can
/// write into the room after the end as a plain `&mut [u8]`, and a block
/// can be stored whole past the end ([`Text::block`]).
#[derive(Clone, Debug, Default)]
pub(crate) struct Doc {
    bytes: Vec<u8>,
    end: usize,
}

impl Doc {
    /// An empty document with room for `capacity` bytes.
    pub(crate) fn with_capacity(capacity: usize) -> Doc {
        // Zeroed memory from the allocator: a large buffer is mapped pages,
        // which the system zeroes only as they are first written.
        Doc { bytes: vec![0; capacity], end: 0 }
    }

    /// Makes room for `additional` more bytes.
    #[inline]
    pub(crate) fn reserve(&mut self, additional: usize) {
        if additional > self.bytes.len() - self.end {
            self.grow(additional);
        }
    }

    #[cold]
    #[inline(never)]
    fn grow(&mut self, additional: usize) {
        let len = (self.end + additional).max(2 * self.bytes.len()).max(64);
        self.bytes.resize(len, 0);
    }

    /// The number of bytes written.
    pub(crate) fn len(&self) -> usize {
        self.end
    }

    /// Empties the document, keeping its memory.
    pub(crate) fn clear(&mut self) {
        self.end = 0;
    }

    /// The bytes written.
    pub(crate) fn as_bytes(&self) -> &[u8] {
        &self.bytes[..self.end]
    }

    /// The document as a `String`.
    pub(crate) fn into_string(mut self) -> String {
        self.bytes.truncate(self.end);
        String::from_utf8(self.bytes).expect("a document is written from UTF-8 text only")
    }

    /// Appends what `write` writes through a [`Cursor`], which starts with
    /// room for at least `room` bytes. If it does not fit, the room is made
    /// larger and `write` runs again, so it must write the same each time
    /// (it does when it only reads the network).
    #[inline]
    pub(crate) fn write_with(&mut self, mut room: usize, mut write: impl FnMut(&mut Cursor<'_>)) {
        loop {
            self.reserve(room);
            let free = &mut self.bytes[self.end..];
            let len = free.len();
            let mut cursor = Cursor { rest: free, full: false };
            write(&mut cursor);
            if !cursor.full {
                self.end += len - cursor.rest.len();
                return;
            }
            room = (2 * len).max(64);
        }
    }
}

impl Text for Doc {
    #[inline]
    fn put(&mut self, bytes: &[u8]) {
        self.reserve(bytes.len());
        self.bytes[self.end..self.end + bytes.len()].copy_from_slice(bytes);
        self.end += bytes.len();
    }

    #[inline]
    fn block<const N: usize>(&mut self, block: &[u8; N], len: usize) {
        debug_assert!(len <= N);
        self.reserve(N);
        self.bytes[self.end..self.end + N].copy_from_slice(block);
        self.end += len;
    }
}

impl fmt::Write for Doc {
    fn write_str(&mut self, s: &str) -> fmt::Result {
        self.push_str(s);
        Ok(())
    }
}

/// Writes one element into the room after a [`Doc`]'s end
/// ([`Doc::write_with`]). Appending never grows the room: what does not fit
/// marks the cursor full, and the element is written again into more room.
pub(crate) struct Cursor<'a> {
    /// The room not written yet.
    rest: &'a mut [u8],
    /// Whether something did not fit.
    full: bool,
}

impl Text for Cursor<'_> {
    #[inline]
    fn put(&mut self, bytes: &[u8]) {
        if bytes.len() <= self.rest.len() {
            let (to, rest) = std::mem::take(&mut self.rest).split_at_mut(bytes.len());
            to.copy_from_slice(bytes);
            self.rest = rest;
        } else {
            self.full = true;
        }
    }

    #[inline]
    fn block<const N: usize>(&mut self, block: &[u8; N], len: usize) {
        debug_assert!(len <= N);
        let len = len.min(N);
        if N <= self.rest.len() {
            let rest = std::mem::take(&mut self.rest);
            rest[..N].copy_from_slice(block);
            self.rest = &mut rest[len..];
        } else {
            self.full = true;
        }
    }
}

/// The digits of `value`, which has at most eight, and their number:
/// gathered in one `u64`, two at a time from the right, each pair going
/// below the ones after it, so that the first digit is its lowest byte.
/// (The digits stay in a register: writing them into a byte array and
/// reading that back as one word would stall the processor.)
#[inline]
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

/// `00`, `01`, …, `99`.
const PAIRS: &[u8; 200] = b"\
    0001020304050607080910111213141516171819\
    2021222324252627282930313233343536373839\
    4041424344454647484950515253545556575859\
    6061626364656667686970717273747576777879\
    8081828384858687888990919293949596979899";

/// A resolved name of a network, as the printers hold it: its text, and,
/// when it has at most [`Name::BLOCK`] bytes (nearly every name does), the
/// same bytes padded with zeros to a block of that size, so that
/// [`Text::name`] appends it as one fixed-size copy. A printer writes a name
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

/// An ASCII text of at most [`Short::CAPACITY`] bytes, kept in a block of
/// that size, so that [`Text::short`] appends it as one fixed-size copy: the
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

#[cfg(test)]
mod tests {
    use super::*;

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

    /// Appends piece `i` of a test document.
    fn piece(out: &mut impl Text, i: usize, name: &Name<'_>) {
        match i % 4 {
            0 => out.push_str("<a piece of markup/>"),
            1 => out.int(i as i64 * 7919 - 50_000),
            2 => out.name(name),
            _ => out.push('é'),
        }
    }

    #[test]
    fn a_cursor_that_runs_out_of_room_writes_again_into_more() {
        let name = Name::new(Cow::Borrowed("x_reach_a"));
        let mut direct = Doc::default();
        let mut through_cursors = Doc::with_capacity(3);
        for element in 0..200 {
            let pieces = element % 13;
            for i in 0..pieces {
                piece(&mut direct, i + element, &name);
            }
            // Room for one byte at first: most elements do not fit and are
            // written again.
            through_cursors.write_with(1, |c| (0..pieces).for_each(|i| piece(c, i + element, &name)));
            assert_eq!(through_cursors.as_bytes(), direct.as_bytes(), "after element {element}");
        }
        through_cursors.clear();
        assert_eq!(through_cursors.len(), 0);
        through_cursors.push_str("again");
        assert_eq!(through_cursors.into_string(), "again");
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

        #[test]
        fn cursors_write_what_the_document_writes(v: i64, text in "\\PC{0,40}", room in 0usize..64) {
            let mut direct = Doc::default();
            direct.push_str(&text);
            direct.int(v);
            let mut cursor = Doc::default();
            cursor.write_with(room, |c| {
                c.push_str(&text);
                c.int(v);
            });
            proptest::prop_assert_eq!(cursor.into_string(), direct.into_string());
        }
    }
}
