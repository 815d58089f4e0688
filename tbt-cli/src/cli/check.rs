//! `tbt check SPEC.tbt [--json] [--max-states N] [--time-limit SECONDS]
//! [--deadlock] [--node-witnesses]`: a
//! spec alone, in the free environment (SEMANTICS.md 7, INTERCHANGE.md).
//!
//! The spec is parsed with [`parse_text`] (errors drawn with a caret, exit
//! status 2) and its tree checked by [`tbt_verify::check_named`] under the
//! spec's name. The free environment plays any trace: any strictly
//! increasing time stamps and, at every observation, any valuation of the
//! tree's propositions. A `.tbt` prop is an expression over signals, but the
//! check does not read its definition: each prop is a free Boolean, so a
//! witness may give two props values that no signal values would give at
//! once (`at_a` and `at_b` both true). What the check proves is a property
//! of the tree over its props; a witness is a trace of props (INTERCHANGE
//! JSON, the props by their declared names), not of signals.
//!
//! With `--json` the output is the one-line object of INTERCHANGE.md;
//! without it, [`tbt_verify::Report`]'s text: the answers, each witness as a
//! timeline of node decisions, and the dead nodes. The exit status is 0
//! whenever the check ran, whatever its answers: a limit that is hit makes
//! the open answers "unknown" with a `reason`, it is not an error. The
//! report prints "unknown" (with the reason) for whatever is not known: an
//! open answer, a node whose questions are open, and deadlock freedom unless
//! `--deadlock` asks for it. `--node-witnesses` adds, for every node
//! question answered "yes", a run on which the node does it (text only:
//! INTERCHANGE.md's node objects carry the three answers alone).
//!
//! A witness's timeline lists, at each observation (and in `finish()`),
//! what happened to the nodes in the order of the cascade: a node's start,
//! then the events of its children left to right, then its decision or halt.
//!
//! While the zone graph is explored, a counter of the states stored and
//! their rate shows on standard error ([`Progress`]: only on a terminal, and
//! only after half a second).

use std::io::{self, Write};
use std::path::PathBuf;
use std::process::ExitCode;
use std::sync::{Arc, Mutex};
use std::time::Duration;

use tbt_core::syntax::parse_text;
use tbt_verify::{Options, check_named};

use super::error::Error;
use super::progress::Progress;

/// The long help of `tbt check`.
pub const LONG_ABOUT: &str = "\
Check a `.tbt` spec alone: can the root succeed, can it fail (on a prefix of a trace, or only \
when the trace ends), and which nodes can never start, succeed or fail. A \"yes\" comes with a \
witness trace on which the monitor decides as claimed; a \"no\" is a proof (the whole zone \
graph of the tree's timed automata was explored).

The environment is free (SEMANTICS.md 7): any strictly increasing time stamps and, at every \
observation, any value of every prop. The props' definitions over signals are not used: each \
prop is a free Boolean, so a witness may set props that no signal values would set together. \
Witnesses are traces over the props, by their declared names.

A leaf outside the automata fragment (nested windows) is answered by a bounded search with the \
monitor: a witness found is a \"yes\", anything else \"unknown\" with the bound searched.

Exit status: 0 when the check ran (whatever the answers; a limit hit gives \"unknown\" with a \
reason), 2 for an error in the spec.";

/// Arguments of `tbt check`.
#[derive(clap::Args)]
pub struct Args {
    /// The spec: a `.tbt` file holding one `spec NAME { … }`.
    #[arg(value_name = "SPEC.tbt")]
    pub spec: PathBuf,
    /// Print the one-line JSON object of INTERCHANGE.md instead of the report.
    #[arg(long)]
    pub json: bool,
    /// Store at most N symbolic states (monitor steps, for a bounded search); past it the open
    /// answers are "unknown" with the reason.
    #[arg(long, value_name = "N", value_parser = clap::value_parser!(u64).range(1..))]
    pub max_states: Option<u64>,
    /// Explore the zone graph for at most SECONDS (a decimal number); past it the open answers
    /// are "unknown" with the reason.
    #[arg(long, value_name = "SECONDS", value_parser = parse_seconds)]
    pub time_limit: Option<Duration>,
    /// Also check deadlock freedom of the tree's automata with the free environment (a
    /// construction check: it explores the whole zone graph with an exact test on every state).
    /// Printed in the report; the JSON object does not carry it.
    #[arg(long)]
    pub deadlock: bool,
    /// Also print a witness for every node that can start, succeed or fail (each a run on which
    /// it does, replayed through the monitor). Printed in the report; the JSON object does not
    /// carry them.
    #[arg(long)]
    pub node_witnesses: bool,
}

/// A non-negative, finite number of seconds.
pub(crate) fn parse_seconds(text: &str) -> Result<Duration, String> {
    let seconds: f64 = text.trim().parse().map_err(|_| format!("`{text}` is not a number of seconds"))?;
    Duration::try_from_secs_f64(seconds).map_err(|_| format!("`{text}`: expected a finite number of seconds >= 0"))
}

/// Runs `tbt check`.
pub fn run(args: Args) -> ExitCode {
    Error::exit(check(&args))
}

/// The checker's options for `args`, with a progress hook that moves
/// `progress`.
fn options(args: &Args, progress: &Arc<Mutex<Option<Progress>>>) -> Options {
    let mut options = Options::default();
    if let Some(n) = args.max_states {
        let n = usize::try_from(n).unwrap_or(usize::MAX);
        options.max_states = n;
        options.search.max_steps = n as u64;
    }
    options.time_limit = args.time_limit;
    options.deadlock = args.deadlock;
    options.node_witnesses = args.node_witnesses;
    let progress = Arc::clone(progress);
    options.progress = Some(tbt_verify::ProgressHook::new(move |p: tbt_verify::Progress| {
        if let Ok(mut guard) = progress.lock()
            && let Some(bar) = guard.as_mut()
        {
            bar.set(p.states as u64);
        }
    }));
    options
}

fn check(args: &Args) -> Result<(), Error> {
    let text = Error::read(&args.spec)?;
    let spec = parse_text(&text).map_err(|d| Error::spec(&args.spec, &text, d))?;
    let progress = Arc::new(Mutex::new(Some(Progress::new("states explored", "states/s"))));
    let result = check_named(spec.name(), spec.tree(), &options(args, &progress));
    // Clear the counter before anything is printed.
    if let Some(bar) = progress.lock().ok().and_then(|mut guard| guard.take()) {
        bar.finish();
    }
    let report = result.map_err(|source| Error::Check { path: args.spec.clone(), source })?;
    let mut out = io::stdout().lock();
    if args.json {
        writeln!(out, "{}", report.to_json()).map_err(Error::output)?;
    } else {
        let props = spec.tree().props();
        writeln!(
            out,
            "free environment: any time stamps, and any value of {} at every observation",
            if props.is_empty() { "no prop".to_string() } else { props.join(", ") }
        )
        .map_err(Error::output)?;
        write!(out, "{report}").map_err(Error::output)?;
    }
    out.flush().map_err(Error::output)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn seconds_are_finite_and_not_negative() {
        assert_eq!(parse_seconds("1.5"), Ok(Duration::from_millis(1500)));
        assert_eq!(parse_seconds("0"), Ok(Duration::ZERO));
        assert!(parse_seconds("-1").is_err());
        assert!(parse_seconds("inf").is_err());
        assert!(parse_seconds("NaN").is_err());
        assert!(parse_seconds("soon").unwrap_err().contains("not a number"));
    }
}
