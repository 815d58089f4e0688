//! Expressions: guards, invariants and updates, in UPPAAL's or TChecker's
//! syntax, appended in place to a document ([`Text`], of [`crate::doc`]).
//!
//! The writers are `#[inline(always)]`: each is small, and the printers
//! call them while writing a location or a transition through a
//! [`crate::doc::Cursor`]. Inlined there, the cursor's room stays in
//! registers for the whole element; called, it would go through memory on
//! every call (about a twentieth of the export's instructions).
//!
//! XML text is escaped by [`escaped`] while it is appended (the five
//! characters `<`, `>`, `&`, `'` and `"` as their predefined entities, as
//! XML writers do). Expressions need no second pass: their names are
//! identifiers and their numbers digits, so only the operators can hold
//! those characters, and [`Syntax::UppaalXml`] writes the operators already
//! escaped, straight into the document.

use tbt_core::automata::{AssignOp, ClockConstraint, CmpOp, Constraint, IntTerm, Update};

use crate::doc::Text;
use crate::names::Names;

/// The expression syntaxes.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Syntax {
    /// UPPAAL: `x <= 30 && m == 1 && p && !q`, updates `x = 0, m += 1, p = true`.
    Uppaal,
    /// UPPAAL inside XML text: as [`Syntax::Uppaal`], with the operators'
    /// `<`, `>` and `&` written as entities (`x &lt;= 30 &amp;&amp; p`).
    UppaalXml,
    /// TChecker: `x<=30&&m==1&&p==1&&q==0`, updates `x=0;m=m+1;p=1`.
    Tchecker,
}

impl Syntax {
    /// `true` for UPPAAL's syntax, plain or in XML.
    fn uppaal(self) -> bool {
        self != Syntax::Tchecker
    }

    /// Appends the conjunction between two conjuncts. Each literal is
    /// appended in an arm of its own, so that each is a fixed-size copy.
    fn and(self, out: &mut impl Text) {
        match self {
            Syntax::Uppaal => out.push_str(" && "),
            Syntax::UppaalXml => out.push_str(" &amp;&amp; "),
            Syntax::Tchecker => out.push_str("&&"),
        }
    }

    /// Appends the separator between two updates.
    fn then(self, out: &mut impl Text) {
        match self {
            Syntax::Uppaal | Syntax::UppaalXml => out.push_str(", "),
            Syntax::Tchecker => out.push(';'),
        }
    }

    /// A comparison between two operands, with the spaces around it.
    fn op(self, out: &mut impl Text, op: CmpOp) {
        match (self, op) {
            (Syntax::Uppaal, CmpOp::Lt) => out.push_str(" < "),
            (Syntax::Uppaal, CmpOp::Le) => out.push_str(" <= "),
            (Syntax::Uppaal, CmpOp::Gt) => out.push_str(" > "),
            (Syntax::Uppaal, CmpOp::Ge) => out.push_str(" >= "),
            (Syntax::UppaalXml, CmpOp::Lt) => out.push_str(" &lt; "),
            (Syntax::UppaalXml, CmpOp::Le) => out.push_str(" &lt;= "),
            (Syntax::UppaalXml, CmpOp::Gt) => out.push_str(" &gt; "),
            (Syntax::UppaalXml, CmpOp::Ge) => out.push_str(" &gt;= "),
            (Syntax::Uppaal | Syntax::UppaalXml, CmpOp::Eq) => out.push_str(" == "),
            (Syntax::Uppaal | Syntax::UppaalXml, CmpOp::Ne) => out.push_str(" != "),
            (Syntax::Tchecker, CmpOp::Lt) => out.push('<'),
            (Syntax::Tchecker, CmpOp::Le) => out.push_str("<="),
            (Syntax::Tchecker, CmpOp::Gt) => out.push('>'),
            (Syntax::Tchecker, CmpOp::Ge) => out.push_str(">="),
            (Syntax::Tchecker, CmpOp::Eq) => out.push_str("=="),
            (Syntax::Tchecker, CmpOp::Ne) => out.push_str("!="),
        }
    }
}

/// Appends `text` with `<`, `>`, `&`, `'` and `"` escaped for XML.
pub(crate) fn escaped(out: &mut impl Text, text: &str) {
    let mut start = 0;
    for (i, b) in text.bytes().enumerate() {
        let entity = match b {
            b'<' => "&lt;",
            b'>' => "&gt;",
            b'&' => "&amp;",
            b'\'' => "&apos;",
            b'"' => "&quot;",
            _ => continue,
        };
        out.push_str(&text[start..i]);
        out.push_str(entity);
        start = i + 1;
    }
    out.push_str(&text[start..]);
}

/// Appends a clock constraint: `x <= 30` / `x<=30`.
#[inline(always)]
pub(crate) fn clock_constraint(out: &mut impl Text, c: &ClockConstraint, names: &Names, syntax: Syntax) {
    out.name(&names.clocks[c.clock.index()]);
    syntax.op(out, c.op);
    out.int(c.bound);
}

/// Appends a conjunction of clock constraints (an invariant).
#[inline(always)]
pub(crate) fn clock_constraints(out: &mut impl Text, cs: &[ClockConstraint], names: &Names, syntax: Syntax) {
    for (i, c) in cs.iter().enumerate() {
        if i > 0 {
            syntax.and(out);
        }
        clock_constraint(out, c, names, syntax);
    }
}

/// Appends one conjunct of a guard.
#[inline(always)]
pub(crate) fn constraint(out: &mut impl Text, c: &Constraint, names: &Names, syntax: Syntax) {
    match *c {
        Constraint::Clock(cc) => clock_constraint(out, &cc, names, syntax),
        Constraint::Int { var, op, rhs } => {
            out.name(&names.vars[var.index()]);
            syntax.op(out, op);
            match rhs {
                IntTerm::Const(k) => out.int(k),
                IntTerm::Var(v) => out.name(&names.vars[v.index()]),
            }
        }
        Constraint::Bool { var, value } => match syntax {
            Syntax::Uppaal | Syntax::UppaalXml => {
                if !value {
                    out.push('!');
                }
                out.name(&names.vars[var.index()]);
            }
            Syntax::Tchecker => {
                out.name(&names.vars[var.index()]);
                out.push_str(if value { "==1" } else { "==0" });
            }
        },
    }
}

/// Appends a guard (a conjunction; nothing for the empty guard).
#[inline(always)]
pub(crate) fn guard(out: &mut impl Text, cs: &[Constraint], names: &Names, syntax: Syntax) {
    for (i, c) in cs.iter().enumerate() {
        if i > 0 {
            syntax.and(out);
        }
        constraint(out, c, names, syntax);
    }
}

/// Appends one update.
#[inline(always)]
pub(crate) fn update(out: &mut impl Text, u: &Update, names: &Names, syntax: Syntax) {
    match (*u, syntax.uppaal()) {
        (Update::ResetClock(c), _) => {
            out.name(&names.clocks[c.index()]);
            if syntax.uppaal() {
                out.push_str(" = 0");
            } else {
                out.push_str("=0");
            }
        }
        (Update::Int { var, op, value }, true) => {
            out.name(&names.vars[var.index()]);
            match op {
                AssignOp::Set => out.push_str(" = "),
                AssignOp::Add => out.push_str(" += "),
                AssignOp::Sub => out.push_str(" -= "),
            }
            out.int(value);
        }
        (Update::Int { var, op, value }, false) => {
            let v = &names.vars[var.index()];
            out.name(v);
            out.push('=');
            // TChecker has no `+=`: `m=m+1`, with the sign folded in.
            let adds = match op {
                AssignOp::Set => {
                    out.int(value);
                    return;
                }
                AssignOp::Add => value >= 0,
                AssignOp::Sub => value < 0,
            };
            out.name(v);
            out.push(if adds { '+' } else { '-' });
            out.count(value.unsigned_abs());
        }
        (Update::Bool { var, value }, true) => {
            out.name(&names.vars[var.index()]);
            if value {
                out.push_str(" = true");
            } else {
                out.push_str(" = false");
            }
        }
        (Update::Bool { var, value }, false) => {
            out.name(&names.vars[var.index()]);
            out.push_str(if value { "=1" } else { "=0" });
        }
    }
}

/// Appends a sequence of updates.
#[inline(always)]
pub(crate) fn updates(out: &mut impl Text, us: &[Update], names: &Names, syntax: Syntax) {
    for (i, u) in us.iter().enumerate() {
        if i > 0 {
            syntax.then(out);
        }
        update(out, u, names, syntax);
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::doc::Doc;

    #[test]
    fn escaping_keeps_other_text() {
        let mut out = Doc::default();
        out.push('[');
        escaped(&mut out, "x < 3 && y > 'a' \"b\" é");
        assert_eq!(out.into_string(), "[x &lt; 3 &amp;&amp; y &gt; &apos;a&apos; &quot;b&quot; é");
        let mut plain = Doc::default();
        escaped(&mut plain, "no entities");
        assert_eq!(plain.into_string(), "no entities");
    }
}
