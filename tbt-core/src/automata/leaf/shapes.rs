//! The automata of a tree's leaves, built once per shape of formula.

use std::rc::Rc;

use rustc_hash::FxHashMap;

use super::{LeafError, LeafMachine};
use crate::formula::Formula;

/// The automata of a tree's leaves, each built once per shape.
///
/// A leaf automaton depends on its formula only up to the names of the
/// propositions: its edges read propositions by their index in the order of
/// first occurrence ([`Formula::props`]). Specs repeat a few patterns
/// (`eventually[0, T] p` over many `p`), so leaves are keyed by their
/// formula with every proposition renamed to its index, and the automaton
/// of a shape is built once and shared. The wiring reads each leaf's own
/// propositions ([`Formula::props`]), never the shared automaton's.
#[derive(Debug, Default)]
pub(crate) struct Shapes {
    machines: FxHashMap<Vec<u64>, Rc<LeafMachine>>,
    /// The shape being looked up ([`shape`]), kept to reuse its memory.
    key: Vec<u64>,
}

impl Shapes {
    /// The automaton of `f`, built or found among the shapes seen before,
    /// and the propositions of `f` in the order its edges index them.
    pub(crate) fn machine<'f>(&mut self, f: &'f Formula) -> Result<(Rc<LeafMachine>, Vec<&'f str>), LeafError> {
        let props = f.props();
        self.key.clear();
        shape(f, &props, &mut self.key);
        if let Some(machine) = self.machines.get(self.key.as_slice()) {
            return Ok((Rc::clone(machine), props));
        }
        // Built from `f` itself, so that an error names its own subformula.
        let machine = Rc::new(LeafMachine::new(f)?);
        self.machines.insert(self.key.clone(), Rc::clone(&machine));
        Ok((machine, props))
    }
}

/// Appends the shape of `f` to `out`: `f` in prefix order as words, one per
/// operator (with its arity for `&&` and `||`), the bits of every interval
/// bound, and for a proposition its index in `props`. Two formulas have the
/// same shape exactly when they are equal up to renaming their propositions
/// in order of first occurrence.
fn shape(f: &Formula, props: &[&str], out: &mut Vec<u64>) {
    let interval = |tag: u64, i: &crate::formula::Interval, out: &mut Vec<u64>| {
        out.extend([tag, i.lo().to_bits(), i.hi().to_bits()]);
    };
    match f {
        Formula::True => out.push(0),
        Formula::False => out.push(1),
        Formula::Prop(p) => out.extend([2, props.iter().position(|q| q == p).map_or(u64::MAX, |i| i as u64)]),
        Formula::Not(g) => {
            out.push(3);
            shape(g, props, out);
        }
        Formula::And(gs) | Formula::Or(gs) => {
            out.extend([if matches!(f, Formula::And(_)) { 4 } else { 5 }, gs.len() as u64]);
            for g in gs {
                shape(g, props, out);
            }
        }
        Formula::Implies(a, b) => {
            out.push(6);
            shape(a, props, out);
            shape(b, props, out);
        }
        Formula::Eventually(i, g) => {
            interval(7, i, out);
            shape(g, props, out);
        }
        Formula::Always(i, g) => {
            interval(8, i, out);
            shape(g, props, out);
        }
        Formula::Until(i, a, b) => {
            interval(9, i, out);
            shape(a, props, out);
            shape(b, props, out);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn p(n: &str) -> Formula {
        Formula::prop(n)
    }

    #[test]
    fn leaves_of_one_shape_share_their_automaton() {
        let mut shapes = Shapes::default();
        let reach = |x: &str| Formula::eventually(0.0, 5.0, p(x)).unwrap();
        let (reach_q, reach_p) = (reach("q"), reach("p"));
        let a = shapes.machine(&reach_p).unwrap().0;
        let (b, b_props) = shapes.machine(&reach_q).unwrap();
        assert!(Rc::ptr_eq(&a, &b), "only the proposition differs");
        assert_eq!(b_props, ["q"], "each leaf keeps its own propositions");
        let later = shapes.machine(&Formula::eventually(0.0, 6.0, p("p")).unwrap()).unwrap().0;
        assert!(!Rc::ptr_eq(&a, &later), "another interval is another shape");
        // `p && p` reads one proposition, `p && q` two: different shapes.
        let same = shapes.machine(&p("p").and(p("p"))).unwrap().0;
        let two = shapes.machine(&p("p").and(p("q"))).unwrap().0;
        assert!(!Rc::ptr_eq(&same, &two));
        assert_eq!(two.entry.len(), LeafMachine::new(&p("x").and(p("y"))).unwrap().entry.len());
        // An error names the leaf's own subformula, never a renamed one.
        let nested = Formula::eventually(0.0, 10.0, Formula::eventually(0.0, 2.0, p("target")).unwrap()).unwrap();
        assert_eq!(shapes.machine(&nested).unwrap_err(), LeafError::Unsupported(nested.to_string()));
    }
}
