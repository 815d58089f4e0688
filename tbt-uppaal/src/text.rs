//! Writing a document into one buffer: guards, invariants, updates and
//! integers appended in place, in UPPAAL's or TChecker's syntax.
//!
//! Every printer of the crate writes straight into one `String` that grows
//! with the document: no piece of a document (an expression, an attribute, a
//! line) is a `String` of its own, and integers are written with `itoa`
//! rather than through `core::fmt`. A network of `n` leaves is a document of
//! some kilobytes per leaf, so this is what makes exporting a large spec take
//! time proportional to the bytes written, with a small constant (see the
//! crate's `export` benchmark).
//!
//! XML text is escaped by [`escaped`] while it is appended (the five
//! characters `<`, `>`, `&`, `'` and `"` as their predefined entities, as
//! XML writers do). Expressions need no second pass: their names are
//! identifiers and their numbers digits, so only the operators can hold
//! those characters, and [`Syntax::UppaalXml`] writes the operators already
//! escaped, straight into the document.

use tbt_core::automata::{AssignOp, ClockConstraint, Constraint, IntTerm, Update};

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

    fn and(self) -> &'static str {
        match self {
            Syntax::Uppaal => " && ",
            Syntax::UppaalXml => " &amp;&amp; ",
            Syntax::Tchecker => "&&",
        }
    }

    fn then(self) -> &'static str {
        match self {
            Syntax::Uppaal | Syntax::UppaalXml => ", ",
            Syntax::Tchecker => ";",
        }
    }

    /// An operator between two operands.
    fn op(self, out: &mut String, symbol: &str) {
        match self {
            Syntax::Uppaal => {
                out.push(' ');
                out.push_str(symbol);
                out.push(' ');
            }
            Syntax::UppaalXml => {
                out.push(' ');
                out.push_str(match symbol {
                    "<" => "&lt;",
                    "<=" => "&lt;=",
                    ">" => "&gt;",
                    ">=" => "&gt;=",
                    _ => symbol,
                });
                out.push(' ');
            }
            Syntax::Tchecker => out.push_str(symbol),
        }
    }
}

/// Appends the decimal digits of `value`.
pub(crate) fn int(out: &mut String, value: impl itoa::Integer) {
    out.push_str(itoa::Buffer::new().format(value));
}

/// Appends `text` with `<`, `>`, `&`, `'` and `"` escaped for XML.
pub(crate) fn escaped(out: &mut String, text: &str) {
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

/// Appends `items`, each written by `write`, with `separator` between them.
fn joined<T>(out: &mut String, items: &[T], separator: &str, mut write: impl FnMut(&mut String, &T)) {
    for (i, item) in items.iter().enumerate() {
        if i > 0 {
            out.push_str(separator);
        }
        write(out, item);
    }
}

/// Appends a clock constraint: `x <= 30` / `x<=30`.
pub(crate) fn clock_constraint(out: &mut String, c: &ClockConstraint, names: &Names, syntax: Syntax) {
    out.push_str(&names.clocks[c.clock.index()]);
    syntax.op(out, c.op.symbol());
    int(out, c.bound);
}

/// Appends a conjunction of clock constraints (an invariant).
pub(crate) fn clock_constraints(out: &mut String, cs: &[ClockConstraint], names: &Names, syntax: Syntax) {
    joined(out, cs, syntax.and(), |out, c| clock_constraint(out, c, names, syntax));
}

/// Appends one conjunct of a guard.
pub(crate) fn constraint(out: &mut String, c: &Constraint, names: &Names, syntax: Syntax) {
    match *c {
        Constraint::Clock(cc) => clock_constraint(out, &cc, names, syntax),
        Constraint::Int { var, op, rhs } => {
            out.push_str(&names.vars[var.index()]);
            syntax.op(out, op.symbol());
            match rhs {
                IntTerm::Const(k) => int(out, k),
                IntTerm::Var(v) => out.push_str(&names.vars[v.index()]),
            }
        }
        Constraint::Bool { var, value } => match syntax {
            Syntax::Uppaal | Syntax::UppaalXml => {
                if !value {
                    out.push('!');
                }
                out.push_str(&names.vars[var.index()]);
            }
            Syntax::Tchecker => {
                out.push_str(&names.vars[var.index()]);
                out.push_str(if value { "==1" } else { "==0" });
            }
        },
    }
}

/// Appends a guard (a conjunction; nothing for the empty guard).
pub(crate) fn guard(out: &mut String, cs: &[Constraint], names: &Names, syntax: Syntax) {
    joined(out, cs, syntax.and(), |out, c| constraint(out, c, names, syntax));
}

/// Appends one update.
pub(crate) fn update(out: &mut String, u: &Update, names: &Names, syntax: Syntax) {
    match (*u, syntax.uppaal()) {
        (Update::ResetClock(c), _) => {
            out.push_str(&names.clocks[c.index()]);
            out.push_str(if syntax.uppaal() { " = 0" } else { "=0" });
        }
        (Update::Int { var, op, value }, true) => {
            out.push_str(&names.vars[var.index()]);
            out.push_str(match op {
                AssignOp::Set => " = ",
                AssignOp::Add => " += ",
                AssignOp::Sub => " -= ",
            });
            int(out, value);
        }
        (Update::Int { var, op, value }, false) => {
            let v = &names.vars[var.index()];
            out.push_str(v);
            out.push('=');
            // TChecker has no `+=`: `m=m+1`, with the sign folded in.
            let adds = match op {
                AssignOp::Set => {
                    int(out, value);
                    return;
                }
                AssignOp::Add => value >= 0,
                AssignOp::Sub => value < 0,
            };
            out.push_str(v);
            out.push(if adds { '+' } else { '-' });
            int(out, value.unsigned_abs());
        }
        (Update::Bool { var, value }, true) => {
            out.push_str(&names.vars[var.index()]);
            out.push_str(if value { " = true" } else { " = false" });
        }
        (Update::Bool { var, value }, false) => {
            out.push_str(&names.vars[var.index()]);
            out.push_str(if value { "=1" } else { "=0" });
        }
    }
}

/// Appends a sequence of updates.
pub(crate) fn updates(out: &mut String, us: &[Update], names: &Names, syntax: Syntax) {
    joined(out, us, syntax.then(), |out, u| update(out, u, names, syntax));
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn escaping_keeps_other_text() {
        let mut out = String::from("[");
        escaped(&mut out, "x < 3 && y > 'a' \"b\" é");
        assert_eq!(out, "[x &lt; 3 &amp;&amp; y &gt; &apos;a&apos; &quot;b&quot; é");
        let mut plain = String::new();
        escaped(&mut plain, "no entities");
        assert_eq!(plain, "no entities");
    }

    #[test]
    fn integers() {
        let mut out = String::new();
        int(&mut out, -42i64);
        int(&mut out, 7u64);
        assert_eq!(out, "-427");
    }
}
