//! A [`SignalExpr`] bound to the columns of a trace, and its evaluation on
//! a row: the value, the truth value and the robustness of a prop.

use super::*;

impl SignalExpr {
    /// Binds the signals to the columns of a trace (`columns[i]` is the name of
    /// the value `row[i]` that [`CompiledSignal::eval`] will be given).
    ///
    /// Fails for a signal that is not a column, and for a function given
    /// arguments of the wrong number or shape or a [`SignalExpr::Point`]
    /// outside `dist` and `norm` (only an expression built by hand can be so:
    /// [`SignalExpr::parse`] and the `.tbt` parser refuse them at their tokens).
    pub fn compile(&self, columns: &[String]) -> Result<CompiledSignal, CompileError> {
        let top = self.compile_node(columns)?;
        let comparison = match self.comparison() {
            Some((op, l, r)) => Some((op, l.compile_node(columns)?, r.compile_node(columns)?)),
            None => None,
        };
        Ok(CompiledSignal { top, comparison })
    }

    fn compile_node(&self, columns: &[String]) -> Result<Compiled, CompileError> {
        Ok(match self {
            SignalExpr::Num(v) | SignalExpr::Const(_, v) => Compiled::Num(*v),
            SignalExpr::Bool(b) => Compiled::Num(f64::from(u8::from(*b))),
            SignalExpr::Signal(s) => {
                Compiled::Col(columns.iter().position(|c| c == s).ok_or_else(|| UnknownSignal(s.clone()))?)
            }
            SignalExpr::Unary(op, x) => Compiled::Unary(*op, Box::new(x.compile_node(columns)?)),
            SignalExpr::Binary(op, l, r) => {
                Compiled::Binary(*op, Box::new(l.compile_node(columns)?), Box::new(r.compile_node(columns)?))
            }
            SignalExpr::Call(f, xs) => {
                let bad = || CompileError::Shape { function: f.name(), expected: f.usage() };
                if xs.len() != f.arity() {
                    return Err(bad());
                }
                match f.shape() {
                    Shape::Numbers => {
                        Compiled::Call(*f, xs.iter().map(|x| x.compile_node(columns)).collect::<Result<_, _>>()?)
                    }
                    Shape::Points => {
                        let mut points = Vec::new();
                        for x in xs {
                            let SignalExpr::Point(coordinates) = x else { return Err(bad()) };
                            if !(2..=3).contains(&coordinates.len())
                                || points.first().is_some_and(|p: &Vec<Compiled>| p.len() != coordinates.len())
                            {
                                return Err(bad());
                            }
                            points.push(coordinates.iter().map(|c| c.compile_node(columns)).collect::<Result<_, _>>()?);
                        }
                        match (f, points.as_slice()) {
                            (Function::Norm, [p]) => Compiled::Norm(p.clone()),
                            (Function::Dist, [p, q]) => Compiled::Dist(p.clone(), q.clone()),
                            _ => return Err(bad()),
                        }
                    }
                }
            }
            SignalExpr::Point(_) => return Err(CompileError::Point),
        })
    }
}

/// Why a [`SignalExpr`] could not be bound to the columns of a trace.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
#[non_exhaustive]
pub enum CompileError {
    /// A signal that the trace has no column for.
    #[error(transparent)]
    UnknownSignal(#[from] UnknownSignal),
    /// A function given arguments of the wrong number or shape.
    #[error("`{function}` is given arguments of the wrong number or shape (expected {expected})")]
    Shape {
        /// The function's name.
        function: &'static str,
        /// How it is called.
        expected: &'static str,
    },
    /// A point outside the arguments of `dist` and `norm`.
    #[error("a point is only an argument of `dist(p, q)` or `norm(p)`")]
    Point,
}

#[derive(Clone, Debug)]
enum Compiled {
    Num(f64),
    Col(usize),
    Unary(UnaryOperator, Box<Compiled>),
    Binary(BinaryOperator, Box<Compiled>, Box<Compiled>),
    /// A function of numbers, with its arity checked.
    Call(Function, Vec<Compiled>),
    /// `norm(p)`, 2 or 3 coordinates.
    Norm(Vec<Compiled>),
    /// `dist(p, q)`, points of the same dimension.
    Dist(Vec<Compiled>, Vec<Compiled>),
}

/// A [`SignalExpr`] bound to the columns of a trace: its value, its truth
/// value and its robustness as a prop on a row of signal values.
#[derive(Clone, Debug)]
pub struct CompiledSignal {
    top: Compiled,
    /// The sides of a comparison `<`, `<=`, `>=`, `>`.
    comparison: Option<(Comparison, Compiled, Compiled)>,
}

fn truth(b: bool) -> f64 {
    if b { 1.0 } else { 0.0 }
}

impl Compiled {
    fn eval(&self, row: &[f64]) -> f64 {
        match self {
            Compiled::Num(v) => *v,
            Compiled::Col(i) => row.get(*i).copied().unwrap_or(0.0),
            Compiled::Unary(UnaryOperator::Not, x) => truth(x.eval(row) == 0.0),
            Compiled::Unary(UnaryOperator::Neg, x) => -x.eval(row),
            Compiled::Binary(BinaryOperator::And, l, r) => truth(l.eval(row) != 0.0 && r.eval(row) != 0.0),
            Compiled::Binary(BinaryOperator::Or, l, r) => truth(l.eval(row) != 0.0 || r.eval(row) != 0.0),
            Compiled::Binary(op, l, r) => {
                let (a, b) = (l.eval(row), r.eval(row));
                match op {
                    BinaryOperator::Add => a + b,
                    BinaryOperator::Sub => a - b,
                    BinaryOperator::Mul => a * b,
                    BinaryOperator::Div => a / b,
                    BinaryOperator::Rem => a % b,
                    BinaryOperator::Eq => truth(a == b),
                    BinaryOperator::Ne => truth(a != b),
                    BinaryOperator::Lt => truth(a < b),
                    BinaryOperator::Le => truth(a <= b),
                    BinaryOperator::Gt => truth(a > b),
                    BinaryOperator::Ge => truth(a >= b),
                    BinaryOperator::And | BinaryOperator::Or => unreachable!("handled above"),
                }
            }
            Compiled::Call(f, xs) => {
                let x = |i: usize| xs.get(i).map_or(f64::NAN, |e| e.eval(row));
                match f {
                    Function::Abs => x(0).abs(),
                    Function::Sqrt => x(0).sqrt(),
                    Function::Min => x(0).min(x(1)),
                    Function::Max => x(0).max(x(1)),
                    Function::Hypot => x(0).hypot(x(1)),
                    // Compiled as `Norm` and `Dist`.
                    Function::Dist | Function::Norm => f64::NAN,
                }
            }
            Compiled::Norm(p) => p.iter().map(|c| c.eval(row).powi(2)).sum::<f64>().sqrt(),
            Compiled::Dist(p, q) => {
                p.iter().zip(q).map(|(a, b)| (a.eval(row) - b.eval(row)).powi(2)).sum::<f64>().sqrt()
            }
        }
    }
}

impl CompiledSignal {
    /// The value of the expression on a row of signal values (a missing
    /// value reads `0`).
    pub fn eval(&self, row: &[f64]) -> f64 {
        self.top.eval(row)
    }

    /// `true` if the value is not zero.
    pub fn holds(&self, row: &[f64]) -> bool {
        self.eval(row) != 0.0
    }

    /// `true` if the expression is a comparison `<`, `<=`, `>=` or `>`,
    /// whose robustness is the difference of its sides; `false` if its
    /// robustness is `±∞` by its truth value.
    pub fn is_comparison(&self) -> bool {
        self.comparison.is_some()
    }

    /// The robustness of the expression as a prop (SEMANTICS.md 6): for
    /// `e1 >= e2` and `e1 > e2`, `e1 - e2`; for `e1 <= e2` and `e1 < e2`,
    /// `e2 - e1` ([`Comparison::robustness`]); for anything else `+∞` if it
    /// holds, else `-∞`.
    ///
    /// ```
    /// use tbt_core::syntax::SignalExpr;
    /// let columns = ["x".to_string(), "y".to_string()];
    /// let near = SignalExpr::parse("dist((x, y), (3, 4)) <= 1").unwrap().compile(&columns).unwrap();
    /// assert_eq!(near.robustness(&[0.0, 0.0]), -4.0);
    /// let same = SignalExpr::parse("x == y").unwrap().compile(&columns).unwrap();
    /// assert_eq!(same.robustness(&[1.0, 1.0]), f64::INFINITY);
    /// ```
    pub fn robustness(&self, row: &[f64]) -> f64 {
        match &self.comparison {
            Some((op, l, r)) => op.robustness(l.eval(row), r.eval(row)),
            None => boolean_robustness(self.holds(row)),
        }
    }
}
