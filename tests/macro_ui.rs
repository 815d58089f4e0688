//! Compile-time behaviour of `tbt!`: every mistake is an error at its tokens
//! (one file per kind of mistake in `tests/ui/fail`), and valid specs compile
//! and run (`tests/ui/pass`).

#[test]
fn ui() {
    let t = trybuild::TestCases::new();
    t.compile_fail("tests/ui/fail/*.rs");
    t.pass("tests/ui/pass/*.rs");
}
