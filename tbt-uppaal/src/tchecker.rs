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

use tbt_core::automata::{
    AssignOp, ChannelKind, ClockConstraint, Constraint, Edge, IntTerm, LocationKind, Nta, SyncDir, Update, VarId,
    VarKind,
};

use crate::ExportError;
use crate::names::{Names, Rules};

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
    crate::names::unreserved(name, is_reserved)
}

/// The label of the root's success location.
pub const SUCCESS_LABEL: &str = "success";
/// The label of the root's failure location.
pub const FAILURE_LABEL: &str = "failure";

fn rules() -> Rules {
    Rules { reserved: is_reserved, continues: |c| c.is_ascii_alphanumeric() || c == '_', locations_see_globals: false }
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

    let mut out = String::new();
    let _ = writeln!(out, "# A network of timed automata built from a Temporal Behavior Tree.");
    let _ = writeln!(out, "# Clock constants are ticks: one tick is {} time unit(s) of the spec.", nta.time_unit);
    let _ = writeln!(out, "# The root's verdict: `tck-reach -a reach -l {SUCCESS_LABEL}` (or `-l {FAILURE_LABEL}`).");
    let _ = writeln!(out, "system:{name}");
    let _ = writeln!(out);
    let _ = writeln!(out, "event:{tau}");
    for channel_index in 0..nta.channels.len() {
        for ev in [&send_event[channel_index], &recv_event[channel_index]].into_iter().flatten() {
            let _ = writeln!(out, "event:{ev}");
        }
    }
    let _ = writeln!(out);
    for c in &names.clocks {
        let _ = writeln!(out, "clock:1:{c}");
    }
    for (i, v) in nta.vars.iter().enumerate() {
        let (lo, hi, init) = match v.kind {
            VarKind::Int { min, max, init } => (min, max, init),
            VarKind::Bool { init } => (0, 1, i64::from(init)),
        };
        let _ = writeln!(out, "int:1:{lo}:{hi}:{init}:{}", names.vars[i]);
    }
    let root = nta.interface.root.index();
    for (process_index, p) in nta.system.iter().enumerate() {
        let template_index = p.template.index();
        let t = &nta.templates[template_index];
        let process_name = &names.processes[process_index];
        let _ = writeln!(out);
        let _ = writeln!(out, "process:{process_name}");
        for (location_index, loc) in t.locations.iter().enumerate() {
            let mut attrs: Vec<String> = Vec::new();
            if location_index == t.initial.index() {
                attrs.push("initial:".into());
            }
            match loc.kind {
                LocationKind::Normal => {}
                LocationKind::Urgent => attrs.push("urgent:".into()),
                LocationKind::Committed => attrs.push("committed:".into()),
            }
            if !loc.invariant.is_empty() {
                let invariant: Vec<String> = loc.invariant.iter().map(|c| clock_constraint(c, &names)).collect();
                attrs.push(format!("invariant:{}", invariant.join("&&")));
            }
            if template_index == root && location_index == nta.interface.success.index() {
                attrs.push(format!("labels:{SUCCESS_LABEL}"));
            }
            if template_index == root && location_index == nta.interface.failure.index() {
                attrs.push(format!("labels:{FAILURE_LABEL}"));
            }
            let _ = writeln!(
                out,
                "location:{process_name}:{}{{{}}}",
                names.locations[template_index][location_index],
                attrs.join(" : ")
            );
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
            let mut attrs: Vec<String> = Vec::new();
            if !e.guard.is_true() {
                let g: Vec<String> = e.guard.0.iter().map(|c| constraint(c, &names)).collect();
                attrs.push(format!("provided:{}", g.join("&&")));
            }
            if !e.updates.is_empty() {
                let u: Vec<String> = e.updates.iter().map(|u| update(u, &names)).collect();
                attrs.push(format!("do:{}", u.join(";")));
            }
            let line = format!(
                "edge:{process_name}:{}:{}:{event}{{{}}}",
                names.locations[template_index][e.source.index()],
                names.locations[template_index][e.target.index()],
                attrs.join(" : ")
            );
            if fires {
                let _ = writeln!(out, "{line}");
            } else {
                let _ = writeln!(out, "# never taken (no process to synchronise with): {line}");
            }
        }
    }
    let mut syncs = Vec::new();
    for (channel_index, c) in nta.channels.iter().enumerate() {
        let p = &parts[channel_index];
        let (Some(send), Some(receive)) = (&send_event[channel_index], &recv_event[channel_index]) else { continue };
        for &s in &p.senders {
            let others: Vec<usize> = p.receivers.iter().copied().filter(|&r| r != s).collect();
            match c.kind {
                ChannelKind::Binary => {
                    for r in others {
                        syncs.push(format!("sync:{}@{send}:{}@{receive}", names.processes[s], names.processes[r]));
                    }
                }
                ChannelKind::Broadcast => {
                    if others.is_empty() {
                        continue;
                    }
                    let mut line = format!("sync:{}@{send}", names.processes[s]);
                    for r in others {
                        let _ = write!(line, ":{}@{receive}?", names.processes[r]);
                    }
                    syncs.push(line);
                }
            }
        }
    }
    if !syncs.is_empty() {
        let _ = writeln!(out);
        for s in syncs {
            let _ = writeln!(out, "{s}");
        }
    }
    Ok(out)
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

fn clock_constraint(c: &ClockConstraint, names: &Names) -> String {
    format!("{}{}{}", names.clocks[c.clock.index()], c.op.symbol(), c.bound)
}

/// One conjunct of a guard, in TChecker's syntax.
fn constraint(c: &Constraint, names: &Names) -> String {
    match *c {
        Constraint::Clock(cc) => clock_constraint(&cc, names),
        Constraint::Int { var, op, rhs } => {
            let rhs = match rhs {
                IntTerm::Const(k) => k.to_string(),
                IntTerm::Var(v) => names.vars[v.index()].clone(),
            };
            format!("{}{}{rhs}", names.vars[var.index()], op.symbol())
        }
        Constraint::Bool { var, value } => format!("{}=={}", names.vars[var.index()], i64::from(value)),
    }
}

/// One update, in TChecker's syntax.
fn update(u: &Update, names: &Names) -> String {
    match *u {
        Update::ResetClock(c) => format!("{}=0", names.clocks[c.index()]),
        Update::Int { var, op, value } => {
            let v = &names.vars[var.index()];
            match op {
                AssignOp::Set => format!("{v}={value}"),
                AssignOp::Add if value >= 0 => format!("{v}={v}+{value}"),
                AssignOp::Add => format!("{v}={v}-{}", value.unsigned_abs()),
                AssignOp::Sub if value >= 0 => format!("{v}={v}-{value}"),
                AssignOp::Sub => format!("{v}={v}+{}", value.unsigned_abs()),
            }
        }
        Update::Bool { var, value } => format!("{}={}", names.vars[var.index()], i64::from(value)),
    }
}
