//! Small facts about guards that the builder uses while it splits edges:
//! the negation of a constraint, and whether a conjunction can hold at all.

use super::model::{ClockConstraint, CmpOp, Constraint};

/// The negation of a constraint we split on (clocks are non-negative, so
/// `z == 0` negates to `z > 0`).
pub(crate) fn negate(c: Constraint) -> Constraint {
    let flip = |op: CmpOp| match op {
        CmpOp::Lt => CmpOp::Ge,
        CmpOp::Le => CmpOp::Gt,
        CmpOp::Ge => CmpOp::Lt,
        CmpOp::Gt => CmpOp::Le,
        CmpOp::Eq => CmpOp::Ne,
        CmpOp::Ne => CmpOp::Eq,
    };
    match c {
        Constraint::Clock(clock) if clock.op == CmpOp::Eq && clock.bound == 0 => {
            Constraint::Clock(ClockConstraint { op: CmpOp::Gt, ..clock })
        }
        Constraint::Clock(clock) => Constraint::Clock(ClockConstraint { op: flip(clock.op), ..clock }),
        Constraint::Int { var, op, rhs } => Constraint::Int { var, op: flip(op), rhs },
        Constraint::Bool { var, value } => Constraint::Bool { var, value: !value },
    }
}

/// The bounds one guard puts on one clock: the lower bound (value, strict)
/// and the upper bound, if any. Clocks are non-negative: `x >= 0` always holds.
#[derive(Clone, Copy)]
struct ClockBounds {
    lower: (i64, bool),
    upper: Option<(i64, bool)>,
}

impl ClockBounds {
    fn raise_lower(&mut self, bound: i64, strict: bool) {
        if bound > self.lower.0 || (bound == self.lower.0 && strict) {
            self.lower = (bound, strict);
        }
    }

    fn lower_upper(&mut self, bound: i64, strict: bool) {
        match self.upper {
            Some((u, s)) if u < bound || (u == bound && s) => {}
            _ => self.upper = Some((bound, strict)),
        }
    }

    fn is_satisfiable(&self) -> bool {
        match self.upper {
            None => true,
            Some((u, upper_strict)) => {
                let (l, lower_strict) = self.lower;
                l < u || (l == u && !lower_strict && !upper_strict)
            }
        }
    }
}

/// `false` if the guard can never hold (contradictory clock bounds on one
/// clock, or a Boolean required both ways).
pub(crate) fn satisfiable(cs: &[Constraint]) -> bool {
    // Guards are a handful of conjuncts: every clock's bounds are gathered by
    // a scan at its first constraint, with no map (nothing is allocated).
    for (i, c) in cs.iter().enumerate() {
        match *c {
            Constraint::Clock(first) => {
                let earlier = cs[..i].iter().any(|d| matches!(d, Constraint::Clock(e) if e.clock == first.clock));
                if earlier {
                    continue;
                }
                let mut bounds = ClockBounds { lower: (0, false), upper: None };
                for d in &cs[i..] {
                    let Constraint::Clock(cc) = *d else { continue };
                    if cc.clock != first.clock {
                        continue;
                    }
                    match cc.op {
                        CmpOp::Gt => bounds.raise_lower(cc.bound, true),
                        CmpOp::Ge => bounds.raise_lower(cc.bound, false),
                        CmpOp::Lt => bounds.lower_upper(cc.bound, true),
                        CmpOp::Le => bounds.lower_upper(cc.bound, false),
                        CmpOp::Eq => {
                            bounds.raise_lower(cc.bound, false);
                            bounds.lower_upper(cc.bound, false);
                        }
                        CmpOp::Ne => {}
                    }
                }
                if !bounds.is_satisfiable() {
                    return false;
                }
            }
            Constraint::Bool { var, value } => {
                if cs.contains(&Constraint::Bool { var, value: !value }) {
                    return false;
                }
            }
            Constraint::Int { .. } => {}
        }
    }
    true
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::automata::VarId;
    use crate::automata::model::ClockId;

    fn clock(op: CmpOp, bound: i64) -> Constraint {
        Constraint::Clock(ClockConstraint { clock: ClockId(0), op, bound })
    }

    #[test]
    fn contradictory_bounds_are_unsatisfiable() {
        assert!(satisfiable(&[clock(CmpOp::Ge, 2), clock(CmpOp::Le, 2)]));
        assert!(!satisfiable(&[clock(CmpOp::Gt, 2), clock(CmpOp::Le, 2)]));
        assert!(!satisfiable(&[clock(CmpOp::Lt, 0)]));
        let b = |value| Constraint::Bool { var: VarId(0), value };
        assert!(!satisfiable(&[b(true), b(false)]));
        assert!(satisfiable(&[b(true), clock(CmpOp::Eq, 0)]));
    }

    #[test]
    fn negation_of_zero_is_positive() {
        assert_eq!(negate(clock(CmpOp::Eq, 0)), clock(CmpOp::Gt, 0));
        assert_eq!(negate(clock(CmpOp::Le, 3)), clock(CmpOp::Gt, 3));
    }
}
