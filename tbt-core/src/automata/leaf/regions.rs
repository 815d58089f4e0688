//! Regions of the leaf clock over its constants, and the clock constraints
//! of a run of regions: how a leaf's machine splits time (see the module
//! docs of the leaf automata).

use std::cmp::Ordering;

use super::ClockBound;

/// A clock region over the sorted constants `c_0 = 0 < c_1 < ... < c_m`:
/// `2j` is the point `x = c_j`, `2j + 1` the open interval `(c_j, c_{j+1})`
/// (`(c_m, inf)` for `j = m`).
pub(super) fn region_cmp(region: usize, consts: &[f64], c: f64) -> Ordering {
    let j = consts.iter().position(|&k| k == c).expect("a listed constant");
    region.cmp(&(2 * j))
}

/// The supremum of a region of `x` (`r >= 1`): the bound and whether it is
/// attained, or `None` for the last, unbounded region.
fn region_sup(region: usize, consts: &[f64]) -> Option<(f64, bool)> {
    if region.is_multiple_of(2) {
        Some((consts[region / 2], true))
    } else {
        consts.get((region - 1) / 2 + 1).map(|&c| (c, false))
    }
}

/// `false` if no clock values with `x` in `region` have every pending hold
/// clock `y` in its region (`y <= x`: a hold clock is reset at or after the
/// leaf's start).
pub(super) fn feasible(region: usize, consts: &[f64], ys: &[(usize, f64, Ordering)]) -> bool {
    let Some((sup, attained)) = region_sup(region, consts) else {
        return true;
    };
    ys.iter().all(|&(_, d, ord)| match ord {
        Ordering::Less => true,
        Ordering::Equal => sup > d || (sup == d && attained),
        Ordering::Greater => sup > d,
    })
}

/// The clock constraints of the regions `r1..=r2` (with `r1 >= 1`: the clock
/// is known to be positive).
pub(super) fn interval(r1: usize, r2: usize, consts: &[f64]) -> Vec<ClockBound> {
    use crate::automata::CmpOp::*;
    let m = consts.len() - 1;
    if r1 == r2 && r1.is_multiple_of(2) {
        return vec![ClockBound { op: Eq, bound: consts[r1 / 2] }];
    }
    let mut out = Vec::new();
    if r1.is_multiple_of(2) {
        out.push(ClockBound { op: Ge, bound: consts[r1 / 2] });
    } else if r1 > 1 {
        out.push(ClockBound { op: Gt, bound: consts[(r1 - 1) / 2] });
    }
    if r2.is_multiple_of(2) {
        out.push(ClockBound { op: Le, bound: consts[r2 / 2] });
    } else if (r2 - 1) / 2 < m {
        out.push(ClockBound { op: Lt, bound: consts[(r2 - 1) / 2 + 1] });
    }
    out
}
