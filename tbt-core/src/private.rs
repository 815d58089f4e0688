//! Not part of the stable API: what the `tbt!` macro and its expansion use.
//! Anything here may change in any release.
//!
//! * At compile time (feature `syntax`), the macro's entry point into the
//!   parser (`parse_rust`) and the syntax trees it returns. They hold `syn`
//!   and `proc_macro2` types; they are here, and nowhere else in the public
//!   API, so that a new version of `syn` is not a breaking change of this
//!   crate.
//! * In the expansion, `prop_fn` and the const checks of `check`: helpers
//!   that only generated code calls.

#[cfg(feature = "syntax")]
pub use crate::syntax::ast::{
    Bound, BoundValue, ConstDecl, FormulaAst, IntervalAst, NodeAst, NodeKindAst, PropBody, PropDecl, SignalAst, SpecAst,
};
#[cfg(feature = "syntax")]
pub use crate::syntax::macro_input::{RustSpecs, parse_rust};
#[cfg(feature = "syntax")]
pub use crate::syntax::valid::variant_name;

/// The identity, with the type a proposition must have: the `tbt!` macro
/// passes each prop's closure through it, so that a closure of the wrong type
/// is reported at the closure.
#[inline]
pub fn prop_fn<S: ?Sized, F: Fn(&S) -> bool>(f: F) -> F {
    f
}

/// The rules of the tree, as `const fn`s: `tbt!` checks the bounds written as
/// Rust constants with `const _: () = check::interval(0.0, T as f64);`, so
/// that a wrong constant fails the build. The texts are those of
/// [`crate::IntervalError`] and [`crate::TreeErrorKind`].
pub mod check {
    /// `0 <= a < b < inf`, checked in the order of [`crate::Interval::new`].
    #[allow(clippy::eq_op)]
    pub const fn interval(a: f64, b: f64) {
        if a != a || b != b {
            panic!("interval bound is not a number");
        }
        if a < 0.0 {
            panic!("interval lower bound is negative (expected 0 <= a < b < inf)");
        }
        if a == f64::INFINITY || b == f64::INFINITY {
            panic!("interval is unbounded (expected 0 <= a < b < inf)");
        }
        if a == b {
            panic!("interval is empty: a == b (expected 0 <= a < b < inf)");
        }
        if a > b {
            panic!("interval is reversed: a > b (expected 0 <= a < b < inf)");
        }
    }

    /// `0 < b < inf`.
    pub const fn timeout(b: f64) {
        if !(b > 0.0 && b < f64::INFINITY) {
            panic!("timeout bound is out of range: expected 0 < b < inf");
        }
    }

    /// `retry(n)` with `n >= 1`.
    pub const fn retry(n: u64) {
        if n < 1 {
            panic!("retry count must be at least 1");
        }
    }

    /// `repeat(n)` with `n >= 1`.
    pub const fn repeat(n: u64) {
        if n < 1 {
            panic!("repeat count must be at least 1");
        }
    }

    /// `1 <= M <= N` and `1 <= K <= N - M + 1`.
    pub const fn parallel(m: usize, k: usize, n: usize) {
        if m < 1 || m > n {
            panic!("parallel success threshold M is out of range: expected 1 <= M <= N (the number of children)");
        }
        if k < 1 || k > n - m + 1 {
            panic!("parallel failure threshold K is out of range: expected 1 <= K <= N - M + 1");
        }
    }
}

#[cfg(test)]
mod tests {
    use super::check;
    use crate::formula::{Interval, IntervalError};

    fn panic_text(f: impl FnOnce() + std::panic::UnwindSafe) -> Option<String> {
        let prev = std::panic::take_hook();
        std::panic::set_hook(Box::new(|_| {}));
        let r = std::panic::catch_unwind(f);
        std::panic::set_hook(prev);
        r.err().map(|p| p.downcast_ref::<&str>().map(|s| s.to_string()).unwrap_or_default())
    }

    #[test]
    fn const_checks_agree_with_interval_new() {
        let cases =
            [(0.0, 1.0), (-1.0, 2.0), (2.0, 1.0), (1.0, 1.0), (0.0, f64::INFINITY), (f64::NAN, 1.0), (0.5, 0.75)];
        for (a, b) in cases {
            let expected = Interval::new(a, b).err().map(|e: IntervalError| e.to_string());
            assert_eq!(panic_text(move || check::interval(a, b)), expected, "[{a}, {b}]");
        }
    }

    #[test]
    fn const_checks_of_counts() {
        assert!(panic_text(|| check::retry(1)).is_none());
        assert_eq!(panic_text(|| check::retry(0)).as_deref(), Some("retry count must be at least 1"));
        assert!(panic_text(|| check::parallel(2, 1, 2)).is_none());
        assert!(panic_text(|| check::parallel(3, 1, 2)).unwrap().starts_with("parallel success threshold M"));
        assert!(panic_text(|| check::parallel(2, 2, 2)).unwrap().starts_with("parallel failure threshold K"));
        assert!(panic_text(|| check::timeout(0.0)).is_some());
        assert!(panic_text(|| check::timeout(0.5)).is_none());
    }
}
