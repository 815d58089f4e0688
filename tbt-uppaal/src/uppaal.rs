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
//! All text is escaped as it is written; the output depends only on the
//! network, byte for byte.

use std::fmt::Write as _;
use std::io;
use std::sync::LazyLock;

use rustc_hash::FxHashSet;
use tbt_core::automata::{ChannelKind, Edge, Location, LocationKind, Nta, SyncDir, TemplateId, VarKind};

use crate::ExportError;
use crate::doc::{Doc, Name, Short, Text};
use crate::layout::{self, EdgeLayout, LINE, Point};
use crate::names::{Names, Rules};
use crate::output::{self, Spill};
use crate::text::{self, Syntax};

/// The document type declaration (without `<!DOCTYPE` and `>`).
pub const DOCTYPE: &str = "nta PUBLIC '-//Uppaal Team//DTD Flat System 1.6//EN' \
                           'http://www.it.uu.se/research/group/darts/uppaal/flat-1_6.dtd'";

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
    // Asked once per name of a network: a hash set, not a search of the list.
    static RESERVED: LazyLock<FxHashSet<&'static str>> = LazyLock::new(|| KEYWORDS.iter().copied().collect());
    RESERVED.contains(word)
}

pub(crate) fn rules() -> Rules {
    Rules { reserved: KEYWORDS, locations_see_globals: true }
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
    let process = crate::process_index(nta, i.root).map_or("", |p| &*names.processes[p]);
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
    let mut w = Xml::new(estimated_size(nta));
    print(&mut w, nta, &mut Spill::none(FORMAT))?;
    Ok(w.out.into_string())
}

/// Writes the document of [`to_xml`] to `sink`, a chunk of 64 KiB at a time
/// (nothing is written if the network is inconsistent), so that exporting a
/// spec of any size needs memory for the network and one chunk only.
///
/// ```
/// use tbt_core::{Formula, Node, Tree};
/// let reach = Formula::eventually(0.0, 30.0, Formula::prop("at_a")).unwrap();
/// let tree = Tree::new(Node::action(reach).label("reach_a")).unwrap();
/// let nta = tbt_uppaal::network(&tree, Some(1.0)).unwrap();
/// let mut file = Vec::new();
/// tbt_uppaal::uppaal::write_xml(&nta, &mut file).unwrap();
/// assert_eq!(file, tbt_uppaal::uppaal::to_xml(&nta).unwrap().into_bytes());
/// ```
///
/// # Errors
/// [`ExportError::Invalid`] if the network is inconsistent,
/// [`ExportError::Write`] if `sink` fails.
pub fn write_xml(nta: &Nta, mut sink: impl io::Write) -> Result<(), ExportError> {
    crate::check(nta)?;
    let mut w = Xml::new(output::STREAM_CAPACITY);
    let mut spill = Spill::to(&mut sink, FORMAT);
    print(&mut w, nta, &mut spill)?;
    spill.finish(&mut w.out)
}

/// The name of the format in errors.
const FORMAT: &str = "UPPAAL";

/// A guess of the document's size, so that its buffer grows rarely: some
/// 160 bytes per location and 240 per transition (coordinates, labels).
fn estimated_size(nta: &Nta) -> usize {
    let (locations, edges) = nta.size();
    2048 + 160 * locations + 240 * edges + 32 * (nta.clocks.len() + nta.vars.len())
}

/// Prints the document of a checked network into `w`, handing it to `spill`
/// as it grows.
fn print(w: &mut Xml, nta: &Nta, spill: &mut Spill) -> Result<(), ExportError> {
    let names = Names::new(nta, &rules());
    w.out.push_str(r#"<?xml version="1.0" encoding="utf-8"?>"#);
    w.out.push_str("\n<!DOCTYPE ");
    w.out.push_str(DOCTYPE);
    w.out.push('>');
    w.open("nta");
    w.start("declaration");
    w.text(&declarations(nta, &names));
    spill.check(&mut w.out)?;
    for t in 0..nta.templates.len() {
        write_template(w, nta, &names, TemplateId(t as u32), spill)?;
    }
    w.start("system");
    w.text(&system(nta, &names));
    w.open("queries");
    for q in queries_with(nta, &names) {
        w.open("query");
        w.start("formula");
        w.text(&q.formula);
        w.start("comment");
        w.text(&q.comment);
        w.close("query");
    }
    w.close("queries");
    w.close("nta");
    w.out.push('\n');
    Ok(())
}

/// The document being written: elements indented by two spaces per level,
/// one per line, and text escaped as it is appended ([`text::escaped`]).
///
/// A writer of its own rather than `quick-xml`'s: an export of a large spec
/// is tens of megabytes of XML, and writing every element straight into one
/// buffer, with no `String` per attribute value, text or element, is what
/// keeps it fast. The output is the document `quick-xml`'s indenting writer
/// wrote before (the snapshot tests hold it byte for byte), and the
/// `parse_back` tests read every exported document with `quick-xml`'s reader.
struct Xml {
    out: Doc,
    depth: usize,
    /// The tag of the last start tag.
    tag: &'static str,
}

impl Xml {
    fn new(capacity: usize) -> Xml {
        Xml { out: Doc::with_capacity(capacity), depth: 0, tag: "" }
    }

    fn line(&mut self) {
        self.out.push('\n');
        for _ in 0..self.depth {
            self.out.push_str("  ");
        }
    }

    /// `<tag` on a new line, then [`Xml::text`], [`Xml::identifier`] or
    /// [`Xml::inner`].
    fn start(&mut self, tag: &'static str) {
        self.tag = tag;
        self.line();
        self.out.push('<');
        self.out.push_str(tag);
    }

    /// `<tag>` on a new line, for child elements; [`Xml::close`] ends it.
    fn open(&mut self, tag: &'static str) {
        self.start(tag);
        self.inner();
    }

    /// Ends the start tag of an element with children.
    fn inner(&mut self) {
        self.out.push('>');
        self.depth += 1;
    }

    fn close(&mut self, tag: &str) {
        self.depth -= 1;
        self.line();
        self.out.push_str("</");
        self.out.push_str(tag);
        self.out.push('>');
    }

    /// Ends the start tag with `>`, the escaped text and the end tag.
    fn text(&mut self, text: &str) {
        self.out.push('>');
        text::escaped(&mut self.out, text);
        self.end_text();
    }

    /// As [`Xml::text`] for an identifier, which needs no escaping (the
    /// names of [`Names`] are letters, digits and `_`).
    fn identifier(&mut self, name: &str) {
        debug_assert!(name.bytes().all(|b| b.is_ascii_alphanumeric() || b == b'_'));
        self.out.push('>');
        self.out.push_str(name);
        self.end_text();
    }

    /// `</tag>` of the element whose start tag was written last.
    fn end_text(&mut self) {
        self.out.push_str("</");
        self.out.push_str(self.tag);
        self.out.push('>');
    }
}

/// The global declarations.
fn declarations(nta: &Nta, names: &Names) -> String {
    let mut s = Doc::default();
    let _ = writeln!(s, "// Clock constants are ticks: one tick is {} time unit(s) of the spec.", nta.time_unit);
    for c in &names.clocks {
        s.push_str("clock ");
        s.push_str(c);
        s.push_str(";\n");
    }
    for (i, v) in nta.vars.iter().enumerate() {
        let name = &names.vars[i];
        match v.kind {
            VarKind::Int { min, max, init } => {
                s.push_str("int[");
                s.int(min);
                s.push(',');
                s.int(max);
                s.push_str("] ");
                s.push_str(name);
                s.push_str(" = ");
                s.int(init);
            }
            VarKind::Bool { init } => {
                s.push_str("bool ");
                s.push_str(name);
                s.push_str(if init { " = true" } else { " = false" });
            }
        }
        s.push_str(";\n");
    }
    for (i, c) in nta.channels.iter().enumerate() {
        s.push_str(match c.kind {
            ChannelKind::Binary => "chan ",
            ChannelKind::Broadcast => "broadcast chan ",
        });
        s.push_str(&names.channels[i]);
        s.push_str(";\n");
    }
    s.into_string()
}

/// The system declaration: one instance per template, then the system line.
fn system(nta: &Nta, names: &Names) -> String {
    let mut s = String::new();
    for (i, p) in nta.system.iter().enumerate() {
        s.push_str(&names.processes[i]);
        s.push_str(" = ");
        s.push_str(&names.templates[p.template.index()]);
        s.push_str("();\n");
    }
    s.push_str("system ");
    s.push_str(&names.processes.join(", "));
    s.push_str(";\n");
    s
}

fn write_template(
    w: &mut Xml,
    nta: &Nta,
    names: &Names,
    template_id: TemplateId,
    spill: &mut Spill,
) -> Result<(), ExportError> {
    let template_index = template_id.index();
    let t = nta.template(template_id);
    let layout = layout::layout(t);
    w.open("template");
    w.start("name");
    w.identifier(&names.templates[template_index]);
    // The template's elements are most of the document (a network of n
    // leaves has some 4n locations and 13n transitions) and sit at a fixed
    // depth: `<nta>`, `<template>`, the element, its children. So each is
    // written as a few literal pieces that carry their indentation, rather
    // than tag by tag through `Xml`.
    //
    // The ids are `id<template>_<location>`, made once per location: every
    // transition writes two.
    let prefix = format!("id{template_index}_");
    let ids: Vec<Short> = (0..t.locations.len() as u32).map(|l| Short::numbered(&prefix, l)).collect();
    let out = &mut w.out;
    for (location_index, location) in t.locations.iter().enumerate() {
        let name = &names.locations[template_index][location_index];
        let at = layout.locations[location_index];
        out.write_with(ROOM, |out| write_location(out, location, &ids[location_index], name, at, names));
        spill.check(out)?;
    }
    out.push_str("\n    <init ref=\"");
    out.short(&ids[t.initial.index()]);
    out.push_str("\"/>");
    for (edge_index, edge) in t.edges.iter().enumerate() {
        let drawn = layout.edge(edge_index, edge);
        out.write_with(ROOM, |out| write_transition(out, edge, &drawn, &ids, names));
        spill.check(out)?;
    }
    w.close("template");
    Ok(())
}

/// The room a location or a transition is written into at first: more than
/// nearly every one needs ([`Doc::write_with`]).
const ROOM: usize = 1024;

/// A location of a template, with the id `id` and the name `name`, drawn
/// at `at`.
#[inline]
fn write_location(out: &mut impl Text, location: &Location, id: &Short, name: &Name<'_>, at: Point, names: &Names) {
    out.push_str("\n    <location id=\"");
    out.short(id);
    out.push('"');
    xy(out, at);
    out.push_str(">\n      <name");
    xy(out, Point { x: at.x - 20, y: at.y - 34 });
    out.push('>');
    out.name(name);
    out.push_str("</name>");
    if !location.invariant.is_empty() {
        out.push_str("\n      <label kind=\"invariant\"");
        xy(out, Point { x: at.x - 20, y: at.y + 17 });
        out.push('>');
        text::clock_constraints(out, &location.invariant, names, Syntax::UppaalXml);
        out.push_str("</label>");
    }
    match location.kind {
        LocationKind::Normal => {}
        LocationKind::Urgent => out.push_str("\n      <urgent/>"),
        LocationKind::Committed => out.push_str("\n      <committed/>"),
    }
    out.push_str("\n    </location>");
}

/// A transition of a template, drawn as `drawn` says, between the
/// locations whose ids are in `ids`.
#[inline]
fn write_transition(out: &mut impl Text, edge: &Edge, drawn: &EdgeLayout, ids: &[Short], names: &Names) {
    out.push_str("\n    <transition>\n      <source ref=\"");
    out.short(&ids[edge.source.index()]);
    out.push_str("\"/>\n      <target ref=\"");
    out.short(&ids[edge.target.index()]);
    out.push_str("\"/>");
    let mut at = drawn.label;
    for kind in Label::of(edge) {
        kind.start_tag(out);
        xy(out, at);
        out.push('>');
        kind.write(out, edge, names, Syntax::UppaalXml);
        out.push_str("</label>");
        at.y += LINE;
    }
    for &nail in drawn.nails.iter() {
        out.push_str("\n      <nail");
        xy(out, nail);
        out.push_str("/>");
    }
    out.push_str("\n    </transition>");
}

/// ` x="X" y="Y"`: the coordinates of an element.
#[inline]
fn xy(out: &mut impl Text, p: Point) {
    out.push_str(" x=\"");
    out.int(p.x);
    out.push_str("\" y=\"");
    out.int(p.y);
    out.push('"');
}

/// The labels an edge can have, in the order the document type lists them.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Label {
    /// Its guard.
    Guard,
    /// Its synchronisation, `c!` or `c?`.
    Synchronisation,
    /// Its updates.
    Assignment,
}

impl Label {
    /// The labels of `e` (those it has), in the document type's order.
    pub(crate) fn of(e: &Edge) -> impl Iterator<Item = Label> + use<> {
        let has = [!e.guard.is_true(), e.sync.is_some(), !e.updates.is_empty()];
        [Label::Guard, Label::Synchronisation, Label::Assignment]
            .into_iter()
            .zip(has)
            .filter_map(|(l, h)| h.then_some(l))
    }

    /// Appends the label's start tag up to its coordinates, on a line of
    /// its own in a transition: one literal per kind, so that each is one
    /// fixed-size copy.
    fn start_tag(self, out: &mut impl Text) {
        match self {
            Label::Guard => out.push_str("\n      <label kind=\"guard\""),
            Label::Synchronisation => out.push_str("\n      <label kind=\"synchronisation\""),
            Label::Assignment => out.push_str("\n      <label kind=\"assignment\""),
        }
    }

    /// Appends the label's text for `e`, in UPPAAL's syntax.
    pub(crate) fn write(self, out: &mut impl Text, e: &Edge, names: &Names, syntax: Syntax) {
        match self {
            Label::Guard => text::guard(out, e.guard.constraints(), names, syntax),
            Label::Synchronisation => {
                if let Some(s) = e.sync {
                    out.name(&names.channels[s.channel.index()]);
                    out.push(match s.dir {
                        SyncDir::Send => '!',
                        SyncDir::Receive => '?',
                    });
                }
            }
            Label::Assignment => text::updates(out, &e.updates, names, syntax),
        }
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
