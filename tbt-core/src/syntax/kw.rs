//! The keywords of the grammar.

syn::custom_keyword!(spec);
syn::custom_keyword!(prop);
syn::custom_keyword!(sequence);
syn::custom_keyword!(selector);
syn::custom_keyword!(fallback);
syn::custom_keyword!(parallel);
syn::custom_keyword!(condition);
syn::custom_keyword!(action);
syn::custom_keyword!(invert);
syn::custom_keyword!(timeout);
syn::custom_keyword!(retry);
syn::custom_keyword!(repeat);
syn::custom_keyword!(success);
syn::custom_keyword!(failure);
syn::custom_keyword!(eventually);
syn::custom_keyword!(always);
syn::custom_keyword!(until);
syn::custom_keyword!(F);
syn::custom_keyword!(G);
syn::custom_keyword!(U);
