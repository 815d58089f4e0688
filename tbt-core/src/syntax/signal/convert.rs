//! From `syn`'s expressions to [`SignalExpr`]: what the grammar of props
//! has, each refusal an error at the tokens refused.

use super::*;

impl SignalAst {
    /// Converts a parsed Rust expression, refusing what the grammar does not
    /// have, and functions given arguments of the wrong number or shape.
    pub(crate) fn from_expr(e: &syn::Expr) -> Result<SignalAst, Error> {
        let mut names = Vec::new();
        let expr = convert(e, &mut names)?;
        Ok(SignalAst { expr, names })
    }
}

const ALLOWED: &str = "expected signals, numbers, `true`/`false`, arithmetic, comparisons, `!`, `&&`, `||`, `abs`, `sqrt`, `min`, `max`, `hypot`, `dist`, `norm`";

/// An error of `kind` over the tokens of `$tokens`.
macro_rules! error_at {
    ($kind:ident, $tokens:expr, $message:expr $(,)?) => {
        Error::with(DiagnosticKind::$kind, syn::Error::new_spanned($tokens, $message))
    };
}

/// Strips parentheses and invisible groups.
fn unwrap(mut e: &syn::Expr) -> &syn::Expr {
    loop {
        match e {
            syn::Expr::Paren(p) => e = &p.expr,
            syn::Expr::Group(g) => e = &g.expr,
            _ => return e,
        }
    }
}

/// A number-valued expression.
fn convert(e: &syn::Expr, names: &mut Vec<Ident>) -> Result<SignalExpr, Error> {
    use syn::{BinOp as B, Expr, Lit, UnOp as Un};
    match e {
        Expr::Lit(l) => match &l.lit {
            Lit::Int(i) => number(i.base10_digits(), i.span()),
            Lit::Float(f) => number(f.base10_digits(), f.span()),
            Lit::Bool(b) => Ok(SignalExpr::Bool(b.value)),
            other => Err(error_at!(PropExpression, other, format!("this literal is not allowed in a prop: {ALLOWED}"))),
        },
        Expr::Path(p) => match p.path.get_ident() {
            Some(id) if p.qself.is_none() => {
                names.push(id.clone());
                Ok(SignalExpr::Signal(id.to_string()))
            }
            _ => Err(error_at!(PropExpression, p, "expected a signal name (a single identifier)")),
        },
        Expr::Paren(p) => convert(&p.expr, names),
        Expr::Group(g) => convert(&g.expr, names),
        Expr::Tuple(t) => Err(error_at!(
            PropShape,
            t,
            "a point is only an argument of `dist(p, q)` or `norm(p)`: here a number is expected",
        )),
        Expr::Unary(u) => {
            let op = match u.op {
                Un::Not(_) => UnaryOperator::Not,
                Un::Neg(_) => UnaryOperator::Neg,
                _ => {
                    return Err(error_at!(
                        PropExpression,
                        u.op,
                        format!("this operator is not allowed in a prop: {ALLOWED}")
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
                    return Err(error_at!(
                        PropExpression,
                        b.op,
                        format!("this operator is not allowed in a prop: {ALLOWED}")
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
                return Err(error_at!(PropExpression, &c.func, format!("expected a function name: {FUNCTIONS}")));
            };
            let Some(func) = Function::from_name(&name.to_string()) else {
                return Err(error_at!(
                    PropExpression,
                    name,
                    format!("unknown function `{name}` (expected {FUNCTIONS})")
                ));
            };
            if c.args.len() != func.arity() {
                return Err(error_at!(PropShape, c, arity_message(func, c.args.len())));
            }
            let args: Vec<&Expr> = c.args.iter().collect();
            call(func, &args, names)
        }
        Expr::MethodCall(m) => {
            let func = Function::from_name(&m.method.to_string()).filter(|_| m.turbofish.is_none());
            let Some(func) = func.filter(|f| f.is_method()) else {
                let hint = match func {
                    Some(f) => format!("; write `{}(…)` as a function", f.name()),
                    None => String::new(),
                };
                return Err(error_at!(
                    PropExpression,
                    &m.method,
                    format!("unknown method `{}` (expected {METHODS}{hint})", m.method)
                ));
            };
            if m.args.len() + 1 != func.arity() {
                return Err(error_at!(PropShape, m, arity_message(func, m.args.len() + 1)));
            }
            let args: Vec<&Expr> = std::iter::once(&*m.receiver).chain(&m.args).collect();
            call(func, &args, names)
        }
        other => Err(error_at!(PropExpression, other, format!("this is not allowed in a prop: {ALLOWED}"))),
    }
}

fn arity_message(func: Function, found: usize) -> String {
    let n = func.arity();
    let what = if n == 1 { "argument" } else { "arguments" };
    format!("`{}` takes {n} {what} ({}), found {found}", func.name(), func.usage())
}

/// A call of `func` on `args` (already of the right number).
fn call(func: Function, args: &[&syn::Expr], names: &mut Vec<Ident>) -> Result<SignalExpr, Error> {
    if func.shape() == Shape::Numbers {
        let xs = args.iter().map(|a| convert(a, names)).collect::<Result<_, _>>()?;
        return Ok(SignalExpr::Call(func, xs));
    }
    let mut points = Vec::new();
    let mut first_dimension = None;
    for a in args {
        let syn::Expr::Tuple(t) = unwrap(a) else {
            return Err(error_at!(
                PropShape,
                a,
                format!("`{}` takes points: expected a point `(x, y)` or `(x, y, z)`, found a number", func.name()),
            ));
        };
        let n = t.elems.len();
        if !(2..=3).contains(&n) {
            return Err(error_at!(PropShape, t, format!("a point has 2 or 3 coordinates, found {n}")));
        }
        match first_dimension {
            Some(d) if d != n => {
                return Err(error_at!(
                    PropShape,
                    t,
                    format!(
                        "`{}` of points of different dimensions: the first has {d} coordinates, this one {n}",
                        func.name()
                    ),
                ));
            }
            _ => first_dimension = Some(n),
        }
        let xs = t.elems.iter().map(|x| convert(x, names)).collect::<Result<_, _>>()?;
        points.push(SignalExpr::Point(xs));
    }
    Ok(SignalExpr::Call(func, points))
}

fn number(digits: &str, span: proc_macro2::Span) -> Result<SignalExpr, Error> {
    digits
        .parse::<f64>()
        .map(SignalExpr::Num)
        .map_err(|e| Error::with(DiagnosticKind::PropExpression, syn::Error::new(span, format!("invalid number: {e}"))))
}
