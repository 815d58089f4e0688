//! Turns a validated spec into Rust: plain items that call the builder API of
//! `tbt` (re-exported from tbt-core). Nothing here checks the spec again,
//! except the bounds that only the compiler knows (Rust constants), which get
//! const assertions with the texts of tbt-core's own rules.

use proc_macro2::{Ident, Literal, TokenStream};
use quote::{format_ident, quote, quote_spanned};
use syn::spanned::Spanned;
use tbt_core::__private::{
    Bound, BoundValue, FormulaAst, IntervalAst, NodeAst, NodeKindAst, PropBody, RustComparison, SpecAst, parse_rust,
    rust_comparison, typed_network, variant_name,
};
use tbt_core::props::Comparison;

/// The whole expansion of `tbt! { … }`.
pub(crate) fn expand(tokens: TokenStream) -> TokenStream {
    let parsed = parse_rust(tokens);
    if !parsed.errors.is_empty() {
        let errors = parsed.errors.iter().map(syn::Error::to_compile_error);
        let stand_ins = parsed.specs.iter().map(crate::fallback::stand_in);
        return quote! { #(#errors)* #(#stand_ins)* };
    }
    parsed.specs.iter().map(spec).collect()
}

/// Whether `attr` is `#[automaton]`, the request for the typed form.
fn is_automaton(attr: &syn::Attribute) -> bool {
    attr.path().is_ident("automaton")
}

/// The typed network of `spec` when it has one; an error at the offending
/// tokens when it has none and `#[automaton]` asks for it; else nothing.
fn typed_items(spec: &SpecAst) -> TokenStream {
    let asked = spec.attrs.iter().find(|a| is_automaton(a));
    if let Some(a) = asked
        && !matches!(a.meta, syn::Meta::Path(_))
    {
        return syn::Error::new_spanned(a, "`#[automaton]` takes no arguments").to_compile_error();
    }
    match typed_network(spec) {
        Ok(net) => crate::typed::typed(spec, &net),
        Err(e) if asked.is_some() => e.to_compile_error(),
        Err(_) => quote!(),
    }
}

/// The state type (`()` if missing, which is an error reported already).
pub(crate) fn state_type(spec: &SpecAst) -> TokenStream {
    match &spec.state {
        Some(t) => quote!(#t),
        None => quote!(()),
    }
}

/// The node enum of a spec: one variant per label, in pre-order.
pub(crate) fn node_enum(spec: &SpecAst) -> (Ident, TokenStream) {
    let name = &spec.name;
    let vis = &spec.vis;
    let enum_name = format_ident!("{}Node", name);
    let mut variants: Vec<(Ident, String, u32)> = Vec::new();
    if let Some(root) = &spec.root {
        for (i, n) in root.preorder().into_iter().enumerate() {
            let Some(l) = &n.label else { continue };
            let v = variant_name(&l.to_string());
            if variants.iter().all(|(w, ..)| *w != v) {
                variants.push((Ident::new(&v, l.span()), l.to_string(), i as u32));
            }
        }
    }
    let decls = variants.iter().map(|(v, l, i)| {
        let doc = format!("The node labelled `{l}` (node {i} in pre-order).");
        quote!(#[doc = #doc] #v,)
    });
    let ids = variants.iter().map(|(v, _, i)| {
        let i = Literal::u32_unsuffixed(*i);
        quote!(#enum_name::#v => ::tbt::NodeId(#i),)
    });
    let labels = variants.iter().map(|(v, l, _)| quote!(#enum_name::#v => #l,));
    let all = variants.iter().map(|(v, ..)| quote!(#enum_name::#v));
    let n = Literal::usize_unsuffixed(variants.len());
    let doc = format!("The labelled nodes of [`{name}`], in pre-order.");
    let tokens = quote! {
        #[doc = #doc]
        // A spec need not ask for the status of every labelled node.
        #[allow(dead_code)]
        #[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
        #vis enum #enum_name {
            #(#decls)*
        }

        impl #enum_name {
            /// Every labelled node, in pre-order.
            pub const ALL: [#enum_name; #n] = [#(#all),*];

            /// The node's id in the tree.
            pub const fn id(self) -> ::tbt::NodeId {
                match self {
                    #(#ids)*
                }
            }

            /// The node's label.
            pub const fn label(self) -> &'static str {
                match self {
                    #(#labels)*
                }
            }
        }

        impl ::core::convert::From<#enum_name> for ::tbt::NodeId {
            fn from(node: #enum_name) -> ::tbt::NodeId {
                node.id()
            }
        }
    };
    (enum_name, tokens)
}

fn spec(spec: &SpecAst) -> TokenStream {
    let SpecAst { vis, name, .. } = spec;
    let attrs: Vec<&syn::Attribute> = spec.attrs.iter().filter(|a| !is_automaton(a)).collect();
    let typed = typed_items(spec);
    let state = state_type(spec);
    let (enum_name, node_enum) = node_enum(spec);
    let name_str = name.to_string();
    let mut asserts = Vec::new();
    let root = match &spec.root {
        Some(r) => node(r, &mut asserts),
        None => quote!(::core::unreachable!()),
    };
    let has_docs = attrs.iter().any(|a| a.path().is_ident("doc"));
    let struct_doc = (!has_docs).then(|| {
        let d = format!("The spec `{name}` over [`{}`].", quote!(#state).to_string().replace(' ', ""));
        quote!(#[doc = #d])
    });
    let prop_fns = spec.props.iter().map(|p| {
        let PropBody::Rust(closure) = &p.body else { return quote!() };
        let pname = &p.name;
        let docs = &p.attrs;
        let doc = (!p.attrs.iter().any(|a| a.path().is_ident("doc"))).then(|| {
            let d = format!("The proposition `{pname}`.");
            quote!(#[doc = #d])
        });
        let call = quote_spanned! {closure.span()=>
            ::tbt::__private::prop_fn::<#state, _>(#closure)(state)
        };
        quote! {
            #doc
            #(#docs)*
            pub fn #pname(state: &#state) -> bool {
                #call
            }
        }
    });
    let with = spec.props.iter().map(|p| {
        let pname = &p.name;
        let s = pname.to_string();
        let comparison = match &p.body {
            PropBody::Rust(closure) => rust_comparison(closure),
            PropBody::Signal(_) => None,
        };
        match comparison {
            Some(c) => {
                let robustness = robustness_closure(&state, &c);
                quote!(.with_robustness(#s, #name::#pname, #robustness))
            }
            None => quote!(.with(#s, #name::#pname)),
        }
    });
    let monitor_doc = format!("A fresh online monitor of [`{name}`].");
    quote! {
        #struct_doc
        #(#attrs)*
        #[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
        #vis struct #name;

        #node_enum

        impl #name {
            #(#prop_fns)*
        }

        // The tree, its monitor and `Spec` need `std`; the typed network
        // below needs only `core`.
        ::tbt::__private::with_std! {
        impl #name {
            #[doc = #monitor_doc]
            pub fn monitor() -> ::tbt::Monitor<#state> {
                <#name as ::tbt::Spec>::monitor()
            }

            /// The tree (built once, shared).
            pub fn tree() -> ::tbt::__private::std::sync::Arc<::tbt::Tree> {
                <#name as ::tbt::Spec>::tree()
            }

            /// The network of timed automata of the tree.
            pub fn automaton() -> ::core::result::Result<::tbt::automata::Nta, ::tbt::automata::AutomataError> {
                <#name as ::tbt::Spec>::automaton()
            }

            /// The function of every proposition.
            pub fn props() -> ::tbt::Props<#state> {
                <#name as ::tbt::Spec>::props()
            }
        }

        impl ::tbt::Spec for #name {
            type State = #state;
            type Node = #enum_name;
            const NAME: &'static str = #name_str;

            fn tree() -> ::tbt::__private::std::sync::Arc<::tbt::Tree> {
                fn build() -> ::core::result::Result<::tbt::Tree, ::tbt::SpecError> {
                    use ::tbt::{Formula, Node};
                    ::core::result::Result::Ok(::tbt::Tree::new(#root)?)
                }
                static TREE: ::tbt::__private::std::sync::LazyLock<::tbt::__private::std::sync::Arc<::tbt::Tree>> =
                    ::tbt::__private::std::sync::LazyLock::new(|| match build() {
                        ::core::result::Result::Ok(tree) => ::tbt::__private::std::sync::Arc::new(tree),
                        ::core::result::Result::Err(e) => {
                            ::core::panic!("spec `{}` (checked by `tbt!` at compile time): {}", #name_str, e)
                        }
                    });
                ::tbt::__private::std::sync::Arc::clone(&TREE)
            }

            fn props() -> ::tbt::Props<#state> {
                ::tbt::Props::new()
                    #(#with)*
            }
        }
        }

        #(#asserts)*

        #typed
    }
}

/// The robustness function of a comparison prop: its two sides, as written,
/// handed to `tbt::__private` (which takes the difference of numbers, and
/// gives `±∞` for other types).
fn robustness_closure(state: &TokenStream, c: &RustComparison<'_>) -> TokenStream {
    let RustComparison { input, lhs, rhs, .. } = c;
    let op = match c.op {
        Comparison::Lt => quote!(Lt),
        Comparison::Le => quote!(Le),
        Comparison::Ge => quote!(Ge),
        Comparison::Gt => quote!(Gt),
    };
    quote! {
        ::tbt::__private::robustness_fn::<#state, _>(|#input| {
            #[allow(unused_imports)]
            use ::tbt::__private::{NumericSides as _, OtherSides as _};
            (&::tbt::__private::sides(&(#lhs), &(#rhs))).robustness(::tbt::Comparison::#op)
        })
    }
}

fn f64_lit(v: f64) -> Literal {
    Literal::f64_unsuffixed(v)
}

/// A bound as an `f64` expression.
fn bound_f64(b: &Bound) -> TokenStream {
    match &b.value {
        BoundValue::Number { value, .. } => {
            let l = f64_lit(*value);
            quote!(#l)
        }
        BoundValue::Const(path) => quote_spanned!(b.span=> #path as f64),
        BoundValue::Invalid => quote!(::core::unreachable!()),
    }
}

/// A count as an expression of an integer type (`u64` or `usize`).
fn bound_int(b: &Bound, ty: TokenStream) -> TokenStream {
    match &b.value {
        BoundValue::Number { value, .. } => {
            let l = Literal::u64_unsuffixed(*value as u64);
            quote!(#l)
        }
        BoundValue::Const(path) => quote_spanned!(b.span=> #path as #ty),
        BoundValue::Invalid => quote!(::core::unreachable!()),
    }
}

fn is_const(b: &Bound) -> bool {
    matches!(b.value, BoundValue::Const(_))
}

fn node(n: &NodeAst, asserts: &mut Vec<TokenStream>) -> TokenStream {
    let kids: Vec<TokenStream> = n.children.iter().map(|c| node(c, asserts)).collect();
    let built = match &n.kind {
        NodeKindAst::Action(f) => {
            let f = formula(f, asserts);
            quote!(Node::action(#f))
        }
        NodeKindAst::Condition(f) => {
            let f = formula(f, asserts);
            quote!(Node::condition(#f))
        }
        NodeKindAst::Sequence => quote!(Node::sequence([#(#kids),*])),
        NodeKindAst::Selector => quote!(Node::selector([#(#kids),*])),
        NodeKindAst::Parallel { success, failure } => {
            let m = bound_int(success, quote!(usize));
            let k = bound_int(failure, quote!(usize));
            if is_const(success) || is_const(failure) {
                let count = Literal::usize_unsuffixed(kids.len());
                let span = if is_const(success) { success.span } else { failure.span };
                asserts.push(quote_spanned! {span=>
                    const _: () = ::tbt::__private::check::parallel(#m, #k, #count);
                });
            }
            quote!(Node::parallel(#m, #k, [#(#kids),*]))
        }
        NodeKindAst::Invert => quote!(Node::invert(#(#kids)*)),
        NodeKindAst::Timeout(b) => {
            let v = bound_f64(b);
            if is_const(b) {
                asserts.push(quote_spanned! {b.span=>
                    const _: () = ::tbt::__private::check::timeout(#v);
                });
            }
            quote!(Node::timeout(#v, #(#kids)*))
        }
        NodeKindAst::Retry(b) | NodeKindAst::Repeat(b) => {
            let word = if matches!(n.kind, NodeKindAst::Retry(_)) { "retry" } else { "repeat" };
            let ctor = Ident::new(word, b.span);
            let v = bound_int(b, quote!(u64));
            if is_const(b) {
                asserts.push(quote_spanned! {b.span=>
                    const _: () = ::tbt::__private::check::#ctor(#v);
                });
            }
            quote!(Node::#ctor(#v, #(#kids)*))
        }
        NodeKindAst::Error => quote!(::core::unreachable!()),
    };
    match &n.label {
        Some(l) => {
            let l = l.to_string();
            quote!(#built.label(#l))
        }
        None => built,
    }
}

fn interval(iv: &IntervalAst, asserts: &mut Vec<TokenStream>) -> (TokenStream, TokenStream) {
    let (a, b) = (bound_f64(&iv.lo), bound_f64(&iv.hi));
    if is_const(&iv.lo) || is_const(&iv.hi) {
        asserts.push(quote_spanned! {iv.span=>
            const _: () = ::tbt::__private::check::interval(#a, #b);
        });
    }
    (a, b)
}

fn formula(f: &FormulaAst, asserts: &mut Vec<TokenStream>) -> TokenStream {
    match f {
        FormulaAst::True(_) => quote!(Formula::True),
        FormulaAst::False(_) => quote!(Formula::False),
        FormulaAst::Prop(p) => {
            let s = p.to_string();
            quote!(Formula::prop(#s))
        }
        FormulaAst::Not(_, x) => {
            let x = formula(x, asserts);
            quote!(#x.not())
        }
        FormulaAst::And(xs) => {
            let xs = xs.iter().map(|x| formula(x, asserts));
            quote!(Formula::And(::tbt::__private::std::vec![#(#xs),*]))
        }
        FormulaAst::Or(xs) => {
            let xs = xs.iter().map(|x| formula(x, asserts));
            quote!(Formula::Or(::tbt::__private::std::vec![#(#xs),*]))
        }
        FormulaAst::Implies(_, l, r) => {
            let (l, r) = (formula(l, asserts), formula(r, asserts));
            quote!(#l.implies(#r))
        }
        FormulaAst::Eventually(_, iv, x) => {
            let (a, b) = interval(iv, asserts);
            let x = formula(x, asserts);
            quote!(Formula::eventually(#a, #b, #x)?)
        }
        FormulaAst::Always(_, iv, x) => {
            let (a, b) = interval(iv, asserts);
            let x = formula(x, asserts);
            quote!(Formula::always(#a, #b, #x)?)
        }
        FormulaAst::Until(_, iv, l, r) => {
            let (a, b) = interval(iv, asserts);
            let (l, r) = (formula(l, asserts), formula(r, asserts));
            quote!(Formula::until(#l, #a, #b, #r)?)
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The expansion of the paper's mission spec (Fig. 2), formatted as
    /// `cargo expand` would show it.
    #[test]
    fn mission_expansion() {
        let input: TokenStream = quote! {
            /// Reach A; if the battery is low, recharge; then reach B (paper Fig. 2).
            pub spec Mission for Robot {
                prop at_a       = |r| r.cell == (1, 8);
                prop at_b       = |r| r.cell == (8, 8);
                prop at_charger = |r| r.cell == (5, 1);
                prop charged    = |r| r.battery > 80.0;

                mission: sequence {
                    reach_a: eventually[0, T] at_a;
                    recharge_if_low: selector {
                        enough: condition charged;
                        go_charge: eventually[0, T] at_charger;
                    }
                    reach_b: eventually[0, T] at_b;
                }
            }
        };
        let out = expand(input);
        let file: syn::File = syn::parse2(out).expect("the expansion is valid Rust");
        insta::assert_snapshot!(prettyplease::unparse(&file));
    }

    /// The typed network of a small spec, formatted as `cargo expand` would
    /// show it: location enums, one struct, small methods.
    #[test]
    fn typed_expansion() {
        let input: TokenStream = quote! {
            pub spec Reach for Robot {
                prop at_a = |r| r.at_a;
                prop at_b = |r| r.at_b;

                reach: sequence {
                    reach_a: eventually[0, 30] at_a;
                    reach_b: eventually[0, 30] at_b;
                }
            }
        };
        let out = expand(input);
        let file: syn::File = syn::parse2(out).expect("the expansion is valid Rust");
        let text = prettyplease::unparse(&file);
        assert!(text.contains("pub struct ReachAutomaton"), "{text}");
        insta::assert_snapshot!(text);
    }

    #[test]
    fn a_spec_with_rust_constants_keeps_only_the_monitor() {
        let input: TokenStream = quote! {
            spec S for St { prop p = |s| s.ok; eventually[0, T] p; }
        };
        assert!(!expand(input).to_string().contains("SAutomaton"));
        let asked: TokenStream = quote! {
            #[automaton] spec S for St { prop p = |s| s.ok; eventually[0, T] p; }
        };
        let out = expand(asked).to_string();
        assert!(out.contains("compile_error") && out.contains("Rust constant"), "{out}");
    }

    #[test]
    fn errors_become_compile_errors_and_a_stand_in() {
        let input: TokenStream = quote! {
            spec S for St { prop p = |s| s.ok; eventually[3, 1] p; }
        };
        let out = expand(input).to_string();
        assert!(out.contains("compile_error"), "{out}");
        assert!(out.contains("interval is reversed"), "{out}");
        assert!(out.contains("struct S"), "{out}");
    }
}
