//! The text parser answers every input with a spec or with errors: it never
//! panics, whatever the tokens, and every error has a position inside the
//! input (or just after its end, for an error about the end).

use proptest::prelude::*;
use tbt_core::syntax::{Diagnostics, SignalExpr, parse_formula, parse_node, parse_text};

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

/// Every error of `src` has a message and a place in `src`: a range of
/// bytes of the text that starts at a token (not at blank space), or the
/// empty range at the end of the text (an error about the end); its line
/// and column are those of the range's start.
fn check(src: &str) {
    check_errors(src, parse_text(src).err());
}

/// [`check`] for every entry point of the parser: specs, bare nodes, bare
/// formulas and signal expressions.
fn check_all(src: &str) {
    check(src);
    check_errors(src, parse_node(src).err());
    check_errors(src, parse_formula(src).err());
    check_errors(src, SignalExpr::parse(src).err());
}

fn check_errors(src: &str, errors: Option<Diagnostics>) {
    let Some(errors) = errors else { return };
    assert!(!errors.is_empty(), "no error for {src:?}");
    for d in &errors {
        assert!(!d.message().is_empty(), "an error without a message for {src:?}");
        let l = d.location();
        let r = l.range.clone();
        assert!(r.start <= r.end && r.end <= src.len(), "{d}: range {r:?} outside the {} bytes of {src:?}", src.len());
        assert!(
            src.is_char_boundary(r.start) && src.is_char_boundary(r.end),
            "{d}: range {r:?} splits a character of {src:?}"
        );
        if r.is_empty() {
            assert_eq!(r.start, src.len(), "{d}: an empty range {r:?} before the end of {src:?}");
        } else {
            assert!(
                !src[r.start..].starts_with(char::is_whitespace),
                "{d}: range {r:?} starts at blank space in {src:?}"
            );
        }
        let before = &src[..r.start];
        let line = 1 + before.matches('\n').count();
        let column = 1 + before.rsplit('\n').next().unwrap_or("").chars().count();
        assert_eq!(
            (l.line, l.column),
            (line, column),
            "{d}: line and column are not those of byte {} in {src:?}",
            r.start
        );
    }
}

/// The words and the blank space between them, in order.
fn words_and_blanks(src: &str) -> Vec<&str> {
    let mut out = Vec::new();
    let mut start = 0;
    let mut blank = src.starts_with(char::is_whitespace);
    for (i, c) in src.char_indices() {
        if c.is_whitespace() != blank {
            out.push(&src[start..i]);
            start = i;
            blank = !blank;
        }
    }
    out.push(&src[start..]);
    out
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 2000, failure_persistence: None, ..ProptestConfig::default() })]

    #[test]
    fn token_soup_never_panics(words in prop::collection::vec((prop::sample::select(WORDS), prop::sample::select(&[" ", "\n", "  ", "\n\t"][..])), 0..80)) {
        let src: String = words.iter().flat_map(|(w, blank)| [*w, *blank]).collect();
        check_all(&src);
    }

    #[test]
    fn a_spec_with_one_token_changed_never_panics(at in 0usize..2000, word in prop::sample::select(WORDS), delete in any::<bool>()) {
        // The spec's own lines, with one word deleted or one inserted (and a
        // space after it).
        let mut parts = words_and_blanks(MISSION);
        let words: Vec<usize> = (0..parts.len()).filter(|&i| !parts[i].trim().is_empty()).collect();
        let i = words[at % words.len()];
        if delete { parts.remove(i); } else { parts.splice(i..i, [word, " "]); }
        check(&parts.concat());
    }

    #[test]
    fn arbitrary_text_never_panics(src in "\\PC{0,200}") {
        check_all(&src);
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
    check(MISSION);
    assert!(parse_text(MISSION).is_ok());
}

#[test]
fn deep_nesting_is_an_error_not_a_crash() {
    for depth in [tbt_core::syntax::NEST_LIMIT + 1, 500, 10_000] {
        let nodes = format!("spec S {{ prop p = x; {}p; }}", "invert ".repeat(depth));
        assert!(parse_text(&nodes).is_err(), "depth {depth}");
        check(&nodes);
        let blocks = format!("spec S {{ prop p = x; {}p;{} }}", "sequence { ".repeat(depth), " }".repeat(depth));
        assert!(parse_text(&blocks).is_err(), "depth {depth}");
        check(&blocks);
    }
    for depth in [200, 10_000] {
        let formula = format!("{}p{}", "(".repeat(depth), ")".repeat(depth));
        let src = format!("spec S {{ prop p = x; eventually[0, 1] {formula}; }}");
        assert!(parse_text(&src).is_err(), "depth {depth}");
        check(&src);
        let bangs = format!("spec S {{ prop p = x; {}p; }}", "!".repeat(depth));
        assert!(parse_text(&bangs).is_err(), "depth {depth}");
        check(&bangs);
    }
}
