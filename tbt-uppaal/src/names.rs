//! The identifiers a printer writes for the declarations and locations of a
//! network: the one sanitizer of the crate.
//!
//! tbt-core promises only that the network's names are identifiers (letters,
//! digits and `_`), unique in their scope. Which words are reserved is the
//! business of each target language (UPPAAL's list is in [`crate::uppaal`],
//! TChecker's in [`crate::tchecker`]), and a target may read a location name
//! in the scope of the global declarations (UPPAAL: a location named like a
//! global variable shadows it in its template). So each printer resolves the
//! names once, deterministically: a name that is not an identifier has its
//! other characters replaced by `_` ([`identifier`]), and a name that is
//! reserved or already taken gets the first free suffix `_2`, `_3`, …. Names
//! that need no change are kept, so the output uses the network's names in
//! every usual case. Resolving takes time linear in the number of names.

use std::borrow::Cow;

use rustc_hash::{FxHashMap, FxHashSet};
use tbt_core::automata::Nta;

use crate::doc::Name;

/// The resolved names of one network for one target language: borrowed from
/// the network where they need no change (the usual case), so resolving
/// allocates only for the names it changes.
#[derive(Clone, Debug)]
pub(crate) struct Names<'a> {
    /// Per clock.
    pub clocks: Vec<Name<'a>>,
    /// Per variable.
    pub vars: Vec<Name<'a>>,
    /// Per channel.
    pub channels: Vec<Name<'a>>,
    /// Per template.
    pub templates: Vec<Name<'a>>,
    /// Per process of the system line.
    pub processes: Vec<Name<'a>>,
    /// Per template, per location.
    pub locations: Vec<Vec<Name<'a>>>,
    /// Every global name (and every reserved word), for names a printer adds.
    taken: Scope<'a>,
}

/// Names in use, and the next suffix to try per base name (so that finding
/// the first free suffix takes constant time on average). Every scope holds
/// the target's reserved words from the start, so that one lookup tells
/// whether a name is free. Hashed with `rustc-hash`'s Fx hash: the names are
/// the program's own, not an adversary's, and hashing them is most of the
/// work of resolving.
///
/// Before the hash set, a lookup asks a small filter ([`Shapes`]): most
/// names a scope is asked about (a template's location names, checked
/// against every global name) share no first letter and length with any
/// name in it, and are then known to be free without reading the set.
#[derive(Clone, Debug, Default)]
struct Scope<'a> {
    used: FxHashSet<Cow<'a, str>>,
    shapes: Shapes,
    next_suffix: FxHashMap<String, u64>,
}

impl<'a> Scope<'a> {
    /// A scope that holds only `reserved`, with room for `n` more names.
    fn reserved(reserved: &'static [&'static str], n: usize) -> Self {
        let mut scope = Scope {
            used: FxHashSet::with_capacity_and_hasher(reserved.len() + n, Default::default()),
            ..Scope::default()
        };
        for &word in reserved {
            scope.insert(Cow::Borrowed(word));
        }
        scope
    }

    fn contains(&self, name: &str) -> bool {
        self.shapes.may_hold(name) && self.used.contains(name)
    }

    /// Adds `name`; `false` if the scope holds it already.
    fn insert(&mut self, name: Cow<'a, str>) -> bool {
        self.shapes.add(&name);
        self.used.insert(name)
    }
}

/// The shapes of a set of names, a first byte and a length modulo 64 each,
/// as one bit per shape: a name whose shape is not there is not in the set.
#[derive(Clone, Debug)]
struct Shapes(Box<[u64; 256]>);

impl Default for Shapes {
    fn default() -> Self {
        Shapes(Box::new([0; 256]))
    }
}

impl Shapes {
    fn add(&mut self, name: &str) {
        let (word, bit) = Shapes::shape(name);
        self.0[word] |= bit;
    }

    fn may_hold(&self, name: &str) -> bool {
        let (word, bit) = Shapes::shape(name);
        self.0[word] & bit != 0
    }

    fn shape(name: &str) -> (usize, u64) {
        let first = name.as_bytes().first().copied().unwrap_or(0);
        (usize::from(first), 1 << (name.len() % 64))
    }
}

/// How a target language scopes and spells names.
pub(crate) struct Rules {
    /// The reserved words.
    pub reserved: &'static [&'static str],
    /// `true` if location names must differ from global names.
    pub locations_see_globals: bool,
}

impl<'a> Names<'a> {
    /// Resolves the names of `nta` under `rules`; `nta` is checked
    /// ([`crate::check`]), so its location names are distinct per template.
    pub fn new(nta: &'a Nta, rules: &Rules) -> Names<'a> {
        let globals = nta.clocks.len() + nta.vars.len() + nta.channels.len() + 2 * nta.templates.len();
        let mut taken = Scope::reserved(rules.reserved, globals);
        let mut global = |name: &'a str| Name::new(fresh(Cow::Borrowed(name), &mut taken, None));
        let clocks = nta.clocks.iter().map(|c| global(&c.name)).collect();
        let vars = nta.vars.iter().map(|v| global(&v.name)).collect();
        let channels = nta.channels.iter().map(|c| global(&c.name)).collect();
        let templates = nta.templates.iter().map(|t| global(&t.name)).collect();
        let processes = nta.system.iter().map(|p| global(&p.name)).collect();
        let reserved_only = (!rules.locations_see_globals).then(|| Scope::reserved(rules.reserved, 0));
        let seen_by_locations = reserved_only.as_ref().unwrap_or(&taken);
        let locations = nta
            .templates
            .iter()
            .map(|t| {
                // The usual case: every location name is an identifier that
                // no name it sees takes. The names of a template are
                // distinct (the network is checked), so then each is its own
                // resolution, found with one lookup per name.
                let usual = t.locations.iter().all(|l| is_identifier(&l.name) && !seen_by_locations.contains(&l.name));
                if usual {
                    return t.locations.iter().map(|l| Name::new(Cow::Borrowed(l.name.as_str()))).collect();
                }
                let mut local = Scope::reserved(rules.reserved, t.locations.len());
                let globals = rules.locations_see_globals.then_some(&taken);
                t.locations.iter().map(|l| Name::new(fresh(Cow::Borrowed(&l.name), &mut local, globals))).collect()
            })
            .collect();
        Names { clocks, vars, channels, templates, processes, locations, taken }
    }

    /// A new global name based on `base` (for names a printer adds, such as
    /// TChecker's events), distinct from every global name so far.
    pub fn add_global(&mut self, base: &str) -> String {
        fresh(Cow::Owned(base.to_owned()), &mut self.taken, None).into_owned()
    }
}

/// `text` as an identifier of UPPAAL and TChecker: every character that is
/// not an ASCII letter, digit or `_` replaced by `_`, and a `_` in front if
/// it does not start with a letter or `_` (so never empty).
///
/// ```
/// assert_eq!(tbt_uppaal::names::identifier("my spec-1"), "my_spec_1");
/// assert_eq!(tbt_uppaal::names::identifier("1st"), "_1st");
/// assert_eq!(tbt_uppaal::names::identifier(""), "_");
/// ```
pub fn identifier(text: &str) -> String {
    sanitize(text).into_owned()
}

/// `true` if `text` is an identifier: an ASCII letter or `_`, then ASCII
/// letters, digits and `_`.
fn is_identifier(text: &str) -> bool {
    text.starts_with(|c: char| c.is_ascii_alphabetic() || c == '_')
        && text.bytes().all(|b| b.is_ascii_alphanumeric() || b == b'_')
}

/// `text` with the characters that may not continue an identifier replaced
/// by `_`, and a `_` in front unless it starts with an ASCII letter or `_`;
/// borrowed when it needs no change (the usual case).
fn sanitize(text: &str) -> Cow<'_, str> {
    if is_identifier(text) {
        return Cow::Borrowed(text);
    }
    let mut ident: String = text.chars().map(|c| if c.is_ascii_alphanumeric() || c == '_' { c } else { '_' }).collect();
    if !text.starts_with(|c: char| c.is_ascii_alphabetic() || c == '_') {
        ident.insert(0, '_');
    }
    Cow::Owned(ident)
}

/// `name` as a target-safe identifier on its own (no scope): sanitized, and
/// with the suffix `_2`, `_3`, … while it is one of `reserved`.
pub(crate) fn unreserved(name: &str, reserved: &'static [&'static str]) -> String {
    fresh(Cow::Borrowed(name), &mut Scope::reserved(reserved, 1), None).into_owned()
}

/// `base` made an identifier, then made distinct from `taken` and from
/// `also` (if given), both of which hold the reserved words; recorded in
/// `taken`. `base` itself when it needs no change.
fn fresh<'a>(base: Cow<'a, str>, taken: &mut Scope<'a>, also: Option<&Scope<'_>>) -> Cow<'a, str> {
    let sanitized = match sanitize(&base) {
        Cow::Borrowed(_) => None,
        Cow::Owned(changed) => Some(changed),
    };
    let ident = sanitized.map_or(base, Cow::Owned);
    let free = |name: &str, taken: &Scope<'_>| !taken.contains(name) && also.is_none_or(|a| !a.contains(name));
    // The usual case, a name that is free as it is, is hashed once and not
    // copied.
    if also.is_none_or(|a| !a.contains(&ident)) && taken.insert(ident.clone()) {
        return ident;
    }
    let ident = ident.into_owned();
    let mut suffix = taken.next_suffix.get(&ident).copied().unwrap_or(2);
    loop {
        let name = format!("{ident}_{suffix}");
        suffix += 1;
        if free(&name, taken) {
            taken.insert(Cow::Owned(name.clone()));
            taken.next_suffix.insert(ident, suffix);
            return Cow::Owned(name);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const RESERVED: &[&str] = &["int"];

    #[test]
    fn a_scope_holds_what_it_was_given_whatever_the_filter_says() {
        let mut scope = Scope::reserved(RESERVED, 0);
        let held: Vec<String> = (0..300).map(|i| format!("n{i}")).chain(["".into(), "é".into()]).collect();
        for name in &held {
            assert!(scope.insert(Cow::Owned(name.clone())));
            assert!(!scope.insert(Cow::Owned(name.clone())));
        }
        for name in held.iter().map(String::as_str).chain(RESERVED.iter().copied()) {
            assert!(scope.contains(name), "{name}");
        }
        // The same shapes (first byte, length) and others, not held.
        for name in ["nx", "n30x", "m1", "int_", "x".repeat(70).as_str()] {
            assert!(!scope.contains(name), "{name}");
        }
    }

    #[test]
    fn fresh_names() {
        let mut taken = Scope::reserved(RESERVED, 0);
        assert_eq!(fresh(Cow::Borrowed("a"), &mut taken, None), "a");
        assert_eq!(fresh(Cow::Borrowed("a"), &mut taken, None), "a_2");
        assert_eq!(fresh(Cow::Borrowed("a_3"), &mut taken, None), "a_3");
        assert_eq!(fresh(Cow::Borrowed("a"), &mut taken, None), "a_4");
        assert_eq!(fresh(Cow::Borrowed("int"), &mut taken, None), "int_2");
        assert_eq!(fresh(Cow::Borrowed("9 lives"), &mut taken, None), "_9_lives");
        assert_eq!(fresh(Cow::Borrowed(""), &mut taken, None), "_");
        // A local scope that sees the globals.
        let mut local = Scope::reserved(RESERVED, 0);
        assert_eq!(fresh(Cow::Borrowed("a"), &mut local, Some(&taken)), "a_5");
        assert_eq!(fresh(Cow::Borrowed("b"), &mut local, Some(&taken)), "b");
    }
}
