//! The identifiers a printer writes for the declarations and locations of a
//! network.
//!
//! The network's names are identifiers already, unique in their scope. A
//! target language may reserve more words than the network's builder avoids,
//! or read a location name in the scope of the global declarations (UPPAAL: a
//! location named like a global variable shadows it in its template), so each
//! printer resolves the names once: a name that is not an identifier has its
//! other characters replaced by `_`, and a name that is reserved or already
//! taken gets the first free suffix `_2`, `_3`, …. Names that need no change
//! are kept, so the output uses the network's names in every usual case.

use std::collections::HashSet;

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
    taken: HashSet<String>,
    reserved: fn(&str) -> bool,
    continues: fn(char) -> bool,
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
        let mut taken = HashSet::new();
        let mut global = |name: &str| fresh(name, rules, &mut taken);
        let clocks = nta.clocks.iter().map(|c| global(&c.name)).collect();
        let vars = nta.vars.iter().map(|v| global(&v.name)).collect();
        let channels = nta.channels.iter().map(|c| global(&c.name)).collect();
        let templates = nta.templates.iter().map(|t| global(&t.name)).collect();
        let processes = nta.system.iter().map(|p| global(&p.name)).collect();
        let locations = nta
            .templates
            .iter()
            .map(|t| {
                let mut local = if rules.locations_see_globals { taken.clone() } else { HashSet::new() };
                t.locations.iter().map(|l| fresh(&l.name, rules, &mut local)).collect()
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
        fresh(base, &rules, &mut self.taken)
    }
}

/// `base` made an identifier, then made distinct from `taken` and the
/// reserved words; recorded in `taken`.
fn fresh(base: &str, rules: &Rules, taken: &mut HashSet<String>) -> String {
    let mut ident: String = base.chars().map(|c| if (rules.continues)(c) { c } else { '_' }).collect();
    if !ident.starts_with(|c: char| c.is_ascii_alphabetic() || c == '_') {
        ident.insert(0, '_');
    }
    let mut name = ident.clone();
    let mut i = 2u64;
    while (rules.reserved)(&name) || taken.contains(&name) {
        name = format!("{ident}_{i}");
        i += 1;
    }
    taken.insert(name.clone());
    name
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
        let mut taken = HashSet::new();
        assert_eq!(fresh("a", &rules(), &mut taken), "a");
        assert_eq!(fresh("a", &rules(), &mut taken), "a_2");
        assert_eq!(fresh("int", &rules(), &mut taken), "int_2");
        assert_eq!(fresh("9 lives", &rules(), &mut taken), "_9_lives");
        assert_eq!(fresh("", &rules(), &mut taken), "_");
    }
}
