//! Test support shared by the workspace's test suites (never a dependency of
//! a library).
//!
//! Some tests compare `tbt` with an external program — a model checker
//! (UTAP, TChecker), Graphviz, a Python STL monitor. Where the program is not
//! installed such a test cannot run, and it must not pretend to pass
//! silently:
//!
//! * [`external_tool`] finds the program (an environment variable naming it,
//!   or the `PATH`);
//! * where it is missing, the test is **skipped with a record**: a message on
//!   stderr, and a line appended to the file named by `TBT_SKIPPED` (CI sets
//!   it and prints the list at the end of its run);
//! * with `TBT_REQUIRE_TOOLS=1` a missing program fails the test instead.
//!
//! ```
//! // A program that exists nowhere is not on the PATH; `external_tool` would
//! // skip a test that needs it (or, under TBT_REQUIRE_TOOLS=1, fail it).
//! assert!(tbt_testkit::on_path("no-such-tool-anywhere").is_none());
//! ```

use std::fs::OpenOptions;
use std::io::Write;
use std::path::{Path, PathBuf};

/// The environment variable that turns a skip into a failure when it is `1`.
pub const REQUIRE: &str = "TBT_REQUIRE_TOOLS";
/// The environment variable naming the file where skips are recorded.
pub const SKIPPED: &str = "TBT_SKIPPED";

/// The external program `program`: the path in the environment variable
/// `env_var` if it is set, else `program` found on the `PATH`.
///
/// Where it is missing, `test` (the name of the test that needs it) is
/// skipped with a record ([`skip`]) and `None` is returned.
///
/// # Panics
/// Where the program is missing and `TBT_REQUIRE_TOOLS=1`.
pub fn external_tool(env_var: &str, program: &str, test: &str) -> Option<PathBuf> {
    if let Some(p) = std::env::var_os(env_var) {
        let p = PathBuf::from(p);
        if p.is_file() {
            return Some(p);
        }
        skip(test, &format!("{env_var}={} is not a file", p.display()));
        return None;
    }
    if let Some(found) = on_path(program) {
        return Some(found);
    }
    skip(test, &format!("`{program}` is not installed (put it on the PATH or set {env_var})"));
    None
}

/// `program` on the `PATH`, if it is there.
pub fn on_path(program: &str) -> Option<PathBuf> {
    let path = std::env::var_os("PATH")?;
    std::env::split_paths(&path).map(|dir| dir.join(program)).find(|p| is_executable(p))
}

fn is_executable(p: &Path) -> bool {
    #[cfg(unix)]
    {
        use std::os::unix::fs::PermissionsExt;
        p.metadata().is_ok_and(|m| m.is_file() && m.permissions().mode() & 0o111 != 0)
    }
    #[cfg(not(unix))]
    {
        p.is_file()
    }
}

/// Records that `test` is skipped because of `why`: on stderr, and in the
/// file named by `TBT_SKIPPED` if it is set.
///
/// # Panics
/// When `TBT_REQUIRE_TOOLS=1`: then nothing may be skipped.
pub fn skip(test: &str, why: &str) {
    if std::env::var(REQUIRE).is_ok_and(|v| v == "1") {
        panic!("{test}: {why}, and {REQUIRE}=1 forbids skipping it");
    }
    eprintln!("skipped {test}: {why}");
    if let Some(file) = std::env::var_os(SKIPPED)
        && let Ok(mut f) = OpenOptions::new().create(true).append(true).open(file)
    {
        let _ = writeln!(f, "{test}: {why}");
    }
}
