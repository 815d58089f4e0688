//! Graphviz reads the DOT export as one picture: `dot -Tsvg` accepts the
//! combined graph of a tree and its network, and the SVG shows both the tree
//! and every template. Skipped with a message when `dot` is not installed;
//! with `TBT_REQUIRE_TOOLS=1` a missing `dot` is a failure.

mod common;

use std::io::Write;
use std::process::{Command, Stdio};

use tbt_uppaal::{dot, network};

/// `dot` if it runs, else `None` (or a panic under `TBT_REQUIRE_TOOLS=1`).
fn graphviz() -> Option<String> {
    let program = std::env::var("TBT_DOT").unwrap_or_else(|_| "dot".into());
    match Command::new(&program).arg("-V").stdout(Stdio::null()).stderr(Stdio::null()).status() {
        Ok(status) if status.success() => Some(program),
        _ if std::env::var("TBT_REQUIRE_TOOLS").is_ok_and(|v| v == "1") => {
            panic!("TBT_REQUIRE_TOOLS=1 but Graphviz `{program}` does not run (set TBT_DOT or install graphviz)")
        }
        _ => {
            eprintln!("skipping: no Graphviz `dot` (set TBT_DOT or put `dot` on the PATH)");
            None
        }
    }
}

/// Runs `dot -Tsvg` on `text`; the SVG, or the error output.
fn svg(program: &str, text: &str) -> Result<String, String> {
    let mut child = Command::new(program)
        .arg("-Tsvg")
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .map_err(|e| e.to_string())?;
    child.stdin.take().expect("piped").write_all(text.as_bytes()).map_err(|e| e.to_string())?;
    let out = child.wait_with_output().map_err(|e| e.to_string())?;
    if out.status.success() {
        Ok(String::from_utf8_lossy(&out.stdout).into_owned())
    } else {
        Err(String::from_utf8_lossy(&out.stderr).into_owned())
    }
}

#[test]
fn dot_draws_the_tree_and_the_network_in_one_picture() {
    let Some(program) = graphviz() else { return };
    let mut trees =
        vec![("mobile_robot".to_string(), common::mobile_robot()), ("pick".into(), common::pick_and_place())];
    trees.extend(common::node_kinds().into_iter().map(|(k, t)| (k.to_string(), t)));
    for (name, tree) in trees {
        let nta = network(&tree, Some(1.0)).unwrap();
        let text = dot::to_dot(&tree, &nta).unwrap();
        let picture = svg(&program, &text).unwrap_or_else(|e| panic!("{name}: dot refuses the export: {e}\n{text}"));
        // One drawing with a cluster for the tree, the network and every template.
        assert_eq!(picture.matches("<svg").count(), 1, "{name}");
        assert_eq!(picture.matches("class=\"cluster\"").count(), 2 + nta.templates.len(), "{name}");
        assert!(picture.contains(">tree</text>") && picture.contains(">network</text>"), "{name}");
        // Every tree node and every location is drawn.
        let locations: usize = nta.templates.iter().map(|t| t.locations.len() + 1).sum();
        assert_eq!(picture.matches("class=\"node\"").count(), tree.len() + locations, "{name}");
    }
}
