//! Time units: how the time bounds of a tree become the integer clock
//! constants of a network (SEMANTICS.md 5).
//!
//! A network counts time in ticks of its time unit ([`Nta::time_unit`]): a
//! bound `b` is `n` ticks of `u` when `b` is `n·u` up to a relative error of
//! `1e-9` ([`to_ticks`]). [`exact_time_unit`] finds the unit with which every
//! bound of a tree is an exact number of ticks: the largest power of two that
//! divides them all.
//!
//! [`Nta::time_unit`]: super::Nta::time_unit

use super::AutomataError;
use crate::tree::{NodeKind, Tree};

/// Converts a time bound to ticks of `unit`: `round(b / unit)` if
/// `|b - n·unit| <= 1e-9 · max(|b|, unit)` (SEMANTICS.md 5), else an error naming `what`.
pub fn to_ticks(b: f64, unit: f64, what: &str) -> Result<i64, AutomataError> {
    if !(unit > 0.0 && unit.is_finite()) {
        return Err(AutomataError::BadUnit(unit));
    }
    let n = (b / unit).round();
    if !n.is_finite() || n.abs() >= 9.0e15 {
        return Err(AutomataError::TooLarge(format!("{what} = {b} in ticks of {unit}")));
    }
    if (b - n * unit).abs() > 1e-9 * b.abs().max(unit) {
        return Err(AutomataError::TimeUnit { what: what.to_string(), bound: b, unit });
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
            return Err(AutomataError::TooLarge(format!("{what} = {b} in exact ticks of {unit}")));
        }
    }
    Ok(unit)
}
