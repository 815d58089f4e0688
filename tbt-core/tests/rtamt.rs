//! Cross-check with rtamt: the offline discrete-time robustness rtamt
//! computes on the `BENCH.md` trace (`rtamt/fixture.json`, written by
//! `rtamt/make_fixture.sh`) against `tbt_core::robustness::signal`, value by
//! value, exactly — until included: rtamt 0.4.10's discrete-time until
//! (`visitTimedUntil` of its offline evaluator) takes `phi` on `[i, l)`,
//! like ours, so `F3` agrees as written, and `F3_phi_at_l` checks the
//! reading with `phi` also at `l` (`phi until (phi && psi)`).
//!
//! When rtamt is installed, `fresh_rtamt_run_agrees` also runs it on a trace
//! of another length and compares that too; without rtamt it says so and
//! passes, unless `TBT_REQUIRE_TOOLS=1`.

#[path = "../benches/workload/mod.rs"]
mod workload;

use std::path::{Path, PathBuf};
use std::process::Command;

use serde_json::Value;
use tbt_core::props::Comparison::{self, Ge, Gt, Le, Lt};
use tbt_core::{Formula, Props, robustness};
use workload::Xy;

fn ev(a: f64, b: f64, f: Formula) -> Formula {
    Formula::eventually(a, b, f).expect("valid interval")
}

fn alw(a: f64, b: f64, f: Formula) -> Formula {
    Formula::always(a, b, f).expect("valid interval")
}

fn until(f: Formula, a: f64, b: f64, g: Formula) -> Formula {
    Formula::until(f, a, b, g).expect("valid interval")
}

/// The propositions of the formulas below: `NAME` is `lhs OP c`.
fn props() -> Props<Xy> {
    let x = |s: &Xy| s.x;
    let y = |s: &Xy| s.y;
    let mut p = Props::new();
    let mut add = |name: &str, lhs: fn(&Xy) -> f64, op: Comparison, c: f64| {
        p = std::mem::take(&mut p).with_comparison(name, lhs, op, move |_: &Xy| c);
    };
    add("x_ge_090", x, Ge, 0.9);
    add("x_le_095", x, Le, 0.95);
    add("x_ge_050", x, Ge, 0.5);
    add("y_ge_090", y, Ge, 0.9);
    add("sum_le_150", |s| s.x + s.y, Le, 1.5);
    add("y_le_080", y, Le, 0.8);
    add("y_gt_095", y, Gt, 0.95);
    add("x_ge_020", x, Ge, 0.2);
    add("y_ge_080", y, Ge, 0.8);
    add("close", |s| (s.x - s.y).abs(), Le, 0.01);
    add("x_ge_030", x, Ge, 0.3);
    add("y_lt_060", y, Lt, 0.6);
    for th in workload::F5_THRESHOLDS {
        add(&format!("x_ge_{:03}", (th * 100.0).round() as u32), x, Ge, th);
    }
    p
}

/// The formula of each fixture entry, built with tbt-core.
fn formula(name: &str) -> Formula {
    let p = Formula::prop;
    match name {
        "F1" => workload::f1(),
        "F2" => workload::f2(),
        "F3" => workload::f3(),
        // rtamt's reading with phi also at l: phi until (phi && psi).
        "F3_phi_at_l" => until(p("x_ge_050"), 0.0, 10.0, p("x_ge_050").and(p("y_ge_090"))),
        "F4" => workload::f4(),
        "F5" => workload::f5(),
        "G1" => alw(2.0, 8.0, p("sum_le_150")),
        "G2" => ev(0.0, 5.0, p("x_ge_090")).implies(alw(1.0, 4.0, p("y_le_080"))),
        "G3" => ev(3.0, 7.0, p("y_gt_095")).not(),
        "G4" => until(p("x_ge_020"), 2.0, 6.0, p("y_ge_080")),
        "G5" => alw(0.0, 20.0, ev(0.0, 5.0, p("x_ge_090")).or(ev(0.0, 5.0, p("y_ge_090")))),
        "G6" => ev(0.0, 10.0, p("close")),
        "G7" => p("x_ge_030").and(p("y_lt_060")),
        other => panic!("no formula for fixture entry {other}"),
    }
}

fn number(v: &Value) -> f64 {
    match v {
        Value::String(s) if s == "inf" => f64::INFINITY,
        Value::String(s) if s == "-inf" => f64::NEG_INFINITY,
        v => v.as_f64().unwrap_or_else(|| panic!("not a number: {v}")),
    }
}

/// Compares every value of a fixture document; returns how many.
fn check(doc: &Value) -> usize {
    let n = doc["n"].as_u64().expect("n") as usize;
    assert_eq!(number(&doc["u0"]), workload::uniform(0), "the script's trace is BENCH.md's");
    assert_eq!(number(&doc["u1"]), workload::uniform(1));
    let trace = workload::trace(n);
    let props = props();
    let mut compared = 0;
    let entries = doc["formulas"].as_array().expect("formulas");
    assert!(entries.len() >= 12);
    for e in entries {
        let name = e["name"].as_str().expect("name");
        let want: Vec<f64> = e["values"].as_array().expect("values").iter().map(number).collect();
        assert_eq!(want.len(), n, "{name}");
        let f = formula(name);
        let got = robustness::signal(&f, &props, trace.iter().enumerate().map(|(i, s)| (i as f64, s))).expect("valid");
        for (i, (g, w)) in got.iter().zip(&want).enumerate() {
            assert!(g == w, "{name} ({f}) at {i}: tbt {g:e}, rtamt {w:e}");
        }
        // Both signs occur, so the comparison is not trivial.
        assert!(want.iter().any(|&v| v > 0.0) && want.iter().any(|&v| v < 0.0), "{name}");
        compared += n;
    }
    compared
}

fn here() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/rtamt")
}

#[test]
fn fixture_values_agree_exactly() {
    let text = std::fs::read_to_string(here().join("fixture.json")).expect("fixture.json is committed");
    let doc: Value = serde_json::from_str(&text).expect("valid JSON");
    assert_eq!(doc["rtamt"], "0.4.10");
    assert_eq!(check(&doc), 13 * 2000);
    // The two readings of until differ on this trace, so agreeing on both
    // tells them apart: rtamt's discrete-time until takes phi on [i, l), as
    // ours does, and `phi until (phi && psi)` is the reading with phi at l.
    let values = |name: &str| {
        doc["formulas"].as_array().expect("formulas").iter().find(|e| e["name"] == name).expect(name)["values"].clone()
    };
    let (plain, at_l) = (values("F3"), values("F3_phi_at_l"));
    let differ = plain.as_array().unwrap().iter().zip(at_l.as_array().unwrap()).filter(|(a, b)| a != b).count();
    assert!(differ > 100, "{differ}");
}

#[test]
fn fresh_rtamt_run_agrees() {
    let required = std::env::var("TBT_REQUIRE_TOOLS").is_ok_and(|v| v == "1");
    let python = std::env::var("PYTHON").unwrap_or_else(|_| "python3".to_string());
    let has_rtamt = Command::new(&python).args(["-c", "import rtamt"]).output().is_ok_and(|o| o.status.success());
    if !has_rtamt {
        assert!(
            !required,
            "TBT_REQUIRE_TOOLS=1 but rtamt is not installed (bash tbt-core/tests/rtamt/make_fixture.sh installs it)"
        );
        println!("skipped: rtamt is not installed for {python}");
        return;
    }
    let out = std::env::temp_dir().join(format!("tbt-rtamt-{}.json", std::process::id()));
    let status = Command::new(&python)
        .arg(here().join("make_fixture.py"))
        .args(["733", out.to_str().expect("UTF-8 path")])
        .status()
        .expect("python runs");
    assert!(status.success(), "make_fixture.py failed");
    let doc: Value = serde_json::from_str(&std::fs::read_to_string(&out).expect("written")).expect("valid JSON");
    let _ = std::fs::remove_file(&out);
    assert_eq!(check(&doc), 13 * 733);
}
