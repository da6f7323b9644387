//! The macro's error messages, pinned (regenerate with `TRYBUILD=overwrite`; they depend on the
//! toolchain in use).

#[test]
fn errors() {
    let t = trybuild::TestCases::new();
    t.compile_fail("tests/ui/*.rs");
}
