//! A compact text summary of a network: its declarations and, per template,
//! the number of locations (by kind) and edges. Meant for snapshot tests and
//! quick reviews: a change in the construction shows up as a change in the
//! counts.

use std::fmt::Write as _;

use tbt_core::automata::{ChannelKind, LocationKind, Nta, TemplateId, VarKind};

/// The summary of `nta`, one fact per line.
pub fn summary(nta: &Nta) -> String {
    let (locations, edges) = nta.size();
    let mut out = String::new();
    let _ = writeln!(
        out,
        "network: {} templates, {locations} locations, {edges} edges; time unit {}",
        nta.templates.len(),
        nta.time_unit
    );
    let list = |items: Vec<String>| if items.is_empty() { "-".to_string() } else { items.join(", ") };
    let _ = writeln!(out, "clocks: {}", list(nta.clocks.iter().map(|c| c.name.clone()).collect()));
    let vars = nta
        .vars
        .iter()
        .map(|v| match v.kind {
            VarKind::Int { min, max, init } => format!("{}: int[{min},{max}] = {init}", v.name),
            VarKind::Bool { init } => format!("{}: bool = {init}", v.name),
        })
        .collect();
    let _ = writeln!(out, "variables: {}", list(vars));
    let channels = nta
        .channels
        .iter()
        .map(|c| match c.kind {
            ChannelKind::Binary => c.name.clone(),
            ChannelKind::Broadcast => format!("{} (broadcast)", c.name),
        })
        .collect();
    let _ = writeln!(out, "channels: {}", list(channels));
    let i = &nta.interface;
    for (template_index, t) in nta.templates.iter().enumerate() {
        let count = |k: LocationKind| t.locations.iter().filter(|l| l.kind == k).count();
        let process =
            crate::process_index(nta, TemplateId(template_index as u32)).map_or("-", |p| nta.system[p].name.as_str());
        let node = t.node.map_or(String::new(), |n| format!(", {n}"));
        let _ = writeln!(
            out,
            "template {} (process {process}{node}): {} locations ({} committed, {} urgent), {} edges, initial {}",
            t.name,
            t.locations.len(),
            count(LocationKind::Committed),
            count(LocationKind::Urgent),
            t.edges.len(),
            t.locations.get(t.initial.index()).map_or("?", |l| l.name.as_str()),
        );
        if TemplateId(template_index as u32) == i.root {
            let name = |l: usize| t.locations.get(l).map_or("?", |l| l.name.as_str());
            let _ = writeln!(
                out,
                "  verdict: success = {}, failure = {}",
                name(i.success.index()),
                name(i.failure.index())
            );
        }
        if Some(TemplateId(template_index as u32)) == i.environment {
            let _ = writeln!(out, "  environment");
        }
    }
    out
}
