//! Unique identifiers for the declarations, templates, processes and
//! locations of a network.
//!
//! The network only promises identifiers: letters, digits and `_`, not
//! starting with a digit, unique among the global names (and among the
//! locations of one template). Which words a model checker reserves, and how
//! its names are spelled, is the business of its printer (the `tbt-uppaal`
//! crate), which maps these names to safe ones.

use rustc_hash::{FxHashMap, FxHashSet};

/// `text` as an identifier: letters, digits and `_`, not starting with a
/// digit, never empty.
pub(crate) fn identifier(text: &str) -> String {
    let mut out: String = text.chars().map(|c| if c.is_ascii_alphanumeric() || c == '_' { c } else { '_' }).collect();
    if out.is_empty() || out.starts_with(|c: char| c.is_ascii_digit()) {
        out.insert(0, '_');
    }
    out
}

/// A scope of names: every name handed out is an identifier and distinct
/// from every other of the scope. A name taken twice gets the first free
/// suffix `_2`, `_3`, …; finding it takes constant time on average (the next
/// suffix to try is kept per base name).
#[derive(Clone, Debug, Default)]
pub(crate) struct Names {
    used: FxHashSet<String>,
    next_suffix: FxHashMap<String, u64>,
}

impl Names {
    /// A scope in which `taken` are already used.
    pub(crate) fn with_taken<'a>(taken: impl IntoIterator<Item = &'a str>) -> Names {
        Names { used: taken.into_iter().map(str::to_string).collect(), ..Names::default() }
    }

    fn free(&self, name: &str) -> bool {
        !self.used.contains(name)
    }

    /// `base` made an identifier and distinct from the names of the scope;
    /// recorded as used.
    pub(crate) fn fresh(&mut self, base: &str) -> String {
        let is_identifier = base.starts_with(|c: char| c.is_ascii_alphabetic() || c == '_')
            && base.bytes().all(|b| b.is_ascii_alphanumeric() || b == b'_');
        let base = if is_identifier { base.to_string() } else { identifier(base) };
        // The usual case, a free name, is hashed once.
        if self.used.insert(base.clone()) {
            return base;
        }
        let mut suffix = self.next_suffix.get(&base).copied().unwrap_or(2);
        loop {
            let name = format!("{base}_{suffix}");
            suffix += 1;
            if self.free(&name) {
                self.used.insert(name.clone());
                self.next_suffix.insert(base, suffix);
                return name;
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_are_identifiers_and_unique() {
        let mut names = Names::default();
        assert_eq!(names.fresh("a"), "a");
        assert_eq!(names.fresh("a_2"), "a_2");
        assert_eq!(names.fresh("a"), "a_3");
        assert_eq!(names.fresh("a"), "a_4");
        assert_eq!(names.fresh("9 lives"), "_9_lives");
        assert_eq!(names.fresh(""), "_");
        assert_eq!(identifier("reach-a"), "reach_a");
    }
}
