//! A network as text a reviewer reads: every declaration, location and edge
//! with its guard, synchronisation and updates, one per line.
//!
//! The listing is meant to be locked in a snapshot test (with `insta`, say),
//! so that a change to a spec shows up in review as a change to its
//! automata: an edge that appears, a bound that moves, a location that is
//! no longer committed. It is stable: it depends only on the network (names,
//! order of templates, locations and edges are the builder's, which are
//! deterministic), has no coordinates or ids, and one fact per line, so a
//! diff points at the fact that changed.
//!
//! ```text
//! network: time unit 1
//! clocks: x_reach_a
//! variables: at_a: bool = false, finished: bool = false
//! channels: obs (broadcast), close (broadcast)
//! system: reach_a = T_reach_a
//!
//! template T_reach_a (node 0), initial idle
//!   location idle
//!   location reach_a_entry [committed]
//!   location reach_a_wait
//!   location reach_a_step [committed]
//!   location success
//!   location failure
//!   edge idle -> reach_a_entry: sync obs?
//!   edge reach_a_entry -> success: when at_a
//!   edge reach_a_entry -> failure: when !at_a && finished
//!   edge reach_a_entry -> reach_a_wait: when !at_a && !finished; do x_reach_a = 0
//!   edge reach_a_wait -> reach_a_step: sync obs?
//!   edge reach_a_wait -> reach_a_step: sync close?
//!   edge reach_a_step -> failure: when finished
//!   edge reach_a_step -> success: when !finished && x_reach_a < 30 && at_a
//!   …
//!
//! verdict: T_reach_a.success / T_reach_a.failure
//! ```
//!
//! Expressions are written as in UPPAAL (`x <= 30 && m == 1 && p && !q`,
//! updates `x = 0, m += 1`), with the network's own names.

use std::fmt::{self, Write as _};

use super::model::*;

/// The listing of `nta`: its declarations, then per template its locations
/// (with kind and invariant) and edges (`when` guard, `sync` channel, `do`
/// updates), one per line, then the root's verdict locations. Stable: it
/// depends only on the network, and has no coordinates or ids, so that a
/// diff of two listings points at the facts that changed.
///
/// ```
/// use tbt_core::{Formula, Node, Tree, automata};
/// let reach = Formula::eventually(0.0, 30.0, Formula::prop("at_a")).unwrap();
/// let tree = Tree::new(Node::action(reach).label("reach_a")).unwrap();
/// let nta = automata::build(&tree, 1.0).unwrap();
/// let text = automata::listing(&nta);
/// assert!(text.contains("edge reach_a_step -> success: when !finished && x_reach_a == 30 && at_a"), "{text}");
/// ```
pub fn listing(nta: &Nta) -> String {
    let mut out = String::new();
    // Writing into a `String` cannot fail.
    let _ = write_listing(&mut out, nta);
    out
}

fn write_listing(out: &mut String, nta: &Nta) -> fmt::Result {
    writeln!(out, "network: time unit {}", nta.time_unit)?;
    list(out, "clocks", nta.clocks.iter(), |out, c| out.write_str(&c.name))?;
    list(out, "variables", nta.vars.iter(), |out, v| match v.kind {
        VarKind::Int { min, max, init } => write!(out, "{}: int[{min},{max}] = {init}", v.name),
        VarKind::Bool { init } => write!(out, "{}: bool = {init}", v.name),
    })?;
    list(out, "channels", nta.channels.iter(), |out, c| match c.kind {
        ChannelKind::Binary => out.write_str(&c.name),
        ChannelKind::Broadcast => write!(out, "{} (broadcast)", c.name),
    })?;
    list(out, "system", nta.system.iter(), |out, p| {
        let template = nta.templates.get(p.template.index()).map_or("?", |t| t.name.as_str());
        write!(out, "{} = {template}", p.name)
    })?;
    for t in &nta.templates {
        writeln!(out)?;
        write!(out, "template {}", t.name)?;
        if let Some(node) = t.node {
            write!(out, " (node {})", node.0)?;
        }
        writeln!(out, ", initial {}", location_name(t, t.initial))?;
        for l in &t.locations {
            write!(out, "  location {}", l.name)?;
            let kind = match l.kind {
                LocationKind::Normal => None,
                LocationKind::Urgent => Some("urgent"),
                LocationKind::Committed => Some("committed"),
            };
            match (kind, l.invariant.is_empty()) {
                (None, true) => {}
                (Some(kind), true) => write!(out, " [{kind}]")?,
                (None, false) => write!(out, " [invariant {}]", Conjunction(&l.invariant, nta))?,
                (Some(kind), false) => write!(out, " [{kind}, invariant {}]", Conjunction(&l.invariant, nta))?,
            }
            writeln!(out)?;
        }
        for e in &t.edges {
            write!(out, "  edge {} -> {}", location_name(t, e.source), location_name(t, e.target))?;
            let mut separator = ": ";
            if !e.guard.is_true() {
                write!(out, "{separator}when {}", Conjunction(e.guard.constraints(), nta))?;
                separator = "; ";
            }
            if let Some(s) = e.sync {
                let dir = match s.dir {
                    SyncDir::Send => '!',
                    SyncDir::Receive => '?',
                };
                write!(out, "{separator}sync {}{dir}", channel_name(nta, s.channel))?;
                separator = "; ";
            }
            if !e.updates.is_empty() {
                write!(out, "{separator}do ")?;
                for (i, u) in e.updates.iter().enumerate() {
                    if i > 0 {
                        out.write_str(", ")?;
                    }
                    update(out, u, nta)?;
                }
            }
            writeln!(out)?;
        }
    }
    let i = &nta.interface;
    if let Some(root) = nta.templates.get(i.root.index()) {
        writeln!(out)?;
        writeln!(
            out,
            "verdict: {}.{} / {}.{}",
            root.name,
            location_name(root, i.success),
            root.name,
            location_name(root, i.failure)
        )?;
    }
    if let Some(env) = i.environment.and_then(|e| nta.templates.get(e.index())) {
        writeln!(out, "environment: {}", env.name)?;
    }
    Ok(())
}

/// `label: a, b, c` (or `label: -`).
fn list<T>(
    out: &mut String,
    label: &str,
    items: impl Iterator<Item = T>,
    mut item: impl FnMut(&mut String, T) -> fmt::Result,
) -> fmt::Result {
    write!(out, "{label}: ")?;
    let mut empty = true;
    for (i, x) in items.enumerate() {
        if i > 0 {
            out.write_str(", ")?;
        }
        item(out, x)?;
        empty = false;
    }
    if empty {
        out.write_str("-")?;
    }
    writeln!(out)
}

fn location_name(t: &Template, id: LocationId) -> &str {
    t.locations.get(id.index()).map_or("?", |l| l.name.as_str())
}

fn clock_name(nta: &Nta, id: ClockId) -> &str {
    nta.clocks.get(id.index()).map_or("?", |c| c.name.as_str())
}

fn var_name(nta: &Nta, id: VarId) -> &str {
    nta.vars.get(id.index()).map_or("?", |v| v.name.as_str())
}

fn channel_name(nta: &Nta, id: ChannelId) -> &str {
    nta.channels.get(id.index()).map_or("?", |c| c.name.as_str())
}

/// A conjunction of constraints, ` && `-separated.
struct Conjunction<'a, C>(&'a [C], &'a Nta);

/// A constraint a [`Conjunction`] can hold.
trait Conjunct {
    fn write(&self, f: &mut fmt::Formatter<'_>, nta: &Nta) -> fmt::Result;
}

impl Conjunct for ClockConstraint {
    fn write(&self, f: &mut fmt::Formatter<'_>, nta: &Nta) -> fmt::Result {
        write!(f, "{} {} {}", clock_name(nta, self.clock), self.op.symbol(), self.bound)
    }
}

impl Conjunct for Constraint {
    fn write(&self, f: &mut fmt::Formatter<'_>, nta: &Nta) -> fmt::Result {
        match *self {
            Constraint::Clock(c) => c.write(f, nta),
            Constraint::Int { var, op, rhs } => {
                write!(f, "{} {} ", var_name(nta, var), op.symbol())?;
                match rhs {
                    IntTerm::Const(k) => write!(f, "{k}"),
                    IntTerm::Var(v) => f.write_str(var_name(nta, v)),
                }
            }
            Constraint::Bool { var, value: true } => f.write_str(var_name(nta, var)),
            Constraint::Bool { var, value: false } => write!(f, "!{}", var_name(nta, var)),
        }
    }
}

impl<C: Conjunct> fmt::Display for Conjunction<'_, C> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        for (i, c) in self.0.iter().enumerate() {
            if i > 0 {
                f.write_str(" && ")?;
            }
            c.write(f, self.1)?;
        }
        Ok(())
    }
}

fn update(out: &mut String, u: &Update, nta: &Nta) -> fmt::Result {
    match *u {
        Update::ResetClock(c) => write!(out, "{} = 0", clock_name(nta, c)),
        Update::Int { var, op, value } => {
            let op = match op {
                AssignOp::Set => "=",
                AssignOp::Add => "+=",
                AssignOp::Sub => "-=",
            };
            write!(out, "{} {op} {value}", var_name(nta, var))
        }
        Update::Bool { var, value } => write!(out, "{} = {value}", var_name(nta, var)),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{Formula, Node, Tree};

    fn reach(p: &str, b: f64) -> Node {
        Node::action(Formula::eventually(0.0, b, Formula::prop(p)).unwrap()).label(format!("reach_{p}"))
    }

    #[test]
    fn every_location_and_edge_is_listed_once() {
        let tree = Tree::new(Node::sequence([reach("a", 5.0), reach("b", 7.0)]).label("mission")).unwrap();
        let nta = crate::automata::build(&tree, 1.0).unwrap();
        let text = listing(&nta);
        let (locations, edges) = nta.size();
        assert_eq!(text.lines().filter(|l| l.starts_with("  location ")).count(), locations);
        assert_eq!(text.lines().filter(|l| l.starts_with("  edge ")).count(), edges);
        assert!(text.contains("x_reach_a == 5") && text.contains("x_reach_b == 7"), "{text}");
        assert!(text.contains("verdict: "), "{text}");
    }

    #[test]
    fn a_change_of_bound_changes_exactly_the_lines_that_use_it() {
        let build = |b: f64| {
            let tree = Tree::new(Node::sequence([reach("a", 5.0), reach("b", b)]).label("mission")).unwrap();
            listing(&crate::automata::build(&tree, 1.0).unwrap())
        };
        let (before, after) = (build(7.0), build(8.0));
        assert_eq!(before.lines().count(), after.lines().count());
        let changed: Vec<(&str, &str)> = before.lines().zip(after.lines()).filter(|(x, y)| x != y).collect();
        assert!(!changed.is_empty());
        for (x, y) in changed {
            assert!(x.contains("x_reach_b") && x.contains('7') && y.contains('8'), "{x} / {y}");
        }
    }
}
