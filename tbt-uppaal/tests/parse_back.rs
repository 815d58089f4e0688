//! Reads every exported UPPAAL document back with quick-xml's reader: it is
//! well formed, has the flat-1_6 document type, its elements come in the
//! order the document type demands, every `ref` resolves to a location of its
//! template, and the text read back (unescaped) is the network's.

mod common;

use std::collections::{HashMap, HashSet};

use quick_xml::escape::resolve_predefined_entity;
use quick_xml::events::Event;
use quick_xml::{Reader, XmlVersion};
use tbt_core::automata::{
    Channel, ChannelId, ChannelKind, Clock, ClockConstraint, ClockId, CmpOp, Constraint, Edge, Guard, Interface,
    Location, LocationId, LocationKind, LocationRole, Nta, Process, Sync, Template, TemplateId, Update, Var, VarId,
    VarKind,
};
use tbt_uppaal::{network, uppaal};

/// An element read back: name, attributes, text and children.
#[derive(Debug, Default)]
struct Element {
    name: String,
    attrs: Vec<(String, String)>,
    text: String,
    children: Vec<Element>,
}

impl Element {
    fn attr(&self, key: &str) -> Option<&str> {
        self.attrs.iter().find(|(k, _)| k == key).map(|(_, v)| v.as_str())
    }

    fn child_names(&self) -> Vec<&str> {
        self.children.iter().map(|c| c.name.as_str()).collect()
    }

    fn all(&self, name: &str) -> impl Iterator<Item = &Element> {
        self.children.iter().filter(move |c| c.name == name)
    }

    fn one(&self, name: &str) -> &Element {
        let v: Vec<&Element> = self.all(name).collect();
        assert_eq!(v.len(), 1, "<{}> must have exactly one <{name}>", self.name);
        v[0]
    }
}

/// The document's declaration, document type and root element.
fn read(xml: &str) -> (String, Element) {
    let mut reader = Reader::from_str(xml);
    let mut stack: Vec<Element> = vec![Element::default()];
    let mut doctype = None;
    let mut saw_decl = false;
    loop {
        match reader.read_event().unwrap_or_else(|e| panic!("not well formed at {}: {e}", reader.buffer_position())) {
            Event::Decl(_) => {
                assert!(stack.len() == 1 && stack[0].children.is_empty() && doctype.is_none(), "declaration first");
                saw_decl = true;
            }
            Event::DocType(d) => doctype = Some(d.into_inner().into_owned()),
            Event::Start(s) => {
                stack.push(start(&s));
            }
            Event::Empty(s) => {
                let e = start(&s);
                stack.last_mut().unwrap().children.push(e);
            }
            Event::End(end) => {
                let e = stack.pop().unwrap();
                assert_eq!(e.name, end.name().as_ref());
                stack.last_mut().unwrap().children.push(e);
            }
            Event::Text(t) => {
                stack.last_mut().unwrap().text.push_str(&t.xml10_content());
            }
            Event::GeneralRef(r) => {
                // Character and predefined entity references inside text.
                let c = match r.resolve_char_ref().unwrap() {
                    Some(c) => c.to_string(),
                    None => {
                        let name = r.into_inner();
                        match resolve_predefined_entity(&name) {
                            Some(s) => s.to_string(),
                            None => panic!("unknown entity &{name};"),
                        }
                    }
                };
                stack.last_mut().unwrap().text.push_str(&c);
            }
            Event::Eof => break,
            Event::Comment(_) | Event::CData(_) | Event::PI(_) => panic!("unexpected markup"),
        }
    }
    assert!(saw_decl, "no XML declaration");
    assert_eq!(stack.len(), 1, "unclosed elements");
    let mut top = stack.pop().unwrap();
    assert_eq!(top.children.len(), 1, "exactly one root element");
    (doctype.expect("no document type"), top.children.pop().unwrap())
}

fn start(s: &quick_xml::events::BytesStart) -> Element {
    let name = s.name().as_ref().to_string();
    let attrs = s
        .attributes()
        .map(|a| {
            let a = a.expect("well-formed attribute");
            (a.key.as_ref().to_string(), a.normalized_value(XmlVersion::Implicit1_0).unwrap().into_owned())
        })
        .collect();
    Element { name, attrs, ..Element::default() }
}

/// Checks that `names` is `pattern`: a sequence of `(name, min, max)`.
fn check_sequence(parent: &str, names: &[&str], pattern: &[(&str, usize, usize)]) {
    let mut i = 0;
    for &(name, min, max) in pattern {
        let mut n = 0;
        while i < names.len() && names[i] == name {
            i += 1;
            n += 1;
        }
        assert!(n >= min && n <= max, "<{parent}>: {n} <{name}> (expected {min}..={max}) in {names:?}");
    }
    assert_eq!(i, names.len(), "<{parent}>: unexpected <{}> in {names:?}", names.get(i).unwrap_or(&""));
}

const MANY: usize = usize::MAX;

/// Every structural check of an exported document against its network.
fn check_document(xml: &str, nta: &Nta) {
    let (doctype, nta_el) = read(xml);
    assert_eq!(doctype, uppaal::DOCTYPE);
    assert_eq!(nta_el.name, "nta");
    check_sequence(
        "nta",
        &nta_el.child_names(),
        &[
            ("imports", 0, 1),
            ("declaration", 0, 1),
            ("template", 1, MANY),
            ("instantiation", 0, 1),
            ("system", 1, 1),
            ("queries", 0, 1),
        ],
    );
    let templates: Vec<&Element> = nta_el.all("template").collect();
    assert_eq!(templates.len(), nta.templates.len());
    let mut ids = HashSet::new();
    for (t_el, t) in templates.iter().zip(&nta.templates) {
        check_sequence(
            "template",
            &t_el.child_names(),
            &[
                ("name", 1, 1),
                ("parameter", 0, 1),
                ("declaration", 0, 1),
                ("location", 0, MANY),
                ("branchpoint", 0, MANY),
                ("init", 1, 1),
                ("transition", 0, MANY),
            ],
        );
        assert_eq!(t_el.one("name").text, t.name);
        // Locations: unique ids, names and kinds as in the network, distinct points.
        let mut by_id: HashMap<&str, usize> = HashMap::new();
        let mut points = HashSet::new();
        let locs: Vec<&Element> = t_el.all("location").collect();
        assert_eq!(locs.len(), t.locations.len());
        for (i, (l_el, l)) in locs.iter().zip(&t.locations).enumerate() {
            check_sequence(
                "location",
                &l_el.child_names(),
                &[("name", 0, 1), ("label", 0, MANY), ("urgent", 0, 1), ("committed", 0, 1)],
            );
            let id = l_el.attr("id").expect("location id");
            assert!(ids.insert(id.to_string()), "duplicate id {id}");
            by_id.insert(id, i);
            let x: i64 = l_el.attr("x").expect("x").parse().expect("integer x");
            let y: i64 = l_el.attr("y").expect("y").parse().expect("integer y");
            assert!(points.insert((x, y)), "two locations of {} at {x},{y}", t.name);
            let written = &l_el.one("name").text;
            if uppaal::is_reserved(&l.name) {
                // Renamed (UPPAAL refuses a keyword as a location name).
                assert!(written.starts_with(&format!("{}_", l.name)), "{written} for {}", l.name);
            } else {
                assert_eq!(written, &l.name);
            }
            let kinds: Vec<&str> =
                l_el.children.iter().map(|c| c.name.as_str()).filter(|n| *n == "urgent" || *n == "committed").collect();
            let expected: &[&str] = match l.kind {
                LocationKind::Normal => &[],
                LocationKind::Urgent => &["urgent"],
                LocationKind::Committed => &["committed"],
            };
            assert_eq!(kinds, expected);
            let invariants: Vec<&Element> = l_el.all("label").collect();
            assert_eq!(invariants.len(), usize::from(!l.invariant.is_empty()));
            for inv in invariants {
                assert_eq!(inv.attr("kind"), Some("invariant"));
                assert_eq!(inv.text.matches("&&").count() + 1, l.invariant.len());
            }
        }
        if t.locations.len() > 1 {
            assert!(points.len() > 1 && points.iter().any(|&p| p != (0, 0)), "{} is piled up", t.name);
        }
        let init = t_el.one("init").attr("ref").expect("init ref");
        assert_eq!(by_id.get(init), Some(&t.initial.index()), "init of {}", t.name);
        let trans: Vec<&Element> = t_el.all("transition").collect();
        assert_eq!(trans.len(), t.edges.len());
        for (tr, e) in trans.iter().zip(&t.edges) {
            check_sequence(
                "transition",
                &tr.child_names(),
                &[("source", 1, 1), ("target", 1, 1), ("label", 0, MANY), ("nail", 0, MANY)],
            );
            let src = tr.one("source").attr("ref").expect("source ref");
            let dst = tr.one("target").attr("ref").expect("target ref");
            assert_eq!(by_id.get(src), Some(&e.source.index()), "source {src} of an edge of {}", t.name);
            assert_eq!(by_id.get(dst), Some(&e.target.index()), "target {dst} of an edge of {}", t.name);
            let kinds: Vec<&str> = tr.all("label").map(|l| l.attr("kind").unwrap()).collect();
            let mut expected = Vec::new();
            if !e.guard.is_true() {
                expected.push("guard");
            }
            if e.sync.is_some() {
                expected.push("synchronisation");
            }
            if !e.updates.is_empty() {
                expected.push("assignment");
            }
            assert_eq!(kinds, expected);
            if let Some(g) = tr.all("label").find(|l| l.attr("kind") == Some("guard")) {
                assert_eq!(g.text.matches(" && ").count() + 1, e.guard.len());
            }
            if let Some(s) = e.sync {
                let l = tr.all("label").find(|l| l.attr("kind") == Some("synchronisation")).unwrap();
                let dir = if s.dir == tbt_core::automata::SyncDir::Send { "!" } else { "?" };
                assert_eq!(l.text, format!("{}{dir}", nta.channel(s.channel).name));
            }
            if self_loop(e) {
                assert!(!tr.all("nail").collect::<Vec<_>>().is_empty(), "a self-loop needs nails to be visible");
            }
        }
    }
    // System: one instance per template, and the system line.
    let system = &nta_el.one("system").text;
    for p in &nta.system {
        assert!(system.contains(&format!("{} = {}();", p.name, nta.template(p.template).name)), "{system}");
    }
    let names: Vec<&str> = nta.system.iter().map(|p| p.name.as_str()).collect();
    assert!(system.contains(&format!("system {};", names.join(", "))), "{system}");
    // Queries: formula then comment, and they name the root's success and failure.
    let queries = nta_el.one("queries");
    check_sequence("queries", &queries.child_names(), &[("query", 0, MANY)]);
    let root = nta.template(nta.interface.root);
    let process = &nta.system.iter().find(|p| p.template == nta.interface.root).unwrap().name;
    let success = format!("{process}.{}", root.location(nta.interface.success).name);
    let failure = format!("{process}.{}", root.location(nta.interface.failure).name);
    let formulas: Vec<String> = queries
        .all("query")
        .map(|q| {
            check_sequence("query", &q.child_names(), &[("formula", 1, 1), ("comment", 0, 1)]);
            q.one("formula").text.clone()
        })
        .collect();
    assert_eq!(
        formulas,
        [
            format!("E<> {success}"),
            format!("E<> {failure}"),
            format!("A[] not {failure}"),
            "A[] not deadlock".to_string()
        ]
    );
}

fn self_loop(e: &Edge) -> bool {
    e.source == e.target
}

#[test]
fn every_export_reads_back() {
    let mut trees = vec![common::mobile_robot()];
    trees.extend(common::node_kinds().into_iter().map(|(_, t)| t));
    for tree in trees {
        let nta = network(&tree, Some(1.0)).unwrap();
        let xml = uppaal::to_xml(&nta).unwrap();
        check_document(&xml, &nta);
    }
}

#[test]
fn text_is_escaped_and_reads_back_unescaped() {
    let nta = network(&common::mobile_robot(), Some(1.0)).unwrap();
    let xml = uppaal::to_xml(&nta).unwrap();
    let (_, root) = read(&xml);
    let guards: Vec<String> = root
        .all("template")
        .flat_map(|t| t.all("transition"))
        .flat_map(|t| t.all("label"))
        .filter(|l| l.attr("kind") == Some("guard"))
        .map(|l| l.text.clone())
        .collect();
    // A guard with `<` and `&&` reads back as written, and appears escaped
    // in the document.
    let g = guards.iter().find(|g| g.contains("x_reach_a < 30") && g.contains(" && at_a")).expect("{guards:?}");
    let escaped = g.replace('&', "&amp;").replace('<', "&lt;").replace('>', "&gt;");
    assert!(xml.contains(&format!(">{escaped}</label>")), "{escaped}");
    assert!(!xml.contains(" < ") && !xml.contains(" && "), "unescaped text in the document");
    assert!(guards.iter().any(|g| g == "t_env > 0"), "{guards:?}");
}

/// A hand-made network with every feature the printer renders: urgent and
/// committed locations, invariants, integer guards against constants and
/// variables, Boolean literals, all update operators, binary and broadcast
/// channels, a self-loop and parallel edges.
fn feature_network() -> Nta {
    let loc = |name: &str, kind, invariant: Vec<ClockConstraint>| Location {
        name: name.into(),
        kind,
        invariant,
        node: None,
        role: LocationRole::Other,
    };
    let x = ClockId(0);
    let (m, k, b) = (VarId(0), VarId(1), VarId(2));
    let (obs, go) = (ChannelId(0), ChannelId(1));
    let edge = |s: u32, t: u32, guard: Vec<Constraint>, sync, updates| Edge {
        source: LocationId(s),
        target: LocationId(t),
        guard: Guard::from(guard),
        sync,
        updates,
    };
    let a = Template {
        name: "T_a".into(),
        locations: vec![
            loc("start", LocationKind::Normal, vec![ClockConstraint { clock: x, op: CmpOp::Le, bound: 4 }]),
            loc("hurry", LocationKind::Urgent, vec![]),
            loc("now", LocationKind::Committed, vec![]),
            loc("success", LocationKind::Normal, vec![]),
            loc("failure", LocationKind::Normal, vec![]),
        ],
        initial: LocationId(0),
        edges: vec![
            edge(
                0,
                1,
                vec![Constraint::Clock(ClockConstraint { clock: x, op: CmpOp::Ge, bound: 2 })],
                Some(Sync::send(go)),
                vec![Update::ResetClock(x)],
            ),
            edge(
                1,
                2,
                vec![Constraint::Int { var: m, op: CmpOp::Ne, rhs: tbt_core::automata::IntTerm::Var(k) }],
                None,
                vec![
                    Update::Int { var: m, op: tbt_core::automata::AssignOp::Add, value: 1 },
                    Update::Int { var: k, op: tbt_core::automata::AssignOp::Sub, value: 2 },
                ],
            ),
            edge(2, 3, vec![Constraint::Bool { var: b, value: true }], None, vec![]),
            edge(
                2,
                4,
                vec![Constraint::Bool { var: b, value: false }],
                None,
                vec![Update::Bool { var: b, value: true }],
            ),
            edge(
                2,
                4,
                vec![Constraint::Int { var: m, op: CmpOp::Eq, rhs: tbt_core::automata::IntTerm::Const(3) }],
                None,
                vec![],
            ),
            edge(
                0,
                0,
                vec![],
                Some(Sync::receive(obs)),
                vec![Update::Int { var: m, op: tbt_core::automata::AssignOp::Set, value: 0 }],
            ),
        ],
        node: None,
    };
    let env = Template {
        name: "Env".into(),
        locations: vec![loc("ready", LocationKind::Normal, vec![])],
        initial: LocationId(0),
        edges: vec![
            edge(0, 0, vec![], Some(Sync::send(obs)), vec![]),
            edge(0, 0, vec![], Some(Sync::receive(go)), vec![]),
        ],
        node: None,
    };
    Nta {
        time_unit: 0.5,
        clocks: vec![Clock { name: "x".into() }],
        vars: vec![
            Var { name: "m".into(), kind: VarKind::Int { min: -3, max: 3, init: 0 } },
            Var { name: "k".into(), kind: VarKind::Int { min: -3, max: 3, init: 1 } },
            Var { name: "b".into(), kind: VarKind::Bool { init: true } },
            Var { name: "fin".into(), kind: VarKind::Bool { init: false } },
        ],
        channels: vec![
            Channel { name: "obs".into(), kind: ChannelKind::Broadcast },
            Channel { name: "go".into(), kind: ChannelKind::Binary },
            Channel { name: "close".into(), kind: ChannelKind::Broadcast },
        ],
        templates: vec![a, env],
        system: vec![
            Process { name: "a".into(), template: TemplateId(0) },
            Process { name: "env".into(), template: TemplateId(1) },
        ],
        interface: Interface {
            observe: obs,
            props: vec![b],
            root: TemplateId(0),
            success: LocationId(3),
            failure: LocationId(4),
            environment: Some(TemplateId(1)),
            close: ChannelId(2),
            finished: VarId(3),
        },
    }
}

#[test]
fn every_feature_reads_back() {
    let nta = feature_network();
    assert_eq!(nta.validate(), Ok(()));
    let xml = uppaal::to_xml(&nta).unwrap();
    check_document(&xml, &nta);
    let (_, root) = read(&xml);
    let decl = &root.one("declaration").text;
    for line in
        ["clock x;", "int[-3,3] m = 0;", "int[-3,3] k = 1;", "bool b = true;", "broadcast chan obs;", "chan go;"]
    {
        assert!(decl.lines().any(|l| l == line), "missing `{line}` in\n{decl}");
    }
    assert!(decl.contains("one tick is 0.5 time unit(s)"), "{decl}");
    let labels: Vec<(String, String)> = root
        .all("template")
        .flat_map(|t| t.all("transition").chain(t.all("location")))
        .flat_map(|t| t.all("label"))
        .map(|l| (l.attr("kind").unwrap().to_string(), l.text.clone()))
        .collect();
    let has = |kind: &str, text: &str| labels.iter().any(|(k, t)| k == kind && t == text);
    assert!(has("invariant", "x <= 4"), "{labels:?}");
    assert!(has("guard", "x >= 2"));
    assert!(has("synchronisation", "go!") && has("synchronisation", "go?"));
    assert!(has("synchronisation", "obs!") && has("synchronisation", "obs?"));
    assert!(has("assignment", "x = 0"));
    assert!(has("guard", "m != k"));
    assert!(has("assignment", "m += 1, k -= 2"));
    assert!(has("guard", "b") && has("guard", "!b") && has("guard", "m == 3"));
    assert!(has("assignment", "b = true") && has("assignment", "m = 0"));
}

#[test]
fn reserved_and_clashing_names_are_renamed_consistently() {
    // A proposition named like an UPPAAL keyword, and a location named like
    // a global variable (which would shadow it in its template).
    let mut nta = feature_network();
    nta.vars[2].name = "sqrt".into();
    nta.templates[0].locations[1].name = "m".into();
    let xml = uppaal::to_xml(&nta).unwrap();
    let (_, root) = read(&xml);
    let decl = &root.one("declaration").text;
    assert!(decl.lines().any(|l| l == "bool sqrt_2 = true;"), "{decl}");
    let t = root.all("template").next().unwrap();
    let names: Vec<&str> = t.all("location").map(|l| l.one("name").text.as_str()).collect();
    assert_eq!(names, ["start", "m_2", "now", "success", "failure"]);
    let guards: Vec<&str> = t
        .all("transition")
        .flat_map(|t| t.all("label"))
        .filter(|l| l.attr("kind") == Some("guard"))
        .map(|l| l.text.as_str())
        .collect();
    assert!(guards.contains(&"sqrt_2") && guards.contains(&"!sqrt_2"), "{guards:?}");
}

#[test]
fn inconsistent_networks_are_refused() {
    let mut nta = feature_network();
    nta.templates[0].edges[0].target = LocationId(99);
    assert!(matches!(uppaal::to_xml(&nta), Err(tbt_uppaal::ExportError::Invalid(_))));
}

#[test]
fn names_that_a_target_reserves_are_renamed_by_its_printer() {
    use tbt_core::{Formula, Node, Tree};
    // Keywords of UPPAAL (a built-in function, a declaration keyword, a
    // one-letter token of the query language) and of TChecker.
    let words = ["sqrt", "guard", "A", "then", "nop", "location"];
    let leaf = |w: &str| Node::action(Formula::eventually(0.0, 2.0, Formula::prop(w)).unwrap()).label(w);
    let tree = Tree::new(Node::sequence(words.iter().map(|w| leaf(w))).label("int")).unwrap();
    let nta = tbt_uppaal::network(&tree, Some(1.0)).unwrap();
    assert!(nta.vars.iter().any(|v| v.name == "sqrt"), "the network keeps the names");
    let xml = uppaal::to_xml(&nta).unwrap();
    let (_, root) = read(&xml);
    let decl = &root.one("declaration").text;
    for w in words {
        assert!(decl.lines().any(|l| l == format!("bool {w}_2 = false;")), "{w}: {decl}");
    }
    assert!(root.one("system").text.contains("int_2 = T_int();"), "{}", root.one("system").text);
    let tck = tbt_uppaal::tchecker::to_tck(&nta, "keywords").unwrap();
    // TChecker reserves `then`, `nop` and `location`, not UPPAAL's words.
    for w in ["then", "nop", "location", "int"] {
        assert!(tck.contains(&format!(":{w}_2\n")), "{w}: {tck}");
    }
    for w in ["sqrt", "guard", "A"] {
        assert!(tck.contains(&format!("int:1:0:1:0:{w}\n")), "{w}: {tck}");
    }
}
