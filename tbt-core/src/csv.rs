//! CSV traces (INTERCHANGE.md "Traces"): a header `t,SIGNAL,…`, then one row
//! per observation whose values are numbers or `true`/`false`.
//!
//! [`Reader`] streams: it reads one line at a time from any
//! [`std::io::BufRead`] (a file, standard input, a pipe that stays open), so a
//! trace of any length is read in the memory of one row, and a row is
//! available as soon as its line has arrived. Every error is a value
//! ([`CsvError`]) that says on which line and in which column (both from 1,
//! columns in characters) what is wrong; no input makes the reader panic.
//!
//! The values of a row are `f64`s, in the order of the header's signals, ready
//! for a spec's props (`syntax::TextSpec::bind`, feature `syntax`, binds them
//! to these columns): a number is parsed correctly rounded (the nearest double),
//! `true` is `1` and `false` is `0`. NaN, infinities and numbers too large
//! for a double are refused, because a comparison with NaN would silently be
//! false. The time stamp `t` must be a finite number; that time stamps
//! increase is checked by the monitor that receives the rows
//! ([`crate::ObservationError`]), not here.
//!
//! # Dialect
//!
//! Fields are separated by commas and trimmed of surrounding white space; a
//! field may be wrapped in double quotes, which are removed (there is no
//! escaping: a field cannot contain a comma). Lines end in `\n` or `\r\n`;
//! blank lines are skipped. A line longer than [`MAX_LINE`] bytes is refused.
//!
//! This small reader is written here rather than taken from the `csv` crate
//! because the format is a small subset (numbers and two words, no quoting of
//! separators), because its errors must name the column of the offending
//! field in characters (the `csv` crate reports bytes of a record), and so
//! that tbt-core needs no further dependency.
//!
//! # Example
//!
//! ```
//! use tbt_core::csv::{CsvErrorKind, Reader};
//!
//! let text = "t, x ,ok\n0,1.5,true\n\n1,-2,false\n2,NaN,true\n";
//! let mut reader = Reader::new(text.as_bytes()).unwrap();
//! assert_eq!(reader.signals(), ["x", "ok"]);
//!
//! let row = reader.next().unwrap().unwrap();
//! assert_eq!((row.line, row.t, row.values.as_slice()), (2, 0.0, [1.5, 1.0].as_slice()));
//! let row = reader.next().unwrap().unwrap();
//! assert_eq!((row.line, row.t, row.values.as_slice()), (4, 1.0, [-2.0, 0.0].as_slice()));
//!
//! // A NaN is refused with its line and column.
//! let error = reader.next().unwrap().unwrap_err();
//! assert_eq!((error.line, error.column), (5, 3));
//! assert!(matches!(error.kind, CsvErrorKind::NotFinite { .. }));
//! assert_eq!(error.to_string(), "5:3: column `x`: `NaN` is not a finite number");
//! assert!(reader.next().is_none());
//! ```

use std::io::{self, BufRead, Read};

/// The longest line a [`Reader`] accepts, in bytes (16 MiB): a guard against
/// input without line breaks, not a limit any real trace meets.
pub const MAX_LINE: usize = 16 << 20;

/// One row of a CSV trace: one observation.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Row {
    /// The row's line in the input, from 1.
    pub line: usize,
    /// The time stamp (column `t`).
    pub t: f64,
    /// The values of the signals, in the order of [`Reader::signals`]
    /// (`true` is `1`, `false` is `0`).
    pub values: Vec<f64>,
}

/// An input that is not a CSV trace, or could not be read.
#[derive(Debug, thiserror::Error)]
#[error("{line}:{column}: {kind}")]
pub struct CsvError {
    /// The line, from 1.
    pub line: usize,
    /// The column, from 1, in characters.
    pub column: usize,
    /// What is wrong.
    #[source]
    pub kind: CsvErrorKind,
}

/// The rule a CSV trace breaks.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum CsvErrorKind {
    /// The input could not be read.
    #[error("cannot read the trace: {0}")]
    Io(#[source] io::Error),
    /// The input has no header line.
    #[error("empty trace: expected a header `t,SIGNAL,…`")]
    Empty,
    /// The header's first column is not `t`.
    #[error("the first column must be `t`, found `{found}`")]
    FirstColumn {
        /// The first column's name.
        found: String,
    },
    /// A column of the header has no name.
    #[error("empty column name")]
    EmptyColumnName,
    /// Two columns of the header have the same name (or a signal is named `t`).
    #[error("duplicate column `{name}`")]
    DuplicateColumn {
        /// The name.
        name: String,
    },
    /// A row has more or fewer fields than the header.
    #[error("expected {expected} fields (as in the header), found {found}")]
    FieldCount {
        /// The number of columns of the header.
        expected: usize,
        /// The number of fields of the row.
        found: usize,
    },
    /// A field is neither a number nor `true`/`false`.
    #[error("column `{column}`: expected a number or `true`/`false`, found `{found}`")]
    NotAValue {
        /// The column's name.
        column: String,
        /// The field.
        found: String,
    },
    /// A time stamp is not a number.
    #[error("column `t`: expected a time stamp (a number), found `{found}`")]
    NotATime {
        /// The field.
        found: String,
    },
    /// A number is NaN, infinite, or too large for a double.
    #[error("column `{column}`: `{found}` is not a finite number")]
    NotFinite {
        /// The column's name.
        column: String,
        /// The field.
        found: String,
    },
    /// A line is not UTF-8 text.
    #[error("the line is not UTF-8 text")]
    NotUtf8,
    /// A line is longer than [`MAX_LINE`] bytes.
    #[error("the line is longer than {MAX_LINE} bytes")]
    LineTooLong,
}

/// A streaming reader of a CSV trace over any [`BufRead`].
///
/// [`Reader::new`] reads the header; then each [`Reader::read_row`] (or each
/// item of the [`Iterator`]) reads the next non-blank line. After an error in
/// a row the reader goes on with the next line; after an error of reading
/// ([`CsvErrorKind::Io`]) or an over-long line ([`CsvErrorKind::LineTooLong`])
/// it is finished. See the [module documentation](self) for an example.
#[derive(Debug)]
pub struct Reader<R> {
    source: R,
    signals: Vec<String>,
    /// The last line read, from 1.
    line: usize,
    /// The bytes of that line, without its line break.
    bytes: Vec<u8>,
    /// Whether the input is at its end (or unreadable).
    done: bool,
}

/// Splits a line into trimmed fields with their 1-based character columns.
fn fields(line: &str) -> impl Iterator<Item = (usize, &str)> {
    let mut column = 1;
    line.split(',').map(move |f| {
        let lead = f.chars().take_while(|c| c.is_whitespace()).count();
        let v = f.trim();
        let v = v.strip_prefix('"').and_then(|v| v.strip_suffix('"')).unwrap_or(v);
        let at = column + lead;
        column += f.chars().count() + 1;
        (at, v)
    })
}

/// The value of a field: a finite number, `true` (1) or `false` (0).
fn value(field: &str, column: &str) -> Result<f64, CsvErrorKind> {
    match field {
        "true" => Ok(1.0),
        "false" => Ok(0.0),
        _ => match field.parse::<f64>() {
            Ok(v) if v.is_finite() => Ok(v),
            Ok(_) => Err(CsvErrorKind::NotFinite { column: column.to_string(), found: field.to_string() }),
            Err(_) => Err(CsvErrorKind::NotAValue { column: column.to_string(), found: field.to_string() }),
        },
    }
}

impl<R: BufRead> Reader<R> {
    /// Reads the header `t,SIGNAL,…` (skipping blank lines before it).
    pub fn new(source: R) -> Result<Reader<R>, CsvError> {
        let mut reader = Reader { source, signals: Vec::new(), line: 0, bytes: Vec::new(), done: false };
        if !reader.fill()? {
            return Err(CsvError { line: reader.line.max(1), column: 1, kind: CsvErrorKind::Empty });
        }
        let line = reader.line;
        let error = |column, kind| CsvError { line, column, kind };
        let header = text(&reader.bytes, line)?;
        let mut columns = fields(header);
        match columns.next() {
            Some((_, "t")) => {}
            Some((column, found)) => {
                return Err(error(column, CsvErrorKind::FirstColumn { found: found.to_string() }));
            }
            None => unreachable!("split yields at least one field"),
        }
        let mut signals: Vec<String> = Vec::new();
        for (column, name) in columns {
            if name.is_empty() {
                return Err(error(column, CsvErrorKind::EmptyColumnName));
            }
            if name == "t" || signals.iter().any(|s| s == name) {
                return Err(error(column, CsvErrorKind::DuplicateColumn { name: name.to_string() }));
            }
            signals.push(name.to_string());
        }
        reader.signals = signals;
        Ok(reader)
    }

    /// The signals of the header (its columns after `t`), in order.
    pub fn signals(&self) -> &[String] {
        &self.signals
    }

    /// The last line read, from 1 (0 before any).
    pub fn line(&self) -> usize {
        self.line
    }

    /// The source, e.g. to see what it holds in its buffer: a
    /// [`std::io::BufReader`] whose buffer holds no line break will wait for
    /// input at the next row.
    pub fn get_ref(&self) -> &R {
        &self.source
    }

    /// Reads the next row into `row` (reusing its allocation): `Ok(true)` for
    /// a row, `Ok(false)` at the end of the input.
    ///
    /// It returns as soon as the row's line has been read: it never waits
    /// for the line after it.
    pub fn read_row(&mut self, row: &mut Row) -> Result<bool, CsvError> {
        if !self.fill()? {
            return Ok(false);
        }
        let line = self.line;
        let error = |column, kind| CsvError { line, column, kind };
        let text = text(&self.bytes, line)?;
        let expected = self.signals.len() + 1;
        row.line = line;
        row.values.clear();
        let mut count = 0;
        for (column, field) in fields(text) {
            if count == 0 {
                row.t = match value(field, "t") {
                    Ok(t) if field != "true" && field != "false" => Ok(t),
                    Err(kind @ CsvErrorKind::NotFinite { .. }) => Err(kind),
                    _ => Err(CsvErrorKind::NotATime { found: field.to_string() }),
                }
                .map_err(|kind| error(column, kind))?;
            } else if count < expected {
                let v = value(field, &self.signals[count - 1]).map_err(|kind| error(column, kind))?;
                row.values.push(v);
            } else {
                let found = fields(text).count();
                return Err(error(column, CsvErrorKind::FieldCount { expected, found }));
            }
            count += 1;
        }
        if count < expected {
            let end = text.trim_end().chars().count() + 1;
            return Err(error(end, CsvErrorKind::FieldCount { expected, found: count }));
        }
        Ok(true)
    }

    /// Reads the next non-blank line into `self.bytes`, without its line
    /// break: `false` at the end of the input (or after a fatal error).
    fn fill(&mut self) -> Result<bool, CsvError> {
        loop {
            if self.done {
                return Ok(false);
            }
            self.bytes.clear();
            let limit = MAX_LINE as u64 + 1;
            let read = self.source.by_ref().take(limit).read_until(b'\n', &mut self.bytes);
            match read {
                Ok(0) => {
                    self.done = true;
                    return Ok(false);
                }
                Ok(_) => {}
                Err(e) => {
                    self.done = true;
                    return Err(CsvError { line: self.line + 1, column: 1, kind: CsvErrorKind::Io(e) });
                }
            }
            self.line += 1;
            if self.bytes.last() == Some(&b'\n') {
                self.bytes.pop();
                if self.bytes.last() == Some(&b'\r') {
                    self.bytes.pop();
                }
            } else if self.bytes.len() > MAX_LINE {
                self.done = true;
                return Err(CsvError { line: self.line, column: 1, kind: CsvErrorKind::LineTooLong });
            }
            if !self.bytes.iter().all(u8::is_ascii_whitespace) {
                return Ok(true);
            }
        }
    }
}

/// The bytes of line `line` as text.
fn text(bytes: &[u8], line: usize) -> Result<&str, CsvError> {
    std::str::from_utf8(bytes).map_err(|e| {
        let column = String::from_utf8_lossy(&bytes[..e.valid_up_to()]).chars().count() + 1;
        CsvError { line, column, kind: CsvErrorKind::NotUtf8 }
    })
}

impl<R: BufRead> Iterator for Reader<R> {
    type Item = Result<Row, CsvError>;

    fn next(&mut self) -> Option<Self::Item> {
        let mut row = Row::default();
        match self.read_row(&mut row) {
            Ok(true) => Some(Ok(row)),
            Ok(false) => None,
            Err(e) => Some(Err(e)),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    fn read(text: &str) -> Result<(Vec<String>, Vec<Row>), CsvError> {
        let reader = Reader::new(text.as_bytes())?;
        let signals = reader.signals().to_vec();
        let rows = reader.collect::<Result<Vec<_>, _>>()?;
        Ok((signals, rows))
    }

    fn error(text: &str) -> String {
        read(text).err().unwrap().to_string()
    }

    #[test]
    fn rows_and_their_lines() {
        let (signals, rows) = read("\n t, x ,\"ok\"\r\n0,1.5,true\r\n\n   \n1,-2e-3,false").unwrap();
        assert_eq!(signals, ["x", "ok"]);
        assert_eq!(
            rows,
            [Row { line: 3, t: 0.0, values: vec![1.5, 1.0] }, Row { line: 6, t: 1.0, values: vec![-2e-3, 0.0] },]
        );
        let (signals, rows) = read("t\n0\n").unwrap();
        assert!(signals.is_empty());
        assert_eq!(rows, [Row { line: 2, t: 0.0, values: vec![] }]);
        assert_eq!(read("t,x\n").unwrap().1, []);
    }

    #[test]
    fn header_errors() {
        assert_eq!(error(""), "1:1: empty trace: expected a header `t,SIGNAL,…`");
        assert_eq!(error("\n\n"), "2:1: empty trace: expected a header `t,SIGNAL,…`");
        assert_eq!(error("x,t\n"), "1:1: the first column must be `t`, found `x`");
        assert_eq!(error("t,x,x\n"), "1:5: duplicate column `x`");
        assert_eq!(error("t, x,  t\n"), "1:8: duplicate column `t`");
        assert_eq!(error("t,x,\n"), "1:5: empty column name");
    }

    #[test]
    fn row_errors_name_line_and_column() {
        assert_eq!(error("t,x\n0,abc\n"), "2:3: column `x`: expected a number or `true`/`false`, found `abc`");
        assert_eq!(error("t,x\n0,  NaN\n"), "2:5: column `x`: `NaN` is not a finite number");
        assert_eq!(error("t,x\n0,-inf\n"), "2:3: column `x`: `-inf` is not a finite number");
        assert_eq!(error("t,x\n0,1e400\n"), "2:3: column `x`: `1e400` is not a finite number");
        assert_eq!(error("t,x\ninf,1\n"), "2:1: column `t`: `inf` is not a finite number");
        assert_eq!(error("t,x\ntrue,1\n"), "2:1: column `t`: expected a time stamp (a number), found `true`");
        assert_eq!(error("t,x\n 1s,1\n"), "2:2: column `t`: expected a time stamp (a number), found `1s`");
        assert_eq!(error("t,x\n0\n"), "2:2: expected 2 fields (as in the header), found 1");
        assert_eq!(error("t,x\n0,1,2,3\n"), "2:5: expected 2 fields (as in the header), found 4");
        assert_eq!(error("t,x\n0,\n"), "2:3: column `x`: expected a number or `true`/`false`, found ``");
        // Columns count characters, not bytes.
        assert_eq!(error("t,é\n0,é\n"), "2:3: column `é`: expected a number or `true`/`false`, found `é`");
    }

    #[test]
    fn invalid_utf8_names_the_column() {
        let mut reader = Reader::new(&b"t,x\n0,\xff\n1,2\n"[..]).unwrap();
        let e = reader.next().unwrap().unwrap_err();
        assert_eq!((e.line, e.column), (2, 3));
        assert!(matches!(e.kind, CsvErrorKind::NotUtf8));
        // The reader goes on after a bad row.
        assert_eq!(reader.next().unwrap().unwrap(), Row { line: 3, t: 1.0, values: vec![2.0] });
        assert!(reader.next().is_none());
    }

    #[test]
    fn an_io_error_ends_the_reader() {
        struct Failing(usize);
        impl Read for Failing {
            fn read(&mut self, buf: &mut [u8]) -> io::Result<usize> {
                if self.0 == 0 {
                    return Err(io::Error::other("the disk is gone"));
                }
                self.0 = 0;
                let text = b"t,x\n0,1\n";
                buf[..text.len()].copy_from_slice(text);
                Ok(text.len())
            }
        }
        let mut reader = Reader::new(io::BufReader::new(Failing(1))).unwrap();
        assert_eq!(reader.next().unwrap().unwrap().values, [1.0]);
        let e = reader.next().unwrap().unwrap_err();
        assert_eq!(e.to_string(), "3:1: cannot read the trace: the disk is gone");
        assert!(reader.next().is_none());
    }

    #[test]
    fn an_overlong_line_is_refused() {
        let text = format!("t,x\n0,{}\n", "1".repeat(MAX_LINE));
        let mut reader = Reader::new(text.as_bytes()).unwrap();
        let e = reader.next().unwrap().unwrap_err();
        assert!(matches!(e.kind, CsvErrorKind::LineTooLong), "{e}");
        assert_eq!(e.line, 2);
        assert!(reader.next().is_none());
    }

    #[test]
    fn reads_rows_as_they_arrive() {
        // A source that hands out one line per read: each row is available
        // before the next line exists.
        struct Lines(Vec<&'static str>);
        impl Read for Lines {
            fn read(&mut self, buf: &mut [u8]) -> io::Result<usize> {
                let Some(l) = self.0.first().copied() else { return Ok(0) };
                assert!(!l.is_empty(), "read past the row that was asked for");
                self.0.remove(0);
                buf[..l.len()].copy_from_slice(l.as_bytes());
                Ok(l.len())
            }
        }
        // The empty string stands for "not yet written": reading it panics.
        let mut reader = Reader::new(io::BufReader::new(Lines(vec!["t,x\n", "0,1\n", ""]))).unwrap();
        let mut row = Row::default();
        assert!(reader.read_row(&mut row).unwrap());
        assert_eq!(row, Row { line: 2, t: 0.0, values: vec![1.0] });
    }

    proptest! {
        /// Numbers are read correctly rounded: a double printed in the
        /// shortest form that round-trips, or with 17 significant digits, is
        /// read back as the same double.
        #[test]
        fn numbers_round_trip(x in any::<f64>().prop_filter("finite", |x| x.is_finite()), t in -1e9f64..1e9) {
            let text = format!("t,x\n{t},{x}\n{t:e},{x:.16e}\n");
            let (_, rows) = read(&text).unwrap();
            prop_assert_eq!(rows[0].t, t);
            prop_assert_eq!(rows[0].values[0], x);
            prop_assert_eq!(rows[1].t, t);
            prop_assert_eq!(rows[1].values[0], x);
        }

        /// Any text is read without a panic, and every error points into the
        /// input: its line exists, its column lies on that line or just after
        /// its end.
        #[test]
        fn errors_point_into_the_input(text in "[tx,0-9.eE+\\-naNIfru \"\n\r]{0,60}") {
            let check = |e: &CsvError| {
                let lines: Vec<&str> = text.split('\n').collect();
                let line = if text.is_empty() { "" } else { lines.get(e.line - 1).copied().unwrap_or("") };
                prop_assert!(e.line >= 1 && e.line <= lines.len().max(1), "{} in {:?}", e, text);
                prop_assert!(e.column >= 1 && e.column <= line.chars().count() + 1, "{} in {:?}", e, text);
                Ok(())
            };
            match Reader::new(text.as_bytes()) {
                Err(e) => check(&e)?,
                Ok(reader) => {
                    for r in reader {
                        if let Err(e) = r {
                            check(&e)?;
                        }
                    }
                }
            }
        }
    }
}
