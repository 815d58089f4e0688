//! `tbt replay`: JSON-lines cases (tree + trace) in, JSON-lines results out
//! (INTERCHANGE.md).
//!
//! Each input line gives exactly one output line, in input order, flushed at
//! once. A line that cannot be replayed gives an error line and the run goes
//! on; the exit status is 0 once every line was read.

use std::io::{self, BufRead, Write};
use std::process::ExitCode;

use serde_json::Value;
use tbt_core::interchange::{ReplayOutcome, ReplayRecord};
use tbt_core::replay;

/// Arguments of `tbt replay`.
#[derive(clap::Args)]
pub struct Args {
    /// The engine that runs the cases.
    #[arg(long, value_enum, default_value_t = Engine::Monitor)]
    engine: Engine,
}

/// The engines `tbt replay` can run.
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
enum Engine {
    /// The online tree monitor.
    Monitor,
    /// The timed-automata network simulation.
    Automata,
}

/// Runs `tbt replay`: reads cases from standard input, writes results to
/// standard output.
pub fn run(args: Args) -> ExitCode {
    let engine = match args.engine {
        Engine::Monitor => replay::Engine::Monitor,
        Engine::Automata => replay::Engine::Automata,
    };
    let stdin = io::stdin();
    let stdout = io::stdout();
    match replay_lines(stdin.lock(), stdout.lock(), engine) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("tbt replay: {e}");
            ExitCode::FAILURE
        }
    }
}

/// An I/O failure that stops the run.
#[derive(Debug, thiserror::Error)]
enum RunError {
    #[error("cannot read the input: {0}")]
    Read(io::Error),
    #[error("cannot write the output: {0}")]
    Write(io::Error),
}

/// Replays every line of `input`, writing one line per input line to `output`.
fn replay_lines(mut input: impl BufRead, mut output: impl Write, engine: replay::Engine) -> Result<(), RunError> {
    let mut buf = Vec::new();
    let mut line_no = 0usize;
    loop {
        buf.clear();
        match input.read_until(b'\n', &mut buf) {
            Ok(0) => return Ok(()),
            Ok(_) => {}
            Err(e) if e.kind() == io::ErrorKind::Interrupted => continue,
            Err(e) => return Err(RunError::Read(e)),
        }
        line_no += 1;
        let record = replay_line(line_no, &buf, engine);
        // Serializing a record cannot fail: every map key is a string and no
        // number is NaN.
        let text = serde_json::to_string(&record)
            .unwrap_or_else(|e| format!("{{\"id\":null,\"error\":{}}}", Value::String(format!("line {line_no}: {e}"))));
        writeln!(output, "{text}").and_then(|()| output.flush()).map_err(RunError::Write)?;
    }
}

/// Replays one raw input line.
fn replay_line(line_no: usize, raw: &[u8], engine: replay::Engine) -> ReplayRecord {
    let invalid = |msg: String| ReplayRecord { id: Value::Null, outcome: ReplayOutcome::Invalid(msg) };
    let text = match std::str::from_utf8(raw) {
        Ok(text) => text,
        Err(e) => {
            let column = String::from_utf8_lossy(&raw[..e.valid_up_to()]).chars().count() + 1;
            return invalid(format!("line {line_no}: not valid UTF-8 (column {column})"));
        }
    };
    let text = text.strip_suffix('\n').unwrap_or(text);
    let text = text.strip_suffix('\r').unwrap_or(text);
    let text = if line_no == 1 { text.strip_prefix('\u{feff}').unwrap_or(text) } else { text };
    let value: Value = match serde_json::from_str(text) {
        Ok(v) => v,
        Err(e) => return invalid(format!("line {line_no}: {}", json_message(&e))),
    };
    let record = replay::record(engine, &value);
    if value.get("id").is_none() {
        // Without an id the line number is the only way to find the case.
        if let ReplayOutcome::Invalid(msg) = &record.outcome {
            return invalid(format!("line {line_no}: {msg}"));
        }
    }
    record
}

/// A `serde_json` error without its "at line 1" (the text is one line).
fn json_message(e: &serde_json::Error) -> String {
    let full = e.to_string();
    let suffix = format!(" at line {} column {}", e.line(), e.column());
    match full.strip_suffix(&suffix) {
        Some(msg) => format!("not JSON: {msg} (column {})", e.column()),
        None => format!("not JSON: {full}"),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn run_on(input: &str) -> Vec<Value> {
        let mut out = Vec::new();
        replay_lines(input.as_bytes(), &mut out, replay::Engine::Monitor).unwrap();
        String::from_utf8(out).unwrap().lines().map(|l| serde_json::from_str(l).unwrap()).collect()
    }

    #[test]
    fn one_output_line_per_input_line() {
        let out = run_on("\n{}\r\n[1]\nnot json\n\u{ff}\n");
        assert_eq!(out.len(), 5);
        for (i, v) in out.iter().enumerate() {
            assert_eq!(v["id"], Value::Null);
            let msg = v["error"].as_str().unwrap();
            assert!(msg.starts_with(&format!("line {}: ", i + 1)), "{msg}");
        }
        assert!(out[1]["error"].as_str().unwrap().contains("missing key `id`"));
    }

    #[test]
    fn invalid_utf8_does_not_stop_the_run() {
        let mut input = b"\xff\xfe\n".to_vec();
        input.extend_from_slice(br#"{"id": 1, "tree": {"cond": true}, "trace": [{"t": 0, "props": {}}]}"#);
        let mut out = Vec::new();
        replay_lines(&input[..], &mut out, replay::Engine::Monitor).unwrap();
        let text = String::from_utf8(out).unwrap();
        let lines: Vec<Value> = text.lines().map(|l| serde_json::from_str(l).unwrap()).collect();
        assert_eq!(lines[0]["error"], "line 1: not valid UTF-8 (column 1)");
        let mut out = Vec::new();
        // Columns count characters: `é` is two bytes, one column.
        replay_lines(&b"{\"id\": \"\xc3\xa9\xff\n"[..], &mut out, replay::Engine::Monitor).unwrap();
        let line: Value = serde_json::from_slice(&out).unwrap();
        assert_eq!(line["error"], "line 1: not valid UTF-8 (column 10)");
        assert_eq!(lines[1]["verdicts"], serde_json::json!(["S"]));
    }
}
