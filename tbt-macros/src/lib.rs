//! The `tbt!` proc macro (work in progress).
