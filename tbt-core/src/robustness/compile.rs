//! A formula compiled for robustness: a post-order array of operators over
//! proposition indices (the operands of node `j` come before `j`).

use crate::formula::{Formula, Interval};

/// One operator; operands are indices of earlier nodes.
#[derive(Clone, Debug)]
pub(crate) enum Op {
    /// `true` (`+∞`) or `false` (`-∞`), or an empty junction.
    Const(f64),
    /// Proposition number `p` of the input.
    Prop(usize),
    /// `-ρ`.
    Not(usize),
    /// `min` (`and = true`) or `max` of the operands; `a -> b` is `max(-a, b)`.
    Junction { and: bool, parts: Vec<usize> },
    /// `eventually` (`max = true`) or `always` over a window.
    Window { max: bool, iv: Interval, child: usize },
    /// `phi until psi`.
    Until { iv: Interval, phi: usize, psi: usize },
}

/// The compiled formula; its root is the last node.
#[derive(Clone, Debug)]
pub(crate) struct Compiled {
    pub(crate) ops: Vec<Op>,
    /// The proposition names, in input order (first occurrence in the formula).
    pub(crate) names: Vec<String>,
}

impl Compiled {
    pub(crate) fn new(formula: &Formula) -> Compiled {
        let names: Vec<String> = formula.props().into_iter().map(str::to_string).collect();
        let mut ops = Vec::with_capacity(formula.size() + 1);
        // Iterative post-order, so that deep formulas do not exhaust the stack.
        enum Task<'a> {
            Visit(&'a Formula),
            Build(&'a Formula, usize),
        }
        let mut stack = vec![Task::Visit(formula)];
        let mut done: Vec<usize> = Vec::new();
        while let Some(task) = stack.pop() {
            match task {
                Task::Visit(f) => {
                    let kids = f.children();
                    stack.push(Task::Build(f, kids.len()));
                    for k in kids.into_iter().rev() {
                        stack.push(Task::Visit(k));
                    }
                }
                Task::Build(f, arity) => {
                    let args = done.split_off(done.len() - arity);
                    let op = match f {
                        Formula::True => Op::Const(f64::INFINITY),
                        Formula::False => Op::Const(f64::NEG_INFINITY),
                        Formula::Prop(p) => Op::Prop(names.iter().position(|n| n == p).expect("listed")),
                        Formula::Not(_) => Op::Not(args[0]),
                        Formula::And(_) if args.is_empty() => Op::Const(f64::INFINITY),
                        Formula::Or(_) if args.is_empty() => Op::Const(f64::NEG_INFINITY),
                        Formula::And(_) => Op::Junction { and: true, parts: args },
                        Formula::Or(_) => Op::Junction { and: false, parts: args },
                        Formula::Implies(..) => {
                            ops.push(Op::Not(args[0]));
                            Op::Junction { and: false, parts: vec![ops.len() - 1, args[1]] }
                        }
                        Formula::Eventually(iv, _) => Op::Window { max: true, iv: *iv, child: args[0] },
                        Formula::Always(iv, _) => Op::Window { max: false, iv: *iv, child: args[0] },
                        Formula::Until(iv, ..) => Op::Until { iv: *iv, phi: args[0], psi: args[1] },
                    };
                    ops.push(op);
                    done.push(ops.len() - 1);
                }
            }
        }
        Compiled { ops, names }
    }

    pub(crate) fn root(&self) -> usize {
        self.ops.len() - 1
    }
}
