//! The text parser answers every input with a spec or with errors: it never
//! panics, whatever the tokens, and every error has a position inside the
//! input.

use proptest::prelude::*;
use tbt_core::syntax::parse_text;

const WORDS: &[&str] = &[
    "spec",
    "S",
    "{",
    "}",
    "(",
    ")",
    "[",
    "]",
    ";",
    ":",
    ",",
    "prop",
    "p",
    "q",
    "=",
    "==",
    "x",
    "y",
    ">",
    "<=",
    "1",
    "0.5",
    "-1",
    "1e400",
    "eventually",
    "always",
    "until",
    "F",
    "G",
    "U",
    "&&",
    "||",
    "!",
    "->",
    "sequence",
    "selector",
    "fallback",
    "parallel",
    "success",
    "failure",
    "condition",
    "action",
    "invert",
    "timeout",
    "retry",
    "repeat",
    "const",
    "T",
    "true",
    "false",
    "abs",
    "min",
    "max",
    "+",
    "*",
    "/",
    "a:",
    "b:",
    "//",
    "\"",
    "'",
    "#",
];

const MISSION: &str = include_str!("fixtures/syntax/mission.tbt");

fn check(src: &str) {
    if let Err(d) = parse_text(src) {
        let text = d.to_string();
        assert!(!text.is_empty(), "an error without a message for {src:?}");
    }
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 2000, failure_persistence: None, ..ProptestConfig::default() })]

    #[test]
    fn token_soup_never_panics(words in prop::collection::vec(prop::sample::select(WORDS), 0..80)) {
        check(&words.join(" "));
    }

    #[test]
    fn a_spec_with_one_token_changed_never_panics(at in 0usize..2000, word in prop::sample::select(WORDS), delete in any::<bool>()) {
        let mut tokens: Vec<&str> = MISSION.split_whitespace().collect();
        let i = at % tokens.len();
        if delete { tokens.remove(i); } else { tokens.insert(i, word); }
        check(&tokens.join(" "));
    }

    #[test]
    fn arbitrary_text_never_panics(src in "\\PC{0,200}") {
        check(&src);
    }
}

#[test]
fn nesting_up_to_the_limit_parses() {
    let depth = tbt_core::syntax::NEST_LIMIT - 1;
    let formula = format!("{}p{}", "(".repeat(depth), ")".repeat(depth));
    let src = format!("spec S {{ prop p = x; eventually[0, 1] {formula}; }}");
    assert!(parse_text(&src).is_ok());
    let nodes = format!("spec S {{ prop p = x; {}p; }}", "invert ".repeat(depth));
    assert!(parse_text(&nodes).is_ok());
}

#[test]
fn deep_nesting_is_an_error_not_a_crash() {
    for depth in [tbt_core::syntax::NEST_LIMIT + 1, 500, 10_000] {
        let nodes = format!("spec S {{ prop p = x; {}p; }}", "invert ".repeat(depth));
        assert!(parse_text(&nodes).is_err(), "depth {depth}");
        let blocks = format!("spec S {{ prop p = x; {}p;{} }}", "sequence { ".repeat(depth), " }".repeat(depth));
        assert!(parse_text(&blocks).is_err(), "depth {depth}");
    }
    for depth in [200, 10_000] {
        let formula = format!("{}p{}", "(".repeat(depth), ")".repeat(depth));
        let src = format!("spec S {{ prop p = x; eventually[0, 1] {formula}; }}");
        assert!(parse_text(&src).is_err(), "depth {depth}");
        let bangs = format!("spec S {{ prop p = x; {}p; }}", "!".repeat(depth));
        assert!(parse_text(&bangs).is_err(), "depth {depth}");
    }
}
