//! The parser of grammar v1: tokens to [`super::ast`].
//!
//! Errors are collected: a node that cannot be parsed is reported, skipped up
//! to the end of its item (a `;` or a `{ … }` block), and parsing goes on, so
//! several mistakes give several errors.

use proc_macro2::{Delimiter, Ident, Span, TokenStream, TokenTree};
use syn::ext::IdentExt;
use syn::parse::{ParseBuffer, ParseStream, Parser as _};
use syn::{Token, braced, bracketed, parenthesized, token};

use super::NEST_LIMIT;
use super::ast::*;
use super::error::{DiagnosticKind as Kind, Error};
use super::kw;

/// The parser's state: the mode and the errors found so far.
pub(crate) struct Parser {
    pub(crate) mode: Mode,
    pub(crate) errors: Vec<Error>,
    /// The last spec item was a node (so a spec whose root failed to parse
    /// is not also reported as having no root).
    item_is_node: bool,
}

type Result<T> = std::result::Result<T, Error>;

impl Parser {
    pub(crate) fn new(mode: Mode) -> Parser {
        Parser { mode, errors: Vec::new(), item_is_node: false }
    }

    /// Parses every `spec` of `tokens`.
    pub(crate) fn specs(&mut self, tokens: TokenStream) -> Vec<SpecAst> {
        self.parse_all(tokens, |p, input| {
            let mut specs = Vec::new();
            while !input.is_empty() {
                match p.spec(input) {
                    Ok(s) => specs.push(s),
                    Err(e) => {
                        p.errors.push(e);
                        skip_rest(input);
                    }
                }
            }
            specs
        })
        .unwrap_or_default()
    }

    /// Parses a bare node (the root of a tree, no spec around it).
    pub(crate) fn bare_node(&mut self, tokens: TokenStream) -> Option<NodeAst> {
        self.whole(tokens, "expected the end of the input after the root node", |p, input| p.node(input, 0))
    }

    /// Parses a bare formula.
    pub(crate) fn bare_formula(&mut self, tokens: TokenStream) -> Option<FormulaAst> {
        let expected = "expected an operator (`&&`, `||`, `->`, `until[a, b]`) or the end";
        self.whole(tokens, expected, |p, input| p.formula(input, 0))
    }

    /// Runs `parse` over `tokens` once [`check_nesting`] accepts them,
    /// keeping every error met in `self.errors`; `None` if it refused them.
    fn parse_all<T>(&mut self, tokens: TokenStream, parse: impl FnOnce(&mut Parser, ParseStream) -> T) -> Option<T> {
        if let Err(e) = check_nesting(&tokens) {
            self.errors.push(e);
            return None;
        }
        let mut out = None;
        let res = (|input: ParseStream| {
            out = Some(parse(self, input));
            Ok(())
        })
        .parse2(tokens);
        if let Err(e) = res {
            self.errors.push(e.into());
        }
        out
    }

    /// One `item` that must be all of `tokens`: the item as parsed, also
    /// when more follows it (then with the error `expected` there).
    fn whole<T>(
        &mut self,
        tokens: TokenStream,
        expected: &str,
        item: impl FnOnce(&mut Parser, ParseStream) -> Result<T>,
    ) -> Option<T> {
        self.parse_all(tokens, |p, input| {
            let out = match item(p, input) {
                Ok(x) => {
                    if !input.is_empty() {
                        p.errors.push(input.error(expected).into());
                    }
                    Some(x)
                }
                Err(e) => {
                    p.errors.push(e);
                    None
                }
            };
            skip_rest(input);
            out
        })
        .flatten()
    }

    fn spec(&mut self, input: ParseStream) -> Result<SpecAst> {
        let attrs = input.call(syn::Attribute::parse_outer)?;
        let vis: syn::Visibility = input.parse()?;
        if !input.peek(kw::spec) {
            return Err(input.error("expected `spec`").into());
        }
        input.parse::<kw::spec>()?;
        let name: Ident = input.parse()?;
        let mut state = None;
        if input.peek(Token![for]) {
            let f: Token![for] = input.parse()?;
            let ty: syn::Type = input.parse()?;
            if self.mode == Mode::Text {
                self.errors.push(Error::new(
                    Kind::Misplaced,
                    f.span,
                    "a `.tbt` spec has no state type: write `spec NAME { … }` (props are expressions over signals)",
                ));
            } else {
                state = Some(ty);
            }
        } else if self.mode == Mode::Rust {
            self.errors.push(Error::new(
                Kind::Misplaced,
                name.span(),
                format!("expected `for STATE` after the spec name: `spec {name} for STATE {{ … }}`"),
            ));
        }
        if !input.peek(token::Brace) {
            return Err(input.error("expected `{` and the body of the spec").into());
        }
        let (content, brace) = braces(input)?;
        let mut spec = SpecAst {
            attrs,
            vis,
            name,
            state,
            consts: Vec::new(),
            props: Vec::new(),
            root: None,
            body_span: brace.span.join(),
        };
        while !content.is_empty() {
            let span = content.span();
            self.item_is_node = false;
            if let Err(e) = self.spec_item(&content, &mut spec) {
                self.errors.push(e);
                skip_item(&content);
                if self.item_is_node && spec.root.is_none() {
                    spec.root = Some(NodeAst { label: None, span, kind: NodeKindAst::Error, children: Vec::new() });
                }
            }
        }
        if spec.root.is_none() {
            self.errors.push(Error::new(
                Kind::NoRoot,
                spec.name.span(),
                format!(
                    "spec `{}` has no root node: expected one node (such as `sequence {{ … }}`) after the props",
                    spec.name
                ),
            ));
        }
        Ok(spec)
    }

    fn spec_item(&mut self, input: ParseStream, spec: &mut SpecAst) -> Result<()> {
        let attrs = input.call(syn::Attribute::parse_outer)?;
        if input.peek(kw::prop) && input.peek2(Ident::peek_any) {
            input.parse::<kw::prop>()?;
            let name: Ident = input.parse()?;
            input.parse::<Token![=]>()?;
            let expr: syn::Expr = input.parse()?;
            input.parse::<Token![;]>()?;
            let body = match self.mode {
                Mode::Rust => PropBody::Rust(Box::new(expr)),
                Mode::Text => PropBody::Signal(SignalAst::from_expr(&expr).unwrap_or_else(|e| {
                    // Reported; the prop stays declared, so uses of it are not errors too.
                    self.errors.push(e);
                    SignalAst { expr: super::signal::SignalExpr::Bool(false), names: Vec::new() }
                })),
            };
            spec.props.push(PropDecl { attrs, name, body });
        } else if input.peek(Token![const]) {
            let kw: Token![const] = input.parse()?;
            let name: Ident = input.parse()?;
            if input.peek(Token![:]) {
                input.parse::<Token![:]>()?;
                input.parse::<syn::Type>()?;
            }
            input.parse::<Token![=]>()?;
            let value = self.bound(input)?;
            input.parse::<Token![;]>()?;
            if self.mode == Mode::Rust {
                return Err(Error::new(
                    Kind::Misplaced,
                    kw.span,
                    "`const` declarations are for `.tbt` files: in `tbt!`, bounds name Rust constants declared outside the spec",
                ));
            }
            spec.consts.push(ConstDecl { name, value });
        } else {
            self.item_is_node = true;
            let node = self.node(input, 0)?;
            if spec.root.is_some() {
                return Err(Error::new(
                    Kind::SecondRoot,
                    node.span,
                    "a second root node: a spec has exactly one root (put the nodes in a `sequence` or a `selector`)",
                ));
            }
            spec.root = Some(node);
        }
        Ok(())
    }

    fn block(&mut self, input: ParseStream, depth: usize) -> Vec<NodeAst> {
        let mut out = Vec::new();
        while !input.is_empty() {
            let span = input.span();
            match self.node(input, depth) {
                Ok(n) => out.push(n),
                Err(e) => {
                    self.errors.push(e);
                    skip_item(input);
                    out.push(NodeAst { label: None, span, kind: NodeKindAst::Error, children: Vec::new() });
                }
            }
        }
        out
    }

    fn node(&mut self, input: ParseStream, depth: usize) -> Result<NodeAst> {
        if depth > NEST_LIMIT {
            return Err(Error::with(
                Kind::NestLimit,
                input.error(format!("nodes are nested too deeply (more than {NEST_LIMIT} levels)")),
            ));
        }
        let mut label = None;
        if input.peek(syn::Ident) && input.peek2(Token![:]) && !input.peek2(Token![::]) {
            label = Some(input.parse::<Ident>()?);
            input.parse::<Token![:]>()?;
        }
        let span = input.span();
        let leaf = |kind| NodeAst { label: label.clone(), span, kind, children: Vec::new() };
        let composite = input.peek2(token::Brace);
        let with_args = input.peek2(token::Paren);
        let word = Word::next(input);
        let (kind, children) = if (word.is("sequence") || word.is("selector") || word.is("fallback")) && composite {
            let selector = !word.is("sequence");
            input.call(Ident::parse_any)?;
            let kind = if selector { NodeKindAst::Selector } else { NodeKindAst::Sequence };
            (kind, self.braced_children(input, depth)?)
        } else if word.is("parallel") && with_args {
            input.parse::<kw::parallel>()?;
            let (success, failure) = self.parallel_args(input)?;
            if !input.peek(token::Brace) {
                return Err(input.error("expected `{` and the children of the parallel").into());
            }
            (NodeKindAst::Parallel { success, failure }, self.braced_children(input, depth)?)
        } else if word.is("condition") {
            input.parse::<kw::condition>()?;
            let f = self.formula(input, depth)?;
            self.end_of_leaf(input)?;
            return Ok(leaf(NodeKindAst::Condition(f)));
        } else if word.is("invert") {
            input.parse::<kw::invert>()?;
            (NodeKindAst::Invert, vec![self.node(input, depth + 1)?])
        } else if (word.is("timeout") || word.is("retry") || word.is("repeat")) && with_args {
            let word = input.call(Ident::parse_any)?.to_string();
            let (content, paren) = parens(input)?;
            if content.is_empty() {
                return Err(Error::new(Kind::Syntax, paren.span.join(), format!("expected a number in `{word}( … )`")));
            }
            let b = guard(&content, |c| {
                let b = self.bound(c)?;
                if !c.is_empty() {
                    return Err(c.error(format!("expected `)` after the argument of `{word}`")).into());
                }
                Ok(b)
            })?;
            let kind = match word.as_str() {
                "timeout" => NodeKindAst::Timeout(b),
                "retry" => NodeKindAst::Retry(b),
                _ => NodeKindAst::Repeat(b),
            };
            (kind, vec![self.node(input, depth + 1)?])
        } else {
            if word.is("action") && starts_formula(&input.fork(), true) {
                input.parse::<kw::action>()?;
            } else {
                self.unknown_keyword(input)?;
            }
            let f = self.formula(input, depth)?;
            self.end_of_leaf(input)?;
            return Ok(leaf(NodeKindAst::Action(f)));
        };
        if matches!(kind, NodeKindAst::Sequence | NodeKindAst::Selector | NodeKindAst::Parallel { .. })
            && input.peek(Token![;])
        {
            input.parse::<Token![;]>()?;
        }
        Ok(NodeAst { label, span, kind, children })
    }

    fn braced_children(&mut self, input: ParseStream, depth: usize) -> Result<Vec<NodeAst>> {
        let (content, _) = braces(input)?;
        Ok(self.block(&content, depth + 1))
    }

    /// An identifier that is followed by something no formula continues with
    /// (`{`, `(`, a name, a literal) is a misspelt node keyword.
    fn unknown_keyword(&mut self, input: ParseStream) -> Result<()> {
        if !input.peek(syn::Ident) || input.peek(kw::eventually) || input.peek(kw::always) {
            return Ok(());
        }
        let fork = input.fork();
        let word: Ident = fork.parse()?;
        if (word == "F" || word == "G") && fork.peek(token::Bracket) || fork.peek(kw::until) || fork.peek(kw::U) {
            return Ok(());
        }
        if fork.peek(token::Brace) || fork.peek(token::Paren) || fork.peek(syn::Ident) || fork.peek(syn::Lit) {
            if (word == "F" || word == "G") && starts_formula(&fork, false) {
                return Err(Error::new(
                    Kind::Unbounded,
                    word.span(),
                    format!(
                        "`{word}` is an operator only when an interval follows: write `{word}[a, b] φ` (unbounded operators are not allowed)"
                    ),
                ));
            }
            let la = input.lookahead1();
            for k in NODE_PEEKS {
                k(&la);
            }
            return Err(Error::new(
                Kind::Syntax,
                word.span(),
                format!("unknown node `{word}`: {}, or a formula", la.error()),
            ));
        }
        Ok(())
    }

    fn end_of_leaf(&mut self, input: ParseStream) -> Result<()> {
        if input.peek(Token![;]) {
            input.parse::<Token![;]>()?;
            Ok(())
        } else if input.is_empty() {
            Err(input.error("expected `;` after the formula").into())
        } else {
            Err(input.error("expected `;` or an operator (`&&`, `||`, `->`, `until[a, b]`) after the formula").into())
        }
    }

    fn parallel_args(&mut self, input: ParseStream) -> Result<(Bound, Bound)> {
        let (content, paren) = parens(input)?;
        let (mut success, mut failure) = (None, None);
        guard(&content, |content| self.thresholds(content, &mut success, &mut failure))?;
        match (success, failure) {
            (Some(s), Some(f)) => Ok((s, f)),
            _ => Err(Error::new(
                Kind::Syntax,
                paren.span.join(),
                "expected both thresholds: `parallel(success = M, failure = K)`",
            )),
        }
    }

    fn thresholds(
        &mut self,
        content: ParseStream,
        success: &mut Option<Bound>,
        failure: &mut Option<Bound>,
    ) -> Result<()> {
        while !content.is_empty() {
            let la = content.lookahead1();
            let slot = if la.peek(kw::success) {
                content.parse::<kw::success>()?;
                &mut *success
            } else if la.peek(kw::failure) {
                content.parse::<kw::failure>()?;
                &mut *failure
            } else {
                return Err(la.error().into());
            };
            let eq: Token![=] = content.parse()?;
            let b = self.bound(content)?;
            if slot.is_some() {
                return Err(Error::new(Kind::Duplicate, eq.span, "this threshold is given twice"));
            }
            *slot = Some(b);
            if !content.is_empty() {
                content.parse::<Token![,]>()?;
            }
        }
        Ok(())
    }

    /// A number or a constant; a non-numeric bound is reported and skipped.
    pub(crate) fn bound(&mut self, input: ParseStream) -> Result<Bound> {
        let span = input.span();
        let negative = if input.peek(Token![-]) {
            input.parse::<Token![-]>()?;
            true
        } else {
            false
        };
        let sign = if negative { -1.0 } else { 1.0 };
        // A literal is read once (`peek(syn::LitInt)` would read it too); a
        // literal that is not a number is reported below.
        if let Some((literal, _)) = input.cursor().literal() {
            let number = match syn::Lit::new(literal) {
                syn::Lit::Int(l) => Some((parse_digits(l.base10_digits(), l.span())?, true, l.span())),
                syn::Lit::Float(l) => Some((parse_digits(l.base10_digits(), l.span())?, false, l.span())),
                _ => None,
            };
            if let Some((value, integer, end)) = number {
                input.step(|cursor| Ok(((), cursor.literal().expect("a literal").1)))?;
                return Ok(Bound { span, end, value: BoundValue::Number { value: sign * value, integer } });
            }
        }
        if !negative && (input.peek(syn::Ident) || input.peek(Token![::])) {
            let path = input.call(syn::Path::parse_mod_style)?;
            let end = path.segments.last().map_or(span, |s| s.ident.span());
            return Ok(Bound { span, end, value: BoundValue::Const(path) });
        }
        if input.is_empty() {
            return Err(input.error("expected a number or a constant").into());
        }
        let tt: TokenTree = input.parse()?;
        let what = if negative { "a negated constant".to_string() } else { format!("`{tt}`") };
        self.errors.push(Error::new(
            Kind::Number,
            tt.span(),
            format!("non-numeric bound: expected a number or a constant, found {what}"),
        ));
        Ok(Bound { span: tt.span(), end: tt.span(), value: BoundValue::Invalid })
    }

    fn interval(&mut self, input: ParseStream) -> Result<IntervalAst> {
        let (content, br) = brackets(input)?;
        let span = br.span.join();
        if content.is_empty() {
            return Err(Error::new(Kind::Syntax, span, "expected an interval `[a, b]` with 0 <= a < b < inf"));
        }
        let (lo, hi) = guard(&content, |content| {
            let lo = self.bound(content)?;
            if !content.peek(Token![,]) {
                return Err(content.error("expected `,` between the bounds of the interval `[a, b]`").into());
            }
            content.parse::<Token![,]>()?;
            if content.is_empty() {
                return Err(content.error("expected the upper bound of the interval `[a, b]`").into());
            }
            let hi = self.bound(content)?;
            if !content.is_empty() {
                return Err(content.error("expected `]` after the upper bound of the interval `[a, b]`").into());
            }
            Ok((lo, hi))
        })?;
        Ok(IntervalAst { span, lo, hi })
    }

    // Formulas, by precedence: `->` (right), `||`, `&&`, `until` (right), prefix.

    pub(crate) fn formula(&mut self, input: ParseStream, depth: usize) -> Result<FormulaAst> {
        if depth > NEST_LIMIT {
            return Err(Error::with(
                Kind::NestLimit,
                input.error(format!("formula is nested too deeply (more than {NEST_LIMIT} levels)")),
            ));
        }
        let l = self.or(input, depth)?;
        if input.peek(Token![->]) {
            let arrow: Token![->] = input.parse()?;
            let r = self.formula(input, depth + 1)?;
            return Ok(FormulaAst::Implies(
                arrow.spans[0].join(arrow.spans[1]).unwrap_or(arrow.spans[0]),
                Box::new(l),
                Box::new(r),
            ));
        }
        Ok(l)
    }

    fn or(&mut self, input: ParseStream, depth: usize) -> Result<FormulaAst> {
        let mut xs = vec![self.and(input, depth)?];
        while input.peek(Token![||]) {
            input.parse::<Token![||]>()?;
            xs.push(self.and(input, depth)?);
        }
        Ok(if xs.len() == 1 { xs.pop().expect("one") } else { FormulaAst::Or(xs) })
    }

    fn and(&mut self, input: ParseStream, depth: usize) -> Result<FormulaAst> {
        let mut xs = vec![self.until(input, depth)?];
        while input.peek(Token![&&]) {
            input.parse::<Token![&&]>()?;
            xs.push(self.until(input, depth)?);
        }
        Ok(if xs.len() == 1 { xs.pop().expect("one") } else { FormulaAst::And(xs) })
    }

    fn until(&mut self, input: ParseStream, depth: usize) -> Result<FormulaAst> {
        if depth > NEST_LIMIT {
            return Err(Error::with(
                Kind::NestLimit,
                input.error(format!("formula is nested too deeply (more than {NEST_LIMIT} levels)")),
            ));
        }
        let l = self.unary(input, depth)?;
        let word = Word::next(input);
        if (word.is("until") || word.is("U")) && input.peek2(token::Bracket) {
            let op = input.call(Ident::parse_any)?;
            let iv = self.interval(input)?;
            let r = self.until(input, depth + 1)?;
            return Ok(FormulaAst::Until(op.span(), iv, Box::new(l), Box::new(r)));
        }
        if word.is("until") {
            return Err(Error::with(
                Kind::Unbounded,
                input.error(
                    "unbounded `until`: write `φ until[a, b] ψ` with 0 <= a < b < inf (unbounded operators are not allowed)",
                ),
            ));
        }
        Ok(l)
    }

    fn unary(&mut self, input: ParseStream, depth: usize) -> Result<FormulaAst> {
        if depth > NEST_LIMIT {
            return Err(Error::with(
                Kind::NestLimit,
                input.error(format!("formula is nested too deeply (more than {NEST_LIMIT} levels)")),
            ));
        }
        if input.peek(Token![!]) {
            let bang: Token![!] = input.parse()?;
            return Ok(FormulaAst::Not(bang.span, Box::new(self.unary(input, depth + 1)?)));
        }
        let word = Word::next(input);
        let ev = word.is("eventually") || word.is("F");
        let al = word.is("always") || word.is("G");
        if (ev || al) && input.peek2(token::Bracket) {
            let op = input.call(Ident::parse_any)?;
            let iv = self.interval(input)?;
            let f = Box::new(self.unary(input, depth + 1)?);
            return Ok(if ev {
                FormulaAst::Eventually(op.span(), iv, f)
            } else {
                FormulaAst::Always(op.span(), iv, f)
            });
        }
        if word.is("eventually") || word.is("always") {
            let op = input.call(Ident::parse_any)?;
            return Err(Error::new(
                Kind::Unbounded,
                op.span(),
                format!(
                    "unbounded `{op}`: write `{op}[a, b] φ` with 0 <= a < b < inf (unbounded operators are not allowed)"
                ),
            ));
        }
        self.primary(input, depth)
    }

    fn primary(&mut self, input: ParseStream, depth: usize) -> Result<FormulaAst> {
        if input.peek(syn::LitBool) {
            let b: syn::LitBool = input.parse()?;
            return Ok(if b.value { FormulaAst::True(b.span) } else { FormulaAst::False(b.span) });
        }
        if input.peek(token::Paren) {
            let (content, paren) = parens(input)?;
            if content.is_empty() {
                return Err(Error::new(Kind::Syntax, paren.span.join(), "expected a formula inside the parentheses"));
            }
            return guard(&content, |content| {
                let f = self.formula(content, depth + 1)?;
                if !content.is_empty() {
                    return Err(content.error("expected an operator (`&&`, `||`, `->`, `until[a, b]`) or `)`").into());
                }
                Ok(f)
            });
        }
        if input.peek(syn::Ident) {
            return Ok(FormulaAst::Prop(input.parse()?));
        }
        Err(input
            .error("expected a formula: `true`, `false`, a prop, `!φ`, `(φ)`, `eventually[a, b] φ`, `always[a, b] φ`")
            .into())
    }
}

type PeekFn = fn(&syn::parse::Lookahead1<'_>);

const NODE_PEEKS: [PeekFn; 9] = [
    |l| {
        l.peek(kw::sequence);
    },
    |l| {
        l.peek(kw::selector);
    },
    |l| {
        l.peek(kw::fallback);
    },
    |l| {
        l.peek(kw::parallel);
    },
    |l| {
        l.peek(kw::condition);
    },
    |l| {
        l.peek(kw::invert);
    },
    |l| {
        l.peek(kw::timeout);
    },
    |l| {
        l.peek(kw::retry);
    },
    |l| {
        l.peek(kw::repeat);
    },
];

/// The identifier that a stream starts with, if it starts with one: a copy,
/// for the tests of the keywords it may be. (`input.peek(kw::…)` would
/// copy it once per keyword tested, and a node or a formula tests up to a
/// dozen.)
struct Word(Option<Ident>);

impl Word {
    fn next(input: ParseStream) -> Word {
        Word(input.cursor().ident().map(|(word, _)| word))
    }

    /// Whether the word is `keyword`: what `peek(kw::keyword)` tests.
    fn is(&self, keyword: &str) -> bool {
        self.0.as_ref().is_some_and(|w| w == keyword)
    }
}

/// `true` if the next tokens begin a formula. With `after_word`, the word in
/// front was consumed by the caller's fork already (it peeks past it).
fn starts_formula(input: ParseStream, skip_word: bool) -> bool {
    if skip_word && input.call(Ident::parse_any).is_err() {
        return false;
    }
    input.peek(Token![!]) || input.peek(token::Paren) || input.peek(syn::LitBool) || input.peek(syn::Ident)
}

fn parse_digits(digits: &str, span: Span) -> Result<f64> {
    digits.parse::<f64>().map_err(|e| Error::new(Kind::Number, span, format!("invalid number: {e}")))
}

/// Skips to the end of the current item: past the next `;` or `{ … }` block.
fn skip_item(input: ParseStream) {
    let _ = input.step(|cursor| {
        let mut c = *cursor;
        while let Some((tt, rest)) = c.token_tree() {
            c = rest;
            match tt {
                TokenTree::Punct(p) if p.as_char() == ';' => break,
                TokenTree::Group(g) if g.delimiter() == Delimiter::Brace => {
                    if let Some((TokenTree::Punct(p), rest)) = c.token_tree()
                        && p.as_char() == ';'
                    {
                        c = rest;
                    }
                    break;
                }
                _ => {}
            }
        }
        Ok(((), c))
    });
}

/// Runs `f` on the content of a group; on error, skips the rest of the
/// group, so that only the error of `f` is reported.
fn guard<T>(content: ParseStream, f: impl FnOnce(ParseStream) -> Result<T>) -> Result<T> {
    let r = f(content);
    if r.is_err() {
        skip_rest(content);
    }
    r
}

fn skip_rest(input: ParseStream) {
    let _ = input.step(|cursor| {
        let mut c = *cursor;
        while let Some((_, rest)) = c.token_tree() {
            c = rest;
        }
        Ok(((), c))
    });
}

/// Refuses token trees nested deeper than the limit, and long runs of prefix
/// operators, before any recursive parser sees them.
fn check_nesting(tokens: &TokenStream) -> Result<()> {
    let mut stack = vec![(tokens.clone().into_iter(), 0usize)];
    let mut run = 0usize;
    while let Some((iter, depth)) = stack.last_mut() {
        let depth = *depth;
        let Some(tt) = iter.next() else {
            stack.pop();
            continue;
        };
        match tt {
            TokenTree::Group(g) => {
                run = 0;
                if depth + 1 > 2 * NEST_LIMIT {
                    return Err(Error::new(
                        Kind::NestLimit,
                        g.span_open(),
                        format!("nested too deeply (more than {} levels of brackets)", 2 * NEST_LIMIT),
                    ));
                }
                stack.push((g.stream().into_iter(), depth + 1));
            }
            TokenTree::Punct(p) if matches!(p.as_char(), '!' | '-' | '*' | '&') => {
                run += 1;
                if run > NEST_LIMIT {
                    return Err(Error::new(
                        Kind::NestLimit,
                        p.span(),
                        format!("more than {NEST_LIMIT} operators in a row"),
                    ));
                }
            }
            _ => run = 0,
        }
    }
    Ok(())
}

// `braced!` and its kin return `syn` errors from the enclosing function:
// these wrappers let the parser's functions return its own errors.

fn braces<'a>(input: ParseStream<'a>) -> syn::Result<(ParseBuffer<'a>, token::Brace)> {
    let content;
    let token = braced!(content in input);
    Ok((content, token))
}

fn parens<'a>(input: ParseStream<'a>) -> syn::Result<(ParseBuffer<'a>, token::Paren)> {
    let content;
    let token = parenthesized!(content in input);
    Ok((content, token))
}

fn brackets<'a>(input: ParseStream<'a>) -> syn::Result<(ParseBuffer<'a>, token::Bracket)> {
    let content;
    let token = bracketed!(content in input);
    Ok((content, token))
}
