//! TChecker's `.tck` file format.
//!
//! TChecker's language is narrower than UPPAAL's; the network is encoded
//! within it as follows.
//!
//! * **Declarations.** `system:NAME` first; then the events; every clock as
//!   `clock:1:x`; every bounded integer as `int:1:lo:hi:init:m`; every Boolean
//!   as an integer `int:1:0:1:init:b` (`b` reads `b==1`, `!b` reads `b==0`,
//!   `b = true` is `b=1`). All declarations are global, as in the network.
//! * **Processes.** Every process of the system line is a `process:P` with
//!   its template's locations (`location:P:l{…}`) and edges
//!   (`edge:P:src:dst:event{provided: … : do: …}`); TChecker has no templates,
//!   and every template of a network is instantiated exactly once anyway.
//! * **Locations.** The initial location has `initial:`, a committed one
//!   `committed:`, an urgent one `urgent:` (TChecker's committed and urgent
//!   locations mean what UPPAAL's mean: no time passes, and a committed
//!   location must take part in the next transition); an invariant is
//!   `invariant:x<=30`. The root's success and failure locations are labelled
//!   `labels:success` and `labels:failure`, so `tck-reach -l success` asks
//!   whether the spec can succeed.
//! * **Channels.** An edge without synchronisation has the event `tau`
//!   (asynchronous). Each channel `c` that is used gets the events `c_send`
//!   (on `c!` edges) and `c_recv` (on `c?` edges), and `sync` declarations
//!   make them synchronous:
//!   * a **binary** channel: `sync:S@c_send:R@c_recv` for every sending
//!     process `S` and every other receiving process `R` (a handshake of
//!     exactly two processes);
//!   * a **broadcast** channel: `sync:S@c_send:R1@c_recv?:R2@c_recv?…` for
//!     every sending process `S`, listing every other process that has `c?`
//!     edges as a *weak* constraint: each receiver takes part exactly when it
//!     has a `c?` edge in its current location, as in UPPAAL. TChecker refuses
//!     guards on weakly synchronised edges, so a guarded `c?` edge of a
//!     broadcast channel is an error ([`ExportError::Unsupported`]). A
//!     sender with no possible receiver keeps `c_send` asynchronous (a
//!     broadcast nobody hears still happens).
//!
//!   An edge that can never synchronise (a `c?` edge of a channel nobody else
//!   sends on, a binary `c!` edge nobody else receives) can never be taken in
//!   UPPAAL either; it is written as a comment, since an event that appears in
//!   no `sync` declaration would make it asynchronous.
//! * **Order of updates.** UPPAAL applies the sender's updates first, then the
//!   receivers' in process order; TChecker applies the updates of the edges of
//!   a synchronisation in process order. The two agree unless a receiver
//!   listed before its sender writes a variable the sender writes too, which
//!   is an error ([`ExportError::Unsupported`]); networks built from trees
//!   never do that.
//!
//! Names that TChecker reserves ([`is_reserved`]), or that would clash, get
//! the first free suffix `_2`, `_3`, … everywhere they occur; every other
//! name is the network's.

use std::collections::BTreeSet;
use std::fmt::Write as _;
use std::io;

use tbt_core::automata::{AssignOp, ChannelKind, Edge, Location, LocationKind, Nta, SyncDir, Update, VarId, VarKind};

use crate::ExportError;
use crate::doc::{Doc, Name, Text};
use crate::names::{Names, Rules};
use crate::output::{self, Spill};
use crate::text::{self, Syntax};

const FORMAT: &str = "TChecker";

/// Words TChecker reserves: the keywords of its declarations (`clock`,
/// `edge`, `event`, `int`, `location`, `process`, `sync`, `system`), of its
/// statements (`do`, `else`, `end`, `if`, `local`, `nop`, `then`, `while`),
/// and the attribute keys of locations and edges (`committed`, `initial`,
/// `invariant`, `labels`, `provided`, `urgent`). Sorted.
const RESERVED: &[&str] = &[
    "clock",
    "committed",
    "do",
    "edge",
    "else",
    "end",
    "event",
    "if",
    "initial",
    "int",
    "invariant",
    "labels",
    "local",
    "location",
    "nop",
    "process",
    "provided",
    "sync",
    "system",
    "then",
    "urgent",
    "while",
];

/// `true` for a word TChecker reserves (its keywords and attribute keys): a name of the network
/// that is one gets a suffix in the `.tck` file.
pub fn is_reserved(word: &str) -> bool {
    RESERVED.binary_search(&word).is_ok()
}

/// `name` (a spec or file name, any text) as a name for the `system:` line:
/// made an identifier ([`crate::names::identifier`]), with the suffix `_2`
/// if it is a reserved word.
///
/// ```
/// use tbt_uppaal::tchecker::system_name;
/// assert_eq!(system_name("my spec-1"), "my_spec_1");
/// assert_eq!(system_name("system"), "system_2");
/// ```
pub fn system_name(name: &str) -> String {
    crate::names::unreserved(name, RESERVED)
}

/// The label of the root's success location.
pub const SUCCESS_LABEL: &str = "success";
/// The label of the root's failure location.
pub const FAILURE_LABEL: &str = "failure";

fn rules() -> Rules {
    Rules { reserved: RESERVED, locations_see_globals: false }
}

/// Who sends and who receives on a channel, by process index.
struct Partners {
    senders: BTreeSet<usize>,
    receivers: BTreeSet<usize>,
}

/// Can an edge of process `p` with this synchronisation ever be taken?
fn can_fire(kind: ChannelKind, dir: SyncDir, p: usize, parts: &Partners) -> bool {
    let other = |set: &BTreeSet<usize>| set.iter().any(|&q| q != p);
    match (kind, dir) {
        (ChannelKind::Broadcast, SyncDir::Send) => true,
        (ChannelKind::Binary, SyncDir::Send) => other(&parts.receivers),
        (_, SyncDir::Receive) => other(&parts.senders),
    }
}

/// The network in TChecker's file format, as `system:name`.
///
/// # Errors
/// [`ExportError::Invalid`] if the network is inconsistent,
/// [`ExportError::Name`] if `name` is not an identifier,
/// [`ExportError::Unsupported`] for a guarded receiving edge of a broadcast
/// channel or updates whose order TChecker would change (see the module
/// documentation).
pub fn to_tck(nta: &Nta, name: &str) -> Result<String, ExportError> {
    let mut out = Doc::default();
    print(nta, name, &mut out, &mut Spill::none(FORMAT), estimated_size(nta))?;
    Ok(out.into_string())
}

/// Writes the document of [`to_tck`] to `sink`, a chunk of 64 KiB at a time
/// (nothing is written if the network cannot be exported), so that
/// exporting a spec of any size needs memory for the network and one chunk
/// only.
///
/// ```
/// use tbt_core::{Formula, Node, Tree};
/// let reach = Formula::eventually(0.0, 30.0, Formula::prop("at_a")).unwrap();
/// let tree = Tree::new(Node::action(reach).label("reach_a")).unwrap();
/// let nta = tbt_uppaal::network(&tree, Some(1.0)).unwrap();
/// let mut file = Vec::new();
/// tbt_uppaal::tchecker::write_tck(&nta, "reach", &mut file).unwrap();
/// assert_eq!(file, tbt_uppaal::tchecker::to_tck(&nta, "reach").unwrap().into_bytes());
/// ```
///
/// # Errors
/// As [`to_tck`], and [`ExportError::Write`] if `sink` fails.
pub fn write_tck(nta: &Nta, name: &str, mut sink: impl io::Write) -> Result<(), ExportError> {
    let mut out = Doc::default();
    let mut spill = Spill::to(&mut sink, FORMAT);
    print(nta, name, &mut out, &mut spill, output::STREAM_CAPACITY)?;
    spill.finish(&mut out)
}

/// Checks the network and prints its document into `out` (reserved with
/// `capacity` once the checks pass), handing it to `spill` as it grows.
fn print(nta: &Nta, name: &str, out: &mut Doc, spill: &mut Spill, capacity: usize) -> Result<(), ExportError> {
    crate::check(nta)?;
    if crate::names::identifier(name) != name || is_reserved(name) {
        return Err(ExportError::Name {
            what: "system".into(),
            name: name.into(),
            format: FORMAT,
            reason: if is_reserved(name) { ", it is a reserved word" } else { "" },
        });
    }
    let mut names = Names::new(nta, &rules());
    // Process index of each template.
    let mut process_of = vec![0usize; nta.templates.len()];
    for (i, p) in nta.system.iter().enumerate() {
        process_of[p.template.index()] = i;
    }
    let mut parts: Vec<Partners> =
        nta.channels.iter().map(|_| Partners { senders: BTreeSet::new(), receivers: BTreeSet::new() }).collect();
    for (template_index, t) in nta.templates.iter().enumerate() {
        for e in &t.edges {
            if let Some(s) = e.sync {
                let p = &mut parts[s.channel.index()];
                match s.dir {
                    SyncDir::Send => p.senders.insert(process_of[template_index]),
                    SyncDir::Receive => p.receivers.insert(process_of[template_index]),
                };
            }
        }
    }
    check_broadcast_guards(nta, &names)?;
    check_update_order(nta, &names, &process_of, &parts)?;

    let tau = names.add_global("tau");
    let mut send_event = vec![None; nta.channels.len()];
    let mut recv_event = vec![None; nta.channels.len()];
    for (channel_index, p) in parts.iter().enumerate() {
        let base = names.channels[channel_index].clone();
        if !p.senders.is_empty() {
            send_event[channel_index] = Some(names.add_global(&format!("{base}_send")));
        }
        if !p.receivers.is_empty() {
            recv_event[channel_index] = Some(names.add_global(&format!("{base}_recv")));
        }
    }

    out.reserve(capacity);
    let _ = writeln!(out, "# A network of timed automata built from a Temporal Behavior Tree.");
    let _ = writeln!(out, "# Clock constants are ticks: one tick is {} time unit(s) of the spec.", nta.time_unit);
    let _ = writeln!(out, "# The root's verdict: `tck-reach -a reach -l {SUCCESS_LABEL}` (or `-l {FAILURE_LABEL}`).");
    out.push_str("system:");
    out.push_str(name);
    out.push_str("\n\nevent:");
    out.push_str(&tau);
    out.push('\n');
    for channel_index in 0..nta.channels.len() {
        for ev in [&send_event[channel_index], &recv_event[channel_index]].into_iter().flatten() {
            out.push_str("event:");
            out.push_str(ev);
            out.push('\n');
        }
    }
    out.push('\n');
    for c in &names.clocks {
        out.push_str("clock:1:");
        out.push_str(c);
        out.push('\n');
    }
    for (i, v) in nta.vars.iter().enumerate() {
        let (lo, hi, init) = match v.kind {
            VarKind::Int { min, max, init } => (min, max, init),
            VarKind::Bool { init } => (0, 1, i64::from(init)),
        };
        out.push_str("int:1:");
        for bound in [lo, hi, init] {
            out.int(bound);
            out.push(':');
        }
        out.push_str(&names.vars[i]);
        out.push('\n');
    }
    let root = nta.interface.root.index();
    for (process_index, p) in nta.system.iter().enumerate() {
        let template_index = p.template.index();
        let t = &nta.templates[template_index];
        let process_name = &names.processes[process_index];
        let location_names = &names.locations[template_index];
        out.push_str("\nprocess:");
        out.push_str(process_name);
        out.push('\n');
        for (location_index, loc) in t.locations.iter().enumerate() {
            let marks = Marks {
                initial: location_index == t.initial.index(),
                success: template_index == root && location_index == nta.interface.success.index(),
                failure: template_index == root && location_index == nta.interface.failure.index(),
            };
            let name = &location_names[location_index];
            out.write_with(ROOM, |out| write_location(out, process_name, name, loc, marks, &names));
            spill.check(out)?;
        }
        for e in &t.edges {
            let (event, fires) = match e.sync {
                None => (tau.as_str(), true),
                Some(s) => {
                    let c = nta.channel(s.channel);
                    let ev = match s.dir {
                        SyncDir::Send => send_event[s.channel.index()].as_deref(),
                        SyncDir::Receive => recv_event[s.channel.index()].as_deref(),
                    };
                    (ev.unwrap_or(""), can_fire(c.kind, s.dir, process_index, &parts[s.channel.index()]))
                }
            };
            let ends = (&location_names[e.source.index()], &location_names[e.target.index()]);
            out.write_with(ROOM, |out| write_edge(out, process_name, ends, event, fires, e, &names));
            spill.check(out)?;
        }
    }
    let mut first_sync = true;
    for (channel_index, c) in nta.channels.iter().enumerate() {
        let p = &parts[channel_index];
        let (Some(send), Some(receive)) = (&send_event[channel_index], &recv_event[channel_index]) else { continue };
        for &s in &p.senders {
            let mut others = p.receivers.iter().copied().filter(|&r| r != s).peekable();
            if others.peek().is_none() {
                continue;
            }
            let mut sync = |out: &mut Doc| {
                if std::mem::take(&mut first_sync) {
                    out.push('\n');
                }
                out.push_str("sync:");
                out.push_str(&names.processes[s]);
                out.push('@');
                out.push_str(send);
            };
            match c.kind {
                ChannelKind::Binary => {
                    for r in others {
                        sync(out);
                        let _ = writeln!(out, ":{}@{receive}", names.processes[r]);
                    }
                }
                ChannelKind::Broadcast => {
                    sync(out);
                    for r in others {
                        let _ = write!(out, ":{}@{receive}?", names.processes[r]);
                    }
                    out.push('\n');
                }
            }
        }
    }
    Ok(())
}

/// A guess of the document's size, so that its buffer grows rarely: some
/// 60 bytes per edge and location (names, guards and updates).
fn estimated_size(nta: &Nta) -> usize {
    let (locations, edges) = nta.size();
    1024 + 64 * (locations + edges) + 24 * (nta.clocks.len() + nta.vars.len())
}

/// The room a location or an edge is written into at first: more than
/// nearly every one needs ([`Doc::write_with`]).
const ROOM: usize = 512;

/// What a location is besides its kind and invariant.
#[derive(Clone, Copy)]
struct Marks {
    /// The template's initial location.
    initial: bool,
    /// The root's success location.
    success: bool,
    /// The root's failure location.
    failure: bool,
}

/// The line of a location of `process`.
#[inline]
fn write_location(
    out: &mut impl Text,
    process: &Name<'_>,
    name: &Name<'_>,
    loc: &Location,
    marks: Marks,
    names: &Names,
) {
    out.push_str("location:");
    out.name(process);
    out.push(':');
    out.name(name);
    out.push('{');
    let mut attributes = Attributes::new(out);
    if marks.initial {
        attributes.next().push_str("initial:");
    }
    match loc.kind {
        LocationKind::Normal => {}
        LocationKind::Urgent => attributes.next().push_str("urgent:"),
        LocationKind::Committed => attributes.next().push_str("committed:"),
    }
    if !loc.invariant.is_empty() {
        let out = attributes.next();
        out.push_str("invariant:");
        text::clock_constraints(out, &loc.invariant, names, Syntax::Tchecker);
    }
    if marks.success {
        let out = attributes.next();
        out.push_str("labels:");
        out.push_str(SUCCESS_LABEL);
    }
    if marks.failure {
        let out = attributes.next();
        out.push_str("labels:");
        out.push_str(FAILURE_LABEL);
    }
    out.push_str("}\n");
}

/// The line of an edge of `process` between the locations named `ends`,
/// on `event`; commented out if it can never fire.
#[inline]
fn write_edge(
    out: &mut impl Text,
    process: &Name<'_>,
    ends: (&Name<'_>, &Name<'_>),
    event: &str,
    fires: bool,
    e: &Edge,
    names: &Names,
) {
    if !fires {
        out.push_str("# never taken (no process to synchronise with): ");
    }
    out.push_str("edge:");
    out.name(process);
    out.push(':');
    out.name(ends.0);
    out.push(':');
    out.name(ends.1);
    out.push(':');
    out.push_str(event);
    out.push('{');
    let mut attributes = Attributes::new(out);
    if !e.guard.is_true() {
        let out = attributes.next();
        out.push_str("provided:");
        text::guard(out, e.guard.constraints(), names, Syntax::Tchecker);
    }
    if !e.updates.is_empty() {
        let out = attributes.next();
        out.push_str("do:");
        text::updates(out, &e.updates, names, Syntax::Tchecker);
    }
    out.push_str("}\n");
}

/// The attributes of a location or edge, `a : b : c`, written in place.
struct Attributes<'o, T> {
    out: &'o mut T,
    first: bool,
}

impl<'o, T: Text> Attributes<'o, T> {
    fn new(out: &'o mut T) -> Attributes<'o, T> {
        Attributes { out, first: true }
    }

    /// The buffer, after the separator if this is not the first attribute.
    fn next(&mut self) -> &mut T {
        if !std::mem::take(&mut self.first) {
            self.out.push_str(" : ");
        }
        self.out
    }
}

fn edge_name(names: &Names, template_index: usize, e: &Edge) -> String {
    format!(
        "the edge {} -> {} of `{}`",
        names.locations[template_index][e.source.index()],
        names.locations[template_index][e.target.index()],
        names.templates[template_index]
    )
}

fn check_broadcast_guards(nta: &Nta, names: &Names) -> Result<(), ExportError> {
    for (template_index, t) in nta.templates.iter().enumerate() {
        for e in &t.edges {
            if let Some(s) = e.sync
                && s.dir == SyncDir::Receive
                && nta.channel(s.channel).kind == ChannelKind::Broadcast
                && !e.guard.is_true()
            {
                return Err(ExportError::Unsupported {
                    format: FORMAT,
                    message: format!(
                        "{} receives on the broadcast channel `{}` under a guard (weakly synchronised edges take no guard)",
                        edge_name(names, template_index, e),
                        names.channels[s.channel.index()]
                    ),
                });
            }
        }
    }
    Ok(())
}

/// The variables an edge writes, and whether every write is `+=` / `-=`.
fn writes(e: &Edge) -> Vec<(VarId, bool)> {
    e.updates
        .iter()
        .filter_map(|u| match *u {
            Update::ResetClock(_) => None,
            Update::Int { var, op, .. } => Some((var, op != AssignOp::Set)),
            Update::Bool { var, .. } => Some((var, false)),
        })
        .collect()
}

/// Do two edges write a variable in a way whose result depends on the order?
fn conflict(a: &Edge, b: &Edge) -> Option<VarId> {
    let (writes_a, writes_b) = (writes(a), writes(b));
    writes_a.iter().find_map(|&(v, commutes_a)| {
        writes_b.iter().find(|&&(w, commutes_b)| w == v && !(commutes_a && commutes_b)).map(|_| v)
    })
}

/// The synchronising edges of every channel: `(template, edge)` per
/// channel, senders and receivers apart, in template and edge order.
struct EdgesOn<'n> {
    senders: Vec<Vec<(usize, &'n Edge)>>,
    receivers: Vec<Vec<(usize, &'n Edge)>>,
}

impl<'n> EdgesOn<'n> {
    fn new(nta: &'n Nta) -> EdgesOn<'n> {
        let mut on = EdgesOn { senders: vec![vec![]; nta.channels.len()], receivers: vec![vec![]; nta.channels.len()] };
        for (template, t) in nta.templates.iter().enumerate() {
            for edge in &t.edges {
                if let Some(s) = edge.sync {
                    let list = match s.dir {
                        SyncDir::Send => &mut on.senders,
                        SyncDir::Receive => &mut on.receivers,
                    };
                    list[s.channel.index()].push((template, edge));
                }
            }
        }
        on
    }
}

/// Refuses a synchronisation whose updates TChecker would apply in another
/// order than UPPAAL (a receiver listed before its sender writing a variable
/// the sender writes too). Only edges that write variables are paired.
fn check_update_order(nta: &Nta, names: &Names, process_of: &[usize], parts: &[Partners]) -> Result<(), ExportError> {
    fn writing<'n>(list: &[(usize, &'n Edge)]) -> Vec<(usize, &'n Edge)> {
        list.iter().copied().filter(|(_, e)| !writes(e).is_empty()).collect()
    }
    let edges = EdgesOn::new(nta);
    for (channel, p) in parts.iter().enumerate() {
        if p.senders.is_empty() || p.receivers.is_empty() {
            continue;
        }
        let receivers = writing(&edges.receivers[channel]);
        if receivers.is_empty() {
            continue;
        }
        for (sender_template, sender_edge) in writing(&edges.senders[channel]) {
            for &(receiver_template, receiver_edge) in &receivers {
                if process_of[receiver_template] < process_of[sender_template]
                    && let Some(v) = conflict(sender_edge, receiver_edge)
                {
                    return Err(ExportError::Unsupported {
                        format: FORMAT,
                        message: format!(
                            "{} and {} both write `{}` in one synchronisation, and TChecker would apply them in another order than UPPAAL",
                            edge_name(names, sender_template, sender_edge),
                            edge_name(names, receiver_template, receiver_edge),
                            names.vars[v.index()]
                        ),
                    });
                }
            }
        }
    }
    Ok(())
}
