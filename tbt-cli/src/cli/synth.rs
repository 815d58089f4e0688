//! `tbt synth SPEC.tbt WORLD.json [--goal success|failure] [--json] [-o RUN.csv]
//! [--max-states N] [--time-limit SECONDS]`: the shortest run of a world on
//! which the spec's root decides the goal (paper Problem 1, SEMANTICS.md 7,
//! INTERCHANGE.md "Worlds and `tbt synth`").
//!
//! The spec is parsed with [`parse_text`] (errors drawn with a caret), the
//! world read by [`JsonWorld::parse`] (errors with line and column), and the
//! spec's props bound to the world's signals exactly as `tbt monitor` binds
//! them to a CSV header (`TextSpec::bind`): a state is evaluated as a CSV row
//! with the same values would be. [`tbt_verify::synthesize`] then searches
//! the product of the world with the tree's automata; see its docs for why a
//! "no" is a proof and why the end of a run (`finish()`) does not count.
//!
//! With `--json` the output is the one-line object of INTERCHANGE.md;
//! without it, the answer and the run as a timeline: each observation with
//! its time, state and signal values, and the node decisions there in the
//! order of the cascade. `-o RUN.csv` writes the run as a CSV trace
//! (`t,SIGNAL,…`, one row per observation) that `tbt monitor` reads; with a
//! "no" there is no run and the file is not written.
//!
//! Exit status: 0 when the search ran (whatever the answer), 2 for an error
//! in the spec or the world, or when a limit stops the search (no answer).
//! While the product is explored, a counter of the states stored shows on
//! standard error ([`Progress`], only on a terminal and after half a second).

use std::io::{self, Write};
use std::path::PathBuf;
use std::process::ExitCode;
use std::sync::{Arc, Mutex};
use std::time::Duration;

use tbt_core::syntax::parse_text;
use tbt_verify::{Goal, JsonWorld, SynthAnswer, SynthOptions, synthesize};

use super::check::parse_seconds;
use super::error::Error;
use super::progress::Progress;

/// The long help of `tbt synth`.
pub const LONG_ABOUT: &str = "\
Synthesize the shortest run of a world (a labelled transition system in JSON: states with \
signal values, transitions with durations) whose timed word makes the spec's root decide the \
goal: `success` (default) or `failure` (falsification). Shortest means least total duration, \
then fewest steps. The spec's props are evaluated on each state's signals as on a CSV row.

The root must decide on the observations of the run (the end of the run does not decide \
anything: a robot that stops is still in its last state). A \"no\" is a proof: the product of \
the world with the tree's timed automata was explored completely, with exact time.

Exit status: 0 when the search ran (yes or no), 2 for an error in the spec or the world, or when \
a limit stopped the search before an answer.";

/// Arguments of `tbt synth`.
#[derive(clap::Args)]
pub struct Args {
    /// The spec: a `.tbt` file holding one `spec NAME { … }`.
    #[arg(value_name = "SPEC.tbt")]
    pub spec: PathBuf,
    /// The world: the JSON of INTERCHANGE.md (signals, initial state, states, transitions).
    #[arg(value_name = "WORLD.json")]
    pub world: PathBuf,
    /// What the root must decide.
    #[arg(long, value_enum, default_value_t = GoalArg::Success)]
    pub goal: GoalArg,
    /// Print the one-line JSON object of INTERCHANGE.md instead of the timeline.
    #[arg(long)]
    pub json: bool,
    /// Write the run as a CSV trace (`t` and the world's signals) to RUN.csv.
    #[arg(short = 'o', long = "output", value_name = "RUN.csv")]
    pub output: Option<PathBuf>,
    /// Store at most N product states; past it the search stops without an answer.
    #[arg(long, value_name = "N", value_parser = clap::value_parser!(u64).range(1..))]
    pub max_states: Option<u64>,
    /// Search for at most SECONDS (a decimal number); past it the search stops without an answer.
    #[arg(long, value_name = "SECONDS", value_parser = parse_seconds)]
    pub time_limit: Option<Duration>,
}

/// The goals of `tbt synth`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
pub enum GoalArg {
    /// The root succeeds.
    Success,
    /// The root fails.
    Failure,
}

/// Runs `tbt synth`.
pub fn run(args: Args) -> ExitCode {
    Error::exit(synth(&args))
}

fn options(args: &Args, progress: &Arc<Mutex<Option<Progress>>>) -> SynthOptions {
    let progress = Arc::clone(progress);
    SynthOptions {
        goal: match args.goal {
            GoalArg::Success => Goal::Success,
            GoalArg::Failure => Goal::Failure,
        },
        max_states: args.max_states.map(|n| usize::try_from(n).unwrap_or(usize::MAX)),
        time_limit: args.time_limit,
        progress: Some(tbt_verify::ProgressHook::new(move |p: tbt_verify::Progress| {
            if let Ok(mut guard) = progress.lock()
                && let Some(bar) = guard.as_mut()
            {
                bar.set(p.states as u64);
            }
        })),
    }
}

/// A state as text: its index and its signal values.
fn state_text(world: &JsonWorld, state: usize) -> String {
    format!("state {state} ({})", world.describe(state))
}

fn synth(args: &Args) -> Result<(), Error> {
    let text = Error::read(&args.spec)?;
    let spec = parse_text(&text).map_err(|d| Error::spec(&args.spec, &text, d))?;
    let world_text = Error::read(&args.world)?;
    let world = JsonWorld::parse(&world_text).map_err(|source| Error::World { path: args.world.clone(), source })?;
    let rows = spec.bind(world.signals()).map_err(|d| Error::spec(&args.spec, &text, d))?;
    let tree = spec.tree();
    let props = world
        .props(&rows, tree.props())
        .map_err(|e| Error::Check { path: args.spec.clone(), source: tbt_verify::Error::Props(e) })?;
    let progress = Arc::new(Mutex::new(Some(Progress::new("product states", "states/s"))));
    let result = synthesize(tree, &props, &world, &options(args, &progress));
    if let Some(bar) = progress.lock().ok().and_then(|mut guard| guard.take()) {
        bar.finish();
    }
    let found = result.map_err(|source| Error::Check { path: args.spec.clone(), source })?;
    if let Some(path) = &args.output {
        match &found.run {
            Some(run) => std::fs::write(path, world.csv(&run.steps))
                .map_err(|source| Error::Write { what: path.display().to_string(), source })?,
            None => {
                let _ = writeln!(io::stderr(), "no run reaches the goal: {} is not written", path.display());
            }
        }
    }
    let mut out = io::stdout().lock();
    if args.json {
        writeln!(out, "{}", found.to_json()).map_err(Error::output)?;
    } else {
        writeln!(out, "spec {} in the world {}", spec.name(), args.world.display()).map_err(Error::output)?;
        write!(out, "{}", found.text(tree, |s| state_text(&world, *s))).map_err(Error::output)?;
        if found.answer == SynthAnswer::Yes
            && let Some(path) = &args.output
        {
            writeln!(out, "run written to {}", path.display()).map_err(Error::output)?;
        }
    }
    out.flush().map_err(Error::output)
}
