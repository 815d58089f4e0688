//! Unique identifiers for the declarations, templates, processes and
//! locations of a network.
//!
//! The network only promises identifiers: letters, digits and `_`, not
//! starting with a digit, unique among the global names (and among the
//! locations of one template). Which words a model checker reserves, and how
//! its names are spelled, is the business of its printer (the `tbt-uppaal`
//! crate), which maps these names to safe ones.

use std::hash::BuildHasher;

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
///
/// A name is recorded by its 64-bit hash, not copied: giving `n` names
/// allocates only the `n` names themselves. Two names that are equal have
/// equal hashes, so a name is never given twice; two different names with
/// equal hashes (about one chance in 10^9 for a network of 10^5 names)
/// only make the second one take a suffix it did not need.
#[derive(Clone, Debug, Default)]
pub(crate) struct Names {
    used: FxHashSet<u64>,
    next_suffix: FxHashMap<String, u64>,
    /// The name being made, kept to reuse its memory.
    scratch: String,
}

fn hash(name: &str) -> u64 {
    rustc_hash::FxBuildHasher.hash_one(name)
}

impl Names {
    /// An empty scope with room for `n` names.
    pub(crate) fn with_capacity(n: usize) -> Names {
        Names { used: FxHashSet::with_capacity_and_hasher(n, Default::default()), ..Names::default() }
    }

    /// Makes room for `n` more names.
    pub(crate) fn reserve(&mut self, n: usize) {
        self.used.reserve(n);
    }

    /// A scope in which `taken` are already used.
    pub(crate) fn with_taken<'a>(taken: impl IntoIterator<Item = &'a str>) -> Names {
        Names { used: taken.into_iter().map(hash).collect(), ..Names::default() }
    }

    /// A new name based on `base`: `base` made an identifier ([`identifier`])
    /// if it is free, else with the first free suffix `_2`, `_3`, ….
    pub(crate) fn fresh(&mut self, base: &str) -> String {
        let is_identifier = base.starts_with(|c: char| c.is_ascii_alphabetic() || c == '_')
            && base.bytes().all(|b| b.is_ascii_alphanumeric() || b == b'_');
        if !is_identifier {
            return self.fresh(&identifier(base));
        }
        // The usual case, a free name, is hashed once and copied once.
        if self.used.insert(hash(base)) {
            return base.to_string();
        }
        let mut suffix = self.next_suffix.get(base).copied().unwrap_or(2);
        loop {
            let name = format!("{base}_{suffix}");
            suffix += 1;
            if self.used.insert(hash(&name)) {
                self.next_suffix.insert(base.to_string(), suffix);
                return name;
            }
        }
    }

    /// [`Names::fresh`] of `base` followed by `suffix`, without making the
    /// joined base a `String` of its own.
    pub(crate) fn fresh_joined(&mut self, base: &str, suffix: &str) -> String {
        let mut joined = std::mem::take(&mut self.scratch);
        joined.clear();
        joined.push_str(base);
        joined.push_str(suffix);
        let name = self.fresh(&joined);
        self.scratch = joined;
        name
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
