//! UPPAAL XML: the `flat-1_6` document type.
//!
//! The document is, in the order the document type demands:
//!
//! ```text
//! nta        = declaration, template+, system, queries
//! template   = name, location*, init, transition*
//! location   = name, label(invariant)?, (urgent | committed)?
//! transition = source, target, label(guard)?, label(synchronisation)?,
//!              label(assignment)?, nail*
//! queries    = query*,   query = formula, comment
//! ```
//!
//! * The global `declaration` declares the clocks (`clock x;`), the bounded
//!   integers (`int[lo,hi] m = init;`), the Booleans (`bool p = false;`) and
//!   the channels (`chan c;`, `broadcast chan obs;`) of the network; templates
//!   have no parameters and no local declarations (every declaration of a
//!   network is global).
//! * Every location has an id unique in the document (`id<template>_<location>`),
//!   its name, its invariant (`x <= 30 && y < 5`) and its kind; its
//!   coordinates come from a layered layout along the template's edges, with
//!   nails on loops, back edges and parallel edges.
//! * Guards are conjunctions (`x >= 2 && m == 1 && at_a && !at_b`),
//!   synchronisations `c!` / `c?`, assignments comma-separated
//!   (`x = 0, m += 1, done = true`).
//! * The `system` declaration instantiates every template once, under the
//!   network's process names, and lists them: `system mission, env;`.
//! * The queries read the root's verdict through the network's
//!   [`Interface`](tbt_core::automata::Interface): `E<> P.success` (the spec can
//!   succeed), `E<> P.failure` (it can fail), `A[] not P.failure` (it never
//!   fails) and `A[] not deadlock`.
//!
//! A name UPPAAL reserves ([`is_reserved`]: keywords of declarations,
//! expressions and queries, such as `init` or `sqrt`), and a location name
//! equal to a global name (it would shadow the global in its template), gets
//! the first free suffix `_2`, `_3`, … everywhere it occurs, queries
//! included; every other name is the network's.
//!
//! All text goes through `quick-xml`'s writer, which escapes it; the output
//! depends only on the network, byte for byte.

use std::io::Cursor;

use quick_xml::Writer;
use quick_xml::events::{BytesDecl, BytesText, Event};
use tbt_core::automata::{
    AssignOp, ChannelKind, ClockConstraint, Constraint, Edge, IntTerm, LocationKind, Nta, SyncDir, TemplateId, Update,
    VarKind,
};

use crate::ExportError;
use crate::layout::{self, LINE, Point};
use crate::names::{Names, Rules};

/// The document type declaration (without `<!DOCTYPE` and `>`).
pub const DOCTYPE: &str = "nta PUBLIC '-//Uppaal Team//DTD Flat System 1.6//EN' \
                           'http://www.it.uu.se/research/group/darts/uppaal/flat-1_6.dtd'";

const FORMAT: &str = "UPPAAL";

/// Words no name of the document may be: every keyword of UTAP (the UPPAAL
/// parser, `keywords.cpp`: declarations, the new syntax, queries and
/// built-in functions, whatever the syntax mode), the one-letter tokens of
/// its lexer (`A`, `E`, `U`, `R`, `W`, …), and a few more words of its
/// languages. Sorted.
const KEYWORDS: &[&str] = &[
    "A",
    "E",
    "IO",
    "M",
    "Pmax",
    "Pr",
    "R",
    "U",
    "W",
    "X",
    "abs",
    "acos",
    "acosh",
    "after_update",
    "and",
    "any",
    "asin",
    "asinh",
    "assert",
    "assign",
    "atan",
    "atan2",
    "atanh",
    "before_update",
    "bool",
    "bounds",
    "branchpoint",
    "break",
    "broadcast",
    "case",
    "cbrt",
    "ceil",
    "chan",
    "clock",
    "commit",
    "committed",
    "const",
    "continue",
    "control",
    "control_t",
    "copysign",
    "cos",
    "cosh",
    "deadlock",
    "default",
    "do",
    "double",
    "dynamic",
    "edge",
    "else",
    "erf",
    "erfc",
    "event",
    "exists",
    "exit",
    "exp",
    "exp2",
    "expm1",
    "fabs",
    "false",
    "fdim",
    "fint",
    "floor",
    "fma",
    "fmax",
    "fmin",
    "fmod",
    "for",
    "forall",
    "foreach",
    "fpclassify",
    "gantt",
    "guard",
    "hybrid",
    "hypot",
    "if",
    "ilogb",
    "imitate",
    "imply",
    "import",
    "inf",
    "init",
    "initial",
    "int",
    "invariant",
    "io",
    "isfinite",
    "isinf",
    "isnan",
    "isnormal",
    "isunordered",
    "ldexp",
    "lgamma",
    "ln",
    "loadStrategy",
    "location",
    "log",
    "log10",
    "log1p",
    "log2",
    "logb",
    "maxE",
    "maxPr",
    "meta",
    "minE",
    "minPr",
    "nextafter",
    "nop",
    "not",
    "numOf",
    "or",
    "pow",
    "priority",
    "probability",
    "process",
    "progress",
    "query",
    "random",
    "random_arcsine",
    "random_beta",
    "random_gamma",
    "random_normal",
    "random_poisson",
    "random_tri",
    "random_weibull",
    "return",
    "round",
    "sat",
    "saveStrategy",
    "scalar",
    "select",
    "signbit",
    "simulate",
    "simulation",
    "sin",
    "sinh",
    "spawn",
    "sqrt",
    "state",
    "strategy",
    "string",
    "struct",
    "sum",
    "sup",
    "switch",
    "sync",
    "system",
    "tan",
    "tanh",
    "template",
    "tgamma",
    "then",
    "trans",
    "true",
    "trunc",
    "typedef",
    "under",
    "urgent",
    "void",
    "while",
    "xor",
];

/// `true` for a word UPPAAL reserves (a keyword of its parser, UTAP): a name of the network
/// that is one gets a suffix in the document.
pub fn is_reserved(word: &str) -> bool {
    KEYWORDS.binary_search(&word).is_ok()
}

pub(crate) fn rules() -> Rules {
    Rules { reserved: is_reserved, continues: |c| c.is_ascii_alphanumeric() || c == '_', locations_see_globals: true }
}

/// A query of the document.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Query {
    /// The formula, in UPPAAL's query language.
    pub formula: String,
    /// What it asks, in words.
    pub comment: String,
}

/// The queries of the network: can the root succeed, can it fail, does it
/// never fail, and is the network free of deadlocks.
///
/// # Errors
/// [`ExportError::Invalid`] if the network is inconsistent.
pub fn queries(nta: &Nta) -> Result<Vec<Query>, ExportError> {
    crate::check(nta)?;
    Ok(queries_with(nta, &Names::new(nta, &rules())))
}

fn queries_with(nta: &Nta, names: &Names) -> Vec<Query> {
    let i = &nta.interface;
    let root = i.root.index();
    let process = crate::process_index(nta, i.root).map_or("", |p| names.processes[p].as_str());
    let success = format!("{process}.{}", names.locations[root][i.success.index()]);
    let failure = format!("{process}.{}", names.locations[root][i.failure.index()]);
    vec![
        Query { formula: format!("E<> {success}"), comment: "The spec can succeed.".into() },
        Query { formula: format!("E<> {failure}"), comment: "The spec can fail.".into() },
        Query { formula: format!("A[] not {failure}"), comment: "The spec never fails.".into() },
        Query { formula: "A[] not deadlock".into(), comment: "The network never deadlocks.".into() },
    ]
}

/// The network as an UPPAAL XML document (`flat-1_6`), with its queries.
///
/// # Errors
/// [`ExportError::Invalid`] if the network is inconsistent.
pub fn to_xml(nta: &Nta) -> Result<String, ExportError> {
    crate::check(nta)?;
    let names = Names::new(nta, &rules());
    let mut w = Writer::new_with_indent(Cursor::new(Vec::new()), b' ', 2);
    write_document(&mut w, nta, &names).map_err(|e| ExportError::Write { format: FORMAT, message: e.to_string() })?;
    let mut bytes = w.into_inner().into_inner();
    bytes.push(b'\n');
    String::from_utf8(bytes).map_err(|e| ExportError::Write { format: FORMAT, message: e.to_string() })
}

type Xml = Writer<Cursor<Vec<u8>>>;

fn write_document(w: &mut Xml, nta: &Nta, names: &Names) -> std::io::Result<()> {
    w.write_event(Event::Decl(BytesDecl::new("1.0", Some("utf-8"), None)))?;
    w.write_event(Event::DocType(BytesText::from_escaped(DOCTYPE)))?;
    w.create_element("nta").write_inner_content(|w| {
        w.create_element("declaration").write_text_content(BytesText::new(&declarations(nta, names)))?;
        for t in 0..nta.templates.len() {
            write_template(w, nta, names, TemplateId(t as u32))?;
        }
        w.create_element("system").write_text_content(BytesText::new(&system(nta, names)))?;
        w.create_element("queries").write_inner_content(|w| {
            for q in queries_with(nta, names) {
                w.create_element("query").write_inner_content(|w| {
                    w.create_element("formula").write_text_content(BytesText::new(&q.formula))?;
                    w.create_element("comment").write_text_content(BytesText::new(&q.comment))?;
                    Ok(())
                })?;
            }
            Ok(())
        })?;
        Ok(())
    })?;
    Ok(())
}

/// The global declarations.
fn declarations(nta: &Nta, names: &Names) -> String {
    let mut s = format!("// Clock constants are ticks: one tick is {} time unit(s) of the spec.\n", nta.time_unit);
    for c in &names.clocks {
        s.push_str(&format!("clock {c};\n"));
    }
    for (i, v) in nta.vars.iter().enumerate() {
        let name = &names.vars[i];
        match v.kind {
            VarKind::Int { min, max, init } => s.push_str(&format!("int[{min},{max}] {name} = {init};\n")),
            VarKind::Bool { init } => s.push_str(&format!("bool {name} = {init};\n")),
        }
    }
    for (i, c) in nta.channels.iter().enumerate() {
        let keyword = match c.kind {
            ChannelKind::Binary => "chan",
            ChannelKind::Broadcast => "broadcast chan",
        };
        s.push_str(&format!("{keyword} {};\n", names.channels[i]));
    }
    s
}

/// The system declaration: one instance per template, then the system line.
fn system(nta: &Nta, names: &Names) -> String {
    let mut s = String::new();
    for (i, p) in nta.system.iter().enumerate() {
        s.push_str(&format!("{} = {}();\n", names.processes[i], names.templates[p.template.index()]));
    }
    s.push_str(&format!("system {};\n", names.processes.join(", ")));
    s
}

fn location_id(t: usize, l: usize) -> String {
    format!("id{t}_{l}")
}

fn write_template(w: &mut Xml, nta: &Nta, names: &Names, template_id: TemplateId) -> std::io::Result<()> {
    let template_index = template_id.index();
    let t = nta.template(template_id);
    let layout = layout::layout(t);
    w.create_element("template").write_inner_content(|w| {
        w.create_element("name").write_text_content(BytesText::new(&names.templates[template_index]))?;
        for (location_index, loc) in t.locations.iter().enumerate() {
            let p = layout.locations[location_index];
            w.create_element("location")
                .with_attribute(("id", location_id(template_index, location_index).as_str()))
                .with_attribute(("x", p.x.to_string().as_str()))
                .with_attribute(("y", p.y.to_string().as_str()))
                .write_inner_content(|w| {
                    coords(w.create_element("name"), Point { x: p.x - 20, y: p.y - 34 })
                        .write_text_content(BytesText::new(&names.locations[template_index][location_index]))?;
                    if !loc.invariant.is_empty() {
                        let invariant =
                            loc.invariant.iter().map(|c| clock_constraint(c, names)).collect::<Vec<_>>().join(" && ");
                        label(w, "invariant", &invariant, Point { x: p.x - 20, y: p.y + 17 })?;
                    }
                    match loc.kind {
                        LocationKind::Normal => {}
                        LocationKind::Urgent => {
                            w.create_element("urgent").write_empty()?;
                        }
                        LocationKind::Committed => {
                            w.create_element("committed").write_empty()?;
                        }
                    }
                    Ok(())
                })?;
        }
        w.create_element("init")
            .with_attribute(("ref", location_id(template_index, t.initial.index()).as_str()))
            .write_empty()?;
        for (edge_index, e) in t.edges.iter().enumerate() {
            let edge_layout = &layout.edges[edge_index];
            w.create_element("transition").write_inner_content(|w| {
                w.create_element("source")
                    .with_attribute(("ref", location_id(template_index, e.source.index()).as_str()))
                    .write_empty()?;
                w.create_element("target")
                    .with_attribute(("ref", location_id(template_index, e.target.index()).as_str()))
                    .write_empty()?;
                let mut at = edge_layout.label;
                for (kind, text) in edge_labels(e, names) {
                    label(w, kind, &text, at)?;
                    at.y += LINE;
                }
                for n in &edge_layout.nails {
                    coords(w.create_element("nail"), *n).write_empty()?;
                }
                Ok(())
            })?;
        }
        Ok(())
    })?;
    Ok(())
}

fn coords<'a>(
    e: quick_xml::writer::ElementWriter<'a, Cursor<Vec<u8>>>,
    p: Point,
) -> quick_xml::writer::ElementWriter<'a, Cursor<Vec<u8>>> {
    e.with_attribute(("x", p.x.to_string().as_str())).with_attribute(("y", p.y.to_string().as_str()))
}

fn label(w: &mut Xml, kind: &str, text: &str, at: Point) -> std::io::Result<()> {
    coords(w.create_element("label").with_attribute(("kind", kind)), at).write_text_content(BytesText::new(text))?;
    Ok(())
}

/// The labels of an edge, in the order the document type lists them.
pub(crate) fn edge_labels(e: &Edge, names: &Names) -> Vec<(&'static str, String)> {
    let mut v = Vec::new();
    if !e.guard.is_true() {
        v.push(("guard", e.guard.0.iter().map(|c| constraint(c, names)).collect::<Vec<_>>().join(" && ")));
    }
    if let Some(s) = e.sync {
        let dir = match s.dir {
            SyncDir::Send => '!',
            SyncDir::Receive => '?',
        };
        v.push(("synchronisation", format!("{}{dir}", names.channels[s.channel.index()])));
    }
    if !e.updates.is_empty() {
        v.push(("assignment", e.updates.iter().map(|u| update(u, names)).collect::<Vec<_>>().join(", ")));
    }
    v
}

pub(crate) fn clock_constraint(c: &ClockConstraint, names: &Names) -> String {
    format!("{} {} {}", names.clocks[c.clock.index()], c.op.symbol(), c.bound)
}

/// One conjunct of a guard, in UPPAAL's syntax.
fn constraint(c: &Constraint, names: &Names) -> String {
    match *c {
        Constraint::Clock(cc) => clock_constraint(&cc, names),
        Constraint::Int { var, op, rhs } => {
            let rhs = match rhs {
                IntTerm::Const(k) => k.to_string(),
                IntTerm::Var(v) => names.vars[v.index()].clone(),
            };
            format!("{} {} {rhs}", names.vars[var.index()], op.symbol())
        }
        Constraint::Bool { var, value: true } => names.vars[var.index()].clone(),
        Constraint::Bool { var, value: false } => format!("!{}", names.vars[var.index()]),
    }
}

/// One update, in UPPAAL's syntax.
fn update(u: &Update, names: &Names) -> String {
    match *u {
        Update::ResetClock(c) => format!("{} = 0", names.clocks[c.index()]),
        Update::Int { var, op, value } => {
            let op = match op {
                AssignOp::Set => "=",
                AssignOp::Add => "+=",
                AssignOp::Sub => "-=",
            };
            format!("{} {op} {value}", names.vars[var.index()])
        }
        Update::Bool { var, value } => format!("{} = {value}", names.vars[var.index()]),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn reserved_words_are_sorted() {
        assert!(KEYWORDS.windows(2).all(|w| w[0] < w[1]));
        assert!(is_reserved("deadlock") && is_reserved("sqrt") && is_reserved("A") && !is_reserved("at_a"));
    }
}
