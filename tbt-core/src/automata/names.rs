//! Unique identifiers for the declarations, templates, processes and
//! locations of a network.
//!
//! The network only promises identifiers: letters, digits and `_`, not
//! starting with a digit, unique among the global names (and among the
//! locations of one template). Which words a model checker reserves, and how
//! its names are spelled, is the business of its printer (the `tbt-uppaal`
//! crate), which maps these names to safe ones.

use std::collections::{HashMap, HashSet};

/// Words no generated name may be: every keyword of UTAP (the UPPAAL parser,
/// `keywords.cpp`: declarations, the new syntax, queries and built-in
/// functions, whatever the syntax mode), the one-letter tokens of its lexer
/// (`A`, `E`, `U`, `R`, `W`), the keywords and attribute keys of TChecker's
/// system and program languages, and a few more words of those languages.
const KEYWORDS: &[&str] = &[
    "A",
    "E",
    "IO",
    "M",
    "Pmax",
    "Pr",
    "R",
    "U",
    "W",
    "X",
    "abs",
    "acos",
    "acosh",
    "after_update",
    "and",
    "any",
    "asin",
    "asinh",
    "assert",
    "assign",
    "atan",
    "atan2",
    "atanh",
    "before_update",
    "bool",
    "bounds",
    "branchpoint",
    "break",
    "broadcast",
    "case",
    "cbrt",
    "ceil",
    "chan",
    "clock",
    "commit",
    "committed",
    "const",
    "continue",
    "control",
    "control_t",
    "copysign",
    "cos",
    "cosh",
    "deadlock",
    "default",
    "do",
    "double",
    "dynamic",
    "edge",
    "else",
    "erf",
    "erfc",
    "event",
    "exists",
    "exit",
    "exp",
    "exp2",
    "expm1",
    "fabs",
    "false",
    "fdim",
    "fint",
    "floor",
    "fma",
    "fmax",
    "fmin",
    "fmod",
    "for",
    "forall",
    "foreach",
    "fpclassify",
    "gantt",
    "guard",
    "hybrid",
    "hypot",
    "if",
    "ilogb",
    "imitate",
    "imply",
    "import",
    "inf",
    "init",
    "initial",
    "int",
    "invariant",
    "io",
    "isfinite",
    "isinf",
    "isnan",
    "isnormal",
    "isunordered",
    "labels",
    "ldexp",
    "lgamma",
    "ln",
    "loadStrategy",
    "location",
    "log",
    "log10",
    "log1p",
    "log2",
    "logb",
    "maxE",
    "maxPr",
    "meta",
    "minE",
    "minPr",
    "nextafter",
    "nop",
    "not",
    "numOf",
    "or",
    "pow",
    "priority",
    "probability",
    "process",
    "progress",
    "provided",
    "query",
    "random",
    "random_arcsine",
    "random_beta",
    "random_gamma",
    "random_normal",
    "random_poisson",
    "random_tri",
    "random_weibull",
    "return",
    "round",
    "sat",
    "saveStrategy",
    "scalar",
    "select",
    "signbit",
    "simulate",
    "simulation",
    "sin",
    "sinh",
    "spawn",
    "sqrt",
    "state",
    "strategy",
    "string",
    "struct",
    "sum",
    "sup",
    "switch",
    "sync",
    "system",
    "tan",
    "tanh",
    "template",
    "tgamma",
    "then",
    "trans",
    "true",
    "trunc",
    "typedef",
    "under",
    "urgent",
    "void",
    "while",
    "xor",
];

/// `true` for a word no generated name may be: a keyword of UPPAAL's parser
/// (UTAP) or of TChecker, in any of their syntaxes. The printers of other
/// crates use the same list, so that the model and its printed forms agree
/// on what a safe name is.
pub fn is_reserved(word: &str) -> bool {
    KEYWORDS.contains(&word)
}

/// `text` as an identifier: letters, digits and `_`, not starting with a
/// digit, never empty.
pub fn identifier(text: &str) -> String {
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
    used: HashSet<String>,
    next_suffix: HashMap<String, u64>,
    /// Location names may be reserved words.
    reserved_allowed: bool,
}

impl Names {
    /// A scope in which `taken` are already used.
    pub(crate) fn with_taken<'a>(taken: impl IntoIterator<Item = &'a str>) -> Names {
        Names { used: taken.into_iter().map(str::to_string).collect(), ..Names::default() }
    }

    /// A scope of location names of one template.
    pub(crate) fn locations() -> Names {
        Names { reserved_allowed: true, ..Names::default() }
    }

    fn free(&self, name: &str) -> bool {
        !self.used.contains(name) && (self.reserved_allowed || !is_reserved(name))
    }

    /// `base` made an identifier and distinct from the names of the scope;
    /// recorded as used.
    pub(crate) fn fresh(&mut self, base: &str) -> String {
        let base = identifier(base);
        if self.free(&base) {
            self.used.insert(base.clone());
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
