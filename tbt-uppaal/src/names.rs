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
use std::collections::{HashMap, HashSet};

use tbt_core::automata::Nta;

/// The resolved names of one network for one target language.
#[derive(Clone, Debug)]
pub(crate) struct Names {
    /// Per clock.
    pub clocks: Vec<String>,
    /// Per variable.
    pub vars: Vec<String>,
    /// Per channel.
    pub channels: Vec<String>,
    /// Per template.
    pub templates: Vec<String>,
    /// Per process of the system line.
    pub processes: Vec<String>,
    /// Per template, per location.
    pub locations: Vec<Vec<String>>,
    /// Every global name, for names a printer adds.
    taken: Scope,
    reserved: fn(&str) -> bool,
    continues: fn(char) -> bool,
}

/// Names in use, and the next suffix to try per base name (so that finding
/// the first free suffix takes constant time on average).
#[derive(Clone, Debug, Default)]
struct Scope {
    used: HashSet<String>,
    next_suffix: HashMap<String, u64>,
}

impl Scope {
    fn with_capacity(n: usize) -> Scope {
        Scope { used: HashSet::with_capacity(n), next_suffix: HashMap::new() }
    }
}

/// How a target language scopes and spells names.
pub(crate) struct Rules {
    /// `true` for reserved words.
    pub reserved: fn(&str) -> bool,
    /// `true` if `c` may continue an identifier (the first character must
    /// be an ASCII letter or `_`).
    pub continues: fn(char) -> bool,
    /// `true` if location names must differ from global names.
    pub locations_see_globals: bool,
}

impl Names {
    /// Resolves the names of `nta` under `rules`.
    pub fn new(nta: &Nta, rules: &Rules) -> Names {
        let globals = nta.clocks.len() + nta.vars.len() + nta.channels.len() + 2 * nta.templates.len();
        let mut taken = Scope::with_capacity(globals + 16);
        let mut global = |name: &str| fresh(name, rules, &mut taken, None);
        let clocks = nta.clocks.iter().map(|c| global(&c.name)).collect();
        let vars = nta.vars.iter().map(|v| global(&v.name)).collect();
        let channels = nta.channels.iter().map(|c| global(&c.name)).collect();
        let templates = nta.templates.iter().map(|t| global(&t.name)).collect();
        let processes = nta.system.iter().map(|p| global(&p.name)).collect();
        let locations = nta
            .templates
            .iter()
            .map(|t| {
                let mut local = Scope::with_capacity(t.locations.len());
                let globals = rules.locations_see_globals.then_some(&taken);
                t.locations.iter().map(|l| fresh(&l.name, rules, &mut local, globals)).collect()
            })
            .collect();
        Names {
            clocks,
            vars,
            channels,
            templates,
            processes,
            locations,
            taken,
            reserved: rules.reserved,
            continues: rules.continues,
        }
    }

    /// A new global name based on `base` (for names a printer adds, such as
    /// TChecker's events), distinct from every global name so far.
    pub fn add_global(&mut self, base: &str) -> String {
        let rules = Rules { reserved: self.reserved, continues: self.continues, locations_see_globals: false };
        fresh(base, &rules, &mut self.taken, None)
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
    sanitize(text, |c| c.is_ascii_alphanumeric() || c == '_').into_owned()
}

/// `text` with the characters that may not continue an identifier replaced
/// by `_`, and a `_` in front unless it starts with an ASCII letter or `_`;
/// borrowed when it needs no change (the usual case).
fn sanitize(text: &str, continues: fn(char) -> bool) -> Cow<'_, str> {
    let starts = text.starts_with(|c: char| c.is_ascii_alphabetic() || c == '_');
    if starts && text.chars().all(continues) {
        return Cow::Borrowed(text);
    }
    let mut ident: String = text.chars().map(|c| if continues(c) { c } else { '_' }).collect();
    if !starts {
        ident.insert(0, '_');
    }
    Cow::Owned(ident)
}

/// `name` as a target-safe identifier on its own (no scope): sanitized, and
/// with the suffix `_2`, `_3`, … while `reserved` says it is taken.
pub(crate) fn unreserved(name: &str, reserved: fn(&str) -> bool) -> String {
    fresh(
        name,
        &Rules { reserved, continues: |c| c.is_ascii_alphanumeric() || c == '_', locations_see_globals: false },
        &mut Scope::default(),
        None,
    )
}

/// `base` made an identifier, then made distinct from `taken`, from `also`
/// (if given) and from the reserved words; recorded in `taken`.
fn fresh(base: &str, rules: &Rules, taken: &mut Scope, also: Option<&Scope>) -> String {
    let ident = sanitize(base, rules.continues);
    let free = |name: &str, taken: &Scope| {
        !(rules.reserved)(name) && !taken.used.contains(name) && also.is_none_or(|a| !a.used.contains(name))
    };
    // The usual case, a name that is free as it is, hashes it once.
    if !(rules.reserved)(&ident) && also.is_none_or(|a| !a.used.contains(ident.as_ref())) {
        let name = ident.as_ref().to_owned();
        if taken.used.insert(name.clone()) {
            return name;
        }
    }
    let ident = ident.into_owned();
    let mut suffix = taken.next_suffix.get(&ident).copied().unwrap_or(2);
    loop {
        let name = format!("{ident}_{suffix}");
        suffix += 1;
        if free(&name, taken) {
            taken.used.insert(name.clone());
            taken.next_suffix.insert(ident, suffix);
            return name;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn rules() -> Rules {
        Rules {
            reserved: |w| w == "int",
            continues: |c| c.is_ascii_alphanumeric() || c == '_',
            locations_see_globals: true,
        }
    }

    #[test]
    fn fresh_names() {
        let mut taken = Scope::default();
        assert_eq!(fresh("a", &rules(), &mut taken, None), "a");
        assert_eq!(fresh("a", &rules(), &mut taken, None), "a_2");
        assert_eq!(fresh("a_3", &rules(), &mut taken, None), "a_3");
        assert_eq!(fresh("a", &rules(), &mut taken, None), "a_4");
        assert_eq!(fresh("int", &rules(), &mut taken, None), "int_2");
        assert_eq!(fresh("9 lives", &rules(), &mut taken, None), "_9_lives");
        assert_eq!(fresh("", &rules(), &mut taken, None), "_");
        // A local scope that sees the globals.
        let mut local = Scope::default();
        assert_eq!(fresh("a", &rules(), &mut local, Some(&taken)), "a_5");
        assert_eq!(fresh("b", &rules(), &mut local, Some(&taken)), "b");
    }
}
