//! Three-valued verdicts (the paper's Table 1).
//!
//! `Failure < Running < Success`, encoded as `-1, 0, +1`. Negation swaps
//! `Success` and `Failure` and keeps `Running`; conjunction is `min`,
//! disjunction is `max`, implication `a -> b` is `max(not a, b)`.

use core::fmt;
use core::ops::Not;

/// A ternary verdict: `Failure < Running < Success`.
///
/// ```
/// use tbt_core::Ternary::{self, *};
/// assert_eq!(!Running, Running);
/// assert_eq!(Success.and(Running), Running);
/// assert_eq!(Failure.or(Running), Running);
/// assert_eq!(Failure.implies(Failure), Success);
/// assert!(Failure < Running && Running < Success);
/// ```
/// The default is `Running`: nothing decided yet.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, PartialOrd, Ord, Hash)]
#[repr(i8)]
pub enum Ternary {
    /// Decided false (`F`, `-1`).
    Failure = -1,
    /// Not decided yet (`R`, `0`).
    #[default]
    Running = 0,
    /// Decided true (`S`, `+1`).
    Success = 1,
}

impl Ternary {
    /// All three values in increasing order.
    pub const ALL: [Ternary; 3] = [Ternary::Failure, Ternary::Running, Ternary::Success];

    /// `Success` for `true`, `Failure` for `false`.
    #[inline]
    pub const fn from_bool(b: bool) -> Ternary {
        if b { Ternary::Success } else { Ternary::Failure }
    }

    /// Conjunction: the minimum.
    #[inline]
    #[must_use]
    pub fn and(self, other: Ternary) -> Ternary {
        self.min(other)
    }

    /// Disjunction: the maximum.
    #[inline]
    #[must_use]
    pub fn or(self, other: Ternary) -> Ternary {
        self.max(other)
    }

    /// Implication: `max(not self, other)`.
    #[inline]
    #[must_use]
    pub fn implies(self, other: Ternary) -> Ternary {
        (!self).max(other)
    }

    /// `true` unless the value is `Running`.
    #[inline]
    pub const fn is_decided(self) -> bool {
        !matches!(self, Ternary::Running)
    }

    /// The integer encoding `-1, 0, +1`.
    #[inline]
    pub const fn to_i8(self) -> i8 {
        self as i8
    }

    /// The one-letter form used in the interchange formats: `"S"`, `"R"`, `"F"`.
    pub const fn letter(self) -> &'static str {
        match self {
            Ternary::Failure => "F",
            Ternary::Running => "R",
            Ternary::Success => "S",
        }
    }

    /// Parses the one-letter form `"S"`, `"R"` or `"F"`.
    pub fn from_letter(s: &str) -> Option<Ternary> {
        match s {
            "S" => Some(Ternary::Success),
            "R" => Some(Ternary::Running),
            "F" => Some(Ternary::Failure),
            _ => None,
        }
    }

    /// The maximum of a set; `Failure` for the empty set.
    pub fn max_of(values: impl IntoIterator<Item = Ternary>) -> Ternary {
        values.into_iter().fold(Ternary::Failure, Ternary::max)
    }

    /// The minimum of a set; `Success` for the empty set.
    pub fn min_of(values: impl IntoIterator<Item = Ternary>) -> Ternary {
        values.into_iter().fold(Ternary::Success, Ternary::min)
    }
}

impl Not for Ternary {
    type Output = Ternary;
    #[inline]
    fn not(self) -> Ternary {
        match self {
            Ternary::Failure => Ternary::Success,
            Ternary::Running => Ternary::Running,
            Ternary::Success => Ternary::Failure,
        }
    }
}

impl From<bool> for Ternary {
    fn from(b: bool) -> Ternary {
        Ternary::from_bool(b)
    }
}

impl fmt::Display for Ternary {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            Ternary::Failure => "Failure",
            Ternary::Running => "Running",
            Ternary::Success => "Success",
        })
    }
}

#[cfg(feature = "std")]
impl serde::Serialize for Ternary {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        s.serialize_str(self.letter())
    }
}

#[cfg(feature = "std")]
impl<'de> serde::Deserialize<'de> for Ternary {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Ternary, D::Error> {
        let s = <std::borrow::Cow<'de, str>>::deserialize(d)?;
        Ternary::from_letter(&s)
            .ok_or_else(|| serde::de::Error::custom(format!("expected \"S\", \"R\" or \"F\", found {s:?}")))
    }
}

#[cfg(test)]
mod tests {
    use super::Ternary::{self, *};

    /// Table 1 of the paper, written out cell by cell.
    #[test]
    fn table_1_exhaustive() {
        let not = [(Failure, Success), (Running, Running), (Success, Failure)];
        for (a, b) in not {
            assert_eq!(!a, b);
        }
        // rows: a, columns: b in the order F, R, S
        let and = [[Failure, Failure, Failure], [Failure, Running, Running], [Failure, Running, Success]];
        let or = [[Failure, Running, Success], [Running, Running, Success], [Success, Success, Success]];
        let implies = [[Success, Success, Success], [Running, Running, Success], [Failure, Running, Success]];
        for (i, a) in Ternary::ALL.into_iter().enumerate() {
            for (j, b) in Ternary::ALL.into_iter().enumerate() {
                assert_eq!(a.and(b), and[i][j], "{a} and {b}");
                assert_eq!(a.or(b), or[i][j], "{a} or {b}");
                assert_eq!(a.implies(b), implies[i][j], "{a} -> {b}");
            }
        }
    }

    #[test]
    fn encoding_and_order() {
        assert_eq!(Failure.to_i8(), -1);
        assert_eq!(Running.to_i8(), 0);
        assert_eq!(Success.to_i8(), 1);
        assert!(Failure < Running && Running < Success);
        assert_eq!(Ternary::max_of([]), Failure);
        assert_eq!(Ternary::min_of([]), Success);
        for v in Ternary::ALL {
            assert_eq!(Ternary::from_letter(v.letter()), Some(v));
        }
        assert_eq!(Ternary::from_letter("x"), None);
    }
}
