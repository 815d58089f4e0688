//! Model-checker formats for tbt-core automata (work in progress).
