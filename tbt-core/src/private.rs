//! Not part of the stable API: what the `tbt!` macro and its expansion use.
//! Anything here may change in any release.
//!
//! * At compile time (feature `syntax`), the macro's entry point into the
//!   parser (`parse_rust`) and the syntax trees it returns. They hold `syn`
//!   and `proc_macro2` types; they are here, and nowhere else in the public
//!   API, so that a new version of `syn` is not a breaking change of this
//!   crate.
//! * In the expansion, `prop_fn`, the const checks of `check`, and the
//!   robustness of a comparison prop (`robustness_fn`, `sides` and the two
//!   traits `NumericSides` and `OtherSides`): helpers that only generated
//!   code calls.
//! * At compile time, the typed network of a spec (`typed_network`) and the
//!   data model it is made of (`network`), which the macro prints as Rust;
//!   the generated code calls [`crate::typed`] at run time.

#[cfg(feature = "syntax")]
pub use crate::syntax::ast::{
    Bound, BoundValue, ConstDecl, FormulaAst, IntervalAst, NodeAst, NodeKindAst, PropBody, PropDecl, SignalAst, SpecAst,
};
#[cfg(feature = "syntax")]
pub use crate::syntax::macro_input::{RustComparison, RustSpecs, parse_rust, rust_comparison};
#[cfg(feature = "syntax")]
pub use crate::syntax::typed::{TypedNetwork, typed_network};
#[cfg(feature = "syntax")]
pub use crate::syntax::valid::variant_name;
/// The data model of networks, as the macro reads the typed network it prints
/// (the macro reaches tbt-core only through this module).
#[cfg(feature = "syntax")]
pub mod network {
    pub use crate::automata::EdgeEvent;
    pub use crate::automata::model::*;
}

#[cfg(feature = "std")]
use crate::props::Comparison;

/// The identity, with the type a proposition must have: the `tbt!` macro
/// passes each prop's closure through it, so that a closure of the wrong type
/// is reported at the closure.
#[inline]
pub fn prop_fn<S: ?Sized, F: Fn(&S) -> bool>(f: F) -> F {
    f
}

/// The identity, with the type a robustness function must have.
#[inline]
pub fn robustness_fn<S: ?Sized, F: Fn(&S) -> f64>(f: F) -> F {
    f
}

#[cfg(feature = "std")]
/// The two sides of a comparison prop of `tbt!`, `lhs OP rhs`, borrowed.
///
/// The expansion calls `(&sides(&(lhs), &(rhs))).robustness(op)` with both
/// traits in scope: when both sides are numbers ([`Real`]), method lookup
/// finds [`NumericSides`] first (no auto-reference needed), and the
/// robustness is the difference of the sides ([`Comparison::robustness`]);
/// otherwise only [`OtherSides`] applies, and the prop is Boolean.
pub struct Sides<'a, L: ?Sized, R: ?Sized>(pub &'a L, pub &'a R);

#[cfg(feature = "std")]
/// The sides of `lhs OP rhs`; the bound gives a literal side the type it has
/// in the comparison itself.
#[inline]
pub fn sides<'a, L: PartialOrd<R> + ?Sized, R: ?Sized>(lhs: &'a L, rhs: &'a R) -> Sides<'a, L, R> {
    Sides(lhs, rhs)
}

/// A side of a comparison that is a number: its value as `f64`.
pub trait Real {
    /// The value as `f64` (rounded for the wide integers).
    fn real(&self) -> f64;
}

macro_rules! real {
    ($($t:ty),*) => {
        $(impl Real for $t {
            #[inline]
            fn real(&self) -> f64 {
                *self as f64
            }
        })*
    };
}
real!(f64, f32, i8, i16, i32, i64, i128, isize, u8, u16, u32, u64, u128, usize);

impl<T: Real + ?Sized> Real for &T {
    #[inline]
    fn real(&self) -> f64 {
        (**self).real()
    }
}

#[cfg(feature = "std")]
/// The robustness of a comparison of numbers: the difference of its sides.
pub trait NumericSides {
    /// `op.robustness(lhs, rhs)` on the sides as `f64`.
    fn robustness(&self, op: Comparison) -> f64;
}

#[cfg(feature = "std")]
impl<L: Real + ?Sized, R: Real + ?Sized> NumericSides for Sides<'_, L, R> {
    #[inline]
    fn robustness(&self, op: Comparison) -> f64 {
        op.robustness(self.0.real(), self.1.real())
    }
}

#[cfg(feature = "std")]
/// The robustness of a comparison of other types: `±∞` by its truth value.
pub trait OtherSides {
    /// `+∞` if `lhs OP rhs`, else `-∞`.
    fn robustness(&self, op: Comparison) -> f64;
}

#[cfg(feature = "std")]
impl<L: PartialOrd<R> + ?Sized, R: ?Sized> OtherSides for &Sides<'_, L, R> {
    #[inline]
    fn robustness(&self, op: Comparison) -> f64 {
        let (l, r) = (self.0, self.1);
        crate::props::boolean_robustness(match op {
            Comparison::Lt => l < r,
            Comparison::Le => l <= r,
            Comparison::Ge => l >= r,
            Comparison::Gt => l > r,
        })
    }
}

/// Its input, when tbt-core has the feature `std`; nothing otherwise: `tbt!`
/// wraps in it the items that need `std` (the tree, `Spec`, `Monitor`), so
/// that the expansion builds without `std` too.
#[cfg(feature = "std")]
#[doc(hidden)]
#[macro_export]
macro_rules! __with_std {
    ($($item:tt)*) => { $($item)* };
}

/// Its input, when tbt-core has the feature `std`; nothing otherwise.
#[cfg(not(feature = "std"))]
#[doc(hidden)]
#[macro_export]
macro_rules! __with_std {
    ($($item:tt)*) => {};
}

pub use crate::__with_std as with_std;

/// The standard library, for the items of the expansion that need it: named
/// through this path, they build in a `#![no_std]` crate too, when another
/// crate of the build turns on `std`.
#[cfg(feature = "std")]
pub extern crate std;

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
