//! The macro's error messages, pinned (regenerate with `TRYBUILD=overwrite`; they depend on the
//! toolchain in use).

#[test]
fn errors() {
    // trybuild builds its crate in a target directory of its own, the macro's dependencies (the
    // whole of dhgen) with them, under the workspace's profiles: there `build-override`'s
    // `opt-level = 2` (for the test crates' build scripts, which derive every robot) would only
    // make the build minutes longer, for expansions of small robots that fail early.
    // SAFETY: this binary's only test, so no other thread reads the environment.
    unsafe { std::env::set_var("CARGO_PROFILE_DEV_BUILD_OVERRIDE_OPT_LEVEL", "0") };
    let t = trybuild::TestCases::new();
    t.compile_fail("tests/ui/*.rs");
}
