//! What a spec with errors expands to: its `compile_error!`s, and a stand-in
//! of the items it would have defined, so that code using the spec reports no
//! errors of its own.

use proc_macro2::TokenStream;
use quote::quote;
use tbt_core::__private::SpecAst;

use crate::expand::{node_enum, state_type};

/// The stand-in items of `spec`.
pub(crate) fn stand_in(spec: &SpecAst) -> TokenStream {
    let SpecAst { vis, name, .. } = spec;
    let attrs = spec.attrs.iter().filter(|a| !a.path().is_ident("automaton"));
    let state = state_type(spec);
    let (enum_name, node_enum) = node_enum(spec);
    let mut names: Vec<&proc_macro2::Ident> = Vec::new();
    for p in &spec.props {
        if !names.contains(&&p.name) {
            names.push(&p.name);
        }
    }
    let props = names.into_iter().map(|n| {
        quote! {
            #[allow(missing_docs, unused_variables)]
            pub fn #n(state: &#state) -> bool { ::core::unreachable!() }
        }
    });
    quote! {
        #(#attrs)*
        #[allow(dead_code)]
        #vis struct #name;

        #node_enum

        #[allow(dead_code, missing_docs)]
        impl #name {
            #(#props)*
        }

        ::tbt::__private::with_std! {
        #[allow(dead_code, missing_docs)]
        impl #name {
            pub fn monitor() -> ::tbt::Monitor<#state> { ::core::unreachable!() }
            pub fn tree() -> ::tbt::__private::std::sync::Arc<::tbt::Tree> { ::core::unreachable!() }
            pub fn props() -> ::tbt::Props<#state> { ::core::unreachable!() }
            pub fn automaton() -> ::core::result::Result<::tbt::automata::Nta, ::tbt::automata::AutomataError> {
                ::core::unreachable!()
            }
        }

        impl ::tbt::Spec for #name {
            type State = #state;
            type Node = #enum_name;
            const NAME: &'static str = ::core::stringify!(#name);
            fn tree() -> ::tbt::__private::std::sync::Arc<::tbt::Tree> { ::core::unreachable!() }
            fn props() -> ::tbt::Props<#state> { ::core::unreachable!() }
        }
        }
    }
}
