//! The JSON interchange formats (INTERCHANGE.md): every form, the error
//! messages, and round trips of random formulas, trees, traces and statuses.

use proptest::prelude::*;
use serde_json::{Value, json};
use tbt_core::interchange::{self, JsonError, JsonErrorKind, ReplayCase, ReplayOutcome, StatusEntry};
use tbt_core::replay::{Engine, ReplayError, record, replay};
use tbt_core::{
    Formula, IntervalError, Node, NodeId, NodeStatus, Observation, ObservationError, Snapshot, Ternary, Tree,
    TreeErrorKind, Verdict,
};

fn p(n: &str) -> Formula {
    Formula::prop(n)
}

fn formula(v: Value) -> Formula {
    interchange::formula_from_json(&v).unwrap_or_else(|e| panic!("{v}: {e}"))
}

fn formula_err(v: Value) -> JsonError {
    interchange::formula_from_json(&v).expect_err(&v.to_string())
}

fn tree(v: Value) -> Tree {
    interchange::tree_from_json(&v).unwrap_or_else(|e| panic!("{v}: {e}"))
}

fn tree_err(v: Value) -> JsonError {
    interchange::tree_from_json(&v).expect_err(&v.to_string())
}

fn to_value<T: serde::Serialize>(x: &T) -> Value {
    serde_json::to_value(x).unwrap()
}

// ---------------------------------------------------------------------------
// Formulas, form by form

#[test]
fn formula_forms_read() {
    assert_eq!(formula(json!(true)), Formula::True);
    assert_eq!(formula(json!(false)), Formula::False);
    assert_eq!(formula(json!({"p": "at_a"})), p("at_a"));
    assert_eq!(formula(json!({"not": {"p": "a"}})), p("a").not());
    assert_eq!(formula(json!({"and": [{"p": "a"}]})), Formula::And(vec![p("a")]));
    assert_eq!(
        formula(json!({"and": [{"p": "a"}, true, {"p": "b"}]})),
        Formula::And(vec![p("a"), Formula::True, p("b")])
    );
    assert_eq!(formula(json!({"or": [{"p": "a"}, false]})), p("a").or(Formula::False));
    assert_eq!(formula(json!({"implies": [{"p": "a"}, {"p": "b"}]})), p("a").implies(p("b")));
    assert_eq!(
        formula(json!({"ev": {"a": 0, "b": 3, "f": {"p": "p"}}})),
        Formula::eventually(0.0, 3.0, p("p")).unwrap()
    );
    assert_eq!(
        formula(json!({"alw": {"a": 1.5, "b": 3.25, "f": {"p": "p"}}})),
        Formula::always(1.5, 3.25, p("p")).unwrap()
    );
    assert_eq!(
        formula(json!({"until": {"a": 0, "b": 5, "l": {"p": "p"}, "r": {"p": "q"}}})),
        Formula::until(p("p"), 0.0, 5.0, p("q")).unwrap()
    );
}

#[test]
fn formula_forms_write() {
    let ev = Formula::eventually(0.0, 3.0, p("p")).unwrap();
    assert_eq!(to_value(&ev), json!({"ev": {"a": 0.0, "b": 3.0, "f": {"p": "p"}}}));
    // Key order of the body is the spec's: a, b, f / a, b, l, r.
    assert_eq!(serde_json::to_string(&ev).unwrap(), r#"{"ev":{"a":0.0,"b":3.0,"f":{"p":"p"}}}"#);
    let u = Formula::until(p("p"), 0.5, 5.0, p("q")).unwrap();
    assert_eq!(serde_json::to_string(&u).unwrap(), r#"{"until":{"a":0.5,"b":5.0,"l":{"p":"p"},"r":{"p":"q"}}}"#);
    assert_eq!(serde_json::to_string(&p("a").implies(Formula::True)).unwrap(), r#"{"implies":[{"p":"a"},true]}"#);
    assert_eq!(serde_json::to_string(&p("a").not()).unwrap(), r#"{"not":{"p":"a"}}"#);
    assert_eq!(serde_json::to_string(&p("a").or(p("b"))).unwrap(), r#"{"or":[{"p":"a"},{"p":"b"}]}"#);
    // The empty conjunction and disjunction are written as their meaning.
    assert_eq!(to_value(&Formula::And(vec![])), json!(true));
    assert_eq!(to_value(&Formula::Or(vec![])), json!(false));
}

#[test]
fn formula_errors_say_where_and_why() {
    let e = formula_err(json!({"and": []}));
    assert_eq!(e.kind, JsonErrorKind::NoOperands("and"));
    assert_eq!(e.to_string(), "at /and: `and` needs at least one operand");

    let e = formula_err(json!({"or": [{"p": "a"}, {"ev": {"a": 0, "b": 0, "f": true}}]}));
    assert_eq!(e.pointer, "/or/1/ev/b");
    assert_eq!(e.kind, JsonErrorKind::Interval { bound: "b", a: 0.0, b: 0.0, error: IntervalError::Empty });
    assert!(e.to_string().starts_with("at /or/1/ev/b: bad bound `b` of the interval [0, 0]: interval is empty"), "{e}");

    let e = formula_err(json!({"alw": {"a": -1, "b": 2, "f": true}}));
    assert_eq!(e.pointer, "/alw/a");
    assert!(matches!(e.kind, JsonErrorKind::Interval { bound: "a", error: IntervalError::Negative, .. }));

    let e = formula_err(json!({"until": {"a": 4, "b": 2, "l": true, "r": true}}));
    assert_eq!(e.pointer, "/until/b");
    assert!(matches!(e.kind, JsonErrorKind::Interval { bound: "b", error: IntervalError::Reversed, .. }));

    let e = formula_err(json!({"implies": [true]}));
    assert_eq!(e.kind, JsonErrorKind::ImpliesArity(1));

    let e = formula_err(json!({"eventually": {"a": 0, "b": 1, "f": true}}));
    assert!(matches!(&e.kind, JsonErrorKind::UnknownKey { key, .. } if key == "eventually"));
    assert!(e.to_string().contains("unknown key `eventually` in a formula"), "{e}");

    let e = formula_err(json!({"ev": {"a": 0, "b": 1}}));
    assert_eq!((e.pointer.as_str(), &e.kind), ("/ev", &JsonErrorKind::MissingKey("f")));

    let e = formula_err(json!({"ev": {"a": 0, "b": 1, "f": true, "g": true}}));
    assert!(matches!(&e.kind, JsonErrorKind::UnknownKey { key, .. } if key == "g"));

    let e = formula_err(json!({"ev": {"a": "0", "b": 1, "f": true}}));
    assert_eq!(e.to_string(), "at /ev/a: expected a number, found the string \"0\"");

    let e = formula_err(json!({"p": "a", "not": true}));
    assert!(matches!(e.kind, JsonErrorKind::SeveralKinds { .. }), "{e}");
    let e = formula_err(json!({}));
    assert!(matches!(e.kind, JsonErrorKind::MissingKind { .. }), "{e}");
    assert_eq!(formula_err(json!({"p": ""})).kind, JsonErrorKind::EmptyName);
    assert_eq!(formula_err(json!({"p": 3})).pointer, "/p");
    let e = formula_err(json!("a"));
    assert_eq!(e.to_string(), "expected a formula (true, false or an object), found the string \"a\"");
    assert!(matches!(interchange::parse_formula("{").unwrap_err().kind, JsonErrorKind::Syntax(_)));
}

#[test]
fn pointers_escape_keys() {
    // A proposition value that is not a string, under an escaped key.
    let e = interchange::parse_trace(r#"[{"t": 0, "props": {"a/b~": 1}}]"#).unwrap_err();
    assert_eq!(e.pointer, "/0/props/a~1b~0");
}

#[test]
fn serde_deserialize_uses_the_same_reader() {
    let f: Formula = serde_json::from_str(r#"{"not": {"p": "a"}}"#).unwrap();
    assert_eq!(f, p("a").not());
    let e = serde_json::from_str::<Formula>(r#"{"and": []}"#).unwrap_err();
    assert!(e.to_string().contains("`and` needs at least one operand"), "{e}");
    let e =
        serde_json::from_str::<Tree>(r#"{"seq": [{"cond": {"ev": {"a": 0, "b": 1, "f": {"p": "a"}}}}]}"#).unwrap_err();
    assert!(e.to_string().contains("node 1 at /seq/0: condition"), "{e}");
}

// ---------------------------------------------------------------------------
// Decimal numbers

#[test]
fn decimal_bounds_are_the_nearest_double() {
    for s in ["0.1", "2.5e-3", "1.7976931348623157e308", "5e-324", "0.30000000000000004", "123456789012345678901234"] {
        let f = interchange::parse_formula(&format!(r#"{{"ev": {{"a": 0, "b": {s}, "f": true}}}}"#)).unwrap();
        let Formula::Eventually(i, _) = f else { panic!("{s}") };
        assert_eq!(i.hi(), s.parse::<f64>().unwrap(), "{s}");
    }
}

proptest! {
    #[test]
    fn random_decimals_parse_correctly_rounded(
        int in "[1-9][0-9]{0,9}",
        frac in "[0-9]{0,25}",
        exp in -280i32..280,
    ) {
        let s = format!("{int}.{frac}e{exp}").replace(".e", "e");
        let json = format!(r#"[{{"t": {s}, "props": {{}}}}]"#);
        let trace = interchange::parse_trace(&json).unwrap();
        prop_assert_eq!(trace[0].t.to_bits(), s.parse::<f64>().unwrap().to_bits(), "{}", s);
    }
}

// ---------------------------------------------------------------------------
// Trees, form by form

fn ev(a: f64, b: f64, x: &str) -> Formula {
    Formula::eventually(a, b, p(x)).unwrap()
}

#[test]
fn tree_forms_read_and_write() {
    let cases: Vec<(Value, Node)> = vec![
        (json!({"action": {"p": "a"}}), Node::action(p("a"))),
        (json!({"cond": {"not": {"p": "c"}}}), Node::condition(p("c").not())),
        (json!({"seq": [{"cond": true}, {"cond": false}]}), {
            Node::sequence([Node::condition(Formula::True), Node::condition(Formula::False)])
        }),
        (json!({"sel": [{"cond": true}]}), Node::selector([Node::condition(Formula::True)])),
        (
            json!({"par": {"m": 2, "k": 1, "children": [{"cond": true}, {"cond": true}]}}),
            Node::parallel(2, 1, [Node::condition(Formula::True), Node::condition(Formula::True)]),
        ),
        (json!({"not": {"cond": true}}), Node::invert(Node::condition(Formula::True))),
        (json!({"timeout": {"b": 2.5, "child": {"cond": true}}}), Node::timeout(2.5, Node::condition(Formula::True))),
        (json!({"retry": {"n": 3, "child": {"cond": true}}}), Node::retry(3, Node::condition(Formula::True))),
        (json!({"repeat": {"n": 2, "child": {"cond": true}}}), Node::repeat(2, Node::condition(Formula::True))),
        (json!({"label": "x", "cond": true}), Node::condition(Formula::True).label("x")),
    ];
    for (json, node) in cases {
        assert_eq!(interchange::node_from_json(&json).unwrap(), node, "{json}");
        let t = tree(json.clone());
        assert_eq!(t.root(), node, "{json}");
        // Written back: the same JSON (integers read back as the same doubles).
        let back = to_value(&t);
        assert_eq!(tree(back), t, "{json}");
        assert_eq!(to_value(&node), to_value(&t));
    }
    // The label comes first.
    let s = serde_json::to_string(&Node::action(p("a")).label("go")).unwrap();
    assert_eq!(s, r#"{"label":"go","action":{"p":"a"}}"#);
    let s = serde_json::to_string(&Node::timeout(2.0, Node::retry(3, Node::action(p("a"))))).unwrap();
    assert_eq!(s, r#"{"timeout":{"b":2.0,"child":{"retry":{"n":3,"child":{"action":{"p":"a"}}}}}}"#);
    let s = serde_json::to_string(&Node::parallel(1, 1, [Node::action(p("a"))])).unwrap();
    assert_eq!(s, r#"{"par":{"m":1,"k":1,"children":[{"action":{"p":"a"}}]}}"#);
}

#[test]
fn nodes_that_cannot_be_written_are_errors() {
    let mut n = Node::invert(Node::action(p("a")));
    n.children.clear();
    let e = serde_json::to_string(&n).unwrap_err();
    assert!(e.to_string().contains("`invert` node must have 1 child(ren), found 0"), "{e}");
    // Empty composites can be written (and are refused when read as a tree).
    assert_eq!(to_value(&Node::sequence([])), json!({"seq": []}));
}

#[test]
fn tree_errors_name_node_pointer_and_rule() {
    // Validation errors of Tree::new, located by pre-order index and pointer.
    let e = tree_err(json!({"seq": [{"cond": true}, {"par": {"m": 3, "k": 1, "children": [{"cond": true}]}}]}));
    assert_eq!((e.node, e.pointer.as_str()), (Some(NodeId(2)), "/seq/1"));
    assert_eq!(e.kind, JsonErrorKind::Tree(TreeErrorKind::SuccessThreshold { m: 3, n: 1 }));
    assert!(e.to_string().starts_with("node 2 at /seq/1: parallel success threshold M = 3"), "{e}");

    let e = tree_err(json!({"par": {"m": 2, "k": 2, "children": [{"cond": true}, {"cond": true}]}}));
    assert_eq!(e.kind, JsonErrorKind::Tree(TreeErrorKind::FailureThreshold { k: 2, max: 1, n: 2, m: 2 }));

    let e = tree_err(json!({"sel": [{"cond": true}, {"label": "s", "seq": []}]}));
    assert_eq!((e.node, e.label.as_deref()), (Some(NodeId(2)), Some("s")));
    assert_eq!(e.to_string(), "node 2 (`s`) at /sel/1: sequence has no children (expected at least one)");

    let e = tree_err(json!({"not": {"cond": {"alw": {"a": 0, "b": 1, "f": {"p": "a"}}}}}));
    assert_eq!((e.node, e.pointer.as_str()), (Some(NodeId(1)), "/not"));
    assert!(matches!(e.kind, JsonErrorKind::Tree(TreeErrorKind::TemporalCondition { .. })));

    let e = tree_err(json!({"timeout": {"b": 0, "child": {"cond": true}}}));
    assert_eq!(e.kind, JsonErrorKind::Tree(TreeErrorKind::TimeoutBound(0.0)));
    let e = tree_err(json!({"retry": {"n": 0, "child": {"cond": true}}}));
    assert_eq!(e.kind, JsonErrorKind::Tree(TreeErrorKind::ZeroCount("retry")));
    let e = tree_err(json!({"seq": [{"label": "x", "cond": true}, {"label": "x", "cond": true}]}));
    assert_eq!(e.node, Some(NodeId(2)));
    assert!(matches!(e.kind, JsonErrorKind::Tree(TreeErrorKind::DuplicateLabel { first: 1, .. })));

    // Bad intervals inside a tree: node, pointer to the bound, and why.
    let e = tree_err(json!({"seq": [
        {"action": {"p": "a"}},
        {"label": "w", "action": {"and": [{"p": "a"}, {"ev": {"a": 3, "b": 1, "f": {"p": "b"}}}]}}
    ]}));
    assert_eq!((e.node, e.label.as_deref()), (Some(NodeId(2)), Some("w")));
    assert_eq!(e.pointer, "/seq/1/action/and/1/ev/b");
    assert_eq!(
        e.to_string(),
        "node 2 (`w`) at /seq/1/action/and/1/ev/b: bad bound `b` of the interval [3, 1]: \
         interval is reversed: a > b (expected 0 <= a < b < inf)"
    );

    // Structural errors: unknown keys, missing fields, wrong types.
    let e = tree_err(json!({"seq": [{"cond": true, "colour": "red"}]}));
    assert_eq!((e.node, e.pointer.as_str()), (Some(NodeId(1)), "/seq/0"));
    assert!(e.to_string().contains("unknown key `colour` in a tree node"), "{e}");
    let e = tree_err(json!({"par": {"m": 1, "children": [{"cond": true}]}}));
    assert_eq!((e.node, e.pointer.as_str(), &e.kind), (Some(NodeId(0)), "/par", &JsonErrorKind::MissingKey("k")));
    let e = tree_err(json!({"retry": {"n": 1.5, "child": {"cond": true}}}));
    assert_eq!(e.to_string(), "node 0 at /retry/n: expected a non-negative integer, found the number 1.5");
    let e = tree_err(json!({"timeout": {"b": 1, "kid": {"cond": true}}}));
    assert!(matches!(&e.kind, JsonErrorKind::UnknownKey { key, .. } if key == "kid"));
    let e = tree_err(json!({"label": 7, "cond": true}));
    assert_eq!(e.pointer, "/label");
    let e = tree_err(json!({"action": {"p": "a"}, "cond": {"p": "a"}}));
    assert!(matches!(e.kind, JsonErrorKind::SeveralKinds { .. }), "{e}");
    let e = tree_err(json!({"label": "only"}));
    assert!(matches!(e.kind, JsonErrorKind::MissingKind { .. }), "{e}");
    let e = tree_err(json!({"seq": {"cond": true}}));
    assert_eq!(e.to_string(), "node 0 at /seq: expected an array of tree nodes, found an object");
    let e = tree_err(json!([]));
    assert_eq!(e.node, Some(NodeId(0)));
}

fn wrap(key: &str, v: Value) -> Value {
    // Not `json!`, which would copy `v` recursively.
    let mut m = serde_json::Map::new();
    m.insert(key.to_string(), v);
    Value::Object(m)
}

#[test]
fn deep_values_are_refused_not_overflowing() {
    let mut v = json!({"p": "a"});
    for _ in 0..2_000 {
        v = wrap("not", v);
    }
    let e = interchange::formula_from_json(&v).unwrap_err();
    assert_eq!(e.kind, JsonErrorKind::TooDeep(interchange::MAX_NESTING));
    // Dropping a deep value recurses: keep it.
    std::mem::forget(v);
    let mut t = json!({"cond": true});
    for _ in 0..280 {
        t = wrap("not", t);
    }
    let e = interchange::tree_from_json(&t).unwrap_err();
    assert_eq!(e.node, Some(NodeId(256)));
    assert!(matches!(e.kind, JsonErrorKind::Tree(TreeErrorKind::TooDeep(_))), "{e}");
    // Text is limited by the JSON parser itself.
    let deep = format!("{}true{}", "{\"not\":".repeat(200), "}".repeat(200));
    assert!(matches!(interchange::parse_formula(&deep).unwrap_err().kind, JsonErrorKind::Syntax(_)));
}

// ---------------------------------------------------------------------------
// Traces, statuses, verdicts

#[test]
fn traces_read_and_errors() {
    let t =
        interchange::parse_trace(r#"[{"t": 0.5, "props": {"p": true, "q": false}}, {"t": 2, "props": {}}]"#).unwrap();
    assert_eq!(t.len(), 2);
    assert_eq!((t[0].t, t[0].props["p"], t[0].props["q"]), (0.5, true, false));
    assert_eq!(t[1].t, 2.0);
    let e = interchange::parse_trace(r#"[{"t": 0, "props": {}}, {"props": {}}]"#).unwrap_err();
    assert_eq!(e.to_string(), "at /1: missing key `t`");
    let e = interchange::parse_trace(r#"[{"t": 0, "props": {"p": "yes"}}]"#).unwrap_err();
    assert_eq!(e.to_string(), "at /0/props/p: expected true or false, found the string \"yes\"");
    let e = interchange::parse_trace(r#"[{"t": 0, "time": 1, "props": {}}]"#).unwrap_err();
    assert!(matches!(&e.kind, JsonErrorKind::UnknownKey { key, .. } if key == "time"));
    let e = interchange::parse_trace(r#"{"t": 0}"#).unwrap_err();
    assert!(matches!(e.kind, JsonErrorKind::Expected { .. }));
}

#[test]
fn statuses_have_the_spec_form() {
    let forms = [
        (NodeStatus::Idle, r#"{"node":0,"state":"idle"}"#),
        (NodeStatus::Running { since: 4 }, r#"{"node":0,"state":"running","since":4}"#),
        (
            NodeStatus::Done { value: Ternary::Failure, start: 1, at: 3 },
            r#"{"node":0,"state":"done","value":"F","start":1,"at":3}"#,
        ),
        (NodeStatus::Halted { start: 0, at: 2 }, r#"{"node":0,"state":"halted","start":0,"at":2}"#),
    ];
    for (status, text) in forms {
        let entry = StatusEntry { node: NodeId(0), status };
        assert_eq!(serde_json::to_string(&entry).unwrap(), text);
        assert_eq!(serde_json::from_str::<StatusEntry>(text).unwrap(), entry);
    }
    for bad in [
        r#"{"node":0,"state":"done","value":"R","start":1,"at":3}"#,
        r#"{"node":0,"state":"idle","since":1}"#,
        r#"{"node":0,"state":"running"}"#,
        r#"{"node":0,"state":"sleeping"}"#,
        r#"{"node":0,"state":"idle","extra":1}"#,
    ] {
        assert!(serde_json::from_str::<StatusEntry>(bad).is_err(), "{bad}");
    }
}

#[test]
fn verdicts_have_the_spec_form() {
    let v = Verdict { value: Ternary::Success, at: Some(2) };
    assert_eq!(serde_json::to_string(&v).unwrap(), r#"{"verdict":"S","at":2}"#);
    assert_eq!(serde_json::to_string(&Verdict::RUNNING).unwrap(), r#"{"verdict":"R","at":null}"#);
    assert_eq!(serde_json::from_str::<Verdict>(r#"{"verdict":"F","at":0}"#).unwrap().value, Ternary::Failure);
    assert!(serde_json::from_str::<Verdict>(r#"{"verdict":"R","at":1}"#).is_err());
    assert!(serde_json::from_str::<Verdict>(r#"{"verdict":"S","at":null}"#).is_err());
    assert!(serde_json::from_str::<Verdict>(r#"{"verdict":"X","at":null}"#).is_err());
    for t in Ternary::ALL {
        assert_eq!(serde_json::from_value::<Ternary>(to_value(&t)).unwrap(), t);
    }
    let s = Snapshot { verdict: Verdict::RUNNING, status: None };
    assert_eq!(serde_json::to_string(&s).unwrap(), r#"{"verdict":"R","at":null,"status":null}"#);
}

// ---------------------------------------------------------------------------
// Replay through the monitor (the library side of `tbt replay`)

fn obs(t: f64, props: &[(&str, bool)]) -> Observation {
    Observation { t, props: props.iter().map(|&(n, b)| (n.to_string(), b)).collect() }
}

/// SEMANTICS.md 3.2 example 1 (`eventually[0,3] p`, p = F,F,T,F).
#[test]
fn replay_leaf_example() {
    let t = Tree::new(Node::action(ev(0.0, 3.0, "p"))).unwrap();
    let trace: Vec<_> =
        [false, false, true, false].iter().enumerate().map(|(i, &b)| obs(i as f64, &[("p", b)])).collect();
    let run = replay(Engine::Monitor, &t, &trace).unwrap();
    use Ternary::*;
    let values: Vec<Ternary> = run.verdicts.iter().map(|v| v.value).collect();
    assert_eq!(values, [Running, Running, Success, Success]);
    let decided_at: Vec<Option<usize>> = run.verdicts.iter().map(|v| v.at).collect();
    assert_eq!(decided_at, [None, None, Some(2), Some(2)]);
    let done = NodeStatus::Done { value: Success, start: 0, at: 2 };
    assert_eq!(run.last, Snapshot { verdict: Verdict { value: Success, at: Some(2) }, status: Some(vec![done]) });
    assert_eq!(run.finish, run.last);
}

#[test]
fn replay_errors() {
    let t = Tree::new(Node::action(ev(0.0, 3.0, "p"))).unwrap();
    let e = replay(Engine::Monitor, &t, &[obs(0.0, &[("p", false)]), obs(0.0, &[("p", true)])]).unwrap_err();
    assert_eq!(e, ReplayError::Refused(ObservationError::NotIncreasing { position: 1, time: 0.0, previous: 0.0 }));
    let e = replay(Engine::Monitor, &t, &[obs(0.0, &[("q", false)])]).unwrap_err();
    assert_eq!(e, ReplayError::MissingProp { position: 0, prop: "p".into() });

    let line = json!({"id": [1, "a"], "tree": {"action": {"p": "p"}}, "trace": [{"t": 0, "props": {}}]});
    let r = record(Engine::Monitor, &line);
    assert_eq!(r.id, json!([1, "a"]));
    assert_eq!(
        r.outcome,
        ReplayOutcome::Invalid(
            "at /trace/0/props: observation 0 has no value for the proposition `p` of the tree".into()
        )
    );
    let c = ReplayCase::from_json(&json!({"id": 1, "tree": {"cond": true}, "trace": [], "expected": "S"})).unwrap();
    assert_eq!((c.id, c.trace.len()), (json!(1), 0));
    let e = ReplayCase::from_json(&json!({"id": 1, "tree": {"seq": [{"cond": 1}]}, "trace": []})).unwrap_err();
    assert_eq!((e.node, e.pointer.as_str()), (Some(NodeId(1)), "/tree/seq/0/cond"));
}

#[test]
fn replay_empty_trace_is_running_and_idle() {
    let r = record(Engine::Monitor, &json!({"id": "e", "tree": {"seq": [{"cond": true}]}, "trace": []}));
    let idle = json!({"verdict": "R", "at": null, "status": [
        {"node": 0, "state": "idle"}, {"node": 1, "state": "idle"}
    ]});
    assert_eq!(to_value(&r), json!({"id": "e", "verdicts": [], "decided_at": [], "final": idle, "finish": idle}));
}

// ---------------------------------------------------------------------------
// Round trips of random values

fn bound() -> impl Strategy<Value = f64> {
    use proptest::num::f64::{NORMAL, POSITIVE, SUBNORMAL, ZERO};
    prop_oneof![(0u32..100).prop_map(f64::from), 0.0f64..1e3, POSITIVE | NORMAL | SUBNORMAL | ZERO]
}

fn interval() -> impl Strategy<Value = (f64, f64)> {
    (bound(), bound()).prop_filter_map("a < b", |(x, y)| {
        if x < y {
            Some((x, y))
        } else if y < x {
            Some((y, x))
        } else {
            None
        }
    })
}

fn name() -> impl Strategy<Value = String> {
    prop_oneof!["[a-z][a-z0-9_]{0,4}", "[a-zA-Z ~/\"\\\\é]{1,6}"]
}

fn propositional() -> impl Strategy<Value = Formula> {
    let leaf = prop_oneof![Just(Formula::True), Just(Formula::False), name().prop_map(Formula::Prop)];
    leaf.prop_recursive(4, 24, 4, |inner| {
        prop_oneof![
            inner.clone().prop_map(Formula::not),
            prop::collection::vec(inner.clone(), 1..4).prop_map(Formula::And),
            prop::collection::vec(inner.clone(), 1..4).prop_map(Formula::Or),
            (inner.clone(), inner).prop_map(|(l, r)| l.implies(r)),
        ]
    })
}

fn any_formula() -> impl Strategy<Value = Formula> {
    let leaf = prop_oneof![Just(Formula::True), Just(Formula::False), name().prop_map(Formula::Prop)];
    leaf.prop_recursive(5, 32, 4, |inner| {
        prop_oneof![
            inner.clone().prop_map(Formula::not),
            prop::collection::vec(inner.clone(), 1..4).prop_map(Formula::And),
            prop::collection::vec(inner.clone(), 1..4).prop_map(Formula::Or),
            (inner.clone(), inner.clone()).prop_map(|(l, r)| l.implies(r)),
            (interval(), inner.clone()).prop_map(|((a, b), f)| Formula::eventually(a, b, f).unwrap()),
            (interval(), inner.clone()).prop_map(|((a, b), f)| Formula::always(a, b, f).unwrap()),
            (interval(), inner.clone(), inner).prop_map(|((a, b), l, r)| Formula::until(l, a, b, r).unwrap()),
        ]
    })
}

/// Valid trees as written (labels added afterwards, unique).
fn any_node() -> impl Strategy<Value = Node> {
    let leaf = prop_oneof![any_formula().prop_map(Node::action), propositional().prop_map(Node::condition)];
    let node = leaf.prop_recursive(4, 24, 4, |inner| {
        let kids = prop::collection::vec(inner.clone(), 1..4);
        prop_oneof![
            kids.clone().prop_map(Node::sequence),
            kids.clone().prop_map(Node::selector),
            kids.prop_flat_map(|cs| {
                let n = cs.len();
                (1..=n)
                    .prop_flat_map(move |m| (Just(m), 1..=n - m + 1))
                    .prop_map(move |(m, k)| Node::parallel(m, k, cs.clone()))
            }),
            inner.clone().prop_map(Node::invert),
            (bound().prop_filter("b > 0", |b| *b > 0.0), inner.clone()).prop_map(|(b, c)| Node::timeout(b, c)),
            (prop_oneof![1u64..5, Just(u64::MAX)], inner.clone()).prop_map(|(n, c)| Node::retry(n, c)),
            (1u64..5, inner).prop_map(|(n, c)| Node::repeat(n, c)),
        ]
    });
    (node, any::<u64>()).prop_map(|(mut n, seed)| {
        let mut i = 0;
        label_some(&mut n, seed, &mut i);
        n
    })
}

fn label_some(n: &mut Node, seed: u64, i: &mut u32) {
    if seed >> (*i % 64) & 1 == 1 {
        n.label = Some(format!("n{i} \"/~"));
    }
    *i += 1;
    for c in &mut n.children {
        label_some(c, seed, i);
    }
}

fn any_status() -> impl Strategy<Value = NodeStatus> {
    let decided = prop_oneof![Just(Ternary::Success), Just(Ternary::Failure)];
    prop_oneof![
        Just(NodeStatus::Idle),
        any::<usize>().prop_map(|since| NodeStatus::Running { since }),
        (decided, any::<usize>(), any::<usize>()).prop_map(|(value, start, at)| NodeStatus::Done { value, start, at }),
        (any::<usize>(), any::<usize>()).prop_map(|(start, at)| NodeStatus::Halted { start, at }),
    ]
}

proptest! {
    #[test]
    fn formulas_round_trip(f in any_formula()) {
        let text = serde_json::to_string(&f).unwrap();
        prop_assert_eq!(&interchange::parse_formula(&text).unwrap(), &f);
        prop_assert_eq!(serde_json::from_str::<Formula>(&text).unwrap(), f);
    }

    #[test]
    fn trees_round_trip(n in any_node()) {
        let text = serde_json::to_string(&n).unwrap();
        prop_assert_eq!(&interchange::node_from_json(&serde_json::from_str(&text).unwrap()).unwrap(), &n);
        let t = Tree::new(n).unwrap();
        let text = serde_json::to_string(&t).unwrap();
        prop_assert_eq!(serde_json::from_str::<Tree>(&text).unwrap(), t);
    }

    #[test]
    fn traces_round_trip(
        steps in prop::collection::vec((bound(), prop::collection::btree_map(name(), any::<bool>(), 0..4)), 0..6)
    ) {
        let trace: Vec<Observation> = steps.into_iter().map(|(t, props)| Observation { t, props }).collect();
        let text = serde_json::to_string(&trace).unwrap();
        prop_assert_eq!(interchange::parse_trace(&text).unwrap(), trace);
    }

    #[test]
    fn statuses_round_trip(node in any::<u32>(), status in any_status()) {
        let e = StatusEntry { node: NodeId(node), status };
        let text = serde_json::to_string(&e).unwrap();
        prop_assert_eq!(serde_json::from_str::<StatusEntry>(&text).unwrap(), e);
    }
}
