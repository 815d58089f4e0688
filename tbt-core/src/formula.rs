//! Bounded MITL formulas (the inner logic, SEMANTICS.md Section 3).
//!
//! A [`Formula`] is plain data; the only invariant, `0 <= a < b < inf` for every
//! interval, is kept by [`Interval`], whose fields are private and which can only
//! be made by [`Interval::new`]. So a `Formula` that exists is valid.

use std::fmt;

/// A closed time interval `[a, b]` with `0 <= a < b < inf` (Def. 3.5).
///
/// ```
/// use tbt_core::Interval;
/// let i = Interval::new(0.0, 3.0).unwrap();
/// assert_eq!((i.lo(), i.hi()), (0.0, 3.0));
/// assert!(Interval::new(3.0, 3.0).is_err());
/// assert!(Interval::new(0.0, f64::INFINITY).is_err());
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Interval {
    a: f64,
    b: f64,
}

/// Why an interval was refused.
#[derive(Clone, Copy, Debug, PartialEq, Eq, thiserror::Error)]
#[non_exhaustive]
pub enum IntervalError {
    /// A bound is NaN.
    #[error("interval bound is not a number")]
    NotANumber,
    /// The lower bound is negative.
    #[error("interval lower bound is negative (expected 0 <= a < b < inf)")]
    Negative,
    /// The upper bound is infinite: only bounded intervals are allowed.
    #[error("interval is unbounded (expected 0 <= a < b < inf)")]
    Unbounded,
    /// `a == b`.
    #[error("interval is empty: a == b (expected 0 <= a < b < inf)")]
    Empty,
    /// `a > b`.
    #[error("interval is reversed: a > b (expected 0 <= a < b < inf)")]
    Reversed,
}

impl Interval {
    /// Checks `0 <= a < b < inf`.
    pub fn new(a: f64, b: f64) -> Result<Interval, IntervalError> {
        if a.is_nan() || b.is_nan() {
            Err(IntervalError::NotANumber)
        } else if a < 0.0 {
            Err(IntervalError::Negative)
        } else if b.is_infinite() || a.is_infinite() {
            Err(IntervalError::Unbounded)
        } else if a == b {
            Err(IntervalError::Empty)
        } else if a > b {
            Err(IntervalError::Reversed)
        } else {
            Ok(Interval { a, b })
        }
    }

    /// The lower bound `a`.
    #[inline]
    pub fn lo(self) -> f64 {
        self.a
    }

    /// The upper bound `b`.
    #[inline]
    pub fn hi(self) -> f64 {
        self.b
    }
}

impl fmt::Display for Interval {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "[{}, {}]", Num(self.a), Num(self.b))
    }
}

/// Prints a finite double in the shortest form that reads back to the same value.
pub(crate) struct Num(pub f64);

impl fmt::Display for Num {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        // `{}` of f64 is the shortest round-tripping decimal, without exponent.
        write!(f, "{}", self.0)
    }
}

/// A bounded MITL formula.
///
/// Build formulas with the constructor functions, which read like the grammar:
///
/// ```
/// use tbt_core::{Formula, Interval};
/// let f = Formula::eventually(0.0, 10.0, Formula::prop("a"))
///     .unwrap()
///     .and(Formula::prop("b").not());
/// assert_eq!(f.to_string(), "eventually[0, 10] a && !b");
/// assert_eq!(f.horizon(), 10.0);
/// ```
#[derive(Clone, Debug, PartialEq)]
pub enum Formula {
    /// `true`.
    True,
    /// `false`.
    False,
    /// A named atomic proposition.
    Prop(String),
    /// `!phi`.
    Not(Box<Formula>),
    /// `phi1 && ... && phin` (n-ary; the empty conjunction is `true`).
    And(Vec<Formula>),
    /// `phi1 || ... || phin` (n-ary; the empty disjunction is `false`).
    Or(Vec<Formula>),
    /// `phi -> psi`.
    Implies(Box<Formula>, Box<Formula>),
    /// `eventually[a, b] phi`.
    Eventually(Interval, Box<Formula>),
    /// `always[a, b] phi`.
    Always(Interval, Box<Formula>),
    /// `phi until[a, b] psi` (non-strict pointwise until).
    Until(Interval, Box<Formula>, Box<Formula>),
}

impl Formula {
    /// A proposition by name.
    pub fn prop(name: impl Into<String>) -> Formula {
        Formula::Prop(name.into())
    }

    /// `!self`.
    #[allow(clippy::should_implement_trait)]
    #[must_use]
    pub fn not(self) -> Formula {
        Formula::Not(Box::new(self))
    }

    /// `self && other`.
    #[must_use]
    pub fn and(self, other: Formula) -> Formula {
        Formula::And(vec![self, other])
    }

    /// `self || other`.
    #[must_use]
    pub fn or(self, other: Formula) -> Formula {
        Formula::Or(vec![self, other])
    }

    /// `self -> other`.
    #[must_use]
    pub fn implies(self, other: Formula) -> Formula {
        Formula::Implies(Box::new(self), Box::new(other))
    }

    /// `eventually[a, b] phi`; fails on an invalid interval.
    pub fn eventually(a: f64, b: f64, phi: Formula) -> Result<Formula, IntervalError> {
        Ok(Formula::Eventually(Interval::new(a, b)?, Box::new(phi)))
    }

    /// `always[a, b] phi`; fails on an invalid interval.
    pub fn always(a: f64, b: f64, phi: Formula) -> Result<Formula, IntervalError> {
        Ok(Formula::Always(Interval::new(a, b)?, Box::new(phi)))
    }

    /// `phi until[a, b] psi`; fails on an invalid interval.
    pub fn until(phi: Formula, a: f64, b: f64, psi: Formula) -> Result<Formula, IntervalError> {
        Ok(Formula::Until(Interval::new(a, b)?, Box::new(phi), Box::new(psi)))
    }

    /// The direct subformulas, left to right.
    pub fn children(&self) -> Vec<&Formula> {
        match self {
            Formula::True | Formula::False | Formula::Prop(_) => vec![],
            Formula::Not(f) | Formula::Eventually(_, f) | Formula::Always(_, f) => vec![f],
            Formula::And(fs) | Formula::Or(fs) => fs.iter().collect(),
            Formula::Implies(l, r) | Formula::Until(_, l, r) => vec![l, r],
        }
    }

    /// `true` if no temporal operator occurs (a condition's formula must be so).
    pub fn is_propositional(&self) -> bool {
        match self {
            Formula::Eventually(..) | Formula::Always(..) | Formula::Until(..) => false,
            _ => self.children().into_iter().all(Formula::is_propositional),
        }
    }

    /// The first temporal subformula in pre-order, if any.
    pub fn first_temporal(&self) -> Option<&Formula> {
        match self {
            Formula::Eventually(..) | Formula::Always(..) | Formula::Until(..) => Some(self),
            _ => self.children().into_iter().find_map(Formula::first_temporal),
        }
    }

    /// The horizon `H` (SEMANTICS.md 3.1): the value at `i` is decided once
    /// `t_k - t_i >= H`. Computed in `f64` (rounded).
    pub fn horizon(&self) -> f64 {
        match self {
            Formula::True | Formula::False | Formula::Prop(_) => 0.0,
            Formula::Eventually(i, f) | Formula::Always(i, f) => i.hi() + f.horizon(),
            Formula::Until(i, l, r) => i.hi() + l.horizon().max(r.horizon()),
            _ => self.children().into_iter().map(Formula::horizon).fold(0.0, f64::max),
        }
    }

    /// Every proposition name, in order of first occurrence, without repeats.
    pub fn props(&self) -> Vec<&str> {
        let mut out = Vec::new();
        self.collect_props(&mut out);
        out
    }

    pub(crate) fn collect_props<'a>(&'a self, out: &mut Vec<&'a str>) {
        if let Formula::Prop(p) = self
            && !out.contains(&p.as_str())
        {
            out.push(p);
        }
        for c in self.children() {
            c.collect_props(out);
        }
    }

    /// Number of operator and atom nodes.
    pub fn size(&self) -> usize {
        1 + self.children().into_iter().map(Formula::size).sum::<usize>()
    }

    fn precedence(&self) -> u8 {
        match self {
            Formula::Implies(..) => 1,
            Formula::Or(fs) if fs.len() >= 2 => 2,
            Formula::And(fs) if fs.len() >= 2 => 3,
            Formula::Or(fs) | Formula::And(fs) if fs.len() == 1 => fs[0].precedence(),
            Formula::Until(..) => 4,
            Formula::Not(_) | Formula::Eventually(..) | Formula::Always(..) => 5,
            _ => 6,
        }
    }

    fn fmt_at(&self, f: &mut fmt::Formatter<'_>, min: u8) -> fmt::Result {
        if self.precedence() < min {
            f.write_str("(")?;
            self.fmt_at(f, 0)?;
            return f.write_str(")");
        }
        match self {
            Formula::True => f.write_str("true"),
            Formula::False => f.write_str("false"),
            Formula::Prop(p) => f.write_str(p),
            Formula::Not(x) => {
                f.write_str("!")?;
                x.fmt_at(f, 5)
            }
            Formula::And(xs) | Formula::Or(xs) if xs.is_empty() => {
                f.write_str(if matches!(self, Formula::And(_)) { "true" } else { "false" })
            }
            Formula::And(xs) | Formula::Or(xs) if xs.len() == 1 => xs[0].fmt_at(f, min),
            Formula::And(xs) | Formula::Or(xs) => {
                let (op, lvl) = if matches!(self, Formula::And(_)) { (" && ", 4) } else { (" || ", 3) };
                for (n, x) in xs.iter().enumerate() {
                    if n > 0 {
                        f.write_str(op)?;
                    }
                    x.fmt_at(f, lvl)?;
                }
                Ok(())
            }
            Formula::Implies(l, r) => {
                l.fmt_at(f, 2)?;
                f.write_str(" -> ")?;
                r.fmt_at(f, 1)
            }
            Formula::Eventually(i, x) => {
                write!(f, "eventually{i} ")?;
                x.fmt_at(f, 5)
            }
            Formula::Always(i, x) => {
                write!(f, "always{i} ")?;
                x.fmt_at(f, 5)
            }
            Formula::Until(i, l, r) => {
                l.fmt_at(f, 5)?;
                write!(f, " until{i} ")?;
                r.fmt_at(f, 4)
            }
        }
    }
}

/// Prints the formula in the grammar of DESIGN.md, with the fewest parentheses
/// that read back to the same tree.
/// `!f` is [`Formula::not`]: the negation of `f`.
///
/// ```
/// use tbt_core::Formula;
/// let f = !Formula::prop("door_open");
/// assert_eq!(f, Formula::prop("door_open").not());
/// assert_eq!(f.to_string(), "!door_open");
/// assert_eq!((!Formula::True).to_string(), "!true");
/// ```
///
/// There is no `&` or `|`: conjunction and disjunction are n-ary
/// ([`Formula::And`], [`Formula::Or`]), and `a & b & c` would build a nested
/// conjunction that prints as, but is not, the flat one the parser reads.
impl std::ops::Not for Formula {
    type Output = Formula;

    fn not(self) -> Formula {
        Formula::not(self)
    }
}

impl fmt::Display for Formula {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        self.fmt_at(f, 0)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn p(n: &str) -> Formula {
        Formula::prop(n)
    }

    #[test]
    fn interval_rules() {
        assert_eq!(Interval::new(-1.0, 2.0), Err(IntervalError::Negative));
        assert_eq!(Interval::new(2.0, 1.0), Err(IntervalError::Reversed));
        assert_eq!(Interval::new(1.0, 1.0), Err(IntervalError::Empty));
        assert_eq!(Interval::new(0.0, f64::INFINITY), Err(IntervalError::Unbounded));
        assert_eq!(Interval::new(f64::NAN, 1.0), Err(IntervalError::NotANumber));
        assert!(Interval::new(0.0, 0.5).is_ok());
    }

    #[test]
    fn display_precedence() {
        let ev = Formula::eventually(0.0, 3.0, p("a").or(p("b"))).unwrap();
        assert_eq!(ev.to_string(), "eventually[0, 3] (a || b)");
        let u = Formula::until(p("a"), 0.0, 5.0, Formula::until(p("b"), 1.0, 2.5, p("c")).unwrap()).unwrap();
        assert_eq!(u.to_string(), "a until[0, 5] b until[1, 2.5] c");
        let u2 = Formula::until(Formula::until(p("a"), 0.0, 5.0, p("b")).unwrap(), 0.0, 1.0, p("c")).unwrap();
        assert_eq!(u2.to_string(), "(a until[0, 5] b) until[0, 1] c");
        let imp = p("a").implies(p("b")).implies(p("c"));
        assert_eq!(imp.to_string(), "(a -> b) -> c");
        let imp = p("a").implies(p("b").implies(p("c")));
        assert_eq!(imp.to_string(), "a -> b -> c");
        let mix = p("a").or(p("b")).and(p("c").not());
        assert_eq!(mix.to_string(), "(a || b) && !c");
    }

    #[test]
    fn horizon_and_props() {
        let f = Formula::eventually(0.0, 10.0, Formula::always(0.0, 2.0, p("p")).unwrap()).unwrap();
        assert_eq!(f.horizon(), 12.0);
        let g = Formula::until(p("a"), 0.0, 5.0, Formula::eventually(1.0, 3.0, p("b")).unwrap()).unwrap();
        assert_eq!(g.horizon(), 8.0);
        assert_eq!(g.props(), vec!["a", "b"]);
        assert!(!g.is_propositional());
        assert!(p("a").and(p("b").not()).is_propositional());
    }
}
