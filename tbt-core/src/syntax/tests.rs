use super::*;
use crate::formula::Formula as Fm;
use crate::tree::{Node, NodeId, NodeKind};

fn f(src: &str) -> Fm {
    parse_formula(src).unwrap_or_else(|e| panic!("{src}: {e}"))
}

fn p(n: &str) -> Fm {
    Fm::prop(n)
}

fn ev(a: f64, b: f64, x: Fm) -> Fm {
    Fm::eventually(a, b, x).unwrap()
}

/// `LINE:COLUMN: MESSAGE` of every error.
fn errs(src: &str) -> Vec<String> {
    match parse_text(src) {
        Ok(_) => vec![],
        Err(d) => d.to_string().lines().map(str::to_string).collect(),
    }
}

fn one_err(src: &str) -> String {
    let e = errs(src);
    assert_eq!(e.len(), 1, "{src}: {e:?}");
    e.into_iter().next().unwrap()
}

#[test]
fn precedence_prefix_until_and_or_implies() {
    // prefix > until > && > || > ->
    assert_eq!(f("!a && b"), p("a").not().and(p("b")));
    assert_eq!(f("eventually[0, 5] a && b"), ev(0.0, 5.0, p("a")).and(p("b")));
    assert_eq!(f("a until[0, 5] b && c"), Fm::until(p("a"), 0.0, 5.0, p("b")).unwrap().and(p("c")));
    assert_eq!(f("!a until[0, 5] b"), Fm::until(p("a").not(), 0.0, 5.0, p("b")).unwrap());
    assert_eq!(f("a && b || c"), Fm::Or(vec![p("a").and(p("b")), p("c")]));
    assert_eq!(f("a || b && c"), Fm::Or(vec![p("a"), p("b").and(p("c"))]));
    assert_eq!(f("a || b -> c"), Fm::Or(vec![p("a"), p("b")]).implies(p("c")));
    // Right-associative `->` and `until`.
    assert_eq!(f("a -> b -> c"), p("a").implies(p("b").implies(p("c"))));
    let inner = Fm::until(p("b"), 1.0, 2.0, p("c")).unwrap();
    assert_eq!(f("a U[0, 5] b U[1, 2] c"), Fm::until(p("a"), 0.0, 5.0, inner).unwrap());
    // Chains are n-ary; parentheses are kept as structure.
    assert_eq!(f("a && b && c"), Fm::And(vec![p("a"), p("b"), p("c")]));
    assert_eq!(f("(a && b) && c"), Fm::And(vec![p("a").and(p("b")), p("c")]));
    assert_eq!(f("(a -> b) -> c"), p("a").implies(p("b")).implies(p("c")));
}

#[test]
fn short_forms_only_before_an_interval() {
    assert_eq!(f("F[0, 3] a"), f("eventually[0, 3] a"));
    assert_eq!(f("G[1, 2.5] a"), Fm::always(1.0, 2.5, p("a")).unwrap());
    assert_eq!(f("a U[0, 1] b"), f("a until[0, 1] b"));
    // Without `[`, F, G and U are ordinary names.
    assert_eq!(f("F && G || U"), Fm::Or(vec![p("F").and(p("G")), p("U")]));
    assert_eq!(f("F[0, 1] F"), ev(0.0, 1.0, p("F")));
    assert_eq!(f("true -> !false"), Fm::True.implies(Fm::False.not()));
}

#[test]
fn nodes_labels_and_aliases() {
    let t = parse_node(
        "root: fallback {
            par: parallel(failure = 1, success = 2) { a; b; }
            inv: invert condition c;
            timeout(2.5) retry(3) repeat(2) action eventually[0, 1] d;
            sequence { e; }
            selector { action; }
        }",
    )
    .unwrap();
    let kinds: Vec<&str> = t.iter().map(|(_, n)| n.kind().keyword()).collect();
    assert_eq!(
        kinds,
        [
            "selector",
            "parallel",
            "action",
            "action",
            "invert",
            "condition",
            "timeout",
            "retry",
            "repeat",
            "action",
            "sequence",
            "action",
            "selector",
            "action"
        ]
    );
    assert_eq!(t.node(NodeId(1)).kind(), &NodeKind::Parallel { success: 2, failure: 1 });
    assert_eq!(t.node(NodeId(6)).kind(), &NodeKind::Timeout(2.5));
    assert_eq!(t.find("inv"), Some(NodeId(4)));
    // `action` alone is a proposition named `action`.
    assert_eq!(t.node(NodeId(13)).kind(), &NodeKind::Action(p("action")));
}

#[test]
fn text_spec_with_consts_and_signals() {
    let s = parse_text(
        "/// A doc comment is allowed.
        spec Reach {
            const T = 30;
            const LOW = 80;
            prop charged = battery > LOW;
            prop there = abs(x - 1) < 0.5;
            seq: sequence { condition charged; eventually[0, T] there; }
        }",
    )
    .unwrap();
    assert_eq!(s.name(), "Reach");
    assert_eq!(s.consts(), [("T".to_string(), 30.0), ("LOW".to_string(), 80.0)]);
    assert_eq!(s.signals(), ["battery", "x"]);
    let cols = vec!["x".to_string(), "battery".to_string()];
    let props = s.bind(&cols).unwrap();
    let mut m = crate::Monitor::new(s.tree().clone(), props).unwrap();
    m.step(0.0, &[0.0, 90.0][..]).unwrap();
    let v = m.step(1.0, &[1.2, 89.0][..]).unwrap();
    assert_eq!((v.value, v.at), (crate::Ternary::Success, Some(1)));
    let e = s.bind(&["x".to_string()]).unwrap_err();
    assert_eq!(e.to_string(), "5:28: unknown signal `battery`: the trace has no column of that name (its columns: x)");
}

#[test]
fn display_round_trips() {
    let src = "spec S {
        const T = 2.5;
        prop a = x > T && !(y <= 1);
        prop b = min(x, y) * 2 - 1 != 0;
        r: sequence {
            eventually[0, T] (a || b) && always[1, 2] !a;
            parallel(success = 1, failure = 2) { a -> b -> a; (a -> b) -> a; a until[0, 1] b until[0, 2] a; }
            invert timeout(3) condition a || b;
        }
    }";
    let s = parse_text(src).unwrap();
    let shown = s.to_string();
    let again = parse_text(&shown).unwrap_or_else(|e| panic!("{shown}\n{e}"));
    assert_eq!(again.tree(), s.tree());
    let exprs = |s: &TextSpec| s.props().iter().map(|p| p.expr.clone()).collect::<Vec<_>>();
    assert_eq!(exprs(&again), exprs(&s));
    assert_eq!(again.to_string(), shown);
    assert_eq!(parse_node(&s.tree().to_string()).unwrap(), *s.tree());
}

#[test]
fn one_error_per_mistake_with_position() {
    let cases: &[(&str, &str)] = &[
        ("spec S { prop p = x; q; }", "1:22: unknown prop `q`: declare it with `prop q = EXPRESSION;`"),
        ("spec S { prop p = x; prop p = y; p; }", "1:27: duplicate prop `p`: a prop of that name is already declared"),
        ("spec S { prop p = x; sequence { a: p; a: p; } }", "1:39: duplicate label `a` (first used by node 1)"),
        ("spec S { prop p = x; F[3, 1] p; }", "1:23: interval is reversed: a > b (expected 0 <= a < b < inf)"),
        ("spec S { prop p = x; F[1, 1] p; }", "1:23: interval is empty: a == b (expected 0 <= a < b < inf)"),
        ("spec S { prop p = x; F[-1, 1] p; }", "1:24: interval lower bound is negative (expected 0 <= a < b < inf)"),
        ("spec S { prop p = x; F[0, inf] p; }", "1:27: interval is unbounded (expected 0 <= a < b < inf)"),
        ("spec S { prop p = x; F[0, 1e999] p; }", "1:27: interval is unbounded (expected 0 <= a < b < inf)"),
        (
            "spec S { prop p = x; F[0, true] p; }",
            "1:27: non-numeric bound: expected a number or a constant, found `true`",
        ),
        ("spec S { prop p = x; F[0, T] p; }", "1:27: unknown constant `T`: declare it with `const T = NUMBER;`"),
        (
            "spec S { prop p = x; condition p && G[0, 1] p; }",
            "1:37: condition `p && always[0, 1] p` contains the temporal operator `always[0, 1] p`: conditions must be propositional (use an action instead)",
        ),
        (
            "spec S { prop p = x; parallel(success = 3, failure = 1) { p; p; } }",
            "1:41: parallel success threshold M = 3 is out of range: expected 1 <= M <= 2 (the number of children)",
        ),
        (
            "spec S { prop p = x; parallel(success = 2, failure = 2) { p; p; } }",
            "1:54: parallel failure threshold K = 2 is out of range: expected 1 <= K <= 1 (N - M + 1 with N = 2, M = 2)",
        ),
        ("spec S { prop p = x; selector {} }", "1:22: selector has no children (expected at least one)"),
        (
            "spec S { prop p = x; }",
            "1:6: spec `S` has no root node: expected one node (such as `sequence { … }`) after the props",
        ),
        (
            "spec S { prop p = x; p; p; }",
            "1:25: a second root node: a spec has exactly one root (put the nodes in a `sequence` or a `selector`)",
        ),
        (
            "spec S { prop p = x; sequense { p; } }",
            "1:22: unknown node `sequense`: expected one of: `sequence`, `selector`, `fallback`, `parallel`, `condition`, `invert`, `timeout`, `retry`, `repeat`, or a formula",
        ),
        (
            "spec S { prop p = x; p && ; }",
            "1:27: expected a formula: `true`, `false`, a prop, `!φ`, `(φ)`, `eventually[a, b] φ`, `always[a, b] φ`",
        ),
        ("spec S { prop p = x; (p p); }", "1:25: expected an operator (`&&`, `||`, `->`, `until[a, b]`) or `)`"),
        (
            "spec S { prop p = x; eventually p; }",
            "1:22: unbounded `eventually`: write `eventually[a, b] φ` with 0 <= a < b < inf (unbounded operators are not allowed)",
        ),
        ("spec S { prop p = x; timeout(0) p; }", "1:30: timeout bound 0 is out of range: expected 0 < b < inf"),
        ("spec S { prop p = x; retry(0) p; }", "1:28: retry count must be at least 1"),
        ("spec S { prop p = x; repeat(1.5) p; }", "1:29: the repeat count must be a whole number, found 1.5"),
        (
            "spec S for R { prop p = x; p; }",
            "1:8: a `.tbt` spec has no state type: write `spec NAME { … }` (props are expressions over signals)",
        ),
        (
            "spec S { const T = 1; const T = 2; prop p = x; p; }",
            "1:29: duplicate constant `T`: a constant of that name is already declared",
        ),
        (
            "spec S { prop p = x ^ 2; p; }",
            "1:21: this operator is not allowed in a prop: expected signals, numbers, `true`/`false`, arithmetic, comparisons, `!`, `&&`, `||`, `abs`, `sqrt`, `min`, `max`, `hypot`, `dist`, `norm`",
        ),
        ("spec S { prop p = x; p }", "1:24: unexpected end of input, expected `;` after the formula"),
        ("spec S { prop p = x; p → p; }", "1:24: unexpected character `→`: not a token of the grammar"),
        ("spec S { prop p = x; (p; }", "1:26: unbalanced `}`"),
        // Errors about the end of the text are just after its last character.
        ("spec S", "1:7: unexpected end of input, expected `{` and the body of the spec"),
        ("  \n  ", "2:3: expected `spec NAME { … }`"),
        ("// a comment only", "1:18: expected `spec NAME { … }`"),
    ];
    for (src, expected) in cases {
        let got = one_err(src);
        let e = parse_text(src).unwrap_err();
        let range = e.iter().next().unwrap().location().range.clone();
        assert!(range.end <= src.len() && (!range.is_empty() || range.start == src.len()), "{src}: {range:?}");
        assert!(got.starts_with(expected), "{src}\n  got:      {got}\n  expected: {expected}");
    }
}

#[test]
fn every_error_has_its_kind() {
    use crate::formula::IntervalError;
    use DiagnosticKind as K;
    let deep = format!("spec S {{ prop p = x; {}p; }}", "invert ".repeat(100));
    let cases: Vec<(&str, DiagnosticKind)> = vec![
        ("spec S { prop p = x; p → p; }", K::Lex),
        ("spec S { prop p = x; (p; }", K::Lex),
        ("spec S { prop p = x; p && ; }", K::Syntax),
        ("spec S { prop p = x; sequense { p; } }", K::Syntax),
        ("   ", K::Syntax),
        (&deep, K::NestLimit),
        ("spec S { prop p = x; eventually p; }", K::Unbounded),
        ("spec S { prop p = x; p until q; }", K::Unbounded),
        ("spec S { prop p = x; F p; }", K::Unbounded),
        ("spec S { prop p = x; F[0, true] p; }", K::Number),
        ("spec S { prop p = x; repeat(1.5) p; }", K::Number),
        ("spec S { const T = U; prop p = x; p; }", K::Number),
        ("spec S { prop p = x; F[3, 1] p; }", K::Interval(IntervalError::Reversed)),
        ("spec S { prop p = x; F[0, inf] p; }", K::Interval(IntervalError::Unbounded)),
        ("spec S { prop p = x; retry(0) p; }", K::Tree(crate::TreeErrorKind::ZeroCount("retry"))),
        ("spec S { prop p = x; q; }", K::UnknownProp),
        ("spec S { prop p = x; F[0, T] p; }", K::UnknownConstant),
        ("spec S { prop p = x ^ 2; p; }", K::PropExpression),
        ("spec S { prop p = x; prop p = y; p; }", K::Duplicate),
        ("spec S { prop p = x; parallel(success = 1, success = 1) { p; } }", K::Duplicate),
        ("spec S { prop p = x; }", K::NoRoot),
        ("spec S { prop p = x; p; p; }", K::SecondRoot),
        ("spec S { prop p = x; p; } spec T { prop p = x; p; }", K::SeveralSpecs),
        ("spec S for R { prop p = x; p; }", K::Misplaced),
    ];
    for (src, kind) in cases {
        let errors = parse_text(src).unwrap_err();
        let kinds: Vec<&DiagnosticKind> = errors.iter().map(Diagnostic::kind).collect();
        assert_eq!(kinds, [&kind], "{src}: {errors}");
    }
    let e = parse_text("spec S { prop p = x; p; }").unwrap().bind(&["y".to_string()]).unwrap_err();
    assert_eq!(e.iter().map(Diagnostic::kind).collect::<Vec<_>>(), [&K::UnknownSignal]);
    assert_eq!(e.iter().next().unwrap().location().range, 18..19);
}

#[test]
fn several_mistakes_several_errors() {
    let e = errs(
        "spec S {
            prop p = x;
            prop p = y;
            sequence {
                eventually[5, 1] p;
                condition always[0, 1] p;
                parallel(success = 0, failure = 1) { q; }
                sequense { p; }
                always[2, 2] p;
            }
        }",
    );
    let lines: Vec<usize> = e.iter().map(|l| l.split(':').next().unwrap().parse().unwrap()).collect();
    assert_eq!(lines, [3, 5, 6, 7, 7, 8, 9], "{e:#?}");
}

#[test]
fn nesting_is_limited_not_overflowing() {
    let deep = format!("spec S {{ prop p = x; {}p;{} }}", "sequence { ".repeat(200), " }".repeat(200));
    let e = errs(&deep);
    assert!(e.iter().any(|l| l.contains("nested too deeply")), "{e:?}");
    let bangs = format!("spec S {{ prop p = x; {}p; }}", "!".repeat(100_000));
    assert!(errs(&bangs).iter().any(|l| l.contains("operators in a row")));
    let parens = format!("spec S {{ prop p = {}x{}; p; }}", "(".repeat(100_000), ")".repeat(100_000));
    assert!(errs(&parens).iter().any(|l| l.contains("nested too deeply")));
    let depth = super::NEST_LIMIT - 1;
    let ok = format!("spec S {{ prop p = x; {}p;{} }}", "sequence { ".repeat(depth), " }".repeat(depth));
    assert_eq!(errs(&ok), Vec::<String>::new());
}

#[test]
fn rust_mode_specs_and_errors() {
    let tokens: TokenStream = "
        /// Docs.
        pub spec M for Robot {
            prop a = |r| r.x > 1.0;
            prop b = is_b;
            r: sequence { x_y: eventually[0, T] a; xY: always[0, consts::H] b; retry(N) a; }
        }
        spec N for u8 { prop monitor = |_| true; monitor; }
    "
    .parse()
    .unwrap();
    let r = parse_rust(tokens);
    assert_eq!(r.specs.len(), 2);
    let msgs: Vec<String> = r.errors.iter().map(|e| e.to_string()).collect();
    assert_eq!(
        msgs,
        [
            "labels `x_y` and `xY` both name the variant `XY` of the node enum: rename one",
            "prop name `monitor` is taken by a method of the spec type: choose another name",
        ]
    );
    assert!(matches!(r.specs[0].props[0].body, ast::PropBody::Rust(_)));
    let tokens: TokenStream = "spec A for u8 { prop automaton = |_| true; automaton; }".parse().unwrap();
    let msgs: Vec<String> = parse_rust(tokens).errors.iter().map(|e| e.to_string()).collect();
    assert_eq!(msgs, ["prop name `automaton` is taken by a method of the spec type: choose another name"]);
    let tokens: TokenStream = "spec M { prop a = |r| true; a; }".parse().unwrap();
    let r = parse_rust(tokens);
    assert_eq!(r.errors[0].to_string(), "expected `for STATE` after the spec name: `spec M for STATE { … }`");
    let tokens: TokenStream = "spec M for R { const T = 1; prop a = |r| true; a; }".parse().unwrap();
    assert!(parse_rust(tokens).errors[0].to_string().starts_with("`const` declarations are for `.tbt` files"));
}

#[test]
fn variant_names() {
    assert_eq!(variant_name("reach_a"), "ReachA");
    assert_eq!(variant_name("recharge_if_low"), "RechargeIfLow");
    assert_eq!(variant_name("_1"), "N1");
    assert_eq!(variant_name("already"), "Already");
}

#[test]
fn builder_and_parser_agree() {
    let t = parse_node("s: sequence { eventually[0, 10] a; always[0, 2] b; }").unwrap();
    let built = crate::Tree::new(
        Node::sequence([Node::action(ev(0.0, 10.0, p("a"))), Node::action(Fm::always(0.0, 2.0, p("b")).unwrap())])
            .label("s"),
    )
    .unwrap();
    assert_eq!(t, built);
}
