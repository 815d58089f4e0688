//! Where a printer's document goes: into one buffer, or a chunk at a time
//! into an [`io::Write`](std::io::Write).
//!
//! A printer appends its text to a buffer, a [`Doc`] ([`crate::doc`]) and,
//! after every element it writes (a location, a transition, a line), asks
//! [`Spill::check`] whether the buffer holds a chunk; when it streams, the
//! chunk goes to the writer and the buffer is emptied. So `to_xml` and
//! `write_xml` are one printer: the first keeps the whole document in its
//! buffer, the second needs memory for one chunk only, whatever the size of
//! the network (an export of a large spec is tens of megabytes, and memory
//! the process has not touched before costs a page fault per page: writing a
//! file in chunks touches 64 KiB instead).

use std::io;

use crate::ExportError;
use crate::doc::Doc;

/// The size of a chunk handed to the writer.
pub(crate) const CHUNK: usize = 1 << 16;

/// The capacity of a streaming printer's buffer: a chunk, and room for the
/// element that fills it (an element is rarely more than a few kilobytes).
pub(crate) const STREAM_CAPACITY: usize = CHUNK + (1 << 14);

/// The writer a streaming printer hands its chunks to, if any.
pub(crate) struct Spill<'w> {
    sink: Option<&'w mut dyn io::Write>,
    /// The target format, for errors.
    format: &'static str,
}

impl<'w> Spill<'w> {
    /// No writer: the buffer keeps the whole document.
    pub(crate) fn none(format: &'static str) -> Spill<'w> {
        Spill { sink: None, format }
    }

    /// Chunks go to `sink`.
    pub(crate) fn to(sink: &'w mut dyn io::Write, format: &'static str) -> Spill<'w> {
        Spill { sink: Some(sink), format }
    }

    /// Hands `out` to the writer, if there is one and `out` holds a chunk.
    #[inline]
    pub(crate) fn check(&mut self, out: &mut Doc) -> Result<(), ExportError> {
        if self.sink.is_some() && out.len() >= CHUNK { self.flush(out) } else { Ok(()) }
    }

    /// Hands all of `out` to the writer, if there is one, and flushes it.
    pub(crate) fn finish(&mut self, out: &mut Doc) -> Result<(), ExportError> {
        self.flush(out)?;
        match &mut self.sink {
            Some(sink) => sink.flush().map_err(|e| self.error(&e)),
            None => Ok(()),
        }
    }

    #[cold]
    fn flush(&mut self, out: &mut Doc) -> Result<(), ExportError> {
        let Some(sink) = &mut self.sink else { return Ok(()) };
        let written = sink.write_all(out.as_bytes());
        out.clear();
        written.map_err(|e| self.error(&e))
    }

    fn error(&self, e: &io::Error) -> ExportError {
        ExportError::Write { format: self.format, message: e.to_string() }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::doc::Text;

    /// A writer that takes `budget` bytes, then fails.
    struct Full {
        budget: usize,
    }

    impl io::Write for Full {
        fn write(&mut self, buf: &[u8]) -> io::Result<usize> {
            if self.budget == 0 {
                return Err(io::Error::new(io::ErrorKind::StorageFull, "no space left"));
            }
            let n = buf.len().min(self.budget);
            self.budget -= n;
            Ok(n)
        }

        fn flush(&mut self) -> io::Result<()> {
            Ok(())
        }
    }

    #[test]
    fn chunks_reach_the_writer_in_order() {
        let mut sink = Vec::new();
        let mut out = Doc::default();
        let mut spill = Spill::to(&mut sink, "test");
        let mut expected = String::new();
        for i in 0..20_000 {
            let line = format!("line {i}\n");
            out.push_str(&line);
            expected.push_str(&line);
            spill.check(&mut out).unwrap();
            assert!(out.len() < CHUNK);
        }
        spill.finish(&mut out).unwrap();
        assert_eq!(out.len(), 0);
        assert_eq!(String::from_utf8(sink).unwrap(), expected);
    }

    #[test]
    fn without_a_writer_the_buffer_keeps_everything() {
        let mut out = Doc::default();
        out.push_str(&"x".repeat(3 * CHUNK));
        let mut spill = Spill::none("test");
        spill.check(&mut out).unwrap();
        spill.finish(&mut out).unwrap();
        assert_eq!(out.len(), 3 * CHUNK);
    }

    #[test]
    fn a_failing_writer_is_an_error_that_names_the_format() {
        let mut sink = Full { budget: 10 };
        let mut out = Doc::default();
        out.push_str(&"y".repeat(CHUNK));
        let mut spill = Spill::to(&mut sink, "UPPAAL");
        let e = spill.check(&mut out).unwrap_err();
        assert_eq!(e.to_string(), "cannot write the UPPAAL document: no space left");
    }
}
