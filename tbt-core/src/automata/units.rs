//! Time units: how the time bounds of a tree become the integer clock
//! constants of a network (SEMANTICS.md 5).
//!
//! A network counts time in ticks of its time unit ([`Nta::time_unit`]): a
//! bound `b` is `n` ticks of `u` when `b` is `n·u` up to a relative error of
//! `1e-9` ([`to_ticks`]). [`exact_time_unit`] finds the unit with which every
//! bound of a tree is an exact number of ticks: the largest power of two that
//! divides them all. Ticks are what a model checker reads, so an exported
//! network is bound by its integers.
//!
//! A simulation is not: the network it runs numbers the tree's time
//! constants by rank instead (constant `n` is the `n`-th smallest bound, `0`
//! is zero), and compares a clock `t - t_reset` with the bound itself, exactly
//! ([`crate::time::cmp_diff`]). Ranks keep the order of the bounds, which is
//! all the construction relies on (it never adds or scales clock constants),
//! so the simulated network decides as the ticked one would, for any finite
//! bounds and time stamps.
//!
//! [`Nta::time_unit`]: super::Nta::time_unit

use super::{AutomataError, Limit};
use crate::tree::{NodeKind, Tree};

/// Converts a time bound to ticks of `unit`: `round(b / unit)` if
/// `|b - n·unit| <= 1e-9 · max(|b|, unit)` (SEMANTICS.md 5), else an error naming `what`.
pub fn to_ticks(b: f64, unit: f64, what: &str) -> Result<i64, AutomataError> {
    ticks_of(b, unit, || what.to_string())
}

/// [`to_ticks`], with the description made only for an error.
fn ticks_of(b: f64, unit: f64, what: impl FnOnce() -> String) -> Result<i64, AutomataError> {
    if !(unit > 0.0 && unit.is_finite()) {
        return Err(AutomataError::BadUnit(unit));
    }
    let n = (b / unit).round();
    if !n.is_finite() || n.abs() >= 9.0e15 {
        return Err(AutomataError::TooLarge(Limit::Ticks { what: what(), bound: b, unit }));
    }
    if (b - n * unit).abs() > 1e-9 * b.abs().max(unit) {
        return Err(AutomataError::TimeUnit { what: what(), bound: b, unit });
    }
    Ok(n as i64)
}

/// The exponent `e` of the lowest set bit of a finite nonzero double `b = m·2^e`.
fn low_bit_exponent(b: f64) -> i32 {
    let bits = b.abs().to_bits();
    let exponent = ((bits >> 52) & 0x7ff) as i32;
    let fraction = bits & ((1u64 << 52) - 1);
    let (mantissa, e) = if exponent == 0 { (fraction, -1074) } else { (fraction | (1u64 << 52), exponent - 1075) };
    e + mantissa.trailing_zeros() as i32
}

/// `2^e` as a double (for `-1074 <= e <= 1023`).
fn pow2(e: i32) -> f64 {
    if e >= -1022 { f64::from_bits(((e + 1023) as u64) << 52) } else { f64::from_bits(1u64 << (e + 1074)) }
}

/// Every time bound of the tree (interval bounds of its leaves, timeout bounds),
/// with a description of each.
pub(crate) fn time_bounds(tree: &Tree) -> Vec<(f64, String)> {
    let mut out = Vec::new();
    for (id, n) in tree.iter() {
        match n.kind() {
            NodeKind::Action(f) | NodeKind::Condition(f) => {
                for b in super::leaf::time_constants(f) {
                    out.push((b, format!("{id}: interval bound")));
                }
            }
            NodeKind::Timeout(b) => out.push((*b, format!("{id}: timeout bound"))),
            _ => {}
        }
    }
    out
}

/// The largest power of two of which every time bound of the tree is an
/// integer multiple: with it, clock constants in ticks are exact. `1` for a
/// tree without time bounds.
pub fn exact_time_unit(tree: &Tree) -> Result<f64, AutomataError> {
    let bounds = time_bounds(tree);
    let nonzero: Vec<&(f64, String)> = bounds.iter().filter(|(b, _)| *b != 0.0).collect();
    let Some(lowest) = nonzero.iter().map(|(b, _)| low_bit_exponent(*b)).min() else {
        return Ok(1.0);
    };
    let unit = pow2(lowest);
    for (b, what) in nonzero {
        if (b / unit).abs() >= 9.0e15 {
            return Err(AutomataError::TooLarge(Limit::ExactTicks { what: what.clone(), bound: *b, unit }));
        }
    }
    Ok(unit)
}

/// How the builder writes a time bound as a clock constant.
#[derive(Clone, Debug)]
pub(crate) enum ClockScale {
    /// Ticks of a time unit (what a model checker reads).
    Ticks(f64),
    /// Ranks among the tree's time constants (sorted, distinct, `0.0`
    /// first): the network a simulation runs.
    Ranks(Vec<f64>),
}

impl ClockScale {
    /// The ranks of the time constants of `tree`.
    pub(crate) fn ranks(tree: &Tree) -> ClockScale {
        let mut constants: Vec<f64> = time_bounds(tree).into_iter().map(|(b, _)| b).collect();
        constants.push(0.0);
        constants.sort_by(f64::total_cmp);
        constants.dedup_by(|a, b| a == b);
        ClockScale::Ranks(constants)
    }

    /// The clock constant of the time bound `bound` (described by `what`).
    pub(crate) fn constant(&self, bound: f64, what: impl FnOnce() -> String) -> Result<i64, AutomataError> {
        match self {
            ClockScale::Ticks(unit) => ticks_of(bound, *unit, what),
            ClockScale::Ranks(constants) => {
                let rank = constants.partition_point(|&c| c < bound);
                match constants.get(rank) {
                    Some(&c) if c == bound => Ok(rank as i64),
                    // Every bound of the tree is ranked; a miss is a bug.
                    _ => Err(AutomataError::TimeUnit { what: what(), bound, unit: f64::NAN }),
                }
            }
        }
    }

    /// The time unit of the network: the unit of ticks, `1` for ranks.
    pub(crate) fn unit(&self) -> f64 {
        match self {
            ClockScale::Ticks(unit) => *unit,
            ClockScale::Ranks(_) => 1.0,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{Formula, Node};

    #[test]
    fn ranks_keep_the_order_of_any_bounds() {
        let f = Formula::eventually(0.3, 0.5, Formula::always(0.0, 1e-300, Formula::prop("p")).unwrap()).unwrap();
        let tree = Tree::new(Node::timeout(1e300, Node::action(f))).unwrap();
        assert!(exact_time_unit(&tree).is_err(), "no unit of the model's integers fits");
        let scale = ClockScale::ranks(&tree);
        let rank = |b: f64| scale.constant(b, String::new).unwrap();
        assert_eq!([rank(0.0), rank(1e-300), rank(0.3), rank(0.5), rank(1e300)], [0, 1, 2, 3, 4]);
        assert!(scale.constant(0.4, String::new).is_err());
    }
}
