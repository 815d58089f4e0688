//! Graphviz DOT pictures of a tree and of a network.
//!
//! Every function writes exactly one top-level graph, so that `dot -Tsvg`
//! draws all of it:
//!
//! * [`to_dot`]: the tree and its network side by side in one graph, as the
//!   clusters `cluster_tree` and `cluster_network` (the network's templates
//!   are clusters inside it);
//! * [`tree_to_dot`]: one box per node, labelled with its label (if any), its
//!   kind with its parameters (`parallel(success = 2, failure = 1)`,
//!   `timeout(5)`, …) and, for leaves, its formula in the grammar; children
//!   left to right in order.
//! * [`nta_to_dot`]: one cluster per template, and [`template_to_dot`]: one
//!   template. Locations show their name, kind and invariant; the initial
//!   location has an arrow from a point; the root's success and failure are
//!   double circles; edges show guard, synchronisation and updates in
//!   UPPAAL's syntax (the same text as the XML export).
//!
//! Every identifier and label is a double-quoted DOT string, escaped by
//! [`quote`].

use std::fmt::Write as _;

use tbt_core::automata::{LocationKind, Nta, TemplateId};
use tbt_core::{NodeKind, Tree};

use crate::ExportError;
use crate::doc::Doc;
use crate::names::Names;
use crate::text::{self, Syntax};
use crate::uppaal;
use crate::uppaal::Label;

/// `s` as a double-quoted DOT string: `"` and `\` are escaped, a line break
/// becomes the escape `\n` (carriage returns are dropped).
pub fn quote(s: &str) -> String {
    let mut out = String::with_capacity(s.len() + 2);
    out.push('"');
    for c in s.chars() {
        match c {
            '"' => out.push_str("\\\""),
            '\\' => out.push_str("\\\\"),
            '\n' => out.push_str("\\n"),
            '\r' => {}
            c => out.push(c),
        }
    }
    out.push('"');
    out
}

/// The kind of a node with its parameters, as in the grammar.
fn kind_text(kind: &NodeKind) -> String {
    match kind {
        NodeKind::Parallel { success, failure } => format!("parallel(success = {success}, failure = {failure})"),
        NodeKind::Timeout(b) => format!("timeout({b})"),
        NodeKind::Retry(n) => format!("retry({n})"),
        NodeKind::Repeat(n) => format!("repeat({n})"),
        k => k.keyword().to_string(),
    }
}

/// The tree as a DOT digraph named `tree`.
pub fn tree_to_dot(tree: &Tree) -> String {
    let mut out = String::from("digraph tree {\n  ordering=out;\n  node [fontname=\"Helvetica\"];\n");
    tree_body(&mut out, tree, "  ");
    out.push_str("}\n");
    out
}

/// The tree and its network as one DOT digraph named `tbt`: the tree in the
/// cluster `cluster_tree`, the network in the cluster `cluster_network`, one
/// cluster per template inside it.
///
/// ```
/// use tbt_core::{Formula, Node, Tree};
/// let reach = Formula::eventually(0.0, 30.0, Formula::prop("at_a")).unwrap();
/// let tree = Tree::new(Node::action(reach).label("reach_a")).unwrap();
/// let nta = tbt_uppaal::network(&tree, Some(1.0)).unwrap();
/// let dot = tbt_uppaal::dot::to_dot(&tree, &nta).unwrap();
/// assert!(dot.starts_with("digraph tbt {") && dot.matches("digraph").count() == 1);
/// ```
///
/// # Errors
/// [`ExportError::Invalid`] if the network is inconsistent.
pub fn to_dot(tree: &Tree, nta: &Nta) -> Result<String, ExportError> {
    crate::check(nta)?;
    let names = Names::new(nta, &uppaal::rules());
    let mut out = String::from(
        "digraph tbt {\n  ordering=out;\n  node [fontname=\"Helvetica\"];\n  edge [fontname=\"Helvetica\"];\n",
    );
    out.push_str("  subgraph \"cluster_tree\" {\n    label=\"tree\";\n");
    tree_body(&mut out, tree, "    ");
    out.push_str("  }\n  subgraph \"cluster_network\" {\n    label=\"network\";\n");
    for t in 0..nta.templates.len() {
        let _ = writeln!(out, "    subgraph {} {{", quote(&format!("cluster_{t}")));
        template_body(&mut out, nta, &names, TemplateId(t as u32), "      ");
        out.push_str("    }\n");
    }
    out.push_str("  }\n}\n");
    Ok(out)
}

/// The nodes and edges of the tree, each line indented by `pad`.
fn tree_body(out: &mut String, tree: &Tree, pad: &str) {
    for (id, n) in tree.iter() {
        let mut lines: Vec<String> = Vec::new();
        if let Some(l) = n.label() {
            lines.push(l.to_string());
        }
        lines.push(kind_text(n.kind()));
        let shape = match n.kind() {
            NodeKind::Action(f) | NodeKind::Condition(f) => {
                lines.push(f.to_string());
                if matches!(n.kind(), NodeKind::Action(_)) { "ellipse" } else { "note" }
            }
            k if k.is_decorator() => "diamond",
            _ => "box",
        };
        let node = quote(&format!("n{}", id.0));
        let _ = writeln!(out, "{pad}{node} [shape={shape}, label={}];", quote(&lines.join("\n")));
    }
    for (id, n) in tree.iter() {
        for c in n.children() {
            let _ = writeln!(out, "{pad}{} -> {};", quote(&format!("n{}", id.0)), quote(&format!("n{}", c.0)));
        }
    }
}

/// The network as a DOT digraph named `network`, one cluster per template.
///
/// # Errors
/// [`ExportError::Invalid`] if the network is inconsistent.
pub fn nta_to_dot(nta: &Nta) -> Result<String, ExportError> {
    crate::check(nta)?;
    let names = Names::new(nta, &uppaal::rules());
    let mut out =
        String::from("digraph network {\n  node [fontname=\"Helvetica\"];\n  edge [fontname=\"Helvetica\"];\n");
    for t in 0..nta.templates.len() {
        let _ = writeln!(out, "  subgraph {} {{", quote(&format!("cluster_{t}")));
        template_body(&mut out, nta, &names, TemplateId(t as u32), "    ");
        out.push_str("  }\n");
    }
    out.push_str("}\n");
    Ok(out)
}

/// One template of the network as a DOT digraph named after it.
///
/// # Errors
/// [`ExportError::Invalid`] if the network is inconsistent,
/// [`ExportError::NoTemplate`] if it has no template `t`.
pub fn template_to_dot(nta: &Nta, t: TemplateId) -> Result<String, ExportError> {
    crate::check(nta)?;
    if t.index() >= nta.templates.len() {
        return Err(ExportError::NoTemplate(t));
    }
    let names = Names::new(nta, &uppaal::rules());
    let mut out = format!(
        "digraph {} {{\n  node [fontname=\"Helvetica\"];\n  edge [fontname=\"Helvetica\"];\n",
        quote(&names.templates[t.index()])
    );
    template_body(&mut out, nta, &names, t, "  ");
    out.push_str("}\n");
    Ok(out)
}

fn template_body(out: &mut String, nta: &Nta, names: &Names, template_id: TemplateId, pad: &str) {
    let template_index = template_id.index();
    let t = nta.template(template_id);
    let title = match crate::process_index(nta, template_id) {
        Some(p) => format!("{} (process {})", names.templates[template_index], names.processes[p]),
        None => names.templates[template_index].to_string(),
    };
    let _ = writeln!(out, "{pad}label={};", quote(&title));
    let node = |l: usize| quote(&format!("t{template_index}_l{l}"));
    let i = &nta.interface;
    for (location_index, loc) in t.locations.iter().enumerate() {
        let mut lines = vec![names.locations[template_index][location_index].to_string()];
        let mut attrs: Vec<String> = Vec::new();
        match loc.kind {
            LocationKind::Normal => {}
            LocationKind::Urgent => {
                lines.push("[urgent]".into());
                attrs.push("style=dotted".into());
            }
            LocationKind::Committed => {
                lines.push("[committed]".into());
                attrs.push("style=dashed".into());
            }
        }
        if !loc.invariant.is_empty() {
            let mut invariant = Doc::default();
            text::clock_constraints(&mut invariant, &loc.invariant, names, Syntax::Uppaal);
            lines.push(invariant.into_string());
        }
        let terminal =
            template_id == i.root && (location_index == i.success.index() || location_index == i.failure.index());
        attrs.insert(0, format!("shape={}", if terminal { "doublecircle" } else { "ellipse" }));
        attrs.push(format!("label={}", quote(&lines.join("\n"))));
        let _ = writeln!(out, "{pad}{} [{}];", node(location_index), attrs.join(", "));
    }
    let start = quote(&format!("t{template_index}_start"));
    let _ = writeln!(out, "{pad}{start} [shape=point, label=\"\"];");
    let _ = writeln!(out, "{pad}{start} -> {};", node(t.initial.index()));
    for e in &t.edges {
        let text: Vec<String> = Label::of(e)
            .map(|label| {
                let mut text = Doc::default();
                label.write(&mut text, e, names, Syntax::Uppaal);
                text.into_string()
            })
            .collect();
        if text.is_empty() {
            let _ = writeln!(out, "{pad}{} -> {};", node(e.source.index()), node(e.target.index()));
        } else {
            let _ = writeln!(
                out,
                "{pad}{} -> {} [label={}];",
                node(e.source.index()),
                node(e.target.index()),
                quote(&text.join("\n"))
            );
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn one_top_level_graph() {
        use tbt_core::{Formula, Node};
        let leaf = |p: &str| Node::action(Formula::eventually(0.0, 5.0, Formula::prop(p)).unwrap());
        let tree = Tree::new(Node::parallel(1, 1, [leaf("a"), leaf("b")]).label("both")).unwrap();
        let nta = crate::network(&tree, Some(1.0)).unwrap();
        for text in [to_dot(&tree, &nta).unwrap(), tree_to_dot(&tree), nta_to_dot(&nta).unwrap()] {
            // Exactly one graph at depth 0: it opens on the first line and closes
            // on the last.
            let mut depth = 0i32;
            let mut closed_at_top = 0;
            for line in text.lines() {
                depth += line.matches('{').count() as i32 - line.matches('}').count() as i32;
                if depth == 0 {
                    closed_at_top += 1;
                }
            }
            assert_eq!((depth, closed_at_top), (0, 1), "{text}");
            assert_eq!(text.matches("digraph").count(), 1, "{text}");
            assert!(text.trim_end().ends_with('}'));
        }
        let both = to_dot(&tree, &nta).unwrap();
        // Three templates (the Parallel, its two children) and the environment.
        assert_eq!(both.matches("subgraph \"cluster_").count(), 2 + nta.templates.len());
    }

    #[test]
    fn quoting() {
        assert_eq!(quote("a"), "\"a\"");
        assert_eq!(quote("say \"hi\"\\n"), "\"say \\\"hi\\\"\\\\n\"");
        assert_eq!(quote("two\r\nlines"), "\"two\\nlines\"");
    }
}
