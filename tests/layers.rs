//! The layers of ARCHITECTURE.md point one way: this test reads the sources
//! and fails when a module imports one it must not.
//!
//! * Inside tbt-core, every top-level module has a rank; a module may use
//!   only modules of a lower rank (or itself). Formats may not use engines.
//! * tbt-core depends on no other crate of the workspace.
//! * The printers (tbt-uppaal) never use tbt-core's engines: they print the
//!   network they are given.
//! * The macro (tbt-macros) has no semantics: it uses only the syntax layer
//!   and the data it turns into tokens.
//! * The `tbt` library has no command-line dependency.

use std::collections::BTreeMap;
use std::fs;
use std::path::{Path, PathBuf};

/// tbt-core's modules and their ranks (lower ranks are used by higher ones).
const RANKS: &[(&str, u32)] = &[
    ("ternary", 0),
    ("time", 0),
    ("node_id", 0),
    ("formula", 1),
    ("tree", 2),
    ("props", 3),
    ("trace", 3),
    ("status", 3),
    ("typed", 4),
    ("engine", 4),
    ("execute", 5),
    ("monitor", 6),
    ("offline", 6),
    ("automata", 6),
    ("robustness", 6),
    ("interchange", 7),
    ("csv", 7),
    ("replay", 8),
    ("spec", 8),
    ("syntax", 8),
    // `__private` (file `private.rs`): what only `tbt!` and its expansion use.
    ("private", 9),
];

/// Modules that parse and print: they may not run an engine.
const FORMATS: &[&str] = &["interchange", "csv"];
/// Modules that compute a semantics.
const ENGINES: &[&str] = &["engine", "execute", "monitor", "offline", "automata", "robustness"];

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

fn rust_files(dir: &Path, out: &mut Vec<PathBuf>) {
    let mut entries: Vec<_> = fs::read_dir(dir).unwrap().map(|e| e.unwrap().path()).collect();
    entries.sort();
    for p in entries {
        if p.is_dir() {
            rust_files(&p, out);
        } else if p.extension().is_some_and(|e| e == "rs") {
            out.push(p);
        }
    }
}

/// The code lines of a file (comments and doc comments left out).
fn code_lines(path: &Path) -> Vec<(usize, String)> {
    fs::read_to_string(path)
        .unwrap()
        .lines()
        .enumerate()
        .filter(|(_, l)| !l.trim_start().starts_with("//"))
        .map(|(i, l)| (i + 1, l.to_string()))
        .collect()
}

/// Every `prefix::name` in `line`, as `name`.
fn paths_after<'a>(line: &'a str, prefix: &str) -> Vec<&'a str> {
    let mut out = Vec::new();
    let mut rest = line;
    while let Some(i) = rest.find(prefix) {
        let before = rest[..i].chars().last();
        rest = &rest[i + prefix.len()..];
        if before.is_some_and(|c| c.is_alphanumeric() || c == '_') {
            continue;
        }
        let end = rest.find(|c: char| !(c.is_alphanumeric() || c == '_')).unwrap_or(rest.len());
        out.push(&rest[..end]);
    }
    out
}

/// The top-level module of a file of tbt-core/src.
fn module_of(src: &Path, file: &Path) -> Option<String> {
    let rel = file.strip_prefix(src).unwrap();
    let first = rel.components().next()?.as_os_str().to_str()?.to_string();
    let name = first.strip_suffix(".rs").unwrap_or(&first).to_string();
    (name != "lib").then_some(name)
}

#[test]
fn tbt_core_modules_use_only_lower_layers() {
    let ranks: BTreeMap<&str, u32> = RANKS.iter().copied().collect();
    let src = root().join("tbt-core/src");
    let mut files = Vec::new();
    rust_files(&src, &mut files);
    let mut broken = Vec::new();
    let mut seen = 0;
    for file in &files {
        let Some(module) = module_of(&src, file) else { continue };
        let Some(&rank) = ranks.get(module.as_str()) else {
            broken.push(format!("{}: the module `{module}` has no rank in tests/layers.rs", file.display()));
            continue;
        };
        for (line_no, line) in code_lines(file) {
            for used in paths_after(&line, "crate::") {
                seen += 1;
                if used == module {
                    continue;
                }
                let Some(&used_rank) = ranks.get(used) else {
                    // Items re-exported at the crate root are checked where they are defined.
                    continue;
                };
                let format_uses_engine = FORMATS.contains(&module.as_str()) && ENGINES.contains(&used);
                if used_rank >= rank || format_uses_engine {
                    broken.push(format!(
                        "{}:{line_no}: `{module}` (rank {rank}) uses `{used}` (rank {used_rank})",
                        file.display()
                    ));
                }
            }
        }
    }
    assert!(seen > 50, "the scan found only {seen} crate paths: it reads the wrong files");
    assert!(broken.is_empty(), "layer violations:\n{}", broken.join("\n"));
}

/// `name = …` dependency lines of a manifest's `[dependencies]` table.
fn normal_dependencies(manifest: &str) -> Vec<String> {
    let text = fs::read_to_string(root().join(manifest)).unwrap();
    let mut in_deps = false;
    let mut out = Vec::new();
    for line in text.lines() {
        let line = line.trim();
        if line.starts_with('[') {
            in_deps = line == "[dependencies]";
        } else if in_deps && let Some((name, _)) = line.split_once('=') {
            out.push(name.trim().to_string());
        }
    }
    out
}

#[test]
fn crates_depend_only_downwards() {
    let core = normal_dependencies("tbt-core/Cargo.toml");
    assert!(core.contains(&"serde".to_string()), "the manifest scan is broken: {core:?}");
    assert!(!core.iter().any(|d| d.starts_with("tbt")), "tbt-core depends on a workspace crate: {core:?}");
    let facade = normal_dependencies("Cargo.toml");
    for cli in ["clap", "miette", "quick-xml", "indicatif", "tbt-uppaal", "tbt-cli"] {
        assert!(!facade.iter().any(|d| d == cli), "the tbt library depends on `{cli}`");
    }
    let macros = normal_dependencies("tbt-macros/Cargo.toml");
    assert!(!macros.iter().any(|d| d == "tbt-uppaal" || d == "tbt-verify"), "the macro depends on {macros:?}");
}

/// Every `tbt_core::name` a crate's sources use.
fn core_modules_used(dir: &str) -> Vec<(String, String)> {
    let mut files = Vec::new();
    rust_files(&root().join(dir), &mut files);
    let mut out = Vec::new();
    for file in files {
        for (line_no, line) in code_lines(&file) {
            for used in paths_after(&line, "tbt_core::") {
                out.push((format!("{}:{line_no}", file.display()), used.to_string()));
            }
        }
    }
    out
}

#[test]
fn printers_and_the_macro_never_use_engines() {
    let printer = core_modules_used("tbt-uppaal/src");
    assert!(printer.iter().any(|(_, m)| m == "automata"), "the printer scan is broken");
    for (at, used) in &printer {
        let engine = ["monitor", "offline", "replay", "robustness"].contains(&used.as_str());
        assert!(!engine, "{at}: the printer uses `{used}`");
    }
    let macro_uses = core_modules_used("tbt-macros/src");
    // The macro enters the syntax layer through its hidden module.
    assert!(macro_uses.iter().any(|(_, m)| m == "__private"), "the macro scan is broken");
    for (at, used) in &macro_uses {
        assert!(
            !["monitor", "offline", "automata", "replay", "robustness", "interchange"].contains(&used.as_str()),
            "{at}: the macro uses `{used}`"
        );
    }
}
