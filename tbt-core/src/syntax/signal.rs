//! Propositions of `.tbt` files: expressions over named signals.
//!
//! A signal is a column of the trace. Its value is a number; `true` and
//! `false` read as `1` and `0`. An expression is true when its value is not
//! zero, so a bare signal is a proposition (`prop moving = moving;`), and so is
//! a comparison (`battery > 80`). The operators are Rust's, with Rust's
//! precedence: unary `!` and `-`; `*`, `/`, `%`; `+`, `-`; the comparisons
//! `==`, `!=`, `<`, `<=`, `>`, `>=`; `&&`; `||`; and the functions `abs(x)`,
//! `sqrt(x)`, `min(x, y)`, `max(x, y)`, `hypot(x, y)` (also written as Rust
//! methods: `x.abs()`, `x.sqrt()`, `x.min(y)`, `x.max(y)`, `x.hypot(y)`).
//!
//! **Points.** A tuple of two or three expressions, `(x, y)` or `(x, y, z)`,
//! is a point; points are the arguments of `dist(p, q)` (the Euclidean
//! distance of two points of the same dimension) and `norm(p)` (the length
//! of a vector), and nothing else: `dist((ee_x, ee_y, ee_z), (cube_x, cube_y,
//! cube_z)) <= 0.05`. A point where a number is expected, a number where a
//! point is, a point of another dimension, or a function given the wrong
//! number of arguments is an error at those tokens.
//!
//! **Robustness** (SEMANTICS.md 6). A prop that is a comparison `e1 >= e2`
//! or `e1 > e2` has the robustness `e1 - e2`; `e1 <= e2` or `e1 < e2` has
//! `e2 - e1` ([`CompiledSignal::robustness`]). Every other prop (a bare
//! signal, `==`, `!=`, `&&`, …) is Boolean: `+∞` when it holds, `-∞` when not.
//!
//! Here are the expressions and their printing; the conversion from `syn`'s
//! expressions (every refusal at its tokens) is in `signal/convert.rs`, the
//! binding to a trace's columns and the evaluation in `signal/compiled.rs`.

use std::fmt;

use proc_macro2::Ident;

use super::ast::SignalAst;
use super::error::{DiagnosticKind, Diagnostics, Error};
use crate::props::{Comparison, boolean_robustness};

mod compiled;
mod convert;

pub use compiled::{CompileError, CompiledSignal};

/// A unary operator of a signal expression.
#[non_exhaustive]
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum UnaryOperator {
    /// `!x`: `1` if `x` is zero, else `0`.
    Not,
    /// `-x`.
    Neg,
}

/// A binary operator of a signal expression.
#[non_exhaustive]
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum BinaryOperator {
    /// `+`.
    Add,
    /// `-`.
    Sub,
    /// `*`.
    Mul,
    /// `/`.
    Div,
    /// `%`.
    Rem,
    /// `==`.
    Eq,
    /// `!=`.
    Ne,
    /// `<`.
    Lt,
    /// `<=`.
    Le,
    /// `>`.
    Gt,
    /// `>=`.
    Ge,
    /// `&&` (on truth values).
    And,
    /// `||` (on truth values).
    Or,
}

impl BinaryOperator {
    fn symbol(self) -> &'static str {
        match self {
            BinaryOperator::Add => "+",
            BinaryOperator::Sub => "-",
            BinaryOperator::Mul => "*",
            BinaryOperator::Div => "/",
            BinaryOperator::Rem => "%",
            BinaryOperator::Eq => "==",
            BinaryOperator::Ne => "!=",
            BinaryOperator::Lt => "<",
            BinaryOperator::Le => "<=",
            BinaryOperator::Gt => ">",
            BinaryOperator::Ge => ">=",
            BinaryOperator::And => "&&",
            BinaryOperator::Or => "||",
        }
    }

    /// Rust's binding strength (higher binds tighter).
    fn precedence(self) -> u8 {
        match self {
            BinaryOperator::Or => 1,
            BinaryOperator::And => 2,
            BinaryOperator::Eq
            | BinaryOperator::Ne
            | BinaryOperator::Lt
            | BinaryOperator::Le
            | BinaryOperator::Gt
            | BinaryOperator::Ge => 3,
            BinaryOperator::Add | BinaryOperator::Sub => 4,
            BinaryOperator::Mul | BinaryOperator::Div | BinaryOperator::Rem => 5,
        }
    }

    fn is_comparison(self) -> bool {
        self.precedence() == 3
    }

    /// The comparison whose robustness is the difference of its sides
    /// (`<`, `<=`, `>=`, `>`); `None` for every other operator (`==` and `!=`
    /// are Boolean).
    pub fn comparison(self) -> Option<Comparison> {
        match self {
            BinaryOperator::Lt => Some(Comparison::Lt),
            BinaryOperator::Le => Some(Comparison::Le),
            BinaryOperator::Ge => Some(Comparison::Ge),
            BinaryOperator::Gt => Some(Comparison::Gt),
            _ => None,
        }
    }
}

/// A function of a signal expression.
#[non_exhaustive]
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Function {
    /// `abs(x)`.
    Abs,
    /// `sqrt(x)` (not a number for `x < 0`).
    Sqrt,
    /// `min(x, y)`.
    Min,
    /// `max(x, y)`.
    Max,
    /// `hypot(x, y)`: `sqrt(x² + y²)`, without overflow or underflow on the way.
    Hypot,
    /// `dist(p, q)`: the Euclidean distance of two points of the same
    /// dimension (2 or 3), `sqrt(Σ (p_i - q_i)²)`.
    Dist,
    /// `norm(p)`: the Euclidean length of a point (2 or 3 coordinates),
    /// `sqrt(Σ p_i²)`.
    Norm,
}

/// What a function takes.
#[derive(Clone, Copy, PartialEq, Eq)]
enum Shape {
    /// Numbers.
    Numbers,
    /// Points.
    Points,
}

impl Function {
    /// Its name in the grammar.
    pub fn name(self) -> &'static str {
        match self {
            Function::Abs => "abs",
            Function::Sqrt => "sqrt",
            Function::Min => "min",
            Function::Max => "max",
            Function::Hypot => "hypot",
            Function::Dist => "dist",
            Function::Norm => "norm",
        }
    }

    /// How many arguments it takes.
    pub fn arity(self) -> usize {
        match self {
            Function::Abs | Function::Sqrt | Function::Norm => 1,
            Function::Min | Function::Max | Function::Hypot | Function::Dist => 2,
        }
    }

    fn shape(self) -> Shape {
        match self {
            Function::Dist | Function::Norm => Shape::Points,
            _ => Shape::Numbers,
        }
    }

    /// How it is called, for error messages.
    fn usage(self) -> &'static str {
        match self {
            Function::Abs => "`abs(x)`",
            Function::Sqrt => "`sqrt(x)`",
            Function::Min => "`min(x, y)`",
            Function::Max => "`max(x, y)`",
            Function::Hypot => "`hypot(x, y)`",
            Function::Dist => "`dist(p, q)`, two points such as `(x, y, z)`",
            Function::Norm => "`norm(p)`, a point such as `(x, y)`",
        }
    }

    /// Whether it may also be written as a method (`x.abs()`), as in Rust.
    fn is_method(self) -> bool {
        self.shape() == Shape::Numbers
    }

    fn from_name(name: &str) -> Option<Function> {
        match name {
            "abs" => Some(Function::Abs),
            "sqrt" => Some(Function::Sqrt),
            "min" => Some(Function::Min),
            "max" => Some(Function::Max),
            "hypot" => Some(Function::Hypot),
            "dist" => Some(Function::Dist),
            "norm" => Some(Function::Norm),
            _ => None,
        }
    }
}

const FUNCTIONS: &str = "`abs`, `sqrt`, `min`, `max`, `hypot`, `dist` or `norm`";
const METHODS: &str = "`abs`, `sqrt`, `min`, `max` or `hypot`";

/// An expression over signals (the right side of a `prop` in a `.tbt` file).
///
/// ```
/// use tbt_core::syntax::SignalExpr;
/// let e = SignalExpr::parse("battery > 80 && !docked").unwrap();
/// let c = e.compile(&["docked".to_string(), "battery".to_string()]).unwrap();
/// assert!(c.holds(&[0.0, 95.0]));
/// assert!(!c.holds(&[1.0, 95.0]));
/// assert_eq!(e.to_string(), "battery > 80 && !docked");
/// ```
#[non_exhaustive]
#[derive(Clone, Debug, PartialEq)]
pub enum SignalExpr {
    /// A numeric literal.
    Num(f64),
    /// `true` or `false`.
    Bool(bool),
    /// A signal, by name.
    Signal(String),
    /// A `const` of the spec, by name, with its value.
    Const(String, f64),
    /// A unary operation.
    Unary(UnaryOperator, Box<SignalExpr>),
    /// A binary operation.
    Binary(BinaryOperator, Box<SignalExpr>, Box<SignalExpr>),
    /// A function call.
    Call(Function, Vec<SignalExpr>),
    /// A point `(x, y)` or `(x, y, z)`: only an argument of
    /// [`Function::Dist`] and [`Function::Norm`].
    Point(Vec<SignalExpr>),
}

/// A signal that a trace does not have.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
#[error("unknown signal `{0}`: the trace has no column of that name")]
pub struct UnknownSignal(pub String);

impl SignalExpr {
    /// Parses an expression on its own (no constants: every name is a signal).
    pub fn parse(src: &str) -> Result<SignalExpr, Diagnostics> {
        let tokens = super::lex(src)?;
        let e: syn::Expr = syn::parse2(tokens).map_err(|e| Diagnostics::from_errors(src, vec![e.into()]))?;
        SignalAst::from_expr(&e).map(|a| a.expr).map_err(|e| Diagnostics::from_errors(src, vec![e]))
    }

    /// Every signal name, in order of first occurrence.
    pub fn signals(&self) -> Vec<&str> {
        let mut out = Vec::new();
        self.collect(&mut out);
        out
    }

    fn collect<'a>(&'a self, out: &mut Vec<&'a str>) {
        match self {
            SignalExpr::Signal(s) => {
                if !out.contains(&s.as_str()) {
                    out.push(s);
                }
            }
            SignalExpr::Num(_) | SignalExpr::Bool(_) | SignalExpr::Const(..) => {}
            SignalExpr::Unary(_, x) => x.collect(out),
            SignalExpr::Binary(_, l, r) => {
                l.collect(out);
                r.collect(out);
            }
            SignalExpr::Call(_, xs) | SignalExpr::Point(xs) => xs.iter().for_each(|x| x.collect(out)),
        }
    }

    /// Replaces the signals named like a constant by that constant.
    pub(crate) fn resolve_consts(&mut self, lookup: &dyn Fn(&str) -> Option<f64>) {
        match self {
            SignalExpr::Signal(s) => {
                if let Some(v) = lookup(s) {
                    *self = SignalExpr::Const(std::mem::take(s), v);
                }
            }
            SignalExpr::Num(_) | SignalExpr::Bool(_) | SignalExpr::Const(..) => {}
            SignalExpr::Unary(_, x) => x.resolve_consts(lookup),
            SignalExpr::Binary(_, l, r) => {
                l.resolve_consts(lookup);
                r.resolve_consts(lookup);
            }
            SignalExpr::Call(_, xs) | SignalExpr::Point(xs) => xs.iter_mut().for_each(|x| x.resolve_consts(lookup)),
        }
    }

    /// The comparison this expression is, with its two sides, if its
    /// operator is `<`, `<=`, `>=` or `>` (the props whose robustness is the
    /// difference of the sides, SEMANTICS.md 6).
    ///
    /// ```
    /// use tbt_core::Comparison;
    /// use tbt_core::syntax::SignalExpr;
    /// let e = SignalExpr::parse("battery > 80").unwrap();
    /// let (op, lhs, rhs) = e.comparison().unwrap();
    /// assert_eq!((op, lhs.to_string(), rhs.to_string()), (Comparison::Gt, "battery".into(), "80".into()));
    /// assert!(SignalExpr::parse("x == 1").unwrap().comparison().is_none());
    /// ```
    pub fn comparison(&self) -> Option<(Comparison, &SignalExpr, &SignalExpr)> {
        match self {
            SignalExpr::Binary(op, l, r) => op.comparison().map(|c| (c, &**l, &**r)),
            _ => None,
        }
    }

    fn precedence(&self) -> u8 {
        match self {
            SignalExpr::Binary(op, ..) => op.precedence(),
            SignalExpr::Unary(..) => 6,
            SignalExpr::Num(v) if v.is_sign_negative() => 6,
            _ => 7,
        }
    }

    fn fmt_list(xs: &[SignalExpr], f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str("(")?;
        for (i, x) in xs.iter().enumerate() {
            if i > 0 {
                f.write_str(", ")?;
            }
            x.fmt_at(f, 0)?;
        }
        f.write_str(")")
    }

    fn fmt_at(&self, f: &mut fmt::Formatter<'_>, min: u8) -> fmt::Result {
        if self.precedence() < min {
            f.write_str("(")?;
            self.fmt_at(f, 0)?;
            return f.write_str(")");
        }
        match self {
            SignalExpr::Num(v) => write!(f, "{v}"),
            SignalExpr::Bool(b) => write!(f, "{b}"),
            SignalExpr::Signal(s) | SignalExpr::Const(s, _) => f.write_str(s),
            SignalExpr::Unary(op, x) => {
                f.write_str(if *op == UnaryOperator::Not { "!" } else { "-" })?;
                x.fmt_at(f, 6)
            }
            SignalExpr::Binary(op, l, r) => {
                let p = op.precedence();
                // Left-associative; comparisons do not chain at all.
                l.fmt_at(f, if op.is_comparison() { p + 1 } else { p })?;
                write!(f, " {} ", op.symbol())?;
                r.fmt_at(f, p + 1)
            }
            SignalExpr::Call(func, xs) => {
                f.write_str(func.name())?;
                SignalExpr::fmt_list(xs, f)
            }
            SignalExpr::Point(xs) => SignalExpr::fmt_list(xs, f),
        }
    }
}

/// Prints the expression with Rust's precedence and the fewest parentheses.
impl fmt::Display for SignalExpr {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        self.fmt_at(f, 0)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn eval(src: &str, cols: &[&str], row: &[f64]) -> f64 {
        let cols: Vec<String> = cols.iter().map(|c| c.to_string()).collect();
        SignalExpr::parse(src).unwrap().compile(&cols).unwrap().eval(row)
    }

    #[test]
    fn rust_precedence_and_functions() {
        assert_eq!(eval("1 + 2 * 3", &[], &[]), 7.0);
        assert_eq!(eval("(1 + 2) * 3", &[], &[]), 9.0);
        assert_eq!(eval("10 - 4 - 3", &[], &[]), 3.0);
        assert_eq!(eval("abs(x - 5) <= 0.5", &["x"], &[5.25]), 1.0);
        assert_eq!(eval("(x - 5).abs() <= 0.5", &["x"], &[6.0]), 0.0);
        assert_eq!(eval("min(a, b) + max(a, b)", &["a", "b"], &[2.0, 7.0]), 9.0);
        assert_eq!(eval("!a || b && false", &["a", "b"], &[1.0, 1.0]), 0.0);
        assert_eq!(eval("-x > -3", &["x"], &[2.0]), 1.0);
        assert_eq!(eval("p", &["p"], &[0.5]), 0.5);
    }

    #[test]
    fn display_reads_back() {
        for src in
            ["a - (b - c)", "(a || b) && c", "!(a > 1)", "a * (b + c) % 2", "-(a + b)", "max(a, b - 1) != abs(c)"]
        {
            let e = SignalExpr::parse(src).unwrap();
            assert_eq!(e.to_string(), src);
            assert_eq!(SignalExpr::parse(&e.to_string()).unwrap(), e);
        }
        let e = SignalExpr::parse("((a)) - b").unwrap();
        assert_eq!(e.to_string(), "a - b");
    }

    #[test]
    fn refuses_what_is_not_in_the_grammar() {
        for (src, msg) in [
            ("a & b", "this operator is not allowed"),
            ("cbrt(a)", "unknown function `cbrt`"),
            ("abs(a, b)", "`abs` takes 1 argument (`abs(x)`), found 2"),
            ("a.b", "this is not allowed in a prop"),
            ("\"x\"", "this literal is not allowed"),
            ("a::b", "expected a signal name"),
        ] {
            let e = SignalExpr::parse(src).unwrap_err();
            assert!(e.to_string().contains(msg), "{src}: {e}");
        }
        let cols = vec!["a".to_string()];
        assert_eq!(
            SignalExpr::parse("b").unwrap().compile(&cols).unwrap_err(),
            CompileError::UnknownSignal(UnknownSignal("b".into()))
        );
    }

    fn close(a: f64, b: f64) -> bool {
        (a - b).abs() <= 1e-12 * (1.0 + b.abs())
    }

    #[test]
    fn values_of_the_functions() {
        let cols = ["x", "y", "z", "u", "v", "w"];
        let row = [3.0, -4.0, 12.0, 1.0, 2.0, 3.0];
        for (src, expected) in [
            ("abs(y)", 4.0),
            ("y.abs()", 4.0),
            ("sqrt(16)", 4.0),
            ("(x * 12).sqrt()", 6.0),
            ("min(x, y)", -4.0),
            ("x.max(y)", 3.0),
            ("hypot(x, y)", 5.0),
            ("x.hypot(y)", 5.0),
            ("hypot(1e200, 1e200)", 1e200 * std::f64::consts::SQRT_2),
            ("norm((x, y))", 5.0),
            ("norm((x, y, z))", 13.0),
            ("dist((x, y), (0, 0))", 5.0),
            ("dist((u, v, w), (u + 3, v - 4, w + 12))", 13.0),
            ("dist((x, y, z), (u, v, w))", (4.0f64 + 36.0 + 81.0).sqrt()),
            ("norm(((x), (y)))", 5.0),
            ("dist(((x, y)), (x, y))", 0.0),
            ("2 * norm((x - u, y - v)) + 1", 2.0 * (4.0f64 + 36.0).sqrt() + 1.0),
        ] {
            let v = eval(src, &cols, &row);
            assert!(close(v, expected), "{src}: {v} != {expected}");
        }
        assert!(eval("sqrt(y)", &cols, &row).is_nan());
    }

    #[test]
    fn points_print_and_read_back() {
        for src in ["dist((a, b, c), (d, e, f)) <= 0.05", "norm((a - b, c)) > 1", "hypot(a, b) + sqrt(c)"] {
            let e = SignalExpr::parse(src).unwrap();
            assert_eq!(e.to_string(), src);
            assert_eq!(SignalExpr::parse(&e.to_string()).unwrap(), e);
        }
        assert_eq!(SignalExpr::parse("a.hypot(b)").unwrap().to_string(), "hypot(a, b)");
        let e = SignalExpr::parse("dist((a, b), (c, d))").unwrap();
        assert_eq!(e.signals(), ["a", "b", "c", "d"]);
    }

    fn robustness(src: &str, cols: &[&str], row: &[f64]) -> f64 {
        let cols: Vec<String> = cols.iter().map(|c| c.to_string()).collect();
        SignalExpr::parse(src).unwrap().compile(&cols).unwrap().robustness(row)
    }

    #[test]
    fn robustness_of_each_comparison() {
        let cols = ["x", "y"];
        // `>=` and `>`: left minus right; `<=` and `<`: right minus left.
        for (src, row, expected) in [
            ("x >= 80", [95.0, 0.0], 15.0),
            ("x > 80", [70.0, 0.0], -10.0),
            ("x > 80", [80.0, 0.0], 0.0),
            ("x <= 0.5", [0.25, 0.0], 0.25),
            ("x < y", [3.0, 1.0], -2.0),
            ("2 * x >= y + 1", [3.0, 1.0], 4.0),
            ("norm((x, y)) <= 1", [0.6, 0.8], 0.0),
            ("dist((x, y), (0, 0)) <= 6", [3.0, 4.0], 1.0),
            ("(x > y)", [3.0, 1.0], 2.0),
        ] {
            assert!(close(robustness(src, &cols, &row), expected), "{src} at {row:?}");
        }
        // Everything else is Boolean: ±∞ by the truth value.
        let inf = f64::INFINITY;
        for (src, row, expected) in [
            ("x == y", [1.0, 1.0], inf),
            ("x == y", [1.0, 2.0], -inf),
            ("x != y", [1.0, 2.0], inf),
            ("x", [0.0, 0.0], -inf),
            ("x", [0.5, 0.0], inf),
            ("x > 1 && y > 1", [2.0, 3.0], inf),
            ("!(x > 1)", [2.0, 3.0], -inf),
            ("x > 1 || y > 1", [0.0, 0.0], -inf),
            ("true", [0.0, 0.0], inf),
        ] {
            assert_eq!(robustness(src, &cols, &row), expected, "{src} at {row:?}");
        }
        // Not a number: the truth value decides.
        assert_eq!(robustness("sqrt(x) >= 0", &cols, &[-1.0, 0.0]), -inf);
        assert_eq!(robustness("x / 0 >= y / 0", &cols, &[1.0, 1.0]), inf);
    }

    #[test]
    fn the_sign_of_the_robustness_agrees_with_the_truth_value() {
        let cols = ["x", "y"];
        let srcs = ["x > y", "x >= y", "x < y", "x <= y", "hypot(x, y) <= 2", "x == y", "min(x, y) > 0"];
        for src in srcs {
            let compiled = SignalExpr::parse(src).unwrap().compile(&cols.map(String::from)).unwrap();
            for x in [-2.0, -0.5, 0.0, 1.0, 2.0] {
                for y in [-1.0, 0.0, 1.0, 2.0] {
                    let (r, h) = (compiled.robustness(&[x, y]), compiled.holds(&[x, y]));
                    assert!(if h { r >= 0.0 } else { r <= 0.0 }, "{src} at ({x}, {y}): {r} {h}");
                }
            }
        }
    }

    /// The error, its kind, and the text it points at.
    fn error(src: &str) -> (String, DiagnosticKind, String) {
        let e = SignalExpr::parse(src).unwrap_err();
        assert_eq!(e.len(), 1, "{src}: {e}");
        let d = e.iter().next().unwrap();
        let range = d.location().range.clone();
        (d.message().to_string(), d.kind().clone(), src[range].to_string())
    }

    #[test]
    fn arity_and_shape_errors_are_at_their_tokens() {
        use DiagnosticKind::{PropExpression, PropShape};
        for (src, message, kind, at) in [
            ("hypot(x) > 1", "`hypot` takes 2 arguments (`hypot(x, y)`), found 1", PropShape, "hypot(x)"),
            ("x.hypot(y, z)", "`hypot` takes 2 arguments (`hypot(x, y)`), found 3", PropShape, "x.hypot(y, z)"),
            ("1 + sqrt()", "`sqrt` takes 1 argument (`sqrt(x)`), found 0", PropShape, "sqrt()"),
            ("norm((a, b), (c, d))", "`norm` takes 1 argument", PropShape, "norm((a, b), (c, d))"),
            ("dist((a, b)) < 1", "`dist` takes 2 arguments", PropShape, "dist((a, b))"),
            (
                "norm(x) <= 1",
                "`norm` takes points: expected a point `(x, y)` or `(x, y, z)`, found a number",
                PropShape,
                "x",
            ),
            ("dist((a, b), c - d)", "found a number", PropShape, "c - d"),
            (
                "dist((a, b), (c, d, e))",
                "`dist` of points of different dimensions: the first has 2 coordinates, this one 3",
                PropShape,
                "(c, d, e)",
            ),
            ("norm((a, b, c, d))", "a point has 2 or 3 coordinates, found 4", PropShape, "(a, b, c, d)"),
            ("norm((a,))", "a point has 2 or 3 coordinates, found 1", PropShape, "(a,)"),
            ("norm(())", "a point has 2 or 3 coordinates, found 0", PropShape, "()"),
            ("(a, b) <= 1", "a point is only an argument of `dist(p, q)` or `norm(p)`", PropShape, "(a, b)"),
            ("abs((a, b))", "here a number is expected", PropShape, "(a, b)"),
            ("norm(((a, b), c))", "here a number is expected", PropShape, "(a, b)"),
            (
                "(a, b).norm()",
                "unknown method `norm` (expected `abs`, `sqrt`, `min`, `max` or `hypot`; write `norm(…)` as a function)",
                PropExpression,
                "norm",
            ),
            ("dist2((a, b), (c, d))", "unknown function `dist2`", PropExpression, "dist2"),
        ] {
            let (m, k, t) = error(src);
            assert!(m.contains(message), "{src}: {m}");
            assert_eq!((k, t.as_str()), (kind, at), "{src}: {m}");
        }
    }

    #[test]
    fn hand_built_expressions_of_the_wrong_shape_do_not_compile() {
        let x = || SignalExpr::Num(1.0);
        let point = |n: usize| SignalExpr::Point((0..n).map(|_| x()).collect());
        for bad in [
            SignalExpr::Call(Function::Abs, vec![]),
            SignalExpr::Call(Function::Hypot, vec![x()]),
            SignalExpr::Call(Function::Norm, vec![x()]),
            SignalExpr::Call(Function::Norm, vec![point(4)]),
            SignalExpr::Call(Function::Dist, vec![point(2), point(3)]),
            SignalExpr::Binary(BinaryOperator::Add, Box::new(point(2)), Box::new(x())),
        ] {
            assert!(bad.compile(&[]).is_err(), "{bad:?}");
        }
        assert!(SignalExpr::Call(Function::Dist, vec![point(3), point(3)]).compile(&[]).is_ok());
    }
}
