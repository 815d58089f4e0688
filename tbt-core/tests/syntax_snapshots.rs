//! Snapshots of `.tbt` fixtures as parsed: the tree node by node (pre-order),
//! the spec printed back, or the errors with their positions. Each snapshot
//! holds its input.

use std::fmt::Write as _;

use tbt_core::syntax::{TextSpec, parse_text};

fn describe(spec: &TextSpec) -> String {
    let mut out = String::new();
    let tree = spec.tree();
    writeln!(out, "spec {}: {} nodes", spec.name(), tree.len()).unwrap();
    writeln!(out, "props used: {}", tree.props().join(", ")).unwrap();
    writeln!(out, "signals read: {}", spec.signals().join(", ")).unwrap();
    writeln!(out, "\nnodes in pre-order:").unwrap();
    for (id, n) in tree.iter() {
        let depth = std::iter::successors(n.parent(), |p| tree.node(*p).parent()).count();
        let label = n.label().map(|l| format!(" `{l}`")).unwrap_or_default();
        let what = match n.kind() {
            tbt_core::NodeKind::Action(f) => format!("action {f}"),
            tbt_core::NodeKind::Condition(f) => format!("condition {f}"),
            tbt_core::NodeKind::Parallel { success, failure } => format!("parallel M={success} K={failure}"),
            tbt_core::NodeKind::Timeout(b) => format!("timeout {b}"),
            tbt_core::NodeKind::Retry(n) => format!("retry {n}"),
            tbt_core::NodeKind::Repeat(n) => format!("repeat {n}"),
            k => k.keyword().to_string(),
        };
        writeln!(out, "{:>3} {}{what}{label}", id.0, "  ".repeat(depth)).unwrap();
    }
    writeln!(out, "\nprinted back:\n{spec}").unwrap();
    out
}

#[test]
fn parsed_fixtures() {
    insta::glob!("fixtures/syntax/*.tbt", |path| {
        let src = std::fs::read_to_string(path).unwrap();
        let out = match parse_text(&src) {
            Ok(spec) => {
                // Printing and parsing again gives the same spec.
                let again = parse_text(&spec.to_string()).unwrap();
                assert_eq!(again, spec, "{}", path.display());
                describe(&spec)
            }
            Err(errors) => {
                let mut out = format!("{} error(s):\n", errors.len());
                for d in errors.iter() {
                    let l = d.location();
                    let line = src.lines().nth(l.line - 1).unwrap_or("");
                    let width = src[l.range.clone()].chars().count().max(1);
                    writeln!(out, "{}:{}: {}", l.line, l.column, d.message()).unwrap();
                    writeln!(out, "    {line}\n    {}{}", " ".repeat(l.column - 1), "^".repeat(width)).unwrap();
                }
                out
            }
        };
        insta::with_settings!({ description => src, omit_expression => true }, {
            insta::assert_snapshot!(out);
        });
    });
}
