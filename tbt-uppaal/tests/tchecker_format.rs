//! The TChecker output: every exported file declares what it uses before it
//! uses it, and the encoding of channels, locations and updates is the one
//! the module documents.

mod common;

use std::collections::{HashMap, HashSet};

use tbt_core::automata::{
    AssignOp, Channel, ChannelId, ChannelKind, Clock, ClockConstraint, ClockId, CmpOp, Constraint, Edge, Guard,
    Interface, Location, LocationId, LocationKind, LocationRole, Nta, Process, Sync, Template, TemplateId, Update, Var,
    VarId, VarKind,
};
use tbt_uppaal::{ExportError, network, tchecker};

/// What a `.tck` file declares, checked line by line in order.
#[derive(Default)]
struct Declared {
    events: HashSet<String>,
    processes: Vec<String>,
    locations: HashMap<String, HashSet<String>>,
    initial: HashMap<String, usize>,
    labels: Vec<(String, String, String)>,
    edges: Vec<(String, String, String, String, String)>,
    syncs: Vec<Vec<(String, String, bool)>>,
    vars: HashSet<String>,
}

/// Splits `{a:b : c:d}` into `[("a", "b"), ("c", "d")]`.
fn attributes(s: &str) -> Vec<(String, String)> {
    let inner = s.strip_prefix('{').and_then(|s| s.strip_suffix('}')).expect("attributes in braces");
    if inner.is_empty() {
        return vec![];
    }
    inner
        .split(" : ")
        .map(|kv| {
            let (k, v) = kv.split_once(':').expect("key:value");
            (k.to_string(), v.to_string())
        })
        .collect()
}

fn check_file(tck: &str) -> Declared {
    let mut d = Declared::default();
    let mut lines = tck.lines().filter(|l| !l.is_empty() && !l.starts_with('#'));
    assert!(lines.next().expect("a system line").starts_with("system:"), "system first");
    for line in lines {
        let (head, rest) = line.split_once(':').expect("a declaration");
        match head {
            "event" => assert!(d.events.insert(rest.to_string()), "event {rest} twice"),
            "clock" | "int" => {
                let name = rest.rsplit(':').next().unwrap().to_string();
                assert!(d.vars.insert(name), "{line}: declared twice");
            }
            "process" => {
                assert!(!d.processes.contains(&rest.to_string()));
                d.processes.push(rest.to_string());
                d.locations.insert(rest.to_string(), HashSet::new());
            }
            "location" => {
                let (p, rest) = rest.split_once(':').unwrap();
                let brace = rest.find('{').expect("location attributes");
                let (name, attrs) = rest.split_at(brace);
                let locs = d.locations.get_mut(p).unwrap_or_else(|| panic!("{line}: undeclared process"));
                assert!(locs.insert(name.to_string()), "{line}: location twice");
                for (k, v) in attributes(attrs) {
                    match k.as_str() {
                        "initial" => *d.initial.entry(p.to_string()).or_default() += 1,
                        "labels" => d.labels.push((p.to_string(), name.to_string(), v)),
                        "committed" | "urgent" => assert!(v.is_empty()),
                        "invariant" => assert!(!v.is_empty()),
                        other => panic!("{line}: unknown attribute {other}"),
                    }
                }
            }
            "edge" => {
                let brace = rest.find('{').expect("edge attributes");
                let (fields, attrs) = rest.split_at(brace);
                let f: Vec<&str> = fields.split(':').collect();
                assert_eq!(f.len(), 4, "{line}");
                let locs = d.locations.get(f[0]).unwrap_or_else(|| panic!("{line}: undeclared process"));
                assert!(locs.contains(f[1]) && locs.contains(f[2]), "{line}: undeclared location");
                assert!(d.events.contains(f[3]), "{line}: undeclared event");
                for (k, v) in attributes(attrs) {
                    assert!(k == "provided" || k == "do", "{line}: unknown attribute {k}");
                    assert!(!v.is_empty() && !v.contains(' ') && !v.contains('@'), "{line}");
                }
                d.edges.push((f[0].into(), f[1].into(), f[2].into(), f[3].into(), attrs.into()));
            }
            "sync" => {
                let mut seen = HashSet::new();
                let constraints: Vec<(String, String, bool)> = rest
                    .split(':')
                    .map(|c| {
                        let (p, e) = c.split_once('@').expect("process@event");
                        let (e, weak) = e.strip_suffix('?').map_or((e, false), |e| (e, true));
                        assert!(d.processes.iter().any(|q| q == p), "{line}: undeclared process {p}");
                        assert!(d.events.contains(e), "{line}: undeclared event {e}");
                        assert!(seen.insert(p.to_string()), "{line}: process {p} twice");
                        (p.to_string(), e.to_string(), weak)
                    })
                    .collect();
                assert!(constraints.len() >= 2, "{line}: a sync needs two constraints");
                d.syncs.push(constraints);
            }
            other => panic!("{line}: unknown declaration {other}"),
        }
    }
    for p in &d.processes {
        assert_eq!(d.initial.get(p), Some(&1), "process {p} needs one initial location");
    }
    d
}

#[test]
fn every_export_is_declared_before_use() {
    let mut trees = vec![("mission", common::mobile_robot())];
    trees.extend(common::node_kinds());
    for (name, tree) in trees {
        let nta = network(&tree, Some(1.0)).unwrap();
        let tck = tchecker::to_tck(&nta, name).unwrap();
        let d = check_file(&tck);
        assert_eq!(d.processes.len(), nta.system.len());
        // The root's verdict locations carry the labels.
        let root = &nta.system.iter().find(|p| p.template == nta.interface.root).unwrap().name;
        let rt = nta.template(nta.interface.root);
        let mut labels = d.labels.clone();
        labels.sort();
        let mut expected = vec![
            (root.clone(), rt.location(nta.interface.success).name.clone(), "success".to_string()),
            (root.clone(), rt.location(nta.interface.failure).name.clone(), "failure".to_string()),
        ];
        expected.sort();
        assert_eq!(labels, expected, "{name}");
        // Every edge of the network is written, except the receptions of the
        // end of the trace, which this environment never announces.
        let close = &nta.channel(nta.interface.close).name;
        let never: Vec<&str> = tck.lines().filter(|l| l.starts_with("# never taken")).collect();
        assert!(never.iter().all(|l| l.contains(&format!(":{close}_recv{{"))), "{name}: {never:?}");
        assert_eq!(d.edges.len() + never.len(), nta.size().1, "{name}");
        // Observations: the environment's send is synchronised with every
        // other process that receives them, weakly.
        let obs = d.syncs.iter().find(|s| s[0].1 == "obs_send").expect("an observation sync");
        assert_eq!(obs[0].0, "env");
        assert!(!obs[0].2 && obs[1..].iter().all(|c| c.2 && c.1 == "obs_recv"), "{name}");
    }
}

fn loc(name: &str, kind: LocationKind) -> Location {
    Location { name: name.into(), kind, invariant: vec![], node: None, role: LocationRole::Other }
}

fn edge(s: u32, t: u32, guard: Vec<Constraint>, sync: Option<Sync>, updates: Vec<Update>) -> Edge {
    Edge { source: LocationId(s), target: LocationId(t), guard: Guard::from(guard), sync, updates }
}

/// Three processes `a`, `b`, `c` over a binary channel `h`, a broadcast
/// channel `bc`, and a broadcast `obs` that only `c` receives (nobody sends).
fn channels_network() -> Nta {
    let two = |name: &str, edges: Vec<Edge>| Template {
        name: name.into(),
        locations: vec![loc("l0", LocationKind::Normal), loc("l1", LocationKind::Committed)],
        initial: LocationId(0),
        edges,
        node: None,
    };
    let (h, bc, obs) = (ChannelId(0), ChannelId(1), ChannelId(2));
    let v = VarId(0);
    let x = ClockId(0);
    let a = two(
        "T_a",
        vec![
            edge(
                0,
                1,
                vec![Constraint::Clock(ClockConstraint { clock: x, op: CmpOp::Gt, bound: 1 })],
                Some(Sync::send(h)),
                vec![Update::Int { var: v, op: AssignOp::Add, value: -2 }],
            ),
            edge(1, 0, vec![], Some(Sync::send(bc)), vec![Update::ResetClock(x)]),
        ],
    );
    let b = two(
        "T_b",
        vec![
            edge(
                0,
                1,
                vec![Constraint::Int { var: v, op: CmpOp::Le, rhs: tbt_core::automata::IntTerm::Const(3) }],
                Some(Sync::receive(h)),
                vec![],
            ),
            edge(1, 0, vec![], Some(Sync::receive(bc)), vec![Update::Int { var: v, op: AssignOp::Sub, value: -1 }]),
        ],
    );
    let c = two(
        "T_c",
        vec![
            edge(0, 1, vec![], Some(Sync::receive(h)), vec![]),
            edge(0, 0, vec![], Some(Sync::receive(obs)), vec![]),
            edge(1, 0, vec![], Some(Sync::receive(bc)), vec![]),
        ],
    );
    Nta {
        time_unit: 1.0,
        clocks: vec![Clock { name: "x".into() }],
        vars: vec![
            Var { name: "v".into(), kind: VarKind::Int { min: -5, max: 5, init: 0 } },
            Var { name: "fin".into(), kind: VarKind::Bool { init: false } },
        ],
        channels: vec![
            Channel { name: "h".into(), kind: ChannelKind::Binary },
            Channel { name: "bc".into(), kind: ChannelKind::Broadcast },
            Channel { name: "obs".into(), kind: ChannelKind::Broadcast },
            Channel { name: "close".into(), kind: ChannelKind::Broadcast },
        ],
        templates: vec![a, b, c],
        system: vec![
            Process { name: "a".into(), template: TemplateId(0) },
            Process { name: "b".into(), template: TemplateId(1) },
            Process { name: "c".into(), template: TemplateId(2) },
        ],
        interface: Interface {
            observe: obs,
            props: vec![],
            root: TemplateId(0),
            success: LocationId(0),
            failure: LocationId(1),
            environment: None,
            close: ChannelId(3),
            finished: VarId(1),
        },
    }
}

#[test]
fn channels_become_events_and_sync_vectors() {
    let nta = channels_network();
    assert_eq!(nta.validate(), Ok(()));
    let tck = tchecker::to_tck(&nta, "chans").unwrap();
    let d = check_file(&tck);
    let syncs: Vec<&str> = tck.lines().filter(|l| l.starts_with("sync:")).collect();
    // Binary: one handshake per sender and other receiver. Broadcast: the
    // sender strongly, every other receiver weakly. `obs` has no sender.
    assert_eq!(syncs, ["sync:a@h_send:b@h_recv", "sync:a@h_send:c@h_recv", "sync:a@bc_send:b@bc_recv?:c@bc_recv?"]);
    assert!(tck.contains("edge:a:l0:l1:h_send{provided:x>1 : do:v=v-2}\n"), "{tck}");
    assert!(tck.contains("edge:b:l0:l1:h_recv{provided:v<=3}\n"), "{tck}");
    assert!(tck.contains("edge:b:l1:l0:bc_recv{do:v=v+1}\n"), "{tck}");
    assert!(tck.contains("edge:a:l1:l0:bc_send{do:x=0}\n"), "{tck}");
    assert!(tck.contains("location:a:l0{initial: : labels:success}\n"), "{tck}");
    assert!(tck.contains("location:a:l1{committed: : labels:failure}\n"), "{tck}");
    assert!(
        tck.contains("int:1:-5:5:0:v\n") && tck.contains("int:1:0:1:0:fin\n") && tck.contains("clock:1:x\n"),
        "{tck}"
    );
    // A receiver of a channel nobody sends on can never move: a comment, not
    // an asynchronous edge.
    assert!(tck.contains("# never taken (no process to synchronise with): edge:c:l0:l0:obs_recv{}\n"), "{tck}");
    assert_eq!(d.edges.len(), 6);
    assert!(!d.events.contains("obs_send"));
}

#[test]
fn guarded_broadcast_receivers_are_refused() {
    let mut nta = channels_network();
    nta.templates[2].edges[2].guard = Guard::new([Constraint::Bool { var: VarId(1), value: true }]);
    assert_eq!(nta.validate(), Ok(()));
    let e = tchecker::to_tck(&nta, "chans").unwrap_err();
    assert!(matches!(&e, ExportError::Unsupported { format: "TChecker", .. }), "{e:?}");
    assert!(e.to_string().contains("broadcast channel `bc`"), "{e}");
}

#[test]
fn update_order_that_tchecker_would_change_is_refused() {
    // `b` sends on `bc` and sets v; `a` (earlier in process order) receives
    // and sets v too: UPPAAL applies b's update first, TChecker a's.
    let mut nta = channels_network();
    let v = VarId(0);
    nta.templates[0].edges[1].sync = Some(Sync::receive(ChannelId(1)));
    nta.templates[0].edges[1].updates = vec![Update::Int { var: v, op: AssignOp::Set, value: 1 }];
    nta.templates[1].edges[1].sync = Some(Sync::send(ChannelId(1)));
    nta.templates[1].edges[1].updates = vec![Update::Int { var: v, op: AssignOp::Set, value: 2 }];
    let e = tchecker::to_tck(&nta, "chans").unwrap_err();
    assert!(e.to_string().contains("both write `v`"), "{e}");
    // Increments commute: no error.
    nta.templates[0].edges[1].updates = vec![Update::Int { var: v, op: AssignOp::Add, value: 1 }];
    nta.templates[1].edges[1].updates = vec![Update::Int { var: v, op: AssignOp::Sub, value: 2 }];
    assert!(tchecker::to_tck(&nta, "chans").is_ok());
}

#[test]
fn bad_system_names_and_reserved_words() {
    let nta = channels_network();
    assert!(matches!(tchecker::to_tck(&nta, "my system"), Err(ExportError::Name { .. })));
    assert!(matches!(tchecker::to_tck(&nta, "process"), Err(ExportError::Name { .. })));
    let mut nta = channels_network();
    nta.vars[0].name = "sync".into();
    let tck = tchecker::to_tck(&nta, "chans").unwrap();
    assert!(tck.contains("int:1:-5:5:0:sync_2\n") && tck.contains("do:sync_2=sync_2-2"), "{tck}");
}
