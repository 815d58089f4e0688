//! # tbt-uppaal: model-checker formats for the timed automata of TBTs
//!
//! tbt-core turns a Temporal Behavior Tree into a network of timed automata
//! ([`tbt_core::automata::Nta`]); this crate only prints such networks:
//!
//! * [`uppaal`]: UPPAAL XML (the `flat-1_6` document type) with declarations,
//!   templates, a readable layout, the system line and queries;
//! * [`tchecker`]: the same network in TChecker's `.tck` file format;
//! * [`dot`]: Graphviz pictures of a tree and of a network;
//! * [`summary`]: a compact text summary of a network (counts per template),
//!   for snapshot tests;
//! * [`names`]: how each printer maps the network's names to names its
//!   target reads (each target's reserved words are in its printer).
//!
//! Every printer writes straight into one growing buffer (the private `doc`
//! module: text, integers, names and ids appended in place; each location
//! and transition written through a cursor over the buffer's free room; the
//! private `text` module writes expressions and escapes XML), with no
//! `String` per expression, attribute or line: an export of a large spec is
//! tens of megabytes, and its time is then proportional to the bytes
//! written. The UPPAAL and TChecker printers either keep the whole document
//! ([`uppaal::to_xml`], [`tchecker::to_tck`]) or hand their buffer to an
//! `io::Write` a chunk of 64 KiB at a time ([`uppaal::write_xml`],
//! [`tchecker::write_tck`], what `tbt export` does): memory for one chunk,
//! whatever the size of the document.
//!
//! [`network`] builds the network that the command line exports: the tree's
//! automata and a free environment that may make any observation at any
//! time, so that a model checker can ask whether the spec can succeed or fail
//! at all ([`network_with`] chooses another [`Environment`]).
//!
//! ```
//! use tbt_core::{Formula, Node, Tree};
//! let reach = Formula::eventually(0.0, 30.0, Formula::prop("at_a")).unwrap();
//! let tree = Tree::new(Node::action(reach).label("reach_a")).unwrap();
//! let nta = tbt_uppaal::network(&tree, Some(1.0)).unwrap();
//! let xml = tbt_uppaal::uppaal::to_xml(&nta).unwrap();
//! assert!(xml.contains("<queries>"));
//! let tck = tbt_uppaal::tchecker::to_tck(&nta, "reach").unwrap();
//! assert!(tck.starts_with("# "));
//! ```
//!
//! ## Time
//!
//! Clock constants of a network are integers: ticks of [`Nta::time_unit`]. A
//! time bound `b` of the spec is `n` ticks of the unit `u` only if
//! `|b - n·u| <= 1e-9·max(|b|, u)` with `n = round(b / u)`; any other bound is
//! an error that names it ([`ExportError::Automata`] with
//! [`AutomataError::TimeUnit`]), never a rounded constant.

#![warn(missing_docs)]

mod doc;
pub mod dot;
mod layout;
pub mod names;
mod output;
pub mod summary;
pub mod tchecker;
mod text;
pub mod uppaal;

use tbt_core::Tree;
use tbt_core::automata::{self, AutomataError, Nta, ValidationError};

/// Why a network could not be exported.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum ExportError {
    /// The tree has no network (a leaf outside the supported fragment, a time
    /// bound that is not a multiple of the time unit, …).
    #[error(transparent)]
    Automata(#[from] AutomataError),
    /// The network is inconsistent (a dangling id, a name declared twice, …).
    #[error("the network is inconsistent: {0}")]
    Invalid(#[from] ValidationError),
    /// A template asked for that the network does not have.
    #[error("there is no template {}", .0.0)]
    NoTemplate(automata::TemplateId),
    /// A name that the target format cannot use as an identifier.
    #[error("{what} `{name}` is not a valid {format} identifier{reason}")]
    Name {
        /// What the name names ("clock", "location of T_mission", …).
        what: String,
        /// The name.
        name: String,
        /// The target format.
        format: &'static str,
        /// Why, when it is not the characters (", a reserved word").
        reason: &'static str,
    },
    /// A feature of the network that the target format cannot express.
    #[error("{format} cannot express this network: {message}")]
    Unsupported {
        /// The target format.
        format: &'static str,
        /// What cannot be expressed.
        message: String,
    },
    /// Writing the document failed.
    #[error("cannot write the {format} document: {message}")]
    Write {
        /// The target format.
        format: &'static str,
        /// The underlying error.
        message: String,
    },
}

/// The time units tried, in order, when none is given: the first with which
/// every time bound of the tree is an exact number of ticks.
pub const DEFAULT_TIME_UNITS: [f64; 4] = [1.0, 0.1, 0.01, 0.001];

/// The environment [`network_with`] adds to the tree's automata.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
#[non_exhaustive]
pub enum Environment {
    /// Any valuation of the propositions at any time, strictly after the
    /// previous observation, forever ([`automata::add_free_environment`]).
    #[default]
    Free,
    /// As [`Environment::Free`], and the trace may also end after any
    /// observation, which decides what is still running as the monitor's
    /// `finish()` does ([`automata::add_free_environment_with_finish`]).
    FreeWithFinish,
    /// No environment: the tree's automata alone (nothing happens until
    /// another template sends observations).
    None,
}

/// Builds the automata of `tree` with clock constants in ticks of
/// `time_unit` and adds a free environment (any valuation of the
/// propositions at any time, strictly after the previous observation):
/// [`network_with`] and [`Environment::Free`].
///
/// # Errors
/// As [`network_with`].
pub fn network(tree: &Tree, time_unit: Option<f64>) -> Result<Nta, ExportError> {
    network_with(tree, time_unit, Environment::Free)
}

/// Builds the automata of `tree` with clock constants in ticks of
/// `time_unit`, with the environment `env`.
///
/// Without a time unit, the first of [`DEFAULT_TIME_UNITS`] that makes every
/// bound an exact number of ticks is used, else the largest power of two that
/// does ([`automata::exact_time_unit`]); the unit chosen is
/// [`Nta::time_unit`] of the result.
///
/// # Errors
/// [`ExportError::Automata`] if the tree has no network with this unit: a
/// leaf outside the supported fragment, a bound that is not an integer
/// multiple of the unit (the error names the bound), a unit that is not a
/// positive finite number.
pub fn network_with(tree: &Tree, time_unit: Option<f64>, env: Environment) -> Result<Nta, ExportError> {
    let mut nta = match time_unit {
        Some(u) => automata::build(tree, u)?,
        None => build_default_unit(tree)?,
    };
    match env {
        Environment::Free => {
            automata::add_free_environment(&mut nta);
        }
        Environment::FreeWithFinish => {
            automata::add_free_environment_with_finish(&mut nta);
        }
        Environment::None => {}
    }
    Ok(nta)
}

fn build_default_unit(tree: &Tree) -> Result<Nta, ExportError> {
    for u in DEFAULT_TIME_UNITS {
        match automata::build(tree, u) {
            Ok(nta) => return Ok(nta),
            Err(AutomataError::TimeUnit { .. }) => {}
            Err(e) => return Err(e.into()),
        }
    }
    let u = automata::exact_time_unit(tree)?;
    Ok(automata::build(tree, u)?)
}

/// The index in the system line of the process that instantiates template
/// `t`: every template of a valid network is instantiated exactly once, by
/// the process of the same index ([`Nta::validate`]).
pub(crate) fn process_index(nta: &Nta, t: automata::TemplateId) -> Option<usize> {
    nta.system.get(t.index()).filter(|p| p.template == t).map(|_| t.index())
}

/// Checks the network's ids and names before printing.
pub(crate) fn check(nta: &Nta) -> Result<(), ExportError> {
    Ok(nta.validate()?)
}
