//! Exact comparisons of time differences against bounds.
//!
//! Every window test in SEMANTICS.md (`a <= t_l - t_i <= b`, `t_k - t_i < b`,
//! `t_d - t_s <= b`) is decided on the exact real value of the difference, not
//! on its rounded `f64`. With `s = fl(x - y)` and the rounding error `e` from
//! Knuth's TwoSum (`x - y = s + e` exactly), the difference is `<= b` iff
//! `s < b`, or `s == b` and `e <= 0` (round-to-nearest never moves a value past
//! a double that lies strictly between).
//!
//! ```
//! use tbt_core::time::{diff_le, diff_lt};
//! // 1.1 - 0.1 is slightly more than 1 in exact arithmetic...
//! assert!(!diff_le(1.1, 0.1, 1.0));
//! // ...while integer time stamps are exact.
//! assert!(diff_le(3.0, 0.0, 3.0) && !diff_lt(3.0, 0.0, 3.0));
//! ```

use core::cmp::Ordering;

/// Compares the exact real value of `x - y` with `b` (all finite doubles).
#[inline]
pub fn cmp_diff(x: f64, y: f64, b: f64) -> Ordering {
    let s = x - y;
    if s < b {
        return Ordering::Less;
    }
    if s > b {
        return Ordering::Greater;
    }
    // s == b (or a NaN): the sign of the TwoSum error decides. When `s` is
    // infinite (so is `b`) or a NaN, `e` is a NaN and the answer is `Equal`,
    // with no test of its own: the path stays short where it is inlined.
    let bb = s - x;
    let e = (x - (s - bb)) + (-y - bb);
    if e > 0.0 {
        Ordering::Greater
    } else if e < 0.0 {
        Ordering::Less
    } else {
        Ordering::Equal
    }
}

/// `x - y <= b`, exactly.
#[inline]
pub fn diff_le(x: f64, y: f64, b: f64) -> bool {
    cmp_diff(x, y, b) != Ordering::Greater
}

/// `x - y < b`, exactly.
#[inline]
pub fn diff_lt(x: f64, y: f64, b: f64) -> bool {
    cmp_diff(x, y, b) == Ordering::Less
}

/// `x - y >= b`, exactly.
#[inline]
pub fn diff_ge(x: f64, y: f64, b: f64) -> bool {
    cmp_diff(x, y, b) != Ordering::Less
}

/// `x - y > b`, exactly.
#[inline]
pub fn diff_gt(x: f64, y: f64, b: f64) -> bool {
    cmp_diff(x, y, b) == Ordering::Greater
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn integers_are_exact() {
        assert_eq!(cmp_diff(3.0, 0.0, 3.0), Ordering::Equal);
        assert_eq!(cmp_diff(4.0, 0.0, 3.0), Ordering::Greater);
        assert_eq!(cmp_diff(2.0, 0.0, 3.0), Ordering::Less);
        assert_eq!(cmp_diff(1.0, -1.0, 2.0), Ordering::Equal);
    }

    #[test]
    fn rounding_is_not_trusted() {
        // fl(1.0 - (-1.0)) == 2 exactly, fine; but the next double after 1.0
        // minus -1.0 rounds to 2.0 while being larger.
        let next = f64::from_bits(1.0f64.to_bits() + 1);
        assert_eq!(next - (-1.0), 2.0);
        assert_eq!(cmp_diff(next, -1.0, 2.0), Ordering::Greater);
        assert!(!diff_le(next, -1.0, 2.0));
        // 1.1 - 0.1 > 1 exactly
        assert_eq!(cmp_diff(1.1, 0.1, 1.0), Ordering::Greater);
        // 0.3 - 0.1 vs 0.2
        let exact = num(0.3) - num(0.1);
        let b = num(0.2);
        assert_eq!(cmp_diff(0.3, 0.1, 0.2), exact.cmp(&b));
    }

    #[test]
    fn infinities_and_nans_compare_equal_where_no_order_is_known() {
        let (inf, nan) = (f64::INFINITY, f64::NAN);
        // An infinite difference against an infinite bound of its sign.
        assert_eq!(cmp_diff(inf, 0.0, inf), Ordering::Equal);
        assert_eq!(cmp_diff(0.0, -inf, inf), Ordering::Equal);
        assert_eq!(cmp_diff(-inf, 1.0, -inf), Ordering::Equal);
        assert_eq!(cmp_diff(inf, inf, 0.0), Ordering::Equal);
        // A NaN anywhere.
        assert_eq!(cmp_diff(nan, 0.0, 1.0), Ordering::Equal);
        assert_eq!(cmp_diff(1.0, nan, 1.0), Ordering::Equal);
        assert_eq!(cmp_diff(1.0, 0.0, nan), Ordering::Equal);
        // Finite differences against infinite bounds keep their order.
        assert_eq!(cmp_diff(1.0, 0.0, inf), Ordering::Less);
        assert_eq!(cmp_diff(1.0, 0.0, -inf), Ordering::Greater);
        assert_eq!(cmp_diff(inf, 0.0, 1.0), Ordering::Greater);
    }

    /// A double (of moderate size) as an exact integer multiple of `2^-70`.
    fn num(x: f64) -> i128 {
        let bits = x.to_bits();
        let exp = ((bits >> 52) & 0x7ff) as i32;
        let mant = (bits & ((1 << 52) - 1)) as i128;
        let (m, e) = if exp == 0 { (mant, -1074) } else { (mant | (1 << 52), exp - 1075) };
        if m == 0 {
            return 0;
        }
        assert!((-70..20).contains(&e), "value out of the test's range");
        let v = m << (e + 70);
        if x < 0.0 { -v } else { v }
    }

    #[test]
    fn agrees_with_exact_rationals_on_small_values() {
        let vals = [0.0, 0.1, 0.2, 0.3, 0.7, 1.0, 1.1, 2.5, -0.1, -1.0, 3.3, 1e-3, 7.25];
        for &x in &vals {
            for &y in &vals {
                for &b in &vals {
                    assert_eq!(cmp_diff(x, y, b), (num(x) - num(y)).cmp(&num(b)), "{x} - {y} vs {b}");
                }
            }
        }
    }
}
