//! Propositions of `.tbt` files: expressions over named signals.
//!
//! A signal is a column of the trace. Its value is a number; `true` and
//! `false` read as `1` and `0`. An expression is true when its value is not
//! zero, so a bare signal is a proposition (`prop moving = moving;`), and so is
//! a comparison (`battery > 80`). The operators are Rust's, with Rust's
//! precedence: unary `!` and `-`; `*`, `/`, `%`; `+`, `-`; the comparisons
//! `==`, `!=`, `<`, `<=`, `>`, `>=`; `&&`; `||`; and the functions `abs(x)`,
//! `min(x, y)`, `max(x, y)` (also written `x.abs()`, `x.min(y)`, `x.max(y)`).

use std::fmt;

use proc_macro2::Ident;

use super::ast::SignalAst;
use super::error::{DiagnosticKind, Diagnostics, Error};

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
}

/// A function of a signal expression.
#[non_exhaustive]
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Function {
    /// `abs(x)`.
    Abs,
    /// `min(x, y)`.
    Min,
    /// `max(x, y)`.
    Max,
}

impl Function {
    fn name(self) -> &'static str {
        match self {
            Function::Abs => "abs",
            Function::Min => "min",
            Function::Max => "max",
        }
    }

    fn arity(self) -> usize {
        match self {
            Function::Abs => 1,
            Function::Min | Function::Max => 2,
        }
    }

    fn from_name(name: &str) -> Option<Function> {
        match name {
            "abs" => Some(Function::Abs),
            "min" => Some(Function::Min),
            "max" => Some(Function::Max),
            _ => None,
        }
    }
}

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
}

/// A signal that a trace does not have.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
#[error("unknown signal `{0}`: the trace has no column of that name")]
pub struct UnknownSignal(pub String);

impl SignalAst {
    /// Converts a parsed Rust expression, refusing what the grammar does not have.
    pub(crate) fn from_expr(e: &syn::Expr) -> syn::Result<SignalAst> {
        let mut names = Vec::new();
        let expr = convert(e, &mut names)?;
        Ok(SignalAst { expr, names })
    }
}

const ALLOWED: &str =
    "expected signals, numbers, `true`/`false`, arithmetic, comparisons, `abs`, `min`, `max`, `!`, `&&`, `||`";

fn convert(e: &syn::Expr, names: &mut Vec<Ident>) -> syn::Result<SignalExpr> {
    use syn::{BinOp as B, Expr, Lit, UnOp as Un};
    match e {
        Expr::Lit(l) => match &l.lit {
            Lit::Int(i) => number(i.base10_digits(), i.span()),
            Lit::Float(f) => number(f.base10_digits(), f.span()),
            Lit::Bool(b) => Ok(SignalExpr::Bool(b.value)),
            other => Err(syn::Error::new(other.span(), format!("this literal is not allowed in a prop: {ALLOWED}"))),
        },
        Expr::Path(p) => match p.path.get_ident() {
            Some(id) if p.qself.is_none() => {
                names.push(id.clone());
                Ok(SignalExpr::Signal(id.to_string()))
            }
            _ => Err(syn::Error::new_spanned(p, "expected a signal name (a single identifier)")),
        },
        Expr::Paren(p) => convert(&p.expr, names),
        Expr::Group(g) => convert(&g.expr, names),
        Expr::Unary(u) => {
            let op = match u.op {
                Un::Not(_) => UnaryOperator::Not,
                Un::Neg(_) => UnaryOperator::Neg,
                _ => {
                    return Err(syn::Error::new_spanned(
                        u.op,
                        format!("this operator is not allowed in a prop: {ALLOWED}"),
                    ));
                }
            };
            Ok(SignalExpr::Unary(op, Box::new(convert(&u.expr, names)?)))
        }
        Expr::Binary(b) => {
            let op = match b.op {
                B::Add(_) => BinaryOperator::Add,
                B::Sub(_) => BinaryOperator::Sub,
                B::Mul(_) => BinaryOperator::Mul,
                B::Div(_) => BinaryOperator::Div,
                B::Rem(_) => BinaryOperator::Rem,
                B::Eq(_) => BinaryOperator::Eq,
                B::Ne(_) => BinaryOperator::Ne,
                B::Lt(_) => BinaryOperator::Lt,
                B::Le(_) => BinaryOperator::Le,
                B::Gt(_) => BinaryOperator::Gt,
                B::Ge(_) => BinaryOperator::Ge,
                B::And(_) => BinaryOperator::And,
                B::Or(_) => BinaryOperator::Or,
                _ => {
                    return Err(syn::Error::new_spanned(
                        b.op,
                        format!("this operator is not allowed in a prop: {ALLOWED}"),
                    ));
                }
            };
            let l = convert(&b.left, names)?;
            let r = convert(&b.right, names)?;
            Ok(SignalExpr::Binary(op, Box::new(l), Box::new(r)))
        }
        Expr::Call(c) => {
            let name = match &*c.func {
                Expr::Path(p) if p.qself.is_none() => p.path.get_ident(),
                _ => None,
            };
            let Some(name) = name else {
                return Err(syn::Error::new_spanned(&c.func, "expected a function name: `abs`, `min` or `max`"));
            };
            let Some(func) = Function::from_name(&name.to_string()) else {
                return Err(syn::Error::new_spanned(
                    name,
                    format!("unknown function `{name}` (expected `abs`, `min` or `max`)"),
                ));
            };
            if c.args.len() != func.arity() {
                return Err(syn::Error::new_spanned(
                    c,
                    format!("`{}` takes {} argument(s), found {}", func.name(), func.arity(), c.args.len()),
                ));
            }
            let args = c.args.iter().map(|a| convert(a, names)).collect::<syn::Result<_>>()?;
            Ok(SignalExpr::Call(func, args))
        }
        Expr::MethodCall(m) => {
            let Some(func) = Function::from_name(&m.method.to_string()).filter(|_| m.turbofish.is_none()) else {
                return Err(syn::Error::new_spanned(
                    &m.method,
                    format!("unknown method `{}` (expected `abs`, `min` or `max`)", m.method),
                ));
            };
            if m.args.len() + 1 != func.arity() {
                return Err(syn::Error::new_spanned(
                    m,
                    format!("`{}` takes {} argument(s), found {}", func.name(), func.arity(), m.args.len() + 1),
                ));
            }
            let mut args = vec![convert(&m.receiver, names)?];
            for a in &m.args {
                args.push(convert(a, names)?);
            }
            Ok(SignalExpr::Call(func, args))
        }
        other => Err(syn::Error::new_spanned(other, format!("this is not allowed in a prop: {ALLOWED}"))),
    }
}

fn number(digits: &str, span: proc_macro2::Span) -> syn::Result<SignalExpr> {
    digits.parse::<f64>().map(SignalExpr::Num).map_err(|e| syn::Error::new(span, format!("invalid number: {e}")))
}

impl SignalExpr {
    /// Parses an expression on its own (no constants: every name is a signal).
    pub fn parse(src: &str) -> Result<SignalExpr, Diagnostics> {
        let tokens = super::lex(src)?;
        let e: syn::Expr = syn::parse2(tokens).map_err(|e| Diagnostics::from_errors(src, vec![e.into()]))?;
        SignalAst::from_expr(&e)
            .map(|a| a.expr)
            .map_err(|e| Diagnostics::from_errors(src, vec![Error::with(DiagnosticKind::PropExpression, e)]))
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
            SignalExpr::Call(_, xs) => xs.iter().for_each(|x| x.collect(out)),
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
            SignalExpr::Call(_, xs) => xs.iter_mut().for_each(|x| x.resolve_consts(lookup)),
        }
    }

    /// Binds the signals to the columns of a trace (`columns[i]` is the name of
    /// the value `row[i]` that [`CompiledSignal::eval`] will be given).
    pub fn compile(&self, columns: &[String]) -> Result<CompiledSignal, UnknownSignal> {
        Ok(CompiledSignal(self.compile_node(columns)?))
    }

    fn compile_node(&self, columns: &[String]) -> Result<Compiled, UnknownSignal> {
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
                Compiled::Call(*f, xs.iter().map(|x| x.compile_node(columns)).collect::<Result<_, _>>()?)
            }
        })
    }

    fn precedence(&self) -> u8 {
        match self {
            SignalExpr::Binary(op, ..) => op.precedence(),
            SignalExpr::Unary(..) => 6,
            SignalExpr::Num(v) if v.is_sign_negative() => 6,
            _ => 7,
        }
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
                write!(f, "{}(", func.name())?;
                for (i, x) in xs.iter().enumerate() {
                    if i > 0 {
                        f.write_str(", ")?;
                    }
                    x.fmt_at(f, 0)?;
                }
                f.write_str(")")
            }
        }
    }
}

/// Prints the expression with Rust's precedence and the fewest parentheses.
impl fmt::Display for SignalExpr {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        self.fmt_at(f, 0)
    }
}

#[derive(Clone, Debug)]
enum Compiled {
    Num(f64),
    Col(usize),
    Unary(UnaryOperator, Box<Compiled>),
    Binary(BinaryOperator, Box<Compiled>, Box<Compiled>),
    Call(Function, Vec<Compiled>),
}

/// A [`SignalExpr`] bound to the columns of a trace.
#[derive(Clone, Debug)]
pub struct CompiledSignal(Compiled);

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
            Compiled::Call(Function::Abs, xs) => xs[0].eval(row).abs(),
            Compiled::Call(Function::Min, xs) => xs[0].eval(row).min(xs[1].eval(row)),
            Compiled::Call(Function::Max, xs) => xs[0].eval(row).max(xs[1].eval(row)),
        }
    }
}

impl CompiledSignal {
    /// The value of the expression on a row of signal values (a missing
    /// value reads `0`).
    pub fn eval(&self, row: &[f64]) -> f64 {
        self.0.eval(row)
    }

    /// `true` if the value is not zero.
    pub fn holds(&self, row: &[f64]) -> bool {
        self.eval(row) != 0.0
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
            ("sqrt(a)", "unknown function `sqrt`"),
            ("abs(a, b)", "`abs` takes 1 argument(s), found 2"),
            ("a.b", "this is not allowed in a prop"),
            ("\"x\"", "this literal is not allowed"),
            ("a::b", "expected a signal name"),
        ] {
            let e = SignalExpr::parse(src).unwrap_err();
            assert!(e.to_string().contains(msg), "{src}: {e}");
        }
        let cols = vec!["a".to_string()];
        assert_eq!(SignalExpr::parse("b").unwrap().compile(&cols).unwrap_err(), UnknownSignal("b".into()));
    }
}
